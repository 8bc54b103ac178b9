//! `airtens_lab`: the report's experiments from the command line.
//!
//! ```text
//! airtens_lab stability   # Figure 3: oscillation by kite size
//! airtens_lab steer       # Figure 4: steering angle during a turn
//! airtens_lab tensions    # Figure 5: cable tensions during the turn
//! airtens_lab reproduce   # all three and summary.md
//! ```

use airtens_lab::experiments::{
    Lab, convergence, fly_turn, stability, write_steer, write_tensions,
};
use airtens_lab::summary::summary;
use airtens_physics::design::KiteDesign;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    version,
    about = "Reproduces the tensegrity-kite report's experiments: CSV data and PNG plots"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    common: Common,
}

#[derive(Args)]
struct Common {
    /// Kite design file.
    #[arg(long, global = true, default_value = "assets/kites/reference.kite.ron")]
    design: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, global = true, default_value = "out")]
    out: PathBuf,
    /// Seed of the wind noise.
    #[arg(long, global = true, default_value_t = 1)]
    seed: u64,
    /// Nodes per rod.
    #[arg(long, global = true, default_value_t = 10)]
    nodes: usize,
    /// Physics step, s (the same for every size, so the report's per-step noise compares).
    #[arg(long, global = true, default_value_t = 1.25e-4)]
    dt: f64,
    /// Mean wind speed, m/s.
    #[arg(long, global = true, default_value_t = 6.0)]
    wind: f64,
    /// Lowest speed of the report's uniform noise, m/s.
    #[arg(long, global = true, default_value_t = 5.0)]
    noise_min: f64,
    /// Highest speed of the report's uniform noise, m/s.
    #[arg(long, global = true, default_value_t = 7.0)]
    noise_max: f64,
    /// Gusts: standard deviation of the speed, m/s (0.58 matches the uniform 5-7 noise).
    #[arg(long, global = true, default_value_t = 0.58)]
    gust_speed: f64,
    /// Gusts: standard deviation of the direction, degrees.
    #[arg(long, global = true, default_value_t = 5.0)]
    gust_direction: f64,
    /// Gusts: correlation time, s.
    #[arg(long, global = true, default_value_t = 2.0)]
    gust_time: f64,
    /// Worker threads (0: one per core).
    #[arg(long, global = true, default_value_t = 0)]
    threads: usize,
}

#[derive(Subcommand)]
enum Command {
    /// The size study (section 3.2.1, Figure 3).
    Stability(StabilityArgs),
    /// The turn (section 3.2.2, Figure 4).
    Steer(TurnArgs),
    /// Cable tensions during the turn (Figure 5).
    Tensions(TurnArgs),
    /// The held steering angle and tether tension at several N (convergence in N).
    Converge {
        /// Nodes per rod to compare.
        #[arg(long, value_delimiter = ',', default_value = "10,20,40")]
        resolutions: Vec<usize>,
        /// Seconds of full input from launch.
        #[arg(long, default_value_t = 60.0)]
        duration: f64,
    },
    /// All three, and summary.md beside the report's figures.
    Reproduce {
        #[command(flatten)]
        stability: StabilityArgs,
        #[command(flatten)]
        turn: TurnArgs,
    },
}

#[derive(Args, Clone)]
struct StabilityArgs {
    /// Kite sizes (spine length), m.
    #[arg(long, value_delimiter = ',', default_value = "2.9,3.3,3.9,5.8")]
    sizes: Vec<f64>,
    /// Simulated seconds per size.
    #[arg(long, default_value_t = 120.0)]
    duration: f64,
    /// Sideways launch offset of the size study, degrees (excites the
    /// sideways modes that speed-only noise cannot).
    #[arg(long, default_value_t = 10.0)]
    yaw_kick: f64,
}

#[derive(Args, Clone)]
struct TurnArgs {
    /// When full right input starts, s.
    #[arg(long, default_value_t = 20.0)]
    turn_start: f64,
    /// When it is released, s.
    #[arg(long, default_value_t = 100.0)]
    turn_end: f64,
    /// Simulated seconds.
    #[arg(long, default_value_t = 160.0)]
    turn_duration: f64,
}

/// Seconds at the start left out of the summary's measures (launch transient).
const SETTLE: f64 = 20.0;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    let c = &cli.common;
    let design = KiteDesign::load(&c.design).map_err(|e| e.to_string())?;
    if c.nodes < 3 {
        return Err(format!("--nodes must be at least 3, got {}", c.nodes));
    }
    if !(c.dt > 0.0 && c.dt <= 1e-3) {
        return Err(format!("--dt must be in (0, 1e-3] s, got {}", c.dt));
    }
    std::fs::create_dir_all(&c.out).map_err(|e| format!("{}: {e}", c.out.display()))?;
    let lab = Lab {
        design,
        nodes: c.nodes,
        dt: c.dt,
        seed: c.seed,
        wind_speed: c.wind,
        noise: (c.noise_min, c.noise_max),
        gusts: (c.gust_speed, c.gust_direction, c.gust_time),
        yaw_kick: 0.0,
        threads: c.threads,
        out: c.out.clone(),
    };
    let turn_of = |t: &TurnArgs| fly_turn(&lab, (t.turn_start, t.turn_end), t.turn_duration);
    let wrote = |names: &[&str]| {
        for n in names {
            println!("wrote {}", lab.out.join(n).display());
        }
    };
    match &cli.command {
        Command::Stability(s) => {
            let runs = stability(&lab.with_yaw_kick(s.yaw_kick), &s.sizes, s.duration)?;
            for r in &runs {
                println!(
                    "{:>12} {:>4} m: {}, oscillation span {:.2} m",
                    r.wind,
                    r.size,
                    r.record
                        .crashed_at
                        .map_or("no crash".into(), |t| format!("crashed at {t:.1} s")),
                    r.oscillation_span(SETTLE)
                );
            }
            wrote(&["stability.csv", "stability.png"]);
        }
        Command::Steer(t) => {
            let runs = turn_of(t);
            write_steer(&lab, &runs)?;
            wrote(&["steer.csv", "steer.png"]);
        }
        Command::Tensions(t) => {
            let runs = turn_of(t);
            write_tensions(&lab, &runs)?;
            wrote(&["tensions.csv", "tensions.png"]);
        }
        Command::Converge {
            resolutions,
            duration,
        } => {
            let runs = convergence(&lab, resolutions, *duration);
            println!("| N | dt (ms) | steering angle (deg) | tether tension (N) | wall (s) |");
            println!("|---|---|---|---|---|");
            for r in &runs {
                println!(
                    "| {} | {:.4} | {:.3} | {:.2} | {:.1} |",
                    r.nodes,
                    r.dt * 1e3,
                    r.angle,
                    r.tension,
                    r.wall
                );
            }
        }
        Command::Reproduce { stability: s, turn } => {
            let runs = stability(&lab.with_yaw_kick(s.yaw_kick), &s.sizes, s.duration)?;
            let turn = turn_of(turn);
            write_steer(&lab, &turn)?;
            write_tensions(&lab, &turn)?;
            let md = summary(&runs, &turn, SETTLE, lab.dt);
            std::fs::write(lab.out.join("summary.md"), &md).map_err(|e| e.to_string())?;
            print!("{md}");
            wrote(&[
                "stability.csv",
                "stability.png",
                "steer.csv",
                "steer.png",
                "tensions.csv",
                "tensions.png",
                "summary.md",
            ]);
        }
    }
    Ok(())
}
