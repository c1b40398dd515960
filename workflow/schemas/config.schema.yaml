$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the aeroservo pipeline. Unknown keys are rejected at every level.
type: object
additionalProperties: false
definitions:
  grid:
    type: object
    description: An evenly spaced grid, numpy.linspace(start, stop, num), with start != stop.
    additionalProperties: false
    required: [start, stop, num]
    x-nonzero-span: true   # checked by aeroservo.workflow.config_checks
    properties:
      start: {type: number}
      stop: {type: number}
      num: {type: integer, minimum: 2, maximum: 2001}
  shear_centre_grid:
    allOf:
      - $ref: "#/definitions/grid"
      - properties:
          start: {exclusiveMinimum: -1, exclusiveMaximum: 1}
          stop: {exclusiveMinimum: -1, exclusiveMaximum: 1}
  speed_grid:
    allOf:
      - $ref: "#/definitions/grid"
      - properties:
          start: {exclusiveMinimum: 0, maximum: 100}
          stop: {exclusiveMinimum: 0, maximum: 100}
  shear_centre_list:
    type: array
    minItems: 1
    items: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 1}
  tailoring_run:
    type: object
    additionalProperties: false
    required: [design0, settings]
    properties:
      design0:
        type: object
        description: ranges are the model's (aeroservo.physics.models.design_ranges), checked at start-up by validate_settings
        additionalProperties: false
        properties:
          a_e: {type: number}
          x_bar: {type: number}
          U_des: {type: number}
          Q_theta: {type: number}
      tail_ratio: {type: number, minimum: 0, maximum: 3.5}
      settings:
        type: object
        description: validated in full by aeroservo.design.tailoring.validate_settings at start-up
        additionalProperties: false
        required: [speeds, parameters, bounds, move_limits, max_cycles]
        properties:
          speeds: {type: array, minItems: 1, items: {$ref: "#/definitions/speed"}}
          parameters: {type: array, minItems: 1, items: {enum: [a_e, x_bar, U_des, Q_theta]}}
          bounds: {type: object}
          move_limits: {type: object}
          free: {type: [array, object]}
          max_cycles: {type: integer, minimum: 0, maximum: 200}
          convergence: {type: [object, "null"]}
          no_progress: {type: [object, "null"]}
          rho: {type: number, exclusiveMinimum: 0}
          constraint_margin: {type: number, minimum: 0}
          indeterminate: {enum: [auto, eigenvalues, index, ignore]}
  call_cost:
    type: object
    description: the CPU time of one call [s] and where the number comes from (a benchmark, a commit, a machine)
    additionalProperties: false
    required: [seconds, source]
    properties:
      seconds: {type: number, minimum: 0}
      source: {type: string, minLength: 10}
  output_name:
    enum: [theta, h, alpha_e, beta, theta_dot, h_dot, alpha_e_dot, beta_dot]
  outputs:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/definitions/output_name"}
  speed:
    type: number
    exclusiveMinimum: 0
    maximum: 100
  assumption:
    type: object
    additionalProperties: false
    required: [value, alternatives, field, source, confidence]
    properties:
      value: {}
      alternatives: {type: array}
      field: {type: [string, "null"]}
      source: {type: string, minLength: 10}
      confidence: {enum: [high, medium, low]}
      range:
        type: object
        description: the interval a numeric unknown is searched over, and where that interval comes from
        additionalProperties: false
        required: [min, max, source]
        properties:
          min: {type: number}
          max: {type: number}
          source: {type: string, minLength: 10}
