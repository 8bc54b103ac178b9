//! Cables and tethers drawn as lines coloured by their tension.

use crate::attach::drawn_point;
use crate::interpolate::InterpolatedPosition;
use crate::margins::MemberWarnings;
use crate::plugin::{AirtensGizmos, RenderSettings};
use crate::tension::tension_colour;
use bevy::prelude::*;
use bevy_airtens::{Cable, GroundAnchor, Rod, Tether};

/// Draws every cable, coloured by tension on [`RenderSettings::cable_scale`],
/// or in its warning colour if it is near failure ([`MemberWarnings`]).
pub(crate) fn draw_cables(
    settings: Res<RenderSettings>,
    mut gizmos: Gizmos<AirtensGizmos>,
    warnings: Res<MemberWarnings>,
    cables: Query<(Entity, &Cable)>,
    rods: Query<&Rod>,
    positions: Query<&InterpolatedPosition>,
) {
    if !settings.cables {
        return;
    }
    for (entity, cable) in &cables {
        let a = drawn_point(&cable.a, &positions, &rods);
        let b = drawn_point(&cable.b, &positions, &rods);
        if let (Some(a), Some(b)) = (a, b) {
            let colour = warnings.0.get(&entity).map_or_else(
                || tension_colour(cable.tension, settings.cable_scale),
                |w| w.colour(),
            );
            gizmos.line(a, b, colour);
        }
    }
}

/// Draws every tether from its anchor, coloured by tension on
/// [`RenderSettings::tether_scale`]; a slack tether is drawn too.
pub(crate) fn draw_tethers(
    settings: Res<RenderSettings>,
    mut gizmos: Gizmos<AirtensGizmos>,
    tethers: Query<&Tether>,
    anchors: Query<&GroundAnchor>,
    rods: Query<&Rod>,
    positions: Query<&InterpolatedPosition>,
) {
    if !settings.tethers {
        return;
    }
    for tether in &tethers {
        let Ok(anchor) = anchors.get(tether.anchor) else {
            continue;
        };
        let Some(end) = drawn_point(&tether.end, &positions, &rods) else {
            continue;
        };
        let colour = tension_colour(tether.tension, settings.tether_scale);
        // Through its points when it is a chain (a point not drawn yet is
        // skipped).
        let via = tether.via.iter().filter_map(|&p| {
            let point = bevy_airtens::Attachment::Particle(p);
            drawn_point(&point, &positions, &rods)
        });
        let line = std::iter::once(anchor.position.as_vec3())
            .chain(via)
            .chain(std::iter::once(end));
        gizmos.linestrip(line, colour);
    }
}
