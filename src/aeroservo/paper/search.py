"""The reconstruction search: which set of unstated assumptions does the paper support?

A candidate is one value for each search dimension (a configuration key path such as
``assumptions.body_mass_ratio.value``). Candidates are drawn by a scrambled Sobol sequence with
a fixed seed, applied to the base configuration by a deep merge, and scored by an injected
evaluator ``evaluate(config, fidelity) -> DataFrame`` with one row per claim (columns ``id,
figure, verdict, discrepancy, project_value``). :func:`claims_evaluator` is the project's own
(``aeroservo.pipeline.evaluation.claim_tables`` scored by ``aeroservo.paper.claims.score_claims``); tests inject
cheap synthetic ones.

Score (one definition, :func:`score_candidates`): the sum over the scored claims (every claim
but ``claims.unscored``, those that carry no evidence) of each claim's discrepancy [-] capped at
``cap`` (so one far-off claim cannot outweigh all the others), a pending claim counted as
``cap``. Lower is better; 0 = every claim reproduced.

Stages (:data:`STAGES`), every candidate scored on every claim (``"full"``): ``full`` (today's
default and ``candidates`` Sobol points of ``seed``) and ``second_seed`` (an independent Sobol
sample, to see whether the same reconstruction comes out). There is no cheaper screening stage:
issue 16 measured a Spearman rank correlation of -0.26 between the screen and the full score.

Adoption (paper/model.md §20, fixed in the configuration before any run): figure-level
cross-validation (:func:`leave_one_figure_out`, :func:`cross_validated_adoption`). Reported
beside it: the fixed-partition rule over seeded random held-out partitions
(:func:`random_partitions`), the second seed (:func:`same_reconstruction`), and per dimension
which values the tied candidates share (:func:`degeneracy`).

Pure: mappings and DataFrames in and out, no files.
"""
from __future__ import annotations

import copy
import importlib
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

# the configuration's merges are the case's (aeroservo.pipeline.cases); the search applies them
from ..pipeline.cases import deep_merge, get_key, nested

__all__ = ["SCALES", "STAGES", "STAGE_FIDELITY", "ADOPTION_RULES", "CLAIM_COLUMNS", "Dimension", "Sample",
           "parse_dimensions", "validate_search", "resolve_evaluator", "claims_evaluator",
           "evaluator_claim_ids", "sobol_units", "candidate_table", "default_candidate", "stage_count",
           "candidate_config", "evaluate_candidates", "scored_ids", "capped_matrix", "score_candidates", "ranked",
           "candidates_wide", "tied_candidates", "degeneracy", "leave_one_figure_out", "cross_validated_adoption",
           "random_partitions", "same_reconstruction", "never_reproduced", "lost_claims", "search_summary",
           "stage_candidates", "chunk_rows", "n_chunks", "summary_settings", "search_outputs", "run_search"]

SCALES = ("linear", "log")
#: The sampled stages: ``full`` (the default and ``candidates`` Sobol points), ``second_seed``.
STAGES = ("full", "second_seed")
#: The claim set each stage evaluates: every claim, always.
STAGE_FIDELITY = {"full": "full", "second_seed": "full"}
#: ``reconstruction_search.adoption.rule`` values.
ADOPTION_RULES = ("figure_cross_validation",)
#: Columns an evaluator returns (extra columns, e.g. ``evidence``, are dropped).
CLAIM_COLUMNS = ("id", "figure", "verdict", "discrepancy", "project_value")
#: Candidate id of today's configuration (evaluated once, in the ``full`` stage; part of every pool).
DEFAULT_ID = "default"


@dataclass(frozen=True)
class Dimension:
    """One search dimension.

    Attributes
    ----------
    name : str
        Column name in the candidate tables.
    key : str
        Dotted configuration key path the value is written to.
    lo, hi : float or None
        Range of a numeric dimension [units of the value at ``key``] (``lo < hi``; ``lo > 0``
        for ``scale = "log"``).
    scale : str or None
        ``"linear"`` or ``"log"`` (numeric dimensions).
    choices : tuple or None
        The values of a discrete dimension (any YAML values, e.g. lists of speeds).
    source : str
        Why this range.
    aliases : tuple of (str, float)
        Named values of a numeric key and their numbers (``lqr_weighting``'s ``"omega_h"`` = 50),
        so that a configuration holding a name (today's default) has a place on the range.
    """

    name: str
    key: str
    lo: float | None = None
    hi: float | None = None
    scale: str | None = None
    choices: tuple | None = None
    source: str = ""
    aliases: tuple = ()

    def number(self, value) -> float:
        """A numeric dimension's value as a number (a named value through :attr:`aliases`)."""
        names = dict(self.aliases)
        if isinstance(value, str) and value not in names:
            raise ValueError(f"reconstruction_search.dimensions.{self.name}: value {value!r} at {self.key} is "
                             f"neither a number nor one of its aliases {sorted(names)}")
        return float(names.get(value, value))

    @property
    def numeric(self) -> bool:
        return self.choices is None

    def value(self, u: float):
        """The value at unit coordinate ``u`` in [0, 1] (a choice: the cell ``floor(u n)``)."""
        if not self.numeric:
            return copy.deepcopy(self.choices[min(int(u * len(self.choices)), len(self.choices) - 1)])
        if self.scale == "log":
            return float(self.lo * (self.hi / self.lo) ** u)
        return float(self.lo + (self.hi - self.lo) * u)

    def unit(self, value) -> float:
        """Inverse of :meth:`value` (a choice: its cell centre; NaN for a value not among them)."""
        if not self.numeric:
            texts = [encode(c) for c in self.choices]
            text = encode(value)
            return (texts.index(text) + 0.5) / len(texts) if text in texts else math.nan
        if self.scale == "log":
            return math.log(self.number(value) / self.lo) / math.log(self.hi / self.lo)
        return (self.number(value) - self.lo) / (self.hi - self.lo)


def encode(value) -> str:
    """Canonical text of a choice value (JSON, keys sorted) for tables and comparisons."""
    return json.dumps(value, sort_keys=True)


def _cell(dimension: Dimension, value):
    """A value as stored in a candidate table: a float, or a choice's JSON text."""
    return dimension.number(value) if dimension.numeric else encode(value)


def _uncell(dimension: Dimension, cell):
    return float(cell) if dimension.numeric else json.loads(cell)


