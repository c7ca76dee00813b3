"""Candidate sources: where the starts of a search come from, one source per kind of target.

Each source has one interface (:class:`Source`), which :func:`.search.search` uses:

* ``rounds(target)``: the rounds of starts (:class:`.search.Round`), the first the most promising;
* ``rank(target, starts, **options)``: the starts placed on the target, as
  :class:`.search.Candidate`, best first;
* ``choose(fitted, target, tol)``: the answer among the fits (the best, but of an open path
  the most compact of those as good as the best, within ``max_size`` and ``bounds``);
* ``n_rounds``, ``description`` (for the progress bar), ``start_angles`` (how the point fit
  starts each point's crank angle), ``accept_placed`` (whether a ranked start within ``tol``
  is the answer) and ``polish`` (``(count, max_nfev)`` of the final fits, or None);
* ``proposal``: the network's proposal, once ``rounds`` ran (None for sources without one).

:class:`DescriptorSource` serves simple closed curves (the atlas of the paper's descriptors
plus the network's proposal: ours), :class:`PaperSource` the paper's published pipeline,
:class:`CrossingSource` closed curves that cross themselves, :class:`PartialSource` open paths,
:class:`PrecisionSource` precision points (few points, passed exactly, or prescribed timing or
pivots: :func:`.precision.solve_precision_points`).
"""

from __future__ import annotations

import warnings
from itertools import zip_longest

import numpy as np

from ..core.joints import solve_joints
from ..core.linkage import FourBar
from ..core.similarity import Similarity
from ..curves.alignment import procrustes
from ..curves.resampling import resample_by_arc_length
from ..descriptors.harmonic import SAMPLES, harmonic_magnitudes
from .atlas import ARC_ANGLES, crossing_atlas, default_atlas, partial_atlas
from .dataset import ATLAS_RANGES
from .placement import place_fourbar, place_fourbars
from .precision import constraint_violations, linkage_size, solve_precision_points
from .refine import refine_descriptors, refine_descriptors_batch
from .sampling import sample_crank_rockers
from .search import Candidate, Round, point_error
from .target import arc_fractions

__all__ = ["Source", "DescriptorSource", "PaperSource", "CrossingSource", "PartialSource", "PrecisionSource",
           "network_proposal",
           "ROUND_REFINEMENT", "QUICK_STARTS", "SCREEN_NFEV", "WIDE_FITS", "MEASURED_PER_FIT", "POLISHED",
           "POLISH_NFEV", "STALL", "COMPACT_POOL", "COMPACT_SIZE", "COMPACT_SLACK", "CLOSE_FIT",
           "SCREEN_ANGLES", "ROUGHNESS_DEGREE", "roughness"]

#: Descriptor refinement of each round's starts (:func:`refine.refine_descriptors_batch`): the
#: points of the trial curves and the residual evaluations. The many starts of the wide second
#: round only need ranking, which coarser curves and fewer steps do as well.
ROUND_REFINEMENT = ({"n_points": 180, "max_nfev": 20}, {"n_points": 90, "max_nfev": 10})
#: The nearest atlas starts refined and placed first, alone: for a target close to a coupler
#: curve one of them is usually within ``tol`` already, and the search ends there.
QUICK_STARTS = 3
#: Point-fit evaluations of each start fitted in a round (:func:`refine.refine_points_batch`).
SCREEN_NFEV = 40
#: Starts fitted in the wide second round, as a multiple of ``n_fits``.
WIDE_FITS = 4
#: Starts of the wide round whose point error is measured: this many times those fitted, the
#: best by the similarity placement's own gap.
MEASURED_PER_FIT = 3
#: The best fitted linkages that get this many further point-fit evaluations at the end.
POLISHED = 4
POLISH_NFEV = 200
#: A point fit of a simple closed curve stops when its cost fell by less than this fraction over
#: this many evaluations (a crawl along a valley floor; exact fits never stall so).
STALL = (20, 1e-4)
#: Of an open path: the nearest sub-arcs of the partial atlas whose size is screened
#: (:func:`.precision.linkage_size` over the sub-arc's own :data:`SCREEN_ANGLES` samples); those
#: of size at most :data:`COMPACT_SIZE` are the compact starts.
COMPACT_POOL = 2000
COMPACT_SIZE = 4.5
SCREEN_ANGLES = 16
#: Of an open path: a fit farther than the best by at most this many times the points' own
#: roughness (:func:`roughness`: a hand's jitter), or within ``tol``, is as good as the best, and
#: the most compact of those is the answer.
COMPACT_SLACK = 1.0
#: The degree of the smooth curve (in arc length) whose residual is a path's roughness.
ROUGHNESS_DEGREE = 8
#: Of an open path: a close fit (relative RMS). While none is, the rest of the laid starts are
#: fitted in a second round; only a close best is traded for a more compact fit.
CLOSE_FIT = 0.006


