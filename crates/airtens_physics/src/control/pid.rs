//! A PID controller with output limits and anti-windup, and the
//! steering-angle hold built on it. The plugin runs them
//! as components (`bevy_airtens::KiteController`) before the physics; a
//! controller of your own is a system in the same set that writes the
//! kite's steering input.

/// A PID controller with output limits and anti-windup: the integral stops
/// growing while the output is held at a limit in the direction the error
/// pushes it (conditional integration), and is itself kept within
/// `integral_limit`. The derivative acts on the measurement (not the
/// error), so a step of the target does not kick the output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pid {
    /// Proportional gain (output per unit error).
    pub kp: f64,
    /// Integral gain (output per unit error and second).
    pub ki: f64,
    /// Derivative gain (output per unit measurement rate).
    pub kd: f64,
    /// Smallest and largest output.
    pub output_limits: (f64, f64),
    /// Largest magnitude of the integral term's contribution to the output.
    pub integral_limit: f64,
    integral: f64,
    last_measurement: Option<f64>,
}

impl Pid {
    /// A PID with these gains, output in `[-1, 1]` and the integral term
    /// within the same range.
    pub fn new(kp: f64, ki: f64, kd: f64) -> Self {
        Pid {
            kp,
            ki,
            kd,
            output_limits: (-1.0, 1.0),
            integral_limit: 1.0,
            integral: 0.0,
            last_measurement: None,
        }
    }

    /// The integral term's contribution to the output now.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Forgets the integral and the last measurement.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.last_measurement = None;
    }

    /// The output for `target` and `measurement` after `dt` seconds. A
    /// non-finite measurement or target gives the last output's integral
    /// part only (nothing non-finite gets into the state).
    pub fn update(&mut self, target: f64, measurement: f64, dt: f64) -> f64 {
        let (lo, hi) = self.output_limits;
        if !(target.is_finite() && measurement.is_finite() && dt.is_finite() && dt > 0.0) {
            return self.integral.clamp(lo, hi);
        }
        let error = target - measurement;
        let rate = self
            .last_measurement
            .map_or(0.0, |last| (measurement - last) / dt);
        self.last_measurement = Some(measurement);
        let unintegrated = self.kp * error - self.kd * rate;
        let tried = self.integral + self.ki * error * dt;
        let tried = tried.clamp(-self.integral_limit, self.integral_limit);
        let raw = unintegrated + tried;
        // Integrate only if that does not push further into a limit.
        let push = tried - self.integral;
        let winding_up = (raw > hi && push > 0.0) || (raw < lo && push < 0.0);
        if !winding_up {
            self.integral = tried;
        }
        (unintegrated + self.integral).clamp(lo, hi)
    }
}

/// Holds a kite's steering angle (degrees, the telemetry's: the tether
/// against the mean wind, positive to the right seen from the anchor) at a
/// target with a [`Pid`] whose output is the steering input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleHold {
    /// The angle to hold, degrees.
    pub target: f64,
    /// The controller (error in degrees, output the steering input).
    pub pid: Pid,
}

impl AngleHold {
    /// Holds `target` degrees with a PI tuned by Skogestad's SIMC rule for a
    /// kite whose full input moves its steady angle by `authority` degrees
    /// (negative if positive input lowers it),
    /// after a dead time of `delay` seconds (the actuator's ramp and the
    /// kite's first response) and then with a time constant of `lag`
    /// seconds, both read off an open-loop step: with the closed loop's time
    /// constant set to the delay, `kp = lag / (authority 2 delay)` and the
    /// integral time `min(lag, 8 delay)`.
    pub fn tuned(target: f64, authority: f64, delay: f64, lag: f64) -> Self {
        let (delay, lag) = (delay.max(1e-3), lag.max(1e-3));
        // A kite whose positive input lowers the angle gets negative gains.
        let kp = authority.signum() * lag / (authority.abs().max(1e-3) * 2.0 * delay);
        let ti = lag.min(8.0 * delay);
        AngleHold {
            target,
            pid: Pid::new(kp, kp / ti, 0.0),
        }
    }

