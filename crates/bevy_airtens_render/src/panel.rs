//! An egui panel for kite apps (feature `panel`): wind, simulation speed,
//! kite size, which kite is shown and its steering, live plots of the last
//! 30 s, crash indicator and restart, frame rate and the physics' real-time
//! factor. Keys are named only where the app has them.

use crate::camera::KiteCamera;
use crate::plugin::RenderSettings;
use crate::tension::tension_colour;
use bevy::prelude::*;
use bevy_airtens::airtens_physics::control::guidance::FigureEight;
use bevy_airtens::airtens_physics::control::pumping::PumpingPlan;
use bevy_airtens::airtens_physics::forces::foil::FoilModel;
use bevy_airtens::airtens_physics::structure::winch::WinchMachine;
use bevy_airtens::airtens_physics::wind::{
    Intensity, Shear, TurbulenceGrid, TurbulenceSpec, WindModel,
};
use bevy_airtens::{
    AnchorPull, FigureEightPilot, FlightState, Foil, KeyBindings, KeyboardSteered, Kite,
    KiteFlight, KiteSample, KiteSteering, MarginKind, PhysicsSettings, PumpingPilot, SPEED_RANGE,
    SimulationClock, SteeringAngleHold, Tether, TetherWinch, Wind,
};
use bevy_egui::input::EguiWantsInput;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui_plot::{Line, Plot, PlotPoints};
use std::collections::VecDeque;

/// Adds the panel (and bevy_egui's plugin if it is missing).
pub struct KitePanelPlugin;

impl Plugin for KitePanelPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<bevy_egui::EguiPlugin>() {
            app.add_plugins(bevy_egui::EguiPlugin::default());
        }
        app.init_resource::<KitePanel>()
            .register_type::<KitePanel>()
            .add_message::<PanelRequest>()
            .add_systems(Update, (collect_samples, measure_rates))
            .add_systems(EguiPrimaryContextPass, draw_panel)
            .add_systems(PostUpdate, block_camera_under_panel);
    }
}

/// What the panel's buttons ask the app to do (the app's own scene knows how).
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelRequest {
    /// Start the flight again.
    Restart,
    /// Fly the size with this index in [`KitePanel::sizes`].
    Size(usize),
}

/// One plotted point of the shown kite.
#[derive(Reflect, Clone, Debug, PartialEq)]
pub struct PlotSample {
    /// Simulated time, s.
    pub time: f64,
    /// Steering angle, degrees.
    pub steering_angle: f64,
    /// Elevation, degrees.
    pub elevation: f64,
    /// Oscillation (sideways offset), m.
    pub oscillation: f64,
    /// Each cable's tension, N.
    pub tensions: Vec<f64>,
}

/// The panel's state. Set `sizes` to the kite sizes the app offers (its
/// buttons send [`PanelRequest::Size`]), and the names of the app's own keys
/// if it has them.
#[derive(Resource, Reflect, Clone, Debug)]
#[reflect(Resource)]
pub struct KitePanel {
    /// Kite sizes offered, m (spine length).
    pub sizes: Vec<f64>,
    /// The kite shown and steered by the panel; `None`: the first
    /// keyboard-steered kite, else the first kite.
    pub kite: Option<Entity>,
    /// The app's restart key, shown on the restart button.
    pub restart_key: Option<String>,
    /// The app's noise key, shown beside the noise switch.
    pub noise_key: Option<String>,
    /// Seconds of history plotted.
    pub history: f64,
    /// Half-width of the uniform wind noise the noise switch turns on, m/s.
    pub noise_half_range: f64,
    /// Turbulence intensity (sigma_1 / V) the turbulence choice turns on.
    pub turbulence_intensity: f64,
    /// The grid of the turbulence the panel turns on (smaller than the
    /// core's default so that it generates in a second or two).
    #[reflect(ignore)]
    pub turbulence_grid: TurbulenceGrid,
    /// The height where the panel's shear factor is 1, m.
    pub shear_reference_height: f64,
    /// The app's wind field key, shown beside its switch.
    pub wind_field_key: Option<String>,
    /// The app's mode viewer key, shown on its button.
    pub mode_key: Option<String>,
    /// Plotted samples, oldest first.
    pub samples: VecDeque<PlotSample>,
    /// Names of the shown kite's cables.
    pub cable_names: Vec<String>,
    /// Frames per second, smoothed.
    pub fps: f64,
    /// Simulated seconds per wall second, smoothed.
    pub real_time_factor: f64,
    /// The angle hold the panel's "hold angle" switch puts on the kite:
    /// degrees at full input, dead time and lag, s
    /// ([`bevy_airtens::SteeringAngleHold::tuned`]; the all-round kite's).
    pub hold_tuning: (f64, f64, f64),
    /// The path the panel's "figure-eight" switch flies (by course,
    /// [`bevy_airtens::FigureEightPilot::turning`]); its sliders change it.
    #[reflect(ignore)]
    pub figure_eight: FigureEight,
    /// The cycle the panel's "pumping" switch flies, moved to start from
    /// the kite's line as it is then ([`PumpingPlan::starting_at`]).
    #[reflect(ignore)]
    pub pumping: PumpingPlan,
    /// The winch the "pumping" switch puts on the kite's tether.
    #[reflect(ignore)]
    pub winch: WinchMachine,
    last_sim_time: f64,
    window_wall: f64,
    window_sim: f64,
    window_frames: u32,
}

