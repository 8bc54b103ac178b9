//! Kite designs through Bevy's asset system: a loader for `.kite.ron` files
//! and a [`SpawnKite`] component that turns an entity into the kite once
//! its design has loaded.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_airtens::prelude::*;
//!
//! fn setup(mut commands: Commands, assets: Res<AssetServer>) {
//!     commands.spawn(SpawnKite::new(assets.load("kites/reference.kite.ron")));
//! }
//! ```

use crate::convert::to_core;
use crate::kite::spawn_kite_into;
use airtens_physics::design::{DesignError, KiteDesign, KitePose};
use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::math::DVec3;
use bevy::prelude::*;

/// A kite design loaded from a `.kite.ron` file.
#[derive(Asset, TypePath, Clone, Debug, PartialEq)]
pub struct KiteDesignAsset(pub KiteDesign);

/// Loads `.kite.ron` files into [`KiteDesignAsset`]s. A bad file fails to
/// load with a [`DesignError`] naming the file, line and field (Bevy logs it;
/// the app keeps running).
#[derive(Default, TypePath)]
pub struct KiteDesignLoader;

impl AssetLoader for KiteDesignLoader {
    type Asset = KiteDesignAsset;
    type Settings = ();
    type Error = DesignError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<KiteDesignAsset, DesignError> {
        let file = load_context.path().to_string();
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .await
            .map_err(|e| DesignError::unreadable(&file, e))?;
        let text = String::from_utf8(bytes).map_err(|e| DesignError::unreadable(&file, e))?;
        KiteDesign::from_ron(&text, &file).map(KiteDesignAsset)
    }

    fn extensions(&self) -> &[&str] {
        &["kite.ron"]
    }
}

/// Put this on an entity to make it a kite once the design has loaded: the
/// entity becomes the kite's root (despawn it to remove the kite), placed by
/// its `Transform`: the tether's anchor at its translation (unless
/// [`SpawnKite::with_anchor`] says otherwise), launched downwind of the
/// [`crate::Wind`] (unless [`SpawnKite::with_downwind`] says otherwise). The
/// `GlobalTransform`s of the parts that follow the engine (those with
/// children or [`crate::SyncTransform`]) are their world positions however
/// the root is moved or turned later.
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_airtens::prelude::*;
/// # fn setup(mut commands: Commands, assets: Res<AssetServer>) {
/// commands.spawn((
///     SpawnKite::new(assets.load("kites/reference.kite.ron")).with_size(3.9),
///     Transform::from_xyz(0.0, 0.0, 25.0),
/// ));
/// # }
/// ```
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component)]
pub struct SpawnKite {
    /// The design.
    pub design: Handle<KiteDesignAsset>,
    /// Size (spine length), m; `None` keeps the design's.
    pub size: Option<f64>,
    /// Nodes per rod; `None` keeps the design's.
    pub nodes: Option<usize>,
    /// Ground anchor of the tether, m; `None` puts it where the entity's
    /// `Transform` is (its `GlobalTransform` when it has a parent).
    pub anchor: Option<DVec3>,
    /// Direction the wind blows toward at launch; `None` takes the
    /// [`crate::Wind`]'s direction.
    pub downwind: Option<DVec3>,
}

impl SpawnKite {
    /// The design as it is, anchored where the entity's `Transform` is.
    pub fn new(design: Handle<KiteDesignAsset>) -> Self {
        SpawnKite {
            design,
            size: None,
            nodes: None,
            anchor: None,
            downwind: None,
        }
    }

    /// With the tether anchored at `anchor`, m, wherever the entity is.
    pub fn with_anchor(mut self, anchor: impl Into<DVec3>) -> Self {
        self.anchor = Some(anchor.into());
        self
    }

    /// Launched for a wind blowing toward `downwind`.
    pub fn with_downwind(mut self, downwind: impl Into<DVec3>) -> Self {
        self.downwind = Some(downwind.into());
        self
    }

    /// Scaled to `size` (spine length, m) by the report's rule.
    pub fn with_size(mut self, size: impl Into<f64>) -> Self {
        self.size = Some(size.into());
        self
    }

    /// With `nodes` per rod.
    pub fn with_nodes(mut self, nodes: usize) -> Self {
        self.nodes = Some(nodes);
        self
    }
}

