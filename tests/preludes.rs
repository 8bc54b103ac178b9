//! A game that globs Bevy's, avian's and our preludes together can name
//! every item of ours and both engines' system sets: a name two of them
//! exported for different items would be ambiguous, and this file would not
//! compile (the plugin's feature `avian` is on for every test).

use airtens::prelude::*;
use avian3d::prelude::*;
use bevy::prelude::*;

/// A game's own set, ordered against both engines'.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct GameSystems;

/// Our traits, named in bounds (each must resolve to ours).
fn our_traits<A: AirtensAppExt, W: AirtensWorldExt, L: ForceLaw>() {}

/// The name of every type our prelude exports (each must resolve to ours).
fn our_type_names() -> Vec<&'static str> {
    macro_rules! names {
        ($($t:ty),* $(,)?) => { vec![$(std::any::type_name::<$t>()),*] };
    }
    #[allow(unused_mut)]
    let mut names = names![
        AirtensDiagnosticsPlugin,
        AirtensPlugin,
        AirtensPlugins,
        AirtensSystems,
        AnchorFollows,
        AnchorPull,
        Attachment,
        Cable,
        CableActuator,
        ControlSystems,
        ErrorKind,
        FigureEightPilot,
        FlightState,
        Foil,
        FoilState,
        ForceContext<'static>,
        GroundAnchor,
        GroundContact,
        Integrator,
        Kite,
        KiteAssetPlugin,
        KiteCrashed,
        KiteDesignAsset,
        KiteFlight,
        KiteSample,
        KiteSpawnFailed,
        KiteSteering,
        KiteTelemetry,
        MarginKind,
        MemberMargin,
        Obstacle,
        ObstacleContact,
        ObstacleShape,
        Particle,
        PhysicsEngine,
        PhysicsSettings,
        Rod,
        RodContact,
        SimulationClock,
        SimulationError,
        SpawnKite,
        SteeringAngleHold,
        StepLimit,
        StepMode,
        StepRule,
        Structure,
        StructureFrozen,
        Tether,
        Wind,
        Blueprint,
        BuildError,
        CableEntry,
        FoilEntry,
        PointRef,
        RestLength,
        StructureBuilder,
        TetherEntry,
        DesignError,
        KiteBlueprint,
        KiteDesign,
        KitePose,
        FoilModel,
        FigureEight,
        WindowPoint,
        RodPlacement,
        RodSpec,
        Intensity,
        Shear,
        TurbulenceSpec,
        WindModel,
        DVec3,
    ];
    #[cfg(feature = "keyboard")]
    names.extend(names![KeyBindings, KeyboardSteered, KiteKeyboardPlugin]);
    names
}

#[test]
fn bevy_avian_and_airtens_preludes_glob_together() {
    let ours: Vec<&str> = our_type_names()
        .into_iter()
        .filter(|n| !n.starts_with("glam::"))
        .collect();
    for name in &ours {
        assert!(
            name.contains("airtens"),
            "{name} is not airtens' though our prelude exports it"
        );
    }
    // Our functions and traits, by name.
    let _ = (spawn_blueprint, spawn_kite, spawn_kite_design);
    let _ = our_traits::<App, World, fn(&mut ForceContext<'_>)>;
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
        .configure_sets(
            FixedUpdate,
            GameSystems
                .before(AirtensSystems::Prepare)
                .after(ControlSystems),
        )
        .configure_sets(
            FixedPostUpdate,
            GameSystems.before(PhysicsSystems::StepSimulation),
        )
        .add_systems(FixedUpdate, (|| {}).in_set(GameSystems));
    app.update();
}
