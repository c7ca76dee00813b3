"""The classroom explorer: sliders for the paper's five numbers on one live figure.

``explore()`` builds an :class:`Explorer`. Display its ``.ui`` in a notebook and move the
sliders: the figure shows the linkage at the current crank angle, its whole coupler curve and
the tracer point, readouts of the Grashof type, whether it is a crank-rocker and the extreme
transmission angles, and, in a second panel, the 22 normalised descriptors of the curve as
bars. A Play button turns the crank in the live kernel; presets load the paper's examples and
a few classic shapes; "Ask the network" puts the curve's descriptors through the paper's
network and overlays the proposed four-bar's curve, superposed as in the paper.

Nothing a student can set makes it raise: where the linkage cannot be assembled the figure
shows the part of the curve that exists and says for which crank angles it cannot close;
where the curve is not simple (or not complete) the descriptor panel says why instead of
showing bars.

The explorer has three layers: :class:`~linkage_lab.classroom.explorer_state.ExplorerState` computes
what is shown from the control values (no widgets), :class:`~linkage_lab.classroom.explorer_figure.ExplorerFigure`
draws it by changing the data of artists created once (the figure is never rebuilt), and this
module puts the widgets on top. How the new picture reaches the browser is the explorer's
``backend`` (:mod:`linkage_lab.classroom.backend`): ``"image"`` (in a kernel: a PNG as the value
of an ``ipywidgets.Image``), ``"ipympl"`` (with ``%matplotlib widget``: ipympl's canvas widget,
updated by blitting) or ``"none"`` (no kernel: scripts, tests, benchmarks; nothing is rendered
until someone asks).

Examples
--------
>>> ex = explore("example 2", backend="none")
>>> ex.controls["r4"].value = 0.8          # the rocker becomes the shortest link
>>> ex.grashof.name
'rocker-crank'
>>> ex.descriptors is None                 # the curve is incomplete: no descriptors
True
>>> ex.close()
"""

from __future__ import annotations

from contextlib import contextmanager

from ..core.checks import check_count
from ..errors import LinkageError
from .backend import check_backend, close_widgets, new_figure
from .explorer_controls import FineMode, make_buttons, make_controls, make_layout, widened_limits
from .explorer_figure import FONT_SIZE, ExplorerFigure
from .explorer_state import (
    CONTROL_NAMES,
    CONTROL_RANGES,
    CUSTOM,
    LINKAGE_PRESETS,
    PARAMETERS,
    RANDOM,
    RESET,
    ExplorerState,
    NetworkProposal,
    Preset,
    check_control_names,
    control_value,
    preset_values,
    start_values,
)
from .sizing import FollowWidth, projector_style, px, width_probe

__all__ = ["explore", "Explorer", "Preset", "LINKAGE_PRESETS", "PARAMETERS", "CONTROL_NAMES", "CONTROL_RANGES",
           "control_value"]

#: The figure's size (inches) and, with ``projector=True``, its size and font size for a larger
#: presentation (taller, so that the text of 14 points keeps its room).
FIGSIZE, PROJECTOR_FIGSIZE, PROJECTOR_FONT_SIZE = (10.0, 4.6), (10.0, 5.6), 15

_SHARED_NETWORK = None


def _paper_network():
    """The paper's network (shipped with the package, loaded on first use), kept in memory."""
    global _SHARED_NETWORK
    if _SHARED_NETWORK is None:
        from ..synthesis.network import paper_network

        _SHARED_NETWORK = paper_network()
    return _SHARED_NETWORK


def _say_clipped(status, controls, values):
    """Say in the ``status`` line which of ``values`` the sliders ``controls`` clipped to their range."""
    clipped = [f"{name} {values[name]:g} to {controls[name].value:g}" for name in values
               if name != "branch" and controls[name].value != values[name]]
    if clipped:
        status.value = f"<i>beyond the sliders' range, clipped: {', '.join(clipped)}</i>"


def _refuse_and_revert(explorer, control, old, new):
    """If ``control`` of ``explorer`` was set to a value it does not take (NaN), put ``old`` back and raise."""
    name = next(key for key, c in explorer.controls.items() if c is control)
    try:
        control_value(name, new)
    except LinkageError as error:
        with explorer._held():
            control.value = old
        raise LinkageError(f"{error}; it stays at {old!r}") from None


def _of_state(name):
    """A read-only property: the attribute ``name`` of the explorer's :class:`ExplorerState`."""
    return property(lambda self: getattr(self.state, name), doc=f"``state.{name}`` (see :class:`ExplorerState`).")


