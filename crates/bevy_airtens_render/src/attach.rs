//! Where an [`Attachment`] is drawn this frame, from the interpolated
//! positions of the particles it refers to.

use crate::interpolate::InterpolatedPosition;
use bevy::prelude::*;
use bevy_airtens::{Attachment, Rod};

/// The drawn position of `attachment`, or `None` if what it names is gone.
pub fn drawn_point(
    attachment: &Attachment,
    positions: &Query<&InterpolatedPosition>,
    rods: &Query<&Rod>,
) -> Option<Vec3> {
    match *attachment {
        Attachment::Particle(entity) => positions.get(entity).ok().map(|p| p.drawn),
        Attachment::OnRod { rod, fraction } => {
            let rod = rods.get(rod).ok()?;
            if rod.nodes.len() < 2 || rod.spec.nodes != rod.nodes.len() {
                return None;
            }
            let (i, j, w) = rod.spec.point_at(fraction);
            let a = positions.get(*rod.nodes.get(i)?).ok()?.drawn;
            let b = positions.get(*rod.nodes.get(j)?).ok()?.drawn;
            Some(a.lerp(b, w as f32))
        }
    }
}
