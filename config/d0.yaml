# D0 of the shakers at the default scale: long rest runs whose MSD is linear and
# whose orientations have decorrelated (fsd.analysis.d0).  Their table is the one
# packaged with fsd (src/fsd/data/d0/d0.csv), the Pe of configurations without
# D0 runs of their own; config/config.yaml has these same scenes (its runs
# and these are the same runs, shared through the run archive):
#   snakemake -j2 --configfile config/d0.yaml fig_d0        # runs, results/tables/d0.csv
#   cp results/tables/d0.csv src/fsd/data/d0/d0.csv         # and update its README
#   snakemake cost --configfile config/d0.yaml              # the estimate
#
# Time scales (N = 128, phi = 0.4, B2 = 0.2, one run to t = 560, 2026-12-17):
# C_p(tau) = <p(t+tau).p(t)> = 0.69, 0.39, 0.24, 0.14 at tau = 50, 100, 150, 200
# (1/e at tau_p = 106); MSD/6tau = 3.3e-3, 4.2e-3, 4.6e-3, 4.8e-3 at the same
# lags; D0 = 5.2e-3 +- 0.5e-3 over lags 106-241.  At phi = 0.2 C_p = 0.5 at
# tau = 100 (config/config.yaml header), so tau_p ~ 150 and the fit window
# [tau_p, 2 tau_p] needs a steady window of 4 tau_p ~ 600 after a transient of
# ~100: t_end = 160 tau_a = 800 for |B2| = 0.2.
# Measured (2026-12-20, all nine runs, 1.68 CPU hours, archive/d0*/): resolved
# at phi = 0.2 (pullers), 0.3, 0.4 and for the tau_a check (ratio 1.021 +-
# 0.086); not at phi = 0.1 (tau_p = 228-282, fit window under a factor 2)
# nor for pushers at 0.2 (MSD slopes of the halves differ).  The memory grows
# as phi falls (tau_p phi/tau_a = 5-11 over phi = 0.1-0.4), so the rule has a
# term tau_a_phi = 30: t_end >= 30 tau_a/phi = 1500 at phi = 0.1, below 800
# elsewhere.  The phi = 0.1 runs at t = 1500 (2026-12-20, 882 and 955 CPU s)
# are resolved: D0 = 12.3 +- 0.4 and 10.1 +- 0.7 (1e-3); rows and notes in
# src/fsd/data/d0/README.md.
# B2 = 0.1 at phi = 0.4 checks the tau_a scaling D0 ~ |B2| that the paper
# config's B2 = +-0.05, +-0.1 rely on (fsd.analysis.d0.tau_a_scaling): t_end
# = 160 tau_a = 1600.
description: "D0 of the shakers: long rest runs, N = 128, phi = 0.1-0.4, B2 = +-0.2 (and 0.1 at phi = 0.4)"
figures: []
reduce: {groups: 8}
scenes:
  d0:
    description: "long rest runs of shakers for D0 (fsd.analysis.d0)"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced
    integrator: adaptive
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.1, 0.2, 0.3, 0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0]
    seeds: [1]
    dt: 0.025
    t_end: {min: 200, tau_a: 160, tau_a_phi: 30, max: 2000}  # 800 at |B2| = 0.2; 1500 at phi = 0.1 (header)
    output: {frame_every: 40, series_every: 4, checkpoint_every: 400}
    resources: {mem_mb: 1000}
  d0_scaling:
    description: "B2 = 0.1 at phi = 0.4: the tau_a scaling of D0 (header)"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced
    integrator: adaptive
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.4]
    cases: [{B2: 0.1}]
    shear_rate: [0]
    seeds: [1]
    dt: 0.025
    t_end: {min: 200, tau_a: 160, max: 2000}  # 1600 at |B2| = 0.1
    output: {frame_every: 40, series_every: 4, checkpoint_every: 400}
    resources: {mem_mb: 1000}
