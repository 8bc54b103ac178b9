//! A world of kites: the engine's `Simulation`, its kites by index, the
//! step chosen from the engine's stable step, and the state and telemetry
//! out as numpy arrays.

use crate::design::Design;
use crate::errors::{FrozenError, value_error};
use crate::wind::WindArgs;
use airtens_physics::Vector3;
use airtens_physics::design::KitePose;
use airtens_physics::sim::{
    ErrorKind, Integrator, KiteId, KiteSample, ScopedThreads, Settings, Simulation, StepConditions,
    StepRule, margins,
};
use airtens_physics::structure::winch::{Winch, WinchMachine};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyIndexError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The scalar fields of a kite's sample, by name: what `World.sample`
/// holds beside its vectors and what `World.observe` stacks.
pub const SAMPLE_FIELDS: [&str; 21] = [
    "time",
    "elevation",
    "steering_angle",
    "tether_tension",
    "oscillation",
    "steering_input",
    "depower_input",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "airspeed",
    "smallest_margin",
    "frozen",
    "crashed",
    "tether_length",
    "reel_speed",
    "winch_power",
    "winch_energy",
];

/// One scalar of a sample (see [`SAMPLE_FIELDS`]); `tether` is the kite's
/// tether (for its length and winch). The airspeed is the apparent wind's
/// length at the centre of mass (turbulence and shear included).
fn field(s: &KiteSample, name: &str, tether: Option<&airtens_physics::sim::Tether>) -> Option<f64> {
    let winch = tether.and_then(|t| t.winch);
    Some(match name {
        "tether_length" => tether.map_or(f64::NAN, |t| t.spring.rest_length),
        "reel_speed" => winch.map_or(0.0, |w| w.reel_speed()),
        "winch_power" => winch.map_or(0.0, |w| w.power),
        "winch_energy" => winch.map_or(0.0, |w| w.energy),
        "time" => s.time,
        "elevation" => s.elevation,
        "steering_angle" => s.steering_angle,
        "tether_tension" => s.tether_tension,
        "oscillation" => s.oscillation,
        "steering_input" => s.steering_input,
        "depower_input" => s.depower_input,
        "x" => s.centre_of_mass.x,
        "y" => s.centre_of_mass.y,
        "z" => s.centre_of_mass.z,
        "vx" => s.velocity.x,
        "vy" => s.velocity.y,
        "vz" => s.velocity.z,
        "airspeed" => s.airspeed(),
        "smallest_margin" => margins::smallest(&s.margins).map_or(f64::INFINITY, |m| m.margin()),
        "frozen" => f64::from(u8::from(matches!(
            s.state,
            airtens_physics::sim::FlightState::Frozen { .. }
        ))),
        "crashed" => f64::from(u8::from(matches!(
            s.state,
            airtens_physics::sim::FlightState::Crashed { .. }
        ))),
        _ => return None,
    })
}

/// A world of kites in one wind, stepped by the engine. The step is chosen
/// from the engine's stable step for a tick of `tick` seconds (the plugin's
/// rule: one 15.6 ms step per 64 Hz tick for the reference kite) unless
/// `dt` is given. Kites far apart step in parallel on every core.
#[pyclass(module = "airtens")]
pub struct World {
    sim: Simulation,
    kites: Vec<KiteId>,
    tick: f64,
    fixed_dt: Option<f64>,
    chosen: Option<u32>,
    ramp_given: bool,
    pool: ScopedThreads,
}

impl World {
    fn kite(&self, index: usize) -> PyResult<KiteId> {
        self.kites.get(index).copied().ok_or_else(|| {
            PyIndexError::new_err(format!(
                "no kite {index}: the world has {} kites",
                self.kites.len()
            ))
        })
    }

    fn sample_of(&self, index: usize) -> PyResult<&KiteSample> {
        let id = self.kite(index)?;
        self.sim
            .kite(id)
            .and_then(|k| k.sample())
            .ok_or_else(|| PyRuntimeError::new_err(format!("kite {index} has no sample yet")))
    }

    /// The kite's tether element.
    fn tether_of(&self, index: usize) -> PyResult<Option<&airtens_physics::sim::Tether>> {
        let id = self.kite(index)?;
        let tether = self.sim.kite(id).expect("live").parts().tether;
        Ok(self.sim.tether(tether))
    }

