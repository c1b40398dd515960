"""Adapter: one tailoring run's answer tables, the default beside the best supported candidate
(aeroservo.paper.answer): the airfoil's Figs. 6 and 7, the aircraft's Figs. 10 and 13."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.workflow import search_io
from aeroservo.paper.answer import ANSWER_TABLES, RUN_TABLES, aircraft_answer, airfoil_answer, answer_configs
from aeroservo.pipeline.cases import Case
from aeroservo.paper.supported import check_supported, compared_ids

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
inp = snakemake.input  # noqa: F821
config = dict(p.config)
dims = search_io.dimensions(config)
supported = search_io.read_candidates(inp.supported, dims)
check_supported(supported, [d.name for d in dims], inp.supported)
summary = pd.read_csv(inp.summary, keep_default_na=False, na_values={"value": [""]})
configs = answer_configs(config, dims, supported, summary)
compared = compared_ids(supported)
log.info("%s run: %d candidates (%s), %s side by side", p.run, len(configs), list(configs), compared)
cases = {cid: Case.from_config(c) for cid, c in configs.items()}
tables = (airfoil_answer if p.run == "airfoil" else aircraft_answer)(cases, compared)
for fig in RUN_TABLES[p.run]:
    table = tables[ANSWER_TABLES[fig]]
    adapter.write_csv(table, snakemake.output[fig])  # noqa: F821
    log.info("%s: %d rows", snakemake.output[fig], len(table))  # noqa: F821
