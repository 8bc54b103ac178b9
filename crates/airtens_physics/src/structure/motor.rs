//! A length actuator: a motor that moves a length toward a target at a
//! limited speed, between end stops. Cable actuators and tether reels use it.

/// Speed limit and end stops of a length motor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorLimits {
    /// Largest rate of change, m/s.
    pub max_speed: f64,
    /// Shortest length, m.
    pub min_length: f64,
    /// Longest length, m.
    pub max_length: f64,
}

impl MotorLimits {
    /// The length after `dt` seconds of driving from `current` toward `target`.
    pub fn step(&self, current: f64, target: f64, dt: f64) -> f64 {
        let goal = target.clamp(self.min_length, self.max_length);
        let reach = self.max_speed.max(0.0) * dt;
        current + (goal - current).clamp(-reach, reach)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: MotorLimits = MotorLimits {
        max_speed: 0.5,
        min_length: 1.0,
        max_length: 3.0,
    };

    #[test]
    fn moves_at_most_max_speed() {
        assert!((LIMITS.step(2.0, 2.8, 0.1) - 2.05).abs() < 1e-12);
        assert!((LIMITS.step(2.0, 1.2, 0.1) - 1.95).abs() < 1e-12);
        // Close enough to reach the target in one step.
        assert_eq!(LIMITS.step(2.0, 2.01, 0.1), 2.01);
    }

    #[test]
    fn stops_at_the_limits() {
        let mut l = 2.9;
        for _ in 0..100 {
            l = LIMITS.step(l, 10.0, 0.1);
        }
        assert_eq!(l, 3.0);
        for _ in 0..100 {
            l = LIMITS.step(l, -10.0, 0.1);
        }
        assert_eq!(l, 1.0);
    }
}
