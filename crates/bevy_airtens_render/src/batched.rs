//! Batched drawing for crowds of kites. With more kites than
//! [`RenderSettings::batch_above_kites`], every rod is a tube in one shared
//! mesh and every sail a triangle in another, refilled each frame from the
//! drawn positions: two entities and two draws for the whole crowd, instead
//! of an entity per rod segment, rod node and sail. Cables and tethers are
//! gizmo lines in both styles, which Bevy draws as one batch; batched, a
//! cable's ends are found once per layout among the drawn rod nodes.

use crate::attach::nodes_at;
use crate::batched_geometry::{
    push_tube_indices, tube_index_count, tube_vertex_count, write_sail, write_tube,
};
use crate::foils::FoilVisual;
use crate::interpolate::InterpolatedPosition;
use crate::margins::{MemberWarning, MemberWarnings};
use crate::plugin::{AirtensGizmos, RenderAssets, RenderSettings};
use crate::rods::{RodNodeVisual, RodSegmentVisual};
use crate::tension::tension_colour;
use bevy::asset::RenderAssetUsages;
use bevy::camera::visibility::NoFrustumCulling;
use bevy::mesh::{Indices, PrimitiveTopology, VertexAttributeValues};
use bevy::platform::collections::HashMap;
use bevy::prelude::*;
use bevy_airtens::{Attachment, Cable, Foil, Kite, Rod};

/// How rods and sails are drawn now. The render plugin chooses it every
/// frame from the number of kites and [`RenderSettings::batch_above_kites`];
/// read it to know which visuals exist.
#[derive(Resource, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Resource)]
pub enum DrawStyle {
    /// An entity per rod segment ([`RodSegmentVisual`]), rod node
    /// ([`RodNodeVisual`]) and sail ([`FoilVisual`]).
    #[default]
    Entities,
    /// Two entities ([`BatchedMesh`]) draw every rod and every sail.
    Batched,
}

/// Marks the entity whose mesh draws every rod, or every sail, when drawing
/// is batched ([`DrawStyle::Batched`]).
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Component)]
pub enum BatchedMesh {
    /// Every rod, a tube along its nodes, coloured by its warning.
    Rods,
    /// Every sail, a flat triangle.
    Sails,
}

/// What batched drawing draws now: the rods in order with their node
/// counts, the foils and the cables in order, where each sail's corners and
/// each cable's ends are drawn from, and the two drawing entities.
#[derive(Resource, Reflect, Default, Debug)]
#[reflect(Resource)]
pub struct BatchedLayout {
    /// Each rod drawn and its number of nodes; its tube follows the tubes
    /// of the rods before it, and its nodes the nodes before them in the
    /// frame's list of drawn nodes.
    pub rods: Vec<(Entity, usize)>,
    /// Each foil drawn, one triangle each, in this order.
    pub foils: Vec<Entity>,
    /// Each cable drawn, in this order.
    pub cables: Vec<Entity>,
    /// Each sail's corners, resolved once per layout.
    corners: Vec<[Corner; 3]>,
    /// Each cable's ends, resolved once per layout.
    cable_ends: Vec<[Corner; 2]>,
    /// This frame's drawn positions of every laid-out rod's nodes, in order.
    drawn: Vec<Vec3>,
    /// The warning each rod's colours were last written for
    /// ([`UNWRITTEN`] after a layout).
    rod_warnings: Vec<u8>,
    /// The rods' entity and mesh, once made.
    rod_mesh: Option<(Entity, Handle<Mesh>)>,
    /// The sails' entity and mesh, once made.
    sail_mesh: Option<(Entity, Handle<Mesh>)>,
}

impl BatchedLayout {
    /// Forgets the rods, foils and cables, so the next batched frame lays
    /// them out afresh (what came and went in between is not tracked).
    fn forget(&mut self) {
        self.rods.clear();
        self.foils.clear();
        self.cables.clear();
        self.corners.clear();
        self.cable_ends.clear();
    }

