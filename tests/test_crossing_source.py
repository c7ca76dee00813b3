"""CrossingSource's rounds (issue 19 item 7): a third, widest round and a final polish, both only
for the targets that the first round does not fit; the held-out self-crossing curves they close."""

import numpy as np
import pytest

from linkage_lab import synthesize
from linkage_lab.synthesis import target
from linkage_lab.synthesis.sources import POLISH_NFEV, CrossingSource
from linkage_lab.teaching.evaluation import heldout_crossing_targets


def test_three_rounds_and_a_polish_only_past_the_first():
    points, _ = heldout_crossing_targets(1, seed=8080)[0]
    prepared = target.prepare_target(points)
    source = CrossingSource()
    rounds = source.rounds(prepared)
    assert [len(r.starts) for r in rounds] == [12, 48, 240] and [r.n_fits for r in rounds] == [4, 6, 24]
    assert source.n_rounds == len(rounds) and source.polish is None
    source.rank(prepared, rounds[0].starts)
    assert source.polish is None                     # the first round fitted it: no polish
    source.rank(prepared, rounds[1].starts[:2])
    assert source.polish == (2, 2 * POLISH_NFEV)
    source.rounds(prepared)
    assert source.polish is None                     # a new target starts afresh


@pytest.mark.parametrize("seed, n, index", [(8080, 100, 54),    # found in the third round (was 1.16%)
                                             (1234, 60, 23)])   # a slow valley, closed by the polish (was 3.3%)
def test_heldout_self_crossing_curves_that_were_missed_are_within_one_percent(seed, n, index):
    points, _ = heldout_crossing_targets(n, seed=seed)[index]
    result = synthesize(points)
    assert result.rms_error_relative < 0.01 and result.grashof.is_crank_rocker
    assert np.isfinite(result.crank_angles).all()
