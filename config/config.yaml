# Default workflow configuration: every figure of the paper at reduced scale on
# one small (2-core) machine.  `snakemake -j2` uses it; see workflow/README.md.
#
# Model level: `model: none` (free draining) in every scene, because that is
# the only level implemented in this version.  The paper needs `fsd`; each
# scene switches with its one `model:` line when the FSD solve lands (then N,
# t_end and dt must be re-chosen from the measured cost and errors of that level).
# Scale choices (N = 128, t_end of 4 tau_a for B2 = 0.2 shakers and 0.4 tau_r for
# the slowest ABPs) are set by run time, not yet by measured errors.
description: "default, reduced scale: N = 128 (size scene 128-512), free draining"
reduce: {groups: 8}
scenes:
  shakers:
    description: "tab:shakers, reduced: 4 phi, B2 = +-0.05 and +-0.2, 6 shear rates"
    model: none            # paper: fsd
    N: [128]
    phi: [0.1, 0.2, 0.3, 0.4]
    cases: [{B2: 0.05}, {B2: -0.05}, {B2: 0.2}, {B2: -0.2}]
    shear_rate: [0, 0.01, 0.1, 0.3, 1, 3]
    seeds: [1]
    rest_seeds: [1, 2, 3]  # three initial conditions at rest (fig:phi-edi0)
    dt: 1.0e-3
    t_end: 20.0
    output: {frame_every: 100, series_every: 10, checkpoint_every: 5000}
    resources: {mem_mb: 1000, runtime: 30}
  shakers_rest:
    description: "tab:shakers last row: extra phi without shear"
    model: none            # paper: fsd
    N: [128]
    phi: [0.05, 0.15, 0.25, 0.35, 0.45]
    cases: [{B2: 0.2}, {B2: -0.2}]
    shear_rate: [0]
    rest_seeds: [1, 2, 3]
    dt: 1.0e-3
    t_end: 20.0
    output: {frame_every: 100, series_every: 10, checkpoint_every: 5000}
    resources: {mem_mb: 1000, runtime: 30}
  abps:
    description: "tab:ABPs: five persistence lengths at phi = 0.1"
    model: none            # paper: fsd
    N: [128]
    phi: [0.1]
    cases:
      - {B1: 0.01, tau_r: 15.0}    # l_p = 0.1
      - {B1: 0.01, tau_r: 45.0}    # l_p = 0.3
      - {B1: 0.05, tau_r: 30.0}    # l_p = 1
      - {B1: 0.1, tau_r: 45.0}     # l_p = 3
      - {B1: 0.1, tau_r: 150.0}    # l_p = 10
    shear_rate: [0, 0.01, 0.1, 0.3, 1, 3]
    dt: 1.0e-3
    t_end: 60.0
    output: {frame_every: 200, series_every: 10, checkpoint_every: 5000}
    resources: {mem_mb: 1000, runtime: 60}
  passive:
    description: "passive spheres (activity off) for the Krieger-Dougherty fit"
    model: none            # paper: fsd
    N: [128]
    phi: [0.1, 0.2, 0.3, 0.4]
    cases: [{}]
    shear_rate: [1]
    dt: 1.0e-3
    t_end: 20.0
    output: {frame_every: 100, series_every: 10, checkpoint_every: 5000}
    resources: {mem_mb: 1000, runtime: 30}
  size:
    description: "fig:eta-N: size dependence at a small shear rate"
    model: none            # paper: fsd
    N: [128, 256, 512]
    phi: [0.1]
    cases: [{B2: 0.2}, {B2: -0.2}, {B1: 0.1, tau_r: 150.0}]
    shear_rate: [0.001]
    dt: 1.0e-3
    t_end: 20.0
    output: {frame_every: 100, series_every: 10, checkpoint_every: 5000}
    resources: {mem_mb: 2000, runtime: 60}
