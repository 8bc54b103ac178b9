"""Gymnasium environments on the airtens engine, registered on import.

``airtens/AngleHold-v0``
    Hold a target steering angle in gusty wind. One step is one 64 Hz tick
    of the reference kite (the step chosen from the engine's stable step:
    one 15.6 ms step per tick).

    * Observation (float32, 5): the steering angle and its target over
      30 deg, the angle's rate over 30 deg/s, the elevation over 90 deg, and
      the steering input now.
    * Action (float32, 1): the steering input in [-1, 1].
    * Reward: ``-|angle - target| / 30`` per step, ``-1`` per remaining step
      on a crash.
    * Terminated when the kite crashes or freezes; truncated after
      ``max_seconds`` (20 s, 1280 steps).
    * ``reset(seed=...)`` draws the target (uniform in +-15 deg) and the
      gusts' seed from the environment's generator: the same seed gives the
      same episode, bit for bit.

``airtens/FigureEight-v0``
    Follow a lemniscate in the wind window: observation (float32, 6): the
    kite's azimuth and elevation and the target point's (degrees over 90),
    the bearing to the target over 180 deg, the steering input; reward
    ``-distance / 30 deg`` per step to the point that advances along the
    path at a fixed rate; otherwise as AngleHold (60 s).

``airtens/Pumping-v0``
    Fly a pumping cycle: the kite's tether pays out from a torque-controlled
    winch (drum 0.1 m, up to 60 N m, the line between 20 and 100 m).

    * Observation (float32, 6): the elevation over 90 deg, the steering
      angle over 30 deg, the tether length over 100 m, the reel speed over
      10 m/s, the tether tension over 500 N, the steering input.
    * Action (float32, 2): the steering input in [-1, 1], and the winch's
      torque from 0 (-1) to 60 N m (+1), which holds the line back.
    * Reward: the mechanical energy the line delivered at the drum this
      step over 100 J (``F v dt``; negative while the winch reels in).
    * Terminated on a crash; truncated after 60 s.

``AngleHoldVector``
    ``AngleHold`` for ``num_envs`` kites in one world, stepped together in
    one call (a Gymnasium ``VectorEnv``; observations ``(num_envs, 5)``,
    actions ``(num_envs, 1)``; the episodes run in step and ``reset``
    starts them all again). ``gym.make_vec("airtens/AngleHold-v0",
    num_envs=64, vectorization_mode="vector_entry_point")`` makes one.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from airtens._airtens import AngleHold, Design, FrozenError, World

TICK = 1.0 / 64.0
"""Seconds of flight per environment step."""

GUSTS = (0.5, 5.0, 2.0)
"""The gusts: speed sigma 0.5 m/s, direction sigma 5 deg, 2 s correlation."""

SPACING = 40.0
"""Metres between the kites of a batch (far enough to fly apart)."""

FIELDS = ["steering_angle", "elevation", "steering_input"]
"""The sample fields an angle-hold observation is made of."""

PUMPING_FIELDS = ["elevation", "steering_angle", "tether_length", "reel_speed", "tether_tension", "steering_input"]
"""The sample fields a pumping observation is made of."""

WINCH_TORQUE = 60.0
"""The pumping winch's largest motor torque, N m (its drum: 0.1 m)."""

OBSERVATION_BOUND = 10.0
"""Every observation is scaled to about [-1, 1] and clipped to this."""


def _settle(world: World, seconds: float) -> None:
    world.step(int(round(seconds / TICK)))


