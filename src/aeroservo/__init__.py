"""aeroservo: integrated aeroservoelastic tailoring of a typical section (Zeiler & Weisshaar 1988).

The public namespace is listed in ``__all__``; the subpackages hold the rest, one per layer
(:data:`LAYERS`, lowest first):

``linalg``
    checked Riccati solves, the batched cost-grid kernel, verified transmission zeros, matrix
    checks and LQR statuses;
``physics``
    Theodorsen aerodynamics, the Airfoil and Aircraft models, stability boundaries and index,
    and the exact-Theodorsen flutter oracle;
``design``
    LQR laws on the models (``control``), eigenvalue sensitivities and the tailoring procedure
    with its settings;
``pipeline``
    a configuration as one typed case (``cases``), the catalogue of tables, their builders
    (``products``), the in-process tables (``evaluation``) and the assumption sweeps;
``paper``
    the paper's claims checked against the tables, the reconstruction search and its answer;
``figures``
    the one style, the paper's plots, the aircraft schematic and the search's plots;
``tools``
    verify and accept, the command line, the rule graph, the report's pieces and the build's
    cost estimate;
``workflow``
    the pipeline's plumbing (the adapters' helpers, the config checks, the job runner).

Names and submodules are imported on first use (PEP 562), so ``import aeroservo`` costs almost
nothing and a pipeline job loads only what it uses (a plotting job never imports scipy).
``aeroservo.__version__`` is the installed distribution's version (pyproject.toml).
"""
from importlib import import_module

# public name -> submodule that defines it
_EXPORTS = {
    "Airfoil": "physics.models",
    "Aircraft": "physics.models",
    "PolynomialStateSpace": "physics.models",
    "stability_boundaries": "physics.stability",
    "stability_index": "physics.stability",
    "lqr_design": "design.control",
    "cost_grid": "design.control",
    "channel_zeros": "design.control",
    "pole_zero_migration": "design.control",
    "closed_loop_root_locus": "design.control",
    "Case": "pipeline.cases",
    "ModelCase": "pipeline.cases",
    "tailor": "design.tailoring",
    "TailoringRun": "design.tailoring",
    "index_and_gradient": "design.sensitivity",
    "JONES_WAGNER": "physics.theodorsen",
    "WagnerApproximation": "physics.theodorsen",
    "section_loads": "physics.theodorsen",
    "t_functions": "physics.theodorsen",
    "theodorsen_function": "physics.theodorsen",
}
#: The subpackages, by layer, lowest first: a module imports only from its own layer and the
#: ones before it (tests/test_package.py); ``workflow`` is the pipeline's plumbing, on top.
LAYERS = ("linalg", "physics", "design", "pipeline", "paper", "figures", "tools", "workflow")
_SUBMODULES = set(LAYERS)

__all__ = list(_EXPORTS)


def _version() -> str:
    """The installed distribution's version; ``0+unknown`` when the sources run uninstalled."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(__name__)
    except PackageNotFoundError:
        return "0+unknown"


def __getattr__(name):
    if name == "__version__":
        value = _version()
    elif name in _EXPORTS:
        value = getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    elif name in _SUBMODULES:
        value = import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__) | _SUBMODULES | {"__version__"})
