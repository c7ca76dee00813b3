"""The paper's neural network (Table 1) as a scikit-learn estimator, with training and evaluation.

Table 1 of the paper and what each line becomes here:

=====================================  ==============================================
Matlab Neural Network Toolbox           scikit-learn
=====================================  ==============================================
22 input neurons                        the 22 descriptors ``[A_1..A_11, alpha_1..alpha_11]``
``mapminmax`` on inputs, to [-1, 1]     ``MinMaxScaler(feature_range=(-1, 1))`` in a Pipeline
3 hidden layers of [22, 5, 5]           ``MLPRegressor(hidden_layer_sizes=(22, 5, 5))``
``tansig`` hidden transfer function     ``activation="tanh"`` (tansig is tanh)
5 output neurons, ``purelin``           MLPRegressor's output layer is linear (identity)
``trainbfg`` (BFGS quasi-Newton)        ``solver="lbfgs"`` (limited-memory BFGS)
``msereg`` (MSE + weight penalty)       squared error + ``alpha`` * L2 penalty on weights
``mapminmax`` on targets, to [-1, 1]    ``TransformedTargetRegressor(MinMaxScaler((-1, 1)))``
=====================================  ==============================================

``msereg`` is ``gamma * mse + (1 - gamma) * msw`` (msw the mean squared weight); scikit-learn
minimises ``mse / 2 + alpha * ||W||^2 / (2 n)``, the same trade-off with another scaling.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import tempfile
import warnings
from pathlib import Path

import numpy as np
from sklearn.compose import TransformedTargetRegressor
from sklearn.exceptions import ConvergenceWarning
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import MinMaxScaler

from .dataset import build_dataset, cache_dir

__all__ = ["make_paper_network", "train_paper_network", "paper_network", "predict_fourbars"]


def make_paper_network(hidden_layer_sizes=(22, 5, 5), alpha=1e-4, max_iter=1000, random_state=0):
    """An untrained estimator equivalent to the paper's Table 1 (see the module docstring).

    Parameters
    ----------
    hidden_layer_sizes : tuple of int, default (22, 5, 5)
    alpha : float, default 1e-4
        L2 penalty, the regularisation part of ``msereg``.
    max_iter : int, default 1000
        Quasi-Newton iterations.
    random_state : int, default 0
        Seed of the initial weights.

    Returns
    -------
    sklearn.compose.TransformedTargetRegressor
        ``fit(X, Y)`` with X of shape (N, 22) and Y of shape (N, 5); ``predict(X)``.

    Examples
    --------
    >>> net = make_paper_network()
    >>> net.regressor.steps[-1][1].hidden_layer_sizes
    (22, 5, 5)
    """
    mlp = MLPRegressor(hidden_layer_sizes=tuple(hidden_layer_sizes), activation="tanh",
                       solver="lbfgs", alpha=alpha, max_iter=max_iter, max_fun=4 * max_iter,
                       random_state=random_state, tol=1e-7)
    return TransformedTargetRegressor(regressor=make_pipeline(MinMaxScaler((-1, 1)), mlp),
                                      transformer=MinMaxScaler((-1, 1)))


def train_paper_network(X, Y, **kwargs):
    """Fit :func:`make_paper_network` on descriptors ``X`` and dimensions ``Y``; silence only
    scikit-learn's iteration-limit warning (reaching max_iter is the paper's stopping rule too)."""
    net = make_paper_network(**kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        return net.fit(X, Y)


def paper_network(n=5000, seed=0, cache=True, **kwargs):
    """The paper's network trained on ``build_dataset(n, seed=seed)``, cached on disk.

    Returns
    -------
    estimator : fitted TransformedTargetRegressor
    """
    import sklearn

    from . import __version__

    mlp_settings = make_paper_network(**kwargs).regressor.steps[-1][1].get_params()
    key = json.dumps({"n": n, "seed": seed, "sklearn": sklearn.__version__, "version": __version__,
                      **mlp_settings}, sort_keys=True, default=str)
    path = cache_dir() / f"paper-network-{hashlib.sha256(key.encode()).hexdigest()[:16]}.pkl"
    if cache and path.exists():
        try:
            with open(path, "rb") as fh:
                return pickle.load(fh)
        except Exception as exc:  # a corrupt cache is rebuilt, never trusted
            warnings.warn(f"the cached network {path} is corrupt ({exc}); retraining", RuntimeWarning,
                          stacklevel=2)
    X, Y = build_dataset(n, seed=seed, cache=cache)
    net = train_paper_network(X, Y, **kwargs)
    if cache:
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            pickle.dump(net, fh)
        os.replace(tmp, Path(path))
    return net


def predict_fourbars(net, descriptors):
    """The network's dimensions ``(r1, r3, r4, r5, theta_c)`` for descriptor rows.

    Lengths are clipped to at least 1e-3 so that every row is a valid FourBar (the network is
    unconstrained and can propose a non-positive length far from its training data).

    Returns
    -------
    ndarray of shape (N, 5)
    """
    d = np.atleast_2d(np.asarray(descriptors, dtype=float))
    Y = np.asarray(net.predict(d)).reshape(len(d), 5)
    Y[:, :4] = np.maximum(Y[:, :4], 1e-3)
    return Y