class _OneKite(gym.Env):
    """What both one-kite environments share: the reference kite in gusts,
    launched and settled at reset, one 64 Hz tick per step, an action of
    one steering input, and the end of an episode."""

    metadata = {"render_modes": []}

    def __init__(self, observations: int, max_seconds: float, wind: float, nodes: int):
        self.max_steps = int(round(max_seconds / TICK))
        self.wind = wind
        self.design = Design.reference().with_nodes(nodes)
        high = np.full(observations, OBSERVATION_BOUND, dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.world: World | None = None
        self.steps = 0

    def _launch(self) -> None:
        """A new world from the generator (after ``reset`` seeded it): the
        wind ramps up and the kite climbs to the middle of the window."""
        wind_seed = int(self.np_random.integers(0, 2**63 - 1))
        self.world = World(wind=self.wind, gusts=GUSTS, seed=wind_seed, tick=TICK)
        self.world.add_kite(self.design)
        _settle(self.world, 5.0)
        self.steps = 0

    def _fly(self, action) -> bool:
        """One tick at the action's input; whether the kite crashed or froze."""
        u = float(np.clip(np.asarray(action, dtype=np.float64).reshape(-1)[0], -1.0, 1.0))
        self.world.set_steering(0, u)
        crashed = False
        try:
            self.world.step(1)
        except FrozenError:
            crashed = True
        self.steps += 1
        return crashed or bool(self.world.observe(["crashed", "frozen"]).any())

    def _end(self, reward: float, crashed: bool) -> tuple[float, bool]:
        """The step's reward (a crash costs one per step left) and whether
        the episode is truncated."""
        if crashed:
            reward -= float(self.max_steps - self.steps)
        return reward, not crashed and self.steps >= self.max_steps

    @staticmethod
    def _clipped(observation: list[float]) -> np.ndarray:
        return np.array(observation, dtype=np.float32).clip(-OBSERVATION_BOUND, OBSERVATION_BOUND)


class AngleHoldEnv(_OneKite):
    """Hold a target steering angle in gusts (see the module's docs)."""

    def __init__(self, max_seconds: float = 20.0, wind: float = 6.0, nodes: int = 10):
        super().__init__(5, max_seconds, wind, nodes)
        self.target = 0.0
        self.last_angle = 0.0

    def _observation(self) -> np.ndarray:
        angle, elevation, u = self.world.observe(FIELDS)[0]
        rate = (angle - self.last_angle) / TICK
        return self._clipped([angle / 30.0, self.target / 30.0, rate / 30.0, elevation / 90.0, u])

    def _angle(self) -> float:
        return float(self.world.observe(["steering_angle"])[0, 0])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.target = float(self.np_random.uniform(-15.0, 15.0))
        self._launch()
        self.last_angle = self._angle()
        return self._observation(), {"target": self.target}

    def step(self, action):
        self.last_angle = self._angle()
        crashed = self._fly(action)
        angle = self._angle()
        reward, truncated = self._end(-abs(angle - self.target) / 30.0, crashed)
        return self._observation(), reward, crashed, truncated, {"angle": angle}


class FigureEightEnv(_OneKite):
    """Follow a lemniscate in the wind window (see the module's docs)."""

    def __init__(
        self,
        max_seconds: float = 60.0,
        wind: float = 6.0,
        centre: tuple[float, float] = (0.0, 50.0),
        width: float = 40.0,
        height: float = 12.0,
        period: float = 30.0,
        nodes: int = 10,
    ):
        super().__init__(6, max_seconds, wind, nodes)
        self.centre, self.width, self.height, self.period = centre, width, height, period
        self.phase = 0.0

    def _target(self) -> tuple[float, float]:
        """The path's point now: a lemniscate of Gerono, azimuth and elevation, deg."""
        s = 2.0 * math.pi * (self.phase + self.steps * TICK / self.period)
        return (
            self.centre[0] + 0.5 * self.width * math.sin(s),
            self.centre[1] + 0.5 * self.height * math.sin(2.0 * s),
        )

    def _window(self) -> tuple[float, float]:
        t = self.world.sample(0)["tether"]
        azimuth = math.degrees(math.atan2(t[2], t[0]))
        elevation = math.degrees(math.atan2(t[1], math.hypot(t[0], t[2])))
        return azimuth, elevation

    def _observation(self) -> np.ndarray:
        (a, e), (ta, te) = self._window(), self._target()
        bearing = math.degrees(math.atan2(ta - a, te - e))
        u = float(self.world.observe(["steering_input"])[0, 0])
        return self._clipped([a / 90.0, e / 90.0, ta / 90.0, te / 90.0, bearing / 180.0, u])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.phase = float(self.np_random.uniform(0.0, 1.0))
        self._launch()
        return self._observation(), {}

    def step(self, action):
        crashed = self._fly(action)
        (a, e), (ta, te) = self._window(), self._target()
        reward, truncated = self._end(-math.hypot(a - ta, e - te) / 30.0, crashed)
        return self._observation(), reward, crashed, truncated, {}


class PumpingEnv(_OneKite):
    """Fly a pumping cycle on a winch: reel out under load, reel in light
    (see the module's docs)."""

    def __init__(self, max_seconds: float = 60.0, wind: float = 6.0, nodes: int = 10):
        super().__init__(6, max_seconds, wind, nodes)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.energy = 0.0

    def _observation(self) -> np.ndarray:
        e, a, length, v, f, u = self.world.observe(PUMPING_FIELDS)[0]
        return self._clipped([e / 90.0, a / 30.0, length / 100.0, v / 10.0, f / 500.0, u])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._launch()
        self.world.set_winch(0, max_torque=WINCH_TORQUE, min_length=20.0, max_length=100.0)
        self.energy = 0.0
        return self._observation(), {}

    def step(self, action):
        action = np.asarray(action, dtype=np.float64).reshape(2)
        torque = 0.5 * (float(np.clip(action[1], -1.0, 1.0)) + 1.0) * WINCH_TORQUE
        self.world.set_winch_torque(0, torque)
        crashed = self._fly(action[:1])
        energy = float(self.world.observe(["winch_energy"])[0, 0])
        reward, truncated = self._end((energy - self.energy) / 100.0, crashed)
        self.energy = energy
        return self._observation(), reward, crashed, truncated, {"energy": energy}


class AngleHoldVector(gym.vector.VectorEnv):
    """``AngleHold`` for ``num_envs`` kites in one world, stepped together
    in one call: observations ``(num_envs, 5)``, actions ``(num_envs, 1)``.

    The episodes run in step (``autoreset_mode`` is ``DISABLED``): a kite
    that crashed is terminated and gets zero reward until ``reset``, which
    starts every kite again (all episodes are truncated together after
    ``max_seconds``). The kites fly ``SPACING`` metres apart, on both cores.
    """

    metadata = {"autoreset_mode": gym.vector.AutoresetMode.DISABLED}

    def __init__(self, num_envs: int = 64, max_seconds: float = 20.0, wind: float = 6.0, nodes: int = 10):
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, not {num_envs}")
        self.num_envs = num_envs
        self.max_steps = int(round(max_seconds / TICK))
        self.wind = wind
        self.design = Design.reference().with_nodes(nodes)
        high = np.full(5, OBSERVATION_BOUND, dtype=np.float32)
        self.single_observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.world: World | None = None
        self.targets = np.zeros(num_envs)
        self.last_angles = np.zeros(num_envs)
        self.done = np.zeros(num_envs, dtype=bool)
        self.steps = 0

    def _observations(self) -> np.ndarray:
        fields = self.world.observe(["steering_angle", "elevation", "steering_input"])
        angle, elevation, u = fields[:, 0], fields[:, 1], fields[:, 2]
        rate = (angle - self.last_angles) / TICK
        obs = np.stack([angle / 30.0, self.targets / 30.0, rate / 30.0, elevation / 90.0, u], axis=1)
        return obs.astype(np.float32).clip(-OBSERVATION_BOUND, OBSERVATION_BOUND)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._np_random, _ = gym.utils.seeding.np_random(seed)
        rng = self.np_random
        self.targets = rng.uniform(-15.0, 15.0, size=self.num_envs)
        wind_seed = int(rng.integers(0, 2**63 - 1))
        self.world = World(wind=self.wind, gusts=GUSTS, seed=wind_seed, tick=TICK)
        for k in range(self.num_envs):
            self.world.add_kite(self.design, anchor=(0.0, 0.0, SPACING * k))
        _settle(self.world, 5.0)
        self.steps = 0
        self.done[:] = False
        self.last_angles = self.world.observe(["steering_angle"])[:, 0]
        return self._observations(), {"target": self.targets.copy()}

    def step(self, actions):
        u = np.clip(np.asarray(actions, dtype=np.float64).reshape(self.num_envs), -1.0, 1.0)
        u[self.done] = 0.0
        self.last_angles = self.world.observe(["steering_angle"])[:, 0]
        self.world.set_steering_all(u)
        try:
            self.world.step(1)
        except FrozenError:
            pass  # (its kite reads as frozen below)
        self.steps += 1
        fields = self.world.observe(["steering_angle", "crashed", "frozen"])
        crashed = (fields[:, 1] > 0.0) | (fields[:, 2] > 0.0)
        newly = crashed & ~self.done
        reward = -np.abs(fields[:, 0] - self.targets) / 30.0
        reward[newly] -= float(self.max_steps - self.steps)
        reward[self.done] = 0.0
        self.done |= crashed
        truncated = np.full(self.num_envs, self.steps >= self.max_steps) & ~self.done
        return self._observations(), reward, self.done.copy(), truncated, {}


def pid_policy(env: AngleHoldEnv) -> AngleHold:
    """The core's PI angle hold for an ``AngleHoldEnv``'s target."""
    return AngleHold(target=env.target)


gym.register(id="airtens/AngleHold-v0", entry_point=AngleHoldEnv, vector_entry_point=AngleHoldVector)
gym.register(id="airtens/FigureEight-v0", entry_point=FigureEightEnv)
gym.register(id="airtens/Pumping-v0", entry_point=PumpingEnv)