def _assumption_range(config: Mapping, key: str):
    """``[min, max]`` of the assumption whose value ``key`` sets (``assumptions.<name>.value``), or
    None: a numeric assumption states its range once, where it is defined."""
    parts = key.split(".")
    if len(parts) == 3 and parts[0] == "assumptions" and parts[2] == "value":
        span = config["assumptions"][parts[1]].get("range")
        if span is not None:
            return [span["min"], span["max"]]
    return None


def _parse_dimension(config: Mapping, name: str, spec: Mapping) -> Dimension:
    where = f"reconstruction_search.dimensions.{name}"
    key = spec.get("key")
    try:
        get_key(config, key)
    except (KeyError, AttributeError) as error:
        raise ValueError(f"{where}: unknown key {key!r} ({error.args[0] if error.args else error})") from None
    if "range" not in spec and "choices" not in spec and _assumption_range(config, key) is not None:
        spec = {**spec, "range": _assumption_range(config, key)}
    if ("range" in spec) == ("choices" in spec):
        raise ValueError(f"{where}: give exactly one of `range: [lo, hi]` and `choices: [...]` "
                         "(a key assumptions.<name>.value without either takes that assumption's range)")
    if "choices" in spec:
        choices = tuple(spec["choices"])
        if not choices:
            raise ValueError(f"{where}: empty choices")
        if len({encode(c) for c in choices}) < len(choices):
            raise ValueError(f"{where}: repeated choices {list(choices)}")
        return Dimension(name, key, choices=choices, source=spec.get("source", ""))
    lo, hi = (float(v) for v in spec["range"])
    scale = spec.get("scale", "linear")
    if scale not in SCALES:
        raise ValueError(f"{where}: scale {scale!r} must be one of {SCALES}")
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ValueError(f"{where}: range [{lo}, {hi}] needs finite lo < hi")
    if scale == "log" and lo <= 0:
        raise ValueError(f"{where}: log range [{lo}, {hi}] needs lo > 0")
    aliases = tuple(sorted((str(k), float(v)) for k, v in (spec.get("aliases") or {}).items()))
    return Dimension(name, key, lo, hi, scale, source=spec.get("source", ""), aliases=aliases)


def parse_dimensions(config: Mapping, dimensions: Mapping[str, Mapping]) -> tuple[Dimension, ...]:
    """The search dimensions of ``reconstruction_search.dimensions``, checked against ``config``.

    Parameters
    ----------
    config : mapping
        The full configuration (every dimension's ``key`` must be in it).
    dimensions : mapping of str to mapping
        Specification by dimension name: ``key``, and either ``range: [lo, hi]`` (optional
        ``scale``, ``aliases``) or ``choices``; optional ``source``. A dimension on a numeric
        assumption (``assumptions.<name>.value``) without either takes that assumption's
        ``range``.

    Raises
    ------
    ValueError
        Naming the dimension: a key path not in ``config``, both or neither of range and
        choices, ``lo >= hi``, a log range with ``lo <= 0``, empty or repeated choices, or two
        dimensions on one key.
    """
    if not dimensions:
        raise ValueError("reconstruction_search.dimensions: at least one dimension is needed")
    out = tuple(_parse_dimension(config, name, spec) for name, spec in dimensions.items())
    keys = [d.key for d in out]
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:
        raise ValueError(f"reconstruction_search.dimensions: key(s) {repeated} searched by more than one dimension")
    return out


def _is_power_of_two(n: int) -> bool:
    return n >= 1 and n & (n - 1) == 0


def _check_ids(where: str, ids: Sequence[str], claim_ids: Sequence[str]) -> None:
    unknown = sorted(set(ids) - set(claim_ids))
    repeated = sorted({i for i in ids if list(ids).count(i) > 1})
    if unknown or repeated:
        raise ValueError(f"{where}: unknown or repeated claim id(s) {unknown or repeated}; known: {sorted(claim_ids)}")


def validate_search(config: Mapping, claim_ids: Sequence[str]) -> tuple[Dimension, ...]:
    """Check the ``reconstruction_search`` section before any job runs; return its dimensions.

    Parameters
    ----------
    config : mapping
        The full configuration.
    claim_ids : sequence of str
        Every claim id the evaluator can return (the unscored ids must be among them).

    Raises
    ------
    ValueError
        Naming the offending key: a Sobol count that is not a power of 2 (``candidates``;
        ``second_seed.candidates`` may also be 0), unknown or repeated unscored claim ids, an
        adoption rule not in :data:`ADOPTION_RULES`, ``scale`` or ``aliases`` with ``choices``,
        aliases on a key that is not an assumption's value, a grid override on a key not in the
        configuration, and every error of :func:`parse_dimensions`.
    """
    section = config["reconstruction_search"]
    for key in ("candidates", "second_seed.candidates"):
        n = get_key(section, key)
        if not _is_power_of_two(n) and not (n == 0 and key != "candidates"):
            raise ValueError(f"reconstruction_search.{key} = {n}: must be a power of 2 (Sobol balance)"
                             + ("" if key == "candidates" else " or 0"))
    _check_ids("reconstruction_search.claims.unscored", section["claims"]["unscored"], claim_ids)
    rule = section["adoption"]["rule"]
    if rule not in ADOPTION_RULES:
        raise ValueError(f"reconstruction_search.adoption.rule = {rule!r}: must be one of {ADOPTION_RULES}")
    for name, spec in section["dimensions"].items():
        where = f"reconstruction_search.dimensions.{name}"
        ignored = [k for k in ("scale", "aliases") if k in spec and "choices" in spec]
        if ignored:
            raise ValueError(f"{where}: {' and '.join(ignored)} given with choices; they apply to a numeric "
                             "`range` only (a choice is taken as written)")
        parts = str(spec.get("key")).split(".")
        if "aliases" in spec and not (len(parts) == 3 and parts[0] == "assumptions" and parts[2] == "value"):
            raise ValueError(f"{where}.aliases: key {spec.get('key')!r} is not an assumption's value "
                             "(assumptions.<name>.value); aliases name an assumption's named values, so only "
                             "such a dimension takes them")
    for key in section["grids"]:
        try:
            get_key(config, key)
        except KeyError as error:
            raise ValueError(f"reconstruction_search.grids: {error.args[0]}") from None
    return parse_dimensions(config, section["dimensions"])


def resolve_evaluator(spec: str) -> Callable[[Mapping, str], pd.DataFrame]:
    """The function named by ``"module:function"`` (``reconstruction_search.evaluator``).

    Parameters
    ----------
    spec : str
        ``"module:function"``, e.g. ``"aeroservo.paper.search:claims_evaluator"``.
    """
    module, _, name = spec.partition(":")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError, ValueError) as error:
        raise ValueError(f"reconstruction_search.evaluator = {spec!r}: cannot import ({error})") from None


