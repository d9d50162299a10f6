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
# Why 40 seeds of t_end = 400: one N = 128 run's <p_x p_y> wanders by the
# +-0.023 of N independent directions with a memory of ~100 time units, so a
# steady window of ~300 gives 0.023 sqrt(2 x 100/300) = 0.019 per seed, and
# 0.019/sqrt(40) = 0.003 per case.  Longer runs do not help much (each seed
# loses ~100 to its transient; the error per CPU-hour is nearly the same) and
# the seeds carry the spread across initial conditions that one long run's
# block error does not see.  Larger N does not buy precision per CPU-hour
# either (config/workstation.yaml header: the cost per particle-time is flat
# from N = 128 up).  The paper's KD exponents read through eq:visc_sq predict
# +0.06 (pullers) and -0.11 (pushers) at Pe ~ 1 (config/config.yaml, decider),
# so the signs are decided at >= 20 sigma if the paper holds, and "not there
# at 2 sigma" means |<p_x p_y>| < 0.006.
# Pe: the packaged D0 table (src/fsd/data/d0/), like config/config.yaml.
# Cost: see `snakemake cost` (about 20 CPU hours; several days of a 2-core
# machine in parts: the jobs resume from their checkpoints).
description: "decider: pullers against pushers at phi = 0.4, Pe ~ 3, N = 128, 40 seeds of t = 400"
figures: [fig_pxpy]
reduce: {groups: 8}
scenes:
  decider:
    description: "pullers against pushers at phi = 0.4, Pe ~ 3 (header): <p_x p_y> and eta_r"
    model: fsd
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0.015]    # Pe ~ 3 with D0 ~ 5e-3 at phi = 0.4
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
            21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
    dt: 0.025
    t_end: 400.0           # 4 orientation memories
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 1000}
