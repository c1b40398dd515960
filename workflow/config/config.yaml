# Configuration of the aeroservo pipeline: the numbers that define the paper's cases.
# Validated against workflow/schemas/config.schema.yaml at start-up (unknown keys are errors).
# Lengths in semichords b from mid-chord (aft positive), frequencies in rad/s, airspeeds as
# U/(b omega_h).

# The Stanford three-DOF section of Edwards, as tabulated by Karpel, NASA CR-3482 (1981), Table 1.
# x_beta (whose sign is uncertain) and the modelling choices come from `assumptions` below.
airfoil:
  mu: 40.0
  a: -0.4
  c: 0.6
  x_alpha: 0.2
  r_alpha_sq: 0.25
  r_beta_sq: 0.00625
  omega_h: 50.0
  omega_alpha: 100.0
  omega_beta: 300.0

# The four-DOF aircraft of the paper's Fig. 1 (x_tail and body_gyration stated in the paper).
aircraft:
  x_bar: 5.0
  x_tail: 10.0
  body_gyration: 10.0

# Fig. 1, the model schematic: the paper's drawing shows a tail, drawn (and tabulated in
# fig01_geometry.csv) at this semichord ratio b_t/b [-]; every analysed case sets its own.
schematic:
  tail_ratio: 1.0

