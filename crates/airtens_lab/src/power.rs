//! Pumping cycles and their power (lab command `power`): the design flies
//! the core's pumping cycle ([`airtens_physics::control::pumping`], through
//! the plugin's `PumpingPilot`) on a torque-controlled winch at each wind
//! speed, in steady wind and in IEC turbulence, and the study reports each
//! run's full cycles against Loyd's crosswind limit for the design's sail
//! area and its trimmed lift and drag coefficients at that wind.
//!
//! The plan is [`PumpingPlan::power_kite`]'s, its forces scaled with the
//! square of the wind speed from its 6 m/s (the kite's pull grows so), the
//! reel-out force held at [`RATED_FORCE`] above 12 m/s. The pilot takes
//! over 5 s after the launch (before the wind can carry an unsteered kite
//! to the window's edge), so the first cycle starts from the top of the
//! window and the means are taken over the cycles after it (over it alone
//! when it is the only one).

use crate::experiments::{Lab, WindCase, failure};
use crate::plot::{Panel, Series, line_charts};
use airtens_physics::control::pumping::{CycleRecord, PumpingPhase, PumpingPlan};
use airtens_physics::structure::winch::WinchMachine;
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use std::fmt::Write as _;

/// When the pilot takes over, s after the launch.
pub const JOIN_AT: f64 = 5.0;
/// The line's rated force, N: the reel-out force grows with the wind's
/// square up to it (at 12 m/s), then holds, and the kite reels out faster.
pub const RATED_FORCE: f64 = 1000.0;
/// The wind the plan's forces are given at, m/s.
pub const PLAN_WIND: f64 = 6.0;
/// The winch every run uses: a 0.1 m drum.
pub const MACHINE: WinchMachine = WinchMachine::POWER_KITE;

/// What the study flies.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerPlan {
    /// Wind speeds, m/s.
    pub speeds: Vec<f64>,
    /// Winds (steady, turbulence).
    pub winds: Vec<WindCase>,
    /// Seeds of every wind but the steady one, from the lab's on.
    pub seeds: u64,
    /// Seconds flown after the pilot takes over.
    pub seconds: f64,
}

/// One run's record: its cycles and a time series.
#[derive(Clone, Debug)]
pub struct PowerRun {
    /// The wind speed, m/s.
    pub speed: f64,
    /// The wind.
    pub wind: WindCase,
    /// The wind's seed.
    pub seed: u64,
    /// The finished cycles.
    pub cycles: Vec<CycleRecord>,
    /// Every tick after the pilot took over: time, phase, force at the
    /// drum, reel speed, power, energy, line length, the kite's elevation
    /// and azimuth (its steering angle), degrees.
    pub series: Vec<(f64, PumpingPhase, [f64; 7])>,
    /// The smallest member margin of the run.
    pub smallest_margin: f64,
    /// When it crashed, if it did.
    pub crashed_at: Option<f64>,
    /// When the engine froze the kite (its state went non-finite), if it
    /// did: the run's figures are then not taken.
    pub frozen_at: Option<f64>,
    /// Why it failed, if it did.
    pub failure: Option<String>,
}

impl PowerRun {
    /// The cycles the means are taken over: all but the first, or the
    /// first alone; none of a run the engine froze (its last cycles may
    /// hold the blow-up's numbers).
    pub fn counted(&self) -> &[CycleRecord] {
        if self.frozen_at.is_some() {
            &[]
        } else if self.cycles.len() > 1 {
            &self.cycles[1..]
        } else {
            &self.cycles
        }
    }

    /// Mean power over the counted cycles, W (NaN with none).
    pub fn mean_power(&self) -> f64 {
        let c = self.counted();
        let (e, t) = c
            .iter()
            .fold((0.0, 0.0), |(e, t), c| (e + c.energy, t + c.duration));
        if t > 0.0 { e / t } else { f64::NAN }
    }

    /// Mean power (W), mean reel-out and reel-in speeds (m/s), the peak
    /// force (N) and the mean duty cycle of the counted cycles.
    pub fn measures(&self) -> [f64; 5] {
        [
            self.mean_power(),
            self.mean(CycleRecord::reel_out_speed),
            self.mean(CycleRecord::reel_in_speed),
            self.counted()
                .iter()
                .map(|c| c.peak_force)
                .fold(f64::NAN, f64::max),
            self.mean(CycleRecord::duty_cycle),
        ]
    }

