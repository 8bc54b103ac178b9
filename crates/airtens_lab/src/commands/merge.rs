//! `merge`: joins sweep shard files into sweep.csv and sweep.png. It reads
//! no design and flies nothing.

use super::options::Output;
use clap::Args;
use std::path::PathBuf;

/// Joins shard files.
#[derive(Args, Clone)]
pub struct Merge {
    /// The shard files (sweep.shard-I-of-N.csv), or folders holding them (a
    /// Slurm job's output folder).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub output: Output,
}

impl Merge {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let out = &self.output.out;
        std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
        for path in airtens_lab::sweep::merge(out, &self.files)? {
            println!("wrote {}", path.display());
        }
        Ok(())
    }
}