# Every choice the paper does not state, in one place. `value` is what the pipeline uses; `field`
# says where it goes (airfoil.* and aircraft.* are model fields; each is fixed by the code,
# aeroservo.pipeline.cases.ASSUMPTION_FIELDS, and checked at start-up); the rest documents it.
assumptions:
  x_beta:
    value: -0.025
    alternatives: [0.025]
    field: airfoil.x_beta
    range: {min: -0.05, max: 0.05, source: "both printed signs of Karpel's |x_beta| = 0.025, to twice its size (paper/model.md §16.1)"}
    source: "Karpel, NASA CR-3482 (1981), Table 1 lists x_beta = -0.025; one secondary source prints +0.025."
    confidence: medium
  stiffness_convention:
    value: fixed_stiffness
    alternatives: [fixed_frequency]
    field: airfoil.stiffness_convention
    source: "Paper: mass properties fixed about mid-chord as a_e moves. Only a fixed K_alpha makes the open-loop flutter speed rise as a_e moves aft from -0.4, which the paper's Fig. 7 narrative requires (paper/model.md §16.2)."
    confidence: medium
  actuator_damping:
    value: 0.7
    alternatives: [0.3, 1.0]
    field: airfoil.actuator_damping
    range: {min: 0.3, max: 1.0, source: "the alternatives considered: lightly damped 0.3 to critically damped 1.0 (Eq. 5 fixes only the 300 rad/s frequency)"}
    source: "Not stated; Eq. 5 only fixes the 300 rad/s frequency. Must be > 0 so that open-loop actuator poles are off the imaginary axis; it barely changes the LQR cost (paper/model.md §16.3)."
    confidence: low
  time_unit:
    value: seconds
    alternatives: [omega_h]
    field: time_unit
    source: "The paper gives alpha_e_dot(0) in rad/s and uses F_s < 0 as stability, which only works with eigenvalues in 1/s (paper/model.md §12)."
    confidence: high
  lag_realisation:
    value: minimal
    alternatives: [roger]
    field: airfoil.lag_realisation
    source: "Paper uses Roger's form (Eq. 4); a single upwash Q drives every circulatory load, so two lag states per surface give the same aeroelastic poles; Roger's adds uncontrollable/unobservable poles at -b_i U/b (exactly repeated, derivative zero in the sensitivities). Same law at U_des, but X0's zero lag states mean a different start and the fixed gain acts differently off design (paper/model.md §6, §16.5)."
    confidence: high
  wagner_approximation:
    value: jones
    alternatives: []
    field: airfoil.wagner
    source: "R. T. Jones' two-term approximation, phi = 1 - 0.165 exp(-0.0455 t) - 0.335 exp(-0.3 t); the paper's Eq. 2 with N = 2 is the usual reading of Ref. 12."
    confidence: medium
  body_mass_ratio:
    value: 1.0
    alternatives: [0.5, 2.0, 5.0]
    field: aircraft.body_mass_ratio
    range: {min: 0.1, max: 10.0, source: "not stated; a decade either side of the natural reading 1, the wing's own mass (paper/model.md §16.7)"}
    source: "Not stated; the paper gives only the radius of gyration 10. Equal to the wing mass is the natural reading (paper/model.md §16.7)."
    confidence: low
  tail_aerodynamics:
    value: unsteady
    alternatives: [quasi_steady]
    field: aircraft.tail_aerodynamics
    source: "Paper reuses the three-DOF loads with a scaling factor; read here as a Theodorsen section of semichord b_t with its own Wagner lag states, loads about its mid-chord at x_tail."
    confidence: medium
  lqr_weighting:
    value: omega_h         # or a time scale omega_ref [rad/s]: seconds = 1, omega_h = airfoil.omega_h
    alternatives: [seconds]
    field: control.weighting
    range: {min: 1.0, max: 300.0, source: "from 1 rad/s (seconds) to omega_beta = 300 rad/s, the section's fastest frequency; the paper states no unit for Q = I, R = 1 (paper/model.md §9)"}
    source: "Paper: Q = I, R = 1 without units. The weighting study (results/data/lqr_weighting_study.csv) splits the paper's statements: read in omega_h t, the law designed at 6 keeps the airfoil stable beyond 8, as the tailoring narrative needs; read in seconds, the closed loop diverges below the open loop near a_e = 0, as Fig. 6 says, which omega_h t does not give. Both readings give the aircraft's cost ridge at U_des 7-8 (paper/model.md §16.9)."
    confidence: medium
  tailoring_objective_rule:
    value: interval
    alternatives: [unstable, index]
    field: tailoring.objective_rule
    source: "Paper lines 130 and 202: the objective speed is the lowest selected speed at which the system is unstable, judged by F_s > 0 (which Eq. 16 admits is not always right). 'index' takes F_s >= 0 literally; 'unstable' needs an unstable eigenvalue at U_j; 'interval' (default) takes U_j when the closed loop is unstable anywhere in (U_j-1, U_j], so a flutter hump between the integer speeds (onset 6.35, recovery 6.76 at the start) makes 7 the first objective, as in the paper, and a stable speed with a spuriously positive F_s never becomes the objective (paper/model.md §16.10)."
    confidence: medium
  control_effort_scale:
    value: 1.0
    alternatives: []       # searched (reconstruction_search.dimensions.control_effort_scale), kept out of the sweep
    field: control.R
    range: {min: 0.01, max: 100.0, source: "two decades either side of the paper's R = 1, which carries no unit (paper/model.md §16.18)"}
    source: "Paper line 74: Q the identity and R = 1 (Eq. 7a); line 260: that choice of Q and R was arbitrary, and their entries can change the laws considerably. The flap command is in radians and the outputs in radians and semichords, so R = 1 is one scale of control effort among many; the LQR depends only on Q/R, so R -> c R is Q -> Q/c (paper/model.md §16.18)."
    confidence: medium
  ks_set:
    value: all_eigenvalues
    alternatives: []       # searched (reconstruction_search.dimensions.ks_set), kept out of the sweep
    field: tailoring.ks_set
    source: "Paper lines 195-197 (Eq. 15): F_s sums exp(rho sigma_i) over the N system eigenvalues at U_j, without saying whether a conjugate pair is one term or two. 'all_eigenvalues' (default) sums every eigenvalue, so a lone least-damped pair adds ln(2)/rho and the aircraft's cycle 0 has F_s(2) = +0.485 with sigma_max = -0.46 (indeterminate); 'pairs_once' sums each conjugate pair once and each real eigenvalue once, one term per mode, which gives F_s(2) = -0.203 there and certifies every stable speed of that cycle (paper/model.md §16.17)."
    confidence: low
  move_limit_policy:
    value: fixed
    alternatives: []       # searched (reconstruction_search.dimensions.move_limit_policy), kept out of the sweep
    field: tailoring.move_limit_policy
    source: "Paper line 191: Eq. 14f imposes move limits against linearisation errors and to help convergence, with neither their size nor whether they adapt. 'fixed' (default) keeps every limit; 'shrink_on_oscillation' halves a parameter's limit whenever its step reverses the sign of its previous move, standard sequential-LP practice. At the default the aircraft run oscillates (Q_theta 3.25 <-> 3.5 from cycle 12) to max_cycles; with shrinking it converges at cycle 11 at Q_theta 1.94 (paper/model.md §16.19)."
    confidence: low
  flap_states_weighted:
    value: true
    alternatives: [false]
    field: control.Q
    source: "Paper: X holds the control surface deflections and rates, and C is the identity with zeros on the aerodynamic states only, so Q = I weighs beta and beta_dot; since C only picks which states enter J, the actuator states could as well have been left out. false sets Q = 0 on outputs beta and beta_dot, on top of control.Q (paper/model.md §16.13)."
    confidence: medium
  initial_rate_units:
    value: weighting
    alternatives: [rad_per_s]
    field: control.x0_rates
    source: "Paper (Eq. 10): alpha_e(0) = 0.1745 rad, alpha_e_dot(0) = -0.07635 rad/s. 'weighting' reads the rate per unit of the LQR weighting's time omega_ref t (with omega_h, -3.8 rad/s), consistent with Q and R; 'rad_per_s' takes the printed unit literally and divides the rate by omega_ref (paper/model.md §16.14)."
    confidence: low
  tail_load_scaling:
    value: tail_section
    alternatives: []
    field: null            # fixed in the model; documented here
    source: "Paper: the four-DOF model reuses the three-DOF loads through a scaling factor plus load and coordinate transformations, detailed only in its Ref. 9 (not available). Read as the tail being a Theodorsen section of semichord b_t (lift scaled by b_t/b, moment by (b_t/b)^2, its own reduced time). Only Fig. 2 has a tail (b_t/b = 0 in Figs. 3, 4 and both runs) and there b_t/b is the swept axis, so another factor relabels that axis; tail_aerodynamics holds the open alternative (quasi-steady) (paper/model.md §16.15)."
    confidence: medium
  envelope_from:
    value: 2.0
    alternatives: []
    field: claims.envelope_from    # read by the Fig. 6 claim checks only (aeroservo.paper.claims.claim_context)
    range: {min: 0.0, max: 4.0, source: "from U = 0 (every speed, the reading before issue 16) to the first objective speed of the aircraft run, 4"}
    source: "Paper: the aircraft 'must be stable up to U_des', and the tailoring keeps stability at its selected integer speeds below the objective, never below the lowest one. So Fig. 6's 'stable up to' and 'extending the envelope' are read from the lowest speed the tailoring considers (U = 2, tailoring.*.settings.speeds), not from U = 0, where fixed gains can leave a slow root unstable (paper/model.md §16.20)."
    confidence: medium
  wing_coordinates:
    value: relative
    alternatives: []
    field: null            # fixed in the model; documented here
    source: "Wing plunge h and pitch alpha_e are measured relative to the fuselage (the springs act on them); absolute plunge h + (x_bar + a_e) theta, pitch theta + alpha_e."
    confidence: medium
  plunge_reference:
    value: shear_centre
    alternatives: [mid_chord]
    field: airfoil.plunge_reference
    source: "Where the plunge h is measured, at the design shear centre (where the plunge spring acts) or at mid-chord (where the paper refers the mass data). A change of coordinates: open-loop eigenvalues unchanged, but Q and X0 weigh and start a different point, so the law changes. Paper, line 234: 'B, C, Q, and R are independent of p', which holds at mid-chord and not at the shear centre, where B and the point weighted by Q move with a_e (paper/model.md §16.16)."
    confidence: low