    /// The phase the pilot was in when the kite crashed, if it did.
    pub fn crash_phase(&self) -> Option<PumpingPhase> {
        self.phase_at(self.crashed_at?)
    }

    /// What the crashed column says: `no`, when it crashed or froze, and
    /// in which phase.
    pub fn outcome(&self) -> String {
        let phase = |t| {
            self.phase_at(t)
                .map_or("before the pilot", PumpingPhase::name)
        };
        match (self.crashed_at, self.frozen_at) {
            (_, Some(t)) => format!("froze at {t:.1} s ({}), not counted", phase(t)),
            (Some(t), None) => format!("at {t:.1} s ({})", phase(t)),
            (None, None) => "no".into(),
        }
    }

    /// The pilot's phase at time `t`.
    fn phase_at(&self, t: f64) -> Option<PumpingPhase> {
        self.series
            .iter()
            .take_while(|(time, _, _)| *time <= t + 1e-9)
            .last()
            .map(|(_, phase, _)| *phase)
    }

    /// The mean of `f` over the counted cycles (NaN with none).
    fn mean(&self, f: impl Fn(&CycleRecord) -> f64) -> f64 {
        let c = self.counted();
        c.iter().map(f).sum::<f64>() / c.len() as f64
    }
}

/// The plan at wind `speed`: the forces scaled with its square from the
/// plan's 6 m/s, the reel-out force at most [`RATED_FORCE`].
pub fn plan_at(speed: f64) -> PumpingPlan {
    let base = PumpingPlan::power_kite();
    let f = (speed / PLAN_WIND).powi(2);
    PumpingPlan {
        reel_out_force: (base.reel_out_force * f).min(RATED_FORCE),
        reel_in_force: base.reel_in_force * f,
        ..base
    }
}

/// Loyd's limit at a wind: the power (W), and the trim's C_L and C_D.
pub type Loyd = (f64, f64, f64);

/// Loyd's crosswind limit `(2/27) rho A v^3 C_L (C_L / C_D)^2` for the
/// design trimmed at `speed` (its sails' area and coefficients there), W;
/// with the trim's C_L and C_D.
pub fn loyd_limit(lab: &Lab, speed: f64) -> Result<Loyd, String> {
    let (mut sim, id) = crate::envelope::kite_sim(lab, lab.design.size, speed)?;
    sim.trim(&Default::default()).map_err(|e| e.to_string())?;
    let aero = sim
        .kite_aero_in_mean_wind(id)
        .ok_or("the kite has no aerodynamics")?;
    let rho = sim.settings().air_density;
    let (c_l, c_d) = (aero.lift_coefficient(rho), aero.drag_coefficient(rho));
    let p = 2.0 / 27.0 * rho * aero.area * speed.powi(3) * c_l * (c_l / c_d).powi(2);
    Ok((p, c_l, c_d))
}

fn fly(lab: &Lab, speed: f64, wind: WindCase, seed: u64, plan: &PowerPlan) -> PowerRun {
    let mut lab = lab.clone();
    lab.wind_speed = speed;
    let mut flight = lab.flight(lab.design.size, wind, JOIN_AT + plan.seconds);
    flight.seed = seed;
    if let Some(t) = &mut flight.turbulence {
        t.seed = seed;
    }
    let pumping = plan_at(speed);
    let mut joined = false;
    let mut series = Vec::new();
    let mut cycles = Vec::new();
    let mut frozen_at = None;
    let record = flight.run_piloted(
        |world, kite, t| {
            if !joined && t >= JOIN_AT {
                let pilot = PumpingPilot::new(pumping, MACHINE).expect("a checked plan");
                world.entity_mut(kite).insert(pilot);
                joined = true;
            }
        },
        |world, kite, _, s| {
            let Some(pilot) = world.get::<PumpingPilot>(kite) else {
                return true;
            };
            let tether = world.get::<Kite>(kite).map(|k| k.tether);
            let length = tether
                .and_then(|t| world.get::<Tether>(t))
                .map_or(f64::NAN, |t| t.rest_length);
            if let Some(w) = tether.and_then(|t| world.get::<TetherWinch>(t)) {
                let w = w.0;
                series.push((
                    s.time,
                    pilot.cycle.phase(),
                    [
                        w.force,
                        w.reel_speed(),
                        w.power,
                        w.energy,
                        length,
                        s.elevation,
                        s.steering_angle,
                    ],
                ));
            }
            if pilot.cycle.cycles().len() != cycles.len() {
                cycles = pilot.cycle.cycles().to_vec();
            }
            if let FlightState::Frozen { at } = s.state {
                frozen_at.get_or_insert(at);
                return false;
            }
            !matches!(s.state, FlightState::Crashed { .. })
        },
        |_| {},
    );
    PowerRun {
        speed,
        wind,
        seed,
        cycles,
        series,
        smallest_margin: record
            .smallest_margin
            .as_ref()
            .map_or(f64::INFINITY, |m| m.margin()),
        crashed_at: record.crashed_at,
        frozen_at,
        failure: failure(
            &format!(
                "the pumping cycle at {speed} m/s in {} (seed {seed})",
                wind.name()
            ),
            &record,
        ),
    }
}

