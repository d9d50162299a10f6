# Workstation configuration: the low-Pe claims of the paper on one machine of
# 16 cores in at most 24 hours.
#   snakemake --cores 16 --resources mem_mb=48000 --configfile config/workstation.yaml
#   snakemake cost --cores 16 --configfile config/workstation.yaml   # the estimate
# Model, integrator and initial orientations as in config/config.yaml (its
# header has the measurements).
#
# Cost (`snakemake cost`, src/fsd/data/cost/, measured 2026-12-17; high by up
# to 1.5x on a quiet machine): 272 CPU-hours of simulation, 17 h on 16 cores
# (one run per core), longest job 5.3 h (size, N = 1024); plus the reductions.
# By the table remeasured 2026-12-20 (after issue 18's speed-ups): 121
# CPU-hours, 7.6 h on 16 cores, longest job 2.4 h: room for twice the seeds
# within the 24 hours, not yet used.
#
# N = 256 everywhere but fig:eta-N.  Measured cost per particle and unit time
# (one thread): N = 16: 41/20 ms (phi = 0.1/0.4), 64: 11/19, 128: 9.4/11.8,
# 256: 6.9/11.7, 512: 8.4/13.3, 1024: 7.5/13.1.  From N = 128 up the cost of a
# particle-time is flat within the noise (N = 256 lowest), and the error of a
# mean over particles and time goes as 1/sqrt(N T), so N does not buy
# precision; what it buys is shorter runs for the same precision (less of each
# run lost to its transient) and independent seeds per core.  N = 256 runs
# 2000 time units in 1-2 hours, so four seeds per point run side by side.
#
# Time scales (N = 128, B2 = 0.2): orientation memory ~100 (<p(t).p(0)> =
# 0.49 at t = 100 at phi = 0.2, similar at 0.4); D0 >= 5e-3 at phi = 0.4 (MSD
# of a t = 600 rest run still rising at a lag of 200), so Pe = 1 is
# gamma-dot ~ 5e-3 there.  The frozen fluctuation of <p_x p_y> is +-0.023 at
# N = 128, +-0.023 sqrt(128/N) at N, and averages out as sqrt(2 x 100/T) over
# a steady window T (12,000 time units per point for +-0.003 at N = 128).
# Run lengths: t_end = min(max(200, 20/gamma-dot), 2000) for the shakers
# (the cap decides below gamma-dot = 0.01; rest runs get the cap, which D0
# needs), 4 tau_r for the ABPs (cap 1000).
#
# Expected errors of the claims (four seeds of N = 256 per point; windows
# after ~200 of transient):
# - sign of <p_x p_y> at Pe ~ 1-3 (gamma-dot = 0.005, 0.015 at phi = 0.4; the
#   same rates at phi = 0.1-0.3): per run 0.023 sqrt(128/256) sqrt(200/1800)
#   = 0.0054 at T = 2000 (0.0069 at 0.015, T = 1333), per point with four
#   seeds 0.0027 (0.0035), pullers minus pushers 0.004 (0.005).  The paper's
#   KD exponents read through eq:visc_sq (config/config.yaml, decider) give
#   +0.06 / -0.11 at phi = 0.4 and +0.016 / -0.025 at phi = 0.2 at Pe ~ 1:
#   >= 5 sigma at phi = 0.2, >= 20 sigma at phi = 0.4.
# - shear thinning at phi = 0.2 and 0.4: eta_r at Pe ~ 1 (gamma-dot = 0.005)
#   against Pe >~ 100; the eq:visc_sq part of eta_r carries
#   (3|B2|/gamma-dot) phi x 0.0027 = 0.13 at phi = 0.4 and 0.065 at 0.2
#   (plus the passive part, +-0.02-0.06 at N = 128-512), against the paper's
#   excess of 3.0-5.1 (phi = 0.4) and 0.4-0.6 (phi = 0.2) over passive.
# - alpha at Pe ~ 1: a KD fit of eta_r at phi = 0.1-0.4 with phi_m from the
#   passive scene; the errors above give alpha to about +-0.05 at phi_m fixed,
#   the paper's 3.3 and 3.7 are 8 sigma apart.  Which shear rate is Pe ~ 1 at
#   phi = 0.1-0.3 comes from the D0 of the rest runs (t = 2000 at the cap;
#   d0_from: [shakers], fsd.analysis.d0 checks that they resolve it).
# - the nematic peak (fig:ori b): nematic order lambda of shakers at nine
#   shear rates from Pe ~ 0.4 to 600; lambda of N random directions is
#   ~1/sqrt(N) = 0.06 at N = 256 and each point averages four seeds of
#   200-2000 time units, so a peak higher than ~0.02 above its neighbours is
#   resolved (the error of lambda per point is below 0.01).
# Left at the default's scale: ABPs (5 persistence lengths, phi = 0.1),
# passive spheres (five phi, KD phi_m), the extra rest volume fractions.
description: "workstation: N = 256 (size 256-1024), 16 cores, <= 24 h; the low-Pe claims"
reduce: {groups: 8}
d0_from: [shakers]  # D0 (Pe) from the shakers' rest runs (fsd.analysis.d0)
scenes:
  shakers:
    description: "tab:shakers at B2 = +-0.2: 4 phi, 9 shear rates (Pe ~ 0.4-600), 4 seeds"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [256]
    phi: [0.1, 0.2, 0.3, 0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0, 0.002, 0.005, 0.015, 0.05, 0.1, 0.3, 1, 3]
    seeds: [1, 2, 3, 4]       # averaged per point, error across seeds
    rest_seeds: [1, 2, 3, 4]
    dt: 0.025
    t_end: {min: 200, strain: 20, max: 2000}  # header
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 2000}  # runtime: from the cost table
  shakers_rest:
    description: "tab:shakers last row: extra phi without shear"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [256]
    phi: [0.05, 0.15, 0.25, 0.35, 0.45]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0]
    rest_seeds: [1, 2, 3]
    dt: 0.025
    t_end: 200.0
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 2000}
  abps:
    description: "tab:ABPs: five persistence lengths at phi = 0.1"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [256]
    phi: [0.1]
    cases:
      - {B1: 0.01, tau_r: 15.0}    # l_p = 0.1
      - {B1: 0.01, tau_r: 45.0}    # l_p = 0.3
      - {B1: 0.05, tau_r: 30.0}    # l_p = 1
      - {B1: 0.1, tau_r: 45.0}     # l_p = 3
      - {B1: 0.1, tau_r: 150.0}    # l_p = 10
    shear_rate: [0, 0.01, 0.1, 0.3, 1, 3]
    dt: 0.025
    t_end: {min: 100, strain: 20, tau_r: 4, max: 1000}  # 4 tau_r
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 2000}
  passive:
    description: "passive spheres (activity off) for the Krieger-Dougherty fit"
    model: fsd
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [256]
    phi: [0.1, 0.2, 0.3, 0.4, 0.45]
    cases: [{}]
    shear_rate: [1]
    dt: 0.025
    t_end: 100.0
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 2000}
  size:
    description: "fig:eta-N: size dependence at a small shear rate"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [256, 512, 1024]
    phi: [0.1]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0.001]
    dt: 0.025
    t_end: 2000.0  # eta_r error ~ 600 phi x 0.023 sqrt(128/N) sqrt(200/1800): 0.16 at N = 1024
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 4000}
