//! The render plugin: settings, shared meshes and materials, gizmo groups,
//! and the order of its systems.

use crate::interpolate::{InterpolatedPosition, interpolate, record_tick};
use crate::{batched, debug, foils, lines, rods, scene, wind_field};
use bevy::app::{RunFixedMainLoop, RunFixedMainLoopSystems};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use bevy::transform::TransformSystems;
use bevy_airtens::{AirtensSystems, Particle};

/// Draws what [`bevy_airtens::AirtensPlugin`] simulates: rods as tube chains
/// that bend with their nodes, cables and tethers as lines coloured by
/// tension, foils as translucent double-sided triangles, a marker on each
/// anchor, a ground grid and a wind arrow (and, when asked, the wind field
/// around the kite), all interpolated between fixed
/// steps; plus a debug gizmo layer ([`PhysicsDebugGizmos`], off by default).
///
/// It spawns no camera and no light: add it to any app with a 3-D renderer
/// (`DefaultPlugins`) and your own scene.
pub struct AirtensRenderPlugin {
    schedule: Interned<dyn ScheduleLabel>,
}

impl Default for AirtensRenderPlugin {
    fn default() -> Self {
        AirtensRenderPlugin::in_schedule(FixedUpdate)
    }
}

impl AirtensRenderPlugin {
    /// For a simulation that runs in `schedule` (the one given to
    /// [`bevy_airtens::AirtensPlugin::in_schedule`]; `FixedUpdate` by default).
    pub fn in_schedule(schedule: impl ScheduleLabel) -> Self {
        AirtensRenderPlugin {
            schedule: schedule.intern(),
        }
    }
}

/// The render plugin's system sets, in `PostUpdate` before transform
/// propagation, chained: spawn visuals for new elements, move them, draw
/// the gizmo lines.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AirtensRenderSystems {
    /// Visual entities for newly added rods, foils and anchors.
    Spawn,
    /// Visuals moved to the drawn positions.
    Sync,
    /// Cables, tethers, grid, wind and the debug layer.
    Draw,
}

/// What is drawn and how. Change it at any time.
#[derive(Resource, Reflect, Clone, Debug, PartialEq)]
#[reflect(Resource)]
pub struct RenderSettings {
    /// Draw rods.
    pub rods: bool,
    /// Draw cables.
    pub cables: bool,
    /// Draw tethers.
    pub tethers: bool,
    /// Draw foils.
    pub foils: bool,
    /// Draw anchor markers.
    pub anchors: bool,
    /// Draw the ground grid.
    pub grid: bool,
    /// Draw the wind arrow.
    pub wind_indicator: bool,
    /// Drawn radius of rods, m.
    pub rod_radius: f32,
    /// Cable tension drawn at the top of the colour scale, N.
    pub cable_scale: f64,
    /// Tether tension drawn at the top of the colour scale, N.
    pub tether_scale: f64,
    /// Side of the ground grid, m.
    pub grid_size: f32,
    /// Spacing of the grid lines, m.
    pub grid_spacing: f32,
    /// Grid colour.
    pub grid_colour: Color,
    /// Wind arrow colour.
    pub wind_colour: Color,
    /// Wind arrow length per m/s of wind, m.
    pub wind_arrow_scale: f32,
    /// Debug layer: force arrow length per newton, m.
    pub force_arrow_scale: f32,
    /// Draw the wind field around the kites (arrows on a grid).
    pub wind_field: bool,
    /// Wind field: grid points along x, y and z.
    pub wind_field_points: UVec3,
    /// Wind field: spacing of the grid points, m.
    pub wind_field_spacing: f32,
    /// Wind field: arrow length per m/s of wind, m.
    pub wind_field_arrow_scale: f32,
    /// With more kites than this, rods and sails are drawn batched
    /// ([`crate::DrawStyle::Batched`]): one mesh for every rod and one for
    /// every sail, instead of an entity per rod segment, node and sail.
    /// `0` always batches, `usize::MAX` never does.
    pub batch_above_kites: usize,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            rods: true,
            cables: true,
            tethers: true,
            foils: true,
            anchors: true,
            grid: true,
            wind_indicator: true,
            rod_radius: 0.04,
            cable_scale: 200.0,
            tether_scale: 400.0,
            grid_size: 200.0,
            grid_spacing: 5.0,
            grid_colour: Color::srgba(1.0, 1.0, 1.0, 0.25),
            wind_colour: Color::srgb(0.3, 0.9, 1.0),
            wind_arrow_scale: 1.0,
            force_arrow_scale: 0.02,
            wind_field: false,
            wind_field_points: UVec3::new(5, 4, 5),
            wind_field_spacing: 2.0,
            wind_field_arrow_scale: 0.25,
            batch_above_kites: 32,
        }
    }
}

