"""Every panel drawn and fitted from a table in the layout of `densa collect` (made by
fake_collect from each sweep file's own state points), through the command line."""
import json

import numpy as np
import pytest

from densa_paper import cli
from densa_paper.panels import PANELS, select, sweep_file, sweeps
from fake_collect import ALPHA, BETA, PHI_J_ACTIVE, RATIO, X, fake_table, fake_thermo


def table_for(tmp_path, sweep, reduced=True, failed=0):
    path = tmp_path / f"{sweep}{'_reduced' if reduced else ''}.csv"
    df = fake_table(sweep_file(sweep, reduced), path, failed=failed)
    return path, df


def fit_json(tmp_path, target, table, *extra):
    out = tmp_path / f"{target}.json"
    assert cli.main(["fit", target, str(table), "--json", str(out), *extra]) == 0
    return json.loads(out.read_text())


@pytest.mark.parametrize("sweep", [s for s in sweeps() if s != "fig4b"])
def test_every_panel_of_every_reduced_sweep_is_drawn_as_png_and_pdf(tmp_path, sweep, capsys):
    table, _ = table_for(tmp_path, sweep, failed=1)
    assert cli.main(["plot", sweep, str(table), "--out", str(tmp_path / "fig")]) == 0
    for panel in select(sweep):
        for ext in ("png", "pdf"):
            f = tmp_path / "fig" / f"{panel.name}.{ext}"
            assert f.is_file() and f.stat().st_size > 5000, f
    assert "left out runs not done (1 failed)" in capsys.readouterr().err
    fits = fit_json(tmp_path, sweep, table)
    assert set(fits) == {p.name for p in select(sweep) if p.fit is not None}


@pytest.mark.parametrize("sweep", [s for s in sweeps() if s != "fig4b"])
def test_every_panel_is_drawn_from_the_table_of_a_sweep_that_has_run_one_state(tmp_path, sweep):
    # All but the first run not done: a scan, or a whole axis of a panel, without data (a log
    # axis without a positive value fails when the figure is drawn).
    _, df = table_for(tmp_path, sweep)  # its number of runs
    table = tmp_path / f"{sweep}_reduced.csv"
    fake_table(sweep_file(sweep, True), table, failed=len(df) - 1)
    assert cli.main(["plot", sweep, str(table), "--out", str(tmp_path / "fig")]) == 0
    for panel in select(sweep):
        assert (tmp_path / "fig" / f"{panel.name}.png").is_file()


def test_fig4b_reads_each_runs_thermo_from_the_runs_directory_or_next_to_the_table(tmp_path):
    table, df = table_for(tmp_path, "fig4b")
    runs = tmp_path / "sweep_out"
    for _, row in df.iterrows():
        name = row["dir"].split("/")[-1]
        fake_thermo(runs / name, row["active.start_strain"], row["active.force"],
                    row["active.persistence"], row["active.fraction"])
    assert cli.main(["plot", "fig4b", str(table), "--out", str(tmp_path / "fig")]) == 2
    assert cli.main(["plot", "fig4b", str(table), "--out", str(tmp_path / "fig"),
                     "--runs", str(runs)]) == 0
    assert (tmp_path / "fig" / "fig4b.png").stat().st_size > 5000
    runs.rename(tmp_path / table.stem)     # the committed layout: data/fig4b_reduced/<run>/
    fits = fit_json(tmp_path, "fig4b", table)["fig4b"]
    assert fits["passive"]["eta_r_before_switch_on"] > 1e4
    flowing = {k: v["flowing"] for k, v in fits.items()}
    assert sum(flowing.values()) == 3     # the model: only F_a = 10 unjams after the switch-on


def test_fig2b_recovers_the_divergence_of_the_minimum(tmp_path):
    table, _ = table_for(tmp_path, "fig2", reduced=False)
    d = fit_json(tmp_path, "fig2b", table)["fig2b"]["divergence"]
    for key, truth in (("phi_J", PHI_J_ACTIVE), ("alpha", ALPHA), ("beta", BETA)):
        assert abs(d[key]["value"] - truth) < 3 * d[key]["err"], (key, d[key])


def test_fig1f_recovers_the_collapse_exponent(tmp_path):
    table, _ = table_for(tmp_path, "fig1fg", reduced=False)
    k = fit_json(tmp_path, "fig1f", table)["fig1f"]["all"]["fit"]["k"]
    assert abs(k["value"] - 4.0) < 3 * k["err"]


