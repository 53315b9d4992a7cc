"""Tests of readme_table.py on small tables with known cells."""
import csv
import math

import pytest

import readme_table

COLUMNS = ["dir", "system.phi", "contact.friction", "lubrication.enabled", "active.fraction",
           "active.force", "active.persistence", "seed", "status", "strain"]
QUANTITIES = ["eta_r", "eta_r_contact", "eta_r_hydro", "pressure", "z", "n_fc", "mu", "theta_s"]
PARTS = ("mean", "err", "plateau")


def write(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS + [f"{q}_{s}" for q in QUANTITIES for s in PARTS])
        for r in rows:
            w.writerow(r)


def run(phi, mu, lub, ca, status="done", eta=(449.3, 35.2), plateau="true"):
    fa, tau = (0.75, 1.0) if ca else (0.0, 1.0)
    values = [eta[0], eta[1], plateau, 438.0, 35.0, "true", 10.94, 0.31, "true", 0.0921, 0.001,
              "true", 2.96, 0.01, "true", 2.96, 0.01, "true", 0.5012, 0.01, "true", 0.00381,
              "NaN", "NaN"]
    return [f"r{phi}{mu}{lub}{ca}", phi, mu, lub, ca, fa, tau, 1, status, 3.0] + values


def test_error_to_two_digits_and_mean_to_its_place():
    assert readme_table.with_error(449.3, 35.2) == "449 ± 35"
    assert readme_table.with_error(16.04, 0.31) == "16.04 ± 0.31"
    assert readme_table.with_error(1234.0, 456.0) == "1230 ± 460"
    assert readme_table.with_error(1.25, 0.0) == "1.25"
    assert readme_table.with_error(1.4000000000000037, 3.1e-16) == "1.4"
    assert readme_table.scientific(0.000981) == "9.8e-4"
    assert readme_table.with_error(math.nan, 0.1) == "n/a"
    assert readme_table.with_error(449.3, 35.2, lower_bound=True) == "449 ± 35*"


def test_no_data_reads_na_not_zero(tmp_path):
    table = tmp_path / "t.csv"
    write(table, [run(0.56, 1.0, "true", 0.0)])
    text = readme_table.render(table)
    row = text.splitlines()[2]
    assert row.startswith("| 0.56 | 1 | on | – | 449 ± 35 | 438 ± 35 | 10.94 ± 0.31 | 9.2e-2 |")
    assert row.endswith("| 0.00381 |")
    assert "lower bound" not in text
    write(table, [run(0.56, 1.0, "true", 0.0, eta=("NaN", "NaN"))])
    assert "| n/a |" in readme_table.render(table)


def test_an_error_bar_without_plateau_is_marked_and_explained(tmp_path):
    table = tmp_path / "t.csv"
    write(table, [run(0.56, 1.0, "true", 0.0, plateau="false")])
    text = readme_table.render(table)
    assert "| 449 ± 35* |" in text and "lower bound" in text


def test_a_run_not_done_is_refused(tmp_path):
    table = tmp_path / "t.csv"
    write(table, [run(0.56, 1.0, "true", 0.0, status="failed")])
    with pytest.raises(SystemExit) as e:
        readme_table.render(table)
    assert e.value.code == 2


def test_update_then_check_and_a_stale_file_fails(tmp_path):
    table = tmp_path / "t.csv"
    write(table, [run(0.56, 1.0, "true", 0.0), run(0.56, 1.0, "true", 0.3, eta=(47.8, 0.6)),
                  run(0.49, 1.0, "true", 0.0, eta=(33.4, 1.3))])
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{readme_table.BEGIN}\nold\n{readme_table.END}\nafter\n")
    assert readme_table.main([str(table), "--check", str(readme)]) == 1
    assert readme_table.main([str(table), "--update", str(readme)]) == 0
    text = readme.read_text()
    assert text.startswith("intro\n") and text.endswith(f"{readme_table.END}\nafter\n")
    assert "9.4 times less than the passive one (449)" in text
    assert readme_table.main([str(table), "--check", str(readme)]) == 0