# Every set of crossings is cross-checked against the count of unstable eigenvalues on a sweep
# of this many airspeeds (aeroservo.physics.stability): the tables', the tailoring runs', the assumptions
# sweep's and the weighting study's; a search may coarsen it for screening.
stability:
  sweep_points: 400

# Open-loop stability boundaries.
open_loop:
  aircraft:               # Fig. 2: boundaries over a_e for several tail sizes (x_tail = 10, x_bar = 5)
    a_e: {start: -0.6, stop: 0.2, num: 81}
    tail_ratio: [0.0, 0.25, 0.5, 1.0, 2.0, 3.0]
    U_max: 15.0
  airfoil:                # Fig. 6, open-loop curves
    a_e: {start: -0.6, stop: 0.2, num: 81}
    U_max: 15.0

# LQR synthesis (Eqs. 7-10): Q = I on every non-lag state, J = X0' P X0. R (the paper's 1) is
# the assumption control_effort_scale; a key control.R is rejected, naming it.
control:
  Q: {}                    # diagonal entries by output name that differ from 1 (e.g. theta: 2.0);
                           # Q and X0 serve both models, each uses its own names (theta: aircraft only)
  X0:                      # the paper's initial condition; other states zero
    alpha_e: 0.1745
    alpha_e_dot: -0.07635
  workers: 1               # processes inside one cost-grid job (identical results for any number)

