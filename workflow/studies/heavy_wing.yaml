# A parameter study: the paper's airfoil with twice the mass ratio mu = m / (pi rho b^2) (a wing
# twice as heavy, or flight at half the air density). Built under results/studies/heavy_wing/
# by `snakemake -j2`, or alone by `snakemake -j2 heavy_wing`. Any key of the paper's config can
# be overridden; the paper's rules and figure functions build it.
description: The Edwards airfoil at mass ratio 80 instead of 40, open- and closed-loop boundaries and cost map.
base: airfoil
products: [boundaries, cost_grid]
overrides:
  airfoil:
    mu: 80.0
  open_loop:
    airfoil:
      a_e: {start: -0.6, stop: 0.2, num: 41}
      U_max: 20.0
  closed_loop:
    U_des: [6.0]
    a_e: {start: -0.6, stop: 0.2, num: 41}
    U_max: 20.0
  cost_grid:
    airfoil:
      a_e: {start: -0.6, stop: 0.2, num: 41}
      U_des: {start: 1.0, stop: 14.0, num: 53}
      chunks: 1  # a 41 x 53 grid is 0.2 s of work; a big one splits into `chunks` jobs
