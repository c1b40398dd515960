"""The paper's case, the parameter studies and the assumption variants, read from the pipeline's
configuration and checked at start-up (workflow/rules/common.smk calls these; no Snakemake here).

Pure functions: the configuration, the schemas, the study files' paths and the pipeline's rule
names go in, the checked studies and variants come out. Every problem is a
:class:`~aeroservo.workflow.config_checks.ConfigError` whose message names the file or the key
(common.smk turns it into Snakemake's ``WorkflowError``):

- :func:`study_files`: the study files of a folder, one file per name;
- :func:`load_studies`: the paper and every study, each merged onto the config and checked (the
  schemas, the name, the overrides a study may not make, its model case, its products);
- :func:`assumption_variants`: every alternative of every assumption as a whole configuration,
  its case checked; :func:`variant_params`: what every variant job reads.
"""
from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from pathlib import Path

from ..pipeline.cases import Case, deep_merge
from ..pipeline.config_schema import ConfigError, check_config
from .config_checks import load_yaml

__all__ = ["PAPER_ROOT", "STUDY_NAME", "LOOP_RULE_PREFIXES", "FORBIDDEN_OVERRIDES", "VARIANT_SECTIONS",
           "checked_case", "study_files", "load_study", "load_studies", "variant_config", "assumption_variants",
           "variant_files", "variant_params", "variant_share"]

#: The paper's own tree (its study is built in: the config itself).
PAPER_ROOT = "results"
#: A study's file name (without its extension): it names the study's target rule.
STUDY_NAME = re.compile(r"[a-z][a-z0-9_]*")
#: The names of the rules made in loops, ``figures_<study>`` (the paper's: ``figures_paper``) and
#: ``assumption_variants_<k>of<n>``: a study may not take one.
LOOP_RULE_PREFIXES = ("figures_", "assumption_variants_")
#: The sections of the config a study may not override, and why (its value would be ignored).
FORBIDDEN_OVERRIDES = {
    "reconstruction_search": "a study cannot change the reconstruction search, which runs on "
    "workflow/config/config.yaml alone (target reconstruction_search), so the study's value would be "
    "ignored; remove it",
    "cost_model": "a study cannot change the cost model, which the start-up estimate of the whole "
    "build reads from workflow/config/config.yaml alone, so the study's value would be ignored; "
    "remove it",
}
#: What the assumption variants' key results read (aeroservo.pipeline.sweeps.key_results: both models'
#: cases and the weighting study's envelope settings): the sections a variant job gets.
VARIANT_SECTIONS = ("airfoil", "aircraft", "assumptions", "control", "stability", "tailoring", "weighting_study")


def checked_case(config: Mapping, where: str, schema: Mapping | None = None, schema_where: str | None = None) -> Case:
    """The case a configuration defines (:meth:`aeroservo.pipeline.cases.Case.from_config`, which
    checks it: against ``schema`` first, when given).

    Parameters
    ----------
    config : mapping
        A whole configuration.
    where : str
        What the configuration is, for the message (``"config"``, ``"study 'heavy' (...)"``).
    schema : mapping, optional
        The config's schema; None: checked already.
    schema_where : str, optional
        What the schema's message calls the configuration (default ``where``).

    Returns
    -------
    Case

    Raises
    ------
    ConfigError
        ``"<schema_where>: invalid configuration: ..."`` for the schema,
        ``"<where>: invalid model configuration: <the key and its problem>"`` for the rest.
    """
    try:
        return Case.from_config(config, schema=schema, where=schema_where or where)
    except ConfigError:
        raise
    except (ValueError, TypeError) as error:
        raise ConfigError(f"{where}: invalid model configuration: {error}") from None


def study_files(directory: Path, root: Path) -> list[Path]:
    """The study files of ``directory``, ``*.yaml`` and ``*.yml`` (both are read; one name, one file).

    Parameters
    ----------
    directory : Path
        The studies' folder (``workflow/studies``).
    root : Path
        The project's folder, which the message's paths are relative to.

    Returns
    -------
    list of Path
        Sorted.

    Raises
    ------
    ConfigError
        When two files (``x.yaml``, ``x.yml``) define one study.
    """
    paths = sorted([*directory.glob("*.yaml"), *directory.glob("*.yml")])
    stems = [path.stem for path in paths]
    for path in paths:
        if stems.count(path.stem) > 1:
            twins = [str(p.relative_to(root)) for p in paths if p.stem == path.stem]
            raise ConfigError(f"study {path.stem!r}: two files {twins} define it; keep one")
    return paths


