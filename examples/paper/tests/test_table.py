"""Reading a collected table: statuses, seeds combined per state point, empty cells as NaN,
the sweep's fixed values. tests/data/handmade_fig3.csv is a hand-written table in the layout of
`densa collect` (test input: its numbers are made up, loosely after README's table)."""
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from densa_paper import cli
from densa_paper.panels import sweep_file
from densa_paper.sweepfile import read_sweep
from densa_paper.table import is_passive, read_table

HANDMADE = Path(__file__).parent / "data" / "handmade_fig3.csv"


@pytest.fixture
def table():
    return read_table(HANDMADE, read_sweep(sweep_file("fig3")).shared_config())


def test_runs_not_done_are_left_out_and_counted(table):
    assert table.left_out == {"running": 1, "failed": 1}
    assert len(table.runs) == 8
    assert "left out runs not done (1 failed, 1 running)" in table.note()


def test_runs_stopped_by_the_health_check_are_kept_as_jammed(table):
    assert len(table.stopped) == 1
    assert table.stopped["active.force"].tolist() == [0.1]
    assert table.stopped["strain"].tolist() == [0.4]


def test_seeds_of_a_state_point_are_combined(table):
    s = table.states
    assert len(s) == 6 and s["replicas"].tolist().count(2) == 2
    passive = s[is_passive(s)].iloc[0]
    assert passive["eta_r_mean"] == pytest.approx(488.0)
    spread = np.std([449, 527], ddof=1) / math.sqrt(2)
    blocks = math.hypot(35, 44) / 2
    assert passive["eta_r_err"] == pytest.approx(max(spread, blocks))
    assert passive["dir"].count(";") == 1


def test_an_empty_cell_is_nan_and_a_seed_without_a_value_makes_the_state_nan(table):
    s = table.states
    passive = s[is_passive(s)].iloc[0]
    # xi has no block error: the spread of its seeds is its error, and one seed has none.
    assert passive["xi_mean"] == pytest.approx(5.95)
    assert passive["xi_err"] == pytest.approx(np.std([6.1, 5.8], ddof=1) / math.sqrt(2))
    assert math.isnan(s[s["active.force"] == 0.25].iloc[0]["xi_err"])
    active = s[(s["active.force"] == 0.75) & (s["active.persistence"] == 1.0)].iloc[0]
    assert math.isnan(active["xi_mean"])
    one = s[s["active.force"] == 0.25].iloc[0]
    assert one["eta_r_err"] == 9   # one seed keeps its block error


def test_keys_without_a_column_come_from_the_sweep_file_then_from_the_defaults(table):
    assert (table.states["system.phi"] == 0.56).all()
    assert (table.states["contact.friction"] == 1.0).all()
    bare = read_table(HANDMADE)
    assert (bare.states["active.start_strain"] == 0.0).all()


def test_a_by_state_table_is_taken_as_it_is(tmp_path):
    df = pd.read_csv(HANDMADE).drop(columns=["seed", "dir", "status"])
    df["replicas"] = 3
    path = tmp_path / "by_state.csv"
    df.to_csv(path, index=False)
    t = read_table(path)
    assert len(t.states) == len(df) and not t.left_out
    assert t.states["eta_r_mean"].iloc[0] == 449


def test_the_handmade_table_draws_and_fits_fig3(tmp_path, capsys):
    assert cli.main(["plot", "fig3", str(HANDMADE), "--out", str(tmp_path)]) == 0
    for name in ("fig3a", "fig3b", "fig3c"):
        assert (tmp_path / f"{name}.png").stat().st_size > 5000
    assert cli.main(["fit", "fig3", str(HANDMADE)]) == 0
    out = capsys.readouterr().out
    assert "passive n_fc = 2.990 ± 0.039" in out
    assert "F_a = 0.75: xi = n/a" in out       # no data reads as no data, never 0
