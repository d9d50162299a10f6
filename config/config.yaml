# Default workflow configuration: every figure of the paper at reduced scale on
# one small (2-core) machine.  `snakemake -j2` uses it; see workflow/README.md.
#
# Model level and time step, per scene (measured, N = 128 unless noted, one
# thread, 2026-12-15; how to measure a cell: workflow/README.md, "Model level
# and time step"):
# - fsd + heun at dt = 0.025 (the paper's model, 80 solves per unit time) ran
#   t = 10 without failure in the stiffest cells of every scene: phi = 0.45 at
#   rest (B2 = +-0.2), phi = 0.4 at gamma-dot = 3, ABPs (B1 = 0.1) at
#   gamma-dot = 3, passive phi = 0.4; smallest gap -0.02 (the limit is -0.1);
#   1.3-1.7 s per unit of simulated time (3.7 s at N = 512).  But in a full
#   default run one cell (phi = 0.4, B2 = -0.2, gamma-dot = 3) overlapped at
#   t = 17.8 (gap -0.61) and stopped the workflow: a fixed step has no way back.
# - So every scene uses the adaptive integrator as "heun at dt_max = 0.025 with
#   a safety net": tolerance 0.1 leaves the error control all but off, and
#   gap_fraction 1.0 only shortens a step in which a close pair would close its
#   whole gap; a failed step is retried smaller.  On the cell that failed
#   (t = 20): 1615 steps (heun: 800), no retries, smallest gap -0.015, 57 s.
#   With tolerance 0.01 instead: 1916 steps, 310 retries, 72 s.
# - The cheaper levels are not cheaper here: without lubrication the stiff
#   repulsion (1/kappa = 0.01) needs the paper's dt = 0.001, and both `none`
#   and `farfield` with heun at dt = 0.025 overlap particles beyond the limit
#   within the first unit of time; `none` + euler at dt = 0.001 costs 0.6 s per
#   unit of time and has no hydrodynamic interactions at all (eta_r stays at
#   Einstein's 1 + 2.5 phi plus the active and contact parts).
# - Accuracy of heun at dt = 0.025 under fsd: within two standard errors of the
#   euler dt = 0.001 reference for eta_r, Phi_int and <p_x p_y> in the
#   reduced stability map (bench/stability_map.py, N = 64-128, short runs;
#   issue 6), at 12.5x fewer solves; the adaptive steps are never longer.
#   Medium map (N = 128, t_end = 16, bench/README.md): at phi = 0.1 fixed heun
#   at 0.025 and 0.05 is within two standard errors in every case; at
#   phi = 0.4 fixed heun at 0.025 overlaps at gamma-dot = 3, while this
#   adaptive setting stayed stable and within two standard errors in every
#   sheared case, at 81 (gamma-dot = 1) to 149 (gamma-dot = 3) solves per
#   unit time, 6.7-12.4x fewer than euler at 0.001.
#
# Initial orientations and seeds (measured 2026-12-15, N = 128, phi = 0.2,
# B2 = +-0.2, t_end = 20-200):
# - `orientations: balanced` (fsd.runs.packing): independent random
#   orientations give N = 128 an initial <p_x p_y> of order 0.02 (seed 1:
#   +0.031), which a weak shear hardly turns; with one seed per point it showed
#   up as the same <p_x p_y> ~ +0.03 for pullers and pushers at gamma-dot <= 0.1
#   and, through (3 B2/gamma-dot) <p_x p_y> phi, as pullers "shear-thinning"
#   and pushers "shear-thickening".  Balanced sets start at exactly 0.
# - Even so <p_x p_y> does not stay 0: shaker interactions turn the
#   orientations (at rest <p(t).p(0)> = 0.93 at t = 20, 0.5 at t = 100, 0.25 at
#   t = 200) and <p_x p_y> wanders to +-0.02-0.04 (seed 1: +0.019 for pullers,
#   -0.027 for pushers at t = 10-20; seed 2: -0.011 and +0.004), about the
#   sqrt(1/(15 N)) = 0.023 of N independent directions.  From one initial
#   state pullers and pushers drifted to opposite signs for both seeds (Stokes
#   flow is reversible and B2 -> -B2 reverses every active velocity, so apart
#   from the repulsion, which does not flip, pushers at rest retrace pullers
#   backwards in time): one seed gives "the paper's sign" or its reverse by
#   chance.  Hence two seeds per sheared point, averaged with an error that
#   includes the spread across seeds.
# - The shear response of <p_x p_y> within these runs is small: the sheared
#   run minus the rest run of the same seed (same initial state) is below 0.003
#   up to t = 50 at gamma-dot = 0.001-0.03; later the two decorrelate.  So the
#   sign of <p_x p_y> at 1 < Pe < 10 (paper fig:pxpy) is NOT resolved at this
#   scale: a +-0.003 error at N = 128 needs about 2 x 100 x (0.023/0.003)^2 =
#   12,000 time units per point (about 5 CPU-hours).
#
# Plan (2026-12-17): where the 3 hours go.  Costs from `snakemake cost`
# (src/fsd/data/cost/, CPU seconds per unit time measured 2026-12-17: 1.2-1.5
# at N = 128, 1.4-3.3x that at gamma-dot = 3, plus 3.3 s per job start); the
# table overestimates a quiet machine by up to 1.5x (its README).  This
# configuration: 4.5 CPU-hours of simulation by the table, 2.3 h on 2 cores,
# plus about 0.4 h of reductions and figures.  (Remeasured 2026-12-20, after
# the speed-ups of issue 18: 2.3 CPU-hours, 1.1 h on 2 cores; the decider's
# t = 400 runs took 424-429 CPU s each, 0.99x the new estimate.  The D0 runs
# added since, 2.0 CPU-hours: 4.3 CPU-hours, 2.1 h on 2 cores.)
# What this scale cannot decide, and was cut:
# - shear rates 0.001, 0.003 and 0.01 of the shakers.  D0 at phi = 0.4 is at
#   least 5e-3 (MSD of a t = 600 rest run; the t <= 20 runs gave 8e-4), so
#   they sit at Pe ~ 0.2-2, where the orientation memory is ~100 time units:
#   a t = 20 run is a transient from its initial state (sheared minus rest of
#   the same seed < 0.003 in <p_x p_y> up to t = 50), and the eq:visc_sq part
#   of eta_r, (3|B2|/gamma-dot) phi <p_x p_y>, carries the +-0.02 wander of
#   <p_x p_y> as +-4.8, +-1.6 and +-0.5 at phi = 0.4.
# - B2 = +-0.05: tau_a = 20 = the old t_end, a quarter of the signal at the
#   same noise.
# - the size scene is N = 128, 256 for pullers and pushers only (no ABPs):
#   at gamma-dot = 1e-3 and t = 20 its eta_r carries +-1.2 at phi = 0.1
#   (600 phi x 0.02); fig:eta-N is drawn, it decides nothing at this scale.
# What it decides, and where the time went:
# - the sheared shakers at gamma-dot = 0.1-3 (Pe ~ 20-600 with D0 ~ 5e-3),
#   t_end from the rule {min: 20, strain: 4, max: 40} (40 at gamma-dot = 0.1,
#   20 above; rest runs get the cap, 40): N1, N2 < 0 and eta_r -> passive at
#   high Pe, Phi/Phi_0, two seeds per point;
# - the decider (scene `decider`): pullers against pushers at phi = 0.4,
#   B2 = +-0.2, gamma-dot = 0.015 (Pe ~ 3 with D0 ~ 5e-3), four seeds of
#   t_end = 400 (4 orientation memories), 1.8 CPU-hours.  Expected error of
#   <p_x p_y> per case about 0.023 sqrt(2 x 100/300)/sqrt(4) = 0.009 (steady
#   window ~300 per seed), of the puller-minus-pusher difference 0.013, of
#   the eq:visc_sq part of eta_r 16 x that = 0.2.  The paper's KD exponents
#   at Pe ~ 1 (alpha = 3.3 pullers, 3.7 pushers, phi_m = 0.66: eta_r = 7.6
#   and 9.7 against 4.65 passive) read through eq:visc_sq give
#   <p_x p_y> = +0.06 and -0.11 at gamma-dot = 0.005, 3x that at 0.015 if
#   the excess held: a difference of 0.17 or more, >= 10 sigma here.  Its
#   points are drawn with the shaker families in fig:pxpy and fig:visc.
#   Their Pe, and every shaker's, comes from this configuration's own long
#   rest runs (scenes d0 and, until 2026-12-21, d0_scaling, the runs of config/d0.yaml: 9 runs
#   of t = 800-1600, 2.0 CPU-h by the cost table of 2026-12-20, which the
#   remeasured table left room for; rule d0_table, fig_d0).  Before they are
#   in: the packaged table (src/fsd/data/d0/) has phi = 0.4 pullers D0 =
#   5.2e-3 +- 0.5e-3, so Pe = 2.9 at gamma-dot = 0.015.
#   Points without a resolved row of their phi take D0 from their rest
#   partners (column D0_source says which; since 2026-12-20 the partners are
#   the d0 runs themselves).
# - the ABPs (t_end = 60, 0.4-4 tau_r), passive spheres (KD phi_m) as
#   before; the rest states (Phi_0 against phi, fig:phi-edi0) from scene d0
#   since 2026-12-20 (below).
#
# Revision 2026-12-20 (steady rule 2, fsd.analysis.steady.STEADY_RULE).  With
# the drift test recalibrated (bench/README.md), the runs above were judged
# again: of the 54 shaker rest runs of t = 20-40 (scenes shakers, shakers_rest)
# 41 had not ended their transient (MSER at its cap, half the run), 10 drifted
# and 3 settled; at rest tau_int is 15-70 and the transient ends at t = 40-245
# (the long rest runs of scene d0, 7 of 8 settled).  Of the sheared points at
# gamma-dot = 0.1 (t = 40) and 0.3 (t = 20), 23 of 32 runs were unsettled
# (10 transients, 13 drifts), against 7 of 32 at gamma-dot = 1 and 3 (t = 20,
# strain >= 20).  Any unsettled point holds back a whole claim, so:
# - the rest states of the shaker figures are the d0 scene's long runs
#   (rest_from: [d0]; one seed, t = 800-1500): the shakers' own rest runs and
#   the scene shakers_rest (extra phi at t = 20) are cut;
# - the sheared shakers run at least 10 strains (t_end rule {min: 20, strain:
#   10, max: 100}: 100 at gamma-dot = 0.1, 33.4 at 0.3, 20 above; the runs at
#   1 and 3 are unchanged).
# By the cost table this is 4.33 CPU-hours (the revision before: 4.47), 119 runs.
# Ran 2026-12-21 (README, "Verdicts of the default run"): 7 of the 8 rest
# states settle; the sheared runs settle in 9 of 16 at gamma-dot = 0.1, 5 of 16
# at 0.3, 25 of 32 at 1 and 3.  The orientations turn with the vorticity, so
# <p_x p_y> swings as sin(gamma-dot t) (amplitude 0.03-0.05; its dominant
# period is 5-6.7 at gamma-dot = 1 and 1.8-2.2 at 3, against 2 pi/gamma-dot =
# 6.3 and 2.1), and a window of one or two periods is a drift.
#
# Revision 2026-12-21.  The sheared shakers run 40 strains (t_end rule {min:
# 40, strain: 40, max: 400}: 400 at gamma-dot = 0.1, 133.4 at 0.3, 40 at 1
# and 3), about six periods of <p_x p_y>.  Measured (the 48 longer runs, made
# 2026-12-21 at c26ebb1): settled 14 of 16 at gamma-dot = 0.1 (before: 9),
# 15 of 16 at 0.3 (5), 16 of 16 at 1 (25 of 32 at 1 and 3 together); at 3,
# 13 of 16 at t = 20 and 15 of 16 at t = 40 (min: 40, the last 16 runs).
# Scene shakers_rest now holds seeds 2 and 3 of the rest run of pullers at
# phi = 0.1 (t = 1500; 0.47 CPU-hours by the cost table): its one seed
# drifts across its window (orientation memory 221), and that point held back
# the five claims of fig:phi-edi0 and the rest curves of fig_gr and
# fig_adf_shear; with three seeds it is judged as an ensemble.  d0_scaling
# (the tau_a check of D0, done: config/d0.yaml) is cut from the default.
# By the cost table: 6.01 CPU-hours, 120 runs; the archived runs took 4.56
# (measured / estimated = 0.76, `snakemake cost`): 2.3 h on 2 cores,
# and the code is faster than when the table was measured (issue 18).
rest_from: [d0, shakers_rest]  # the shaker figures' rest states: the long rest runs (header)
description: "default, reduced scale: N = 128 (size scene 128-256), fsd, adaptive heun dt <= 0.025, balanced orientations, the phi = 0.4 decider"
reduce: {groups: 8}
scenes:
  shakers:
    description: "tab:shakers, reduced: 4 phi, B2 = +-0.2, 4 shear rates (Pe >~ 8), 3 seeds; rest states from scene d0"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.1, 0.2, 0.3, 0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0.1, 0.3, 1, 3]   # lower rates cut; rest: scene d0 (header)
    seeds: [1, 2, 3]       # averaged per point, error across seeds; three: each point an ensemble
    dt: 0.025
    t_end: {min: 40, strain: 40, max: 400}  # 400 at gamma-dot = 0.1, 133.4 at 0.3, 40 at 1 and 3 (header)
    output: {frame_every: 4, series_every: 1, checkpoint_every: 200}
    resources: {mem_mb: 1000}  # runtime: from the cost table
  shakers_rest:
    description: "seeds 2 and 3 of the d0 rest run of pullers at phi = 0.1, whose one seed drifts (header)"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced
    integrator: adaptive
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.1]
    cases: [{B2: 0.2}]
    shear_rate: [0]
    seeds: [2, 3]          # with d0's seed 1: a point of three seeds, judged as an ensemble
    dt: 0.025
    t_end: {min: 200, tau_a: 160, tau_a_phi: 30, max: 2000}  # 1500, as d0 at phi = 0.1
    output: {frame_every: 40, series_every: 4, checkpoint_every: 400}
    resources: {mem_mb: 1000}
  abps:
    description: "tab:ABPs: five persistence lengths at phi = 0.1"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.1]
    cases:
      - {B1: 0.01, tau_r: 15.0}    # l_p = 0.1
      - {B1: 0.01, tau_r: 45.0}    # l_p = 0.3
      - {B1: 0.05, tau_r: 30.0}    # l_p = 1
      - {B1: 0.1, tau_r: 45.0}     # l_p = 3
      - {B1: 0.1, tau_r: 150.0}    # l_p = 10
    shear_rate: [0, 0.01, 0.1, 0.3, 1, 3]
    dt: 0.025
    t_end: 60.0
    output: {frame_every: 8, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 1000}
  passive:
    description: "passive spheres (activity off) for the Krieger-Dougherty fit"
    model: fsd
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128]
    phi: [0.1, 0.2, 0.3, 0.4]
    cases: [{}]
    shear_rate: [1]
    dt: 0.025
    t_end: 20.0
    output: {frame_every: 4, series_every: 1, checkpoint_every: 200}
    resources: {mem_mb: 1000}
  size:
    description: "fig:eta-N: size dependence at a small shear rate"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [128, 256]   # fig:eta-N drawn; it decides nothing at this scale (header)
    phi: [0.1]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0.001]
    dt: 0.025
    t_end: 20.0
    output: {frame_every: 4, series_every: 1, checkpoint_every: 200}
    resources: {mem_mb: 2000}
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
    seeds: [1, 2, 3, 4]    # the error includes the spread across seeds
    dt: 0.025
    t_end: 400.0           # 4 orientation memories
    output: {frame_every: 40, series_every: 1, checkpoint_every: 400}
    resources: {mem_mb: 1000}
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
