//! The park of the `park` example, without its meshes, so that a headless
//! test can walk in it: uneven ground (a height field), trees and poles
//! (obstacles for the kite and its line), and a player who walks on the
//! ground with W A S D, holds the kite's line in a hand, and slides when the
//! kite pulls harder than the ground can hold.

use airtens::physics::design::KiteDesign;
use airtens::prelude::*;
use bevy::prelude::*;

/// The park's fixed tick, s: Bevy's default 64 Hz. The step is the
/// plugin's default, chosen from the engine's stable step (one per tick: the
/// line's chain is in the implicit step).
pub const TICK: f64 = 1.0 / 64.0;
/// The line's segments (its points sag, drag and catch on branches).
pub const LINE_SEGMENTS: usize = 8;
/// Mass per metre of the line, kg/m (a 2 mm braided line).
pub const LINE_DENSITY: f64 = 0.0025;
/// The line's diameter, m.
pub const LINE_DIAMETER: f64 = 0.002;

/// The player's capsule: radius, m.
pub const PLAYER_RADIUS: f32 = 0.3;
/// The player's capsule: half the length of its axis, m (1.8 m tall).
pub const PLAYER_HALF_LENGTH: f32 = 0.6;
/// Where the hand holds the line, from the capsule's centre, m.
pub const HAND: DVec3 = DVec3::new(0.0, 0.35, 0.0);
/// Walking speed, m/s.
pub const WALK_SPEED: f64 = 2.5;
/// The horizontal pull the player's feet hold before they slide, N (half
/// the weight of 75 kg).
pub const GRIP: f64 = 370.0;
/// How fast the excess pull slides the player, N s/m (speed = excess / this).
pub const SLIDE_RESISTANCE: f64 = 150.0;
/// Where the player starts.
pub const START: DVec3 = DVec3::new(0.0, 0.0, 0.0);

/// A tree: trunk (a cylinder) and crown (a ball on its top), at `x`, `z`.
#[derive(Clone, Copy, Debug)]
pub struct TreeSpec {
    /// Position along the wind, m.
    pub x: f64,
    /// Position across the wind (+Z is the player's right), m.
    pub z: f64,
    /// Height of the trunk to the crown's centre, m.
    pub height: f64,
    /// Radius of the trunk, m.
    pub trunk_radius: f64,
    /// Radius of the crown, m.
    pub crown_radius: f64,
}

/// The park's trees: downwind, on both sides of the wind window, where a
/// kite steered hard to one side comes down.
pub const TREES: [TreeSpec; 7] = [
    tree(16.0, 0.5, 8.5, 3.5),
    tree(14.0, 13.0, 9.0, 3.2),
    tree(20.0, -15.0, 11.0, 3.6),
    tree(9.0, -19.0, 8.0, 3.0),
    tree(27.0, 9.0, 12.0, 3.8),
    tree(5.0, 24.0, 9.5, 3.4),
    tree(33.0, -5.0, 10.0, 3.3),
];

const fn tree(x: f64, z: f64, height: f64, crown_radius: f64) -> TreeSpec {
    TreeSpec {
        x,
        z,
        height,
        trunk_radius: 0.25,
        crown_radius,
    }
}

/// The park's poles (x, z, height), m: thin, for the line to catch on.
pub const POLES: [(f64, f64, f64); 4] = [
    (6.0, 5.0, 6.0),
    (11.0, -4.0, 7.0),
    (17.0, 3.0, 6.5),
    (-6.0, -8.0, 5.0),
];
/// A pole's radius, m.
pub const POLE_RADIUS: f64 = 0.06;

/// The ground: heights on a grid, shared by its obstacle, its mesh and the
/// player's feet.
#[derive(Resource, Clone, Debug)]
pub struct Terrain {
    /// Heights, row by row (rows along Z, columns along X), m.
    pub heights: Vec<f64>,
    /// Samples along Z.
    pub rows: usize,
    /// Samples along X.
    pub columns: usize,
    /// Distance between samples, m.
    pub spacing: f64,
    /// The grid's centre.
    pub centre: DVec3,
}

