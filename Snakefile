# aeroservo: rebuilds every figure of Zeiler & Weisshaar (1988) from the functions in src/.
# This file reads the configuration strictly and includes the pipeline's stages; the one rule here
# is the default target, because Snakemake ignores a default target defined in an included
# file (snakemake/snakemake#2773). Its inputs are listed in workflow/rules/targets.smk.
import os

from snakemake.utils import min_version

from aeroservo.workflow import freeze_heap
from aeroservo.workflow.config_checks import ConfigError, load_yaml

min_version("9.0")
# Snakemake's objects live as long as the run: frozen, no garbage collection traverses them again
# (aeroservo.workflow.freeze_heap; measured in docs/performance.md)
freeze_heap()

CONFIG_FILE = "workflow/config/config.yaml"
# Snakemake's own reader takes a duplicate key silently and names no line: read every config
# file strictly first (the values used are still Snakemake's, merged with --config).
try:
    for _path in [CONFIG_FILE, *workflow.config_settings.configfiles]:
        if os.path.exists(_path):
            load_yaml(_path, "the pipeline's configuration")
except ConfigError as error:
    raise WorkflowError(str(error)) from None


configfile: CONFIG_FILE


# the values are validated in common.smk, with every study's (config_checks.check_config)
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
include: "workflow/rules/answer.smk"


# Before any job (a dry run too): the CPU-time estimate, printed when it is above
# cost_model.report_above_minutes (common.smk)
report_cpu_estimate(ASSUMPTION_VARIANT_JOBS)

# The rules and their jobs live as long as the run: frozen too, before the DAG is built
freeze_heap()
