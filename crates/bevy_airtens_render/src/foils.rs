//! Foils drawn as translucent, double-sided triangles whose corners follow
//! the particles every frame.

use crate::attach::drawn_point;
use crate::interpolate::InterpolatedPosition;
use crate::plugin::{RenderAssets, RenderSettings};
use crate::visual::VisualOf;
use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy_airtens::{Foil, Rod};

/// The triangle drawing a foil; its mesh is its own.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Component)]
pub struct FoilVisual {
    /// The foil entity.
    pub foil: Entity,
}

/// A one-triangle mesh with corners `corners` and their flat normal. Both
/// faces are drawn by the double-sided material.
pub fn triangle_mesh(corners: [Vec3; 3]) -> Mesh {
    let mut mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    );
    write_triangle(&mut mesh, corners);
    mesh.insert_indices(Indices::U16(vec![0, 1, 2]));
    mesh
}

/// The unit normal of the triangle (right-handed from corner order), or +Y
/// for a degenerate one.
pub fn triangle_normal(corners: [Vec3; 3]) -> Vec3 {
    (corners[1] - corners[0])
        .cross(corners[2] - corners[0])
        .try_normalize()
        .unwrap_or(Vec3::Y)
}

fn write_triangle(mesh: &mut Mesh, corners: [Vec3; 3]) {
    let (mut positions, mut normals) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
    crate::batched_geometry::write_sail(corners, &mut positions, &mut normals);
    mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, positions.to_vec());
    mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, normals.to_vec());
}

/// Spawns a triangle for each foil that has none (a new foil, or every foil
/// when drawing returns from batched to entities).
pub(crate) fn spawn_foil_visuals(
    mut commands: Commands,
    assets: Res<RenderAssets>,
    mut meshes: ResMut<Assets<Mesh>>,
    foils: Query<Entity, (With<Foil>, Without<crate::Visuals>)>,
) {
    for foil in &foils {
        let mesh = meshes.add(triangle_mesh([Vec3::ZERO, Vec3::X, Vec3::Z]));
        commands.spawn((
            Name::new("foil"),
            FoilVisual { foil },
            VisualOf(foil),
            Mesh3d(mesh),
            MeshMaterial3d(assets.foil.clone()),
            Transform::IDENTITY,
            Visibility::Hidden,
        ));
    }
}

/// Moves each foil's triangle to its corners' drawn positions.
pub(crate) fn sync_foil_visuals(
    settings: Res<RenderSettings>,
    mut meshes: ResMut<Assets<Mesh>>,
    foils: Query<&Foil>,
    rods: Query<&Rod>,
    positions: Query<&InterpolatedPosition>,
    mut visuals: Query<(&FoilVisual, &Mesh3d, &mut Visibility)>,
) {
    for (visual, mesh, mut visibility) in &mut visuals {
        let Ok(foil) = foils.get(visual.foil) else {
            continue;
        };
        let corners = foil.corners.map(|c| drawn_point(&c, &positions, &rods));
        let [Some(a), Some(b), Some(c)] = corners else {
            visibility.set_if_neq(Visibility::Hidden);
            continue;
        };
        if let Some(mut mesh) = meshes.get_mut(&mesh.0) {
            write_triangle(&mut mesh, [a, b, c]);
        }
        visibility.set_if_neq(if settings.foils {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::mesh::VertexAttributeValues;

    #[test]
    fn triangle_mesh_has_the_corners_and_their_normal() {
        let corners = [
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 3.0, 0.0),
        ];
        let mesh = triangle_mesh(corners);
        let Some(VertexAttributeValues::Float32x3(p)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
        else {
            panic!("positions missing");
        };
        assert_eq!(p, &vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]]);
        let Some(VertexAttributeValues::Float32x3(n)) = mesh.attribute(Mesh::ATTRIBUTE_NORMAL)
        else {
            panic!("normals missing");
        };
        assert_eq!(n, &vec![[0.0, 0.0, 1.0]; 3]);
        assert_eq!(mesh.indices().map(|i| i.len()), Some(3));
    }

    #[test]
    fn degenerate_triangle_gets_a_finite_normal() {
        assert_eq!(triangle_normal([Vec3::ONE; 3]), Vec3::Y);
    }
}