/// A [`SpawnKite`] that did not become a kite: its design failed to load
/// (a missing file, a malformed one) or to build (a size or node count it
/// cannot take), or the request was refused (the entity is a kite or a
/// structure already). The request is removed; the entity stays.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct KiteSpawnFailed {
    /// The entity that carried the request.
    pub entity: Entity,
    /// Why, naming the file and, where known, the line and field.
    pub error: DesignError,
}

/// Registers the asset and its loader and spawns [`SpawnKite`] requests.
/// Needs Bevy's `AssetPlugin` (part of `DefaultPlugins`), added before it;
/// without one it does nothing but say so in the log.
pub struct KiteAssetPlugin;

impl Plugin for KiteAssetPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<bevy::asset::AssetPlugin>() {
            warn!(
                "KiteAssetPlugin: the app has no AssetPlugin (add it first, e.g. with \
                 DefaultPlugins): .kite.ron designs cannot be loaded and SpawnKite does nothing"
            );
            return;
        }
        app.register_type::<SpawnKite>()
            .add_message::<KiteSpawnFailed>()
            .init_asset::<KiteDesignAsset>()
            .init_asset_loader::<KiteDesignLoader>()
            .add_systems(PreUpdate, spawn_requested_kites);
    }
}

/// The requests, whether their entity is a structure already, and where it
/// is.
type Requests<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static SpawnKite,
        Has<crate::Structure>,
        Option<&'static Transform>,
        Option<&'static GlobalTransform>,
        Has<ChildOf>,
    ),
>;

/// The design error of a failed load: the loader's own, or the file's
/// path with what went wrong reading it.
fn load_error(path: String, e: &bevy::asset::AssetLoadError) -> DesignError {
    if let bevy::asset::AssetLoadError::AssetLoaderError(loader) = e
        && let Some(design) = loader.error().downcast_ref::<DesignError>()
    {
        return design.clone();
    }
    DesignError::unreadable(path, e)
}

/// Turns each [`SpawnKite`] whose design has loaded into the kite, in the
/// wind's current direction. A request that cannot be met is logged, sent
/// as a [`KiteSpawnFailed`] and removed.
fn spawn_requested_kites(
    mut commands: Commands,
    requests: Requests,
    designs: Res<Assets<KiteDesignAsset>>,
    assets: Res<AssetServer>,
    wind: Option<Res<crate::Wind>>,
    mut failed: MessageWriter<KiteSpawnFailed>,
) {
    let wind_direction = wind.map_or(DVec3::X, |w| w.direction);
    let path = |request: &SpawnKite| {
        request
            .design
            .path()
            .map_or("the kite design".to_owned(), |p| p.to_string())
    };
    let mut fail = |commands: &mut Commands, entity: Entity, error: DesignError| {
        error!("kite not spawned: {error}");
        commands.entity(entity).remove::<SpawnKite>();
        failed.write(KiteSpawnFailed { entity, error });
    };
    for (entity, request, is_structure, local, global, nested) in &requests {
        if is_structure {
            let error = DesignError {
                file: path(request),
                position: None,
                element: None,
                field: None,
                message: format!(
                    "entity {entity} is a structure already; despawn it or spawn the kite on a \
                     new entity"
                ),
            };
            fail(&mut commands, entity, error);
            continue;
        }
        let Some(KiteDesignAsset(design)) = designs.get(&request.design) else {
            if let Some(bevy::asset::LoadState::Failed(e)) = assets.get_load_state(&request.design)
            {
                fail(&mut commands, entity, load_error(path(request), &e));
            }
            continue;
        };
        let mut design = match request.size {
            Some(size) => design.scaled_to(size),
            None => design.clone(),
        };
        if let Some(n) = request.nodes {
            design = design.with_nodes(n);
        }
        let placed = match (nested, global, local) {
            (true, Some(g), _) => g.translation(),
            (_, _, Some(t)) => t.translation,
            _ => Vec3::ZERO,
        };
        let anchor = to_core(request.anchor.unwrap_or(placed.as_dvec3()));
        let downwind = to_core(request.downwind.unwrap_or(wind_direction));
        let pose = KitePose::launch(&design, anchor, downwind);
        commands.entity(entity).remove::<SpawnKite>();
        match design.build(&pose, anchor) {
            Ok(kite) => spawn_kite_into(&mut commands, entity, &kite),
            Err(e) => fail(&mut commands, entity, e),
        }
    }
}
