# CI configuration: the whole DAG (every figure) in a few minutes on 2 cores.
# Tiny systems (N = 16) and short runs: the figures are checked for existing,
# not for physics.  The model and integrator of the default config (fsd,
# adaptive heun at dt <= 0.025), so that CI runs the whole FSD path end to end.
description: "CI: N = 16, t_end = 3, fsd"
figures: [fig_snaps, fig_phi_edi0, fig_Pe_edi, fig_visc, fig_visc_phi10, fig_nsd, fig_pxpy,
          fig_ori, fig_map_ori, fig_gr, fig_adf_shear, fig_map_ori_r, fig_eta_N]
reduce: {groups: 4}
d0_from: [shakers]  # D0 (Pe) from the shakers' rest runs (fsd.analysis.d0)
scenes:
  shakers:
    description: "pullers and pushers, B2 = +-0.2"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [16]
    phi: [0.1, 0.4]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0, 1]
    seeds: [1]
    rest_seeds: [1, 2]   # two initial conditions at rest (the paper shows three)
    dt: 0.025
    t_end: 3.0
    output: {frame_every: 1, series_every: 1, checkpoint_every: 40}
    resources: {mem_mb: 500, runtime: 5}
  abps:
    description: "ABPs, l_p = 3"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [16]
    phi: [0.1]
    cases: [{B1: 0.1, tau_r: 45.0}]
    shear_rate: [0, 1]
    dt: 0.025
    t_end: 3.0
    output: {frame_every: 1, series_every: 1, checkpoint_every: 40}
    resources: {mem_mb: 500, runtime: 5}
  passive:
    description: "passive spheres for the Krieger-Dougherty fit"
    model: fsd
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [16]
    phi: [0.1, 0.3]
    cases: [{}]
    shear_rate: [1]
    dt: 0.025
    t_end: 3.0
    output: {frame_every: 1, series_every: 1, checkpoint_every: 40}
    resources: {mem_mb: 500, runtime: 5}
  size:
    description: "size dependence at a small shear rate"
    model: fsd
    repulsion: {F0: 10.0, kappa: 100.0, roughness: 0.0031622776601683794, k_n: 10000.0}  # the authors' contact law (docs/contact_law.md)
    orientations: balanced  # sets of eight: no initial <p>, <p_x p_y> (header)
    integrator: adaptive   # heun at dt_max, smaller steps only where needed (header)
    adaptive: {dt_max: 0.025, tolerance: 0.1, gap_fraction: 1.0}
    N: [16, 32]
    phi: [0.1]
    cases: [{B2: 0.2}]
    shear_rate: [0.01]
    dt: 0.025
    t_end: 3.0
    output: {frame_every: 1, series_every: 1, checkpoint_every: 40}
    resources: {mem_mb: 500, runtime: 5}
