//! `track`: the steering-angle hold's step response against open-loop full
//! input in steady wind and gusts, or figure-eights (`--figure-eight`).

use super::options::*;
use airtens_lab::checked::{above, count, within};
use clap::Args;

/// The angle hold's step response, or figure-eights.
#[derive(Args, Clone)]
pub struct Track {
    #[command(flatten)]
    pub args: TrackArgs,
    #[command(flatten)]
    pub groups: KiteGroups,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub step: StepOptions,
    #[command(flatten)]
    pub wind: WindOptions,
    #[command(flatten)]
    pub gusts: GustOptions,
    #[command(flatten)]
    pub winds: WindsOption,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub grid: TurbulenceGridOptions,
}

impl Track {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let lab = &self.groups.turbulent_lab(
            &self.foil,
            &self.step,
            Some(&self.wind),
            Some(&self.gusts),
            (&self.turbulence, &self.grid),
        )?;
        let a = &self.args;
        let TrackArgs {
            target,
            authority,
            delay,
            lag,
            figure_eight,
            centre_azimuth,
            centre_elevation,
            width,
            height,
            period,
            look_ahead,
            minutes,
            seeds,
        } = a;
        let tuning = airtens_lab::track::Tuning {
            authority: *authority,
            delay: *delay,
            lag: *lag,
        };
        if *figure_eight {
            let path = airtens_physics::control::guidance::FigureEight {
                centre: airtens_physics::control::guidance::WindowPoint {
                    azimuth: *centre_azimuth,
                    elevation: *centre_elevation,
                },
                width: *width,
                height: *height,
            };
            path.check()
                .map_err(|e| format!("{}{e}", airtens_lab::sweep::USAGE))?;
            let plan = airtens_lab::eights::EightPlan {
                path,
                period: *period,
                look_ahead: *look_ahead,
                tuning,
                duration: airtens_lab::eights::JOIN_AT + 60.0 * minutes,
                winds: self.winds.winds(
                    self.step.dt,
                    &[
                        airtens_lab::experiments::WindCase::Steady,
                        airtens_lab::experiments::WindCase::Gusts,
                    ],
                )?,
                seeds: *seeds,
            };
            let md = airtens_lab::eights::eights_study(lab, &plan)?;
            print!("{md}");
            super::wrote(lab, &["eights.csv", "eights.md", "eights.png"]);
            return Ok(());
        }
        if self.winds.winds.is_some() || *seeds != 1 {
            return Err(format!(
                "{}--winds and --seeds are for --figure-eight; the step response flies steady \
                 wind and gusts",
                airtens_lab::sweep::USAGE
            ));
        }
        if !target.is_finite() || *target == 0.0 {
            return Err(format!("--target must be finite and not 0, got {target}"));
        }
        let md = airtens_lab::track::track_study(lab, *target, tuning)?;
        print!("{md}");
        super::wrote(lab, &["track.csv", "track.md", "track.png"]);
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct TrackArgs {
    /// The step, degrees.
    #[arg(long, default_value_t = 15.0, value_parser = within(-90.0, 90.0, "degrees"))]
    pub target: f64,
    /// The kite's steady angle at full input, degrees (for the tuning).
    #[arg(long, default_value_t = 20.0, value_parser = above(0.0, 90.0, "degrees"))]
    pub authority: f64,
    /// Its dead time after a step of the input, s.
    #[arg(long, default_value_t = 2.0, value_parser = above(0.0, 600.0, "s"))]
    pub delay: f64,
    /// Its time constant after the dead time, s.
    #[arg(long, default_value_t = 2.0, value_parser = above(0.0, 3600.0, "s"))]
    pub lag: f64,
    /// Fly figure-eights instead of the step (eights.csv, .md, .png).
    #[arg(long)]
    pub figure_eight: bool,
    /// The eight's centre: azimuth, degrees.
    #[arg(long, default_value_t = 0.0, value_parser = within(-90.0, 90.0, "degrees"))]
    pub centre_azimuth: f64,
    /// The eight's centre: elevation, degrees.
    #[arg(long, default_value_t = 62.0, value_parser = within(0.0, 90.0, "degrees"))]
    pub centre_elevation: f64,
    /// The eight's width, degrees of azimuth.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 180.0, "degrees"))]
    pub width: f64,
    /// The eight's height, degrees of elevation.
    #[arg(long, default_value_t = 8.0, value_parser = above(0.0, 90.0, "degrees"))]
    pub height: f64,
    /// Seconds per loop of the azimuth follower's target.
    #[arg(long, default_value_t = 30.0, value_parser = above(0.0, 3600.0, "s"))]
    pub period: f64,
    /// How far ahead the azimuth follower aims, in loops.
    #[arg(long, default_value_t = 0.05, value_parser = within(0.0, 1.0, "loops"))]
    pub look_ahead: f64,
    /// Minutes of figure-eights (after the 20 s climb).
    #[arg(long, default_value_t = 10.0, value_parser = above(0.0, 1e5, "minutes"))]
    pub minutes: f64,
    /// Figure-eights: wind seeds from --seed on, in every wind but the
    /// steady one.
    #[arg(long, default_value_t = 1, value_parser = count(1u64, 10_000))]
    pub seeds: u64,
}
