# CI configuration: the whole DAG (every figure) in a few minutes on 2 cores.
# Tiny systems (N = 16) and short runs: the figures are checked for existing,
# not for physics.  model: none (free draining) everywhere; the paper needs
# `fsd`, and each scene switches with its `model:` line when the FSD solve lands.
description: "CI: N = 16, t_end = 1.5, free draining"
figures: [fig_snaps, fig_phi_edi0, fig_Pe_edi, fig_visc, fig_visc_phi10, fig_nsd, fig_pxpy,
          fig_ori, fig_map_ori, fig_gr, fig_adf_shear, fig_map_ori_r, fig_eta_N]
reduce: {groups: 4}
scenes:
  shakers:
    description: "pullers and pushers, B2 = +-0.2"
    model: none          # paper: fsd
    N: [16]
    phi: [0.1, 0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0, 1]
    seeds: [1]
    rest_seeds: [1, 2]   # two initial conditions at rest (the paper shows three)
    dt: 1.0e-3
    t_end: 1.5
    output: {frame_every: 10, series_every: 2, checkpoint_every: 500}
    resources: {mem_mb: 500, runtime: 5}
  abps:
    description: "ABPs, l_p = 3"
    model: none          # paper: fsd
    N: [16]
    phi: [0.1]
    cases: [{B1: 0.1, tau_r: 45.0}]
    shear_rate: [0, 1]
    dt: 1.0e-3
    t_end: 1.5
    output: {frame_every: 10, series_every: 2, checkpoint_every: 500}
    resources: {mem_mb: 500, runtime: 5}
  passive:
    description: "passive spheres for the Krieger-Dougherty fit"
    model: none          # paper: fsd
    N: [16]
    phi: [0.1, 0.3]
    cases: [{}]
    shear_rate: [1]
    dt: 1.0e-3
    t_end: 1.5
    output: {frame_every: 10, series_every: 2, checkpoint_every: 500}
    resources: {mem_mb: 500, runtime: 5}
  size:
    description: "size dependence at a small shear rate"
    model: none          # paper: fsd
    N: [16, 32]
    phi: [0.1]
    cases: [{B2: 0.2}]
    shear_rate: [0.01]
    dt: 1.0e-3
    t_end: 1.5
    output: {frame_every: 10, series_every: 2, checkpoint_every: 500}
    resources: {mem_mb: 500, runtime: 5}
