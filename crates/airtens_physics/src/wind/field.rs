//! Sampling the wind at points: a field of your own, and the view of the
//! wind a substep samples its foils with.

use super::{WindSample, WindState};
use crate::Vector3;

/// A wind of your own: the velocity at a point and time. It replaces the
/// model's wind (noise, shear and turbulence) everywhere; the ramp still
/// applies. Called once per foil per substep, from several threads at once
/// when the step splits into islands.
pub trait WindField: Send + Sync + 'static {
    /// The wind velocity at `position` (m) at simulated `time` (s), m/s.
    fn velocity(&self, position: &Vector3, time: f64) -> Vector3;
}

impl<F> WindField for F
where
    F: Fn(&Vector3, f64) -> Vector3 + Send + Sync + 'static,
{
    fn velocity(&self, position: &Vector3, time: f64) -> Vector3 {
        self(position, time)
    }
}

/// One step's wind as the substep sees it: the world's sample, and (when
/// the wind is not uniform) how to turn it into the wind at a point.
#[derive(Clone, Copy)]
pub struct Air<'a> {
    /// The step's sample.
    pub sample: WindSample,
    /// Simulated time at the start of the step, s.
    pub time: f64,
    pub(crate) state: Option<&'a WindState>,
    /// The turbulence's axes and scale in this step, worked out once.
    pub(crate) frame: Option<super::TurbulenceFrame>,
}

impl Air<'_> {
    /// The same velocity everywhere (no shear, turbulence or field).
    pub fn uniform(velocity: Vector3) -> Self {
        Air {
            sample: WindSample {
                velocity,
                ramp: 1.0,
                advected: 0.0,
            },
            time: 0.0,
            state: None,
            frame: None,
        }
    }

    /// Whether the wind is the same everywhere.
    pub fn is_uniform(&self) -> bool {
        self.state.is_none()
    }

    /// The world's sample velocity (the wind everywhere when uniform), m/s.
    pub fn velocity(&self) -> Vector3 {
        self.sample.velocity
    }

    /// The wind at `position`, m/s.
    pub fn at(&self, position: &Vector3) -> Vector3 {
        match self.state {
            None => self.sample.velocity,
            Some(state) => state.at_in(&self.sample, self.frame.as_ref(), position, self.time),
        }
    }
}