/// Flies every wind speed in every wind (each seed of every wind but the
/// steady one) on both cores, writes `power.csv`, `power_cycle.csv`,
/// `power.png`, `power_cycle.png` and `power.md`, and returns the markdown.
/// An error if a run failed (froze or went non-finite) or no run at 8 m/s
/// in steady wind finished a cycle.
pub fn power_study(lab: &Lab, plan: &PowerPlan) -> Result<String, String> {
    if plan.speeds.is_empty() || plan.winds.is_empty() || plan.seeds == 0 {
        return Err("the power study needs at least one speed, one wind and one seed".into());
    }
    for &v in &plan.speeds {
        plan_at(v).check()?;
    }
    let mut cases = Vec::new();
    for &w in &plan.winds {
        let seeds = if w == WindCase::Steady { 1 } else { plan.seeds };
        for &v in &plan.speeds {
            for k in 0..seeds {
                cases.push((v, w, lab.seed.wrapping_add(k)));
            }
        }
    }
    let runs = crate::parallel::map(lab.threads, &cases, "pumping", |&(v, w, seed)| {
        fly(lab, v, w, seed, plan)
    });
    let loyd: Vec<(f64, Result<Loyd, String>)> = plan
        .speeds
        .iter()
        .map(|&v| (v, loyd_limit(lab, v)))
        .collect();
    let loyd_at = |v: f64| {
        loyd.iter()
            .find(|(s, _)| *s == v)
            .and_then(|(_, r)| r.as_ref().ok())
            .copied()
    };
    write_runs_csv(lab, &runs, &loyd_at)?;
    let md = table(lab, plan, &runs, &loyd_at);
    std::fs::write(lab.out.join("power.md"), &md).map_err(|e| e.to_string())?;
    plot_curve(lab, plan, &runs, &loyd_at)?;
    plot_cycle(lab, &runs)?;
    let failures: Vec<String> = runs.iter().filter_map(|r| r.failure.clone()).collect();
    if !failures.is_empty() {
        return Err(format!("{md}\n{}", failures.join("; ")));
    }
    Ok(md)
}

type LoydAt<'a> = dyn Fn(f64) -> Option<Loyd> + 'a;

fn write_runs_csv(lab: &Lab, runs: &[PowerRun], loyd_at: &LoydAt) -> Result<(), String> {
    let mut csv = String::from(
        "wind_m_s,wind,seed,cycles,mean_power_w,reel_out_speed_m_s,reel_in_speed_m_s,peak_force_n,duty_cycle,smallest_margin,loyd_w,ratio_to_loyd,crashed_at_s,crashed_in,froze_at_s\n",
    );
    for r in runs {
        let loyd = loyd_at(r.speed).map_or(f64::NAN, |l| l.0);
        let m = r.measures();
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.speed,
            r.wind.column(),
            r.seed,
            r.cycles.len(),
            m[0],
            m[1],
            m[2],
            m[3],
            m[4],
            r.smallest_margin,
            loyd,
            r.mean_power() / loyd,
            r.crashed_at.map_or(String::new(), |t| t.to_string()),
            r.crash_phase().map_or("", PumpingPhase::name),
            r.frozen_at.map_or(String::new(), |t| t.to_string()),
        );
    }
    std::fs::write(lab.out.join("power.csv"), csv).map_err(|e| e.to_string())?;
    let Some(r) = shown_cycle_run(runs) else {
        return Ok(());
    };
    let mut csv = String::from(
        "time_s,phase,force_n,reel_speed_m_s,power_w,energy_j,length_m,elevation_deg,azimuth_deg\n",
    );
    for (t, phase, v) in cycle_series(r) {
        let values: Vec<String> = v.iter().map(f64::to_string).collect();
        let _ = writeln!(csv, "{t},{},{}", phase.name(), values.join(","));
    }
    std::fs::write(lab.out.join("power_cycle.csv"), csv).map_err(|e| e.to_string())
}