/// What steers the shown kite, as the panel's switch sets it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Steering {
    /// The slider and the keys.
    Manual,
    /// A [`SteeringAngleHold`].
    Hold,
    /// A [`FigureEightPilot`].
    FigureEight,
    /// A [`PumpingPilot`].
    Pumping,
}

impl Default for KitePanel {
    fn default() -> Self {
        KitePanel {
            sizes: Vec::new(),
            kite: None,
            restart_key: None,
            noise_key: None,
            history: 30.0,
            noise_half_range: 1.0,
            turbulence_intensity: 0.15,
            turbulence_grid: TurbulenceGrid {
                cells: [1024, 32, 32],
                spacing: [2.0; 3],
            },
            shear_reference_height: 25.0,
            wind_field_key: None,
            mode_key: None,
            samples: VecDeque::new(),
            cable_names: Vec::new(),
            fps: 0.0,
            real_time_factor: 0.0,
            hold_tuning: (20.0, 2.0, 2.0),
            figure_eight: FigureEight::default(),
            pumping: PumpingPlan::power_kite(),
            winch: WinchMachine::POWER_KITE,
            last_sim_time: 0.0,
            window_wall: 0.0,
            window_sim: 0.0,
            window_frames: 0,
        }
    }
}

/// Samples kept per plotted second.
const PLOT_RATE: f64 = 20.0;

impl KitePanel {
    /// A panel offering `sizes` (m) whose noise switch turns on
    /// `noise_half_range` (m/s) of uniform noise.
    pub fn new(sizes: Vec<f64>, noise_half_range: f64) -> Self {
        KitePanel {
            sizes,
            noise_half_range,
            ..default()
        }
    }

    /// Adds a sample unless it is closer than 1/20 s to the last one, drops
    /// samples older than `history`, and starts over if time went back (a
    /// reset).
    pub fn push(&mut self, sample: PlotSample) {
        if let Some(last) = self.samples.back() {
            if sample.time < last.time {
                self.samples.clear();
            } else if sample.time - last.time < 1.0 / PLOT_RATE - 1e-9 {
                return;
            }
        }
        let oldest = sample.time - self.history;
        self.samples.push_back(sample);
        while self.samples.front().is_some_and(|s| s.time < oldest) {
            self.samples.pop_front();
        }
    }

    /// The pumping pilot the panel's "pumping" switch puts on a kite whose
    /// line is `line` m long: [`KitePanel::pumping`] moved to start there
    /// (as it is without a line), on [`KitePanel::winch`]; or what is wrong
    /// with the plan.
    pub fn pumping_pilot(&self, line: Option<f64>) -> Result<PumpingPilot, String> {
        let plan = line.map_or(self.pumping, |l| self.pumping.starting_at(l));
        PumpingPilot::new(plan, self.winch)
    }

    /// One series of the plot, as (time, value) points.
    pub fn series(&self, value: impl Fn(&PlotSample) -> f64) -> Vec<[f64; 2]> {
        self.samples.iter().map(|s| [s.time, value(s)]).collect()
    }
}

/// The kite the panel shows: the one picked, else the first
/// keyboard-steered kite, else the first.
fn shown_kite<'a>(
    picked: Option<Entity>,
    kites: impl Iterator<Item = (Entity, &'a Kite, bool)>,
) -> Option<(Entity, &'a Kite)> {
    let mut first = None;
    let mut keyboard_first = None;
    for (entity, kite, keyboard) in kites {
        if Some(entity) == picked {
            return Some((entity, kite));
        }
        if keyboard {
            keyboard_first.get_or_insert((entity, kite));
        }
        first.get_or_insert((entity, kite));
    }
    keyboard_first.or(first)
}

/// The wind models the panel offers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelWind {
    /// Steady wind.
    Steady,
    /// The report's uniform speed noise.
    ReportNoise,
    /// Correlated gusts in speed and direction.
    Gusts,
    /// Frozen IEC Kaimal turbulence.
    Turbulence,
}