def claims_evaluator(config: Mapping, fidelity: str) -> pd.DataFrame:
    """The project's claims decidable at ``fidelity``, scored from tables built in-process.

    Parameters
    ----------
    config : mapping
        A full configuration (structure of ``workflow/config/config.yaml``).
    fidelity : str
        ``"screen"`` or ``"full"`` (:data:`aeroservo.pipeline.evaluation.FIDELITIES`).

    Returns
    -------
    DataFrame
        :data:`CLAIM_COLUMNS`, one row per claim (those without evidence too: the search
        leaves ``claims.unscored`` out of its scores and reports them).
    """
    from ..pipeline.cases import Case
    from .claims import claim_context, claims_at, score_claims
    from ..pipeline.evaluation import claim_tables

    case = Case.from_config(config)
    scores = score_claims(claim_tables(case, fidelity), claim_context(case), ids=claims_at(fidelity))
    return scores.rename(columns={"discrepancy [-]": "discrepancy"})


def _registry_ids() -> tuple[str, ...]:
    from .claims import CLAIMS

    return tuple(CLAIMS)


def evaluator_claim_ids(evaluate) -> tuple[str, ...]:
    """The claim ids an evaluator can return: its ``claim_ids`` attribute, else the registry's.

    Parameters
    ----------
    evaluate : callable
        An evaluator ``evaluate(config, fidelity) -> DataFrame``.
    """
    ids = getattr(evaluate, "claim_ids", None)
    return tuple(ids) if isinstance(ids, (list, tuple)) else _registry_ids()


def sobol_units(n_dims: int, n: int, seed: int) -> np.ndarray:
    """``n`` scrambled Sobol points in [0, 1)^n_dims (``n`` a power of 2), fixed by ``seed``.

    Parameters
    ----------
    n_dims : int
        Number of coordinates per point (search dimensions).
    n : int
        Number of points, a power of 2.
    seed : int
        Seed of the scrambling.
    """
    if not _is_power_of_two(n):
        raise ValueError(f"Sobol sample size {n}: must be a power of 2")
    # imported here: scipy.stats takes about 1 s to import, and every Snakemake start-up imports
    # this module (the config checks share deep_merge)
    from scipy.stats import qmc

    return qmc.Sobol(d=n_dims, scramble=True, seed=seed).random_base2(int(math.log2(n)))


def candidate_table(dimensions: Sequence[Dimension], units: np.ndarray, prefix: str) -> pd.DataFrame:
    """Candidates from unit coordinates: ``candidate`` id (``<prefix><index>``) and one column per dimension.

    Parameters
    ----------
    dimensions : sequence of Dimension
        The search dimensions, in column order.
    units : ndarray
        Unit coordinates in [0, 1] [-], shape ``(n_candidates, len(dimensions))``.
    prefix : str
        Start of each candidate id (``"s"`` the first sample, ``"t"`` the second seed's).
    """
    width = max(4, len(str(len(units))))
    rows = [{"candidate": f"{prefix}{i:0{width}d}", **{d.name: _cell(d, d.value(u)) for d, u in zip(dimensions, row)}}
            for i, row in enumerate(units)]
    return pd.DataFrame(rows, columns=["candidate", *(d.name for d in dimensions)])


def default_candidate(config: Mapping, dimensions: Sequence[Dimension]) -> pd.DataFrame:
    """Today's configuration as a candidate row (id :data:`DEFAULT_ID`).

    Parameters
    ----------
    config : mapping
        The full configuration whose values at the dimensions' keys are read.
    dimensions : sequence of Dimension
        The search dimensions, in column order.
    """
    row = {"candidate": DEFAULT_ID, **{d.name: _cell(d, get_key(config, d.key)) for d in dimensions}}
    return pd.DataFrame([row], columns=["candidate", *(d.name for d in dimensions)])


def stage_count(section: Mapping, stage: str) -> int:
    """How many candidates a stage evaluates (``full`` includes the default).

    Parameters
    ----------
    section : mapping
        The ``reconstruction_search`` configuration section.
    stage : str
        One of :data:`STAGES`.
    """
    if stage not in STAGES:
        raise ValueError(f"unknown stage {stage!r}: must be one of {STAGES}")
    return section["candidates"] + 1 if stage == "full" else section["second_seed"]["candidates"]


def candidate_config(base: Mapping, dimensions: Sequence[Dimension], row: Mapping, grids: Mapping) -> dict:
    """The configuration of one candidate: ``base``, then the search's grid overrides, then its values.

    Parameters
    ----------
    base : mapping
        The full configuration.
    dimensions : sequence of Dimension
        The search dimensions.
    row : mapping
        One candidate-table row (cells as in :func:`candidate_table`).
    grids : mapping
        Grid overrides by dotted key path (``reconstruction_search.grids``).
    """
    values = {d.key: _uncell(d, row[d.name]) for d in dimensions}
    return deep_merge(deep_merge(base, nested(grids)), nested(values))


def evaluate_candidates(base: Mapping, dimensions: Sequence[Dimension], candidates: pd.DataFrame, fidelity: str,
                        evaluate: Callable[[Mapping, str], pd.DataFrame], grids: Mapping) -> pd.DataFrame:
    """Every claim of every candidate at ``fidelity``, long format.

    Parameters
    ----------
    base : mapping
        The full configuration every candidate starts from.
    dimensions : sequence of Dimension
        The search dimensions, columns of ``candidates``.
    candidates : DataFrame
        Candidate table (:func:`candidate_table`, :func:`default_candidate`).
    fidelity : str
        Claim set passed to ``evaluate`` (the search passes ``"full"``).
    evaluate : callable
        ``evaluate(config, fidelity) -> DataFrame`` with at least :data:`CLAIM_COLUMNS`.
    grids : mapping
        Grid overrides by dotted key path (see :func:`candidate_config`).

    Returns
    -------
    DataFrame
        ``candidate``, ``fidelity`` and :data:`CLAIM_COLUMNS`, candidates in table order, claims
        in the evaluator's order. Each candidate is evaluated on its own (rows do not depend on
        which others share the call, so any chunking gives the same rows).
    """
    frames = [pd.DataFrame(columns=["candidate", "fidelity", *CLAIM_COLUMNS])]
    for row in candidates.to_dict("records"):
        scores = evaluate(candidate_config(base, dimensions, row, grids), fidelity)
        missing = [c for c in CLAIM_COLUMNS if c not in scores.columns]
        if missing:
            raise ValueError(f"evaluator returned no column(s) {missing} for candidate {row['candidate']}")
        frame = scores.loc[:, list(CLAIM_COLUMNS)].copy()
        frame.insert(0, "fidelity", fidelity)
        frame.insert(0, "candidate", row["candidate"])
        frames.append(frame)
    return pd.concat(frames[1:], ignore_index=True) if len(frames) > 1 else frames[0]


