# The central low-Pe claim decided (issue 17, item 7): <p_x p_y> of pullers
# against pushers at phi = 0.4, B2 = +-0.2, gamma-dot = 0.015 (Pe ~ 3), to
# +-0.003 per case, the error including the spread across seeds.
#   snakemake -j2 --directory RUNDIR --configfile config/decider.yaml   # resumable
#   snakemake cost --configfile config/decider.yaml                   # the estimate
# Run it in a directory of its own (--directory, or a separate checkout): it
# writes results/claims/ with only fig_pxpy's claims, which would replace a
# default run's.  The scene is the default config's decider with more seeds, so
# the default run's four runs (results/runs/decider/, results/configs/decider/)
# can be copied into RUNDIR/results and are not run again.
#
# Why 24 (now 28) seeds of t_end = 400.  Measured (2026-12-18, the default run's
# decider, seeds 1-4, N = 128, fsd.analysis.tables.average_seeds): pullers
# <p_x p_y> = +0.0044 +- 0.0046, pushers -0.0290 +- 0.0063 (errors across the
# seeds; the single runs' block errors are 0.002-0.009), eta_r 7.25 +- 0.18
# and 9.42 +- 0.43; steady windows 206-392 after transients of 8-194.  So the
# error per case is 0.0046-0.0063 x sqrt(4/n) for n seeds: 0.0019-0.0026 at
# n = 24 (0.003 needs 10 and 18 seeds; 24 leave room for the uncertainty of
# a spread measured from four).  The prediction before the run was 0.019 per
# seed (N = 128: +-0.023 of independent directions, memory ~100, window
# ~300); the measured 0.009-0.013 per seed is below it.  Longer runs do not
# help much (each seed loses up to ~200 to its transient; the error per
# CPU-hour is nearly the same) and the seeds carry the spread across initial
# conditions that one long run's block error does not see.  Larger N does not
# buy precision per CPU-hour either (config/workstation.yaml header: the cost
# per particle-time is flat from N = 128 up).  The paper's KD exponents read
# through eq:visc_sq predict +0.06 (pullers) and -0.11 (pushers) at Pe ~ 1
# (config/config.yaml, decider), so "not there at 2 sigma" is |<p_x p_y>| <
# 0.005 at n = 24.
# Pe: the packaged D0 table (src/fsd/data/d0/), like config/config.yaml.
# Cost: see `snakemake cost` (5.8 CPU hours by the table of 2026-12-20; the
# runs took 353-429 CPU s each; 11 by the table of 2026-12-17; days of a 2-core machine in
# parts: the jobs resume from their checkpoints).
# Result (2026-12-20, all 24 seeds, archive/decider/, README): pushers
# -0.0213 +- 0.0029 (z = 7.4), pullers +0.0136 +- 0.0032 (z = 4.2), both
# reproduced and at steady state as ensembles; the spread per seed was
# 0.014-0.016, above the 0.009-0.013 of seeds 1-4, so pullers end just short
# of +-0.003 (about 27 seeds would reach it).  Seeds 25-28 are added for it
# (28 = 24 x (0.0032/0.003)^2, rounded up).  Result with 28 seeds (2026-12-20,
# seeds 25-28 at 366a598, 353-416 CPU s each): pushers -0.0218 +- 0.0027
# (z = 8.1), pullers +0.0146 +- 0.0028 (z = 5.2): both within +-0.003;
# eta_r 9.29 +- 0.14 and 7.67 +- 0.13; ensemble transients end at t = 61, 56.
description: "decider: pullers against pushers at phi = 0.4, Pe ~ 3, N = 128, 28 seeds of t = 400"
figures: [fig_pxpy]
reduce: {groups: 8}
scenes:
  decider:
    description: "pullers against pushers at phi = 0.4, Pe ~ 3 (header): <p_x p_y> and eta_r"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0.015]    # Pe ~ 3 with D0 ~ 5e-3 at phi = 0.4
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
            21, 22, 23, 24, 25, 26, 27, 28]
    dt: 0.025
    t_end: 400.0           # 4 orientation memories
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 1000}