def network_proposal(target, network=None):
    """The network's proposal for a simple closed target.

    Parameters
    ----------
    target : Target
    network : fitted estimator, optional
        Default :func:`network.paper_network` (trained and cached on first use).

    Returns
    -------
    ndarray of shape (5,)
    """
    from .network import predict_fourbars

    return predict_fourbars(network, target.descriptors)[0]   # None: the shipped network, without scikit-learn


class Source:
    """A candidate source: the interface that :func:`.search.search` uses (see the module docstring).

    Attributes
    ----------
    n_rounds : int
        How many rounds :meth:`rounds` gives (for the progress bar).
    description : str
        The kind of target, in words.
    start_angles : {"nearest", "in order"}
        How the point fit starts each point's crank angle (:func:`.search.point_fit`).
    accept_placed : bool
        Whether a ranked start within ``tol`` is the answer (the ranking is a point error).
    polish : (int, int) or None
        How many of the best fits get how many more evaluations at the end.
    stall : (int, float) or None
        The point fits' stall rule (:func:`.search.point_fit`), or None.
    proposal : ndarray of shape (5,) or None
        The network's proposal, once :meth:`rounds` ran.
    """

    n_rounds, description, start_angles, accept_placed, polish, proposal = 1, "the target", "nearest", True, None, None
    stall = None

    def rounds(self, target):
        """The rounds of starts for a target, the most promising first.

        Parameters
        ----------
        target : Target

        Returns
        -------
        list of Round
        """
        raise NotImplementedError

    def rank(self, target, starts):
        """A round's starts placed on the target, best first.

        Parameters
        ----------
        target : Target
        starts : list
            A round's starts.

        Returns
        -------
        list of Candidate
        """
        raise NotImplementedError

    def choose(self, fitted, target, tol):
        """The answer among the fits: the best.

        Parameters
        ----------
        fitted : list of Candidate
            Best first.
        target : Target
        tol : float

        Returns
        -------
        Candidate
        """
        return fitted[0]


