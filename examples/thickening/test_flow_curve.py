"""flow_curve.py on synthetic tables with known answers."""
import math

import pandas as pd
import pytest

import flow_curve


def table(**extra):
    t = pd.DataFrame({
        "dir": ["a", "b", "c"],
        "status": ["done"] * 3,
        "system.phi": [0.56] * 3,
        "repulsion.force": [1.0, 0.1, 0.01],
        "sigma_xy_mean": [0.002, 0.004, 0.04],
        "eta_r_mean": [20.0, 40.0, 400.0],
        "eta_r_err": [1.0, 2.0, 20.0],
    })
    for k, v in extra.items():
        t[k] = v
    return t


def test_sigma_over_sigma0_is_six_pi_a_s_squared_sigma_over_f_r0():
    c = flow_curve.flow_curve(table())
    assert list(c["repulsion.force"]) == [1.0, 0.1, 0.01]  # ascending sigma/sigma_0
    assert c["sigma_over_sigma0"].tolist() == pytest.approx(
        [6 * math.pi * 0.002, 6 * math.pi * 0.04, 6 * math.pi * 4.0])
    big = flow_curve.flow_curve(table(), small_radius=2.0)
    assert big["sigma_over_sigma0"].iloc[0] == pytest.approx(4 * 6 * math.pi * 0.002)


def test_curves_are_told_apart_by_the_varied_state():
    t = pd.concat([table(**{"active.fraction": 0.0}), table(**{"active.fraction": 0.3})])
    c = flow_curve.flow_curve(t)
    assert flow_curve.state_columns(c) == ["system.phi", "active.fraction"]
    assert c["active.fraction"].tolist() == [0.0] * 3 + [0.3] * 3


def test_a_run_not_done_a_missing_column_or_no_repulsion_is_refused():
    t = table()
    t.loc[1, "status"] = "failed"
    with pytest.raises(ValueError, match="not done"):
        flow_curve.flow_curve(t)
    with pytest.raises(ValueError, match="sigma_xy_mean"):
        flow_curve.flow_curve(table().drop(columns="sigma_xy_mean"))
    t = table()
    t.loc[0, "repulsion.force"] = 0.0
    with pytest.raises(ValueError, match="sigma_0"):
        flow_curve.flow_curve(t)
    with pytest.raises(ValueError, match="critical_load"):
        flow_curve.flow_curve(table().drop(columns="repulsion.force"))


def test_the_critical_load_is_the_force_scale_of_a_table_without_the_repulsion():
    t = table().rename(columns={"repulsion.force": "contact.critical_load"})
    c = flow_curve.flow_curve(t)
    assert c["force_scale"].tolist() == [1.0, 0.1, 0.01]
    assert c["sigma_over_sigma0"].iloc[-1] == pytest.approx(6 * math.pi * 4.0)


def test_main_prints_each_run_and_draws_the_figure(tmp_path, capsys):
    f = tmp_path / "t.csv"
    table().to_csv(f, index=False)
    out = tmp_path / "fc.png"
    assert flow_curve.main([str(f), "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.count("sigma/sigma_0 = ") == 3
    assert out.stat().st_size > 0 and (tmp_path / "fc.pdf").exists()
    assert flow_curve.main([str(tmp_path / "missing.csv")]) == 2
