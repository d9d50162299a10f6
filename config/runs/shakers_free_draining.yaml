# One run: 256 pulling shakers at phi = 0.2 in shear, free draining.
# python -m fsd run config/runs/shakers_free_draining.yaml
N: 256
phi: 0.2
squirmer: {B1: 0.0, B2: 0.2, C1: 0.0, tau_r: null}
shear_rate: 0.1
repulsion: {F0: 10.0, kappa: 100.0}
model: none
tolerance: 1.0e-3
integrator: euler
dt: 1.0e-3
t_end: 5.0
output: {frame_every: 100, series_every: 10, checkpoint_every: 1000}
seed: 1