class DescriptorSource(Source):
    """Simple closed curves (ours): the nearest shapes in the descriptor atlas and the network's
    proposal, then the farther neighbours and random crank-rockers (seeded); each start refined
    on the descriptors and placed by the best similarity, all of a round at once.

    Parameters
    ----------
    atlas : Atlas, optional
        Of kind ``"descriptors"``; default :func:`atlas.default_atlas`.
    network : fitted estimator, optional
    n_starts, max_starts, n_fits : int
        As for :func:`pipeline.synthesize`.
    seed : int, Generator or None
    """

    n_rounds, description, polish, stall = 2, "the simple closed curve", (POLISHED, POLISH_NFEV), STALL

    def __init__(self, atlas=None, network=None, *, n_starts=12, max_starts=96, n_fits=3, seed=0):
        self.atlas, self.network, self.proposal = atlas, network, None
        self.n_starts, self.max_starts, self.n_fits, self.seed = n_starts, max_starts, n_fits, seed

    def rounds(self, target):
        # The nearest atlas shapes and the network's proposal, then the farther and random ones.
        self.proposal = network_proposal(target, self.network)
        atlas = default_atlas() if self.atlas is None else self.atlas
        neighbours = atlas.linkages(atlas.nearest(target.descriptors, self.max_starts).rows)
        farther = neighbours[self.n_starts:]
        random = sample_crank_rockers(max(len(farther) // 3, 1), seed=self.seed, **ATLAS_RANGES)
        wide = WIDE_FITS * self.n_fits
        return [Round([*neighbours[:self.n_starts], self.proposal], self.n_fits, SCREEN_NFEV, quick=QUICK_STARTS,
                      options={"refinement": ROUND_REFINEMENT[0]}),
                Round([*farther, *random], wide, SCREEN_NFEV,
                      options={"refinement": ROUND_REFINEMENT[1], "measured": MEASURED_PER_FIT * wide})]

    def rank(self, target, starts, refinement, measured=None):
        """Refine the starts on the descriptors and place them, all at once; the ``measured`` best
        by the placement's gap (all if None), by point error.

        Parameters
        ----------
        target : Target
        starts : list of ndarray of shape (5,)
        refinement : dict
            Keyword arguments of :func:`refine.refine_descriptors_batch`.
        measured : int, optional

        Returns
        -------
        list of Candidate
            Best first.
        """
        refined = [result.linkage for result in refine_descriptors_batch(starts, target.descriptors, **refinement)]
        placed, gaps = place_fourbars(refined, target.curve)
        keep = np.argsort(gaps, kind="stable")[:measured]
        return sorted((Candidate(point_error(placed[i], target), refined[i], placed[i]) for i in keep),
                      key=lambda item: item.error)


class PaperSource(Source):
    """The paper's published pipeline: the network's proposal, refined on the descriptors as
    published and placed by the best similarity.

    Parameters
    ----------
    network : fitted estimator, optional
    n_fits : int, default 3
    """

    description = "the simple closed curve"

    def __init__(self, network=None, *, n_fits=3):
        self.network, self.n_fits, self.proposal = network, n_fits, None

    def rounds(self, target):
        # One round: the network's proposal.
        self.proposal = network_proposal(target, self.network)
        return [Round([self.proposal], self.n_fits, POLISH_NFEV)]

    def rank(self, target, starts):
        # Refine each start on the descriptors (the paper's objective) and place it.
        refined = [refine_descriptors(params, target.descriptors, objective="paper", n_points=360,
                                      max_nfev=100).linkage for params in starts]
        placed = [place_fourbar(fourbar, target.curve) for fourbar in refined]
        return sorted((Candidate(point_error(p, target), fb, p) for fb, p in zip(refined, placed)),
                      key=lambda item: item.error)


class CrossingSource(Source):
    """Closed curves that cross themselves: the nearest members of the crossing atlas by the
    magnitudes of the curve's own harmonics, placed by the best similarity; fitted with the
    points' crank angles started in their order along the curve. A third, widest round is
    reached only when the second leaves the best fit above ``widen_above``; once the search has
    gone past the first round, the two best fits get 400 more evaluations at the end (slow
    valleys, where a fit stopped short of the coupler curve). A target that the first round
    fits pays for neither.

    Parameters
    ----------
    atlas : Atlas, optional
        Of kind ``"crossing"``; default :func:`atlas.crossing_atlas`.
    n_neighbours, n_fits : int, default 12 and 4
        Neighbours placed in the first round, and how many of them are fitted.
    more_neighbours, more_fits : int, default 48 and 6
        The same for the second round.
    most_neighbours, most_fits : int, default 240 and 24
        The same for the third round.
    """

    n_rounds, description, start_angles = 3, "the curve that crosses itself", "in order"

    def __init__(self, atlas=None, *, n_neighbours=12, n_fits=4, more_neighbours=48, more_fits=6,
                 most_neighbours=240, most_fits=24):
        self.atlas, self.n_neighbours, self.n_fits = atlas, n_neighbours, n_fits
        self.more_neighbours, self.more_fits = more_neighbours, more_fits
        self.most_neighbours, self.most_fits = most_neighbours, most_fits
        self.ranked = 0

    @property
    def polish(self):
        """``(2, 400)`` once more than one round was ranked, else None."""
        return (2, 2 * POLISH_NFEV) if self.ranked > 1 else None

    def rounds(self, target):
        # The nearest neighbours, then the farther ones, then the farthest.
        self.ranked = 0
        atlas = crossing_atlas() if self.atlas is None else self.atlas
        first, second = self.n_neighbours, self.n_neighbours + self.more_neighbours
        rows = atlas.nearest(harmonic_magnitudes(target.curve), second + self.most_neighbours).rows
        params = list(atlas.linkages(rows))
        return [Round(params[:first], self.n_fits), Round(params[first:second], self.more_fits),
                Round(params[second:], self.most_fits)]

    def rank(self, target, starts):
        # Place each start on the target's smooth curve, all at once; by point error.
        self.ranked += 1
        fourbars = [FourBar.from_params(params) for params in starts]
        placed = place_fourbars(fourbars, target.curve)[0]
        return sorted((Candidate(point_error(p, target, n_points=720), fb, p) for fb, p in zip(fourbars, placed)),
                      key=lambda item: item.error)


class PartialSource(Source):
    """Open paths: the nearest sub-arcs of the partial atlas by the magnitudes of the path's
    retrace, and the nearest compact ones (:data:`COMPACT_SIZE`, among :data:`COMPACT_POOL`),
    each laid onto the path by a complex Procrustes fit (both directions, mirror allowed) with
    each point's crank angle on it; fitted the best by Procrustes gap and the best compact in
    turn, the rest by gap in a second round while no fit is within :data:`CLOSE_FIT`; of
    the fits as good as the best (:meth:`choose`) the most compact is the answer.

    Parameters
    ----------
    atlas : Atlas, optional
        Of kind ``"partial"``; default :func:`atlas.partial_atlas`.
    n_neighbours : int, default 24
        Nearest sub-arcs laid onto the path, and as many nearest compact ones.
    n_fits : int, default 4
        Of those, how many are fitted (the best by gap and the best compact ones in turn).
    max_size : float, optional
        The linkage's extent (:func:`.precision.linkage_size`) at most this; the compact starts
        are those of screened size at most ``min(COMPACT_SIZE, max_size)``.
    bounds : (float, float), optional
        Lowest and highest link length, in the user's units.
    """

    n_rounds, description, start_angles, accept_placed = 2, "the open path", "in order", False

    def __init__(self, atlas=None, *, n_neighbours=24, n_fits=4, max_size=None, bounds=None):
        self.atlas, self.n_neighbours, self.n_fits = atlas, n_neighbours, n_fits
        self.max_size, self.bounds, self.compact = max_size, bounds, set()

    def _searched(self):
        """The atlas given, or the default (built and cached on first use)."""
        return partial_atlas() if self.atlas is None else self.atlas

    def rounds(self, target):
        # One round: the nearest sub-arcs and the nearest compact ones, as atlas rows.
        atlas = self._searched()
        rows = atlas.nearest(harmonic_magnitudes(target.fit_points, open_path=True),
                             max(COMPACT_POOL, self.n_neighbours)).rows
        limit = COMPACT_SIZE if self.max_size is None else min(COMPACT_SIZE, self.max_size)
        compact = rows[_sub_arcs(atlas, rows, SCREEN_ANGLES)[1] <= limit][:self.n_neighbours]
        self.compact = set(compact.tolist())
        nearest = rows[:self.n_neighbours]
        starts = [*nearest, *compact[~np.isin(compact, nearest)]]
        return [Round(starts, self.n_fits, widen_above=CLOSE_FIT),
                Round(starts, self.n_fits, options={"skip": self.n_fits})]

    def rank(self, target, starts, skip=0):
        """Lay each sub-arc onto the path, by Procrustes gap with each point's crank angle: the
        best and the best compact in turn; or, after the first ``skip`` of those, the rest by gap.

        Parameters
        ----------
        target : Target
        starts : list of int
            Rows of the partial atlas.
        skip : int, default 0

        Returns
        -------
        list of Candidate
        """
        atlas, z = self._searched(), target.fit_points
        n_arc = SAMPLES // 2 + 1
        path = resample_by_arc_length(z, n_arc, closed=False)
        fractions = arc_fractions(z, closed=False)
        even = np.linspace(0, 1, n_arc)
        rows = np.asarray(starts, dtype=int)
        arcs, _, thetas = _sub_arcs(atlas, rows, 4 * ARC_ANGLES)
        laid, compact = [], []
        for row, arc, theta in zip(rows, arcs, thetas):
            s = arc_fractions(arc, closed=False)
            sample = np.interp(even, s, arc.real) + 1j * np.interp(even, s, arc.imag)
            gap, factor, offset, mirror, backwards = procrustes(sample, path, mirror=True, reverse=True)
            fourbar = FourBar.from_params(atlas.linkages(row))
            own = np.interp(1 - fractions if backwards else fractions, s, theta)   # the normal form's crank angles
            angles = np.angle(factor) - own if mirror else np.angle(factor) + own
            laid.append(Candidate(gap, fourbar, fourbar.moved(Similarity.from_factor(factor, offset, mirror=mirror)),
                                  angles))
            compact.append(int(row) in self.compact)
        order = np.argsort([c.error for c in laid], kind="stable")
        turns = zip_longest(order, [i for i in order if compact[i]])
        taken = list(dict.fromkeys(i for pair in turns for i in pair if i is not None))
        if skip:
            rest = set(taken[skip:])
            taken = [i for i in order if i in rest]
        return [laid[i] for i in taken]

    def choose(self, fitted, target, tol):
        """The answer among the fits: of those meeting ``max_size`` and ``bounds`` (all, with a
        warning naming the constraint that binds, if none does), the most compact of those
        within ``tol`` or as good as a close best (one within :data:`CLOSE_FIT`; as good: within
        :data:`COMPACT_SLACK` times the points' :func:`roughness`, at most the best error, of it).

        Parameters
        ----------
        fitted : list of Candidate
            Best first.
        target : Target
        tol : float

        Returns
        -------
        Candidate

        Warns
        -----
        UserWarning
            When no fit meets ``max_size`` and ``bounds``: the best is returned.
        """
        fitted = [c for c in fitted if np.isfinite(c.error)] or fitted[:1]
        sizes = [linkage_size(c.placed, c.angles, target.fit_points) for c in fitted]
        broken = [constraint_violations(size, np.multiply(c.placed.link_lengths, target.radius), self.max_size,
                                        self.bounds)
                  for c, size in zip(fitted, sizes)]
        allowed = [i for i, b in enumerate(broken) if not b]
        if not allowed:
            warnings.warn(f"no crank-rocker found satisfies {' and '.join(broken[0])}; returning the best found",
                          UserWarning, stacklevel=4)
            return fitted[0]
        best = fitted[allowed[0]].error
        within = best + COMPACT_SLACK * min(roughness(target.fit_points), best) if best <= CLOSE_FIT else best
        good = [i for i in allowed if fitted[i].error <= max(tol, within)]
        return fitted[min(good, key=lambda i: sizes[i])]


def roughness(points):
    """An open path's own roughness: the RMS distance of its points from the least-squares
    curve of degree :data:`ROUGHNESS_DEGREE` (at most a third of the points) in their arc
    length, for the degrees of freedom left; about the jitter of a hand-drawn stroke, and
    near 0 for points of a smooth curve.

    Parameters
    ----------
    points : complex ndarray of shape (n,)

    Returns
    -------
    float

    Examples
    --------
    >>> s = np.linspace(0.0, 1.0, 40)
    >>> bool(roughness(np.exp(1j * s)) < 1e-6)
    True
    >>> jitter = 1e-3 * np.random.default_rng(1).normal(size=(40, 2)) @ [1, 1j]
    >>> bool(0.5e-3 < roughness(np.exp(1j * s) + jitter) < 2e-3)
    True
    """
    z = np.asarray(points, dtype=complex)
    degree = min(ROUGHNESS_DEGREE, z.size // 3)
    basis = np.polynomial.chebyshev.chebvander(2 * arc_fractions(z, closed=False) - 1, degree)
    residual = z - basis @ np.linalg.lstsq(basis, z, rcond=None)[0]
    return float(np.sqrt(np.sum(np.abs(residual) ** 2) / max(z.size - degree - 1, 1)))


def _sub_arcs(atlas, rows, n_angles):
    """The partial atlas's sub-arcs of ``rows`` (normal form), their sizes
    (:func:`.precision.linkage_size` over their own samples) and their crank angles.

    Parameters
    ----------
    atlas : Atlas
        Of kind ``"partial"``.
    rows : ndarray of int
    n_angles : int
        Crank-angle samples of each sub-arc.

    Returns
    -------
    arcs : complex ndarray of shape (len(rows), n_angles)
    sizes : ndarray of shape (len(rows),)
    thetas : ndarray of shape (len(rows), n_angles)
    """
    p = atlas.linkages(rows).reshape(-1, 5)
    thetas = atlas.columns["start"][rows][:, None] + atlas.columns["span"][rows][:, None] * np.linspace(0, 1, n_angles)
    A, B, P = solve_joints(0.0, p[:, :1], 1.0, p[:, 1:2], p[:, 2:3], p[:, 3:4], p[:, 4:5], -1, thetas)
    centre = P.mean(axis=1, keepdims=True)
    joints = np.concatenate([A, B, P, np.zeros_like(centre), p[:, :1] + 0j], axis=1)
    sizes = np.max(np.abs(joints - centre), axis=1) / np.max(np.abs(P - centre), axis=1)
    return P, sizes, thetas


class PrecisionSource(Source):
    """Precision points: crank-rockers through the points at their own crank angles, with or
    without prescribed timing, a fixed crank pivot or ground direction
    (:func:`.precision.solve_precision_points`, many screened starts refined at once); ranked by
    the point error at those angles, every distinct solution kept in ``solutions``.

    Parameters
    ----------
    timing : ndarray of shape (n,) or None
        Checked (:func:`.precision.check_timing`), in the user's terms.
    crank_pivot : complex or None
        In the user's frame.
    ground_angle : float or None
    tol : float
        Relative RMS at which a solution is exact.
    n_starts : int or None
    seed : int, Generator or None
    max_size : float or None
    bounds : (float, float) or None
        Link lengths in the user's units.
    """

    description, accept_placed = "the precision points", True

    def __init__(self, *, timing=None, crank_pivot=None, ground_angle=None, tol=1e-9, n_starts=None, seed=0,
                 max_size=None, bounds=None):
        self.timing, self.crank_pivot, self.ground_angle = timing, crank_pivot, ground_angle
        self.tol, self.n_starts, self.seed, self.max_size, self.bounds = tol, n_starts, seed, max_size, bounds
        self.solutions = []

    def rounds(self, target):
        # One round, one "start": the solve itself screens its many starts.
        return [Round([None], 0)]

    def rank(self, target, starts):
        # Solve in the target's normal frame; every distinct solution, best first.
        pivot = None if self.crank_pivot is None else (self.crank_pivot - target.centre) / target.radius
        bounds = None if self.bounds is None else tuple(b / target.radius for b in self.bounds)
        self.solutions = solve_precision_points(target.points, timing=self.timing, crank_pivot=pivot,
                                                ground_angle=self.ground_angle, n_starts=self.n_starts,
                                                seed=self.seed, tol=self.tol, max_size=self.max_size, bounds=bounds)
        return [Candidate(s.rms_error_relative, s.placed.to_fourbar(), s.placed, s.crank_angles + s.placed.ground_angle)
                for s in self.solutions]
