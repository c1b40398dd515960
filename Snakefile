# aeroservo: rebuilds every figure of Zeiler & Weisshaar (1988) from the functions in src/.
# This file validates the configuration and includes the pipeline's stages; the one rule here
# is the default target, because Snakemake ignores a default target defined in an included
# file (snakemake/snakemake#2773). Its inputs are listed in workflow/rules/targets.smk.
from snakemake.utils import min_version, validate

min_version("9.0")


configfile: "workflow/config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/control.smk"
include: "workflow/rules/targets.smk"


rule all:
    input:
        DEFAULT_TARGETS,


include: "workflow/rules/studies.smk"
include: "workflow/rules/open_loop.smk"
include: "workflow/rules/tailoring.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/assumptions.smk"
include: "workflow/rules/verify.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/search.smk"