impl Terrain {
    /// The park's rolling ground: 120 m square, 0 to about 3 m high.
    pub fn park() -> Terrain {
        let (rows, columns, spacing) = (61, 61, 2.0);
        let centre = DVec3::new(15.0, 0.0, 0.0);
        let mut heights = Vec::with_capacity(rows * columns);
        for r in 0..rows {
            for c in 0..columns {
                let x = centre.x + (c as f64 - 0.5 * (columns - 1) as f64) * spacing;
                let z = centre.z + (r as f64 - 0.5 * (rows - 1) as f64) * spacing;
                heights.push(hills(x, z));
            }
        }
        Terrain {
            heights,
            rows,
            columns,
            spacing,
            centre,
        }
    }

    /// The ground's height under (x, z): bilinear between the samples, as
    /// the obstacle's surface (0 off the grid, where the flat ground is).
    pub fn height_at(&self, x: f64, z: f64) -> f64 {
        airtens::physics::contact::obstacle::height_field_at(
            &self.heights,
            self.rows,
            self.columns,
            self.spacing,
            x - self.centre.x,
            z - self.centre.z,
        )
        .map_or(0.0, |surface| surface.height)
    }

    /// Half the grid's extent along X and Z, m.
    pub fn half_size(&self) -> (f64, f64) {
        (
            0.5 * (self.columns - 1) as f64 * self.spacing,
            0.5 * (self.rows - 1) as f64 * self.spacing,
        )
    }

    /// The ground as an obstacle.
    pub fn obstacle(&self) -> Obstacle {
        Obstacle {
            restitution: 0.1,
            friction: 0.8,
            ..Obstacle::new(ObstacleShape::HeightField {
                heights: self.heights.clone(),
                rows: self.rows,
                columns: self.columns,
                spacing: self.spacing,
            })
        }
    }
}

/// Rolling hills, never below the flat ground at y = 0.
fn hills(x: f64, z: f64) -> f64 {
    let swell = 1.2 * (1.0 - (0.11 * x).cos()) * (0.7 + 0.3 * (0.09 * z).cos());
    let ripple = 0.35 * (1.0 + (0.23 * z + 0.07 * x).sin());
    swell + ripple
}

/// The ground's entity.
#[derive(Component)]
pub struct Ground;

/// A tree's trunk (its [`TreeSpec`] is in `TREES` at this index).
#[derive(Component)]
pub struct Trunk(pub usize);

/// A tree's crown (its [`TreeSpec`] is in `TREES` at this index).
#[derive(Component)]
pub struct Crown(pub usize);

/// A pole (in `POLES` at this index).
#[derive(Component)]
pub struct Pole(pub usize);

/// The player: walks with W A S D, facing the way the line pulls.
#[derive(Component, Clone, Copy, Debug)]
pub struct Player {
    /// The horizontal way it faces (toward the kite).
    pub facing: DVec3,
    /// Its velocity in the last tick, m/s.
    pub velocity: DVec3,
    /// Whether the kite's pull made it slide in the last tick.
    pub sliding: bool,
}

/// A kite whose line the player holds.
#[derive(Component, Clone, Copy, Debug)]
pub struct HeldBy(pub Entity);

/// The walking keys.
#[derive(Resource, Clone, Debug)]
pub struct WalkKeys {
    /// Toward the kite.
    pub forward: KeyCode,
    /// Away from it.
    pub back: KeyCode,
    /// To the left.
    pub left: KeyCode,
    /// To the right.
    pub right: KeyCode,
}

impl Default for WalkKeys {
    fn default() -> Self {
        WalkKeys {
            forward: KeyCode::KeyW,
            back: KeyCode::KeyS,
            left: KeyCode::KeyA,
            right: KeyCode::KeyD,
        }
    }
}

