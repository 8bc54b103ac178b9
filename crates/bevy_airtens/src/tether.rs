//! The tether from a fixed ground anchor to the kite.

use crate::attachment::Attachment;
use crate::registry::{Change, Kind, track};
use bevy::math::DVec3;
use bevy::prelude::*;

/// A point on the ground (or anywhere) that tethers pull against: fixed,
/// moved by you, or carried by an entity ([`AnchorFollows`]). Its
/// [`AnchorPull`] says how hard the tethers pull it.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(Transform, AnchorPull)]
#[component(
    on_add = track(Kind::Anchor, Change::Added),
    on_insert = track(Kind::Anchor, Change::Inserted),
    on_remove = track(Kind::Anchor, Change::Removed)
)]
pub struct GroundAnchor {
    /// Position, m.
    pub position: DVec3,
    /// Velocity, m/s: the tethers' damping acts on their ends' speed
    /// relative to it (set by [`AnchorFollows`], or by you when you move it).
    pub velocity: DVec3,
}

impl GroundAnchor {
    /// Moves it to `to`, its velocity that move over `dt` (none for a
    /// tick of no time).
    pub fn move_to(&mut self, to: DVec3, dt: f64) {
        self.velocity = if dt > 0.0 {
            (to - self.position) / dt
        } else {
            DVec3::ZERO
        };
        self.position = to;
    }

    /// A still anchor at `position`.
    pub fn at(position: impl Into<DVec3>) -> Self {
        GroundAnchor {
            position: position.into(),
            velocity: DVec3::ZERO,
        }
    }
}

/// The pull of every tether on a [`GroundAnchor`] in the last tick (an
/// output, written after each tick): what a game drags its player with or
/// shows on a tension meter.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Component)]
pub struct AnchorPull {
    /// The force on the anchor, N (toward the kites).
    pub force: DVec3,
    /// The tethers' tension, N (summed over the tethers held here).
    pub tension: f64,
}

/// Carries a [`GroundAnchor`] with another entity (the player holding the
/// line): before each tick the anchor moves to the entity's position plus
/// `offset`, and its velocity is that move over the tick. The position is
/// the entity's `Transform` when it has no parent (this frame's), else its
/// `GlobalTransform` (as of the last propagation).
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component)]
pub struct AnchorFollows {
    /// The entity that holds the line.
    pub target: Entity,
    /// Where on it, m (in world axes, from its origin).
    pub offset: DVec3,
}

/// Moves each following anchor to its target (before the engine reads it).
pub(crate) fn follow_targets(
    time: Res<Time>,
    targets: Query<(&Transform, Option<&GlobalTransform>, Has<ChildOf>)>,
    mut anchors: Query<(&AnchorFollows, &mut GroundAnchor)>,
) {
    let dt = time.delta_secs_f64();
    for (follows, mut anchor) in &mut anchors {
        let Ok((local, global, child)) = targets.get(follows.target) else {
            continue;
        };
        let (_, _, at) = crate::placement::world_pose(local, global, child);
        let to = at.as_dvec3() + follows.offset;
        if to.is_finite() {
            anchor.move_to(to, dt);
        }
    }
}

/// A tension-only line from a [`GroundAnchor`] to a point of a structure.
/// Its rest length is the paid-out line; `reel_rate` pays out (positive) or
/// reels in (negative) between the limits. With `via` empty it is one
/// massless straight segment; through `via` (particles carrying the line's
/// mass, from the anchor's side) it is a chain of segments that sags, drags
/// (`diameter`, `drag_coefficient`) and collides, each segment a share of
/// the whole line's spring.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[component(
    on_add = track(Kind::Tether, Change::Added),
    on_insert = track(Kind::Tether, Change::Inserted),
    on_remove = track(Kind::Tether, Change::Removed)
)]
pub struct Tether {
    /// The anchor entity.
    pub anchor: Entity,
    /// The point it holds.
    pub end: Attachment,
    /// The particles the line runs through, from the anchor's side.
    pub via: Vec<Entity>,
    /// Line diameter for its drag, m (0: no drag).
    pub diameter: f64,
    /// Cross-flow drag coefficient of the line.
    pub drag_coefficient: f64,
    /// Paid-out length, m.
    pub rest_length: f64,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// Reel speed, m/s (positive pays out), clamped to `max_reel_speed`.
    pub reel_rate: f64,
    /// Fastest reel speed, m/s.
    pub max_reel_speed: f64,
    /// Shortest length, m.
    pub min_length: f64,
    /// Longest length, m.
    pub max_length: f64,
    /// Tension at the held end in the last substep, N (an output; the
    /// anchor's is in its [`AnchorPull`]).
    pub tension: f64,
    /// Length along the line in the last substep, m (an output).
    pub length: f64,
}

/// Moves each anchor whose `Transform` the game moved (since the last copy
/// out, which writes it) to where that puts it in the world, with the move
/// over the tick as its velocity; an anchor left alone after a move comes to
/// rest. Anchors that follow a target ([`AnchorFollows`]) are moved by it
/// instead; an anchor's first `Transform` is set from its position, not the
/// other way round.
#[allow(clippy::type_complexity)]
pub(crate) fn anchors_follow_their_transforms(
    time: Res<Time>,
    written: Res<crate::engine::WrittenBack>,
    ticks: bevy::ecs::system::SystemChangeTick,
    changed: Query<
        Entity,
        (
            With<GroundAnchor>,
            Without<AnchorFollows>,
            Changed<Transform>,
        ),
    >,
    mut anchors: Query<
        (Ref<Transform>, Option<&ChildOf>, &mut GroundAnchor),
        Without<AnchorFollows>,
    >,
    parents: crate::placement::Parents<Without<GroundAnchor>>,
    mut moved: Local<Vec<Entity>>,
) {
    let dt = time.delta_secs_f64();
    let mut candidates: Vec<Entity> = changed.iter().collect();
    candidates.append(&mut moved);
    candidates.sort_unstable();
    candidates.dedup();
    for e in candidates {
        let Ok((local, parent, mut anchor)) = anchors.get_mut(e) else {
            continue;
        };
        let by_game = !local.is_added() && written.by_game(local.last_changed(), &ticks);
        if !by_game {
            if anchor.velocity != DVec3::ZERO {
                anchor.velocity = DVec3::ZERO;
            }
            continue;
        }
        let frame = crate::placement::FrameCache::default().frame(&parents, parent);
        let to = frame.to_world(local.translation).as_dvec3();
        if to.is_finite() {
            anchor.move_to(to, dt);
            moved.push(e);
        }
    }
}