# Figs. 3 and 5: J over shear-centre position and design airspeed.
cost_grid:
  # `chunks` splits the a_e rows into that many jobs, gathered into one file; the result is
  # bitwise identical for any number of chunks (each row is solved on its own). One chunk is solved
  # by the gathering job itself: a grid is ~0.5 s of work, a chunk job ~0.8 s of start-up.
  aircraft:                # Fig. 3: no tail, x_bar = 5
    tail_ratio: 0.0
    a_e: {start: -0.6, stop: 0.2, num: 81}
    U_des: {start: 1.0, stop: 10.0, num: 81}
    chunks: 1
  airfoil:                 # Fig. 5
    a_e: {start: -0.6, stop: 0.2, num: 81}
    U_des: {start: 1.0, stop: 10.0, num: 81}
    chunks: 1

# Fig. 6: the law designed at U_des for each a_e, held fixed as the airspeed varies. The first
# design speed is the paper's figure (fig06); the others are separate targets (fig06_udes<U>).
closed_loop:
  U_des: [6.0, 5.5, 6.5]
  a_e: {start: -0.6, stop: 0.2, num: 81}
  U_max: 15.0

# Figs. 4 and 8: open-loop poles and the zeros of each output channel against airspeed.
pole_zero:
  aircraft:                # Fig. 4 (no tail; the caption's "x = 10" read as x_tail = 10)
    a_e: [-0.4]
    tail_ratio: 0.0
    U: {start: 0.5, stop: 8.0, num: 31}
    outputs: [theta, h, alpha_e]
  airfoil:                 # Fig. 8 a) and b); "final" = the tailored airfoil's final a_e
    a_e: [-0.4, final]
    U: {start: 0.5, stop: 9.0, num: 35}
    outputs: [h, alpha_e]

# Evidence for the lqr_weighting assumption: the paper's statements about Figs. 3, 5 and 6
# evaluated under each convention (results/data/lqr_weighting_study.csv).
weighting_study:
  weightings: [omega_h, seconds]
  a_e: {start: -0.6, stop: 0.2, num: 41}
  U_des: 6.0
  U_max: 15.0
  aircraft_tail_ratio: 0.0
  ridge_a_e: [-0.6, -0.3, 0.0]
  ridge_U: {start: 6.5, stop: 9.5, num: 61}

