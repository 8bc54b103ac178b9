//! `foils`: lift and drag of both foil models against the angle of attack,
//! and the design's sails' operating points.

use super::options::*;
use airtens_lab::experiments::Lab;
use clap::Args;

/// The foil models' curves.
#[derive(Args, Clone)]
pub struct Foils {
    #[command(flatten)]
    pub kite: KiteOptions,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub step: StepOptions,
    #[command(flatten)]
    pub wind: WindOptions,
    #[command(flatten)]
    pub output: Output,
}

impl Foils {
    /// The lab these options describe.
    fn lab(&self) -> Result<Lab, String> {
        LabOptions {
            kite: Some(&self.kite),
            foil: Some(&self.foil),
            step: Some(&self.step),
            wind: Some(&self.wind),
            output: Some(&self.output),
            ..LabOptions::default()
        }
        .lab()
    }

    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let lab = &self.lab()?;
        airtens_lab::foil_curves::foil_curves(lab)?;
        let depowers: &[f64] = if lab.design.depower.is_some() {
            &[0.0, 1.0]
        } else {
            &[0.0]
        };
        for &depower in depowers {
            let points = airtens_lab::foil_curves::operating_points(lab, 60.0, depower);
            println!(
                "| sail of the {} m kite, steady {} m/s, 60 s, depower {depower} | angle of attack (deg) | aspect ratio |",
                lab.design.size, lab.wind_speed
            );
            println!("|---|---|---|");
            for (name, alpha, aspect) in &points.sails {
                println!("| {name} | {alpha:.1} | {aspect:.2} |");
            }
            println!(
                "the sails at depower {depower}: lift {:.2} N, drag {:.2} N, lift over drag {:.2}\n",
                points.lift,
                points.drag,
                points.lift / points.drag
            );
        }
        super::wrote(lab, &["foils.csv", "foils.png"]);
        Ok(())
    }
}
