//! The vertices of batched drawing, as plain functions over positions: a
//! rod as a tube of rings around its nodes, a sail as a flat triangle. The
//! batched meshes ([`crate::BatchedMesh`]) are filled with these every frame.

use crate::foils::triangle_normal;
use bevy::prelude::*;

/// Sides of a batched rod's tube (vertices in each ring).
pub const TUBE_SIDES: usize = 6;

/// The ring's directions in its own frame: `(cos, sin)` of each side's angle.
const RING: [(f32, f32); TUBE_SIDES] = {
    // cos and sin of k * 60 degrees.
    const H: f32 = 0.866_025_4;
    [
        (1.0, 0.0),
        (0.5, H),
        (-0.5, H),
        (-1.0, 0.0),
        (-0.5, -H),
        (0.5, -H),
    ]
};

/// Vertices of a tube along a rod of `nodes` nodes: one ring per node.
pub fn tube_vertex_count(nodes: usize) -> usize {
    nodes * TUBE_SIDES
}

/// Indices of a tube along `nodes` nodes: two triangles per side between
/// neighbouring rings.
pub fn tube_index_count(nodes: usize) -> usize {
    nodes.saturating_sub(1) * TUBE_SIDES * 6
}

/// Writes the rings of a tube of `radius` around `nodes` into `positions`
/// and `normals` ([`tube_vertex_count`] of each, ring `k` around node `k`).
/// Each ring is square to the rod's direction at its node (the chord of its
/// neighbours), and turned from the ring before it by the least rotation, so
/// the tube never twists. Coincident nodes keep the last direction; the
/// output stays finite for any finite input.
pub fn write_tube(
    nodes: &[Vec3],
    radius: f32,
    positions: &mut [[f32; 3]],
    normals: &mut [[f32; 3]],
) {
    let n = nodes.len();
    let mut tangent = Vec3::Y;
    let mut across: Option<Vec3> = None;
    for (k, &node) in nodes.iter().enumerate() {
        let chord = nodes[(k + 1).min(n - 1)] - nodes[k.saturating_sub(1)];
        let last = tangent;
        if let Some(t) = chord.try_normalize() {
            tangent = t;
        }
        // Parallel transport: the last ring's first direction turned by the
        // rotation that takes the last tangent to this one.
        let u = across
            .and_then(|u| {
                let turned = Quat::from_rotation_arc(last, tangent) * u;
                (turned - tangent * tangent.dot(turned)).try_normalize()
            })
            .unwrap_or_else(|| tangent.any_orthonormal_vector());
        across = Some(u);
        let v = tangent.cross(u);
        for (side, &(c, s)) in RING.iter().enumerate() {
            let direction = u * c + v * s;
            let i = k * TUBE_SIDES + side;
            positions[i] = (node + direction * radius).to_array();
            normals[i] = direction.to_array();
        }
    }
}

/// Appends the triangles of a tube of `nodes` nodes whose first vertex is
/// `first` ([`tube_index_count`] indices), facing outwards.
pub fn push_tube_indices(first: u32, nodes: usize, indices: &mut Vec<u32>) {
    let sides = TUBE_SIDES as u32;
    for ring in 0..nodes.saturating_sub(1) as u32 {
        let a = first + ring * sides;
        let b = a + sides;
        for side in 0..sides {
            let next = (side + 1) % sides;
            indices.extend_from_slice(&[a + side, a + next, b + side]);
            indices.extend_from_slice(&[a + next, b + next, b + side]);
        }
    }
}

