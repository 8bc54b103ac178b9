//! # bevy_airtens_render
//!
//! Draws what [`bevy_airtens`] simulates, in any Bevy app with a 3-D
//! renderer: add [`AirtensRenderPlugin`] beside [`bevy_airtens::AirtensPlugin`]
//! and your own camera and lights.
//!
//! - Rods: a tube per segment and a ball per node, following the nodes.
//! - Crowds: with more kites than [`RenderSettings::batch_above_kites`],
//!   every rod and every sail is drawn from one shared mesh each
//!   ([`DrawStyle::Batched`]), refilled each frame.
//! - Cables and tethers: lines coloured by tension ([`tension_colour`]).
//! - Foils: translucent double-sided triangles.
//! - Scenery: anchor markers, a ground grid, a wind arrow.
//! - The wind field around the kites, on a grid of arrows
//!   ([`RenderSettings::wind_field`], off by default).
//! - Motion is interpolated between fixed steps ([`InterpolatedPosition`]).
//! - A debug gizmo layer ([`PhysicsDebugGizmos`]): aero force at each centre
//!   of pressure, foil normals, particle nodes.
//! - [`KiteCameraPlugin`]: an orbit camera that follows a kite, or the
//!   flyer's view from the anchor, on cameras you mark [`KiteCamera`].
//! - [`ModeViewer`]: a kite's least-damped flight mode from the stability
//!   analysis, animated on the kite at its trim, with its frequency and
//!   damping (the physics pauses while it shows).
//! - Feature `panel`: `KitePanelPlugin`, an egui panel with the wind, speed,
//!   size and steering controls, live plots, crash indicator and rates.

#![warn(missing_docs)]

mod attach;
mod batched;
mod batched_geometry;
mod camera;
mod debug;
mod foils;
mod interpolate;
mod lines;
mod margins;
mod mode_viewer;
#[cfg(feature = "panel")]
mod panel;
mod plugin;
mod rods;
mod scene;
mod tension;
mod visual;
mod wind_field;

pub use attach::drawn_point;
pub use batched::{BatchedLayout, BatchedMesh, DrawStyle, prepare_batched_drawing};
pub use batched_geometry::{
    TUBE_SIDES, push_tube_indices, tube_index_count, tube_vertex_count, write_sail, write_tube,
};
pub use camera::{CameraMode, KiteCamera, KiteCameraPlugin, kite_centre};
pub use debug::toggle_debug_layer;
pub use foils::{FoilVisual, triangle_mesh, triangle_normal};
pub use interpolate::InterpolatedPosition;
pub use margins::{MemberWarning, MemberWarnings, NEAR_FAILURE};
pub use mode_viewer::{ModeViewer, ShownMode, toggle_mode_viewer};
#[cfg(feature = "panel")]
pub use panel::{KitePanel, KitePanelPlugin, PanelRequest, PanelWind, PlotSample, stop_pumping};
pub use plugin::{
    AirtensGizmos, AirtensRenderPlugin, AirtensRenderSystems, PhysicsDebugGizmos, RenderAssets,
    RenderSettings,
};
pub use rods::{RodNodeVisual, RodSegmentVisual, segment_transform};
pub use scene::AnchorVisual;
pub use tension::{TENSION_STOPS, tension_colour};
pub use visual::{VisualOf, Visuals};
pub use wind_field::{wind_field_points, wind_speed_colour};
