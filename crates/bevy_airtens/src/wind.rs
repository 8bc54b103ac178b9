//! The wind resource: what the engine's wind follows, in Bevy's math types.

use crate::convert::{to_bevy, to_core};
use crate::reflect_remote::{ShearReflect, WindModelReflect};
use airtens_physics::wind::iec::GustEvent;
use airtens_physics::wind::{Shear, TurbulenceSpec, WindField, WindModel, WindSpec};
use bevy::math::DVec3;
use bevy::prelude::*;
use std::sync::Arc;

/// A wind field of your own for [`Wind::field`] (compared by identity).
#[derive(Clone)]
pub struct UserWindField(pub Arc<dyn WindField>);

impl std::fmt::Debug for UserWindField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("UserWindField(..)")
    }
}

impl PartialEq for UserWindField {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The wind every foil feels: a mean speed and direction and how it varies
/// in time ([`WindModel`]), its noise seeded with `seed`, rising from zero
/// over `ramp_up` seconds; and in space: a height profile (`shear`), frozen
/// IEC turbulence (`turbulence`, generated when it changes and cached), an
/// IEC gust event (`gust`), or a field of your own (`field`, which replaces
/// the rest). Each foil feels the wind at its centroid. Read every fixed
/// tick; write the fields at any time (under the report's uniform noise,
/// `speed` is only the mean the panel shows; the noise's `min` and `max` are
/// what is drawn: use [`Wind::set_mean_speed`] to move both). Inserting a new
/// `Wind` or calling [`Wind::reseed`] restarts the noise sequence, the ramp,
/// the gust clock and the turbulence's travel.
#[derive(Resource, Reflect, Clone, Debug, PartialEq)]
#[reflect(Resource)]
pub struct Wind {
    /// Mean speed, m/s.
    pub speed: f64,
    /// Direction the wind blows toward (normalised when used; +X by default).
    pub direction: DVec3,
    /// How it varies about the mean.
    #[reflect(remote = WindModelReflect)]
    pub model: WindModel,
    /// Seconds over which the wind rises linearly from zero after a start
    /// or a reseed (0 for full strength at once).
    pub ramp_up: f64,
    /// The height profile.
    #[reflect(remote = ShearReflect)]
    pub shear: Shear,
    /// Frozen turbulence (IEC Kaimal spectra and coherence), or none.
    #[reflect(ignore)]
    pub turbulence: Option<TurbulenceSpec>,
    /// An IEC gust event (EOG or EDC) in the wind's time.
    #[reflect(ignore)]
    pub gust: Option<GustEvent>,
    /// A field of your own, which replaces all of the above.
    #[reflect(ignore)]
    pub field: Option<UserWindField>,
    /// The last sample, m/s (an output).
    pub current: DVec3,
    seed: u64,
    reseeds: u64,
}

impl Default for Wind {
    fn default() -> Self {
        Wind::steady(6.0)
    }
}

impl Wind {
    /// Steady wind of `speed` along +X, seed 0.
    pub fn steady(speed: impl Into<f64>) -> Self {
        Wind {
            speed: speed.into(),
            direction: DVec3::X,
            model: WindModel::Steady,
            ramp_up: 0.0,
            shear: Shear::Uniform,
            turbulence: None,
            gust: None,
            field: None,
            current: DVec3::ZERO,
            seed: 0,
            reseeds: 0,
        }
    }

    /// The wind of a core [`WindSpec`], its noise seeded with `seed`.
    pub fn from_spec(spec: &WindSpec, seed: u64) -> Self {
        Wind {
            speed: spec.speed,
            direction: to_bevy(&spec.direction),
            model: spec.model,
            ..Wind::steady(0.0)
        }
        .with_seed(seed)
    }

    /// The same wind varying as `model`.
    pub fn with_model(mut self, model: WindModel) -> Self {
        self.model = model;
        self
    }

    /// The same wind blowing toward `direction`.
    pub fn with_direction(mut self, direction: impl Into<DVec3>) -> Self {
        self.direction = direction.into();
        self
    }

    /// The same wind with its noise seeded with `seed`.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The same wind rising from zero over `seconds`.
    pub fn with_ramp_up(mut self, seconds: impl Into<f64>) -> Self {
        self.ramp_up = seconds.into();
        self
    }

    /// The same wind with a height profile.
    pub fn with_shear(mut self, shear: Shear) -> Self {
        self.shear = shear;
        self
    }

    /// The same wind with frozen turbulence.
    pub fn with_turbulence(mut self, turbulence: TurbulenceSpec) -> Self {
        self.turbulence = Some(turbulence);
        self
    }

    /// The same wind with an IEC gust event.
    pub fn with_gust(mut self, gust: GustEvent) -> Self {
        self.gust = Some(gust);
        self
    }

    /// A field of your own instead of the model's wind.
    pub fn with_field(mut self, field: impl WindField) -> Self {
        self.field = Some(UserWindField(Arc::new(field)));
        self
    }

    /// The core's description of this wind.
    pub fn spec(&self) -> WindSpec {
        WindSpec {
            speed: self.speed,
            direction: to_core(self.direction),
            model: self.model,
        }
    }

    /// The mean wind velocity, m/s.
    pub fn mean(&self) -> DVec3 {
        to_bevy(&self.spec().mean())
    }

    /// The seed of the noise sequence.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Restarts the noise sequence (and the ramp) from `seed` at the next tick.
    pub fn reseed(&mut self, seed: u64) {
        self.seed = seed;
        self.reseeds += 1;
    }

    /// How many reseeds were asked for (the plugin restarts the engine's
    /// wind when this changes).
    pub(crate) fn reseeds(&self) -> u64 {
        self.reseeds
    }

    /// Changes the wind through the core's description of it.
    fn edit(&mut self, change: impl FnOnce(&mut WindSpec)) {
        let mut spec = self.spec();
        change(&mut spec);
        (self.speed, self.model) = (spec.speed, spec.model);
    }

    /// The half-width of the report's uniform speed noise, if that is the model.
    pub fn uniform_noise(&self) -> Option<f64> {
        self.spec().uniform_noise()
    }

    /// Switches to the report's uniform noise, `speed ± half_range`, or to
    /// steady wind with `None`.
    pub fn set_uniform_noise(&mut self, half_range: Option<f64>) {
        self.edit(|s| s.set_uniform_noise(half_range));
    }

    /// Steady wind if noisy, else the report's uniform noise of `half_range`.
    pub fn toggle_uniform_noise(&mut self, half_range: impl Into<f64>) {
        let next = self.uniform_noise().is_none().then_some(half_range.into());
        self.set_uniform_noise(next);
    }

    /// Sets the mean speed, moving a uniform noise band with it.
    pub fn set_mean_speed(&mut self, speed: impl Into<f64>) {
        let speed = speed.into();
        self.edit(|s| s.set_mean_speed(speed));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noise_switch_keeps_the_band_on_the_mean() {
        let mut wind = Wind::steady(8.0);
        wind.toggle_uniform_noise(0.5);
        assert_eq!(wind.model, WindModel::UniformSpeed { min: 7.5, max: 8.5 });
        wind.set_mean_speed(4.0);
        assert_eq!(wind.model, WindModel::UniformSpeed { min: 3.5, max: 4.5 });
        wind.toggle_uniform_noise(0.5);
        assert_eq!((wind.model, wind.speed), (WindModel::Steady, 4.0));
    }
}
