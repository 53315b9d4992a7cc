"""The sweep files of examples/paper/sweeps: valid keys, paired full and reduced versions, and
reduced versions this 2-core machine finishes in well under an hour."""
import math
import re
from pathlib import Path

import pytest

from densa_paper.cli import PARTICLE_STEPS_PER_SECOND
from densa_paper.panels import PANELS, SWEEPS_DIR, sweep_file, sweeps
from densa_paper.sweepfile import expand, read_sweep

REPO = Path(__file__).resolve().parents[3]
REDUCTIONS = {"shear.strain", "analysis.steady_start"}   # what a reduced file may also change


def readme_config_keys():
    """Every key of README's configuration table (its first column)."""
    keys = set()
    for line in (REPO / "README.md").read_text().splitlines():
        cell = line.split("|")[1] if line.startswith("| `") else ""
        keys.update(re.findall(r"`([a-z_]+\.[a-z_]+)`", cell))
    return keys


@pytest.fixture(scope="module")
def config_keys():
    keys = readme_config_keys()
    assert {"system.phi", "active.force", "output.vtk_every"} <= keys
    return keys


@pytest.mark.parametrize("name", sweeps())
def test_each_sweep_has_a_full_and_a_reduced_file_on_the_passive_base(name):
    for reduced in (False, True):
        s = read_sweep(sweep_file(name, reduced))
        assert s.base == (REPO / "examples" / "passive.toml").resolve()
        assert s.state_points()


@pytest.mark.parametrize("path", sorted(SWEEPS_DIR.glob("*.toml")), ids=lambda p: p.stem)
def test_every_key_is_a_config_key_and_every_point_sets_the_same_keys(path, config_keys):
    s = read_sweep(path)
    used = set(s.fixed) | set(s.grid) | {k for p in s.points for k in p}
    assert used <= config_keys, used - config_keys
    assert len({tuple(sorted(p)) for p in s.points}) <= 1
    assert not (set(s.fixed) & ({k for p in s.points for k in p} | set(s.grid)))


@pytest.mark.parametrize("path", sorted(SWEEPS_DIR.glob("*.toml")), ids=lambda p: p.stem)
def test_every_run_passes_the_config_checks_of_the_engine(path):
    """The checks of engine/simulation.cpp that a grid could break: C_a in [0, 1], tau_p > 0,
    and an active sphere moving less than half a small radius per step at dt = 2e-3."""
    s = read_sweep(path)
    shared = s.shared_config()
    for run in s.runs():
        c = {**shared, **run}
        fa, ca = c.get("active.force", 0.0), c.get("active.fraction", 0.0)
        assert 0.0 <= ca <= 1.0 and c.get("active.persistence", 1.0) > 0 and fa >= 0
        speed = fa / (6 * math.pi * c["fluid.viscosity"] * 1.0) if ca > 0 else 0.0
        assert speed * 2e-3 < 0.5


@pytest.mark.parametrize("name", sweeps())
def test_reduced_files_keep_n_1000_strain_2_and_finish_within_40_minutes(name):
    s = read_sweep(sweep_file(name, reduced=True))
    shared = s.shared_config()
    assert shared["system.n"] == 1000 and shared["shear.strain"] >= 2.0
    assert shared["analysis.steady_start"] < shared["shear.strain"]
    minutes = s.particle_steps() / (2 * PARTICLE_STEPS_PER_SECOND) / 60
    assert minutes <= 40, f"{name}: ~{minutes:.0f} min with two one-thread processes"


@pytest.mark.parametrize("name", sweeps())
def test_full_and_reduced_differ_only_in_grids_strain_and_seeds(name):
    full, reduced = read_sweep(sweep_file(name)), read_sweep(sweep_file(name, True))
    strip = {k: v for k, v in full.fixed.items() if k not in REDUCTIONS}
    assert strip == {k: v for k, v in reduced.fixed.items() if k not in REDUCTIONS}
    assert set(full.grid) == set(reduced.grid)
    assert {k for p in full.points for k in p} == {k for p in reduced.points for k in p}
    assert len(full.runs()) > len(reduced.runs()) or full.replicas > reduced.replicas
    assert full.fixed["shear.strain"] >= reduced.fixed["shear.strain"]


def test_every_panel_names_an_existing_sweep():
    for p in PANELS.values():
        assert sweep_file(p.sweep).is_file() and sweep_file(p.sweep, True).is_file()


def test_ranges_expand_inclusively_and_log_ranges_geometrically():
    assert expand({"from": 0.5, "to": 0.58, "step": 0.01}) == [
        0.5, 0.51, 0.52, 0.53, 0.54, 0.55, 0.56, 0.57, 0.58]
    logs = expand({"from": 0.1, "to": 10.0, "num": 5, "log": True})
    assert logs == pytest.approx([0.1, 0.316227766, 1.0, 3.16227766, 10.0])
    with pytest.raises(ValueError, match="a list or a range"):
        expand(3.0)
