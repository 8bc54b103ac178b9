"""A numpy-only learner on ``airtens/AngleHold-v0``: the cross-entropy
method on a linear policy ``u = clip(w . observation + b, -1, 1)``.

Each generation draws a population of policies from a Gaussian, flies each
on the same few episodes (common random numbers: the seeds are the same
for every candidate of a generation), keeps the best fifth and refits the
Gaussian to them. From a fixed seed it is deterministic.

    python examples/cem_angle_hold.py

prints each generation's best mean return, then the learned policy's
return on held-out seeds against zero input and the core's PI angle hold.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import airtens

DIM = 5 + 1  # the observation's weights and a bias


def episode_return(env, act, seed: int) -> float:
    """The return of one episode flown by ``act(observation) -> input``."""
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(np.array([act(obs)], dtype=np.float32))
        total += reward
        done = terminated or truncated
    return total


def linear(theta: np.ndarray):
    """The linear policy of parameters ``theta`` (weights, then bias)."""
    w, b = theta[:-1], theta[-1]
    return lambda obs: float(np.clip(w @ obs + b, -1.0, 1.0))


def pid_return(env, seed: int) -> float:
    """The core's PI angle hold's return on the episode of ``seed``."""
    obs, _ = env.reset(seed=seed)
    hold = airtens.AngleHold(target=env.target)
    total, done = 0.0, False
    while not done:
        u = hold.input(float(obs[0]) * 30.0, airtens.envs.TICK)
        obs, reward, terminated, truncated, _ = env.step(np.array([u], dtype=np.float32))
        total += reward
        done = terminated or truncated
    return total


def train(
    seed: int = 0,
    generations: int = 12,
    population: int = 16,
    episodes: int = 4,
    max_seconds: float = 10.0,
    progress=None,
):
    """Cross-entropy method from ``seed``: the mean policy found and each
    generation's best mean return."""
    rng = np.random.default_rng(seed)
    env = gym.make("airtens/AngleHold-v0", max_seconds=max_seconds).unwrapped
    mean, std = np.zeros(DIM), np.full(DIM, 1.0)
    elite = max(2, population // 5)
    history = []
    for g in range(generations):
        seeds = rng.integers(0, 2**31 - 1, size=episodes)
        thetas = mean + std * rng.standard_normal((population, DIM))
        scores = np.array(
            [np.mean([episode_return(env, linear(t), int(s)) for s in seeds]) for t in thetas]
        )
        best = thetas[np.argsort(scores)[-elite:]]
        mean, std = best.mean(axis=0), best.std(axis=0) + 0.05
        history.append(float(scores.max()))
        if progress:
            progress(g, scores.max(), mean)
    return mean, history


def evaluate(theta: np.ndarray, seeds, max_seconds: float = 10.0) -> dict[str, float]:
    """Mean returns on ``seeds`` of the policy, of zero input and of the PI hold."""
    env = gym.make("airtens/AngleHold-v0", max_seconds=max_seconds).unwrapped
    return {
        "learned": float(np.mean([episode_return(env, linear(theta), s) for s in seeds])),
        "zero": float(np.mean([episode_return(env, lambda _: 0.0, s) for s in seeds])),
        "pid": float(np.mean([pid_return(env, s) for s in seeds])),
    }


if __name__ == "__main__":
    theta, _ = train(progress=lambda g, best, m: print(f"generation {g}: best {best:.2f}"))
    print("policy", np.round(theta, 3))
    print(evaluate(theta, seeds=range(100, 108)))
