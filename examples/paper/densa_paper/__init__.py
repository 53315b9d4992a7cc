"""Fits and plots of densa's sweeps in the layout of Bhowmik's paper (docs/paper.md).

Each module holds one analysis: `divergence` (phi_J, F_a^m(phi), eta_r^m(phi)),
`scan_minimum` (the minimum of a scan), `collapse` (the T_eff exponent k), `constitutive`
(mu^x Theta_s = gamma F(J)); `table` reads a collected CSV, `sweepfile` a sweep file,
`panels` maps each panel of the paper to its sweep, its plot and its fits.
"""