def scored_ids(section: Mapping, claim_ids: Sequence[str]) -> list[str]:
    """The claim ids that count in every score: all but ``claims.unscored`` (claims carrying no evidence).

    Parameters
    ----------
    section : mapping
        The ``reconstruction_search`` configuration section.
    claim_ids : sequence of str
        Every claim id evaluated, in order.
    """
    unscored = set(section["claims"]["unscored"])
    return [i for i in claim_ids if i not in unscored]


def capped_matrix(long: pd.DataFrame, ids: Sequence[str], cap: float) -> pd.DataFrame:
    """Capped discrepancy [-] of each candidate (rows, order of first appearance) on each claim of ``ids`` (columns).

    A claim's discrepancy counts at most ``cap``; a pending claim (NaN) or one the evaluator did
    not return for a candidate counts as ``cap``.

    Parameters
    ----------
    long : DataFrame
        Claims of the candidates (:func:`evaluate_candidates`).
    ids : sequence of str
        The claim ids, in column order.
    cap : float
        Largest discrepancy one claim contributes [-].
    """
    order = list(pd.unique(long["candidate"]))
    part = long[long["id"].isin(list(ids))]
    wide = part.pivot(index="candidate", columns="id", values="discrepancy").astype(float)
    return wide.reindex(index=order, columns=list(ids)).clip(upper=cap).fillna(cap)


def score_candidates(long: pd.DataFrame, ids: Sequence[str], cap: float) -> pd.DataFrame:
    """Each candidate's score: the capped discrepancies of the claims ``ids`` summed (lower is better).

    Parameters
    ----------
    long : DataFrame
        Claims of the candidates (:func:`evaluate_candidates`).
    ids : sequence of str
        The scored claim ids (:func:`scored_ids`).
    cap : float
        Largest discrepancy one claim contributes; a pending claim counts as ``cap`` [-].

    Returns
    -------
    DataFrame
        ``candidate``, ``score [-]``, ``n_scored``, ``n_reproduced`` (scored claims reproduced),
        in the order candidates first appear.
    """
    matrix = capped_matrix(long, ids, cap)
    reproduced = long[long["id"].isin(list(ids)) & long["verdict"].eq("reproduced")].groupby("candidate").size()
    return pd.DataFrame({"candidate": matrix.index, "score [-]": matrix.sum(axis=1).to_numpy(),
                         "n_scored": len(ids),
                         "n_reproduced": reproduced.reindex(matrix.index).fillna(0).astype(int).to_numpy()})


def ranked(scores: pd.DataFrame, column: str = "score [-]") -> pd.DataFrame:
    """``scores`` best first (lowest ``column``; ties keep table order, so ranking is deterministic).

    Parameters
    ----------
    scores : DataFrame
        Scores (:func:`score_candidates`).
    column : str
        The score column to rank by.
    """
    return scores.sort_values(column, kind="stable").reset_index(drop=True)


def candidates_wide(candidates: pd.DataFrame, long: pd.DataFrame, scores: pd.DataFrame, stage: str) -> pd.DataFrame:
    """One row per candidate: its values, stage, fidelity, score, and each claim's verdict, discrepancy and value.

    Parameters
    ----------
    candidates : DataFrame
        The stage's candidate values.
    long : DataFrame
        Their claims (:func:`evaluate_candidates`).
    scores : DataFrame
        Their scores (:func:`score_candidates`).
    stage : str
        One of :data:`STAGES`.
    """
    ids = list(pd.unique(long["id"]))
    tables = {what: long.pivot(index="candidate", columns="id", values=source)
              for what, source in (("verdict", "verdict"), ("discrepancy [-]", "discrepancy"), ("value", "project_value"))}
    tables["discrepancy [-]"] = tables["discrepancy [-]"].astype(float)
    pivot = tables["verdict"]
    columns = {f"{i}: {what}": table[i] for i in ids for what, table in tables.items()}
    claims = pd.DataFrame(columns, index=pivot.index)
    out = candidates.merge(scores, on="candidate", how="inner")
    out.insert(1, "stage", stage)
    out.insert(2, "fidelity", STAGE_FIDELITY[stage])
    return out.merge(claims, left_on="candidate", right_index=True, how="left")


# ---------------------------------------------------------------------------------------------
# The adoption rule and its checks (paper/model.md §20): scored claims only
# ---------------------------------------------------------------------------------------------

VERDICT_RANK = {"reproduced": 0, "qualitatively": 1, "not": 2, "pending": 3}


def tied_candidates(scores: pd.DataFrame, tolerance: float) -> list[str]:
    """Ids of the candidates whose score is within ``tolerance`` [-] of the best, best first.

    Parameters
    ----------
    scores : DataFrame
        Scores (:func:`score_candidates`).
    tolerance : float
        Score distance from the best within which a candidate ties [-].
    """
    order = ranked(scores)
    best = order["score [-]"].iloc[0]
    return list(order.loc[order["score [-]"] <= best + tolerance, "candidate"])


def _tied_span(d: Dimension, values: Sequence) -> tuple[float, str]:
    """Spread [-], and the tied values as text: a numeric range, or the tied choices in choice order."""
    if d.numeric:
        units = [d.unit(v) for v in values]
        numbers = [d.number(v) for v in values]
        return float(max(units) - min(units)), f"{min(numbers):.4g} .. {max(numbers):.4g}"
    texts = {encode(v) for v in values}
    tied = [encode(c) for c in d.choices if encode(c) in texts]
    spread = (len(tied) - 1) / (len(d.choices) - 1) if len(d.choices) > 1 else 0.0
    return spread, " | ".join(tied)


