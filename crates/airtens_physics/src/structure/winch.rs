//! A torque-controlled winch: a drum of radius `r` and inertia `J` (the
//! motor's referred to the drum included) that the tether's tension `F`
//! turns out and the motor's torque holds back, with Coulomb and viscous
//! friction, and torque and speed limits (the model of WinchModels.jl's
//! torque-controlled machine, without its gearbox).
//!
//! The drum's speed `w` (rad/s, positive paying the line out) follows
//! `J dw/dt = F r - tau_m - c_v w - tau_c sign(w)`. At rest it stays at rest
//! while `|F r - tau_m| <= tau_c` (a stall). Each step is implicit in the
//! viscous term, and the Coulomb friction never reverses the drum within a
//! step (it stops it instead). The line's reel speed is `v = w r`; the power
//! the kite delivers at the drum is `F v`, and its integral the energy.

/// A winch's machine: what does not change while it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinchMachine {
    /// Drum radius, m (positive).
    pub radius: f64,
    /// Inertia of the drum and the motor about the drum's axis, kg m^2
    /// (positive).
    pub inertia: f64,
    /// Coulomb friction torque, N m (not negative).
    pub coulomb_friction: f64,
    /// Viscous friction, N m s/rad (not negative).
    pub viscous_friction: f64,
    /// The motor's largest torque, N m (positive).
    pub max_torque: f64,
    /// The drum's largest speed either way, rad/s (positive): the motor
    /// holds it there.
    pub max_speed: f64,
}

impl Default for WinchMachine {
    /// [`WinchMachine::POWER_KITE`].
    fn default() -> Self {
        WinchMachine::POWER_KITE
    }
}

impl WinchMachine {
    /// The lab's and the panel's ground station for the power kite: a 0.1 m
    /// drum of 0.05 kg m^2, 0.5 N m of Coulomb and 0.05 N m s of viscous
    /// friction, 2000 N m and 50 rad/s (5 m/s of line) at most. The top
    /// speed is above the best reel-out (a third of the wind, 4.7 m/s in
    /// 14 m/s) and keeps a gust from paying the line out faster: at 10 m/s
    /// the kite lost its pull in the dives of strong gusts (`power` in IEC
    /// turbulence, 8 seeds: 19 crashes against 13 at 5 m/s).
    pub const POWER_KITE: WinchMachine = WinchMachine {
        radius: 0.1,
        inertia: 0.05,
        coulomb_friction: 0.5,
        viscous_friction: 0.05,
        max_torque: 2000.0,
        max_speed: 50.0,
    };

    /// Why the machine is not physical, naming the field (`None`: it is).
    pub fn problem(&self) -> Option<String> {
        let positive = [
            ("radius", self.radius),
            ("inertia", self.inertia),
            ("max_torque", self.max_torque),
            ("max_speed", self.max_speed),
        ];
        let not_negative = [
            ("coulomb_friction", self.coulomb_friction),
            ("viscous_friction", self.viscous_friction),
        ];
        for (name, x) in positive {
            if !(x.is_finite() && x > 0.0) {
                return Some(format!("winch {name} must be positive and finite, not {x}"));
            }
        }
        for (name, x) in not_negative {
            if !(x.is_finite() && x >= 0.0) {
                return Some(format!(
                    "winch {name} must be finite and not negative, not {x}"
                ));
            }
        }
        None
    }
}

/// A winch running: its machine, the motor's torque set point, the drum's
/// speed, and what it measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Winch {
    /// The machine.
    pub machine: WinchMachine,
    /// The motor's torque set point, N m (positive holds the line back:
    /// generating while the line pays out), clamped to the machine's.
    pub torque: f64,
    /// The drum's speed, rad/s (positive pays out).
    pub speed: f64,
    /// The tether force at the drum in the last step, N.
    pub force: f64,
    /// Mechanical power the line delivered at the drum in the last step,
    /// `F v`, W (negative while the motor reels in against it).
    pub power: f64,
    /// Its integral since the start, J.
    pub energy: f64,
    /// The motor's work against the drum (`tau_m w`, integrated), J.
    pub motor_energy: f64,
    /// Work lost to friction, J (not negative).
    pub friction_energy: f64,
}