impl PanelWind {
    /// Every choice, in the panel's order.
    pub const ALL: [PanelWind; 4] = [
        PanelWind::Steady,
        PanelWind::ReportNoise,
        PanelWind::Gusts,
        PanelWind::Turbulence,
    ];

    /// Its name in the panel.
    pub fn name(self) -> &'static str {
        match self {
            PanelWind::Steady => "steady",
            PanelWind::ReportNoise => "report noise",
            PanelWind::Gusts => "gusts",
            PanelWind::Turbulence => "IEC turbulence",
        }
    }

    /// Which of them `wind` is.
    pub fn of(wind: &Wind) -> PanelWind {
        if wind.turbulence.is_some() {
            return PanelWind::Turbulence;
        }
        match wind.model {
            WindModel::Steady => PanelWind::Steady,
            WindModel::UniformSpeed { .. } => PanelWind::ReportNoise,
            WindModel::Gusts { .. } => PanelWind::Gusts,
        }
    }

    /// Makes `wind` this choice with the panel's settings (the mean speed,
    /// direction, shear and seed stay).
    pub fn apply(self, wind: &mut Wind, panel: &KitePanel) {
        wind.set_uniform_noise(None);
        wind.turbulence = None;
        match self {
            PanelWind::Steady => {}
            PanelWind::ReportNoise => wind.set_uniform_noise(Some(panel.noise_half_range)),
            PanelWind::Gusts => {
                wind.model = WindModel::Gusts {
                    speed_sigma: 0.58,
                    direction_sigma: 5f64.to_radians(),
                    time_scale: 2.0,
                }
            }
            PanelWind::Turbulence => {
                wind.turbulence = Some(TurbulenceSpec {
                    intensity: Intensity::Given(panel.turbulence_intensity),
                    grid: panel.turbulence_grid,
                    seed: wind.seed(),
                    ..TurbulenceSpec::default()
                })
            }
        }
    }
}

/// The power-law exponent of `shear` (0 when uniform or another law).
fn shear_exponent(shear: &Shear) -> f64 {
    match *shear {
        Shear::PowerLaw { exponent, .. } => exponent,
        _ => 0.0,
    }
}

/// A key's short name ("Left" for `ArrowLeft`, "A" for `KeyA`).
fn key_name(key: &KeyCode) -> String {
    let name = format!("{key:?}");
    name.trim_start_matches("Arrow")
        .trim_start_matches("Key")
        .trim_start_matches("Digit")
        .to_owned()
}

/// `text (keys)` when there are keys, else `text`.
fn with_keys(text: &str, keys: Option<String>) -> String {
    match keys {
        Some(k) => format!("{text} ({k})"),
        None => text.to_owned(),
    }
}

fn collect_samples(
    mut panel: ResMut<KitePanel>,
    mut samples: MessageReader<KiteSample>,
    kites: Query<(Entity, &Kite, Has<KeyboardSteered>)>,
) {
    let Some((shown, kite)) = shown_kite(panel.kite, kites.iter()) else {
        samples.clear();
        return;
    };
    if panel.cable_names != kite.cable_names {
        panel.cable_names = kite.cable_names.clone();
        panel.samples.clear();
    }
    for s in samples.read().filter(|s| s.kite == shown) {
        panel.push(PlotSample {
            time: s.time,
            steering_angle: s.steering_angle,
            elevation: s.elevation,
            oscillation: s.oscillation,
            tensions: s.cable_tensions.clone(),
        });
    }
}

fn measure_rates(mut panel: ResMut<KitePanel>, real: Res<Time<Real>>, clock: Res<SimulationClock>) {
    let dt = real.delta_secs_f64();
    let sim = clock.time - panel.last_sim_time;
    panel.last_sim_time = clock.time;
    panel.window_wall += dt;
    panel.window_sim += sim.max(0.0);
    panel.window_frames += 1;
    if panel.window_wall >= 1.0 {
        panel.fps = f64::from(panel.window_frames) / panel.window_wall;
        panel.real_time_factor = panel.window_sim / panel.window_wall;
        panel.window_wall = 0.0;
        panel.window_sim = 0.0;
        panel.window_frames = 0;
    }
}

fn block_camera_under_panel(wants: Res<EguiWantsInput>, mut cameras: Query<&mut KiteCamera>) {
    let blocked = wants.wants_pointer_input() || wants.is_using_pointer();
    for mut camera in &mut cameras {
        if camera.input_blocked != blocked {
            camera.input_blocked = blocked;
        }
    }
}

