//! `wind`: the turbulence field against its model (standard deviations,
//! spectra, cross-wind correlation, slices and cost). It flies no kite.

use super::options::*;
use airtens_lab::experiments::Lab;
use airtens_physics::design::KiteDesign;
use clap::Args;

/// The turbulence report.
#[derive(Args, Clone)]
pub struct Wind {
    #[command(flatten)]
    pub seed: SeedOption,
    #[command(flatten)]
    pub speed: WindSpeedOption,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub grid: TurbulenceGridOptions,
    #[command(flatten)]
    pub output: Output,
}

impl Wind {
    /// The lab these options describe.
    fn lab(&self) -> Result<Lab, String> {
        // (The field's shear is not part of the report.)
        let wind = WindOptions {
            speed: self.speed.clone(),
            ..defaults()
        };
        LabOptions {
            seed: Some(&self.seed),
            wind: Some(&wind),
            turbulence: Some(&self.turbulence),
            grid: Some(&self.grid),
            output: Some(&self.output),
            ..LabOptions::default()
        }
        .lab_of(reference()?)
    }

    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let lab = &self.lab()?;
        print!("{}", airtens_lab::turbulence::turbulence_report(lab)?);
        super::wrote(
            lab,
            &[
                "turbulence.md",
                "turbulence_spectra.csv",
                "turbulence_spectra.png",
                "turbulence_correlation.csv",
                "turbulence_correlation.png",
                "turbulence_slices.png",
            ],
        );
        Ok(())
    }
}

/// The lab's design for a command that flies no kite (the reference one,
/// built in).
fn reference() -> Result<KiteDesign, String> {
    KiteDesign::from_ron(
        include_str!("../../assets/reference.kite.ron"),
        "reference.kite.ron",
    )
    .map_err(|e| e.to_string())
}