def degeneracy(dimensions: Sequence[Dimension], candidates: pd.DataFrame, scores: pd.DataFrame, tolerance: float,
               pinned_spread: float) -> pd.DataFrame:
    """Which values the evidence pins: the spread of each dimension over the near-best (tied) set.

    The tied set is every candidate whose score is within ``tolerance`` [-] of the best.
    Spread [-]: for a numeric dimension the width of its tied values in unit coordinates (0 =
    one value, 1 = the whole range); for a discrete one (distinct choices - 1) / (choices - 1)
    (0 = one choice, 1 = every choice). ``pinned`` when the spread is at most ``pinned_spread``,
    ``free`` otherwise; ``undetermined`` when fewer than 2 candidates tie (one point says nothing
    about a spread).

    Parameters
    ----------
    dimensions : sequence of Dimension
        The search dimensions.
    candidates : DataFrame
        Candidate values.
    scores : DataFrame
        Their scores (:func:`score_candidates`).
    tolerance : float
        Score distance from the best within which a candidate ties [-].
    pinned_spread : float
        Largest spread still called ``pinned`` [-].

    Returns
    -------
    DataFrame
        ``dimension``, ``best``, ``n_tied``, ``spread [-]``, ``status``, ``tied`` (the tied values:
        ``lo .. hi`` of a numeric dimension, the tied choices of a discrete one).
    """
    tied = candidates.set_index("candidate").loc[tied_candidates(scores, tolerance)]
    best = tied.iloc[0]
    rows = []
    for d in dimensions:
        spread, text = _tied_span(d, [_uncell(d, cell) for cell in tied[d.name]])
        status = "undetermined" if len(tied) < 2 else ("pinned" if spread <= pinned_spread else "free")
        rows.append({"dimension": d.name, "best": best[d.name], "n_tied": len(tied), "spread [-]": spread,
                     "status": status, "tied": text})
    return pd.DataFrame(rows)


def _figures(long: pd.DataFrame, ids: Sequence[str]) -> dict[str, list[str]]:
    """The scored claim ids of each figure, figures in order of first appearance."""
    figure_of = dict(zip(long["id"], long["figure"]))
    out: dict[str, list[str]] = {}
    for i in ids:
        out.setdefault(figure_of[i], []).append(i)
    return out


def leave_one_figure_out(long: pd.DataFrame, cap: float, ids: Sequence[str] | None = None) -> pd.DataFrame:
    """Figure-level cross-validation: for each figure, the best candidate on the other figures' claims,
    scored on that figure.

    Parameters
    ----------
    long : DataFrame
        Claims of the candidates (:func:`evaluate_candidates`); the candidates are the pool the
        procedure chooses from.
    cap : float
        Largest discrepancy one claim contributes; a pending claim counts as ``cap`` [-].
    ids : sequence of str, optional
        The scored claim ids (every claim of ``long`` when None).

    Returns
    -------
    DataFrame
        ``figure``, ``chosen``, ``other_figures_score [-]``, ``left_out_score [-]``,
        ``default_left_out_score [-]`` (NaN without a default row), one row per figure in
        order of first appearance. The chosen candidate is the first of the minima in candidate
        order.
    """
    ids = list(pd.unique(long["id"])) if ids is None else list(ids)
    matrix = capped_matrix(long, ids, cap)
    per_figure = pd.DataFrame({f: matrix[members].sum(axis=1) for f, members in _figures(long, ids).items()})
    total = per_figure.sum(axis=1)
    rows = []
    for figure in per_figure.columns:
        others = total - per_figure[figure]
        chosen = others.idxmin()
        default = per_figure[figure].get(DEFAULT_ID, math.nan)
        rows.append({"figure": figure, "chosen": chosen, "other_figures_score [-]": float(others[chosen]),
                     "left_out_score [-]": float(per_figure.at[chosen, figure]),
                     "default_left_out_score [-]": float(default)})
    return pd.DataFrame(rows, columns=["figure", "chosen", "other_figures_score [-]", "left_out_score [-]",
                                       "default_left_out_score [-]"])


def cross_validated_adoption(table: pd.DataFrame, margin: float) -> dict:
    """The adoption rule on a :func:`leave_one_figure_out` table.

    Parameters
    ----------
    table : DataFrame
        One row per figure (:func:`leave_one_figure_out`).
    margin : float
        The procedure's total must be below the default's by more than this [-].

    Returns
    -------
    dict
        ``procedure_total`` (each figure scored by the candidate chosen without it), ``default_total``
        (the default on the same claims), ``adopt`` (``procedure_total < default_total - margin``).
    """
    procedure, default = float(table["left_out_score [-]"].sum()), float(table["default_left_out_score [-]"].sum())
    return {"procedure_total": procedure, "default_total": default, "adopt": procedure < default - margin}


def random_partitions(long: pd.DataFrame, ids: Sequence[str], cap: float, n: int, seed: int) -> pd.DataFrame:
    """The fixed-partition rule over ``n`` seeded random one-per-figure held-out partitions.

    Each partition holds out one scored claim of every figure with two or more (chosen uniformly,
    figures in order of first appearance) and fits the rest. Under it the best candidate on the
    fit claims is adopted when it beats the default on them and its held-out score is at most
    the default's (the rule of issue 9's search).

    Parameters
    ----------
    long : DataFrame
        Claims of the candidates (:func:`evaluate_candidates`), including the default's.
    ids : sequence of str
        The scored claim ids.
    cap : float
        Largest discrepancy one claim contributes [-].
    n : int
        Number of partitions.
    seed : int
        Seed of the partitions' generator (``numpy.random.default_rng``).

    Returns
    -------
    DataFrame
        ``partition``, ``held_out`` (ids joined by spaces), ``best``, ``fit_score [-]``,
        ``held_out_score [-]``, ``default_fit_score [-]``, ``default_held_out_score [-]``, ``adopt``.
    """
    ids = list(ids)
    matrix = capped_matrix(long, ids, cap)
    values, names = matrix.to_numpy(), list(matrix.index)
    d = names.index(DEFAULT_ID)
    column = {i: k for k, i in enumerate(ids)}
    figures = [members for members in _figures(long, ids).values() if len(members) >= 2]
    rng = np.random.default_rng(seed)
    total = values.sum(axis=1)
    rows = []
    for p in range(n):
        held = [members[int(rng.integers(len(members)))] for members in figures]
        held_score = values[:, [column[i] for i in held]].sum(axis=1)
        fit = total - held_score
        b = int(np.argmin(fit))
        adopt = b != d and fit[b] < fit[d] and held_score[b] <= held_score[d]
        rows.append({"partition": p, "held_out": " ".join(held), "best": names[b], "fit_score [-]": fit[b],
                     "held_out_score [-]": held_score[b], "default_fit_score [-]": fit[d],
                     "default_held_out_score [-]": held_score[d], "adopt": bool(adopt)})
    return pd.DataFrame(rows)