fn egui_colour(c: Color) -> egui::Color32 {
    let s = c.to_srgba();
    egui::Color32::from_rgb(
        (s.red * 255.0) as u8,
        (s.green * 255.0) as u8,
        (s.blue * 255.0) as u8,
    )
}

/// The kites the panel lists and steers.
type PanelKites<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static Kite,
        &'static mut KiteSteering,
        &'static KiteFlight,
        Has<KeyboardSteered>,
        Option<&'static KiteSample>,
        Option<&'static mut SteeringAngleHold>,
        Option<&'static mut FigureEightPilot>,
        Option<&'static PumpingPilot>,
    ),
>;

/// The lines the panel reads: tethers, the pull on their anchors and their
/// winches.
type PanelLines<'w, 's> = (
    Query<'w, 's, &'static Tether>,
    Query<'w, 's, &'static AnchorPull>,
    Query<'w, 's, &'static TetherWinch>,
);

/// The keys the plugin's bindings give steering and pausing, for labels.
struct PanelKeys {
    steer: Option<String>,
    pause: Option<String>,
}

impl PanelKeys {
    fn of(bindings: Option<&KeyBindings>) -> Self {
        PanelKeys {
            steer: bindings.map(|b| {
                let first = |k: &[KeyCode]| k.first().map_or(String::new(), key_name);
                format!("{}/{}", first(&b.steer_left), first(&b.steer_right))
            }),
            pause: bindings.map(|b| b.pause.iter().map(key_name).collect::<Vec<_>>().join("/")),
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    mut commands: Commands,
    mut contexts: EguiContexts,
    mut panel: ResMut<KitePanel>,
    mut wind: ResMut<Wind>,
    mut settings: ResMut<PhysicsSettings>,
    mut render: ResMut<RenderSettings>,
    mut foils: Query<&mut Foil>,
    clock: Res<SimulationClock>,
    bindings: Option<Res<KeyBindings>>,
    mut kites: PanelKites,
    mut requests: MessageWriter<PanelRequest>,
    mut viewer: Option<ResMut<crate::ModeViewer>>,
    lines: PanelLines,
) -> Result {
    let Ok(ctx) = contexts.ctx_mut() else {
        return Ok(());
    };
    let shown = shown_kite(
        panel.kite,
        kites.iter().map(|(e, k, _, _, kb, ..)| (e, k, kb)),
    )
    .map(|(e, _)| e);
    let all: Vec<(Entity, String)> = kites
        .iter()
        .map(|(e, k, ..)| (e, format!("{} {:.1} m ({e})", k.design, k.size)))
        .collect();
    let keys = PanelKeys::of(bindings.as_deref());
    egui::Window::new("airtens")
        .anchor(egui::Align2::LEFT_TOP, [8.0, 8.0])
        .default_width(320.0)
        .resizable(false)
        .show(ctx, |ui| {
            ui.label(format!(
                "{:.0} fps   physics {:.1}x real time   t = {:.1} s",
                panel.fps, panel.real_time_factor, clock.time
            ));
            ui.label(format!("step {}", clock.step_words()));
            ui.separator();
            wind_section(ui, &mut panel, &mut wind, &mut foils, &mut render);
            ui.separator();
            time_section(ui, &panel, &mut settings, &keys, &mut requests);
            kite_choice(ui, &mut panel, &all, shown);
            if let Some(entity) = shown {
                kite_section(
                    ui,
                    &mut commands,
                    &mut panel,
                    &mut kites,
                    entity,
                    &keys,
                    &mut requests,
                    &lines,
                );
            }
            if let Some(viewer) = viewer.as_mut() {
                ui.separator();
                mode_viewer_section(ui, &panel, viewer, shown);
            }
            ui.separator();
            plots(ui, &panel);
            ui.separator();
            legend(ui, &render);
        });
    Ok(())
}

/// The wind's speed, model and its parameter, the shear, the foil model
/// and the wind field switch.
fn wind_section(
    ui: &mut egui::Ui,
    panel: &mut KitePanel,
    wind: &mut Wind,
    foils: &mut Query<&mut Foil>,
    render: &mut RenderSettings,
) {
    let mut speed = wind.speed;
    if ui
        .add(egui::Slider::new(&mut speed, 0.0..=15.0).text("wind, m/s"))
        .changed()
    {
        wind.set_mean_speed(speed);
    }
    let current = PanelWind::of(wind);
    let mut choice = current;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label(with_keys("wind", panel.noise_key.clone()))
            .selected_text(current.name())
            .show_ui(ui, |ui| {
                for w in PanelWind::ALL {
                    ui.selectable_value(&mut choice, w, w.name());
                }
            });
    });
    if choice != current {
        choice.apply(wind, panel);
    }
    match choice {
        PanelWind::ReportNoise => {
            let mut half = wind.uniform_noise().unwrap_or(panel.noise_half_range);
            if ui
                .add(egui::Slider::new(&mut half, 0.0..=3.0).text("noise ±, m/s"))
                .changed()
            {
                panel.noise_half_range = half;
                wind.set_uniform_noise(Some(half));
            }
        }
        PanelWind::Turbulence => {
            let mut intensity = panel.turbulence_intensity;
            if ui
                .add(egui::Slider::new(&mut intensity, 0.0..=0.3).text("turbulence intensity"))
                .changed()
            {
                panel.turbulence_intensity = intensity;
                if let Some(t) = &mut wind.turbulence {
                    t.intensity = Intensity::Given(intensity);
                }
            }
        }
        PanelWind::Steady | PanelWind::Gusts => {}
    }
    let mut exponent = shear_exponent(&wind.shear);
    if ui
        .add(egui::Slider::new(&mut exponent, 0.0..=0.4).text("shear exponent"))
        .on_hover_text(format!(
            "power law, factor 1 at {} m; 0: the same wind at every height",
            panel.shear_reference_height
        ))
        .changed()
    {
        wind.shear = if exponent > 0.0 {
            Shear::PowerLaw {
                exponent,
                reference_height: panel.shear_reference_height,
            }
        } else {
            Shear::Uniform
        };
    }
    ui.horizontal(|ui| {
        let mut flat = foils.iter().any(|f| f.model == FoilModel::FlatPlate);
        if ui.checkbox(&mut flat, "flat-plate foils").changed() {
            let model = if flat {
                FoilModel::FlatPlate
            } else {
                FoilModel::Report
            };
            for mut f in foils.iter_mut() {
                f.model = model;
            }
        }
        let mut field = render.wind_field;
        if ui
            .checkbox(
                &mut field,
                with_keys("wind field", panel.wind_field_key.clone()),
            )
            .changed()
        {
            render.wind_field = field;
        }
    });
}

