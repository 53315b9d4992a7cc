"""examples/paper/reproduce.sh: its order of densa sweep, densa collect, fit and plot, with a
stand-in densa that records its arguments and writes a table in the layout of collect."""
import os
import stat
import subprocess
import sys
from pathlib import Path

from densa_paper.panels import sweep_file
from fake_collect import fake_table, fake_thermo

HERE = Path(__file__).resolve().parent
SCRIPT = HERE.parent / "reproduce.sh"

STUB = """#!/bin/sh
echo "$@" >> "{log}"
case "$1" in
  sweep) mkdir -p "$4" ;;
  collect) cp "{tables}/$(basename "$2").csv" "$4" ;;
esac
"""


def run(tmp_path, *args, densa=None):
    env = dict(os.environ, DATA=str(tmp_path / "data"), RUNS=str(tmp_path / "runs"),
               FIGURES=str(tmp_path / "figures"), PYTHON=sys.executable)
    if densa:
        env["DENSA"] = str(densa)
    return subprocess.run(["bash", str(SCRIPT), *args], env=env, capture_output=True, text=True)


def stub(tmp_path):
    tables = tmp_path / "tables"
    tables.mkdir()
    path = tmp_path / "densa"
    path.write_text(STUB.format(log=tmp_path / "densa.log", tables=tables))
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return path, tables


def test_runs_collects_fits_and_plots_each_sweep_of_a_figure(tmp_path):
    densa, tables = stub(tmp_path)
    fake_table(sweep_file("fig3", True), tables / "fig3_reduced.csv")
    r = run(tmp_path, "fig3", "--reduced", densa=densa)
    assert r.returncode == 0, r.stderr
    log = (tmp_path / "densa.log").read_text().splitlines()
    assert log[0].startswith("sweep ") and log[0].split()[1].endswith("fig3_reduced.toml")
    assert "--jobs 2 --threads 1" in log[0]
    assert log[1] == f"collect {tmp_path}/runs/fig3_reduced --out {tmp_path}/data/fig3_reduced.csv"
    for panel in ("fig3a", "fig3b", "fig3c"):
        for ext in ("png", "pdf"):
            assert (tmp_path / "figures" / f"{panel}.{ext}").is_file()
    assert '"fig3c"' in (tmp_path / "figures" / "fig3_reduced.json").read_text()
    assert (tmp_path / "data" / "timings.csv").read_text().startswith("fig3_reduced,")


def test_plot_only_needs_no_densa_and_fig4b_reads_the_thermo_copies(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    df = fake_table(sweep_file("fig4b", True), data / "fig4b_reduced.csv")
    for _, row in df.iterrows():
        fake_thermo(data / "fig4b_reduced" / row["dir"].split("/")[-1],
                    row["active.start_strain"], row["active.force"], row["active.persistence"],
                    row["active.fraction"])
    r = run(tmp_path, "fig4b", "--reduced", "--plot-only", densa=tmp_path / "none")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "figures" / "fig4b.png").is_file()


def test_slurm_submits_and_stops_and_bad_arguments_exit_with_2(tmp_path):
    densa, _ = stub(tmp_path)
    r = run(tmp_path, "fig2b", "--slurm", densa=densa)
    assert r.returncode == 0 and "--collect" in r.stdout
    assert (tmp_path / "densa.log").read_text().split()[-1] == "--slurm"
    assert run(tmp_path, "fig9", densa=densa).returncode == 2
    assert run(tmp_path, "fig2", "--frobnicate", densa=densa).returncode == 2
    missing = run(tmp_path, "fig2", densa=tmp_path / "none")
    assert missing.returncode == 2 and "no densa binary" in missing.stderr
    nothing = run(tmp_path, "fig1a", "--plot-only", densa=densa)
    assert nothing.returncode == 2 and "no table" in nothing.stderr
