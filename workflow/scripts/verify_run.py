"""Adapter of the rules ``verify_data`` and ``verify`` (workflow/rules/verify.smk): the job is
:func:`aeroservo.workflow.verify_run.run`."""
import sys

from aeroservo.workflow.verify_run import run

sys.exit(run(snakemake))  # noqa: F821 - provided by aeroservo.workflow.job
