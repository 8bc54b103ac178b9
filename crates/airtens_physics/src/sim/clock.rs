//! Simulated time across changes of the step: counted from the step and time
//! at which the current `dt` took over, so a new step carries the time on
//! from where it was. With one step throughout, step `k` is at `k dt`, bit
//! for bit.

/// Where the current step took over, and that step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct StepClock {
    since_step: u64,
    since_time: f64,
    dt: f64,
}

impl StepClock {
    /// Takes `dt` for the coming steps: if it is new, the count starts again
    /// at `steps`, which were taken by `time`.
    pub fn take(&mut self, dt: f64, steps: u64, time: f64) {
        if dt.to_bits() != self.dt.to_bits() {
            *self = StepClock {
                since_step: steps,
                since_time: time,
                dt,
            };
        }
    }

    /// The time of step number `step` (at or after the last change), s.
    pub fn time_at(&self, step: u64) -> f64 {
        self.since_time + (step - self.since_step) as f64 * self.dt
    }
}