/// The run whose cycle is shown (`power_cycle.csv`, `power_cycle.png`):
/// the steady run nearest 8 m/s.
fn shown_cycle_run(runs: &[PowerRun]) -> Option<&PowerRun> {
    runs.iter()
        .filter(|r| r.wind == WindCase::Steady)
        .min_by(|a, b| (a.speed - 8.0).abs().total_cmp(&(b.speed - 8.0).abs()))
}

/// The ticks of `r`'s counted first cycle.
fn cycle_series(r: &PowerRun) -> Vec<(f64, PumpingPhase, [f64; 7])> {
    let Some(c) = r.counted().first() else {
        return Vec::new();
    };
    let start = JOIN_AT + c.start;
    r.series
        .iter()
        .filter(|(t, _, _)| *t >= start && *t <= start + c.duration)
        .copied()
        .collect()
}

fn table(lab: &Lab, plan: &PowerPlan, runs: &[PowerRun], loyd_at: &LoydAt) -> String {
    let base = PumpingPlan::power_kite();
    let mut md = format!(
        "Pumping cycles of {} on a {} m drum: figure-eights at {:.0} deg, {:.0} wide and {:.0} \
         high, reeled out from {:.0} to {:.0} m holding {:.0} N and in holding {:.0} N at \
         {PLAN_WIND} m/s (the forces scaled with the square of the wind, the reel-out force at \
         most {RATED_FORCE} N), {:.0} s from {JOIN_AT} s. \
         Means over the cycles after the first (which starts from the launch); Loyd's limit \
         (2/27) rho A v^3 C_L (C_L/C_D)^2 for the sails' area and the trim's C_L and C_D at \
         each wind.\n\n",
        lab.design.name,
        MACHINE.radius,
        base.eight.centre.elevation,
        base.eight.width,
        base.eight.height,
        base.short,
        base.long,
        base.reel_out_force,
        base.reel_in_force,
        plan.seconds,
    );
    let _ = writeln!(
        md,
        "| wind (m/s) | wind | seed | cycles | mean power (W) | reel-out speed (m/s) | reel-in speed (m/s) | peak force (N) | duty cycle | smallest margin | trim C_L, C_D | Loyd (W) | of Loyd | crashed |"
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in runs {
        let (loyd, c_l, c_d) = loyd_at(r.speed).unwrap_or((f64::NAN, f64::NAN, f64::NAN));
        let m = r.measures();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.1} | {:.2} | {:.2} | {:.0} | {:.2} | {} | {:.3}, {:.3} | {:.0} | {:.3} | {} |",
            r.speed,
            r.wind.name(),
            r.seed,
            r.cycles.len(),
            m[0],
            m[1],
            m[2],
            m[3],
            m[4],
            if r.smallest_margin.is_finite() {
                format!("{:.2}", r.smallest_margin)
            } else {
                "none stated".into()
            },
            c_l,
            c_d,
            loyd,
            r.mean_power() / loyd,
            r.outcome(),
        );
    }
    let at8 = runs
        .iter()
        .find(|r| r.wind == WindCase::Steady && r.speed == 8.0);
    match (at8, loyd_at(8.0)) {
        (Some(r), Some((loyd, _, _))) => {
            let _ = write!(
                md,
                "\nmean power at 8 m/s: {:.1} W ({:.3} of Loyd)\n",
                r.mean_power(),
                r.mean_power() / loyd
            );
        }
        _ => {
            let _ = write!(
                md,
                "\nmean power at 8 m/s: not flown (give --speeds with 8)\n"
            );
        }
    }
    md
}