    /// Each laid-out cable that is still there, with its ends' drawn
    /// positions this frame and its tension (what the batched drawing draws
    /// as lines; public so that it can be timed without a renderer).
    pub fn cable_lines<'a>(
        &'a self,
        cables: &'a Query<&Cable>,
        positions: &'a Query<&InterpolatedPosition>,
    ) -> impl Iterator<Item = (Entity, Vec3, Vec3, f64)> + 'a {
        self.cables
            .iter()
            .zip(&self.cable_ends)
            .filter_map(move |(&entity, [a, b])| {
                let tension = cables.get(entity).ok()?.tension;
                let at = |c: &Corner| c.at(&self.drawn, positions);
                Some((entity, at(a)?, at(b)?, tension))
            })
    }
}

/// Where a sail's corner or a cable's end is drawn: between two of the
/// frame's drawn rod nodes (by their place in the list), at a particle that
/// is no rod node, or nowhere (what it names is gone: the sail collapses to
/// a point, the cable is not drawn).
#[derive(Reflect, Clone, Copy, Debug, PartialEq)]
enum Corner {
    /// `(1 - w) a + w b` of the drawn nodes.
    Nodes { a: usize, b: usize, w: f32 },
    /// A particle looked up each frame.
    Particle(Entity),
    /// Not drawn.
    Missing,
}

impl Corner {
    /// Where it is drawn this frame, from the frame's drawn rod nodes (or
    /// its particle's drawn position).
    fn at(&self, drawn: &[Vec3], positions: &Query<&InterpolatedPosition>) -> Option<Vec3> {
        match *self {
            Corner::Nodes { a, b, w } => Some(drawn.get(a)?.lerp(*drawn.get(b)?, w)),
            Corner::Particle(p) => positions.get(p).ok().map(|p| p.drawn),
            Corner::Missing => None,
        }
    }
}

/// A rod whose colours are not written since the layout.
const UNWRITTEN: u8 = u8::MAX;

/// Whether drawing is batched now (a run condition).
pub(crate) fn batched(style: Res<DrawStyle>) -> bool {
    *style == DrawStyle::Batched
}

/// Whether drawing is by entities now (a run condition).
pub(crate) fn by_entities(style: Res<DrawStyle>) -> bool {
    *style == DrawStyle::Entities
}

/// Chooses the style from the number of kites.
pub(crate) fn choose_draw_style(
    settings: Res<RenderSettings>,
    kites: Query<(), With<Kite>>,
    mut style: ResMut<DrawStyle>,
) {
    let wanted = if kites.iter().len() > settings.batch_above_kites {
        DrawStyle::Batched
    } else {
        DrawStyle::Entities
    };
    style.set_if_neq(wanted);
}

/// The per-element visuals of rods and sails.
type ElementVisuals = Or<(
    With<RodSegmentVisual>,
    With<RodNodeVisual>,
    With<FoilVisual>,
)>;

/// Once drawing is batched, the per-element visuals of rods and sails go
/// (they come back, spawned afresh, if it returns to entities).
pub(crate) fn despawn_element_visuals(
    mut commands: Commands,
    visuals: Query<Entity, ElementVisuals>,
) {
    for visual in &visuals {
        commands.entity(visual).despawn();
    }
}

/// Hides the batched meshes while drawing is by entities, and forgets their
/// layout.
pub(crate) fn hide_batched_meshes(
    mut layout: ResMut<BatchedLayout>,
    mut meshes: Query<&mut Visibility, With<BatchedMesh>>,
) {
    if !(layout.rods.is_empty() && layout.foils.is_empty() && layout.cables.is_empty()) {
        layout.forget();
    }
    for mut visibility in &mut meshes {
        visibility.set_if_neq(Visibility::Hidden);
    }
}

/// A mesh with one degenerate triangle (never empty), kept in the main
/// world so it can be refilled every frame; with vertex colours or not.
fn empty_mesh(colours: bool) -> Mesh {
    let mut mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    );
    size_mesh(&mut mesh, 0, vec![], colours).put_back(&mut mesh);
    mesh
}

