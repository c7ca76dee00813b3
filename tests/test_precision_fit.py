"""The batched Levenberg-Marquardt of the precision points (synthesis._precision_fit): starts that
run into the same solution end as twins, and the geodesic acceleration reaches round-off."""

import numpy as np

from linkage_lab.core import FourBar, coupler_points
from linkage_lab.synthesis._precision_fit import MERGE, Problem, initial_unknowns, refine, screen_starts


def nine_points():
    fourbar = FourBar(3.0, 3.5, 2.5, 1.5, 0.6)
    angles = np.linspace(0.2, 5.0, 9)
    z = coupler_points(*fourbar.placed_numbers, angles)
    z = z - z.mean()
    return Problem(z / np.sqrt(np.mean(np.abs(z) ** 2)), None, "free")


def test_starts_near_one_solution_end_as_its_twin_and_a_start_reaches_round_off():
    problem = nine_points()
    U, branch, sigma = initial_unknowns(problem, screen_starts(problem, 8, 256, np.random.default_rng(1)))
    U = np.vstack([U, U[:1] + MERGE / 10, U[:1]])     # two more starts where the first starts
    branch, sigma = np.append(branch, branch[[0, 0]]), np.append(sigma, sigma[[0, 0]])
    found, rms = refine(problem, U, branch, sigma)
    assert rms.min() < 1e-12
    assert np.array_equal(found[-1], found[0]) and np.array_equal(found[-2], found[0])   # twins: one solution
    assert rms[-1] == rms[0] == rms[-2]