def same_reconstruction(dimensions: Sequence[Dimension], tied: pd.DataFrame, other: Mapping,
                        pinned_spread: float) -> pd.DataFrame:
    """Whether another sample's best candidate lies within one sample's degeneracy spread, per dimension.

    A numeric value agrees when its unit coordinate lies within the tied values' unit range,
    widened symmetrically to at least ``pinned_spread`` (so a pinned value has a window of
    that width); a choice agrees when it is among the tied choices.

    Parameters
    ----------
    dimensions : sequence of Dimension
        The search dimensions.
    tied : DataFrame
        Values of the first sample's tied candidates (:func:`tied_candidates`).
    other : mapping
        The other sample's best candidate (a candidate-table row).
    pinned_spread : float
        Smallest window width [-] in unit coordinates.

    Returns
    -------
    DataFrame
        ``dimension``, ``value`` (the other best's, as stored), ``agrees``, ``window`` (text).
    """
    rows = []
    for d in dimensions:
        values = [_uncell(d, cell) for cell in tied[d.name]]
        mine = _uncell(d, other[d.name])
        if d.numeric:
            units = [d.unit(v) for v in values]
            lo, hi = min(units), max(units)
            widen = max(0.0, pinned_spread - (hi - lo)) / 2
            lo, hi = max(lo - widen, 0.0), min(hi + widen, 1.0)
            agrees = lo - 1e-12 <= d.unit(mine) <= hi + 1e-12
            window = f"unit {lo:.3f} .. {hi:.3f} ({d.value(lo):.4g} .. {d.value(hi):.4g})"
        else:
            texts = [encode(c) for c in d.choices if encode(c) in {encode(v) for v in values}]
            agrees, window = encode(mine) in texts, " | ".join(texts)
        rows.append({"dimension": d.name, "value": other[d.name], "agrees": bool(agrees), "window": window})
    return pd.DataFrame(rows)


def never_reproduced(long: pd.DataFrame) -> pd.DataFrame:
    """Claims that no candidate reproduces, with the closest candidate (least discrepancy) and its value.

    Parameters
    ----------
    long : DataFrame
        Claims of every evaluated candidate (:func:`evaluate_candidates`).

    Returns
    -------
    DataFrame
        ``id``, ``figure``, ``closest``, ``discrepancy [-]``, ``verdict``, ``project_value``.
    """
    rows = []
    for claim_id, part in long.groupby("id", sort=False):
        if part["verdict"].eq("reproduced").any():
            continue
        known = part.dropna(subset=["discrepancy"])
        best = (known if len(known) else part).sort_values("discrepancy", kind="stable").iloc[0]
        rows.append({"id": claim_id, "figure": best["figure"], "closest": best["candidate"],
                     "discrepancy [-]": float(best["discrepancy"]), "verdict": best["verdict"],
                     "project_value": best["project_value"]})
    return pd.DataFrame(rows, columns=["id", "figure", "closest", "discrepancy [-]", "verdict", "project_value"])


def lost_claims(long: pd.DataFrame, candidate: str, cap: float, against: str = DEFAULT_ID) -> pd.DataFrame:
    """Claims on which ``candidate`` does worse than ``against`` (a worse verdict, or a larger capped discrepancy).

    Parameters
    ----------
    long : DataFrame
        Claims of the candidates (:func:`evaluate_candidates`).
    candidate : str
        Id of the candidate examined.
    cap : float
        Largest discrepancy one claim contributes; a pending claim counts as ``cap`` [-].
    against : str
        Id of the candidate compared with (today's default unless given).

    Returns
    -------
    DataFrame
        ``id``, ``figure``, ``verdict``, ``discrepancy [-]``, ``project_value`` of the candidate
        and ``default_verdict``, ``default_discrepancy [-]``, ``default_value``.
    """
    mine = long[long["candidate"] == candidate].set_index("id")
    theirs = long[long["candidate"] == against].set_index("id")
    rows = []
    for claim_id in mine.index.intersection(theirs.index, sort=False):
        a, b = mine.loc[claim_id], theirs.loc[claim_id]
        da, db = (min(float(x), cap) if pd.notna(x) else cap for x in (a["discrepancy"], b["discrepancy"]))
        if VERDICT_RANK[a["verdict"]] > VERDICT_RANK[b["verdict"]] or da > db:
            rows.append({"id": claim_id, "figure": a["figure"], "verdict": a["verdict"], "discrepancy [-]": da,
                         "project_value": a["project_value"], "default_verdict": b["verdict"],
                         "default_discrepancy [-]": db, "default_value": b["project_value"]})
    return pd.DataFrame(rows, columns=["id", "figure", "verdict", "discrepancy [-]", "project_value",
                                       "default_verdict", "default_discrepancy [-]", "default_value"])


def _row(section: str, item: str, value=math.nan, detail: str = "") -> dict:
    return {"section": section, "item": item, "value": float(value), "detail": detail}


@dataclass(frozen=True)
class Sample:
    """One globally sampled pool the procedure chooses from: today's default and one Sobol sample.

    Attributes
    ----------
    stage : str
        Its stage (:data:`STAGES`).
    values : DataFrame
        Candidate values, the default first.
    long : DataFrame
        Their claims (:func:`evaluate_candidates`).
    """

    stage: str
    values: pd.DataFrame
    long: pd.DataFrame


def _verdict_rows(sample: Sample, ids: Sequence[str], settings: Mapping) -> tuple[list[dict], pd.DataFrame]:
    cap, margin = settings["cap"], settings["margin"]
    scores = score_candidates(sample.long, ids, cap)
    best = ranked(scores).iloc[0]
    default = scores.set_index("candidate").loc[DEFAULT_ID]
    table = leave_one_figure_out(sample.long, cap, ids)
    rule = cross_validated_adoption(table, margin)
    adopt = rule["adopt"] and best["candidate"] != DEFAULT_ID
    rows = [_row("verdict", "rule", margin, "figure_cross_validation: for each figure the best candidate on the other "
                 "figures' scored claims, scored on that figure; adopt when the total beats the default's by more "
                 f"than {margin:g} (paper/model.md §20)"),
            _row("verdict", "best_candidate", best["score [-]"], str(best["candidate"])),
            _row("verdict", "cross_validated_total", rule["procedure_total"],
                 f"{len(table)} figures, each scored by the candidate chosen without it; default "
                 f"{rule['default_total']:.4g} (lower is better)"),
            _row("verdict", "default_total", rule["default_total"], f"the default on the same {len(ids)} scored claims"),
            _row("verdict", "beats_default_on_fit", float(best["score [-]"] < default["score [-]"]),
                 f"score {best['score [-]']:.4g} vs default {default['score [-]']:.4g} on {len(ids)} scored claims"),
            _row("verdict", "adopt", float(adopt),
                 f"adopt {best['candidate']}: the cross-validated total {rule['procedure_total']:.4g} beats the "
                 f"default's {rule['default_total']:.4g}" if adopt else
                 f"keep today's default: cross-validated total {rule['procedure_total']:.4g} vs default "
                 f"{rule['default_total']:.4g}")]
    for r in table.itertuples(index=False):
        rows.append(_row("leave_one_figure_out", r.figure, r[3], f"chosen {r.chosen} on the other figures "
                                                                 f"(score {r[2]:.4g}); default scores {r[4]:.4g}"))
    return rows, scores


