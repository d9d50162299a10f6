# Passive spheres over shear rate (issue 17, item 8): where, if anywhere, does
# the paper's passive Krieger-Dougherty fit (phi_m = 0.66 at alpha = 2.5) hold?
#   snakemake -j2 --directory RUNDIR --configfile config/passive_scan.yaml
#   snakemake cost --configfile config/passive_scan.yaml   # the estimate
# Run it in a directory of its own: its results/claims/ holds only the claim
# visc.phi_m_scan.  Its gamma-dot = 1 runs at phi = 0.1-0.4 are the default
# config's passive runs (same settings, t_end = 20), which can be copied in.
#
# Why: passive runs at phi = 0.4 and gamma-dot = 1 give eta_r = 5.20 +- 0.06
# at N = 128 and 5.19 +- 0.02 at N = 512 (t = 16, steady window t >= 4); the
# paper's KD fit gives 4.65 there and our default fit phi_m = 0.599.  Hard
# spheres with a short-range repulsion (F0 = 10, 1/kappa = 0.01) are not rate
# independent: the repulsion keeps the surfaces about (1/kappa) ln(F0/F_shear)
# apart, and the shear force 6 pi eta a^2 gamma-dot falls with gamma-dot, so
# the pairs sit farther apart (less lubrication, lower eta_r) at low
# gamma-dot, and the repulsive time 1/(F0 kappa) against 1/gamma-dot sets where.
# Result (2026-12-20, all 30 runs at 069ff90, archive/passive/): KD phi_m at
# alpha = 2.5 = 0.629, 0.639, 0.633, 0.617, 0.610, 0.581 (+- 0.001-0.004) at
# gamma-dot = 0.01, 0.03, 0.1, 0.3, 1, 3: the paper's 0.66 holds at no rate
# (0.021 +- 0.003 below it at best, gamma-dot = 0.03; 0.050 below at 1).
# eta_r at phi = 0.4 is 4.8-5.1 for gamma-dot <= 1 and 5.5 at 3 (KD of the
# paper: 4.65).  Claim visc.phi_m_scan: "not at steady state" (21 of 30 runs
# unsettled by fsd.analysis.steady; the short-window drift test, README).
# Run lengths: strain 8 (the steady window of the gamma-dot = 1 runs starts
# at strain ~4), at least t = 20, at most 800 (gamma-dot = 0.01).
description: "passive scan: N = 128, phi = 0.1-0.45, gamma-dot = 0.01-3, strain 8"
figures: [fig_passive_scan]
reduce: {groups: 8}
scenes:
  passive:
    description: "passive spheres over shear rate and phi (header)"
    model: fsd
    orientations: balanced  # as in config/config.yaml
    integrator: adaptive
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.1, 0.2, 0.3, 0.4, 0.45]
    cases: [{}]
    shear_rate: [0.01, 0.03, 0.1, 0.3, 1, 3]
    dt: 0.025
    t_end: {min: 20, strain: 8, max: 800}  # 20 at gamma-dot >= 0.4 (the default's), 800 at 0.01
    output: {frame_every: 4, series_every: 1, checkpoint_every: 200}
    resources: {mem_mb: 1000}