/// The park's rules: the terrain, walking and holding the line, in the
/// fixed tick before the physics reads the anchors.
pub struct ParkPlugin;

impl Plugin for ParkPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(Terrain::park())
            .init_resource::<WalkKeys>()
            .init_resource::<ButtonInput<KeyCode>>()
            .add_systems(
                FixedUpdate,
                (hold_lines, walk).chain().before(AirtensSystems::Prepare),
            );
    }
}

/// The park's design: `design` with a line of [`LINE_SEGMENTS`] segments.
pub fn park_design(mut design: KiteDesign) -> KiteDesign {
    design.tether.segments = LINE_SEGMENTS;
    design.tether.line_density = LINE_DENSITY;
    design.tether.diameter = LINE_DIAMETER;
    design
}

/// Spawns the ground, the trees and the poles as obstacles (no meshes).
pub fn spawn_park(commands: &mut Commands, terrain: &Terrain) {
    commands.spawn((
        Name::new("ground"),
        Ground,
        terrain.obstacle(),
        Transform::from_translation(terrain.centre.as_vec3()),
    ));
    for (i, t) in TREES.iter().enumerate() {
        let base = terrain.height_at(t.x, t.z);
        commands.spawn((
            Name::new(format!("trunk {i}")),
            Trunk(i),
            Obstacle::new(ObstacleShape::Cylinder {
                radius: t.trunk_radius,
                half_length: 0.5 * (t.height + 1.0),
            }),
            Transform::from_xyz(t.x as f32, (base + 0.5 * t.height - 0.5) as f32, t.z as f32),
        ));
        commands.spawn((
            Name::new(format!("crown {i}")),
            Crown(i),
            Obstacle {
                // Leaves give: little bounce, much friction.
                restitution: 0.05,
                friction: 1.0,
                ..Obstacle::new(ObstacleShape::Sphere {
                    radius: t.crown_radius,
                })
            },
            Transform::from_xyz(t.x as f32, (base + t.height) as f32, t.z as f32),
        ));
    }
    for (i, &(x, z, height)) in POLES.iter().enumerate() {
        let base = terrain.height_at(x, z);
        commands.spawn((
            Name::new(format!("pole {i}")),
            Pole(i),
            Obstacle {
                restitution: 0.3,
                friction: 0.3,
                ..Obstacle::new(ObstacleShape::Cylinder {
                    radius: POLE_RADIUS,
                    half_length: 0.5 * (height + 1.0),
                })
            },
            Transform::from_xyz(x as f32, (base + 0.5 * height - 0.5) as f32, z as f32),
        ));
    }
}

/// Where the player's capsule stands at (x, z).
pub fn standing_at(terrain: &Terrain, x: f64, z: f64) -> DVec3 {
    let feet = terrain.height_at(x, z);
    DVec3::new(x, feet + f64::from(PLAYER_RADIUS + PLAYER_HALF_LENGTH), z)
}

/// Spawns the player at [`START`] (no mesh).
pub fn spawn_player(commands: &mut Commands, terrain: &Terrain) -> Entity {
    commands
        .spawn((
            Name::new("player"),
            Player {
                facing: DVec3::X,
                velocity: DVec3::ZERO,
                sliding: false,
            },
            Transform::from_translation(standing_at(terrain, START.x, START.z).as_vec3()),
        ))
        .id()
}

/// Spawns `design` with its line in the hand of `player`, who stands at
/// `at` (the kite launches downwind of the hand); the keyboard steers it.
pub fn spawn_held_kite(
    commands: &mut Commands,
    design: &KiteDesign,
    player: Entity,
    at: DVec3,
) -> Entity {
    let hand = (at + HAND).as_vec3();
    let kite = super::spawn_kite_at(commands, design, design.size, hand);
    commands
        .entity(kite)
        .insert((KeyboardSteered, HeldBy(player)));
    kite
}