/// The per-frame draw preparation of batched drawing (in
/// [`crate::AirtensRenderSystems::Sync`] while [`DrawStyle::Batched`]):
/// makes the two drawing entities once; lays the meshes and the cables out
/// again when rods, foils or cables came or went; then writes every tube's
/// rings (in runs of rods on Bevy's compute task pool) and every sail's
/// corners at their drawn positions, and a rod's colours when its warning
/// changed. Public so that it can be run and timed without a renderer.
#[allow(clippy::too_many_arguments)]
pub fn prepare_batched_drawing(
    mut commands: Commands,
    settings: Res<RenderSettings>,
    assets: Res<RenderAssets>,
    warnings: Res<MemberWarnings>,
    mut layout: ResMut<BatchedLayout>,
    mut meshes: ResMut<Assets<Mesh>>,
    rods: Query<(Entity, &'static Rod)>,
    foils: Query<(Entity, &Foil)>,
    cables: Query<(Entity, &Cable)>,
    positions: Query<&'static InterpolatedPosition>,
    mut removed: (
        RemovedComponents<Rod>,
        RemovedComponents<Foil>,
        RemovedComponents<Cable>,
    ),
    mut visibility: Query<&mut Visibility, With<BatchedMesh>>,
) {
    let layout = &mut *layout;
    let mut spawn = |kind: BatchedMesh, material: &Handle<StandardMaterial>| {
        let mesh = meshes.add(empty_mesh(kind == BatchedMesh::Rods));
        let entity = commands
            .spawn((
                Name::new(match kind {
                    BatchedMesh::Rods => "batched rods",
                    BatchedMesh::Sails => "batched sails",
                }),
                kind,
                Mesh3d(mesh.clone()),
                MeshMaterial3d(material.clone()),
                Transform::IDENTITY,
                // One mesh spans the whole crowd: no box to cull it by.
                NoFrustumCulling,
            ))
            .id();
        (entity, mesh)
    };
    let (rod_entity, rod_mesh) = layout
        .rod_mesh
        .get_or_insert_with(|| spawn(BatchedMesh::Rods, &assets.batched_rod))
        .clone();
    let (sail_entity, sail_mesh) = layout
        .sail_mesh
        .get_or_insert_with(|| spawn(BatchedMesh::Sails, &assets.foil))
        .clone();

    // The drawn nodes of every laid-out rod, in order. Lay out again when
    // the rods, foils or cables are not those laid out: another count, one
    // removed, or (found while gathering) a rod gone or with another number
    // of nodes.
    let gone = removed.0.read().count() + removed.1.read().count() + removed.2.read().count();
    let mut drawn = std::mem::take(&mut layout.drawn);
    let mut fresh = gone > 0
        || rods.iter().len() != layout.rods.len()
        || foils.iter().len() != layout.foils.len()
        || cables.iter().len() != layout.cables.len();
    let parts = TubeParts {
        rods: &rods,
        positions: &positions,
        warnings: &warnings,
        radius: settings.rod_radius,
    };
    if let Some(mut mesh) = meshes.get_mut(&rod_mesh) {
        let mut buffers = MeshBuffers::take(&mut mesh);
        if fresh || buffers.positions.len() != kept_vertices(tube_vertices(&layout.rods)) {
            fresh = true;
        } else {
            fresh = !parts.fill(
                &layout.rods,
                &mut layout.rod_warnings,
                &mut drawn,
                &mut buffers,
            );
        }
        if fresh {
            lay_out(layout, &rods, &foils, &cables);
            buffers = size_rod_mesh(&mut mesh, &layout.rods);
            layout.rod_warnings = vec![UNWRITTEN; layout.rods.len()];
            parts.fill(
                &layout.rods,
                &mut layout.rod_warnings,
                &mut drawn,
                &mut buffers,
            );
        }
        buffers.put_back(&mut mesh);
    }
    if let Some(mut mesh) = meshes.get_mut(&sail_mesh) {
        let mut buffers = MeshBuffers::take(&mut mesh);
        if fresh || buffers.positions.len() != kept_vertices(3 * layout.foils.len()) {
            buffers = size_sail_mesh(&mut mesh, layout.foils.len());
        }
        write_sails(&layout.corners, &drawn, &positions, &mut buffers);
        buffers.put_back(&mut mesh);
    }
    layout.drawn = drawn;

    let shown = |on: bool| {
        if on {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        }
    };
    if let Ok(mut v) = visibility.get_mut(rod_entity) {
        v.set_if_neq(shown(settings.rods && !layout.rods.is_empty()));
    }
    if let Ok(mut v) = visibility.get_mut(sail_entity) {
        v.set_if_neq(shown(settings.foils && !layout.foils.is_empty()));
    }
}

/// Lists the rods, foils and cables now, and resolves each sail's corners
/// and each cable's ends to the drawn nodes they lie between.
fn lay_out(
    layout: &mut BatchedLayout,
    rods: &Query<(Entity, &Rod)>,
    foils: &Query<(Entity, &Foil)>,
    cables: &Query<(Entity, &Cable)>,
) {
    layout.rods = rods.iter().map(|(e, r)| (e, r.nodes.len())).collect();
    layout.foils = foils.iter().map(|(e, _)| e).collect();
    layout.cables = cables.iter().map(|(e, _)| e).collect();
    // Each rod's first place in the list of drawn nodes, and each node's.
    let mut first_node = HashMap::with_capacity(layout.rods.len());
    let mut node_place = HashMap::new();
    let mut place = 0;
    for &(rod, count) in &layout.rods {
        first_node.insert(rod, place);
        if let Ok((_, r)) = rods.get(rod) {
            for (k, &node) in r.nodes.iter().enumerate() {
                node_place.insert(node, place + k);
            }
        }
        place += count;
    }
    let corner = |attachment: &Attachment| match *attachment {
        Attachment::Particle(p) => node_place
            .get(&p)
            .map_or(Corner::Particle(p), |&a| Corner::Nodes { a, b: a, w: 0.0 }),
        Attachment::OnRod { rod, fraction } => {
            let (Ok((_, r)), Some(&first)) = (rods.get(rod), first_node.get(&rod)) else {
                return Corner::Missing;
            };
            nodes_at(r, fraction).map_or(Corner::Missing, |(i, j, w)| Corner::Nodes {
                a: first + i,
                b: first + j,
                w,
            })
        }
    };
    layout.corners = layout
        .foils
        .iter()
        .map(|&foil| {
            foils.get(foil).map_or([Corner::Missing; 3], |(_, f)| {
                f.corners.each_ref().map(&corner)
            })
        })
        .collect();
    layout.cable_ends = cables
        .iter()
        .map(|(_, c)| [corner(&c.a), corner(&c.b)])
        .collect();
}

/// Draws every laid-out cable as a line between its ends' drawn positions,
/// coloured by tension on [`RenderSettings::cable_scale`] or by its warning
/// (the batched style's cables: no attachment looked up).
pub(crate) fn draw_batched_cables(
    settings: Res<RenderSettings>,
    mut gizmos: Gizmos<AirtensGizmos>,
    warnings: Res<MemberWarnings>,
    layout: Res<BatchedLayout>,
    cables: Query<&Cable>,
    positions: Query<&InterpolatedPosition>,
) {
    if !settings.cables {
        return;
    }
    for (entity, a, b, tension) in layout.cable_lines(&cables, &positions) {
        let colour = warnings.0.get(&entity).map_or_else(
            || tension_colour(tension, settings.cable_scale),
            |w| w.colour(),
        );
        gizmos.line(a, b, colour);
    }
}

/// Rods one task of the batched preparation takes at once; with more rods
/// than this the tasks run on Bevy's compute task pool.
const RODS_PER_TASK: usize = 512;

/// What the rods' tubes are filled from: the rods, the drawn positions,
/// the warnings, the drawn radius.
struct TubeParts<'a, 'w, 's> {
    rods: &'a Query<'w, 's, (Entity, &'static Rod)>,
    positions: &'a Query<'w, 's, &'static InterpolatedPosition>,
    warnings: &'a MemberWarnings,
    radius: f32,
}

