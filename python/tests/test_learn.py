"""Learnable, shown: the numpy cross-entropy learner of the examples, from a
fixed seed, beats zero input and comes near the core's PI angle hold on
``airtens/AngleHold-v0`` (about a minute)."""

import importlib.util
from pathlib import Path

import numpy as np


def load_example():
    path = Path(__file__).parents[1] / "examples" / "cem_angle_hold.py"
    spec = importlib.util.spec_from_file_location("cem_angle_hold", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_cross_entropy_learner_beats_zero_input_and_nears_the_pi_hold():
    cem = load_example()
    theta, history = cem.train(seed=0)
    assert np.isfinite(theta).all() and len(history) == 12
    scores = cem.evaluate(theta, seeds=range(100, 108))
    # Returns are negative (minus the mean angle error over 30 deg per step).
    assert scores["learned"] > scores["zero"] + 0.05 * abs(scores["zero"]), scores
    assert scores["learned"] > 1.05 * scores["pid"], scores