/// Puts the player back at the start and launches a new kite from its hand
/// (the old one, if any, is despawned); returns the new kite.
pub fn restart(
    commands: &mut Commands,
    design: &KiteDesign,
    old_kite: Option<Entity>,
    player: (Entity, &mut Transform, &mut Player),
    terrain: &Terrain,
) -> Entity {
    if let Some(old) = old_kite {
        commands.entity(old).despawn();
    }
    let (entity, transform, state) = player;
    let at = standing_at(terrain, START.x, START.z);
    transform.translation = at.as_vec3();
    transform.rotation = Quat::IDENTITY;
    *state = Player {
        facing: DVec3::X,
        velocity: DVec3::ZERO,
        sliding: false,
    };
    spawn_held_kite(commands, design, entity, at)
}

/// Puts each new held kite's anchor in its player's hand.
fn hold_lines(mut commands: Commands, kites: Query<(&Kite, &HeldBy), Added<Kite>>) {
    for (kite, held) in &kites {
        commands.entity(kite.anchor).insert(AnchorFollows {
            target: held.0,
            offset: HAND,
        });
    }
}

/// Walks each player over the ground: W A S D relative to the way the line
/// pulls, plus a slide downwind when the pull is more than [`GRIP`]; the
/// trunks and poles stop it.
fn walk(
    time: Res<Time>,
    keys: Res<ButtonInput<KeyCode>>,
    walk_keys: Res<WalkKeys>,
    terrain: Res<Terrain>,
    anchors: Query<(&AnchorFollows, &AnchorPull)>,
    mut players: Query<(Entity, &mut Player, &mut Transform)>,
) {
    let dt = time.delta_secs_f64();
    if dt <= 0.0 {
        return;
    }
    let axis = |plus: KeyCode, minus: KeyCode| {
        f64::from(u8::from(keys.pressed(plus))) - f64::from(u8::from(keys.pressed(minus)))
    };
    let ahead = axis(walk_keys.forward, walk_keys.back);
    let aside = axis(walk_keys.right, walk_keys.left);
    for (entity, mut player, mut transform) in &mut players {
        let pull: DVec3 = anchors
            .iter()
            .filter(|(follows, _)| follows.target == entity)
            .map(|(_, pull)| pull.force)
            .sum();
        let pull = DVec3::new(pull.x, 0.0, pull.z);
        if pull.length() > 1.0 {
            player.facing = pull.normalize();
        }
        let right = player.facing.cross(DVec3::Y);
        let stride = (player.facing * ahead + right * aside).normalize_or_zero() * WALK_SPEED;
        let excess = pull.length() - GRIP;
        player.sliding = excess > 0.0;
        let slide = if player.sliding {
            pull.normalize() * excess / SLIDE_RESISTANCE
        } else {
            DVec3::ZERO
        };
        let velocity = stride + slide;
        let from = transform.translation.as_dvec3();
        let mut to = from + velocity * dt;
        let (half_x, half_z) = terrain.half_size();
        to.x = to.x.clamp(
            terrain.centre.x - half_x + 1.0,
            terrain.centre.x + half_x - 1.0,
        );
        to.z = to.z.clamp(
            terrain.centre.z - half_z + 1.0,
            terrain.centre.z + half_z - 1.0,
        );
        let posts = TREES
            .iter()
            .map(|t| (t.x, t.z, t.trunk_radius))
            .chain(POLES.iter().map(|&(x, z, _)| (x, z, POLE_RADIUS)));
        for (x, z, radius) in posts {
            let away = DVec3::new(to.x - x, 0.0, to.z - z);
            let reach = radius + f64::from(PLAYER_RADIUS);
            if away.length() < reach {
                let out = away.try_normalize().unwrap_or(DVec3::X);
                to.x = x + out.x * reach;
                to.z = z + out.z * reach;
            }
        }
        let to = standing_at(&terrain, to.x, to.z);
        player.velocity = (to - from) / dt;
        transform.translation = to.as_vec3();
        transform.rotation =
            Quat::from_rotation_y((-player.facing.z).atan2(player.facing.x) as f32);
    }
}