def test_fig4_recovers_phi_j_of_the_passive_suspension_and_the_constitutive_law(tmp_path):
    table, _ = table_for(tmp_path, "fig4_mu1", reduced=False)
    fits = fit_json(tmp_path, "fig4_mu1", table)
    passive = fits["fig4a_mu1"]["passive"]
    assert abs(passive["beta_free"]["phi_J"]["value"] - 0.585) < 3 * passive["beta_free"][
        "phi_J"]["err"]
    assert passive["jammed_phi"] == [0.58, 0.59]   # eta_r above 1e4: left out of the fit
    law = fits["fig4e"]["constitutive"]
    assert abs(law["x"]["value"] - X) < 3 * law["x"]["err"]
    ratio = law["gamma_passive_over_active"]
    assert abs(ratio["value"] - RATIO) < 3 * ratio["err"]


def test_fig1a_finds_the_monotonic_fall_with_the_active_fraction(tmp_path, capsys):
    table, _ = table_for(tmp_path, "fig1a")
    fits = fit_json(tmp_path, "fig1a", table)["fig1a"]
    assert all(not v["rises_beyond_2_sigma"] for v in fits.values())
    assert "falls monotonically" in capsys.readouterr().out


def test_fig1b_minima_and_the_passive_reference(tmp_path):
    table, _ = table_for(tmp_path, "fig1b", reduced=False)
    fits = fit_json(tmp_path, "fig1b", table)["fig1b"]
    assert fits["passive_reference"]["phi"] == 0.56
    m = fits["phi=0.56"]
    assert m["minimum"]["x"]["value"] is not None and m["reduction"] > 1


def test_bad_input_exits_with_2_and_names_it(tmp_path, capsys):
    table, _ = table_for(tmp_path, "fig3")
    assert cli.main(["plot", "fig9", str(table), "--out", str(tmp_path)]) == 2
    assert "unknown panel, sweep or figure 'fig9'" in capsys.readouterr().err
    assert cli.main(["plot", "fig3a", str(tmp_path / "none.csv"), "--out", str(tmp_path)]) == 2
    assert "none.csv: no such table" in capsys.readouterr().err
    assert cli.main(["fit", "fig1", str(table)]) == 2
    assert "give one table per sweep" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    bad.write_text("dir,seed\nx,1\n")
    assert cli.main(["fit", "fig3", str(bad)]) == 2
    assert "no <quantity>_mean column" in capsys.readouterr().err
    assert cli.main(["fit", "fig3", str(table), "--sweep", str(tmp_path / "no.toml")]) == 2
    assert "no.toml: no such sweep file" in capsys.readouterr().err


def test_fits_write_no_nan_into_json(tmp_path):
    table, df = table_for(tmp_path, "fig2")
    df.loc[:, "eta_r_mean"] = np.nan
    df.to_csv(table, index=False)
    fits = fit_json(tmp_path, "fig2", table)
    assert fits["fig2b"]["divergence"]["phi_J"]["value"] is None
    assert "NaN" not in (tmp_path / "fig2.json").read_text()


def test_panels_command_lists_the_sweep_of_each_panel(capsys):
    assert cli.main(["panels", "fig4"]) == 0
    lines = capsys.readouterr().out.split("\n")
    assert "fig4e fig4_mu1 table" in lines and "fig4b fig4b runs" in lines
    assert len(PANELS) == 18


@pytest.mark.parametrize("sweep, panel", [("fig2", "fig2a"), ("fig4_mu1", "fig4a_mu1")])
def test_runs_stopped_at_the_overlap_limit_are_reported_as_jammed(tmp_path, sweep, panel, capsys):
    table, df = table_for(tmp_path, sweep, failed=1)
    last = df.iloc[-1]
    assert cli.main(["fit", panel, str(table)]) == 0
    out = capsys.readouterr().out
    lines = [line for line in out.splitlines() if "stopped at the overlap limit" in line]
    assert len(lines) == 1 and f"{last['system.phi']:g}" in lines[0]


def test_the_grid_brackets_phi_j_between_the_densest_flowing_and_the_first_jammed_state():
    from densa_paper.figure4 import jamming_bracket
    assert jamming_bracket([0.5, 0.54, 0.56], [0.58]) == (0.56, 0.58)
    assert jamming_bracket([0.5, 0.57], [0.59, 0.55, 0.61]) == (0.57, 0.59)
    lo, hi = jamming_bracket([0.5, 0.6], [])
    assert lo == 0.6 and np.isnan(hi)
    lo, hi = jamming_bracket([], [0.58])
    assert np.isnan(lo) and hi == 0.58