def _check_name(name: str, where: str, rule_names) -> None:
    """A study's name must be a target's name that no rule of the pipeline has or would have."""
    if not STUDY_NAME.fullmatch(name):
        raise ConfigError(f"{where}: the file name must be lower case letters, digits and _ (it names the target)")
    if name in rule_names or name == "paper" or name.startswith(LOOP_RULE_PREFIXES):
        raise ConfigError(f"{where}: {name!r} is already a rule of the pipeline, or the name of its "
                          "figure job (figures_<study>) would be (its target would clash); rename the file")


def _merged_study(path: Path, where: str, config: Mapping, study_schema: Mapping, shown: Path) -> tuple[dict, dict]:
    """(the study file's mapping, checked by its schema; the config with its overrides)."""
    study = load_yaml(path, "a study: keys description, base, products, overrides", shown)
    check_config(study, study_schema, where)
    overrides = study.get("overrides") or {}
    for section, why in FORBIDDEN_OVERRIDES.items():
        if section in overrides:
            raise ConfigError(f"{where}: overrides.{section}: {why}")
    return study, deep_merge(copy.deepcopy(config), study.get("overrides", {}))


def load_study(path: Path, config: Mapping, config_schema: Mapping, study_schema: Mapping, rule_names,
               product_figures: Mapping, root: Path) -> tuple[str, dict]:
    """One study file, checked and merged onto the config.

    Parameters
    ----------
    path : Path
        The study file (``workflow/studies/<name>.yaml``); its name is the study's.
    config : mapping
        The pipeline's configuration, checked (not modified).
    config_schema, study_schema : mapping
        The schemas of the config and of a study file.
    rule_names : collection of str
        The pipeline's rules (and ``all``): a study's target rule is named after it.
    product_figures : mapping
        ``{base model: {product: [figure, ...]}}``: the products a study of each base may build.
    root : Path
        The project's folder, which the messages' paths are relative to.

    Returns
    -------
    tuple of (str, dict)
        The study's root (``results/studies/<name>``) and its entry: keys ``name``, ``config``
        (merged), ``case``, ``base`` (a list of one model), ``products``, ``description``,
        ``file`` and ``overrides``.

    Raises
    ------
    ConfigError
        Naming the study, its file and the key.
    """
    name, shown = path.stem, path.relative_to(root)
    where = f"study {name!r} ({shown})"
    _check_name(name, where, rule_names)
    study, merged = _merged_study(path, where, config, study_schema, shown)
    case = checked_case(merged, where, config_schema, f"{where}, merged onto the config")
    valid = product_figures[study["base"]]
    unknown = sorted(set(study["products"]) - set(valid))
    if unknown:
        raise ConfigError(f"{where}: products {unknown} do not exist for base {study['base']!r}; "
                          f"valid: {sorted(valid)}")
    return f"results/studies/{name}", {
        "name": name, "config": merged, "case": case, "base": [study["base"]], "products": study["products"],
        "description": study["description"], "file": str(shown), "overrides": study.get("overrides") or {},
    }