/// Writes a sail's three corners and its flat normal
/// ([`triangle_normal`]) into `positions` and `normals`.
pub fn write_sail(corners: [Vec3; 3], positions: &mut [[f32; 3]], normals: &mut [[f32; 3]]) {
    let normal = triangle_normal(corners).to_array();
    for (k, corner) in corners.iter().enumerate() {
        positions[k] = corner.to_array();
        normals[k] = normal;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tube(nodes: &[Vec3], radius: f32) -> (Vec<Vec3>, Vec<Vec3>) {
        let count = tube_vertex_count(nodes.len());
        let mut p = vec![[0.0; 3]; count];
        let mut n = vec![[0.0; 3]; count];
        write_tube(nodes, radius, &mut p, &mut n);
        (
            p.into_iter().map(Vec3::from_array).collect(),
            n.into_iter().map(Vec3::from_array).collect(),
        )
    }

    /// A bent rod: nodes on a quarter circle of radius 2 in the x-y plane.
    fn arc(nodes: usize) -> Vec<Vec3> {
        (0..nodes)
            .map(|k| {
                let a = std::f32::consts::FRAC_PI_2 * k as f32 / (nodes - 1) as f32;
                Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 0.5)
            })
            .collect()
    }

    #[test]
    fn each_ring_lies_around_its_node_square_to_the_rod() {
        let nodes = arc(7);
        let (p, n) = tube(&nodes, 0.05);
        for (k, node) in nodes.iter().enumerate() {
            let chord = (nodes[(k + 1).min(6)] - nodes[k.saturating_sub(1)]).normalize();
            for side in 0..TUBE_SIDES {
                let i = k * TUBE_SIDES + side;
                let offset = p[i] - *node;
                assert!((offset.length() - 0.05).abs() < 1e-6, "ring {k} radius");
                assert!(offset.dot(chord).abs() < 1e-6, "ring {k} square to the rod");
                assert!((n[i].length() - 1.0).abs() < 1e-5);
                assert!((n[i] - offset / 0.05).length() < 1e-5, "normal points out");
            }
            // The sides are spread evenly: neighbours 60 degrees apart.
            let first = p[k * TUBE_SIDES] - *node;
            let second = p[k * TUBE_SIDES + 1] - *node;
            assert!((first.angle_between(second) - std::f32::consts::FRAC_PI_3).abs() < 1e-4);
        }
    }

    #[test]
    fn the_tube_does_not_twist_along_a_bent_rod() {
        // Around a bend in one plane, the least rotation keeps a ring's
        // first side on the same side of that plane: its out-of-plane part
        // does not change from ring to ring.
        let nodes = arc(9);
        let (p, _) = tube(&nodes, 0.05);
        let z0 = p[0].z - nodes[0].z;
        for (k, node) in nodes.iter().enumerate() {
            let z = p[k * TUBE_SIDES].z - node.z;
            assert!((z - z0).abs() < 1e-5, "ring {k}: {z} against {z0}");
        }
    }

    #[test]
    fn coincident_nodes_give_a_finite_tube() {
        let nodes = [Vec3::ONE, Vec3::ONE, Vec3::ONE, Vec3::new(1.0, 2.0, 1.0)];
        let (p, n) = tube(&nodes, 0.1);
        assert!(p.iter().chain(&n).all(|v| v.is_finite()));
    }

    #[test]
    fn the_indices_join_neighbouring_rings_facing_out() {
        let nodes = arc(5);
        let (p, _) = tube(&nodes, 0.05);
        let mut indices = vec![];
        push_tube_indices(0, nodes.len(), &mut indices);
        assert_eq!(indices.len(), tube_index_count(nodes.len()));
        assert!(indices.iter().all(|&i| (i as usize) < p.len()));
        for t in indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| p[i as usize]);
            // The vertices of a triangle lie on neighbouring rings ...
            let rings: Vec<u32> = t.iter().map(|&i| i / TUBE_SIDES as u32).collect();
            assert!(rings.iter().max().unwrap() - rings.iter().min().unwrap() == 1);
            // ... and its right-handed normal points away from the rod.
            let ring = *rings.iter().min().unwrap() as usize;
            let axis = (nodes[ring] + nodes[ring + 1]) / 2.0;
            let centre = (a + b + c) / 3.0;
            assert!((b - a).cross(c - a).dot(centre - axis) > 0.0);
        }
        // A second tube counts from its own first vertex.
        let mut more = vec![];
        push_tube_indices(30, 3, &mut more);
        assert_eq!(*more.iter().min().unwrap(), 30);
        assert_eq!(*more.iter().max().unwrap(), 30 + 3 * TUBE_SIDES as u32 - 1);
    }

    #[test]
    fn a_sail_gets_its_corners_and_their_normal() {
        let corners = [Vec3::ZERO, Vec3::X * 2.0, Vec3::Y * 3.0];
        let mut p = [[0.0; 3]; 3];
        let mut n = [[0.0; 3]; 3];
        write_sail(corners, &mut p, &mut n);
        assert_eq!(p, [[0.0; 3], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]]);
        assert_eq!(n, [[0.0, 0.0, 1.0]; 3]);
    }
}