/// A run of laid-out rods and the parts of the buffers that are theirs.
struct TubeRun<'a> {
    rods: &'a [(Entity, usize)],
    written: &'a mut [u8],
    drawn: &'a mut [Vec3],
    out: TubeBuffers<'a>,
}

/// Where tubes are written: positions, normals and colours.
struct TubeBuffers<'a> {
    positions: &'a mut [[f32; 3]],
    normals: &'a mut [[f32; 3]],
    colours: &'a mut [[f32; 4]],
}

impl TubeParts<'_, '_, '_> {
    /// Gathers the drawn positions of every laid-out rod's nodes into
    /// `drawn`, in order (a node not drawn yet at the origin), and writes
    /// each rod's tube and, where its warning changed, its colours; runs of
    /// [`RODS_PER_TASK`] rods on the compute task pool when there are
    /// several. `false` if a rod is gone or has another number of nodes than
    /// laid out.
    fn fill(
        &self,
        laid_out: &[(Entity, usize)],
        written: &mut [u8],
        drawn: &mut Vec<Vec3>,
        buffers: &mut MeshBuffers,
    ) -> bool {
        drawn.clear();
        drawn.resize(laid_out.iter().map(|&(_, n)| n).sum(), Vec3::ZERO);
        let mut runs = Vec::with_capacity(laid_out.len().div_ceil(RODS_PER_TASK));
        let (mut written, mut drawn) = (written, &mut drawn[..]);
        let (mut positions, mut normals, mut colours) = (
            &mut buffers.positions[..],
            &mut buffers.normals[..],
            &mut buffers.colours[..],
        );
        for rods in laid_out.chunks(RODS_PER_TASK) {
            let nodes: usize = rods.iter().map(|&(_, n)| n).sum();
            let vertices = tube_vertex_count(nodes);
            let (w, rest) = std::mem::take(&mut written).split_at_mut(rods.len());
            written = rest;
            let (d, rest) = std::mem::take(&mut drawn).split_at_mut(nodes);
            drawn = rest;
            let (p, rest) = std::mem::take(&mut positions).split_at_mut(vertices);
            positions = rest;
            let (n, rest) = std::mem::take(&mut normals).split_at_mut(vertices);
            normals = rest;
            let (c, rest) = std::mem::take(&mut colours).split_at_mut(vertices);
            colours = rest;
            runs.push(TubeRun {
                rods,
                written: w,
                drawn: d,
                out: TubeBuffers {
                    positions: p,
                    normals: n,
                    colours: c,
                },
            });
        }
        let fill = |run: TubeRun| self.fill_run(run);
        match bevy::tasks::ComputeTaskPool::try_get().map(|_| bevy_airtens::work_pool()) {
            Some(pool) if runs.len() > 1 => {
                let fill = &fill;
                pool.scope(|scope| {
                    for run in runs {
                        scope.spawn(async move { fill(run) });
                    }
                })
                .into_iter()
                .all(|ok| ok)
            }
            _ => runs.into_iter().all(fill),
        }
    }

    /// [`TubeParts::fill`] for one run of rods.
    fn fill_run(&self, run: TubeRun) -> bool {
        let mut node = 0;
        for &(rod, count) in run.rods {
            match self.rods.get(rod) {
                Ok((_, r)) if r.nodes.len() == count => {
                    for (slot, &n) in run.drawn[node..node + count].iter_mut().zip(&r.nodes) {
                        *slot = self.positions.get(n).map_or(Vec3::ZERO, |p| p.drawn);
                    }
                }
                _ => return false,
            }
            node += count;
        }
        write_tubes(
            run.rods,
            run.written,
            run.drawn,
            self.warnings,
            self.radius,
            run.out,
        );
        true
    }
}