def load_studies(config: Mapping, config_schema: Mapping, study_schema: Mapping, study_dir: Path, rule_names,
                 product_figures: Mapping, root: Path) -> dict:
    """The paper (built in, under ``results/``) and every study (``results/studies/<name>/``).

    Parameters
    ----------
    config : mapping
        The pipeline's configuration, defaults filled in (checked here; not modified).
    config_schema, study_schema : mapping
        The schemas of the config and of a study file.
    study_dir : Path
        The studies' folder: every file of :func:`study_files` is a study (looked for once the
        config has passed its checks, whose problems are named first).
    rule_names : collection of str
        The pipeline's rules (and ``all``).
    product_figures : mapping
        ``{base model: {product: [figure, ...]}}``; the paper builds every aircraft product.
    root : Path
        The project's folder.

    Returns
    -------
    dict
        ``{root: study}``, the paper's (:data:`PAPER_ROOT`: keys ``name``, ``config``, ``case``,
        ``base``, ``products``) first, then each study's (:func:`load_study`).

    Raises
    ------
    ConfigError
        The config's or a study's problem, named (the config's first).
    """
    studies = {PAPER_ROOT: {"name": "paper", "config": config, "case": checked_case(config, "config", config_schema),
                            "base": ["airfoil", "aircraft"], "products": sorted(product_figures["aircraft"])}}
    for path in study_files(study_dir, root):
        study_root, study = load_study(path, config, config_schema, study_schema, rule_names, product_figures, root)
        studies[study_root] = study
    return studies


def variant_config(config: Mapping, assumption: str, value) -> dict:
    """The configuration of one assumption variant: ``config`` with ``assumptions.<assumption>.value``
    set to ``value`` (``config`` itself for the baseline, ``assumption == "baseline"``).

    Parameters
    ----------
    config : mapping
        The pipeline's configuration (not modified).
    assumption : str
        The assumption's name, or ``"baseline"``.
    value : object
        Its value in the variant.

    Returns
    -------
    mapping
    """
    if assumption == "baseline":
        return config
    return deep_merge(copy.deepcopy(config), {"assumptions": {assumption: {"value": value}}})


def assumption_variants(config: Mapping) -> dict:
    """Every alternative of every assumption as a whole configuration, each checked
    (:func:`checked_case`): the assumptions sweep.

    Parameters
    ----------
    config : mapping
        The pipeline's configuration, checked (:func:`load_studies`; not modified).

    Returns
    -------
    dict
        ``{(assumption, index): (value, configuration)}``, index 0 the baseline
        (``("baseline", 0): (None, config)``), then each assumption's alternatives from 1.

    Raises
    ------
    ConfigError
        ``"assumption sweep <name> = <value>: invalid model configuration: ..."``.
    """
    variants = {("baseline", 0): (None, config)}
    for name, entry in config["assumptions"].items():
        for i, value in enumerate(entry["alternatives"], start=1):
            variant = variant_config(config, name, value)
            # a whole case per variant, ~0.5 ms: 8 ms for the paper's sixteen, under 1% of a dry run
            # (checking only the models a value reaches saved 2 ms of it; issue 18)
            checked_case(variant, f"assumption sweep {name} = {value!r}")
            variants[(name, i)] = (value, variant)
    return variants


def variant_files(variants: Mapping) -> list[str]:
    """The output file of every variant, ``results/assumptions/<assumption>/<index>.csv``.

    Parameters
    ----------
    variants : mapping
        :func:`assumption_variants`.

    Returns
    -------
    list of str
    """
    return [f"results/assumptions/{name}/{i}.csv" for name, i in variants]


def variant_params(config: Mapping, variants: Mapping) -> dict:
    """What every variant job reads (the same for each, so that dealing the variants out to more or
    fewer jobs reruns none).

    Parameters
    ----------
    config : mapping
        The pipeline's configuration.
    variants : mapping
        :func:`assumption_variants`.

    Returns
    -------
    dict
        ``config``: the sections the key results read (:data:`VARIANT_SECTIONS`: not the grids of
        the paper's tables, nor the cost model, which change no variant's result); ``variants``:
        ``{output file: {"assumption", "value"}}`` of every variant (the baseline's:
        ``("baseline", None)``).
    """
    return {
        "config": {k: config[k] for k in VARIANT_SECTIONS},
        "variants": {path: {"assumption": name, "value": value}
                     for path, ((name, _), (value, _)) in zip(variant_files(variants), variants.items())},
    }


def variant_share(variants: Mapping, part: int, jobs: int) -> list[str]:
    """The output files of assumption-variant job ``part`` of ``jobs``: the variants dealt out in turn.

    Parameters
    ----------
    variants : mapping
        :func:`assumption_variants`.
    part : int
        The job, from 1.
    jobs : int
        How many jobs the variants are dealt out to.

    Returns
    -------
    list of str
    """
    return variant_files(variants)[part - 1::jobs]