# The design cycles of Eq. 14 (Figs. 7, 9-13). time_unit, lqr_weighting, the objective rule, the
# KS set, the move-limit policy and R come from the assumptions; Q from `control` (Q_theta, when
# designed, replaces the theta weight). The paper states the starts, parameters and speed set; bounds, move limits and margins
# are not stated and are this project's choices (not tuned to the paper's outcome).
# Cycle ranges in `free.overrides` are inclusive ("8-9": cycles 8 and 9).
tailoring:
  airfoil:
    design0: {a_e: -0.4, U_des: 6.0}
    settings:
      speeds: [2, 3, 4, 5, 6, 7, 8, 9, 10]   # integers as in the paper; U = 1 excluded (slow lag poles)
      parameters: [a_e, U_des]
      bounds: {a_e: [-0.6, 0.2], U_des: [3.0, 9.0]}
      move_limits: {a_e: 0.02, U_des: 0.25}
      free: [a_e, U_des]
      max_cycles: 11
      rho: 1.0
      constraint_margin: 0.0
      indeterminate: auto
  aircraft:
    design0: {a_e: -0.4, x_bar: 5.0, U_des: 6.0, Q_theta: 1.0}
    tail_ratio: 0.0
    settings:
      speeds: [2, 3, 4, 5, 6, 7, 8, 9, 10]
      parameters: [a_e, x_bar, U_des, Q_theta]
      bounds: {a_e: [-0.6, 0.2], x_bar: [3.0, 7.0], U_des: [3.0, 9.0], Q_theta: [0.01, 10.0]}
      move_limits: {a_e: 0.02, x_bar: 0.25, U_des: 0.25, Q_theta: 0.25}
      free:
        default: [U_des, Q_theta]             # the paper starts with the control parameters only
        overrides: {"8-9": [a_e, x_bar]}      # and changes the structure alone in cycles 8-9
      max_cycles: 19
      rho: 1.0
      constraint_margin: 0.0
      indeterminate: auto
  root_locus:              # Figs. 9 and 13: closed-loop eigenvalues of the initial and final designs
    airfoil_U: {start: 0.5, stop: 10.0, num: 96}
    aircraft_U: {start: 0.5, stop: 9.0, num: 86}
  pole_zero_aircraft:      # Fig. 12: the aircraft's modified structure
    U: {start: 0.5, stop: 8.0, num: 31}
    outputs: [theta, h, alpha_e]