/// Vertices of the tubes of `rods`.
fn tube_vertices(rods: &[(Entity, usize)]) -> usize {
    rods.iter().map(|&(_, n)| tube_vertex_count(n)).sum()
}

/// The vertices a batched mesh holds for `vertices` drawn ones: at least
/// one triangle's, so that it is never empty.
fn kept_vertices(vertices: usize) -> usize {
    vertices.max(3)
}

/// Writes each of `rods`' tube around its drawn nodes (`drawn`, rod after
/// rod), and its colours where its warning is not the one `written` says.
fn write_tubes(
    rods: &[(Entity, usize)],
    written: &mut [u8],
    drawn: &[Vec3],
    warnings: &MemberWarnings,
    radius: f32,
    buffers: TubeBuffers,
) {
    let (mut node, mut vertex) = (0, 0);
    for (k, &(rod, count)) in rods.iter().enumerate() {
        let span = vertex..vertex + tube_vertex_count(count);
        write_tube(
            &drawn[node..node + count],
            radius,
            &mut buffers.positions[span.clone()],
            &mut buffers.normals[span.clone()],
        );
        let warning = warnings.0.get(&rod).copied();
        let code = warning.map_or(0, |w| w as u8 + 1);
        if written[k] != code {
            let colour = warning.map_or(crate::plugin::ROD_COLOUR, MemberWarning::colour);
            buffers.colours[span.clone()].fill(LinearRgba::from(colour).to_f32_array());
            written[k] = code;
        }
        node += count;
        vertex = span.end;
    }
}

