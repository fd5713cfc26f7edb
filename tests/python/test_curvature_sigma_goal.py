# SPDX-License-Identifier: MIT
"""formwork.process_curvature with "sigma_goal": the solve stops at the first iteration whose
sigma (3.23) reaches the goal, reports "sigma_goal" and runs no re-initialization after it."""
import pytest

import formwork

HALVE = {"filters": [{"type": "scale", "kappa1": 0.5, "kappa2": 0.5}]}


def test_goal_stops_the_solve_once_sigma_reaches_it():
    sphere = formwork.icosphere(0.5, 2)
    _, full = formwork.process_curvature(sphere, dict(HALVE, solver={"reinitializations": 0}))
    _, goal = formwork.process_curvature(sphere, dict(HALVE, solver={"sigma_goal": 0.5}))
    assert goal["solves"] == 1
    solve = goal["rounds"][0]
    assert solve["termination"] == "sigma_goal"
    trace = solve["sigma_trace"]
    # The first iterate at or above the goal, and the one before it below.
    assert trace[-1] >= 0.5 > trace[-2]
    assert goal["sigma"] == pytest.approx(trace[-1], abs=1e-9)
    assert goal["iterations"] < full["iterations"]
    assert goal["sigma"] < full["sigma"]


def test_goal_above_one_is_refused_with_the_entry_named():
    sphere = formwork.icosphere(0.5, 1)
    with pytest.raises(formwork.Error, match=r"solver\.sigma_goal: must be at most 1"):
        formwork.process_curvature(sphere, dict(HALVE, solver={"sigma_goal": 1.5}))
