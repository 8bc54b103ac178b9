//! Rods drawn as chains of tubes, one per segment between neighbouring
//! nodes, with a ball at each node, so the rod bends with its nodes.

use crate::interpolate::InterpolatedPosition;
use crate::plugin::{RenderAssets, RenderSettings};
use crate::visual::VisualOf;
use bevy::prelude::*;
use bevy_airtens::Rod;

/// A tube between nodes `index` and `index + 1` of a rod.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Component)]
pub struct RodSegmentVisual {
    /// The rod entity.
    pub rod: Entity,
    /// The segment's first node.
    pub index: usize,
}

/// A ball on node `index` of a rod.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Component)]
pub struct RodNodeVisual {
    /// The rod entity.
    pub rod: Entity,
    /// The node.
    pub index: usize,
}

/// The transform that stretches a unit cylinder (radius 1, height 1, along
/// +Y, centred) into a tube of `radius` from `a` to `b`. A zero-length
/// segment gives a zero-height tube rather than a NaN rotation.
pub fn segment_transform(a: Vec3, b: Vec3, radius: f32) -> Transform {
    let d = b - a;
    let length = d.length();
    let rotation = if length > 1e-9 {
        Quat::from_rotation_arc(Vec3::Y, d / length)
    } else {
        Quat::IDENTITY
    };
    Transform {
        translation: (a + b) / 2.0,
        rotation,
        scale: Vec3::new(radius, length, radius),
    }
}

/// Spawns the tubes and balls of rods that have none (new rods, or every
/// rod when drawing returns from batched to entities).
pub(crate) fn spawn_rod_visuals(
    mut commands: Commands,
    assets: Res<RenderAssets>,
    rods: Query<(Entity, &Rod), Without<crate::Visuals>>,
) {
    for (entity, rod) in &rods {
        for index in 0..rod.nodes.len().saturating_sub(1) {
            commands.spawn((
                Name::new("rod segment"),
                RodSegmentVisual { rod: entity, index },
                VisualOf(entity),
                Mesh3d(assets.tube.clone()),
                MeshMaterial3d(assets.rod.clone()),
                Transform::from_scale(Vec3::ZERO),
            ));
        }
        for index in 0..rod.nodes.len() {
            commands.spawn((
                Name::new("rod node"),
                RodNodeVisual { rod: entity, index },
                VisualOf(entity),
                Mesh3d(assets.ball.clone()),
                MeshMaterial3d(assets.rod.clone()),
                Transform::from_scale(Vec3::ZERO),
            ));
        }
    }
}

/// Moves the tubes and balls to the rods' drawn node positions, and gives a
/// rod near failure its warning colour ([`crate::MemberWarnings`]).
pub(crate) fn sync_rod_visuals(
    settings: Res<RenderSettings>,
    assets: Res<RenderAssets>,
    warnings: Res<crate::MemberWarnings>,
    rods: Query<&Rod>,
    positions: Query<&InterpolatedPosition>,
    mut segments: Query<(
        &RodSegmentVisual,
        &mut Transform,
        &mut Visibility,
        &mut MeshMaterial3d<StandardMaterial>,
    )>,
    mut nodes: Query<(&RodNodeVisual, &mut Transform, &mut Visibility), Without<RodSegmentVisual>>,
) {
    let node = |rod: Entity, index: usize| -> Option<Vec3> {
        let rod = rods.get(rod).ok()?;
        positions.get(*rod.nodes.get(index)?).ok().map(|p| p.drawn)
    };
    let shown = if settings.rods {
        Visibility::Inherited
    } else {
        Visibility::Hidden
    };
    for (segment, mut transform, mut visibility, mut material) in &mut segments {
        let wanted = match warnings.0.get(&segment.rod) {
            Some(crate::MemberWarning::Near) => &assets.rod_warnings[0],
            Some(crate::MemberWarning::Past) => &assets.rod_warnings[1],
            None => &assets.rod,
        };
        if material.0 != *wanted {
            material.0 = wanted.clone();
        }
        if let (Some(a), Some(b)) = (
            node(segment.rod, segment.index),
            node(segment.rod, segment.index + 1),
        ) {
            *transform = segment_transform(a, b, settings.rod_radius);
        }
        visibility.set_if_neq(shown);
    }
    for (ball, mut transform, mut visibility) in &mut nodes {
        if let Some(p) = node(ball.rod, ball.index) {
            *transform =
                Transform::from_translation(p).with_scale(Vec3::splat(settings.rod_radius));
        }
        visibility.set_if_neq(shown);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_cylinder_spans_the_segment() {
        let a = Vec3::new(1.0, 2.0, 3.0);
        let b = Vec3::new(1.0, 2.0, 3.0) + Vec3::new(3.0, 0.0, 4.0);
        let t = segment_transform(a, b, 0.05);
        // The cylinder's end caps at y = -1/2 and +1/2 land on a and b.
        let bottom = t.transform_point(Vec3::new(0.0, -0.5, 0.0));
        let top = t.transform_point(Vec3::new(0.0, 0.5, 0.0));
        assert!(bottom.distance(a) < 1e-5, "{bottom} vs {a}");
        assert!(top.distance(b) < 1e-5, "{top} vs {b}");
        // A point on the rim is `radius` from the axis.
        let rim = t.transform_point(Vec3::new(1.0, 0.0, 0.0));
        let mid = (a + b) / 2.0;
        assert!(((rim - mid).length() - 0.05).abs() < 1e-6);
        assert!((rim - mid).dot(b - a).abs() < 1e-5);
    }

    #[test]
    fn degenerate_segment_stays_finite() {
        let p = Vec3::splat(2.0);
        let t = segment_transform(p, p, 0.05);
        assert!(t.rotation.is_finite() && t.translation.is_finite());
        assert_eq!(t.scale.y, 0.0);
    }
}