/// The simulation's speed and pause, and the sizes to restart at.
fn time_section(
    ui: &mut egui::Ui,
    panel: &KitePanel,
    settings: &mut PhysicsSettings,
    keys: &PanelKeys,
    requests: &mut MessageWriter<PanelRequest>,
) {
    ui.horizontal(|ui| {
        ui.label(format!("speed {:.2}x", settings.time_scale));
        let mut scale = settings.time_scale;
        if ui
            .add(
                egui::Slider::new(&mut scale, SPEED_RANGE.0..=SPEED_RANGE.1)
                    .logarithmic(true)
                    .show_value(false),
            )
            .changed()
        {
            settings.time_scale = scale;
        }
        let label = if settings.paused { "run" } else { "pause" };
        if ui.button(with_keys(label, keys.pause.clone())).clicked() {
            settings.paused = !settings.paused;
        }
    });
    if !panel.sizes.is_empty() {
        ui.horizontal(|ui| {
            ui.label("size");
            for (i, size) in panel.sizes.iter().enumerate() {
                if ui.button(format!("{} {:.1} m", i + 1, size)).clicked() {
                    requests.write(PanelRequest::Size(i));
                }
            }
        });
    }
}

/// Which kite the panel shows, when there are several.
fn kite_choice(
    ui: &mut egui::Ui,
    panel: &mut KitePanel,
    all: &[(Entity, String)],
    shown: Option<Entity>,
) {
    if all.len() <= 1 {
        return;
    }
    let current = all
        .iter()
        .find(|(e, _)| Some(*e) == shown)
        .map_or(String::new(), |(_, n)| n.clone());
    egui::ComboBox::from_label("kite shown")
        .selected_text(current)
        .show_ui(ui, |ui| {
            for (e, name) in all {
                if ui.selectable_label(Some(*e) == shown, name).clicked() {
                    panel.kite = Some(*e);
                    panel.samples.clear();
                }
            }
        });
}

