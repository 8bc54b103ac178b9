//! Smooth motion at any frame rate: each particle's drawn position is
//! interpolated between the last two fixed steps, by how far the frame is
//! into the next step (the pattern of Bevy's `physics_in_fixed_timestep`).

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_airtens::placement::{FollowsEngine, FrameCache, Parents};
use bevy_airtens::{Particle, ParticleHandle, PhysicsEngine};

/// A particle's positions at the last two fixed ticks and the position drawn
/// this frame. Required by every [`Particle`] once the render plugin is
/// added; it starts from the particle's position at its first tick or frame.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct InterpolatedPosition {
    /// Position after the tick before last, m.
    pub previous: DVec3,
    /// Position after the last tick, m.
    pub current: DVec3,
    /// Position drawn this frame, m.
    pub drawn: Vec3,
    /// Set once the positions have been taken from the particle.
    pub ready: bool,
}

impl InterpolatedPosition {
    /// Starts at rest at `position` (no interpolation across a spawn).
    pub fn at(position: DVec3) -> Self {
        InterpolatedPosition {
            previous: position,
            current: position,
            drawn: position.as_vec3(),
            ready: true,
        }
    }

    /// The position a fraction `alpha` in `[0, 1]` of the way from the
    /// previous tick to the last one.
    pub fn blend(&self, alpha: f64) -> DVec3 {
        self.previous.lerp(self.current, alpha.clamp(0.0, 1.0))
    }
}

/// After each fixed tick: the last position (the engine's, which every
/// particle has, whether or not its component is written back) becomes the
/// previous one.
pub(crate) fn record_tick(
    engine: Res<PhysicsEngine>,
    mut particles: Query<(&ParticleHandle, &mut InterpolatedPosition)>,
) {
    for (handle, mut interpolated) in &mut particles {
        let Some(position) = engine.particle_position(handle) else {
            continue;
        };
        if !position.is_finite() {
            continue;
        }
        if interpolated.ready {
            interpolated.previous = interpolated.current;
            interpolated.current = position;
        } else {
            *interpolated = InterpolatedPosition::at(position);
        }
    }
}

/// Every particle's drawn position, with its spawn state (before its first
/// tick) and its engine handle.
type DrawnParticles<'w, 's> = Query<
    'w,
    's,
    (
        &'static Particle,
        &'static ParticleHandle,
        &'static mut InterpolatedPosition,
    ),
>;

/// The particles whose `Transform`s follow the engine (the copy out's rule).
type PlacedParticles<'w, 's> = Query<
    'w,
    's,
    (
        &'static InterpolatedPosition,
        &'static mut Transform,
        Option<&'static ChildOf>,
    ),
    (With<Particle>, FollowsEngine),
>;

/// Every frame, after the fixed loop: the drawn position, also written to
/// the `Transform` of a particle that follows the engine (one a game spawned
/// itself, or a blueprint's part with children or `SyncTransform`, as the
/// plugin's copy out places them) so anything attached to it moves smoothly
/// too. The drawn position is in the world: under a parent (a kite's root)
/// the `Transform` is that position in the parent's frame.
pub(crate) fn interpolate(
    fixed: Res<Time<Fixed>>,
    engine: Option<Res<PhysicsEngine>>,
    mut particles: ParamSet<(DrawnParticles, PlacedParticles)>,
    parents: Parents<Without<Particle>>,
) {
    let alpha = fixed.overstep_fraction_f64();
    for (particle, handle, mut interpolated) in &mut particles.p0() {
        if !interpolated.ready {
            // (Before its first tick a particle is where it was spawned.)
            let at = engine
                .as_ref()
                .and_then(|e| e.particle_position(handle))
                .unwrap_or(particle.position);
            if at.is_finite() {
                *interpolated = InterpolatedPosition::at(at);
            }
        }
        let drawn = interpolated.blend(alpha).as_vec3();
        if drawn.is_finite() {
            interpolated.drawn = drawn;
        }
    }
    let mut frames = FrameCache::default();
    for (interpolated, mut transform, parent) in &mut particles.p1() {
        if interpolated.drawn.is_finite() {
            frames.place(&parents, parent, interpolated.drawn, None, &mut transform);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blend_goes_from_previous_to_current() {
        let mut p = InterpolatedPosition::at(DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(p.blend(0.7), DVec3::new(1.0, 2.0, 3.0));
        p.previous = DVec3::ZERO;
        p.current = DVec3::new(2.0, -4.0, 8.0);
        assert_eq!(p.blend(0.0), DVec3::ZERO);
        assert_eq!(p.blend(0.25), DVec3::new(0.5, -1.0, 2.0));
        assert_eq!(p.blend(1.0), p.current);
        // Out-of-range fractions clamp rather than extrapolate.
        assert_eq!(p.blend(3.0), p.current);
    }
}
