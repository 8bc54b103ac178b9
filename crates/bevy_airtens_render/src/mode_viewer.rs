//! The mode viewer: a kite's least-damped flight mode (from the engine's
//! stability analysis, `PhysicsEngine::kite_stability`) animated on the
//! kite at its trim. Opening it pauses the physics and draws the kite at
//! `trim + Re(shape e^(i phase))`; closing it (or running the physics again)
//! draws the kite where the simulation has it. The simulation itself is
//! never moved: only the drawn positions are.

use crate::interpolate::InterpolatedPosition;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_airtens::airtens_physics::analysis::TrimOptions;
use bevy_airtens::{Kite, ParticleHandle, PhysicsEngine, PhysicsSettings};

/// The mode viewer's state. Call [`ModeViewer::toggle`] (the `kite`
/// example binds M, the panel has a button).
#[derive(Resource, Reflect, Debug)]
#[reflect(Resource)]
pub struct ModeViewer {
    /// The mode on show, if any.
    #[reflect(ignore)]
    pub shown: Option<ShownMode>,
    /// Why the last request showed nothing, if it did not.
    pub message: Option<String>,
    /// The largest displacement drawn, m.
    pub amplitude: f64,
    /// The highest animation frequency, Hz: faster modes are slowed down to
    /// it so that the eye can follow them, slower ones (and modes that do not
    /// oscillate) are shown at half of it.
    pub max_shown_frequency: f64,
    #[reflect(ignore)]
    request: Option<Option<Entity>>,
}

impl Default for ModeViewer {
    fn default() -> Self {
        ModeViewer {
            shown: None,
            message: None,
            amplitude: 0.4,
            max_shown_frequency: 1.0,
            request: None,
        }
    }
}

impl ModeViewer {
    /// Opens the viewer on `kite` (`None`: the first kite), or closes it
    /// if it is open, at the next frame.
    pub fn toggle(&mut self, kite: Option<Entity>) {
        self.request = Some(kite);
    }

    /// Whether a mode is on show.
    pub fn is_open(&self) -> bool {
        self.shown.is_some()
    }
}

/// A mode on show.
#[derive(Clone, Debug)]
pub struct ShownMode {
    /// The kite.
    pub kite: Entity,
    /// What the mode does (`lateral swing`, `roll`, ...).
    pub name: String,
    /// Its frequency, Hz.
    pub frequency: f64,
    /// Its damping ratio.
    pub damping_ratio: f64,
    /// Its growth rate, 1/s (negative: it decays).
    pub growth_rate: f64,
    /// The trim's tether elevation, degrees.
    pub elevation: f64,
    /// The frequency it is animated at, Hz.
    pub shown_frequency: f64,
    /// Each particle's trim position and the mode's displacement (real and
    /// imaginary parts, scaled to the viewer's amplitude), m.
    particles: Vec<(Entity, DVec3, DVec3, DVec3)>,
    phase: f64,
    was_paused: bool,
}

impl ShownMode {
    /// One line for a label.
    pub fn describe(&self) -> String {
        format!(
            "{}: {:.2} Hz, damping ratio {:+.3}, growth {:+.3}/s (trim at {:.1} deg; shown at {:.2} Hz)",
            self.name,
            self.frequency,
            self.damping_ratio,
            self.growth_rate,
            self.elevation,
            self.shown_frequency
        )
    }
}

/// Opens or closes the viewer on request, and closes it when the physics
/// runs again.
pub(crate) fn open_or_close(
    mut viewer: ResMut<ModeViewer>,
    engine: Option<Res<PhysicsEngine>>,
    settings: Option<ResMut<PhysicsSettings>>,
    kites: Query<Entity, With<Kite>>,
    mut drawn: Query<(&ParticleHandle, &mut InterpolatedPosition)>,
) {
    let (Some(engine), Some(mut settings)) = (engine, settings) else {
        return;
    };
    let resumed = viewer.shown.is_some() && !settings.paused;
    let request = viewer.request.take();
    if viewer.shown.is_some() && (resumed || request.is_some()) {
        let shown = viewer.shown.take().expect("checked");
        if !resumed {
            settings.paused = shown.was_paused;
        }
        for (entity, ..) in &shown.particles {
            if let Ok((handle, mut at)) = drawn.get_mut(*entity)
                && let Some(position) = engine.particle_position(handle)
            {
                *at = InterpolatedPosition::at(position);
            }
        }
        return;
    }
    let Some(kite) = request else { return };
    let Some(kite) = kite.or_else(|| kites.iter().next()) else {
        viewer.message = Some("no kite to analyse".into());
        return;
    };
    let analysis = match engine.kite_stability(kite, &TrimOptions::default()) {
        Ok(a) => a,
        Err(e) => {
            viewer.message = Some(e.to_string());
            return;
        }
    };
    let s = &analysis.stability;
    let Some(mode) = s.least_damped_flight_mode() else {
        viewer.message = Some(format!(
            "no flight mode below {} Hz",
            bevy_airtens::airtens_physics::analysis::FLIGHT_MODE_MAX_HZ
        ));
        return;
    };
    let shape = &mode.mode.shape;
    let largest = (0..shape.len() / 3)
        .map(|k| {
            (shape[3 * k].norm_sqr() + shape[3 * k + 1].norm_sqr() + shape[3 * k + 2].norm_sqr())
                .sqrt()
        })
        .fold(0.0, f64::max);
    let scale = if largest > 0.0 {
        viewer.amplitude / largest
    } else {
        0.0
    };
    let x = &s.linearisation.positions;
    let particles = analysis
        .particles
        .iter()
        .enumerate()
        .map(|(k, &e)| {
            let c = |i: usize| shape[3 * k + i] * scale;
            (
                e,
                DVec3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2]),
                DVec3::new(c(0).re, c(1).re, c(2).re),
                DVec3::new(c(0).im, c(1).im, c(2).im),
            )
        })
        .collect();
    let frequency = mode.mode.frequency();
    viewer.message = None;
    viewer.shown = Some(ShownMode {
        kite,
        name: mode.kind.to_string(),
        frequency,
        damping_ratio: mode.mode.damping_ratio(),
        growth_rate: mode.mode.growth_rate(),
        elevation: s.elevation,
        // Between half the highest and the highest, so that a slow (or
        // non-oscillating) mode still moves and a fast one can be followed.
        shown_frequency: frequency
            .clamp(0.5 * viewer.max_shown_frequency, viewer.max_shown_frequency),
        particles,
        phase: 0.0,
        was_paused: settings.paused,
    });
    settings.paused = true;
}

/// Draws the kite at its trim displaced along the mode.
pub(crate) fn animate(
    real: Res<Time<Real>>,
    mut viewer: ResMut<ModeViewer>,
    mut drawn: Query<(&mut InterpolatedPosition, &mut Transform)>,
) {
    let Some(shown) = viewer.shown.as_mut() else {
        return;
    };
    shown.phase += real.delta_secs_f64() * std::f64::consts::TAU * shown.shown_frequency;
    let (cos, sin) = (shown.phase.cos(), shown.phase.sin());
    for (entity, trim, re, im) in &shown.particles {
        let p = *trim + *re * cos - *im * sin;
        if let Ok((mut at, mut transform)) = drawn.get_mut(*entity) {
            *at = InterpolatedPosition::at(p);
            transform.translation = p.as_vec3();
        }
    }
}

/// Opens or closes the mode viewer on the first kite (for key bindings).
pub fn toggle_mode_viewer(viewer: &mut ModeViewer) {
    viewer.toggle(None);
}
