"""The engine from Python: designs, worlds, numpy state, errors, batches."""

import threading

import numpy as np
import pytest

import airtens


def reference_text() -> str:
    from pathlib import Path

    return (Path(__file__).parents[2] / "assets" / "kites" / "reference.kite.ron").read_text()


def flown(seconds: float = 5.0, **world) -> tuple[airtens.World, int]:
    w = airtens.World(**world)
    k = w.add_kite(airtens.Design.reference())
    w.step(int(seconds * 64))
    return w, k


def test_a_design_loads_from_a_path_or_a_string_and_a_bad_one_names_the_field_and_line():
    from pathlib import Path

    path = Path(__file__).parents[2] / "assets" / "kites" / "reference.kite.ron"
    d = airtens.Design.load(path)
    assert d.name == "reference" and d.size == pytest.approx(5.8)
    assert airtens.Design.from_str(reference_text()).name == "reference"
    bad = reference_text().replace("size:", "sise:", 1)
    with pytest.raises(ValueError) as e:
        airtens.Design.from_str(bad, "mine.kite.ron")
    line = next(i for i, l in enumerate(bad.splitlines(), 1) if "sise:" in l)
    assert "sise" in str(e.value) and f"mine.kite.ron:{line}:" in str(e.value)
    with pytest.raises(ValueError, match="cannot read"):
        airtens.Design.load("no/such.kite.ron")
    with pytest.raises(ValueError, match="at least 3"):
        d.with_nodes(2)


def test_the_reference_kite_flies_at_the_chosen_step_and_its_state_is_numpy():
    w, k = flown(10.0)
    assert w.dt == pytest.approx(1 / 64), "one step per 64 Hz tick"
    assert 0.02 < w.stable_step < 1.0
    assert w.time == pytest.approx(10.0)
    x, v = w.positions(k), w.velocities(k)
    assert x.shape == v.shape == (21, 3) and x.dtype == np.float64
    assert np.isfinite(x).all() and (x[:, 1] > 5.0).all(), "aloft"
    s = w.sample(k)
    assert s["state"] == "Flying"
    assert 45.0 < s["elevation"] < 65.0, s["elevation"]
    assert s["tether_tension"] > 50.0
    assert s["centre_of_mass"].shape == (3,)
    assert set(s["cable_tensions"]) >= {"nose-left", "spine-bowstring"}
    assert set(airtens.SAMPLE_FIELDS) <= set(s)


def test_full_right_input_turns_it_right():
    w = airtens.World()
    k = w.add_kite(airtens.Design.reference())
    w.step(5 * 64)
    w.set_steering(k, 1.0)
    w.step(40 * 64)
    angle = w.sample(k)["steering_angle"]
    assert 10.0 < angle < 30.0, angle


def test_the_same_seed_gives_the_same_flight_bit_for_bit_and_another_seed_another():
    def hash_of(seed):
        w, _ = flown(4.0, gusts=(0.5, 5.0, 2.0), seed=seed)
        return w.state_hash()

    assert hash_of(3) == hash_of(3)
    assert hash_of(3) != hash_of(4)


def test_turbulence_and_shear_change_the_flight():
    grid = (256, 16, 16, 4.0)
    calm, _ = flown(4.0)
    rough, _ = flown(4.0, turbulence="A", turbulence_grid=grid, shear=("power", 0.2, 25.0), seed=1)
    assert calm.state_hash() != rough.state_hash()
    with pytest.raises(ValueError, match="class"):
        airtens.World(turbulence="Z")
    with pytest.raises(ValueError, match="power"):
        airtens.World(shear=("cubic", 1.0, 10.0))


def test_a_structure_that_goes_non_finite_raises_and_is_held_finite():
    w = airtens.World(dt=1.0)
    k = w.add_kite(airtens.Design.reference())
    with pytest.raises(airtens.FrozenError, match="non-finite"):
        for _ in range(60):
            w.step(1)
    assert np.isfinite(w.positions()).all()
    assert w.sample(k)["state"] == "Frozen"


def test_bad_inputs_are_refused_by_name():
    w = airtens.World()
    k = w.add_kite(airtens.Design.reference())
    for bad in [float("nan"), float("inf")]:
        with pytest.raises(ValueError, match="steering"):
            w.set_steering(k, bad)
        with pytest.raises(ValueError, match="reel"):
            w.set_reel_rate(k, bad)
    with pytest.raises(IndexError, match="no kite 5"):
        w.set_steering(5, 0.0)
    with pytest.raises(ValueError, match="dt"):
        airtens.World(dt=-1.0)
    with pytest.raises(ValueError, match="speed"):
        airtens.World(wind=float("nan"))
    with pytest.raises(ValueError, match="gusts"):
        airtens.World(gusts=(1.0, 5.0, 0.0))