/// The shown kite: how it is steered and the steering's targets, the
/// steering slider, its flight state, its smallest margin and its line.
#[allow(clippy::too_many_arguments)]
fn kite_section(
    ui: &mut egui::Ui,
    commands: &mut Commands,
    panel: &mut KitePanel,
    kites: &mut PanelKites,
    entity: Entity,
    keys: &PanelKeys,
    requests: &mut MessageWriter<PanelRequest>,
    (tethers, pulls, winches): &PanelLines,
) {
    let Ok((_, kite, mut steering, state, _, sample, hold, pilot, pumping)) = kites.get_mut(entity)
    else {
        return;
    };
    ui.label(format!("kite {} ({:.1} m)", kite.design, kite.size));
    let angle = sample.map_or(0.0, |s| s.steering_angle);
    let line = tethers.get(kite.tether).ok().map(|t| t.rest_length);
    steering_mode(
        ui,
        commands,
        panel,
        (entity, kite.tether, line),
        (hold.is_some(), pilot.is_some(), pumping.is_some()),
        angle,
        &mut steering,
    );
    if let Some(pumping) = pumping {
        pumping_section(ui, pumping, winches.get(kite.tether).ok(), line);
    }
    if let Some(mut pilot) = pilot {
        let mut path = pilot.0.path;
        let centre = &mut path.centre.elevation;
        let mut changed = ui
            .add(egui::Slider::new(centre, 30.0..=75.0).text("eight's centre, deg"))
            .changed();
        changed |= ui
            .add(egui::Slider::new(&mut path.width, 10.0..=80.0).text("width, deg"))
            .changed();
        changed |= ui
            .add(egui::Slider::new(&mut path.height, 2.0..=30.0).text("height, deg"))
            .changed();
        if changed && path.check().is_ok() {
            pilot.0.path = path;
            panel.figure_eight = path;
        }
        let target = pilot.0.target();
        ui.label(format!(
            "steering for {:.1} deg azimuth, {:.1} deg elevation: now {angle:.1}, \
             {:.1}; {:.1} loops, input {:+.2}",
            target.azimuth,
            target.elevation,
            sample.map_or(0.0, |s| s.elevation),
            pilot.0.loops(),
            steering.input
        ));
    }
    if let Some(mut hold) = hold {
        let mut target = hold.0.target;
        if ui
            .add(egui::Slider::new(&mut target, -30.0..=30.0).text("target angle, deg"))
            .changed()
        {
            hold.0.target = target;
        }
        ui.label(format!(
            "holding {:.1} deg: now {angle:.1} deg, input {:+.2}",
            hold.0.target, steering.input
        ));
    }
    let mut input = steering.input;
    let label = with_keys("steering", keys.steer.clone());
    if ui
        .add(egui::Slider::new(&mut input, -1.0..=1.0).text(label))
        .changed()
    {
        steering.input = input;
    }
    ui.horizontal(|ui| {
        flight_state_label(ui, state);
        if ui
            .button(with_keys("restart", panel.restart_key.clone()))
            .clicked()
        {
            requests.write(PanelRequest::Restart);
        }
    });
    if let Some(sample) = sample {
        margin_label(ui, sample);
    }
    if let (Ok(tether), Ok(pull)) = (tethers.get(kite.tether), pulls.get(kite.anchor)) {
        ui.label(format!(
            "line {:.1} m, pull on the anchor {:.0} N",
            tether.length, pull.tension
        ));
    }
}

/// Manual steering, the angle hold, the figure-eight or pumping cycles:
/// the choice, and the components it adds or removes. `(kite, tether,
/// line)` are the kite, its tether and the tether's length; `(held,
/// piloted, pumping)` is what the kite has now; `angle` its steering angle,
/// the hold's first target. Leaving pumping takes the winch off the tether
/// and the depower back to 0.
fn steering_mode(
    ui: &mut egui::Ui,
    commands: &mut Commands,
    panel: &KitePanel,
    (entity, tether, line): (Entity, Entity, Option<f64>),
    (held, piloted, pumping): (bool, bool, bool),
    angle: f64,
    steering: &mut KiteSteering,
) {
    let mode = match (held, piloted, pumping) {
        (_, _, true) => Steering::Pumping,
        (true, _, _) => Steering::Hold,
        (_, true, _) => Steering::FigureEight,
        _ => Steering::Manual,
    };
    let mut wanted = mode;
    ui.horizontal(|ui| {
        ui.radio_value(&mut wanted, Steering::Manual, "manual");
        ui.radio_value(&mut wanted, Steering::Hold, "hold angle");
        ui.radio_value(&mut wanted, Steering::FigureEight, "figure-eight");
        ui.radio_value(&mut wanted, Steering::Pumping, "pumping");
    });
    if wanted == mode {
        return;
    }
    if mode == Steering::Pumping {
        stop_pumping(commands, entity, tether);
    }
    let mut kite_commands = commands.entity(entity);
    kite_commands.remove::<(SteeringAngleHold, FigureEightPilot, PumpingPilot)>();
    match wanted {
        Steering::Hold => {
            let (authority, delay, lag) = panel.hold_tuning;
            kite_commands.insert(SteeringAngleHold::tuned(
                angle.round(),
                authority,
                delay,
                lag,
            ));
        }
        Steering::FigureEight => {
            kite_commands.insert(FigureEightPilot::turning(panel.figure_eight));
        }
        Steering::Pumping => match panel.pumping_pilot(line) {
            Ok(pilot) => {
                kite_commands.insert(pilot);
            }
            Err(e) => warn!("the panel's pumping plan: {e}"),
        },
        Steering::Manual => steering.input = 0.0,
    }
}

