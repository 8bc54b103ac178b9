//! `track`: the steering-angle hold's step response against open-loop full
//! input in steady wind and gusts, or figure-eights (`--figure-eight`).

use super::options::*;
use airtens_lab::checked::{above, within};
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
}

impl Track {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, a) = (
            &self.groups.lab(
                Some(&self.foil),
                Some(&self.step),
                Some(&self.wind),
                Some(&self.gusts),
            )?,
            &self.args,
        );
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
            };
            let md = airtens_lab::eights::eights_study(lab, &plan)?;
            print!("{md}");
            super::wrote(lab, &["eights.csv", "eights.md", "eights.png"]);
            return Ok(());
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
}