class Explorer:
    """Sliders, presets and the paper's network on one live figure. Build it with :func:`explore`.

    Attributes
    ----------
    ui : ipywidgets.VBox
        The root widget: ``display(explorer.ui)``.
    controls : dict of str to ipywidgets widget
        ``r1``, ``r3``, ``r4``, ``r5`` (FloatSliders, crank lengths), ``theta_c`` (FloatSlider,
        radians), ``crank_angle`` (IntSlider, **degrees**, linked to :attr:`play`) and
        ``branch`` (ToggleButtons, -1 or +1). Setting a control's ``value`` updates the figure
        exactly as moving it does.
    state : ExplorerState
        What the figure shows, computed from the controls; ``fourbar``, ``positions``,
        ``unassemblable``, ``grashof``, ``transmission``, ``descriptors`` and
        ``descriptor_problem`` are its attributes of those names.
    view : ExplorerFigure
        The figure and its artists; ``figure``, ``axes`` and ``artists`` are its attributes
        (see :class:`ExplorerFigure` for the artists).
    image : ipywidgets.Image
        Where the "image" backend shows the figure (as PNG).
    play : ipywidgets.Play
    fine : FineMode
        The sliders' fine mode; ``fine.toggle`` switches it (see
        :mod:`~linkage_lab.classroom.explorer_controls`).
    preset_menu : ipywidgets.Dropdown
    buttons : dict of str to ipywidgets.Button
        ``"random"``, ``"reset"`` and ``"ask"``.
    status : ipywidgets.HTML
        One line of news (what a preset is, what the network is doing).
    network_proposal : NetworkProposal or None
        The network's answer after :meth:`ask_network`, until the curve changes; ``proposal``
        is its four-bar (or None).
    probe : WidthProbe or None
        With ipympl (and anywidget): measures the notebook's width, which the canvas follows,
        its picture scaled (:attr:`follow`, a :class:`~linkage_lab.classroom.sizing.FollowWidth`);
        else None.
    """

    fourbar = _of_state("fourbar")
    positions = _of_state("positions")
    unassemblable = _of_state("unassemblable")
    grashof = _of_state("grashof")
    transmission = _of_state("transmission")
    descriptors = _of_state("descriptors")
    descriptor_problem = _of_state("descriptor_problem")
    crank_angle = _of_state("crank_angle")

    def __init__(self, values, *, n_points=360, network=None, seed=0, backend=None, projector=False,
                 widen=False, figsize=None, dpi=100, play_interval=100, play_step=5):
        import ipywidgets as widgets

        self.n_points = int(n_points)
        self.seed = check_count("seed", seed, 0, error=LinkageError)
        self._network = network
        self._random_draws = 0
        self._holding = False
        self.backend = check_backend(backend, error=LinkageError)
        self.initial_values = dict(values)
        self.network_proposal = None

        limits = widened_limits(values if widen else {})
        self.controls = make_controls(widgets, values, limits, projector=projector)
        self.fine = FineMode(widgets, self.controls, limits)
        low, high, _ = CONTROL_RANGES["crank_angle"]
        self.play = widgets.Play(value=int(values["crank_angle"]), min=low, max=high, step=int(play_step),
                                 interval=int(play_interval), repeat=True, description="turn the crank",
                                 show_repeat=False)
        self.play_link = widgets.jslink((self.play, "value"), (self.controls["crank_angle"], "value"))
        self.preset_menu = widgets.Dropdown(
            options=[("(your own)", CUSTOM)] + [(p.label, key) for key, p in LINKAGE_PRESETS.items()],
            value=CUSTOM, description="preset", layout=widgets.Layout(width=px(290, projector=projector)))
        self.buttons = make_buttons(widgets)
        self.status = widgets.HTML(value="", layout=widgets.Layout(flex="1 1 240px"))
        if figsize is None:
            figsize = PROJECTOR_FIGSIZE if projector else FIGSIZE
        self.view = ExplorerFigure(new_figure(self.backend, figsize, dpi, bare=True),  # no toolbar over the readouts
                                   fontsize=PROJECTOR_FONT_SIZE if projector else FONT_SIZE)
        # the picture follows the notebook's width (its PNG is sharp up to about 1.3 times its size)
        self.image = widgets.Image(format="png", layout=widgets.Layout(width="100%", height="auto",
                                                                       max_width=f"{1.6 * figsize[0] * dpi:.0f}px"))
        # with ipympl, the canvas follows the notebook's width, its picture scaled (see .sizing)
        self.probe = width_probe(widgets) if self.backend == "ipympl" else None
        self.follow = None if self.probe is None else FollowWidth(self.probe, self.figure, scale=True,
                                                                  least=0.6 * figsize[0] * dpi,
                                                                  most=1.6 * figsize[0] * dpi, in_view=False)
        self._head = tuple(w for w in (self.probe, projector_style(widgets) if projector else None) if w is not None)
        self.ui = make_layout(widgets, self, self.figure.canvas if self.backend == "ipympl" else self.image,
                              head=self._head, projector=projector)

        for control in self.controls.values():
            control.observe(self._on_control, names="value")
        self.preset_menu.observe(self._on_preset_menu, names="value")
        self.buttons["random"].on_click(lambda _: self.apply_preset(RANDOM))
        self.buttons["reset"].on_click(lambda _: self.apply_preset(RESET))
        self.buttons["ask"].on_click(lambda _: self.ask_network())
        self.update()
        _say_clipped(self.status, self.controls, values)

    # ------------------------------------------------------------------ values
    @property
    def figure(self):
        """The matplotlib Figure."""
        return self.view.figure

    @property
    def axes(self):
        """``"linkage"`` and ``"descriptors"``, the two panels."""
        return self.view.axes

    @property
    def artists(self):
        """The artists updated in place (see :class:`ExplorerFigure`)."""
        return self.view.artists

    @property
    def values(self):
        """The controls' values: ``{"r1": .., ..., "crank_angle": degrees, "branch": -1 or 1}``."""
        return {name: control.value for name, control in self.controls.items()}

    @property
    def readout(self):
        """The readouts as text: Grashof type, crank-rocker or not, transmission angles."""
        r = self.state.readouts
        return (f"Grashof type: {r['grashof']}\ncrank-rocker: {r['crank_rocker']}\n"
                f"transmission angle: {r['transmission']}")

    @property
    def proposal(self):
        """The network's four-bar after :meth:`ask_network`, until the curve changes; else None."""
        return None if self.network_proposal is None else self.network_proposal.fourbar

    @contextmanager
    def _held(self):
        """Change widgets without the observers reacting."""
        self._holding = True
        try:
            yield
        finally:
            self._holding = False

    def set(self, *, widen=False, **values):
        """Set several controls at once, with one update of the figure.

        All or nothing: unknown names and values a control does not take (see
        :func:`control_value`) raise LinkageError before any control changes. Lengths and
        theta_c outside the sliders' limits are clipped to them, as the sliders would, and
        the status line says so, unless ``widen``.

        Parameters
        ----------
        widen : bool, default False
            Raise a length slider's top (to a whole number) where a value lies beyond it,
            instead of clipping the value.
        **values : float or int
            Control values by name (see :data:`~linkage_lab.classroom.explorer_state.CONTROL_NAMES`).

        Returns
        -------
        Explorer
            Itself.

        See Also
        --------
        apply_preset
        """
        check_control_names(values)
        values = {name: control_value(name, value) for name, value in values.items()}
        before = self.values
        with self._held():
            if widen:
                self.fine.widen(widened_limits(values))
            self.fine.apply(fine=False)             # the whole ranges while the values jump
            for name, value in values.items():
                self.controls[name].value = value
            self.fine.apply()
        changed = {name for name in values if self.controls[name].value != before[name]}
        if changed - {"crank_angle"}:
            self._shape_changed()
        elif changed:
            self._update_pose()
        _say_clipped(self.status, self.controls, values)
        return self

    # ------------------------------------------------------------------ presets
    def apply_preset(self, name):
        """Load a preset: a key of :data:`LINKAGE_PRESETS`, ``"random crank-rocker"`` or ``"reset"``.

        ``"random crank-rocker"`` draws the next of a seeded series
        (:func:`~linkage_lab.classroom.explorer_state.random_crank_rocker_values`), so a class sees the
        same sequence every time. ``"reset"`` goes back to the values the explorer started with.

        Parameters
        ----------
        name : str

        Returns
        -------
        Explorer
            Itself.
        """
        values, note, key = preset_values(name, initial=self.initial_values, seed=self.seed, draw=self._random_draws)
        self._random_draws += name == RANDOM
        self.set(**values)
        with self._held():
            self.preset_menu.value = key
        self.status.value = f"<i>{note}</i>"
        return self

    def _on_preset_menu(self, change):
        if not self._holding and change["new"] != CUSTOM:
            self.apply_preset(change["new"])

    def _on_control(self, change):
        if self._holding:
            return
        old, new = change["old"], change["new"]
        _refuse_and_revert(self, change["owner"], old, new)
        if isinstance(new, float) and abs(new - old) <= 1e-9 * max(1.0, abs(old)):
            return  # the browser snapping a value onto the slider's grid: rounding, not a move
        if change["owner"] is self.controls["crank_angle"]:
            self._update_pose()
            return
        with self._held():
            self.preset_menu.value = CUSTOM
            self.fine.follow(next(key for key, c in self.controls.items() if c is change["owner"]))
        self._shape_changed()

    # ------------------------------------------------------------------ recompute
    def _shape_changed(self):
        if self.proposal is not None:
            self.network_proposal = None
            self.status.value = "<i>the curve changed: ask the network again for this one</i>"
        self.update()

    def update(self):
        """Recompute everything from the controls and redraw (the observers call this)."""
        top = max(self.fine.limits[name][1] for name in ("r1", "r3", "r4", "r5"))
        self.state = ExplorerState.from_values(self.values, n_points=self.n_points, max_length=top)
        self.view.show(self.state, self.network_proposal)
        self._redraw()

    def _update_pose(self):
        """Move the links to the crank angle of the slider (the curve stays as it is)."""
        self.state = self.state.at_crank_angle(self.controls["crank_angle"].value)
        self.view.show_pose(self.state)
        self._redraw()

    # ------------------------------------------------------------------ the network
    @property
    def network(self):
        """The network "Ask the network" uses: the injected one, or the paper's (shipped)."""
        if self._network is None:
            self._network = _paper_network()
        return self._network

    def ask_network(self):
        """Put the current curve's descriptors through the network and overlay its proposal.

        The proposed four-bar's coupler curve is laid over the current one by the paper's
        superposition, its mirror image if that fits better (:meth:`NetworkProposal.for_state`),
        and its dimensions are shown.

        Returns
        -------
        FourBar or None
            None (with a message) when the current curve has no descriptors.
        """
        state = self.state
        if state.descriptors is None:
            self.network_proposal = NetworkProposal.declined()
            self.status.value = ("<b>the network needs a simple closed curve</b>: "
                                 + state.descriptor_problem.replace("\n", " "))
        else:
            self.network_proposal = NetworkProposal.of_network(self.network, state)
            self.status.value = "<i>the dashed curve is the network's proposal; refine it with synthesize()</i>"
        self.view.show(state, self.network_proposal)
        self._redraw()
        return self.proposal

    # ------------------------------------------------------------------ drawing
    def png(self):
        """The figure as PNG bytes (:meth:`ExplorerFigure.png`).

        Returns
        -------
        bytes
        """
        return self.view.png()

    def _redraw(self):
        if self.backend == "ipympl":
            self.view.draw()
        elif self.backend == "image":
            self.image.value = self.png()

    def close(self):
        """Close every widget of the explorer (the figure's canvas widget too, with ipympl)."""
        close_widgets(self.ui, self.image, self.play_link, self.fine.toggle, *self._head)

    def _repr_mimebundle_(self, **kwargs):
        return self.ui._repr_mimebundle_(**kwargs)

    def __repr__(self):
        v = self.values
        return (f"Explorer(r1={v['r1']}, r3={v['r3']}, r4={v['r4']}, r5={v['r5']}, "
                f"theta_c={v['theta_c']}, branch={v['branch']}, crank_angle={v['crank_angle']}°)")


