"""How a rule runs its adapter script: ``python -m aeroservo.workflow.job JOB_FILE LOG...``.

Snakemake's ``script:`` directive runs its interpreter unquoted, so every job fails in a clone or
venv whose path has a space (snakemake/snakemake#2645, open). A rule therefore runs its script
through ``shell:`` (:data:`JOB`), with the interpreter quoted, and the script gets the object it
reads as ``snakemake`` (:class:`Job`) from a JSON file that the command names
(:func:`content_file`, under :data:`JOBS_DIR`; the run's configuration, the same for every job
and tens of kB, is a file of its own that the job's names). So the command Snakemake prints, with
``-p`` or for a failed job, is one short line, and running it again by hand reruns that job. Only
documented rule interfaces make it (``input:``, ``params:``, ``log:``; :func:`job_params`):

- the rule's parameters stay plain parameters, so a changed value reruns the job (Snakemake's
  ``params`` trigger), as they did under ``script:``;
- the parameter ``job`` (the job file) and ``python`` (the interpreter) are derived: their
  functions take the job's ``input`` and ``output``, which Snakemake's ``input`` and ``mtime``
  triggers already follow, so neither a moved venv nor a config edit reruns a job by itself;
- the rule names its script as the input ``job_script``, so an edit of the script reruns the job
  (``shell:`` rules are otherwise rerun on a change of the command's text only).
"""
from __future__ import annotations

import hashlib
import json
import os
import runpy
import shlex
import sys
from pathlib import Path

#: The ``shell:`` command of every rule that runs an adapter script.
JOB = "{params.python} -m aeroservo.workflow.job {params.job:q} {log:q}"

#: Where the job files are written (relative to the workflow's working directory, where jobs
#: run): ``jobs/`` one per distinct job, ``config/`` one per distinct configuration.
JOBS_DIR = Path(".snakemake") / "aeroservo"


def content_file(text: str, kind: str) -> str:
    """The path of a file ``JOBS_DIR/kind/<digest>.json`` holding ``text``, written (atomically)
    unless it exists.

    Named by the SHA-256 of its content, so every process of a run (a cluster job's Snakemake
    too) names and writes the same file, and a changed job never reads a stale one.
    """
    path = JOBS_DIR / kind / f"{hashlib.sha256(text.encode()).hexdigest()[:20]}.json"
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_name(f"{path.name}.{os.getpid()}.partial")
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, path)
    return str(path)


def to_json(value, what: str) -> str:
    """``value`` as one line of JSON, refused when reading it back would not give ``value`` (a
    tuple, a non-string key, a numpy number): the job must see what the rule gave it."""
    text = json.dumps(value, separators=(",", ":"), allow_nan=False)
    if json.loads(text) != value:
        raise ValueError(f"{what}: not a JSON value (a tuple? a non-string key?): {value!r}")
    return text


def _named(files) -> dict:
    return {"all": [str(f) for f in files],
            "named": {name: value if isinstance(value, str) else [str(f) for f in value]
                      for name, value in files.items()}}


def job_params(rule: str, config_json: str, **params) -> dict:
    """The ``params:`` of a rule that runs its adapter script through :data:`JOB`.

    Parameters
    ----------
    rule : str
        The rule's name (what the script reads as ``snakemake.rule``).
    config_json : str
        The run's configuration, one line of JSON (:func:`to_json`), for the script's
        ``snakemake.config`` (passed as a file, :func:`content_file`).
    **params : object
        The parameters the script reads as ``snakemake.params.<name>``: values, or functions
        of the wildcards.

    Returns
    -------
    dict
        ``params`` themselves, and the derived parameters ``python`` and ``job`` (module docstring).
    """
    if {"python", "job"} & set(params):
        raise ValueError(f"rule {rule}: the parameters python and job are the job's own")

    def python(wildcards, input, output):  # noqa: A002 - Snakemake's argument names
        return shlex.quote(sys.executable)

    def job(wildcards, input, output, threads):  # noqa: A002
        values = {name: value(wildcards) if callable(value) else value for name, value in params.items()}
        described = {"rule": rule, "params": values, "input": _named(input), "output": _named(output),
                     "wildcards": dict(wildcards.items()), "threads": threads,
                     "config_file": content_file(config_json, "config")}
        return content_file(to_json(described, f"rule {rule}, wildcards {dict(wildcards.items())}"), "jobs")

    return {**params, "python": python, "job": job}


class Namedlist(list):
    """A list whose named items are attributes too (``output.png``, ``output["png"]``), as
    Snakemake's own: what an adapter script reads as ``snakemake.input`` and the like."""

    def __init__(self, items=(), named=None):
        super().__init__(items)
        self._names = dict(named or {})
        for name, value in self._names.items():
            setattr(self, name, Namedlist(value) if isinstance(value, list) else value)

    def __getitem__(self, key):
        return getattr(self, key) if isinstance(key, str) else super().__getitem__(key)

    def get(self, key, default=None):
        """The item named ``key``, or ``default``."""
        return getattr(self, key) if key in self._names else default

    def keys(self):
        """The names, in order."""
        return list(self._names)

    def items(self):
        """``(name, value)`` pairs, in order."""
        return [(name, getattr(self, name)) for name in self._names]


class Job:
    """What an adapter script reads as ``snakemake``: ``input``, ``output``, ``log``, ``params``,
    ``wildcards``, ``threads``, ``config`` and ``rule``.

    Parameters
    ----------
    described : dict
        The job file's content, read (:func:`job_params`).
    log : list of str
        The job's log files.
    """

    def __init__(self, described, log):
        self.rule = described["rule"]
        self.log = Namedlist(log)
        self.params = Namedlist(described["params"].values(), described["params"])
        self.input = Namedlist(described["input"]["all"], described["input"]["named"])
        self.output = Namedlist(described["output"]["all"], described["output"]["named"])
        self.wildcards = Namedlist(described["wildcards"].values(), described["wildcards"])
        self.threads = described["threads"]
        self.config = json.loads(Path(described["config_file"]).read_text(encoding="utf-8"))


def main(argv=None) -> None:
    """Run the job of the job file ``argv[0]`` (its script: the input ``job_script``), with the
    log files ``argv[1:]`` (the command line's, by default)."""
    job_file, *log = sys.argv[1:] if argv is None else argv
    job = Job(json.loads(Path(job_file).read_text(encoding="utf-8")), log)
    runpy.run_path(job.input.job_script, init_globals={"snakemake": job}, run_name="__main__")


if __name__ == "__main__":
    main()
