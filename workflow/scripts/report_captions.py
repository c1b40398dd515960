"""Adapter: the caption of every figure file in Snakemake's own report, from paper/figures.yaml.

``snakemake --report report.zip`` reads them (the figures are marked with ``report()`` by
``in_report`` in workflow/rules/common.smk); the text is ``aeroservo.tools.reporting.figure_caption_rst``.
"""
import yaml

from aeroservo.workflow import adapter
from aeroservo.tools.reporting import figure_caption_rst

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
with open(snakemake.input.figures, encoding="utf-8") as handle:  # noqa: F821
    figures = {entry["id"]: entry for entry in yaml.safe_load(handle)["figures"]}
for path, item in snakemake.params.captions.items():  # noqa: F821
    adapter.write_text(figure_caption_rst(figures[item["figure"]], item["stem"], item["study"], item["root"],
                                          item["description"], item["any_study"]), path)
log.info("wrote %d captions", len(snakemake.params.captions))  # noqa: F821
