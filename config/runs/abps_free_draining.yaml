# One run: 256 active Brownian particles (neutral squirmers) at phi = 0.1 in shear.
N: 256
phi: 0.1
squirmer: {B1: 1.5, B2: 0.0, C1: 0.0, tau_r: 1.0}
shear_rate: 1.0
model: none
dt: 1.0e-3
t_end: 5.0
output: {frame_every: 100, series_every: 10}
seed: 2
