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
            let (i, j, w) = nodes_at(rod, fraction)?;
            let a = positions.get(rod.nodes[i]).ok()?.drawn;
            let b = positions.get(rod.nodes[j]).ok()?.drawn;
            Some(a.lerp(b, w))
        }
    }
}

/// The two nodes of `rod` (indices into its nodes) a point at `fraction` of
/// its length lies between, and its weight toward the second; `None` for a
/// rod whose nodes are not all there.
pub(crate) fn nodes_at(rod: &Rod, fraction: f64) -> Option<(usize, usize, f32)> {
    if rod.nodes.len() < 2 || rod.spec.nodes != rod.nodes.len() {
        return None;
    }
    let (i, j, w) = rod.spec.point_at(fraction);
    Some((i, j, w as f32))
}
