"""The classroom: the explorer and the drawing pad, each in three layers (state, figure,
widgets), the one module that says how their figures reach the screen (:mod:`.backend`), and
the one that fits them to the notebook (:mod:`.sizing`: canvases that follow its width, the
projector's larger widgets).

Modules: ``explorer_state``, ``explorer_figure``, ``explorer`` (:func:`explore`);
``sketch_state``, ``sketch_figure``, ``sketch`` (:func:`sketch`); ``backend``; ``sizing``. The names below
are imported on first use, so that importing the package stays quick (the figures need
matplotlib, the widgets ipywidgets).
"""

#: Public names of the layer and the module each comes from.
_MODULES = {
    **dict.fromkeys(("explore", "Explorer"), "explorer"),
    **dict.fromkeys(("ExplorerState", "NetworkProposal", "Preset", "LINKAGE_PRESETS", "CONTROL_NAMES",
                     "CONTROL_RANGES", "start_values", "random_crank_rocker_values"), "explorer_state"),
    "ExplorerFigure": "explorer_figure",
    **dict.fromkeys(("sketch", "SketchPad"), "sketch"),
    **dict.fromkeys(("SketchState", "Stroke", "Outcome", "stroke_to_csv"), "sketch_state"),
    "SketchFigure": "sketch_figure",
    **dict.fromkeys(("BACKENDS", "detect_backend", "check_backend"), "backend"),
}

__all__ = sorted(_MODULES)


def __getattr__(name):
    """Import a name of :data:`_MODULES` from its module on first use."""
    from importlib import import_module

    if name not in _MODULES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_MODULES[name]}", __name__), name)


def __dir__():
    return sorted(set(globals()) | set(__all__))