    /// The steering input for the angle measured now, `dt` seconds after the
    /// last.
    pub fn input(&mut self, angle: f64, dt: f64) -> f64 {
        self.pid.update(self.target, angle, dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A first-order plant `tau y' = g u - y`, stepped exactly over `dt`.
    fn plant(y: f64, u: f64, gain: f64, tau: f64, dt: f64) -> f64 {
        let a = (-dt / tau).exp();
        gain * u + (y - gain * u) * a
    }

    #[test]
    fn proportional_alone_leaves_the_textbook_steady_error() {
        // y = g kp e at rest, e = r - y: y = r g kp / (1 + g kp).
        let (gain, tau, dt) = (2.0, 1.0, 0.01);
        let mut pid = Pid::new(0.4, 0.0, 0.0);
        pid.output_limits = (-100.0, 100.0);
        let mut y = 0.0;
        for _ in 0..2000 {
            let u = pid.update(1.0, y, dt);
            y = plant(y, u, gain, tau, dt);
        }
        let expected = gain * 0.4 / (1.0 + gain * 0.4);
        assert!((y - expected).abs() < 1e-6, "{y} against {expected}");
    }

    #[test]
    fn the_integral_removes_the_error_and_the_output_stays_in_its_limits() {
        let (gain, tau, dt) = (10.0, 5.0, 0.01);
        let mut pid = Pid::new(0.5, 0.2, 0.0);
        let mut y = 0.0;
        for _ in 0..20_000 {
            let u = pid.update(5.0, y, dt);
            assert!((-1.0..=1.0).contains(&u));
            y = plant(y, u, gain, tau, dt);
        }
        assert!((y - 5.0).abs() < 1e-3, "{y}");
        // At rest the integral holds the whole input: u = y / g.
        assert!((pid.integral() - 0.5).abs() < 1e-3, "{}", pid.integral());
    }

    #[test]
    fn a_saturated_output_does_not_wind_the_integral_up() {
        // 30 s asking for a target the plant cannot reach (full input gives
        // 10) with the output at its limit, then a reachable one: held, the
        // integral comes back within 0.5 of it in a few time constants; a
        // plain integral, wound up meanwhile, takes far longer.
        let (gain, tau, dt) = (10.0, 1.0, 0.01);
        let settle = |conditional: bool| {
            let mut pid = Pid::new(0.2, 0.5, 0.0);
            let mut y = 0.0;
            for _ in 0..3000 {
                let u = if conditional {
                    pid.update(50.0, y, dt)
                } else {
                    pid.integral += pid.ki * (50.0 - y) * dt;
                    1.0
                };
                y = plant(y, u, gain, tau, dt);
            }
            pid.integral_limit = f64::MAX;
            (0..100_000).find(|_| {
                let u = pid.update(5.0, y, dt);
                y = plant(y, u, gain, tau, dt);
                (y - 5.0).abs() < 0.5
            })
        };
        let held = settle(true).expect("settles");
        let wound = settle(false).unwrap_or(usize::MAX);
        assert!(held < 500, "held: {held} steps");
        assert!(wound > 10 * held, "wound up: {wound} steps against {held}");
    }

    #[test]
    fn the_derivative_acts_on_the_measurement_and_bad_numbers_change_nothing() {
        let mut pid = Pid::new(0.0, 0.0, 1.0);
        pid.output_limits = (-100.0, 100.0);
        assert_eq!(pid.update(0.0, 1.0, 0.1), 0.0);
        // The target steps: no kick.
        assert_eq!(pid.update(10.0, 1.0, 0.1), 0.0);
        // The measurement rises at 5/s: -kd * 5.
        assert!((pid.update(10.0, 1.5, 0.1) + 5.0).abs() < 1e-12);
        let before = pid;
        let _ = pid.update(f64::NAN, 1.0, 0.1);
        let _ = pid.update(1.0, f64::INFINITY, 0.1);
        let _ = pid.update(1.0, 1.0, 0.0);
        assert_eq!(pid, before);
    }
}
