"""Tables in the layout of `densa collect`, made from a model with known answers (test input,
not results): the state points of a sweep file, each quantity a smooth function of its
parameters with 3 % noise and 5 % error bars.

The model: eta_r of the passive suspension diverges as 0.6 (phi_J - phi)^-2 with phi_J = 0.585
(mu_p = 1) or 0.645 (mu_p = 0). Activity lowers it towards a minimum eta_m(phi) =
0.02 (0.636 - phi)^-2.64 at F_a^m(phi) = 0.01 (0.636 - phi)^-2.04 (tau_p = 1), with eta_r a
function of F_a^4 tau_p, mixed geometrically with the passive value by C_a. mu, J and Theta_s
obey mu^1.65 Theta_s = gamma F(J), gamma = 2 passive and 1 active.
"""
import math

import numpy as np
import pandas as pd

from densa_paper.sweepfile import read_sweep

QUANTITIES = ["eta_r", "eta_r_contact", "eta_r_hydro", "sigma_xy", "pressure", "mu", "J", "z",
              "n_fc", "theta_s", "xi"]
PHI_J_ACTIVE = 0.636
ALPHA, BETA = 2.04, 2.64
X, RATIO = 1.65, 2.0


def master_j(j):
    return 0.4 * j ** 0.6 / (1.0 + (j / 0.01) ** 0.3)


def passive_eta(phi, mu_p):
    phi_j = 0.585 if mu_p > 0 else 0.645
    return 0.6 * (phi_j - phi) ** -2.0 if phi < phi_j - 0.004 else 5.0e4


def model(c):
    phi, mu_p = c["system.phi"], c["contact.friction"]
    ca, fa, tau = c["active.fraction"], c["active.force"], c["active.persistence"]
    passive = passive_eta(phi, mu_p)
    if ca == 0 or fa == 0:
        eta = passive
    else:
        gap = max(PHI_J_ACTIVE - phi, 0.004)
        fm, em = 0.01 * gap ** -ALPHA, 0.02 * gap ** -BETA
        u = math.log10(fa ** 4 * tau / fm ** 4) / 4
        active = min(em * math.exp(1.5 * u ** 2), max(passive, em))
        eta = passive ** (1 - ca) * active ** ca
    active_state = ca > 0 and fa > 0
    mu = 0.3 + 0.2 * (1.0 + 0.5 * ca * fa ** 0.3) * (1.0 + 0.3 * math.log10(1e4 / eta))
    j = mu / eta * 1e-2
    gamma = 1.0 if active_state else RATIO
    theta = gamma * master_j(j) / mu ** X
    ratio = eta / passive
    values = {"eta_r": eta, "eta_r_contact": 0.9 * eta, "eta_r_hydro": 0.1 * eta + 5.0,
              "sigma_xy": 1e-4 * eta, "pressure": 1e-4 / j, "mu": mu, "J": j,
              "n_fc": 3.0 * ratio ** 0.3 if mu_p > 0 else 0.0, "xi": 5.0 * ratio ** 0.5,
              "theta_s": theta}
    values["z"] = values["n_fc"] + 0.5
    return values


def fake_table(sweep_path, path, rng=None, failed=0):
    """Write the per-run table of a sweep file; the last `failed` runs failed (empty cells)."""
    rng = rng or np.random.default_rng(0)
    sweep = read_sweep(sweep_path)
    shared = sweep.shared_config()
    varied = list(dict.fromkeys(k for p in sweep.state_points() for k in p))
    rows = []
    for i, run in enumerate(sweep.runs()):
        c = {"active.start_strain": 0.0, **shared, **run}
        name = "_".join(f"{k.split('.')[-1]}{run[k]:g}" for k in varied) + f"_s{run['system.seed']}"
        row = {"dir": f"runs/{sweep_path.stem}/{name}"}
        row.update({k: run[k] for k in varied})
        row.update({"seed": run["system.seed"], "status": "done", "exit_code": math.nan,
                    "strain": c["shear.strain"]})
        for q, v in model(c).items():
            noisy = v * math.exp(0.03 * rng.standard_normal())
            row[f"{q}_mean"], row[f"{q}_err"] = noisy, 0.05 * abs(noisy) if v else 0.0
        rows.append(row)
    df = pd.DataFrame(rows)
    for r in range(len(df) - failed, len(df)):
        df.loc[r, ["status", "exit_code"]] = ["failed", 3]
        for q in QUANTITIES:
            df.loc[r, [f"{q}_mean", f"{q}_err"]] = np.nan
    df.to_csv(path, index=False)
    return df


def fake_thermo(run_dir, start, force, tau, fraction):
    """thermo.csv of a Fig. 4(b) run: jams by strain 0.7, unjams after `start` if F_a > 5."""
    strain = np.round(np.arange(0.01, 3.001, 0.01), 2)
    jammed = 100.0 * np.exp(np.minimum(strain, 0.7) / 0.7 * math.log(500.0))
    on = fraction > 0 and force > 0
    if on and start == 0:
        eta = np.full_like(strain, 200.0)
    elif on and force > 5:
        eta = np.where(strain < start, jammed, 130.0 + 0 * strain)
    else:
        eta = jammed
    rng = np.random.default_rng(int(100 * force + 10 * tau))
    eta = eta * np.exp(0.1 * rng.standard_normal(len(strain)))
    run_dir.mkdir(parents=True, exist_ok=True)
    pd.DataFrame({"strain": strain, "time": strain / 1e-3, "eta_r": eta}).to_csv(
        run_dir / "thermo.csv", index=False)
