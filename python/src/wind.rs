//! The wind a world flies in, from its keyword arguments: steady or gusty,
//! IEC turbulence, a height profile.

use crate::errors::value_error;
use airtens_physics::Vector3;
use airtens_physics::wind::iec::TurbulenceClass;
use airtens_physics::wind::{
    Intensity, Shear, TurbulenceField, TurbulenceGrid, TurbulenceSpec, WindModel, WindSpec,
    WindState,
};
use pyo3::prelude::*;

/// What `World(...)` was given about the wind.
pub struct WindArgs<'a, 'py> {
    /// Mean speed, m/s.
    pub speed: f64,
    /// `(speed_sigma m/s, direction_sigma deg, time_scale s)`.
    pub gusts: Option<(f64, f64, f64)>,
    /// An IEC class (`"A+"`, `"A"`, `"B"`, `"C"`) or an intensity.
    pub turbulence: Option<&'a Bound<'py, PyAny>>,
    /// `(cells along, across, up, cell size m)`.
    pub turbulence_grid: Option<(usize, usize, usize, f64)>,
    /// `("power", exponent, reference height)` or `("log", roughness,
    /// reference height)`.
    pub shear: Option<(String, f64, f64)>,
    /// Seed of the gusts and of the turbulence's phases.
    pub seed: u64,
}

impl WindArgs<'_, '_> {
    /// The wind state, its turbulence generated, rising over `ramp_up` s.
    pub fn state(&self, ramp_up: f64) -> PyResult<WindState> {
        if !(self.speed.is_finite() && self.speed >= 0.0) {
            return Err(value_error(format!(
                "wind: the speed must be finite and not negative, not {}",
                self.speed
            )));
        }
        let model = match self.gusts {
            None => WindModel::Steady,
            Some((speed_sigma, direction_deg, time_scale)) => {
                if ![speed_sigma, direction_deg, time_scale]
                    .iter()
                    .all(|x| x.is_finite() && *x >= 0.0)
                    || time_scale <= 0.0
                {
                    return Err(value_error(format!(
                        "gusts: (speed sigma, direction sigma, time scale) must be finite, not \
                         negative, with a positive time scale, not {:?}",
                        (speed_sigma, direction_deg, time_scale)
                    )));
                }
                WindModel::Gusts {
                    speed_sigma,
                    direction_sigma: direction_deg.to_radians(),
                    time_scale,
                }
            }
        };
        let spec = WindSpec {
            speed: self.speed,
            direction: Vector3::x(),
            model,
        };
        let mut state = WindState::new(spec, self.seed).with_ramp_up(ramp_up);
        if let Some(shear) = self.shear()? {
            shear.validate().map_err(value_error)?;
            state = state.with_shear(shear);
        }
        if let Some(intensity) = self.intensity()? {
            let mut turbulence = TurbulenceSpec {
                intensity,
                seed: self.seed,
                ..TurbulenceSpec::default()
            };
            if let Some((along, across, up, size)) = self.turbulence_grid {
                turbulence.grid = TurbulenceGrid {
                    cells: [along, across, up],
                    spacing: [size; 3],
                };
            }
            turbulence.validate().map_err(value_error)?;
            let field = TurbulenceField::shared(&turbulence).map_err(value_error)?;
            state = state.with_turbulence(intensity, field);
        }
        Ok(state)
    }

    fn shear(&self) -> PyResult<Option<Shear>> {
        let Some((kind, a, reference_height)) = &self.shear else {
            return Ok(None);
        };
        match kind.as_str() {
            "power" => Ok(Some(Shear::PowerLaw {
                exponent: *a,
                reference_height: *reference_height,
            })),
            "log" => Ok(Some(Shear::LogLaw {
                roughness: *a,
                reference_height: *reference_height,
            })),
            other => Err(value_error(format!(
                "shear: the law is \"power\" or \"log\", not {other:?}"
            ))),
        }
    }

    fn intensity(&self) -> PyResult<Option<Intensity>> {
        let Some(t) = self.turbulence else {
            return Ok(None);
        };
        if let Ok(class) = t.extract::<String>() {
            let class = match class.as_str() {
                "A+" => TurbulenceClass::APlus,
                "A" => TurbulenceClass::A,
                "B" => TurbulenceClass::B,
                "C" => TurbulenceClass::C,
                other => {
                    return Err(value_error(format!(
                        "turbulence: an IEC class is \"A+\", \"A\", \"B\" or \"C\", not {other:?}"
                    )));
                }
            };
            return Ok(Some(Intensity::Class(class)));
        }
        let i: f64 = t.extract().map_err(|_| {
            value_error("turbulence: give an IEC class (\"A\") or an intensity (0.1)")
        })?;
        if !(i.is_finite() && i >= 0.0) {
            return Err(value_error(format!(
                "turbulence: the intensity must be finite and not negative, not {i}"
            )));
        }
        Ok(Some(Intensity::Given(i)))
    }
}