/// Stops `kite`'s pumping cycles: the pilot and its `tether`'s winch come
/// off (the tether goes back to its reel rate) and the depower goes back
/// to 0.
pub fn stop_pumping(commands: &mut Commands, kite: Entity, tether: Entity) {
    commands
        .entity(kite)
        .remove::<PumpingPilot>()
        .entry::<KiteSteering>()
        .and_modify(|mut steering| steering.depower = 0.0);
    commands.entity(tether).remove::<TetherWinch>();
}

/// The pumping cycle: its phase, the line and the winch (reel speed, the
/// force at the drum, power and energy) and its finished cycles.
fn pumping_section(
    ui: &mut egui::Ui,
    pilot: &PumpingPilot,
    winch: Option<&TetherWinch>,
    line: Option<f64>,
) {
    let cycle = &pilot.cycle;
    ui.label(format!(
        "pumping: {} for {:.0} s, line {:.1} m ({:.0} to {:.0} m)",
        cycle.phase().name(),
        cycle.in_phase(),
        line.unwrap_or(f64::NAN),
        cycle.plan().short,
        cycle.plan().long
    ));
    if let Some(w) = winch {
        let w = &w.0;
        ui.label(format!(
            "reel {:+.2} m/s, force at the drum {:.0} N, power {:+.0} W, energy {:.1} kJ",
            w.reel_speed(),
            w.force,
            w.power,
            w.energy / 1e3
        ));
    }
    match (cycle.cycles().last(), cycle.mean_power()) {
        (Some(last), Some(mean)) => ui.label(format!(
            "{} cycles, mean {mean:.0} W; the last {:.0} s, {:.1} kJ",
            cycle.cycles().len(),
            last.duration,
            last.energy / 1e3
        )),
        _ => ui.label("no cycle finished yet"),
    };
}

/// The kite's flight state in its colour.
fn flight_state_label(ui: &mut egui::Ui, state: &KiteFlight) {
    match **state {
        FlightState::Flying => {
            ui.colored_label(egui::Color32::LIGHT_GREEN, "flying");
        }
        FlightState::Touching { .. } => {
            ui.colored_label(egui::Color32::YELLOW, "touching the ground");
        }
        FlightState::Snagged { .. } => {
            ui.colored_label(egui::Color32::YELLOW, "touching an obstacle");
        }
        FlightState::Caught { since } => {
            ui.colored_label(egui::Color32::ORANGE, format!("CAUGHT since {since:.1} s"));
        }
        FlightState::Crashed { at } => {
            ui.colored_label(egui::Color32::RED, format!("CRASHED at {at:.1} s"));
        }
        FlightState::Frozen { at } => {
            ui.colored_label(
                egui::Color32::RED,
                format!("FROZEN at {at:.1} s (see the log)"),
            );
        }
    }
}

/// The kite's smallest member margin, in the 3-D view's warning colours
/// (green when far from it).
fn margin_label(ui: &mut egui::Ui, sample: &KiteSample) {
    let Some(m) = sample.smallest_margin() else {
        return;
    };
    let what = match m.kind {
        MarginKind::Buckling => "compression against its buckling load",
        MarginKind::Bending => "bending against its strength",
        MarginKind::Breaking => "tension against its breaking strength",
    };
    let colour = match crate::MemberWarning::of(m.margin()) {
        Some(crate::MemberWarning::Past) => egui::Color32::RED,
        Some(crate::MemberWarning::Near) => egui::Color32::ORANGE,
        None => egui::Color32::LIGHT_GREEN,
    };
    ui.colored_label(
        colour,
        format!(
            "smallest margin {:.0}%: {} ({what}, {:.0} of {:.0})",
            100.0 * m.margin(),
            m.member,
            m.load,
            m.limit
        ),
    );
}

/// The mode viewer's button and what it shows.
fn mode_viewer_section(
    ui: &mut egui::Ui,
    panel: &KitePanel,
    viewer: &mut crate::ModeViewer,
    shown: Option<Entity>,
) {
    let label = if viewer.is_open() {
        "back to the flight"
    } else {
        "show the least-damped mode"
    };
    if ui
        .button(with_keys(label, panel.mode_key.clone()))
        .clicked()
    {
        viewer.toggle(shown);
    }
    if let Some(mode) = &viewer.shown {
        ui.label(mode.describe());
    } else if let Some(message) = &viewer.message {
        ui.colored_label(egui::Color32::YELLOW, message);
    }
}

