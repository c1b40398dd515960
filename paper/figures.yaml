# The paper's figures as the reproduction report (paper/report.py) presents them.
#
# One entry per figure of Zeiler & Weisshaar (1988):
#   id         figNN, the name of the figure's files (results/figures/figNN.png)
#   title      a short name
#   images     the PNGs shown, in order (only those the DAG built are embedded)
#   caption    what the project's figure shows, in the project's words
#   paper      what the paper says about its figure (paraphrased, not quoted)
#   claims     ids in paper/claims.csv about this figure
#   rules      the Snakemake rules that make the data and the figure (figures_paper draws every
#              figure of the paper but Fig. 1)
#   src        the src functions that compute and draw it
#   data       the data files behind it
#   not_built  why the figure is missing, shown only if its PNG is not among the built ones
figures:
  - id: fig01
    title: The four-degree-of-freedom aircraft model
    images: [results/figures/fig01.png]
    caption: >
      The idealised aircraft drawn from the model's own geometry: a rigid fuselage pitching
      about a pivot, the wing (mid-chord at x̄ = 5 semichords aft of the pivot) on plunge and
      pitch springs with an irreversible trailing-edge flap, and a rigid tail at x̄_t = 10.
    paper: >
      Two lifting surfaces that do not interfere aerodynamically are attached to a fuselage
      free only in pitch; the wing is spring-mounted and carries a flap, the tail is fixed to
      the fuselage and only stabilises pitch.
    claims: []
    rules: [fig01]
    src: [aeroservo.figures.schematic.aircraft_schematic_plot, aeroservo.pipeline.cases.aircraft_from_config]
    data: [results/data/fig01_geometry.csv]
    not_built: the schematic rule did not run

  - id: fig02
    title: Aircraft open-loop stability boundaries against tail size
    images: [results/figures/fig02.png]
    caption: >
      Divergence (a) and flutter (b) onset speeds of the open-loop aircraft (x̄ = 5, x̄_t = 10)
      against the shear-centre position a_e, one curve per tail-to-wing semichord ratio b_t/b.
      Every crossing of the imaginary axis is found algebraically, so humps are not missed.
    paper: >
      The boundaries depend on a_e and b_t/b much as wash-in and wash-out do on swept wings.
      A larger tail removes the low-frequency body-freedom flutter, and the boundaries tend to
      those of the wing section alone.
    claims: [fig02_bff_suppressed, fig02_isolated_airfoil_limit, fig02_aft_lowers_divergence]
    rules: [aircraft_open_loop_boundaries, figures_paper]
    src: [aeroservo.physics.stability.boundaries_table, aeroservo.physics.stability.stability_boundaries, aeroservo.figures.plots.boundaries_plot]
    data: [results/data/fig02_boundaries.csv, results/data/fig02_crossings.csv]
    not_built: the open-loop boundary rules did not run

  - id: fig03
    title: Aircraft LQR cost over shear centre and design speed
    images: [results/figures/fig03.png]
    caption: >
      Minimised LQR cost J = X0ᵀ P X0 of the tailless aircraft (x̄ = 5) over a_e and the design
      airspeed U_des, with the open-loop flutter boundaries drawn on top.
    paper: >
      Low-cost regions are "good" control designs; the cost is high near a_e = −0.4, U_des = 6
      and along a band from a_e = −0.45 to 0 at U_des 7 to 8, where unstable modes are close to
      uncontrollable.
    claims: [fig03_peak_elastic, fig03_ridge_7_8]
    rules: [cost_grid, figures_paper]
    src: [aeroservo.design.control.cost_grid, aeroservo.linalg.cost_grid_kernel.cost_grid_from_coefficients, aeroservo.figures.plots.cost_contour_plot]
    data: [results/data/fig03_cost.csv, results/data/fig03_open_loop_boundaries.csv]
    not_built: the cost-grid rules did not run

  - id: fig04
    title: Aircraft poles and channel zeros against airspeed (a_e = −0.4)
    images: [results/figures/fig04.png]
    caption: >
      Open-loop poles and the zeros of the θ, h̃ and α_e output channels of C(sI − A)⁻¹B for the
      tailless aircraft at a_e = −0.4 as the airspeed rises.
    paper: >
      The zeros of all three channels crowd round the elastic flutter pole near U = 6, one of the
      cost peaks of Fig. 3; the h̃ and α_e zeros also come close to the body-freedom flutter pole.
    claims: [fig04_zeros_cluster_flutter, fig04_zeros_near_body_freedom]
    rules: [aircraft_pole_zero, figures_paper]
    src: [aeroservo.design.control.pole_zero_migration, aeroservo.design.control.channel_zeros, aeroservo.figures.plots.pole_zero_plot]
    data: [results/data/fig04_poles_zeros.csv]
    not_built: the pole-zero rules did not run

  - id: fig05
    title: Airfoil LQR cost over shear centre and design speed
    images: [results/figures/fig05.png]
    caption: >
      The cost map of Fig. 3 for the wing section alone (no body pitch), with its open-loop
      boundaries.
    paper: >
      Without body pitch the high cost near the classical flutter crossing remains, while the
      second high-cost region changes character (zeros near divergence poles, shown only in the
      authors' report). J is low near a_e = 0 and everywhere at U_des = 5.5.
    claims: [fig05_peak_elastic, fig05_second_region_divergence, fig05_low_cost_near_midchord, fig05_udes55_low]
    rules: [cost_grid, figures_paper]
    src: [aeroservo.design.control.cost_grid, aeroservo.linalg.cost_grid_kernel.cost_grid_from_coefficients, aeroservo.figures.plots.cost_contour_plot]
    data: [results/data/fig05_cost.csv, results/data/fig05_open_loop_boundaries.csv]
    not_built: the cost-grid rules did not run

  - id: fig06
    title: Airfoil open- and closed-loop boundaries (law designed at U_des = 6)
    images: [results/figures/fig06.png, results/figures/fig06_udes5.5.png, results/figures/fig06_udes6.5.png]
    caption: >
      Open-loop boundaries of the section and the closed-loop boundaries with, for each a_e, the
      LQR law designed at U_des = 6 held fixed while the airspeed varies (first image); the same
      for laws designed at 5.5 and 6.5 (second and third). Dotted, and in the lower panel as a
      difference: the exact-Theodorsen open-loop flutter speed, the error of the Jones approximation alone.
    paper: >
      Over some range of a_e the laws raise the upper end of the stable speed range, but near
      a_e = 0 the controlled section diverges below its open-loop divergence speed although J is
      low there; design speeds of 5.5 and 6.5 behave similarly off design. So J alone is not a
      sufficient measure for integrated design.
    claims: [fig06_envelope_extended, fig06_cl_divergence_below_ol, fig06_stable_at_design_speed,
             fig06_other_design_speeds, fig06_forward_little_benefit]
    rules: [airfoil_boundaries_paper, figures_paper]
    src: [aeroservo.design.control.closed_loop_boundaries, aeroservo.design.control.lqr_design, aeroservo.physics.stability.boundaries_table,
          aeroservo.physics.flutter.exact_flutter_table, aeroservo.figures.plots.envelope_plot]
    data: [results/data/fig06_open_loop_boundaries.csv, results/data/fig06_closed_loop_udes6.0_boundaries.csv,
           results/data/fig06_closed_loop_udes6.0_crossings.csv, results/data/fig06_exact_flutter.csv]
    not_built: the closed-loop boundary rules did not run

  - id: fig07
    title: Airfoil tailoring history
    images: [results/figures/fig07.png]
    caption: >
      Design-cycle history of the integrated tailoring of the section: (a) the design parameters
      a_e and U_des, (b) the stability indices F_s at U = 2 … 10, one point per cycle, from
      (a_e, U_des) = (−0.4, 6.0).
    paper: >
      With objective speed 7 first, the shear centre first moves aft and U_des falls; a second
      flutter mode interferes at cycle 5; the section is stable at 7 and 8 by cycle 7, 9 is
      never reached, and after 11 cycles a_e = −0.189 with U_des about where it started.
    claims: [fig07_initial_objective, fig07_first_step, fig07_second_flutter_mode, fig07_stable_7_8_by_cycle_7,
             fig07_9_unreachable, fig07_stopped_cycle_11, fig07_final_a_e, fig07_final_udes]
    rules: [airfoil_tailoring, figures_paper]
    src: [aeroservo.design.tailoring.tailor, aeroservo.design.sensitivity.index_and_gradient, aeroservo.figures.plots.tailoring_history_plot]
    data: [results/data/fig07_airfoil_history.csv]
    not_built: the tailoring rules did not run

  - id: fig08
    title: Airfoil poles and channel zeros, initial and tailored shear centre
    images: [results/figures/fig08.png]
    caption: >
      Open-loop poles and the h̃ and α_e channel zeros of the section against airspeed, (a) at
      a_e = −0.4 and (b) at the final tailored design, whose a_e the panel title gives (the
      paper's panel b is at −0.2).
    paper: >
      The structural change removes the flutter problem: in panel b the troublesome mode is
      stable and the α_e zero has moved far into the left half-plane, away from the pole.
    claims: [fig08_mode_stabilised, fig08_alpha_zero_moves_left]
    rules: [airfoil_pole_zero, figures_paper]
    src: [aeroservo.design.control.pole_zero_migration, aeroservo.design.control.channel_zeros, aeroservo.figures.plots.pole_zero_plot]
    data: [results/data/fig08_poles_zeros.csv]
    not_built: the pole-zero rules did not run

  - id: fig09
    title: Airfoil closed-loop root loci, initial and final design
    images: [results/figures/fig09.png]
    caption: >
      Eigenvalues of A(U) + BG against airspeed with the law of (a) the initial and (b) the final
      tailored design held fixed.
    paper: >
      The final design balances two different flutter modes.
    claims: [fig09_final_two_flutter_modes]
    rules: [airfoil_tailoring, figures_paper]
    src: [aeroservo.design.control.closed_loop_root_locus, aeroservo.design.control.design_law, aeroservo.figures.plots.root_locus_plot]
    data: [results/data/fig09_root_locus.csv]
    not_built: the tailoring rules did not run

  - id: fig10
    title: Aircraft tailoring history
    images: [results/figures/fig10.png]
    caption: >
      Design-cycle history of the tailless aircraft: (a) a_e, x̄, U_des and Q_θ, (b) the stability
      indices per cycle, from (a_e, x̄, U_des, Q_θ) = (−0.4, 5.0, 6.0, 1.0); control parameters
      only, except structure only in cycles 8 and 9.
    paper: >
      Starting unstable at 4 and 5, the design reaches stability up to 6 at cycle 12 and up to 7
      by cycle 16; no further progress is made and the run stops at cycle 19.
    claims: [fig10_initial_objective, fig10_stable_6_by_cycle_12, fig10_stable_7_by_cycle_16, fig10_stopped_cycle_19]
    rules: [aircraft_tailoring, figures_paper]
    src: [aeroservo.design.tailoring.tailor, aeroservo.design.sensitivity.index_and_gradient, aeroservo.figures.plots.tailoring_history_plot]
    data: [results/data/fig10_aircraft_history.csv]
    not_built: the tailoring rules did not run

  - id: fig11
    title: Sensitivity of the stability indices to Q_θ per cycle
    images: [results/figures/fig11.png]
    caption: >
      Optimal sensitivity derivatives ∂F_s/∂Q_θ at each airspeed of the index set, per design
      cycle of the aircraft run.
    paper: >
      The structural changes of cycles 8 and 9 enlarge |∂F_s4/∂Q_θ| and |∂F_s5/∂Q_θ|, so the
      pitch weighting becomes a more effective stabiliser at 4 and 5.
    claims: [fig11_q_theta_more_effective]
    rules: [aircraft_tailoring, figures_paper]
    src: [aeroservo.design.sensitivity.index_and_gradient, aeroservo.figures.plots.sensitivity_history_plot]
    data: [results/data/fig10_aircraft_history.csv]
    not_built: the tailoring rules did not run

  - id: fig12
    title: Aircraft poles and channel zeros, modified structure
    images: [results/figures/fig12.png]
    caption: >
      Poles and θ, h̃, α_e channel zeros against airspeed for the aircraft's final (modified)
      structure.
    paper: >
      The modified structure (near x̄ = 4.5, a_e = −0.5) does not stabilise the flutter pole, its
      open-loop flutter speed is even lower, but the zeros have moved away from the flutter poles:
      better controllability.
    claims: [fig12_modified_structure, fig12_open_loop_flutter_lowered, fig12_zeros_separated]
    rules: [aircraft_tailoring, figures_paper]
    src: [aeroservo.design.control.pole_zero_migration, aeroservo.design.control.channel_zeros, aeroservo.figures.plots.pole_zero_plot]
    data: [results/data/fig12_poles_zeros.csv]
    not_built: the tailoring rules did not run

  - id: fig13
    title: Aircraft closed-loop root loci, initial and final design
    images: [results/figures/fig13.png]
    caption: >
      Eigenvalues of A(U) + BG against airspeed for the initial and the final aircraft designs.
    paper: >
      The initial design's instabilities at 4 and 5 are divergences introduced by a law designed
      near uncontrollability; the final design balances flutter at U = 7.04 against a "hump"
      flutter mode near U = 5.
    claims: [fig13_initial_divergence_4_5, fig13_final_flutter_7_04, fig13_hump_near_5]
    rules: [aircraft_tailoring, figures_paper]
    src: [aeroservo.design.control.closed_loop_root_locus, aeroservo.design.control.design_law, aeroservo.figures.plots.root_locus_plot]
    data: [results/data/fig13_root_locus.csv, results/data/fig10_aircraft_history.csv]
    not_built: the tailoring rules did not run
