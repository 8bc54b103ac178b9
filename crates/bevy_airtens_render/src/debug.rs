//! The debug gizmo layer: aerodynamic force at each foil's centre of
//! pressure, foil normals, and particle nodes. Toggle it with
//! [`PhysicsDebugGizmos`]'s config (`enabled`) or [`toggle_debug_layer`].

use crate::interpolate::InterpolatedPosition;
use crate::plugin::{PhysicsDebugGizmos, RenderSettings};
use bevy::prelude::*;
use bevy_airtens::Foil;

/// Draws the debug layer.
pub(crate) fn draw_debug_layer(
    settings: Res<RenderSettings>,
    mut gizmos: Gizmos<PhysicsDebugGizmos>,
    foils: Query<&Foil>,
    particles: Query<&InterpolatedPosition>,
) {
    for foil in &foils {
        let s = &foil.state;
        if s.area <= 0.0 {
            continue;
        }
        let cop = s.centre_of_pressure.as_vec3();
        let force = s.force.as_vec3() * settings.force_arrow_scale;
        if cop.is_finite() && force.is_finite() && force.length() > 1e-4 {
            gizmos.arrow(cop, cop + force, Color::srgb(1.0, 0.3, 0.1));
        }
        let normal = s.normal.as_vec3();
        if normal.is_finite() {
            gizmos.arrow(cop, cop + normal * 0.6, Color::srgb(0.2, 0.6, 1.0));
        }
    }
    for p in &particles {
        gizmos.sphere(
            Isometry3d::from_translation(p.drawn),
            settings.rod_radius * 2.0,
            Color::srgb(1.0, 1.0, 1.0),
        );
    }
}

/// Flips the debug layer on or off.
pub fn toggle_debug_layer(store: &mut GizmoConfigStore) {
    let (config, _) = store.config_mut::<PhysicsDebugGizmos>();
    config.enabled = !config.enabled;
}
