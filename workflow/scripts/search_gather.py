"""Adapter: a stage's claims gathered from its chunks, in chunk order."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.workflow import search_io

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
frames = [search_io.read_claims(path) for path in snakemake.input.chunks]  # noqa: F821
claims = pd.concat(frames, ignore_index=True)
log.info("%d chunks, %d candidates", len(frames), claims["candidate"].nunique())
adapter.write_csv(claims, snakemake.output[0])  # noqa: F821