/// Gizmo group of the always-on lines: cables, tethers, grid, wind.
#[derive(Default, Reflect, GizmoConfigGroup)]
pub struct AirtensGizmos;

/// Gizmo group of the debug layer (off by default): aero forces at the
/// centres of pressure, foil normals, particle nodes.
#[derive(Default, Reflect, GizmoConfigGroup)]
pub struct PhysicsDebugGizmos;

/// The rods' colour.
pub(crate) const ROD_COLOUR: Color = Color::srgb(0.12, 0.12, 0.14);

/// Meshes and materials shared by all visuals.
#[derive(Resource, Reflect, Clone, Debug)]
#[reflect(Resource)]
pub struct RenderAssets {
    /// Unit cylinder (radius 1, height 1, along Y) for rod segments.
    pub tube: Handle<Mesh>,
    /// Unit ball for rod nodes.
    pub ball: Handle<Mesh>,
    /// Anchor marker mesh.
    pub anchor: Handle<Mesh>,
    /// Rod material.
    pub rod: Handle<StandardMaterial>,
    /// Batched rods' material: white, coloured by the mesh's vertex colours
    /// (the rod colour, or a rod's warning colour).
    pub batched_rod: Handle<StandardMaterial>,
    /// Rod material near failure and past it
    /// ([`crate::MemberWarning`]).
    pub rod_warnings: [Handle<StandardMaterial>; 2],
    /// Foil material: translucent, double-sided.
    pub foil: Handle<StandardMaterial>,
    /// Anchor marker material.
    pub anchor_material: Handle<StandardMaterial>,
}

impl FromWorld for RenderAssets {
    fn from_world(world: &mut World) -> Self {
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        let tube = meshes.add(Cylinder::new(1.0, 1.0).mesh().resolution(10));
        let ball = meshes.add(Sphere::new(1.0).mesh().uv(10, 6));
        let anchor = meshes.add(Cuboid::new(0.4, 0.2, 0.4));
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let rod = materials.add(StandardMaterial {
            base_color: ROD_COLOUR,
            perceptual_roughness: 0.4,
            metallic: 0.2,
            ..default()
        });
        let batched_rod = materials.add(StandardMaterial {
            base_color: Color::WHITE,
            perceptual_roughness: 0.4,
            metallic: 0.2,
            ..default()
        });
        let rod_warnings = [crate::MemberWarning::Near, crate::MemberWarning::Past].map(|w| {
            materials.add(StandardMaterial {
                base_color: w.colour(),
                emissive: w.colour().to_linear() * 0.5,
                ..default()
            })
        });
        let foil = materials.add(StandardMaterial {
            base_color: Color::srgba(1.0, 0.42, 0.1, 0.7),
            alpha_mode: AlphaMode::Blend,
            double_sided: true,
            cull_mode: None,
            perceptual_roughness: 0.9,
            ..default()
        });
        let anchor_material = materials.add(StandardMaterial {
            base_color: Color::srgb(0.85, 0.75, 0.2),
            ..default()
        });
        RenderAssets {
            tube,
            ball,
            anchor,
            rod,
            batched_rod,
            rod_warnings,
            foil,
            anchor_material,
        }
    }
}