def _partition_rows(sample: Sample, ids: Sequence[str], settings: Mapping) -> list[dict]:
    n, seed = settings["partitions"], settings["partition_seed"]
    table = random_partitions(sample.long, ids, settings["cap"], n, seed)
    k = int(table["adopt"].sum())
    best = table["best"].value_counts()
    return [_row("partitions", "fraction_adopting", k / n, f"{k} of {n} seeded (seed {seed}) one-per-figure "
                 "held-out partitions adopt under 'best fit beats the default and held-out at least the default's'"),
            _row("partitions", "most_chosen", best.iloc[0] / n, f"{best.index[0]} is the best fit in "
                 f"{best.iloc[0]} of {n} partitions ({len(best)} distinct)")]


def _degeneracy_rows(dimensions, sample: Sample, scores, settings) -> list[dict]:
    table = degeneracy(dimensions, sample.values, scores, settings["tie_tolerance"], settings["pinned_spread"])
    return [_row(f"degeneracy_{sample.stage}", r.dimension, r[3],
                 f"{r.status}: tied {r.tied} ({r.n_tied} candidates within {settings['tie_tolerance']:g} of the "
                 "best score)") for r in table.itertuples(index=False)]


def _second_seed_rows(dimensions, first: Sample, first_scores, second: Sample, ids, settings) -> list[dict]:
    rows, scores = _verdict_rows(second, ids, settings)
    verdict = {r["item"]: r for r in rows if r["section"] == "verdict"}
    best_id = verdict["best_candidate"]["detail"]
    tied = first.values.set_index("candidate").loc[tied_candidates(first_scores, settings["tie_tolerance"])]
    other = second.values.set_index("candidate").loc[best_id]
    agree = same_reconstruction(dimensions, tied, other, settings["pinned_spread"])
    out = [_row("second_seed", "best_candidate", verdict["best_candidate"]["value"], best_id),
           _row("second_seed", "adopt", verdict["adopt"]["value"], verdict["adopt"]["detail"]),
           _row("second_seed", "same_reconstruction", float(agree["agrees"].all()),
                f"{int(agree['agrees'].sum())} of {len(agree)} dimensions of {best_id} within the first sample's "
                "degeneracy spread")]
    for r in agree.itertuples(index=False):
        value = r.value if isinstance(r.value, str) else f"{r.value:.6g}"
        out.append(_row("second_seed", r.dimension, float(r.agrees), f"{value} in {r.window}" if r.agrees else
                        f"{value} outside {r.window}"))
    return out + _degeneracy_rows(dimensions, second, scores, settings)


def search_summary(dimensions: Sequence[Dimension], samples: Sequence[Sample], unscored: Sequence[str],
                   settings: Mapping) -> pd.DataFrame:
    """The search's answer in one long table (``section, item, value, detail``).

    Parameters
    ----------
    dimensions : sequence of Dimension
        The search dimensions.
    samples : sequence of Sample
        The first sample (stage ``full``, the default's row included), then optionally the second
        seed's (the default's rows added to it).
    unscored : sequence of str
        Claim ids excluded from every score (kept in the ``unscored`` section).
    settings : mapping
        ``cap``, ``margin``, ``partitions``, ``partition_seed``, ``tie_tolerance``, ``pinned_spread``,
        ``top``.

    Returns
    -------
    DataFrame
        Sections: ``verdict`` (the rule, the best candidate, the cross-validated and the default's
        totals, adopt), ``leave_one_figure_out`` (per figure), ``partitions`` (the fraction of
        random held-out partitions adopting), ``top``, ``best_value``, ``degeneracy_full`` (per
        dimension: pinned or free, the tied values), ``second_seed`` (its best, whether it lies
        in the first sample's spread per dimension) and ``degeneracy_second_seed``,
        ``lost_claim`` (claims the best loses to the default), ``unscored`` (fraction of
        candidates reproducing each), ``never_reproduced`` (over every evaluated candidate).
    """
    first = samples[0]
    cap = settings["cap"]
    ids = [i for i in pd.unique(first.long["id"]) if i not in set(unscored)]
    rows, scores = _verdict_rows(first, ids, settings)
    rows += _partition_rows(first, ids, settings)
    order = ranked(scores)
    top = list(order["candidate"].head(settings["top"]))
    by_score = scores.set_index("candidate")
    for cid in top + ([DEFAULT_ID] if DEFAULT_ID not in top else []):
        s = by_score.loc[cid]
        rows.append(_row("top", f"{cid}: score", s["score [-]"],
                         f"{int(s['n_reproduced'])} of {int(s['n_scored'])} scored claims reproduced"))
    best_id = order["candidate"].iloc[0]
    by_id = first.values.set_index("candidate")
    best, default = by_id.loc[best_id], by_id.loc[DEFAULT_ID]
    for d in dimensions:
        mine = "" if d.numeric else f"{best[d.name]} "
        rows.append(_row("best_value", d.name, best[d.name] if d.numeric else math.nan,
                         f"{mine}(default {default[d.name]:.6g})" if d.numeric else f"{mine}(default {default[d.name]})"))
    rows += _degeneracy_rows(dimensions, first, scores, settings)
    if len(samples) > 1 and len(samples[1].values) > 1:
        rows += _second_seed_rows(dimensions, first, scores, samples[1], ids, settings)
    for r in lost_claims(first.long[first.long["id"].isin(ids)], best_id, cap).itertuples(index=False):
        rows.append(_row("lost_claim", r.id, r[3], f"{r.verdict} ({r.project_value}); default {r.default_verdict} "
                                                   f"({r.default_value})"))
    every = pd.concat([s.long for s in samples], ignore_index=True).drop_duplicates(["candidate", "id"])
    n = every["candidate"].nunique()
    for claim_id in unscored:
        part = every[every["id"] == claim_id]
        mine = first.long[(first.long["candidate"] == DEFAULT_ID) & (first.long["id"] == claim_id)]
        verdict = mine["verdict"].iloc[0] if len(mine) else "absent"
        rows.append(_row("unscored", claim_id, part["verdict"].eq("reproduced").sum() / max(n, 1),
                         f"fraction of {n} candidates reproducing it; default {verdict}; excluded from every score "
                         "(reconstruction_search.claims.unscored)"))
    for r in never_reproduced(every[every["id"].isin(ids)]).itertuples(index=False):
        rows.append(_row("never_reproduced", r.id, r[3], f"closest {r.closest} of {n}: {r.verdict} ({r.project_value})"))
    return pd.DataFrame(rows, columns=["section", "item", "value", "detail"])