/// Colours of the plotted series, in order.
const SERIES_COLOURS: [egui::Color32; 8] = [
    egui::Color32::from_rgb(100, 170, 255),
    egui::Color32::from_rgb(255, 120, 100),
    egui::Color32::from_rgb(120, 220, 120),
    egui::Color32::from_rgb(240, 200, 80),
    egui::Color32::from_rgb(200, 130, 255),
    egui::Color32::from_rgb(90, 220, 220),
    egui::Color32::from_rgb(255, 160, 210),
    egui::Color32::from_rgb(200, 200, 200),
];

/// A plot of `lines` (name, points) over the history, then each series'
/// latest value in its colour.
fn plot(ui: &mut egui::Ui, id: &str, lines: Vec<(String, Vec<[f64; 2]>)>, y_span: [f64; 2]) {
    Plot::new(id)
        .height(80.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_y(y_span[0])
        .include_y(y_span[1])
        .show(ui, |plot_ui| {
            for (i, (name, points)) in lines.iter().enumerate() {
                let colour = SERIES_COLOURS[i % SERIES_COLOURS.len()];
                plot_ui
                    .line(Line::new(name.clone(), PlotPoints::from(points.clone())).color(colour));
            }
        });
    ui.horizontal_wrapped(|ui| {
        for (i, (name, points)) in lines.iter().enumerate() {
            let colour = SERIES_COLOURS[i % SERIES_COLOURS.len()];
            let value = points
                .last()
                .map_or("-".to_owned(), |p| format!("{:.1}", p[1]));
            ui.colored_label(colour, format!("{name} {value}"));
        }
    });
}

fn plots(ui: &mut egui::Ui, panel: &KitePanel) {
    ui.label(format!("last {:.0} s", panel.history));
    plot(
        ui,
        "angles",
        vec![
            ("elevation, deg".into(), panel.series(|s| s.elevation)),
            (
                "steering angle, deg".into(),
                panel.series(|s| s.steering_angle),
            ),
        ],
        [0.0, 10.0],
    );
    plot(
        ui,
        "oscillation",
        vec![("oscillation, m".into(), panel.series(|s| s.oscillation))],
        [-0.5, 0.5],
    );
    let tensions = panel
        .cable_names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            (
                format!("{name}, N"),
                panel.series(|s| s.tensions.get(i).copied().unwrap_or(0.0)),
            )
        })
        .collect();
    plot(ui, "tensions", tensions, [0.0, 10.0]);
}

fn legend(ui: &mut egui::Ui, render: &RenderSettings) {
    ui.label("cable tension");
    ui.horizontal(|ui| {
        let steps = 8;
        for i in 0..=steps {
            let t = render.cable_scale * f64::from(i) / f64::from(steps);
            let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 12.0), egui::Sense::hover());
            ui.painter().rect_filled(
                rect,
                0.0,
                egui_colour(tension_colour(t, render.cable_scale)),
            );
        }
    });
    ui.label(format!(
        "0 N (slack) … {:.0} N and above; tether scale {:.0} N",
        render.cable_scale, render.tether_scale
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(time: f64) -> PlotSample {
        PlotSample {
            time,
            steering_angle: 0.0,
            elevation: 0.0,
            oscillation: 0.0,
            tensions: vec![],
        }
    }

    #[test]
    fn keys_are_named_short_and_only_when_there_are_some() {
        assert_eq!(key_name(&KeyCode::ArrowLeft), "Left");
        assert_eq!(key_name(&KeyCode::KeyR), "R");
        assert_eq!(with_keys("restart", Some("R".into())), "restart (R)");
        assert_eq!(with_keys("restart", None), "restart");
    }

    #[test]
    fn keeps_the_last_history_seconds_at_the_plot_rate() {
        let mut panel = KitePanel::default();
        for i in 0..=40_000 {
            panel.push(sample(f64::from(i) * 0.002));
        }
        let first = panel.samples.front().unwrap().time;
        let last = panel.samples.back().unwrap().time;
        assert!((last - 80.0).abs() < 0.06);
        assert!(
            last - first <= 30.0 && last - first > 29.9,
            "{first} .. {last}"
        );
        assert!((panel.samples.len() as f64 - 30.0 * PLOT_RATE).abs() <= 2.0);
        // Time going back (a reset) starts the plot over.
        panel.push(sample(0.0));
        assert_eq!(panel.samples.len(), 1);
    }
}