# What a build costs, estimated at start-up before any job (a dry run too) from the grid sizes above
# and the CPU cost of one call of each kind (aeroservo.tools.costs.build_cpu_estimate; workflow/README.md,
# "Speed"). Above report_above_minutes of CPU the estimate and its three largest parts are printed.
# The costs do not change any result; measured with one BLAS thread by
# tests/benchmarks/bench_cost_model.py, which prints these entries. Measured on a shared machine
# (load average 5.5 on 2 cores), where CPU times read 1.2-2x a quiet one's: the estimate leans high.
# Except the search candidate's, read from a whole run of the search: its estimate (57 min for both
# seeds) is near the measured 61 min of CPU, which includes the outputs and figures.
cost_model:
  report_above_minutes: 10
  per_call:                # CPU seconds of one call [s], and where the number comes from
    snakemake: {seconds: 2, source: "a dry run of the default target, as a child process; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    job: {seconds: 0.788, source: "a child process importing what a job imports, plus Snakemake's CPU per job in a forced rebuild; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    figure: {seconds: 0.345, source: "Fig. 5's contours of the 81 x 81 grid drawn and saved as PNG and PDF; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    reporting: {seconds: 2.81, source: "the claims, verify_data, rulegraph and report jobs of a forced rebuild, less their start-up; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    boundaries_airfoil: {seconds: 0.00176, source: "open_loop_tables over 21 a_e at 40 and 1000 sweep points, the fixed part; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    boundaries_airfoil_sweep_point: {seconds: 7.03e-06, source: "open_loop_tables over 21 a_e at 40 and 1000 sweep points, the slope; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    boundaries_aircraft: {seconds: 0.00467, source: "open_loop_tables over 7 a_e x 6 tail ratios at 40 and 1000 sweep points, the fixed part; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    boundaries_aircraft_sweep_point: {seconds: 1.42e-05, source: "the same, the slope; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    closed_loop_airfoil: {seconds: 0.00307, source: "closed_loop_tables over 21 a_e at 40 sweep points, less the sweep; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    exact_flutter_section: {seconds: 0.00404, source: "exact_flutter_table over 21 a_e; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    cost_grid_point_airfoil: {seconds: 6.72e-05, source: "cost_grid_table of the paper's 81 x 81 grid; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    cost_grid_point_aircraft: {seconds: 0.000101, source: "cost_grid_table of the paper's 81 x 81 grid; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    pole_zero_point_airfoil: {seconds: 0.00106, source: "pole_zero_table at a_e = -0.4, the paper's speeds and outputs; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    pole_zero_point_aircraft: {seconds: 0.00128, source: "pole_zero_table at a_e = -0.4, the paper's speeds and outputs; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    root_locus_point: {seconds: 9.02e-06, source: "closed_loop_root_locus of the airfoil's initial design, Fig. 9's speeds; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    tailoring_cycle_airfoil: {seconds: 0.00431, source: "3-cycle runs with 9 and 3 speeds, the intercept less the stability check; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    tailoring_speed_airfoil: {seconds: 0.000463, source: "3-cycle runs with 9 and 3 speeds, the slope; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    tailoring_cycle_aircraft: {seconds: 0.00114, source: "3-cycle runs with 9 and 3 speeds, the intercept less the stability check; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    tailoring_speed_aircraft: {seconds: 0.000639, source: "3-cycle runs with 9 and 3 speeds, the slope; tests/benchmarks/bench_cost_model.py --repeat 3 on 5293102, AMD EPYC, load average 5.5 (other sessions' jobs)"}
    search_candidate: {seconds: 1.66, source: "the whole first seed (1,024 + the default, two chunk jobs at a time) on 1a5fbc6: 1,700 s of CPU for 1,025 candidates, the jobs' start-up included (docs/performance.md); tests/benchmarks/bench_cost_model.py --repeat 3 on 9e14e70 gives 1.16 s in one process, without two jobs sharing the machine, AMD EPYC"}

# The reconstruction search (target `reconstruction_search`, not part of `all`; paper/model.md §20): which set
# of the unstated assumptions does the paper support? Candidates are drawn by a scrambled Sobol
# sequence over `dimensions`, and every one is scored on every claim (no screening stage: issue 16
# measured a rank correlation of -0.26 between the old screen score and the full one), plus a
# second, independent Sobol sample (src/aeroservo/paper/search.py).
reconstruction_search:
  seed: 1988
  candidates: 1024            # Sobol points (a power of 2), every one fully scored; the default is scored as well
  second_seed:                # an independent Sobol sample: does the same reconstruction come out?
    seed: 2016
    candidates: 1024          # a power of 2, or 0 for none
  candidates_per_chunk: 65    # 16 jobs a seed, ~2 min of CPU each (even: two cores end together)
  evaluator: "aeroservo.paper.search:claims_evaluator"   # module:function(config, fidelity) -> claim scores
  discrepancy_cap: 2.0        # a claim's discrepancy counts at most this in a score; pending = the cap (= absent)
  # Grids every candidate is scored on instead of the paper's (config key path -> value). Chosen so
  # that every a_e and speed a claim names (-0.4, 0, 5.5, 6, 7 ...) stays a grid point
  # (tests/benchmarks/bench_products.py's screen preset: every verdict of the default survives it).
  grids:
    # 40 linear cross-check points, and so 10 low-speed ones (paper/model.md §11)
    stability.sweep_points: 40
    open_loop.aircraft.a_e.num: 21                   # a_e step 0.04
    open_loop.aircraft.tail_ratio: [0.0, 1.0, 3.0]   # no tail, a middle one, the largest
    open_loop.airfoil.a_e.num: 21
    cost_grid.aircraft.a_e.num: 21
    cost_grid.aircraft.U_des.num: 37                 # U_des step 0.25
    cost_grid.airfoil.a_e.num: 21
    cost_grid.airfoil.U_des.num: 37
    closed_loop.a_e.num: 21
    pole_zero.aircraft.U.num: 16                     # U step 0.5
    tailoring.pole_zero_aircraft.U.num: 16
  claims:
    # Claims that carry no evidence, excluded from every score and kept in the summary's
    # `unscored` section: true by construction (the run stops at max_cycles) or constant over the
    # space (issue 16). Checked against the claim ids at start-up; for the project's evaluator it
    # must be the registry's list (aeroservo.paper.claims.Claim.no_evidence, tests/test_search.py).
    unscored: [fig07_stopped_cycle_11, fig10_stopped_cycle_19, fig02_aft_lowers_divergence]
  # Fixed before any run (issue 16). Primary rule, figure-level cross-validation: for each figure,
  # the best candidate (lowest score) on the other figures' scored claims is chosen and scored on
  # that figure; the search's reconstruction (the best on every scored claim) is adopted when the
  # sum of those left-out scores is below the default's score on the same claims by more than
  # `margin`. The pool the procedure chooses from is the default and the first Sobol sample.
  adoption:
    rule: figure_cross_validation
    margin: 0.0               # [-]: "beats" = strictly lower
    partitions: 256           # also reported: random one-per-figure held-out partitions, the fraction adopting
    partition_seed: 16
  validation:
    tie_tolerance: 1.0        # scores within this of the best tie [-]: one claim at the edge of reproduced
    pinned_spread: 0.34       # a dimension whose tied values span at most this is pinned [-]
    top: 5                    # candidates listed in the summary
    supported_max: 24         # at most this many of the tied candidates form the supported set (supported.csv), best first
  # Each dimension: a config key path and either `range: [lo, hi]` with `scale: linear|log` or
  # `choices: [...]`, and the `source` of that range; a numeric assumption's value
  # (assumptions.<name>.value) takes the assumption's own `range` when none is given here.
  # Add one here to search it.
  dimensions:
    lqr_weighting:
      key: assumptions.lqr_weighting.value
      # range: the assumption's own, omega_ref 1 (seconds) to 300 rad/s (omega_beta); 50 = omega_h (today)
      scale: log
      aliases: {seconds: 1.0, omega_h: 50.0}   # the assumption's names (omega_h = airfoil.omega_h)
      source: "Paper: Q = I, R = 1 without units; rates divided by omega_ref and cost over omega_ref t, from seconds to the actuator frequency (paper/model.md §9, §20)."
    body_mass_ratio:
      key: assumptions.body_mass_ratio.value
      scale: log
      source: "Not stated (only the radius of gyration 10); a fuselage/tail ten times lighter to ten times heavier than the wing (paper/model.md §16.7)."
    actuator_damping:
      key: assumptions.actuator_damping.value
      scale: linear
      source: "Not stated (Eq. 5 fixes only 300 rad/s); lightly damped to critically damped, the span of assumptions.actuator_damping."
    x_beta:
      key: assumptions.x_beta.value
      scale: linear
      source: "Karpel's -0.025 and the secondary +0.025, doubled either way: sign and size are both open."
    flap_states_weighted:
      key: assumptions.flap_states_weighted.value
      choices: [true, false]
      source: "The paper's X includes control deflections and rates; its C (identity with zeros on the lag states) leaves open whether Q weighs beta and beta_dot."
    x0_rate_reading:
      key: assumptions.initial_rate_units.value
      choices: [weighting, rad_per_s]
      source: "The paper gives alpha_e_dot(0) = -0.07635 rad/s; it may be meant per omega_ref t (in the weighting's time) or in rad/s."
    stability_index_time:
      key: assumptions.time_unit.value
      choices: [seconds, omega_h]
      source: "The stability index F_s is a sum of exp(rho sigma); with rho = 1 the time unit of sigma changes how smooth it is."
    objective_rule:
      key: assumptions.tailoring_objective_rule.value
      choices: [interval, unstable, index]
      source: "Paper line 130 takes the lowest selected speed at which the system is unstable, and line 202 judges instability by F_s > 0 while admitting that this can be wrong: the literal index, an unstable eigenvalue at the speed, or an instability in the interval up to it (paper/model.md §16.10)."
    ks_set:
      key: assumptions.ks_set.value
      choices: [all_eigenvalues, pairs_once]
      source: "Eq. 15 (paper lines 195-197) sums over the N system eigenvalues without saying whether a conjugate pair is one term or two (paper/model.md §16.17)."
    control_effort_scale:
      key: assumptions.control_effort_scale.value
      # range: the assumption's own, 1e-2 to 1e2 around the paper's unit-free R = 1
      scale: log
      source: "Paper lines 74 and 260: R = 1, and Q and R an arbitrary first choice; two decades either side (paper/model.md §16.18)."
    move_limit_policy:
      key: assumptions.move_limit_policy.value
      choices: [fixed, shrink_on_oscillation]
      source: "Move limits (Eq. 14f, paper line 191) are there to help convergence; their size and whether they adapt are not stated. Halving on a reversal is standard sequential-LP practice (paper/model.md §16.19)."
    airfoil_move_a_e:
      key: tailoring.airfoil.settings.move_limits.a_e
      range: [0.01, 0.05]
      scale: linear
      source: "Move limits (Eq. 14f) not stated; half to 2.5 times today's 0.02."
    airfoil_move_U_des:
      key: tailoring.airfoil.settings.move_limits.U_des
      range: [0.1, 0.5]
      scale: linear
      source: "Move limits (Eq. 14f) not stated; around today's 0.25."
    airfoil_bounds_U_des:
      key: tailoring.airfoil.settings.bounds.U_des
      choices: [[3.0, 9.0], [4.0, 8.0], [1.0, 10.0]]
      source: "Side constraints (Eq. 14e) not stated; today's, tighter, and the whole cost-map range."
    airfoil_bounds_a_e:
      key: tailoring.airfoil.settings.bounds.a_e
      choices: [[-0.6, 0.2], [-0.5, 0.1]]
      source: "Side constraints (Eq. 14e) not stated; the figures' a_e range, and a tighter one."
    airfoil_speeds:
      key: tailoring.airfoil.settings.speeds
      choices: [[2, 3, 4, 5, 6, 7, 8, 9, 10], [3, 4, 5, 6, 7, 8, 9, 10], [4, 5, 6, 7, 8, 9, 10]]
      source: "The paper never lists the integer speeds of a run; U = 1 stays out (slow lag poles)."
    aircraft_move_a_e:
      key: tailoring.aircraft.settings.move_limits.a_e
      range: [0.01, 0.05]
      scale: linear
      source: "Move limits (Eq. 14f) not stated; half to 2.5 times today's 0.02."
    aircraft_move_x_bar:
      key: tailoring.aircraft.settings.move_limits.x_bar
      range: [0.1, 0.5]
      scale: linear
      source: "Move limits (Eq. 14f) not stated; around today's 0.25."
    aircraft_move_U_des:
      key: tailoring.aircraft.settings.move_limits.U_des
      range: [0.1, 0.5]
      scale: linear
      source: "Move limits (Eq. 14f) not stated; around today's 0.25."
    aircraft_move_Q_theta:
      key: tailoring.aircraft.settings.move_limits.Q_theta
      range: [0.1, 1.0]
      scale: log
      source: "Move limits (Eq. 14f) not stated; Fig. 11 shows Q_theta growing several-fold in a few cycles."
    aircraft_bounds_Q_theta:
      key: tailoring.aircraft.settings.bounds.Q_theta
      choices: [[0.01, 10.0], [0.1, 10.0], [0.01, 100.0]]
      source: "Side constraints (Eq. 14e) not stated; today's, a higher floor, a higher ceiling."
    aircraft_speeds:
      key: tailoring.aircraft.settings.speeds
      choices: [[2, 3, 4, 5, 6, 7, 8, 9, 10], [3, 4, 5, 6, 7, 8, 9, 10], [4, 5, 6, 7, 8, 9, 10]]
      source: "Issue 9's probe: the paper's aircraft story (divergent to 5, stable at 6, flutter at 7) needs the run's speeds to start at 4; the paper never lists them."
    plunge_reference:
      key: assumptions.plunge_reference.value
      choices: [shear_centre, mid_chord]
      source: "Paper, line 234: 'B, C, Q, and R are independent of p' holds with h at mid-chord, not at the shear centre (today's); the mass data are referred to mid-chord. Same open-loop eigenvalues, different LQR law (paper/model.md §16.16)."
    lag_realisation:
      key: assumptions.lag_realisation.value
      choices: [minimal, roger]
      source: "The paper writes Roger's form (Eq. 4); the minimal realisation has the same aeroelastic poles, but X0's zero lag states and the fixed-gain off-design closed loop differ (paper/model.md §6, §16.5)."
    # tail_load_scaling (the paper's "scaling factor" on the three-DOF loads) is fixed in the model
    # (assumptions.tail_load_scaling has no alternatives), so it is not a dimension yet.