impl Winch {
    /// A winch at rest with no torque set.
    pub fn new(machine: WinchMachine) -> Self {
        Winch {
            machine,
            torque: 0.0,
            speed: 0.0,
            force: 0.0,
            power: 0.0,
            energy: 0.0,
            motor_energy: 0.0,
            friction_energy: 0.0,
        }
    }

    /// The line's reel speed, m/s (positive pays out).
    pub fn reel_speed(&self) -> f64 {
        self.speed * self.machine.radius
    }

    /// The drum's kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.machine.inertia * self.speed * self.speed
    }

    /// Advances the drum `dt` seconds under the line's tension `force` (N,
    /// not negative: a line pulls); returns the reel speed over the step,
    /// m/s (the mean of its speeds at the two ends, which makes the
    /// length it pays out and the energies add up exactly).
    pub fn step(&mut self, force: f64, dt: f64) -> f64 {
        let m = self.machine;
        let force = if force.is_finite() {
            force.max(0.0)
        } else {
            0.0
        };
        let motor = self.torque.clamp(-m.max_torque, m.max_torque);
        let drive = force * m.radius - motor;
        let w0 = self.speed;
        // The Coulomb torque opposes the motion (or, at rest, the drive, up
        // to its size: a stall); the step is implicit in the viscous term.
        let coulomb = if w0 != 0.0 {
            m.coulomb_friction * w0.signum()
        } else {
            drive.clamp(-m.coulomb_friction, m.coulomb_friction)
        };
        let mut w1 =
            (m.inertia * w0 + dt * (drive - coulomb)) / (m.inertia + dt * m.viscous_friction);
        let mut friction = m.viscous_friction * w1 + coulomb;
        let mut motor = motor;
        if w0 != 0.0 && w1.signum() != w0.signum() {
            // Friction stops the drum within the step; it does not turn it
            // back: it took only the torque that stopped it.
            w1 = 0.0;
            friction = drive + m.inertia * w0 / dt;
        }
        let held = w1.clamp(-m.max_speed, m.max_speed);
        if held != w1 {
            // The motor holds the speed limit: the torque that does it is
            // the motor's.
            w1 = held;
            friction = m.viscous_friction * w1 + coulomb;
            motor = force * m.radius - friction - m.inertia * (w1 - w0) / dt;
        }
        // Each torque's work over the step at the mean speed: with
        // `J (w1 - w0) / dt = F r - motor - friction`, they add up to the
        // change of the drum's kinetic energy exactly.
        let mean = 0.5 * (w0 + w1);
        self.speed = w1;
        self.force = force;
        self.power = force * m.radius * mean;
        self.energy += self.power * dt;
        self.motor_energy += motor * mean * dt;
        self.friction_energy += friction * mean * dt;
        mean * m.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn machine() -> WinchMachine {
        WinchMachine {
            radius: 0.1,
            inertia: 0.05,
            coulomb_friction: 0.0,
            viscous_friction: 0.0,
            max_torque: 100.0,
            max_speed: 1e3,
        }
    }

    #[test]
    fn a_constant_net_torque_spins_the_drum_up_at_torque_over_inertia() {
        // F r - tau = 200 * 0.1 - 5 = 15 N m on 0.05 kg m^2: 300 rad/s^2.
        let mut w = Winch::new(machine());
        w.torque = 5.0;
        let mut paid = 0.0;
        for _ in 0..1000 {
            paid += w.step(200.0, 1e-3) * 1e-3;
        }
        assert!((w.speed - 300.0).abs() < 1e-9, "{}", w.speed);
        // Paid out: r * (1/2) a t^2 = 0.1 * 150 = 15 m.
        assert!((paid - 15.0).abs() < 1e-9, "{paid}");
        // The line's work is F times what it paid out.
        assert!((w.energy - 200.0 * paid).abs() < 1e-9);
    }

    #[test]
    fn coulomb_friction_stalls_a_small_drive_and_subtracts_from_a_large_one() {
        let mut m = machine();
        m.coulomb_friction = 2.0;
        let mut w = Winch::new(m);
        // 15 N * 0.1 m = 1.5 N m < 2 N m: it does not move.
        for _ in 0..100 {
            w.step(15.0, 1e-2);
        }
        assert_eq!(w.speed, 0.0);
        assert_eq!(w.energy, 0.0);
        // 40 N: 4 - 2 = 2 N m, 40 rad/s^2 for 0.5 s.
        for _ in 0..50 {
            w.step(40.0, 1e-2);
        }
        assert!((w.speed - 20.0).abs() < 1e-9, "{}", w.speed);
        // Released, friction stops it without turning it back: 2 N m
        // against 0.05 kg m^2 takes 20 / 40 = 0.5 s.
        for _ in 0..100 {
            w.step(0.0, 1e-2);
        }
        assert_eq!(w.speed, 0.0);
    }

    #[test]
    fn viscous_friction_brings_it_to_its_steady_speed_exponentially() {
        let mut m = machine();
        m.viscous_friction = 0.1;
        let mut w = Winch::new(m);
        // 100 N * 0.1 m = 10 N m: steady at 100 rad/s, time constant
        // J / c = 0.5 s.
        let dt: f64 = 1e-5;
        for _ in 0..(0.5 / dt).round() as usize {
            w.step(100.0, dt);
        }
        let exact = 100.0 * (1.0 - (-1.0f64).exp());
        assert!(
            (w.speed - exact).abs() < 1e-3,
            "{} against {exact}",
            w.speed
        );
    }

    #[test]
    fn the_energies_balance_over_a_cycle() {
        // Reel out under load against the motor, then reel in with it: the
        // line's work = the motor's + friction's + the drum's kinetic energy.
        let mut m = machine();
        m.coulomb_friction = 0.5;
        m.viscous_friction = 0.02;
        m.max_speed = 40.0;
        let mut w = Winch::new(m);
        let dt = 2e-3;
        for k in 0..5000 {
            let t = k as f64 * dt;
            let (force, torque) = if t < 6.0 { (300.0, 20.0) } else { (50.0, 12.0) };
            w.torque = torque;
            w.step(force, dt);
        }
        let balance = w.energy - w.motor_energy - w.friction_energy - w.kinetic_energy();
        assert!(balance.abs() < 1e-9 * w.energy.abs().max(1.0), "{balance}");
        assert!(w.friction_energy > 0.0);
        assert!(
            w.motor_energy > 0.0,
            "the motor generated while reeling out"
        );
        assert!(w.speed.abs() <= 40.0);
    }

    #[test]
    fn the_motor_holds_the_speed_limit_and_its_torque_limit() {
        let mut m = machine();
        m.max_speed = 10.0;
        m.max_torque = 1.0;
        let mut w = Winch::new(m);
        w.torque = 50.0; // clamped to 1 N m
        for _ in 0..1000 {
            w.step(100.0, 1e-3);
        }
        assert_eq!(w.speed, 10.0);
        assert!((w.reel_speed() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_bad_machine_is_named() {
        let mut m = machine();
        assert_eq!(m.problem(), None);
        m.radius = 0.0;
        assert!(m.problem().unwrap().contains("radius"));
        let mut m = machine();
        m.inertia = -1.0;
        assert!(m.problem().unwrap().contains("inertia"));
        let mut m = machine();
        m.max_speed = f64::NAN;
        assert!(m.problem().unwrap().contains("max_speed"));
        let mut m = machine();
        m.coulomb_friction = -0.1;
        assert!(m.problem().unwrap().contains("coulomb_friction"));
    }
}
