# One target per configured study, named after it: `snakemake -j2 <name>` builds that study only.
for _root, _study in STUDIES.items():
    if _root == PAPER_ROOT:
        continue

    rule:
        name:
            _study["name"]
        default_target: False
        input:
            study_figures(_root) + study_data(_root),