    /// The step the next advance takes, s.
    fn step_length(&mut self) -> f64 {
        if let Some(dt) = self.fixed_dt {
            return dt;
        }
        let choice =
            StepRule::default().choose(self.tick, &StepConditions::of(&self.sim), self.chosen);
        self.chosen = Some(choice.substeps);
        choice.dt
    }
}

/// Positions or velocities as an `(n, 3)` array.
fn rows<'py>(py: Python<'py>, points: impl Iterator<Item = Vector3>) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.flat_map(|v| [v.x, v.y, v.z]).collect();
    let n = flat.len() / 3;
    Array2::from_shape_vec((n, 3), flat)
        .expect("three per point")
        .into_pyarray(py)
}

#[pymethods]
impl World {
    /// A world with no kites. `wind` (m/s) blows along +x; `gusts` is
    /// `(speed sigma m/s, direction sigma deg, time scale s)`;
    /// `turbulence` an IEC class (`"A"`) or an intensity (`0.1`) of frozen
    /// IEC turbulence, on `turbulence_grid` `(along, across, up, cell m)`;
    /// `shear` `("power", exponent, reference height m)` or `("log",
    /// roughness m, reference height m)`; `seed` seeds the gusts and the
    /// turbulence. `ramp_up` (s) raises the wind from zero (default: the
    /// first kite's design's). The engine's settings: `integrator`
    /// (`"implicit"`, the implicit rods, or `"explicit"`, symplectic Euler at
    /// a much shorter step), `gravity` (m/s^2, down), `air_density`
    /// (kg/m^3), `ground` (the plane y = 0) and `islands` (kites far apart
    /// step in parallel).
    #[new]
    #[pyo3(signature = (wind = 6.0, *, gusts = None, turbulence = None, turbulence_grid = None,
        shear = None, seed = 0, dt = None, tick = 1.0 / 64.0, ramp_up = None,
        integrator = "implicit", gravity = 9.81, air_density = 1.225, ground = true,
        islands = true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        wind: f64,
        gusts: Option<(f64, f64, f64)>,
        turbulence: Option<&Bound<'_, PyAny>>,
        turbulence_grid: Option<(usize, usize, usize, f64)>,
        shear: Option<(String, f64, f64)>,
        seed: u64,
        dt: Option<f64>,
        tick: f64,
        ramp_up: Option<f64>,
        integrator: &str,
        gravity: f64,
        air_density: f64,
        ground: bool,
        islands: bool,
    ) -> PyResult<World> {
        let integrator = match integrator {
            "implicit" => Integrator::ImplicitRods,
            "explicit" => Integrator::SymplecticEuler,
            other => {
                return Err(value_error(format!(
                    "integrator: \"implicit\" or \"explicit\", not {other:?}"
                )));
            }
        };
        for (name, x) in [("gravity", gravity), ("air_density", air_density)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(value_error(format!(
                    "{name} must be finite and not negative, not {x}"
                )));
            }
        }
        if let Some(dt) = dt
            && !(dt.is_finite() && dt > 0.0)
        {
            return Err(value_error(format!(
                "dt must be positive and finite, not {dt}"
            )));
        }
        if !(tick.is_finite() && tick > 0.0) {
            return Err(value_error(format!(
                "tick must be positive and finite, not {tick}"
            )));
        }
        let args = WindArgs {
            speed: wind,
            gusts,
            turbulence,
            turbulence_grid,
            shear,
            seed,
        };
        let mut sim = Simulation::new(Settings {
            dt: dt.unwrap_or(tick),
            integrator,
            gravity: Vector3::new(0.0, -gravity, 0.0),
            air_density,
            ground,
            islands,
            ..Settings::default()
        });
        sim.set_wind(args.state(ramp_up.unwrap_or(0.0))?);
        Ok(World {
            sim,
            kites: Vec::new(),
            tick,
            fixed_dt: dt,
            chosen: None,
            ramp_given: ramp_up.is_some(),
            pool: ScopedThreads::per_core(),
        })
    }

    /// Adds a kite of `design`, its tether anchored at `anchor` (m), launched
    /// at its design's attitude downwind; returns its index.
    #[pyo3(signature = (design, anchor = (0.0, 0.0, 0.0)))]
    fn add_kite(&mut self, design: &Design, anchor: (f64, f64, f64)) -> PyResult<usize> {
        let anchor = Vector3::new(anchor.0, anchor.1, anchor.2);
        if !anchor.iter().all(|x| x.is_finite()) {
            return Err(value_error(format!(
                "anchor must be finite, not {anchor:?}"
            )));
        }
        let pose = KitePose::launch(&design.inner, anchor, Vector3::x());
        let built = design.inner.build(&pose, anchor).map_err(value_error)?;
        if self.kites.is_empty() && !self.ramp_given && self.sim.time() == 0.0 {
            self.sim.wind_mut().ramp_up = built.wind_ramp;
        }
        self.kites.push(self.sim.add_kite(&built));
        Ok(self.kites.len() - 1)
    }

    /// Advances `n` steps of [`World::dt`] with the GIL released. Raises
    /// `FrozenError` (after the steps) if a structure's state went
    /// non-finite: the engine held it still where it last was finite.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let dt = self.step_length();
        self.sim.settings_mut().dt = dt;
        let World { sim, pool, .. } = self;
        let errors: Vec<(ErrorKind, String)> = py.detach(|| {
            sim.advance_in(n, pool)
                .errors
                .iter()
                .map(|e| (e.kind, e.message.clone()))
                .collect()
        });
        let frozen: Vec<&String> = errors
            .iter()
            .filter(|(k, _)| matches!(k, ErrorKind::BecameNonFinite | ErrorKind::GivenNonFinite))
            .map(|(_, m)| m)
            .collect();
        if let Some(first) = frozen.first() {
            return Err(FrozenError::new_err((*first).clone()));
        }
        if let Some((_, m)) = errors.first() {
            return Err(PyRuntimeError::new_err(m.clone()));
        }
        Ok(())
    }

    /// The step the next `step` takes, s (given, or chosen from the
    /// engine's stable step).
    #[getter]
    fn dt(&mut self) -> f64 {
        self.step_length()
    }

    /// The engine's stable step for the kites now, s.
    #[getter]
    fn stable_step(&self) -> f64 {
        self.sim.stable_dt()
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// How many kites the world has.
    fn __len__(&self) -> usize {
        self.kites.len()
    }

    /// Every particle's position (`kite=None`) or one kite's, `(n, 3)`, m.
    #[pyo3(signature = (kite = None))]
    fn positions<'py>(
        &self,
        py: Python<'py>,
        kite: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.points(py, kite, |p| p.position)
    }

    /// Every particle's velocity (`kite=None`) or one kite's, `(n, 3)`, m/s.
    #[pyo3(signature = (kite = None))]
    fn velocities<'py>(
        &self,
        py: Python<'py>,
        kite: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.points(py, kite, |p| p.velocity)
    }

    /// The kite's last sample: its scalars by name (`SAMPLE_FIELDS`), its
    /// vectors (`centre_of_mass`, `velocity`, `tether`, `normal`) as arrays,
    /// `cable_tensions` by cable name (N) and `state` (`"Flying"`,
    /// `"Crashed"`, ...).
    fn sample<'py>(&self, py: Python<'py>, kite: usize) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sample_of(kite)?;
        let tether = self.tether_of(kite)?;
        let d = PyDict::new(py);
        for name in SAMPLE_FIELDS {
            d.set_item(name, field(s, name, tether))?;
        }
        for (name, v) in [
            ("centre_of_mass", s.centre_of_mass),
            ("velocity", s.velocity),
            ("apparent_wind", s.apparent_wind),
            ("tether", s.tether),
            ("normal", s.normal),
        ] {
            d.set_item(name, PyArray1::from_slice(py, v.as_slice()))?;
        }
        let parts = self.sim.kite(self.kite(kite)?).expect("live").parts();
        let tensions = PyDict::new(py);
        for (name, t) in parts.cable_names.iter().zip(&s.cable_tensions) {
            tensions.set_item(name, t)?;
        }
        d.set_item("cable_tensions", tensions)?;
        let state = format!("{:?}", s.state);
        let state = state
            .split([' ', '{'])
            .next()
            .unwrap_or_default()
            .to_owned();
        d.set_item("state", state)?;
        Ok(d)
    }

    /// The named scalars of every kite's sample, `(kites, fields)`: a
    /// batch's observations in one call.
    fn observe<'py>(
        &self,
        py: Python<'py>,
        fields: Vec<String>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut flat = Vec::with_capacity(self.kites.len() * fields.len());
        for k in 0..self.kites.len() {
            let s = self.sample_of(k)?;
            let tether = self.tether_of(k)?;
            for f in &fields {
                flat.push(field(s, f, tether).ok_or_else(|| {
                    value_error(format!(
                        "no sample field {f:?}; the fields are {SAMPLE_FIELDS:?}"
                    ))
                })?);
            }
        }
        Ok(
            Array2::from_shape_vec((self.kites.len(), fields.len()), flat)
                .expect("one row per kite")
                .into_pyarray(py),
        )
    }

    /// Sets a kite's steering input, in `[-1, 1]` (clamped; positive turns
    /// it to the right seen from the anchor).
    fn set_steering(&mut self, kite: usize, input: f64) -> PyResult<()> {
        let id = self.kite(kite)?;
        if !input.is_finite() {
            return Err(value_error(format!(
                "steering input must be finite, not {input}"
            )));
        }
        self.sim.kite_mut(id).expect("live").input = input.clamp(-1.0, 1.0);
        Ok(())
    }

    /// Sets a kite's depower input, in `[0, 1]` (clamped): 0 flies its
    /// design's trim, 1 lets its depower cables out by their stroke. A
    /// design without a depower actuator is refused.
    fn set_depower(&mut self, kite: usize, depower: f64) -> PyResult<()> {
        let id = self.kite(kite)?;
        if !depower.is_finite() {
            return Err(value_error(format!(
                "depower input must be finite, not {depower}"
            )));
        }
        let k = self.sim.kite_mut(id).expect("live");
        if k.parts().depower.is_empty() {
            return Err(value_error(format!(
                "kite {kite} ('{}') has no depower actuator",
                k.parts().name
            )));
        }
        k.depower = depower.clamp(0.0, 1.0);
        Ok(())
    }

    /// Sets every kite's steering input from an array of one per kite.
    fn set_steering_all(&mut self, inputs: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let inputs = inputs.as_slice()?;
        if inputs.len() != self.kites.len() {
            return Err(value_error(format!(
                "{} steering inputs for {} kites",
                inputs.len(),
                self.kites.len()
            )));
        }
        for (k, &u) in inputs.iter().enumerate() {
            self.set_steering(k, u)?;
        }
        Ok(())
    }

    /// Sets the rate at which a kite's tether reels out (negative: in),
    /// m/s, within its design's reel limits.
    fn set_reel_rate(&mut self, kite: usize, rate: f64) -> PyResult<()> {
        let id = self.kite(kite)?;
        if !rate.is_finite() {
            return Err(value_error(format!("reel rate must be finite, not {rate}")));
        }
        let tether = self.sim.kite(id).expect("live").parts().tether;
        if let Some(t) = self.sim.tether_mut(tether) {
            t.reel_rate = rate;
        }
        Ok(())
    }

    /// Puts the kite's tether on a torque-controlled winch (see
    /// `airtens_physics::structure::winch`): a drum of `radius` m and
    /// `inertia` kg m^2 with Coulomb (N m) and viscous (N m s/rad) friction,
    /// the motor's `max_torque` (N m) and `max_speed` (rad/s), the line
    /// between `min_length` and `max_length` m. Its torque starts at what
    /// holds the line's tension now. A bad field raises `ValueError`
    /// naming it.
    #[pyo3(signature = (kite, *, radius = 0.1, inertia = 0.05, coulomb_friction = 0.5,
        viscous_friction = 0.05, max_torque = 100.0, max_speed = 60.0, min_length = 10.0,
        max_length = 200.0))]
    #[allow(clippy::too_many_arguments)]
    fn set_winch(
        &mut self,
        kite: usize,
        radius: f64,
        inertia: f64,
        coulomb_friction: f64,
        viscous_friction: f64,
        max_torque: f64,
        max_speed: f64,
        min_length: f64,
        max_length: f64,
    ) -> PyResult<()> {
        let machine = WinchMachine {
            radius,
            inertia,
            coulomb_friction,
            viscous_friction,
            max_torque,
            max_speed,
        };
        if let Some(why) = machine.problem() {
            return Err(value_error(why));
        }
        if !(min_length.is_finite()
            && max_length.is_finite()
            && 0.0 < min_length
            && min_length < max_length)
        {
            return Err(value_error(format!(
                "winch lengths: 0 < min_length < max_length, not {min_length} and {max_length}"
            )));
        }
        let id = self.kite(kite)?;
        let tether = self.sim.kite(id).expect("live").parts().tether;
        if let Some(t) = self.sim.tether_mut(tether) {
            t.reel.min_length = min_length;
            t.reel.max_length = max_length;
            t.winch = Some(Winch {
                torque: (t.tension * radius).min(max_torque),
                ..Winch::new(machine)
            });
        }
        Ok(())
    }

    /// Sets the kite's winch's motor torque, N m (positive holds the line
    /// back; clamped to the machine's). Raises if it has no winch.
    fn set_winch_torque(&mut self, kite: usize, torque: f64) -> PyResult<()> {
        if !torque.is_finite() {
            return Err(value_error(format!(
                "winch torque must be finite, not {torque}"
            )));
        }
        let id = self.kite(kite)?;
        let tether = self.sim.kite(id).expect("live").parts().tether;
        match self.sim.tether_mut(tether).and_then(|t| t.winch.as_mut()) {
            Some(w) => {
                w.torque = torque;
                Ok(())
            }
            None => Err(PyRuntimeError::new_err(format!(
                "kite {kite} has no winch: set_winch first"
            ))),
        }
    }

    /// A kite's tether length now, m.
    fn tether_length(&self, kite: usize) -> PyResult<f64> {
        let id = self.kite(kite)?;
        let tether = self.sim.kite(id).expect("live").parts().tether;
        Ok(self
            .sim
            .tether(tether)
            .map_or(f64::NAN, |t| t.spring.rest_length))
    }

    /// A hash of every particle's state bits: two worlds have the same one
    /// when their states are equal bit for bit.
    fn state_hash(&self) -> u64 {
        self.sim.state_hash()
    }
}