def test_reeling_out_lengthens_the_tether():
    w, k = flown(2.0)
    before = w.tether_length(k)
    w.set_reel_rate(k, 1.0)
    w.step(64)
    assert w.tether_length(k) > before + 0.5


def test_depower_lets_the_power_kite_pull_less_and_a_kite_without_it_is_refused():
    from pathlib import Path

    power = airtens.Design.load(
        str(Path(__file__).parents[2] / "assets" / "kites" / "power.kite.ron")
    )
    tensions = []
    for depower in (0.0, 1.0):
        w = airtens.World(wind=6.0)
        k = w.add_kite(power)
        w.set_depower(k, depower)
        w.step(30 * 64)
        s = w.sample(k)
        assert s["depower_input"] == depower
        tensions.append(s["tether_tension"])
    assert tensions[1] < 0.6 * tensions[0]
    w, k = flown(0.1)
    with pytest.raises(ValueError, match="no depower actuator"):
        w.set_depower(k, 1.0)


def test_a_batch_steps_in_one_call_and_observes_as_one_array():
    w = airtens.World()
    for i in range(8):
        w.add_kite(airtens.Design.reference(), anchor=(0.0, 0.0, 40.0 * i))
    assert len(w) == 8
    w.step(3 * 64)
    inputs = np.linspace(-1.0, 1.0, 8)
    w.set_steering_all(inputs)
    w.step(64)
    obs = w.observe(["steering_input", "elevation", "tether_tension"])
    assert obs.shape == (8, 3)
    np.testing.assert_allclose(obs[:, 0], inputs)
    with pytest.raises(ValueError, match="3 steering inputs for 8 kites"):
        w.set_steering_all(np.zeros(3))
    with pytest.raises(ValueError, match="no sample field"):
        w.observe(["altitude"])


def test_step_releases_the_gil():
    w, _ = flown(1.0)
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    before = count[0]
    w.step(64 * 60)  # a minute of flight: about 40 ms of wall time
    during = count[0] - before
    stop.set()
    t.join()
    # Holding the GIL, the other thread could not count while the step ran.
    assert during > 1000, during


def test_the_pi_angle_hold_steers_toward_its_target():
    hold = airtens.AngleHold(target=10.0)
    assert hold.target == 10.0
    assert hold.input(0.0, 1 / 64) > 0.0
    assert hold.input(20.0, 1 / 64) < hold.input(0.0, 1 / 64)
    with pytest.raises(ValueError):
        airtens.AngleHold(target=float("nan"))


def test_the_engine_settings_reach_the_engine():
    explicit = airtens.World(integrator="explicit")
    explicit.add_kite(airtens.Design.reference())
    explicit.step(1)
    assert explicit.dt < 1e-3 < 1 / 64, explicit.dt
    # In thinner air the sails pull less on the line.
    tension = {}
    for rho in (0.6, 1.225):
        w, k = flown(5.0, air_density=rho)
        tension[rho] = w.sample(k)["tether_tension"]
    assert tension[0.6] < 0.7 * tension[1.225], tension
    # Gravity pulls it lower on its line at the same wind.
    light, k = flown(5.0, gravity=1.0)
    heavy, _ = flown(5.0, gravity=20.0)
    assert light.sample(k)["elevation"] > heavy.sample(k)["elevation"]
    with pytest.raises(ValueError, match="integrator"):
        airtens.World(integrator="rk4")
    with pytest.raises(ValueError, match="gravity"):
        airtens.World(gravity=float("nan"))


def test_a_winch_pays_the_line_out_under_its_tension_and_measures_the_energy():
    w, k = flown(3.0)
    start = w.sample(k)
    assert start["reel_speed"] == 0.0 and start["winch_energy"] == 0.0
    w.set_winch(k, max_length=60.0)
    w.set_winch_torque(k, 0.5 * start["tether_tension"] * 0.1)
    w.step(2 * 64)
    s = w.sample(k)
    assert s["tether_length"] > start["tether_length"] + 0.5
    assert s["reel_speed"] > 0.0 and s["winch_energy"] > 0.0 and s["winch_power"] > 0.0
    with pytest.raises(ValueError, match="radius"):
        w.set_winch(k, radius=0.0)
    with pytest.raises(ValueError, match="min_length"):
        w.set_winch(k, min_length=50.0, max_length=40.0)
    fresh, j = flown(0.1)
    with pytest.raises(RuntimeError, match="no winch"):
        fresh.set_winch_torque(j, 1.0)
