"""The pipeline's own plumbing (Snakefile, workflow/rules, workflow/scripts); no science here.

- :mod:`~aeroservo.workflow.job`: how a rule runs its adapter script, through documented Snakemake
  interfaces only (``shell:``, ``params:``): ``python -m aeroservo.workflow.job``;
- :mod:`~aeroservo.workflow.adapter`: what every adapter script shares (logging, atomic writes,
  provenance sidecars, a table id's file);
- :mod:`~aeroservo.workflow.config_checks`: the start-up checks of the config and study files;
- :mod:`~aeroservo.workflow.search_io`: reading the reconstruction search's tables back;
- :mod:`~aeroservo.workflow.verify_run`: the job of the rules ``verify_data`` and ``verify``;
- :func:`freeze_heap`: the one place the pipeline calls :func:`gc.freeze`.

The Snakefile and rules import these from the installed package (README,
"Set up and rebuild every figure"), so neither they nor the jobs touch ``sys.path``.
"""
import gc


def freeze_heap() -> None:
    """Move every object alive now out of the garbage collector's reach (:func:`gc.freeze`).

    Called where the objects made so far live until the process exits: at the Snakefile's top
    (Snakemake's own), after the rule files are read (the rules and the validated config), and in
    every job after its imports and at its exit (:func:`aeroservo.workflow.adapter.start`). The
    collector then never traverses them again, and at exit frozen objects skip the interpreter's
    final collections (measured: docs/performance.md, issue 18).
    """
    gc.freeze()