# ---------------------------------------------------------------------------------------------
# The stages, composed (the workflow runs the same steps as chunked jobs)
# ---------------------------------------------------------------------------------------------

def stage_candidates(stage: str, base: Mapping, dimensions: Sequence[Dimension]) -> pd.DataFrame:
    """The candidates a stage evaluates (every one on every claim).

    Parameters
    ----------
    stage : str
        ``"full"``: the default then ``candidates`` Sobol points of ``seed`` (ids ``s....``);
        ``"second_seed"``: ``second_seed.candidates`` Sobol points of ``second_seed.seed`` (ids
        ``t....``; none when 0).
    base : mapping
        The full configuration (its ``reconstruction_search`` section sets the sizes).
    dimensions : sequence of Dimension
        The search dimensions.
    """
    section = base["reconstruction_search"]
    if stage == "full":
        units = sobol_units(len(dimensions), section["candidates"], section["seed"])
        return pd.concat([default_candidate(base, dimensions), candidate_table(dimensions, units, "s")],
                         ignore_index=True)
    if stage == "second_seed":
        second = section["second_seed"]
        if not second["candidates"]:
            return pd.DataFrame(columns=["candidate", *(d.name for d in dimensions)])
        return candidate_table(dimensions, sobol_units(len(dimensions), second["candidates"], second["seed"]), "t")
    raise ValueError(f"unknown stage {stage!r}: must be one of {STAGES}")


def chunk_rows(n_rows: int, chunk: int, n_chunks: int) -> slice:
    """Rows of chunk ``chunk`` (1-based) of ``n_chunks`` nearly equal consecutive chunks.

    Parameters
    ----------
    n_rows : int
        Rows of the stage's candidate table.
    chunk : int
        The chunk, 1 to ``n_chunks``.
    n_chunks : int
        Number of chunks.
    """
    if not 1 <= chunk <= n_chunks:
        raise ValueError(f"chunk {chunk} of {n_chunks}: must be in 1..{n_chunks}")
    bounds = np.linspace(0, n_rows, n_chunks + 1).round().astype(int)
    return slice(int(bounds[chunk - 1]), int(bounds[chunk]))


def n_chunks(section: Mapping, stage: str) -> int:
    """Number of chunk jobs of a stage (``candidates_per_chunk`` candidates each, at least one job).

    Parameters
    ----------
    section : mapping
        The ``reconstruction_search`` configuration section.
    stage : str
        One of :data:`STAGES`.
    """
    return max(1, math.ceil(stage_count(section, stage) / section["candidates_per_chunk"]))


def summary_settings(section: Mapping) -> dict:
    """The settings :func:`search_summary` reads.

    Parameters
    ----------
    section : mapping
        The ``reconstruction_search`` configuration section.
    """
    adoption = section["adoption"]
    return {key: section["validation"][key] for key in ("tie_tolerance", "pinned_spread", "top")} | {
        "cap": section["discrepancy_cap"], "margin": adoption["margin"], "partitions": adoption["partitions"],
        "partition_seed": adoption["partition_seed"]}


def search_outputs(dimensions: Sequence[Dimension], section: Mapping,
                   stages: Mapping[str, tuple[pd.DataFrame, pd.DataFrame]]) -> dict[str, pd.DataFrame]:
    """``candidates`` (one row per candidate and stage) and ``summary`` from each stage's (candidates, long).

    Parameters
    ----------
    dimensions : sequence of Dimension
        The search dimensions.
    section : mapping
        The ``reconstruction_search`` configuration section.
    stages : mapping of str to (DataFrame, DataFrame)
        Each stage's candidate values and claims, by stage (:data:`STAGES`; ``full`` first).
    """
    first_values, first_long = stages["full"]
    claim_ids = list(pd.unique(first_long["id"]))
    ids = scored_ids(section, claim_ids)
    cap = section["discrepancy_cap"]
    wide, samples = [], []
    default_values = first_values[first_values["candidate"] == DEFAULT_ID]
    default_long = first_long[first_long["candidate"] == DEFAULT_ID]
    for stage, (values, long) in stages.items():
        if len(values) == 0:
            continue
        wide.append(candidates_wide(values, long, score_candidates(long, ids, cap), stage))
        if stage != "full":  # every sample's pool holds the default
            values = pd.concat([default_values, values], ignore_index=True)
            long = pd.concat([default_long, long], ignore_index=True)
        samples.append(Sample(stage, values, long))
    summary = search_summary(dimensions, samples, list(section["claims"]["unscored"]), summary_settings(section))
    return {"candidates": pd.concat(wide, ignore_index=True), "summary": summary}


def run_search(config: Mapping, evaluate: Callable[[Mapping, str], pd.DataFrame]) -> dict[str, pd.DataFrame]:
    """The whole search in one process (what the workflow's chunked jobs compute), see :func:`search_outputs`.

    Parameters
    ----------
    config : mapping
        The full configuration (its ``reconstruction_search`` section).
    evaluate : callable
        ``evaluate(config, fidelity) -> DataFrame`` (:func:`claims_evaluator` or a synthetic one).
    """
    section = config["reconstruction_search"]
    dimensions = validate_search(config, evaluator_claim_ids(evaluate))
    stages = {}
    for stage in STAGES:
        values = stage_candidates(stage, config, dimensions)
        stages[stage] = (values, evaluate_candidates(config, dimensions, values, STAGE_FIDELITY[stage], evaluate,
                                                     section["grids"]))
    return search_outputs(dimensions, section, stages)
