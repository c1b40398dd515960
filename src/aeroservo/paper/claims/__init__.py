"""The paper's quantitative statements about its results, checked against the pipeline's data.

Every statement is one declarative record, a :class:`Claim` in :data:`CLAIMS`, and each number
the check uses is written once, in that record:

- ``paper/claims.csv`` holds the paper's side only: ``id, figure, statement, paper_value``, the
  statement and the paper's value in the project's words (:data:`CLAIM_TABLE_COLUMNS`);
- the record holds the check: the tables it reads (``sources``, ids of
  :data:`aeroservo.pipeline.catalogue.TABLE_IDS`; the workflow writes each as a file under
  ``results/data/``), the paper's value as a number, a location or a cycle (``paper``), where on
  the tables the project reads it (``where``), the band within which it counts as
  ``reproduced`` and the one for ``qualitatively`` (``reproduced``, ``qualitative``), the
  function that extracts the project's value from the tables (``extract``, giving a
  :class:`Reading`) and the verdict function that compares it with the bands (``judge``);
- ``paper/claims_recorded.csv`` holds what was written by hand when each gap was explained, in
  prose (:data:`RECORDED_COLUMNS`): the files the check reads, for the reader (their stems must
  be the record's sources), the project's value and verdict then, and the explanation.
  :func:`evaluate_claims` reports a rebuilt verdict that differs from the recorded one.

Most verdicts come from two generic functions, :func:`near` (a number, a location or a cycle
within a tolerance of the paper's) and :func:`parts` (how many parts of a statement hold); the
checks with multi-part evidence have a small verdict function of their own, reading its
numbers from the record as well. A test (``tests/test_scores.py``) ties each record's numbers
to the paper's words in ``paper/claims.csv``.

Verdicts (:data:`VERDICTS`):

``reproduced``
    the statement holds in the project's data within the record's ``reproduced`` band;
``qualitatively``
    the feature or trend is there, but its location or size is outside that band (within the
    ``qualitative`` one);
``not``
    the feature is absent or contradicted;
``pending``
    a table the check needs is not produced by the pipeline (e.g. a configuration that drops
    a product). This is the only verdict a missing table gives.

Each check also gives a *discrepancy* [-], the claim as a score (:func:`score_claims`), on one
scale for every check:

- 0 exactly when the verdict is ``reproduced``;
- where the paper states a number, a location or a cycle: ``2 - 1/r`` with ``r`` the distance
  from the paper's value divided by the record's tolerance for ``reproduced`` (for a cycle or one
  of the run's speeds, by one step), floored at 1. So 1 is a miss at the edge of the tolerance,
  and the value grows with the distance towards 2;
- a miss without a number: 1 for a ``qualitatively`` verdict, 2 for ``not`` (feature absent
  or contradicted), which stays the largest value any check gives;
- NaN only for ``pending``.

All functions are pure: no file is read or written here (the adapter
``workflow/scripts/evaluate_claims.py`` does that), and a check never looks at any table other
than the ones its record declares.

Tailoring histories (tables ``fig07_airfoil_history``, ``fig10_aircraft_history``, the table
form of :class:`aeroservo.design.tailoring_history.TailoringHistory`) are read back with
:meth:`~aeroservo.design.tailoring_history.TailoringHistory.from_frame` and read through its accessors
(the design per cycle, ``objective_U``, ``F_s(U)``, ``sigma_max(U)``, ``critical(U)``,
``dF_s(U, parameter)``, ``crossings(cycle)``); no check names a history's column. Row
``cycle = c`` holds the design after ``c`` cycles.

The subpackage's modules, each of one concern (their public names are importable from here too):
:mod:`~aeroservo.paper.claims.records` (the record, the reading, the verdicts and the discrepancy,
:func:`near` and :func:`parts`), :mod:`~aeroservo.paper.claims.tables` (what the checks share in
reading the tables), the checks by what they read: :mod:`~aeroservo.paper.claims.boundaries` (Figs. 2
and 6), :mod:`~aeroservo.paper.claims.cost_maps` (Figs. 3 and 5), :mod:`~aeroservo.paper.claims.poles_zeros`
(Figs. 4, 8 and 12) and :mod:`~aeroservo.paper.claims.histories` (the tailoring histories, Figs. 7 and
9-13); :mod:`~aeroservo.paper.claims.catalogue` (:data:`CLAIMS`) and :mod:`~aeroservo.paper.claims.evaluate`
(running them).
"""
from .records import (
    ABSENT, CLAIM_TABLE_COLUMNS, QUALITATIVE_MISS, RECORDED_COLUMNS, RESULT_COLUMNS, SCORE_COLUMNS, VERDICTS, Band,
    Claim, ClaimCheck, Reading, discrepancy, near, parts,
)
from .tables import (
    AIRCRAFT_HISTORY, AIRFOIL_HISTORY, AIRFOIL_OPEN, AIRFOIL_OPEN_CROSSINGS, BODY_FREEDOM_MAX, ELASTIC_MAX,
    OSCILLATORY_MIN,
)
from .boundaries import ENVELOPE_SOURCES, FIG06_OTHER_U_DES, FIG06_U_DES
from .catalogue import CLAIMS, claims_at, scored_claims, source_tables
from .evaluate import check_claim, claim_context, evaluate_claims, named_tables, score_claims

__all__ = [
    "VERDICTS",
    "CLAIM_TABLE_COLUMNS",
    "RECORDED_COLUMNS",
    "RESULT_COLUMNS",
    "QUALITATIVE_MISS",
    "ABSENT",
    "SCORE_COLUMNS",
    "discrepancy",
    "ClaimCheck",
    "Reading",
    "Band",
    "Claim",
    "near",
    "parts",
    "CLAIMS",
    "source_tables",
    "claims_at",
    "named_tables",
    "check_claim",
    "evaluate_claims",
    "score_claims",
    "scored_claims",
]