def explore(start="example 1", *, network=None, seed=0, n_points=360, backend=None, projector=False, widen=False,
            **values):
    """The classroom explorer: ``display(explore().ui)`` in a notebook.

    Parameters
    ----------
    start : str, FourBar or sequence of 5 floats, default "example 1"
        Where to start (and where "reset" returns): a key of :data:`LINKAGE_PRESETS`, a
        linkage, or ``(r1, r3, r4, r5, theta_c)``.
    network : fitted estimator, optional
        What "Ask the network" uses (anything :func:`linkage_lab.synthesis.network.predict_fourbars`
        takes). By default the paper's network, :func:`linkage_lab.synthesis.network.paper_network`,
        shipped with the package, loaded on first use and then kept in memory.
    seed : int, default 0
        Seed of the "random crank-rocker" series.
    n_points : int, default 360
        Crank angles on the coupler curve.
    backend : {None, "image", "ipympl", "none"}
        How redraws reach the screen (see :mod:`linkage_lab.classroom.backend`); detected by
        default.
    projector : bool, default False
        A larger presentation: the figure's text at 15 points instead of 12, in a taller figure,
        and the widgets' text at 18 px instead of 13
        (:func:`~linkage_lab.classroom.sizing.projector_style`).
    widen : bool, default False
        Raise a length slider's top where a start value lies beyond the sliders' 15 crank
        lengths, instead of clipping the value.
    **values
        Override single controls: ``r1``, ``r3``, ``r4``, ``r5``, ``theta_c``, ``branch`` and
        ``crank_angle`` (degrees, 0-359).

    Returns
    -------
    Explorer

    Examples
    --------
    >>> ex = explore("straight line", crank_angle=90, backend="none")
    >>> ex.fourbar.params.tolist(), ex.grashof.is_crank_rocker
    ([2.0, 2.5, 2.5, 5.0, 0.0], True)
    >>> ex.close()
    """
    return Explorer(start_values(start, **values), n_points=n_points, network=network, seed=seed, backend=backend,
                    projector=projector, widen=widen)
