# Figure rendering: data files in, PNG and PDF out (plotting functions from src/aeroservo/plots.py).


rule fig01:
    input:
        script_inputs("schematic", "cases"),
    output:
        geometry="{root}/data/fig01_geometry.csv",
        **figure("fig01"),
    params:
        airfoil=cfg("airfoil"),
        aircraft=cfg("aircraft"),
        assumptions=cfg("assumptions"),
        tail_ratio=cfg("schematic", "tail_ratio"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig01.tsv",
    log:
        "{root}/logs/fig01.log",
    script:
        "../scripts/fig01_schematic.py"


rule fig02:
    input:
        script_inputs("plots"),
        crossings="{root}/data/fig02_crossings.csv",
        boundaries="{root}/data/fig02_boundaries.csv",
    output:
        **figure("fig02"),
    params:
        U_max=cfg("open_loop", "aircraft", "U_max"),
        title=study_title(lambda c: rf"Aircraft, open loop ($\bar x_t = {c['aircraft']['x_tail']:g}$, "
                          rf"$\bar x = {c['aircraft']['x_bar']:g}$): boundaries vs tail size $b_t/b$"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig02.tsv",
    log:
        "{root}/logs/fig02.log",
    script:
        "../scripts/fig02_open_loop_aircraft.py"


rule fig06:
    input:
        script_inputs("plots"),
        open_crossings="{root}/data/fig06_open_loop_crossings.csv",
        open_boundaries="{root}/data/fig06_open_loop_boundaries.csv",
        closed_crossings="{root}/data/fig06_closed_loop_udes{udes}_crossings.csv",
        closed_boundaries="{root}/data/fig06_closed_loop_udes{udes}_boundaries.csv",
        exact_flutter="{root}/data/fig06_exact_flutter.csv",
    output:
        png="{root}/figures/fig06_udes{udes}.png",
        pdf="{root}/figures/fig06_udes{udes}.pdf",
    params:
        U_max=cfg("open_loop", "airfoil", "U_max"),
        title=study_title("Airfoil: stability boundaries"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig06_udes{udes}.tsv",
    log:
        "{root}/logs/fig06_udes{udes}.log",
    script:
        "../scripts/fig06_envelope.py"


rule fig06_paper:
    """Fig. 6 proper is the first configured design speed (the paper's 6.0)."""
    input:
        unpack(first_closed_loop_figure),
    output:
        **figure("fig06"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig06_paper.tsv",
    log:
        "{root}/logs/fig06.log",
    shell:
        "(cp {input.png} {output.png} && cp {input.pdf} {output.pdf}) > {log} 2>&1"


rule fig03:
    input:
        script_inputs("plots"),
        cost="{root}/data/fig03_cost.csv",
        boundaries="{root}/data/fig03_open_loop_boundaries.csv",
    output:
        **figure("fig03"),
    params:
        title=study_title(lambda c: rf"Aircraft (no tail, $\bar x = {c['aircraft']['x_bar']:g}$): LQR cost $J$"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig03.tsv",
    log:
        "{root}/logs/fig03.log",
    script:
        "../scripts/fig_cost_contours.py"


rule fig05:
    input:
        script_inputs("plots"),
        cost="{root}/data/fig05_cost.csv",
        boundaries="{root}/data/fig05_open_loop_boundaries.csv",
    output:
        **figure("fig05"),
    params:
        title=study_title("Airfoil: LQR cost $J$"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig05.tsv",
    log:
        "{root}/logs/fig05.log",
    script:
        "../scripts/fig_cost_contours.py"


rule fig04:
    input:
        script_inputs("plots"),
        data="{root}/data/fig04_poles_zeros.csv",
    output:
        **figure("fig04"),
    params:
        panels="structure",
        time_scale=cfg("airfoil", "omega_h"),
        title=study_title(lambda c: rf"Aircraft (no tail, $\bar x = {c['aircraft']['x_bar']:g}$): poles and channel zeros vs $\bar U$"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig04.tsv",
    log:
        "{root}/logs/fig04.log",
    script:
        "../scripts/fig_pole_zero.py"


rule fig08:
    input:
        script_inputs("plots"),
        data="{root}/data/fig08_poles_zeros.csv",
    output:
        **figure("fig08"),
    params:
        panels="structure",
        time_scale=cfg("airfoil", "omega_h"),
        title=study_title(r"Airfoil: poles and channel zeros vs $\bar U$"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig08.tsv",
    log:
        "{root}/logs/fig08.log",
    script:
        "../scripts/fig_pole_zero.py"


rule fig07:
    input:
        script_inputs("plots"),
        history="{root}/data/fig07_airfoil_history.csv",
    output:
        **figure("fig07"),
    params:
        parameters=cfg("tailoring", "airfoil", "settings", "parameters"),
        title=study_title("Airfoil tailoring: design-cycle history"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig07.tsv",
    log:
        "{root}/logs/fig07.log",
    script:
        "../scripts/fig_tailoring_history.py"


rule fig10:
    input:
        script_inputs("plots"),
        history="{root}/data/fig10_aircraft_history.csv",
    output:
        **figure("fig10"),
    params:
        parameters=cfg("tailoring", "aircraft", "settings", "parameters"),
        title=study_title("Aircraft tailoring (no tail): design-cycle history"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig10.tsv",
    log:
        "{root}/logs/fig10.log",
    script:
        "../scripts/fig_tailoring_history.py"


rule fig11:
    input:
        script_inputs("plots"),
        history="{root}/data/fig10_aircraft_history.csv",
    output:
        **figure("fig11"),
    params:
        parameter="Q_theta",
        title=study_title(r"Aircraft: optimal sensitivities $\partial F_s / \partial Q_\theta$ per design cycle"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig11.tsv",
    log:
        "{root}/logs/fig11.log",
    script:
        "../scripts/fig_sensitivity_history.py"


rule fig09:
    input:
        script_inputs("plots"),
        data="{root}/data/fig09_root_locus.csv",
    output:
        **figure("fig09"),
    params:
        time_scale=cfg("airfoil", "omega_h"),
        title=study_title(r"Airfoil: closed-loop velocity root loci (eigenvalues of $A(\bar U) + BG$)"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig09.tsv",
    log:
        "{root}/logs/fig09.log",
    script:
        "../scripts/fig_root_locus.py"


rule fig13:
    input:
        script_inputs("plots"),
        data="{root}/data/fig13_root_locus.csv",
    output:
        **figure("fig13"),
    params:
        time_scale=cfg("airfoil", "omega_h"),
        title=study_title(r"Aircraft: closed-loop velocity root loci (eigenvalues of $A(\bar U) + BG$)"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig13.tsv",
    log:
        "{root}/logs/fig13.log",
    script:
        "../scripts/fig_root_locus.py"


rule fig12:
    input:
        script_inputs("plots"),
        data="{root}/data/fig12_poles_zeros.csv",
    output:
        **figure("fig12"),
    params:
        panels="structure",
        time_scale=cfg("airfoil", "omega_h"),
        title=study_title(r"Aircraft, modified structure: poles and channel zeros vs $\bar U$"),
    conda:
        ENV
    benchmark:
        "{root}/benchmarks/fig12.tsv",
    log:
        "{root}/logs/fig12.log",
    script:
        "../scripts/fig_pole_zero.py"