/// Writes every sail at its corners (a sail with a corner not drawn
/// collapses to a point).
fn write_sails(
    corners: &[[Corner; 3]],
    drawn: &[Vec3],
    positions: &Query<&InterpolatedPosition>,
    buffers: &mut MeshBuffers,
) {
    let at = |corner: &Corner| corner.at(drawn, positions);
    for (k, sail) in corners.iter().enumerate() {
        let span = 3 * k..3 * k + 3;
        match sail.each_ref().map(&at) {
            [Some(a), Some(b), Some(c)] => write_sail(
                [a, b, c],
                &mut buffers.positions[span.clone()],
                &mut buffers.normals[span],
            ),
            _ => buffers.positions[span].fill([0.0; 3]),
        }
    }
}

/// A mesh's positions, normals and colours, taken out to be written in
/// place and put back (the vectors keep their memory from frame to frame).
struct MeshBuffers {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    colours: Vec<[f32; 4]>,
}

impl MeshBuffers {
    /// Takes the attributes out of `mesh` (empty ones if it has none).
    fn take(mesh: &mut Mesh) -> MeshBuffers {
        let three = |values| match values {
            Some(VertexAttributeValues::Float32x3(v)) => v,
            _ => vec![],
        };
        let positions = three(mesh.remove_attribute(Mesh::ATTRIBUTE_POSITION));
        let normals = three(mesh.remove_attribute(Mesh::ATTRIBUTE_NORMAL));
        let colours = match mesh.remove_attribute(Mesh::ATTRIBUTE_COLOR) {
            Some(VertexAttributeValues::Float32x4(v)) => v,
            _ => vec![],
        };
        MeshBuffers {
            positions,
            normals,
            colours,
        }
    }

    /// Buffers of `vertices` zeroed vertices.
    fn zeroed(vertices: usize) -> MeshBuffers {
        MeshBuffers {
            positions: vec![[0.0; 3]; vertices],
            normals: vec![[0.0, 1.0, 0.0]; vertices],
            colours: vec![[1.0; 4]; vertices],
        }
    }

    /// Puts the attributes back into `mesh` (colours only if there are as
    /// many as vertices: the sails have none).
    fn put_back(self, mesh: &mut Mesh) {
        let with_colours = self.colours.len() == self.positions.len();
        mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, self.positions);
        mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, self.normals);
        if with_colours {
            mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, self.colours);
        }
    }
}

