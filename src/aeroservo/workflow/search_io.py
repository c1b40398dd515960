"""Reading the search's tables back (choice cells are JSON text, never numbers)."""
import pandas as pd

from aeroservo.paper.search import parse_dimensions


def dimensions(config):
    """The dimensions of a job's ``params.config``."""
    return parse_dimensions(config, config["reconstruction_search"]["dimensions"])


def read_candidates(path, dims):
    """A candidate table, with each discrete dimension's column read as text."""
    return pd.read_csv(path, dtype={"candidate": str, **{d.name: str for d in dims if not d.numeric}},
                       float_precision="round_trip")


def read_claims(path):
    """A stage's claims (long format)."""
    return pd.read_csv(path, dtype={"candidate": str, "fidelity": str, "id": str, "figure": str, "verdict": str,
                                    "project_value": str}, keep_default_na=False, na_values={"discrepancy": [""]},
                       float_precision="round_trip")
