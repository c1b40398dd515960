"""What a build will cost in CPU time, estimated before any job runs from the grid sizes of its
configuration and the measured cost of one call of each kind of work.

The per-call costs are measured constants of the configuration (``cost_model.per_call``, each with
its source; ``tests/benchmarks/bench_cost_model.py`` measures them), not numbers of this module.
A part's estimate is its count of calls times their cost, so doubling a grid doubles its part.

Every tailoring run is counted to its ``max_cycles`` (a run may stop sooner), so the estimate leans
high; what is already up to date is not known before the DAG is built, so
the estimate is of every job the targets could run.

Pure: configuration mappings in, a :class:`CpuEstimate` out; no file I/O.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

__all__ = ["Contribution", "CpuEstimate", "build_cpu_estimate", "duration_text"]

#: Figures each product draws besides Fig. 6 (one per design speed), by base model.
_FIGURES = {("airfoil", "cost_grid"): 1, ("airfoil", "pole_zero"): 1, ("airfoil", "tailoring"): 2,
            ("aircraft", "schematic"): 1, ("aircraft", "boundaries"): 1, ("aircraft", "cost_grid"): 1,
            ("aircraft", "pole_zero"): 1, ("aircraft", "tailoring"): 4}
#: Jobs of the paper's tree besides its products, figures and assumption variants: the sweep, the
#: weighting study, verify_data, claims, rulegraph, report_captions, report, and the search answer's
#: answer_airfoil, answer_aircraft and answer_figures (their few tailoring runs, one per supported
#: candidate, are left out of the CPU time: the supported set is committed, not configured).
_PAPER_JOBS_BESIDE_VARIANTS = 10
#: Cost points of each assumption variant's airfoil cost peak and aircraft cost ridge
#: (aeroservo.pipeline.sweeps.key_results: 41 and 61 design speeds).
_VARIANT_COST_POINTS = {"airfoil": 41, "aircraft": 61}


@dataclass(frozen=True)
class Contribution:
    """One part of an estimate.

    Attributes
    ----------
    part : str
        What it is, by configuration key where there is one (``cost_grid.airfoil``), prefixed
        with the study's name outside the paper (``heavy_wing: cost_grid.airfoil``).
    size : str
        What drives it, e.g. ``81×81 points``.
    seconds : float
        Its CPU time [s].
    """

    part: str
    size: str
    seconds: float


@dataclass(frozen=True)
class CpuEstimate:
    """The estimated CPU time of a build, by part.

    Attributes
    ----------
    contributions : tuple of Contribution
        Every part, in the order of the build.
    report_above : float
        The estimate is reported when its total exceeds this [s] (``cost_model.report_above_minutes``).
    jobs : int
        The jobs counted (Snakemake's own process aside).
    """

    contributions: tuple
    report_above: float
    jobs: int = 0

    @property
    def seconds(self) -> float:
        """The total [s]."""
        return float(sum(c.seconds for c in self.contributions))

    def largest(self, n: int = 3) -> list:
        """The ``n`` largest contributions, largest first.

        Parameters
        ----------
        n : int
            How many.
        """
        return sorted(self.contributions, key=lambda c: -c.seconds)[:n]

    def report(self, n: int = 3) -> str:
        """A short block naming the total and its ``n`` largest parts; empty when the total is not
        above :attr:`report_above`.

        Parameters
        ----------
        n : int
            How many parts to name.
        """
        if self.seconds <= self.report_above:
            return ""
        lines = [f"CPU-time estimate of these targets, as if nothing were built yet: about "
                 f"{duration_text(self.seconds)} (above cost_model.report_above_minutes, "
                 f"{duration_text(self.report_above)}); the largest parts:"]
        lines += [f"  {c.part}: {c.size} ≈ {duration_text(c.seconds)}" for c in self.largest(n)]
        return "\n".join(lines)


def duration_text(seconds: float) -> str:
    """A CPU time as a person says it: ``40 s``, ``3 min``, ``5.4 h``.

    Parameters
    ----------
    seconds : float
        The time [s].
    """
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _per_call(config: Mapping) -> dict:
    return {name: float(entry["seconds"]) for name, entry in config["cost_model"]["per_call"].items()}


def _boundaries(c: dict, model: str, calls: int, sweep_points: int) -> float:
    """Stability-boundary calls (aeroservo.physics.stability.stability_boundaries) of one model."""
    return calls * (c[f"boundaries_{model}"] + sweep_points * c[f"boundaries_{model}_sweep_point"])


def _closed_loop(c: dict, calls: int, sweep_points: int) -> float:
    """Airfoil closed-loop boundary calls: a law at each a_e, then its boundaries."""
    return calls * (c["closed_loop_airfoil"] + sweep_points * c["boundaries_airfoil_sweep_point"])


def _tailoring_run(c: dict, model: str, run: Mapping, sweep_points: int) -> tuple:
    """(size, seconds) of one tailoring run to its max_cycles, without the tables drawn from it."""
    cycles, speeds = run["settings"]["max_cycles"] + 1, len(run["settings"]["speeds"])
    per_cycle = (c[f"tailoring_cycle_{model}"] + speeds * c[f"tailoring_speed_{model}"]
                 + c[f"boundaries_{model}"] + sweep_points * c[f"boundaries_{model}_sweep_point"])
    return f"{cycles} cycles × {speeds} speeds, {sweep_points} sweep points", cycles * per_cycle


def _grid_num(grid: Mapping) -> int:
    return int(grid["num"])


def _boundaries_parts(c: dict, cfg: Mapping, base: str) -> list:
    sweep = cfg["stability"]["sweep_points"]
    if base == "aircraft":
        grid = cfg["open_loop"]["aircraft"]
        n, tails = _grid_num(grid["a_e"]), len(grid["tail_ratio"])
        return [("open_loop.aircraft", f"{n} a_e × {tails} tail ratios × {sweep} sweep points",
                 _boundaries(c, "aircraft", n * tails, sweep))]
    n_open, closed = _grid_num(cfg["open_loop"]["airfoil"]["a_e"]), cfg["closed_loop"]
    n_closed, speeds = _grid_num(closed["a_e"]), len(closed["U_des"])
    return [("open_loop.airfoil", f"{n_open} a_e × {sweep} sweep points, and exact flutter",
             _boundaries(c, "airfoil", n_open, sweep) + n_open * c["exact_flutter_section"]),
            ("closed_loop", f"{n_closed} a_e × {speeds} design speeds × {sweep} sweep points",
             _closed_loop(c, n_closed * speeds, sweep))]


def _cost_grid_part(c: dict, cfg: Mapping, base: str) -> list:
    grid, sweep = cfg["cost_grid"][base], cfg["stability"]["sweep_points"]
    rows, cols = _grid_num(grid["a_e"]), _grid_num(grid["U_des"])
    seconds = rows * cols * c[f"cost_grid_point_{base}"] + _boundaries(c, base, rows, sweep)
    return [(f"cost_grid.{base}", f"{rows}×{cols} points", seconds)]


def _pole_zero_part(c: dict, cfg: Mapping, base: str) -> list:
    grid = cfg["pole_zero"][base]
    structures, speeds, outputs = len(grid["a_e"]), _grid_num(grid["U"]), len(grid["outputs"])
    return [(f"pole_zero.{base}", f"{structures} structures × {speeds} speeds × {outputs} outputs",
             structures * speeds * outputs * c[f"pole_zero_point_{base}"])]


def _tailoring_part(c: dict, cfg: Mapping, base: str) -> list:
    size, seconds = _tailoring_run(c, base, cfg["tailoring"][base], cfg["stability"]["sweep_points"])
    locus = cfg["tailoring"]["root_locus"][f"{base}_U"]
    seconds += 2 * _grid_num(locus) * c["root_locus_point"]
    if base == "aircraft":  # Fig. 12: the final structure's poles and zeros
        grid = cfg["tailoring"]["pole_zero_aircraft"]
        seconds += _grid_num(grid["U"]) * len(grid["outputs"]) * c["pole_zero_point_aircraft"]
    return [(f"tailoring.{base}", size, seconds)]


_PRODUCTS = {"boundaries": _boundaries_parts, "cost_grid": _cost_grid_part, "pole_zero": _pole_zero_part,
             "tailoring": _tailoring_part, "schematic": lambda c, cfg, base: []}


def _study_parts(c: dict, cfg: Mapping, bases: Sequence, products: Sequence) -> tuple:
    """(parts, jobs, figures) of one study's products."""
    parts, jobs, figures = [], 0, 0
    for base in bases:
        made = set(products) & set(_PRODUCTS) - ({"schematic"} if base == "airfoil" else set())
        if base == "airfoil" and "pole_zero" in made:
            made.add("tailoring")  # Fig. 8 is drawn at the tailored airfoil's final a_e
        for product in sorted(made):
            parts += _PRODUCTS[product](c, cfg, base)
            chunks = cfg["cost_grid"][base]["chunks"] if product == "cost_grid" else 1
            jobs += 1 + (chunks if chunks > 1 else 0)  # chunk jobs, then the one that gathers them
            if product in products:
                figures += (len(cfg["closed_loop"]["U_des"]) if (base, product) == ("airfoil", "boundaries")
                            else _FIGURES[base, product])
    fig01 = int("schematic" in products and "aircraft" in bases)  # drawn by its own job
    return parts, jobs + int(figures > fig01), figures  # the study's figure job draws the rest


#: What each part of a variant's key results (aeroservo.pipeline.sweeps.key_results) reads, by the first
#: word of an assumption's ``field``: a variant recomputes only the parts its assumption reaches.
_VARIANT_READS = {"open loop": {"airfoil", "aircraft"}, "cost peak, ridge and envelope": {"airfoil", "aircraft", "control"},
                  "tailoring": {"airfoil", "aircraft", "control", "tailoring", "time_unit"}}


def _variant_parts(c: dict, cfg: Mapping) -> dict:
    """The CPU time of each part of one variant's key results, computed in full [s]."""
    sweep, study = cfg["stability"]["sweep_points"], cfg["weighting_study"]
    law = sum(n * c[f"cost_grid_point_{model}"] for model, n in _VARIANT_COST_POINTS.items())
    runs = sum(_tailoring_run(c, run, cfg["tailoring"][run], sweep)[1] for run in ("airfoil", "aircraft"))
    return {"open loop": _boundaries(c, "airfoil", 2, sweep) + _boundaries(c, "aircraft", 2, sweep),
            "cost peak, ridge and envelope": law + _closed_loop(c, _grid_num(study["a_e"]), sweep),
            "tailoring": runs}


def _sweep_part(c: dict, cfg: Mapping, jobs: int) -> tuple:
    """(size, seconds) of the assumptions sweep: each of its ``jobs`` computes every part for its
    first variant, and then the parts each later variant's assumption reaches."""
    reaches = [str(entry["field"]).split(".")[0] for entry in cfg["assumptions"].values()
               for _ in entry["alternatives"]]
    variants = 1 + len(reaches)
    seconds = sum(min(variants, jobs + sum(field in _VARIANT_READS[part] for field in reaches)) * t
                  for part, t in _variant_parts(c, cfg).items())
    envelope, sweep = _grid_num(cfg["weighting_study"]["a_e"]), cfg["stability"]["sweep_points"]
    return (f"{variants} variants × ({envelope} a_e closed loop, both tailoring runs) × {sweep} sweep points",
            seconds)


def _paper_parts(c: dict, cfg: Mapping, variant_jobs: int) -> list:
    """The paper's tree beyond its products: the assumptions sweep, the weighting study, the report."""
    study, sweep = cfg["weighting_study"], cfg["stability"]["sweep_points"]
    n, weightings = _grid_num(study["a_e"]), len(study["weightings"])
    ridge = len(study["ridge_a_e"]) * _grid_num(study["ridge_U"])
    weighting = (_boundaries(c, "airfoil", 1 + n, sweep)
                 + weightings * (_closed_loop(c, n, sweep) + ridge * c["cost_grid_point_aircraft"]))
    return [("assumptions (the sweep)", *_sweep_part(c, cfg, variant_jobs)),
            ("weighting_study", f"{n} a_e × {weightings} weightings × {sweep} sweep points", weighting),
            ("claims, verification, rule graph, report", "one each", c["reporting"])]


def _search_parts(c: dict, cfg: Mapping) -> tuple:
    """(parts, jobs) of the reconstruction search: every candidate scored on every claim."""
    from ..paper.search import STAGES, n_chunks, stage_count

    section = cfg["reconstruction_search"]
    n = sum(stage_count(section, stage) for stage in STAGES)  # the default is one of the first stage's
    chunks = sum(n_chunks(section, stage) for stage in STAGES)
    size = (f"{section['candidates']} + {section['second_seed']['candidates']} (second seed) + 1 (the default) "
            "candidates")
    # besides the chunks: each stage's candidates and gather jobs, the outputs and the figures
    return [("reconstruction_search", size, n * c["search_candidate"])], chunks + 2 * len(STAGES) + 2


def build_cpu_estimate(config: Mapping, studies: Sequence = (), *, paper: bool = True, search: bool = False,
                       variant_jobs: int = 2) -> CpuEstimate:
    """The CPU time a build of ``config`` (and ``studies``) will take, by part, before any job runs.

    Parameters
    ----------
    config : mapping
        The paper's validated configuration (``workflow/config/config.yaml``), with its
        ``cost_model`` section: ``per_call`` (each kind of call's CPU cost [s] and its source) and
        ``report_above_minutes``.
    studies : sequence of mapping
        Parameter studies to build besides the paper, each with ``name``, ``config`` (merged onto
        the paper's), ``base`` (a list: ``["airfoil"]`` or ``["aircraft"]``) and ``products``.
    paper : bool
        Whether the paper's own tree is built (every product of both models, the assumptions
        sweep, the weighting study and the report).
    search : bool
        Whether the reconstruction search is built (target ``reconstruction_search``).
    variant_jobs : int
        The jobs the assumptions sweep's variants are dealt out to (each job computes every part
        of its first variant, then only what a later variant's assumption changes).

    Returns
    -------
    CpuEstimate
        One contribution per product, the paper's extra tables, the search, the figures and the
        jobs' start-up; parts estimated at zero are left out.
    """
    c = _per_call(config)
    rows, jobs, figures = [], 0, 0
    plans = [("paper", config, ["airfoil", "aircraft"], sorted(_PRODUCTS))] if paper else []
    plans += [(s["name"], s["config"], list(s["base"]), list(s["products"])) for s in studies]
    for name, cfg, bases, products in plans:
        parts, n_jobs, n_figures = _study_parts(c, cfg, bases, products)
        prefix = "" if name == "paper" else f"{name}: "
        rows += [(prefix + part, size, seconds) for part, size, seconds in parts]
        jobs, figures = jobs + n_jobs, figures + n_figures
    if paper:
        rows += _paper_parts(c, config, variant_jobs)
        jobs, figures = jobs + _PAPER_JOBS_BESIDE_VARIANTS + variant_jobs, figures + 1  # the sweep's figure
    if search:
        parts, n_jobs = _search_parts(c, config)
        rows, jobs = rows + parts, jobs + n_jobs
    rows += [("figures", f"{figures} figures (PNG and PDF)", figures * c["figure"]),
             ("jobs' start-up", f"{jobs} jobs, and Snakemake's own", jobs * c["job"] + c["snakemake"])]
    limit = 60.0 * float(config["cost_model"]["report_above_minutes"])
    return CpuEstimate(tuple(Contribution(*row) for row in rows if row[2] > 0), limit, jobs)
