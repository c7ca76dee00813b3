"""Shared test settings.

Hypothesis profiles (choose with the environment variable ``HYPOTHESIS_PROFILE``):

* ``default``: modest example counts and no deadline, so the whole suite stays fast and
  timing noise on a loaded CI machine never fails a test;
* ``thorough``: many more examples, for a local hunt after changing the maths.
"""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default",
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile(
    "thorough",
    max_examples=500,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


#: Table 2 of the paper, example 1: the input four-bar and the optimised one (branch -1).
TABLE2_EXAMPLE1_INPUT = (2.9587, 3.4723, 3.5771, 3.3454, 3.3771)
TABLE2_EXAMPLE1_OPTIMISED = (2.9662, 3.5503, 3.6504, 3.3455, 3.3798)


@pytest.fixture
def table2_example1():
    """(input, optimised) parameter tuples of the paper's Table 2, example 1."""
    return TABLE2_EXAMPLE1_INPUT, TABLE2_EXAMPLE1_OPTIMISED


@pytest.fixture
def unit_square():
    """The unit square, counter-clockwise, as a complex curve."""
    return np.array([0, 1, 1 + 1j, 1j])