properties:
  airfoil:
    type: object
    additionalProperties: false
    required: [mu, a, c, x_alpha, r_alpha_sq, r_beta_sq, omega_h, omega_alpha, omega_beta]
    properties:
      mu: {type: number, exclusiveMinimum: 0}
      a: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 1}
      c: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 1}
      x_alpha: {type: number}
      r_alpha_sq: {type: number, exclusiveMinimum: 0}
      r_beta_sq: {type: number, exclusiveMinimum: 0}
      omega_h: {type: number, exclusiveMinimum: 0}
      omega_alpha: {type: number, exclusiveMinimum: 0}
      omega_beta: {type: number, exclusiveMinimum: 0}
  aircraft:
    type: object
    additionalProperties: false
    required: [x_bar, x_tail, body_gyration]
    properties:
      x_bar: {type: number, exclusiveMinimum: 1}
      x_tail: {type: number, exclusiveMinimum: 0}
      body_gyration: {type: number, exclusiveMinimum: 0}
  schematic:
    type: object
    additionalProperties: false
    required: [tail_ratio]
    properties:
      tail_ratio: {type: number, minimum: 0, maximum: 3.5}
  assumptions:
    type: object
    additionalProperties: false
    required: [x_beta, stiffness_convention, actuator_damping, time_unit, lag_realisation,
               wagner_approximation, body_mass_ratio, tail_aerodynamics, lqr_weighting,
               tailoring_objective_rule, wing_coordinates, flap_states_weighted, initial_rate_units,
               tail_load_scaling, plunge_reference, envelope_from,
               ks_set, control_effort_scale, move_limit_policy]
    properties:
      x_beta:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {type: number, minimum: -0.5, maximum: 0.5}}}]
      stiffness_convention:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [fixed_stiffness, fixed_frequency]}}}]
      actuator_damping:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {type: number, exclusiveMinimum: 0, maximum: 10}}}]
      time_unit:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [seconds, omega_h]}}}]
      lag_realisation:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [minimal, roger]}}}]
      wagner_approximation:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [jones]}}}]
      body_mass_ratio:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {type: number, exclusiveMinimum: 0}}}]
      tail_aerodynamics:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [unsteady, quasi_steady]}}}]
      lqr_weighting:
        allOf: [{$ref: "#/definitions/assumption"},
                {properties: {value: {oneOf: [{enum: [omega_h, seconds]}, {type: number, exclusiveMinimum: 0}],
                                     description: "a weighting's name, or the LQR's time scale omega_ref [rad/s], which must be > 0: J is integrated over omega_ref t and rates are divided by omega_ref"}}}]
      tailoring_objective_rule:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [interval, unstable, index]}}}]
      wing_coordinates:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [relative]}}}]
      flap_states_weighted:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {type: boolean}}}]
      initial_rate_units:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [weighting, rad_per_s]}}}]
      tail_load_scaling:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [tail_section]}}}]
      envelope_from:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {type: number, minimum: 0, maximum: 10}}}]
      plunge_reference:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [shear_centre, mid_chord]}}}]
      ks_set:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [all_eigenvalues, pairs_once]}}}]
      control_effort_scale:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {type: number, exclusiveMinimum: 0}}}]
      move_limit_policy:
        allOf: [{$ref: "#/definitions/assumption"}, {properties: {value: {enum: [fixed, shrink_on_oscillation]}}}]
  stability:
    type: object
    additionalProperties: false
    required: [sweep_points]
    properties:
      sweep_points:
        type: integer
        minimum: 10
        maximum: 100000
        description: airspeeds of the unstable-count sweep that cross-checks every set of crossings
  open_loop:
    type: object
    additionalProperties: false
    required: [aircraft, airfoil]
    properties:
      aircraft:
        type: object
        additionalProperties: false
        required: [a_e, tail_ratio, U_max]
        properties:
          a_e: {$ref: "#/definitions/shear_centre_grid"}
          tail_ratio:
            type: array
            minItems: 1
            items: {type: number, minimum: 0, maximum: 3.5}
          U_max: {$ref: "#/definitions/speed"}
      airfoil:
        type: object
        additionalProperties: false
        required: [a_e, U_max]
        properties:
          a_e: {$ref: "#/definitions/shear_centre_grid"}
          U_max: {$ref: "#/definitions/speed"}
  control:
    type: object
    additionalProperties: false
    required: [Q, X0, workers]
    properties:
      R: {x-moved-to: assumptions.control_effort_scale.value}   # the paper's R = 1, now an assumption
      Q:
        type: object
        description: >
          diagonal output weights by output name, shared by both models: each uses the names of its
          own outputs (theta and theta_dot, the body pitch, weight the aircraft only)
        propertyNames: {$ref: "#/definitions/output_name"}
        additionalProperties: {type: number, minimum: 0}
      X0:
        type: object
        description: initial state by name, shared by both models as Q is
        propertyNames: {$ref: "#/definitions/output_name"}
        additionalProperties: {type: number}
      workers: {type: integer, minimum: 1, maximum: 64}
  cost_grid:
    type: object
    additionalProperties: false
    required: [aircraft, airfoil]
    properties:
      aircraft:
        type: object
        additionalProperties: false
        required: [tail_ratio, a_e, U_des, chunks]
        properties:
          tail_ratio: {type: number, minimum: 0, maximum: 3.5}
          a_e: {$ref: "#/definitions/shear_centre_grid"}
          U_des: {$ref: "#/definitions/speed_grid"}
          chunks: {type: integer, minimum: 1, maximum: 1000}
      airfoil:
        type: object
        additionalProperties: false
        required: [a_e, U_des, chunks]
        properties:
          a_e: {$ref: "#/definitions/shear_centre_grid"}
          U_des: {$ref: "#/definitions/speed_grid"}
          chunks: {type: integer, minimum: 1, maximum: 1000}
  closed_loop:
    type: object
    additionalProperties: false
    required: [U_des, a_e, U_max]
    properties:
      U_des:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/speed"}
      a_e: {$ref: "#/definitions/shear_centre_grid"}
      U_max: {$ref: "#/definitions/speed"}
  pole_zero:
    type: object
    additionalProperties: false
    required: [aircraft, airfoil]
    properties:
      aircraft:
        type: object
        additionalProperties: false
        required: [a_e, tail_ratio, U, outputs]
        properties:
          a_e: {$ref: "#/definitions/shear_centre_list"}
          tail_ratio: {type: number, minimum: 0, maximum: 3.5}
          U: {$ref: "#/definitions/speed_grid"}
          outputs: {$ref: "#/definitions/outputs"}
      airfoil:
        type: object
        additionalProperties: false
        required: [a_e, U, outputs]
        properties:
          a_e:
            type: array
            minItems: 1
            description: shear-centre positions, or "final" for the tailored airfoil's final design
            items:
              anyOf:
                - {type: number, exclusiveMinimum: -1, exclusiveMaximum: 1}
                - {const: final}
          U: {$ref: "#/definitions/speed_grid"}
          outputs: {$ref: "#/definitions/outputs"}
  weighting_study:
    type: object
    additionalProperties: false
    required: [weightings, a_e, U_des, U_max, aircraft_tail_ratio, ridge_a_e, ridge_U]
    properties:
      weightings:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [omega_h, seconds]}
      a_e: {$ref: "#/definitions/shear_centre_grid"}
      U_des: {$ref: "#/definitions/speed"}
      U_max: {$ref: "#/definitions/speed"}
      aircraft_tail_ratio: {type: number, minimum: 0, maximum: 3.5}
      ridge_a_e: {$ref: "#/definitions/shear_centre_list"}
      ridge_U: {$ref: "#/definitions/speed_grid"}
  tailoring:
    type: object
    additionalProperties: false
    required: [airfoil, aircraft, root_locus, pole_zero_aircraft]
    properties:
      airfoil: {$ref: "#/definitions/tailoring_run"}
      aircraft: {$ref: "#/definitions/tailoring_run"}
      root_locus:
        type: object
        additionalProperties: false
        required: [airfoil_U, aircraft_U]
        properties:
          airfoil_U: {$ref: "#/definitions/speed_grid"}
          aircraft_U: {$ref: "#/definitions/speed_grid"}
      pole_zero_aircraft:
        type: object
        additionalProperties: false
        required: [U, outputs]
        properties:
          U: {$ref: "#/definitions/speed_grid"}
          outputs: {$ref: "#/definitions/outputs"}
  cost_model:
    description: >
      the start-up CPU-time estimate (aeroservo.tools.costs.build_cpu_estimate): reported above
      report_above_minutes; per_call holds the measured CPU cost of one call of each kind and its source
    type: object
    additionalProperties: false
    required: [report_above_minutes, per_call]
    properties:
      report_above_minutes: {type: number, exclusiveMinimum: 0}
      per_call:
        type: object
        additionalProperties: false
        required: [snakemake, job, figure, reporting, boundaries_airfoil, boundaries_airfoil_sweep_point, boundaries_aircraft, boundaries_aircraft_sweep_point, closed_loop_airfoil, exact_flutter_section, cost_grid_point_airfoil, cost_grid_point_aircraft, pole_zero_point_airfoil, pole_zero_point_aircraft, root_locus_point, tailoring_cycle_airfoil, tailoring_speed_airfoil, tailoring_cycle_aircraft, tailoring_speed_aircraft, search_candidate]
        properties:
          snakemake: {$ref: "#/definitions/call_cost", description: "Snakemake's own start-up: reading the workflow, the checks, the DAG"}
          job: {$ref: "#/definitions/call_cost", description: "a job's start-up: Python, Snakemake's preamble, pandas and scipy, and Snakemake's scheduling of it"}
          figure: {$ref: "#/definitions/call_cost", description: "one figure drawn and saved as PNG and PDF"}
          reporting: {$ref: "#/definitions/call_cost", description: "the work of the claims, verify_data, rulegraph and report jobs together, beyond their start-up"}
          boundaries_airfoil: {$ref: "#/definitions/call_cost", description: "one airfoil stability-boundary call (aeroservo.physics.stability.stability_boundaries), its sweep aside"}
          boundaries_airfoil_sweep_point: {$ref: "#/definitions/call_cost", description: "one point of an airfoil call's cross-checking sweep (stability.sweep_points)"}
          boundaries_aircraft: {$ref: "#/definitions/call_cost", description: "one aircraft stability-boundary call, its sweep aside"}
          boundaries_aircraft_sweep_point: {$ref: "#/definitions/call_cost", description: "one point of an aircraft call's cross-checking sweep"}
          closed_loop_airfoil: {$ref: "#/definitions/call_cost", description: "one a_e of an airfoil closed-loop boundary table (its law and boundaries, the sweep aside)"}
          exact_flutter_section: {$ref: "#/definitions/call_cost", description: "one a_e of the exact-Theodorsen flutter table"}
          cost_grid_point_airfoil: {$ref: "#/definitions/call_cost", description: "one (a_e, U_des) point of the airfoil's cost grid"}
          cost_grid_point_aircraft: {$ref: "#/definitions/call_cost", description: "one (a_e, U_des) point of the aircraft's cost grid"}
          pole_zero_point_airfoil: {$ref: "#/definitions/call_cost", description: "one speed and output of an airfoil pole-zero table"}
          pole_zero_point_aircraft: {$ref: "#/definitions/call_cost", description: "one speed and output of an aircraft pole-zero table"}
          root_locus_point: {$ref: "#/definitions/call_cost", description: "one speed of a closed-loop root locus"}
          tailoring_cycle_airfoil: {$ref: "#/definitions/call_cost", description: "one airfoil design cycle: law, sensitivities, LP (its speeds and stability check aside)"}
          tailoring_speed_airfoil: {$ref: "#/definitions/call_cost", description: "one speed of one airfoil design cycle"}
          tailoring_cycle_aircraft: {$ref: "#/definitions/call_cost", description: "one aircraft design cycle (its speeds and stability check aside)"}
          tailoring_speed_aircraft: {$ref: "#/definitions/call_cost", description: "one speed of one aircraft design cycle"}
          search_candidate: {$ref: "#/definitions/call_cost", description: "one reconstruction candidate scored on every claim, at reconstruction_search.grids"}
  reconstruction_search:
    description: the reconstruction search (paper/model.md §20); dimensions are checked against the config at start-up
    type: object
    additionalProperties: false
    required: [seed, candidates, second_seed, candidates_per_chunk, evaluator, discrepancy_cap, grids, claims,
               adoption, validation, dimensions]
    properties:
      seed: {type: integer, minimum: 0}
      candidates: {type: integer, minimum: 1}
      second_seed:
        type: object
        additionalProperties: false
        required: [seed, candidates]
        properties:
          seed: {type: integer, minimum: 0}
          candidates: {type: integer, minimum: 0}
      candidates_per_chunk: {type: integer, minimum: 1}
      evaluator: {type: string, pattern: "^[A-Za-z_][A-Za-z0-9_.]*:[A-Za-z_][A-Za-z0-9_]*$"}
      discrepancy_cap: {type: number, exclusiveMinimum: 0}
      grids: {type: object}
      claims:
        type: object
        additionalProperties: false
        required: [unscored]
        properties:
          unscored: {type: array, items: {type: string}}
      adoption:
        type: object
        additionalProperties: false
        required: [rule, margin, partitions, partition_seed]
        properties:
          rule: {enum: [figure_cross_validation]}
          margin: {type: number, minimum: 0}
          partitions: {type: integer, minimum: 1}
          partition_seed: {type: integer, minimum: 0}
      validation:
        type: object
        additionalProperties: false
        required: [tie_tolerance, pinned_spread, top, supported_max]
        properties:
          tie_tolerance: {type: number, minimum: 0}
          pinned_spread: {type: number, minimum: 0, maximum: 1}
          top: {type: integer, minimum: 1}
          supported_max: {type: integer, minimum: 1}
      dimensions:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [key, source]
          properties:
            key: {type: string, minLength: 1}
            range: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
            scale: {enum: [linear, log]}
            choices: {type: array}
            aliases: {type: object, additionalProperties: {type: number}}
            source: {type: string, minLength: 1}
required: [airfoil, aircraft, schematic, assumptions, stability, open_loop, control, cost_grid, closed_loop, pole_zero,
           weighting_study, tailoring, cost_model]
