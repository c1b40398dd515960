"""Adapter: the exact-Theodorsen flutter speed beside the Jones model's over Fig. 6's a_e."""
import pandas as pd

import adapter
from aeroservo.cases import airfoil_from_config
from aeroservo.flutter import exact_flutter_table

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
jones = pd.read_csv(snakemake.input.open_boundaries)  # noqa: F821
table = exact_flutter_table(airfoil_from_config(p.airfoil, p.assumptions), jones, p.U_max)
log.info("%d a_e values; status counts %s; max |difference| %.6g", len(table),
         table["status"].value_counts().to_dict(), table["difference [-]"].abs().max())
adapter.write_csv(table, snakemake.output[0])  # noqa: F821