impl World {
    fn points<'py>(
        &self,
        py: Python<'py>,
        kite: Option<usize>,
        of: impl Fn(&airtens_physics::sim::Particle) -> Vector3,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        match kite {
            None => Ok(rows(py, self.sim.particles().map(|(_, p)| of(p)))),
            Some(k) => {
                let parts = self.sim.kite(self.kite(k)?).expect("live").parts();
                Ok(rows(
                    py,
                    parts
                        .particles
                        .iter()
                        .filter_map(|&id| self.sim.particle(id))
                        .map(of),
                ))
            }
        }
    }
}

/// The core's steering-angle hold (`airtens_physics::control::pid`): a PI
/// on the steering angle, tuned by Skogestad's SIMC rule from an open-loop
/// step (`authority` degrees of steady angle for full input, `delay` s of
/// dead time, `lag` s of time constant). The baseline the environments'
/// learners are compared with.
#[pyclass(module = "airtens")]
pub struct AngleHold {
    inner: airtens_physics::control::pid::AngleHold,
}

#[pymethods]
impl AngleHold {
    /// Holds `target` degrees (the reference kite: authority 20 deg, dead
    /// time 2 s, lag 2 s).
    #[new]
    #[pyo3(signature = (target = 0.0, authority = 20.0, delay = 2.0, lag = 2.0))]
    fn new(target: f64, authority: f64, delay: f64, lag: f64) -> PyResult<AngleHold> {
        if ![target, authority, delay, lag]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(value_error("AngleHold: every argument must be finite"));
        }
        Ok(AngleHold {
            inner: airtens_physics::control::pid::AngleHold::tuned(target, authority, delay, lag),
        })
    }

    /// The angle held, degrees.
    #[getter]
    fn get_target(&self) -> f64 {
        self.inner.target
    }

    /// Sets the angle held, degrees.
    #[setter]
    fn set_target(&mut self, target: f64) {
        self.inner.target = target;
    }

    /// The steering input for the angle measured now (degrees), `dt`
    /// seconds after the last.
    fn input(&mut self, angle: f64, dt: f64) -> f64 {
        self.inner.input(angle, dt)
    }
}
