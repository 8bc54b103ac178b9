"""The Gymnasium environments: registered, checked, deterministic."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import airtens
from airtens.envs import AngleHoldVector


@pytest.mark.parametrize("name", ["airtens/AngleHold-v0", "airtens/FigureEight-v0", "airtens/Pumping-v0"])
def test_each_environment_is_registered_and_passes_the_checker(name):
    env = gym.make(name)
    check_env(env.unwrapped, skip_render_check=True)


def rollout(env, seed, steps=200):
    obs, info = env.reset(seed=seed)
    out = [obs]
    rewards = []
    for k in range(steps):
        action = np.full(env.action_space.shape, np.sin(k / 20.0), dtype=np.float32)
        obs, r, term, trunc, _ = env.step(action)
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards)


@pytest.mark.parametrize("name", ["airtens/AngleHold-v0", "airtens/FigureEight-v0", "airtens/Pumping-v0"])
def test_reset_with_a_seed_gives_the_same_episode_bit_for_bit(name):
    env = gym.make(name).unwrapped
    a, ra = rollout(env, 7)
    b, rb = rollout(env, 7)
    c, _ = rollout(env, 8)
    assert np.array_equal(a, b) and np.array_equal(ra, rb)
    assert not np.array_equal(a, c)


def test_an_angle_hold_episode_is_truncated_at_its_length():
    env = gym.make("airtens/AngleHold-v0", max_seconds=1.0).unwrapped
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        _, reward, term, trunc, _ = env.step(np.zeros(1, dtype=np.float32))
        assert reward <= 0.0
        steps += 1
        done = term or trunc
    assert (steps, trunc, term) == (64, True, False)


def test_make_vec_gives_the_batch_over_one_world():
    v = gym.make_vec("airtens/AngleHold-v0", num_envs=3, vectorization_mode="vector_entry_point")
    assert isinstance(v, AngleHoldVector) and v.num_envs == 3
    obs, _ = v.reset(seed=0)
    assert obs.shape == (3, 5)


def test_the_vector_environment_steps_every_kite_in_one_call():
    v = AngleHoldVector(num_envs=4, max_seconds=0.5)
    obs, info = v.reset(seed=2)
    assert obs.shape == (4, 5) and info["target"].shape == (4,)
    assert v.observation_space.shape == (4, 5) and v.action_space.shape == (4, 1)
    first = obs.copy()
    for _ in range(32):
        obs, r, term, trunc, _ = v.step(np.ones((4, 1)))
    assert r.shape == (4,) and trunc.all() and not term.any()
    # The targets differ from kite to kite; the same seed gives the same batch.
    assert len(set(info["target"])) == 4
    again, _ = v.reset(seed=2)
    assert np.array_equal(first, again)


def test_the_pumping_environment_pays_out_under_load_and_costs_energy_to_reel_in():
    env = gym.make("airtens/Pumping-v0", max_seconds=4.0).unwrapped
    check_env(env, skip_render_check=True)
    env.reset(seed=1)
    out = sum(env.step(np.array([0.0, -0.6], dtype=np.float32))[1] for _ in range(128))
    out_length = env.world.sample(0)["tether_length"]
    assert out > 0.0, "reeling out under load delivers energy"
    back = sum(env.step(np.array([0.0, 1.0], dtype=np.float32))[1] for _ in range(64))
    assert back < 0.0, "reeling in against the kite costs energy"
    assert env.world.sample(0)["tether_length"] < out_length