impl Plugin for AirtensRenderPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<RenderSettings>()
            .init_resource::<crate::MemberWarnings>()
            .register_type::<crate::MemberWarnings>()
            .init_resource::<crate::ModeViewer>()
            .register_type::<RenderSettings>()
            .register_type::<crate::ModeViewer>()
            .register_type::<RenderAssets>()
            .register_type::<InterpolatedPosition>()
            .register_type::<crate::VisualOf>()
            .register_type::<crate::Visuals>()
            .register_type::<crate::RodSegmentVisual>()
            .register_type::<crate::RodNodeVisual>()
            .register_type::<crate::FoilVisual>()
            .register_type::<crate::AnchorVisual>()
            .init_resource::<crate::DrawStyle>()
            .init_resource::<crate::BatchedLayout>()
            .register_type::<crate::DrawStyle>()
            .register_type::<crate::BatchedLayout>()
            .register_type::<crate::BatchedMesh>()
            .register_required_components::<Particle, InterpolatedPosition>()
            .init_gizmo_group::<AirtensGizmos>()
            .init_gizmo_group::<PhysicsDebugGizmos>()
            .add_systems(self.schedule, record_tick.after(AirtensSystems::Writeback))
            .add_systems(
                RunFixedMainLoop,
                interpolate.in_set(RunFixedMainLoopSystems::AfterFixedMainLoop),
            )
            .configure_sets(
                PostUpdate,
                (
                    AirtensRenderSystems::Spawn,
                    AirtensRenderSystems::Sync,
                    AirtensRenderSystems::Draw,
                )
                    .chain()
                    .before(TransformSystems::Propagate),
            )
            .add_systems(
                PostUpdate,
                (
                    crate::mode_viewer::open_or_close,
                    crate::mode_viewer::animate,
                )
                    .chain()
                    .before(AirtensRenderSystems::Spawn),
            )
            .add_systems(
                PostUpdate,
                (
                    batched::choose_draw_style.before(AirtensRenderSystems::Spawn),
                    (
                        (rods::spawn_rod_visuals, foils::spawn_foil_visuals)
                            .run_if(batched::by_entities),
                        batched::despawn_element_visuals.run_if(batched::batched),
                        scene::spawn_anchor_visuals,
                    )
                        .in_set(AirtensRenderSystems::Spawn),
                    crate::margins::find_members_near_failure
                        .before(AirtensRenderSystems::Sync)
                        .after(AirtensRenderSystems::Spawn),
                    (
                        (rods::sync_rod_visuals, foils::sync_foil_visuals)
                            .run_if(batched::by_entities),
                        batched::hide_batched_meshes.run_if(batched::by_entities),
                        batched::prepare_batched_drawing.run_if(batched::batched),
                        scene::sync_anchor_visuals,
                    )
                        .in_set(AirtensRenderSystems::Sync),
                    (
                        lines::draw_cables.run_if(batched::by_entities),
                        batched::draw_batched_cables.run_if(batched::batched),
                        lines::draw_tethers,
                        scene::draw_ground_grid,
                        scene::draw_wind_indicator,
                        wind_field::draw_wind_field,
                        debug::draw_debug_layer,
                    )
                        .in_set(AirtensRenderSystems::Draw),
                ),
            );
    }

    fn finish(&self, app: &mut App) {
        app.init_resource::<RenderAssets>();
        let mut store = app.world_mut().resource_mut::<GizmoConfigStore>();
        let (lines, _) = store.config_mut::<AirtensGizmos>();
        lines.line.width = 2.5;
        let (debug, _) = store.config_mut::<PhysicsDebugGizmos>();
        debug.enabled = false;
        debug.line.width = 1.5;
    }
}
