"""aeroservo: integrated aeroservoelastic tailoring of a typical section (Zeiler & Weisshaar 1988).

The public namespace is listed in ``__all__``; the submodules hold the rest:
``theodorsen`` (aerodynamics), ``models`` (Airfoil, Aircraft), ``stability`` (boundaries,
stability index), ``flutter`` (exact-Theodorsen oracle), ``riccati`` (checked Riccati solves),
``cost_grid_kernel`` (batched cost grids), ``transmission_zeros`` (verified channel zeros),
``lqr_status`` (statuses and which are usable), ``matrix_checks``, ``control`` (LQR laws on the
models), ``sensitivity`` and ``tailoring`` (the design cycle), ``cases`` (a configuration as one
typed case, checked once), ``products`` and ``evaluation`` (the pipeline's tables), ``plots``, ``schematic`` and
``style`` (figures, and their one style), ``verify``, ``costs`` (a build's CPU time, estimated
before it runs).

Names and submodules are imported on first use (PEP 562), so ``import aeroservo`` costs almost
nothing and a pipeline job loads only what it uses (a plotting job never imports scipy).
``aeroservo.__version__`` is the installed distribution's version (pyproject.toml).
"""
from importlib import import_module

# public name -> submodule that defines it
_EXPORTS = {
    "Airfoil": "models",
    "Aircraft": "models",
    "PolynomialStateSpace": "models",
    "stability_boundaries": "stability",
    "stability_index": "stability",
    "lqr_design": "control",
    "cost_grid": "control",
    "channel_zeros": "control",
    "pole_zero_migration": "control",
    "closed_loop_root_locus": "control",
    "Case": "cases",
    "ModelCase": "cases",
    "tailor": "tailoring",
    "TailoringRun": "tailoring",
    "index_and_gradient": "sensitivity",
    "JONES_WAGNER": "theodorsen",
    "WagnerApproximation": "theodorsen",
    "section_loads": "theodorsen",
    "t_functions": "theodorsen",
    "theodorsen_function": "theodorsen",
}
_SUBMODULES = {"answer", "cases", "catalogue", "claims", "cli", "control", "cost_grid_kernel", "costs", "evaluation",
               "flutter", "lqr_status", "matrix_checks", "models", "plots", "products", "reporting", "riccati", "ridges",
               "rulegraph", "schematic", "search", "search_plots", "sensitivity", "stability", "style", "supported",
               "sweeps", "tailoring", "tailoring_history", "tailoring_settings", "theodorsen",
               "transmission_zeros", "verify"}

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