fn plot_curve(
    lab: &Lab,
    plan: &PowerPlan,
    runs: &[PowerRun],
    loyd_at: &LoydAt,
) -> Result<(), String> {
    let mut series = vec![Series {
        name: "Loyd's limit".into(),
        points: plan
            .speeds
            .iter()
            .filter_map(|&v| loyd_at(v).map(|l| (v, l.0)))
            .collect(),
        marks: vec![],
    }];
    for &w in &plan.winds {
        let points: Vec<(f64, f64)> = plan
            .speeds
            .iter()
            .filter_map(|&v| {
                let p: Vec<f64> = runs
                    .iter()
                    .filter(|r| r.wind == w && r.speed == v)
                    .map(PowerRun::mean_power)
                    .filter(|p| p.is_finite())
                    .collect();
                (!p.is_empty()).then(|| (v, p.iter().sum::<f64>() / p.len() as f64))
            })
            .collect();
        series.push(Series {
            name: format!("mean cycle power, {}", w.name()),
            points,
            marks: vec![],
        });
    }
    line_charts(
        &lab.out.join("power.png"),
        &[Panel {
            title: format!("power curve of {}", lab.design.name),
            x_label: "wind speed (m/s)".into(),
            y_label: "mean mechanical power (W)".into(),
            series,
        }],
    )
}

fn plot_cycle(lab: &Lab, runs: &[PowerRun]) -> Result<(), String> {
    let Some(r) = shown_cycle_run(runs) else {
        return Ok(());
    };
    let ticks = cycle_series(r);
    let panel = |title: &str, y: &str, k: usize| Panel {
        title: format!("{title}, one cycle at {} m/s", r.speed),
        x_label: "time (s)".into(),
        y_label: y.into(),
        series: vec![Series {
            name: title.into(),
            points: ticks.iter().map(|(t, _, v)| (*t, v[k])).collect(),
            marks: vec![],
        }],
    };
    let phase = Panel {
        title: "phase (0 reel-out, 1 to reel-in, 2 reel-in, 3 to reel-out)".into(),
        x_label: "time (s)".into(),
        y_label: "phase".into(),
        series: vec![Series {
            name: "phase".into(),
            points: ticks
                .iter()
                .map(|(t, p, _)| {
                    let k = match p {
                        PumpingPhase::ReelOut => 0.0,
                        PumpingPhase::ToReelIn => 1.0,
                        PumpingPhase::ReelIn => 2.0,
                        PumpingPhase::ToReelOut => 3.0,
                    };
                    (*t, k)
                })
                .collect(),
            marks: vec![],
        }],
    };
    line_charts(
        &lab.out.join("power_cycle.png"),
        &[
            panel("force at the drum", "N", 0),
            panel("reel speed", "m/s", 1),
            panel("power", "W", 2),
            panel("energy", "J", 3),
            panel("elevation", "deg", 5),
            phase,
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(cycles: usize, crashed_at: Option<f64>, frozen_at: Option<f64>) -> PowerRun {
        let cycle = |k: usize| CycleRecord {
            start: 100.0 * k as f64,
            duration: 100.0,
            energy: 1000.0 * (k + 1) as f64,
            peak_force: 200.0,
            ..CycleRecord::default()
        };
        PowerRun {
            speed: 8.0,
            wind: WindCase::Steady,
            seed: 1,
            cycles: (0..cycles).map(cycle).collect(),
            series: vec![
                (0.0, PumpingPhase::ReelOut, [0.0; 7]),
                (150.0, PumpingPhase::ReelIn, [0.0; 7]),
            ],
            smallest_margin: f64::INFINITY,
            crashed_at,
            frozen_at,
            failure: None,
        }
    }

    #[test]
    fn a_run_counts_its_cycles_after_the_first_unless_the_engine_froze_it() {
        // Cycles of 2 and 3 kJ over 100 s each, the first left out: 25 W.
        let flown = run(3, None, None);
        assert_eq!(flown.counted().len(), 2);
        assert!((flown.mean_power() - 25.0).abs() < 1e-12);
        assert_eq!(flown.outcome(), "no");
        // A crash keeps the cycles before it and names its phase.
        let crashed = run(3, Some(160.0), None);
        assert_eq!(crashed.counted().len(), 2);
        assert_eq!(crashed.outcome(), "at 160.0 s (reel-in)");
        // A frozen run's cycles may hold the blow-up's energy: none count,
        // and every figure is not a number rather than a wrong one.
        let frozen = run(3, None, Some(160.0));
        assert!(frozen.counted().is_empty());
        assert!(frozen.measures().iter().all(|m| m.is_nan()));
        assert_eq!(frozen.outcome(), "froze at 160.0 s (reel-in), not counted");
    }
}
