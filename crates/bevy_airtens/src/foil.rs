//! Triangular foils.

use crate::attachment::Attachment;
use crate::registry::{Change, Kind, track};
use airtens_physics::forces::foil::FoilModel;
use airtens_physics::sim::FoilId;
use bevy::math::DVec3;
use bevy::prelude::*;

/// The engine's handle of a foil entity, set by the plugin when the engine
/// takes the foil in (`None` before that): the copy out goes through the
/// foils in order through it, without looking each entity up.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct FoilHandle(#[reflect(ignore)] pub(crate) Option<FoilId>);

impl FoilHandle {
    /// The engine's handle, once the engine has the foil.
    pub fn id(&self) -> Option<FoilId> {
        self.0
    }
}

/// A flat triangular sail on three points. Its aerodynamic force acts at the
/// centre of pressure and is split onto the corners as a virtual rigid body
/// with masses `split_masses` (or, if `None`, the corners' interpolated
/// particle masses, which change with a rod's N).
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(Transform, FoilHandle)]
#[component(
    on_add = track(Kind::Foil, Change::Added),
    on_insert = track(Kind::Foil, Change::Inserted),
    on_remove = track(Kind::Foil, Change::Removed)
)]
pub struct Foil {
    /// The three corners.
    pub corners: [Attachment; 3],
    /// Masses for the force split, kg.
    pub split_masses: Option<[f64; 3]>,
    /// Its lift and drag coefficients (read every tick).
    #[reflect(remote = crate::reflect_remote::FoilModelReflect)]
    pub model: FoilModel,
    /// Aerodynamics of the last substep (an output).
    pub state: FoilState,
}

impl Foil {
    /// A foil on three corners that splits by particle masses.
    pub fn new(corners: [Attachment; 3]) -> Self {
        Foil {
            corners,
            split_masses: None,
            model: FoilModel::Report,
            state: FoilState::default(),
        }
    }
}

/// What a foil felt in the last substep.
#[derive(Reflect, Clone, Copy, Debug, Default, PartialEq)]
pub struct FoilState {
    /// Total aerodynamic force, N.
    pub force: DVec3,
    /// Lift, N.
    pub lift: DVec3,
    /// Drag, N.
    pub drag: DVec3,
    /// Centre of pressure, m.
    pub centre_of_pressure: DVec3,
    /// Unit normal on the wind side.
    pub normal: DVec3,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Area, m^2.
    pub area: f64,
    /// Aspect ratio (span across the wind squared over area).
    pub aspect: f64,
    /// The wind it felt at its centroid, m/s (shear and turbulence
    /// included; set even when edge-on).
    pub wind: DVec3,
}