/// Sizes the rods' mesh for `rods` (entity, nodes) and writes its triangles:
/// one tube per rod, each after the one before. A mesh with no rod keeps one
/// degenerate triangle, so it is never empty. Returns its zeroed buffers.
fn size_rod_mesh(mesh: &mut Mesh, rods: &[(Entity, usize)]) -> MeshBuffers {
    let vertices = tube_vertices(rods);
    let mut indices = Vec::with_capacity(rods.iter().map(|&(_, n)| tube_index_count(n)).sum());
    let mut first = 0;
    for &(_, n) in rods {
        push_tube_indices(first as u32, n, &mut indices);
        first += tube_vertex_count(n);
    }
    size_mesh(mesh, vertices, indices, true)
}

/// Sizes the sails' mesh for `sails` triangles; returns its zeroed buffers.
fn size_sail_mesh(mesh: &mut Mesh, sails: usize) -> MeshBuffers {
    size_mesh(mesh, 3 * sails, (0..3 * sails as u32).collect(), false)
}

/// Gives `mesh` `indices` (one degenerate triangle if none) and returns
/// zeroed buffers of `vertices` (at least 3), with colours or not.
fn size_mesh(
    mesh: &mut Mesh,
    vertices: usize,
    mut indices: Vec<u32>,
    colours: bool,
) -> MeshBuffers {
    let mut buffers = MeshBuffers::zeroed(kept_vertices(vertices));
    if !colours {
        buffers.colours.clear();
    }
    if indices.is_empty() {
        indices = vec![0, 1, 2];
    }
    mesh.insert_indices(Indices::U32(indices));
    buffers
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batched_geometry::TUBE_SIDES;

    fn colour_of(buffers: &MeshBuffers, vertex: usize) -> LinearRgba {
        LinearRgba::from_f32_array(buffers.colours[vertex])
    }

    #[test]
    fn a_rods_tube_takes_its_warning_colour_and_gives_it_back() {
        let (a, b) = (
            Entity::from_raw_u32(1).unwrap(),
            Entity::from_raw_u32(2).unwrap(),
        );
        let rods = [(a, 3), (b, 4)];
        let mut written = [UNWRITTEN; 2];
        let drawn: Vec<Vec3> = (0..7).map(|k| Vec3::new(k as f32, 0.0, 0.0)).collect();
        let mut buffers = MeshBuffers::zeroed(tube_vertices(&rods));
        let mut write = |warnings: &MemberWarnings, buffers: &mut MeshBuffers| {
            let out = TubeBuffers {
                positions: &mut buffers.positions,
                normals: &mut buffers.normals,
                colours: &mut buffers.colours,
            };
            write_tubes(&rods, &mut written, &drawn, warnings, 0.1, out);
        };
        let mut warnings = MemberWarnings::default();
        warnings.0.insert(b, MemberWarning::Near);
        write(&warnings, &mut buffers);
        let rod = LinearRgba::from(crate::plugin::ROD_COLOUR);
        let near = LinearRgba::from(MemberWarning::Near.colour());
        let past = LinearRgba::from(MemberWarning::Past.colour());
        let (first_of_b, end) = (tube_vertex_count(3), tube_vertex_count(7));
        assert!((0..first_of_b).all(|v| colour_of(&buffers, v) == rod));
        assert!((first_of_b..end).all(|v| colour_of(&buffers, v) == near));
        // The second rod's rings sit around its own nodes (3 to 6).
        let ring = &buffers.positions[first_of_b..first_of_b + TUBE_SIDES];
        let centre = ring.iter().map(|&p| Vec3::from_array(p)).sum::<Vec3>() / TUBE_SIDES as f32;
        assert!((centre - drawn[3]).length() < 1e-6);
        // Past its limit, then no warning: rewritten each time.
        warnings.0.insert(b, MemberWarning::Past);
        write(&warnings, &mut buffers);
        assert!((first_of_b..end).all(|v| colour_of(&buffers, v) == past));
        warnings.0.clear();
        write(&warnings, &mut buffers);
        assert!((0..end).all(|v| colour_of(&buffers, v) == rod));
    }
}
