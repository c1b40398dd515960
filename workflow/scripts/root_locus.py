"""Adapter: closed-loop velocity root loci of a tailoring run's initial and final designs (Figs. 9, 13)."""
import pandas as pd

import adapter
from aeroservo.products import root_locus_table

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
history = pd.read_csv(snakemake.input.history)  # noqa: F821
frame, laws = root_locus_table(p.run, p.U, p.airfoil, p.assumptions, p.control, history, aircraft=p.get("aircraft"))
for label, law in laws.items():
    log.info("%s design: LQR %s", label, law.status)
    if not law.ok:
        log.warning("no usable law for the %s design: %s", label, law.message)
adapter.write_csv(frame, snakemake.output[0])  # noqa: F821
