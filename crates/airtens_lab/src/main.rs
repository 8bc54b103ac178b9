//! `airtens_lab`: the report's experiments from the command line.
//!
//! ```text
//! airtens_lab stability   # Figure 3: oscillation by kite size
//! airtens_lab steer       # Figure 4: steering angle during a turn
//! airtens_lab tensions    # Figure 5: cable tensions during the turn
//! airtens_lab reproduce   # all three and summary.md
//! airtens_lab wind        # the turbulence field against its model
//! airtens_lab foils       # both foil models' lift and drag
//! airtens_lab trim        # the trim and modes at --wind
//! airtens_lab envelope    # trim, stability and flights from 2 to 14 m/s
//! airtens_lab line        # the tether's weight and drag at 30 and 100 m
//! airtens_lab impact      # tensegrity against rigid into a wall, a pole, the ground
//! airtens_lab track       # the steering-angle hold's step response
//! airtens_lab track --figure-eight  # figure-eights on the wind window
//! airtens_lab --design assets/kites/power.kite.ron power  # pumping cycles against Loyd
//! airtens_lab sweep       # every combination of parameter ranges (shardable)
//! airtens_lab merge       # sweep shards into the unsharded run's output
//! airtens_lab smallest-stable  # the smallest size that flies, by bisection
//! ```

mod commands;

use clap::{CommandFactory, Parser, Subcommand};
use std::ffi::OsString;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    version,
    about = "Reproduces the tensegrity-kite report's experiments: CSV data and PNG plots",
    long_about = "Reproduces the tensegrity-kite report's experiments: CSV data and PNG plots.\n\n\
                  Each command takes only the options it uses (`airtens_lab COMMAND --help`). \
                  Options may come before the command too, as in `airtens_lab --dt 0.004 steer`."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The size study (section 3.2.1, Figure 3).
    Stability(commands::stability::Stability),
    /// The turn (section 3.2.2, Figure 4).
    Steer(commands::turn::Turn),
    /// Cable tensions during the turn (Figure 5).
    Tensions(commands::turn::Turn),
    /// The held steering angle and tether tension at several N (convergence in N).
    Converge(commands::converge::Converge),
    /// Speed: time per step, stable step and accuracy at several N with both
    /// integrators; cost per kite as kites are added; memory per kite.
    Bench(commands::bench::Bench),
    /// The turbulence field against its model: standard deviations,
    /// spectra, cross-wind correlation, slices and cost.
    Wind(commands::wind::Wind),
    /// Lift and drag of both foil models against the angle of attack.
    Foils(commands::foils::Foils),
    /// The trim at --wind (a Newton solve on the whole structure) and the
    /// modes there, least stable first.
    Trim(commands::trim::Trim),
    /// The flight envelope: trim, least-damped mode and flights against
    /// wind speed (and size).
    Envelope(commands::envelope::Envelope),
    /// The collision study: the reference kite and a rigid one into a wall,
    /// a pole and the ground, over seeded orientations and speeds.
    Impact(commands::impact::Impact),
    /// The tether's weight and drag: the kite on a massless line, a
    /// sagging chain and a chain in the wind, at each length.
    Line(commands::line::Line),
    /// The steering-angle hold's step response against open-loop full
    /// input, in steady wind and gusts.
    Track(commands::track::Track),
    /// Pumping cycles of a power kite at several wind speeds, in steady
    /// wind and IEC turbulence: mean cycle power, reel speeds, peak force,
    /// duty cycle and the ratio to Loyd's crosswind limit.
    Power(commands::power::Power),
    /// Every combination of parameter ranges and seeds, one CSV row per
    /// run (sweep.csv, and sweep.png for two parameters), or one shard of
    /// it (--shard I/N, or a Slurm array's or an indexed Job's index).
    Sweep(commands::sweep::Sweep),
    /// The smallest size that flies the whole run in every seed, by
    /// bisection.
    SmallestStable(commands::smallest::SmallestStable),
    /// Joins sweep shard files into sweep.csv and sweep.png in --out.
    Merge(commands::merge::Merge),
    /// All three, and summary.md beside the report's figures.
    Reproduce(commands::reproduce::Reproduce),
}

fn main() -> ExitCode {
    exit_on_closed_stdout();
    let cli = Cli::parse_from(command_first(std::env::args_os().collect()));
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => match e.strip_prefix(airtens_lab::sweep::USAGE) {
            // A command line that cannot be carried out: exit code 2.
            Some(usage) => {
                eprintln!("error: {usage}");
                ExitCode::from(2)
            }
            None => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

/// The shell's exit code for a program whose output pipe was closed
/// (128 + SIGPIPE).
const BROKEN_PIPE_EXIT: i32 = 141;

/// A closed standard output (`airtens_lab bench | head`) makes printing
/// panic: the program then says so in one line on stderr and exits with
/// [`BROKEN_PIPE_EXIT`] (the files it wrote before stay; what it had still
/// to do is not done). Every other panic is reported as usual.
fn exit_on_closed_stdout() {
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info.payload_as_str().unwrap_or_default();
        // (The panic names the OS's error: "Broken pipe (os error 32)".)
        if message.starts_with("failed printing to stdout")
            && message.to_ascii_lowercase().contains("broken pipe")
        {
            eprintln!("error: standard output was closed (broken pipe); stopped");
            std::process::exit(BROKEN_PIPE_EXIT);
        }
        report(info);
    }));
}

/// The command line with the options given before the command moved after
/// it (`airtens_lab --dt 0.004 steer` is `airtens_lab steer --dt 0.004`):
/// every option there takes one value, as `--flag VALUE` or `--flag=VALUE`.
/// Anything else (no command, `--help`, a word that is not a command) is
/// left for clap to parse and explain.
fn command_first(args: Vec<OsString>) -> Vec<OsString> {
    let cli = Cli::command();
    let is_command = |word: &str| {
        cli.get_subcommands()
            .any(|c| c.get_name() == word || c.get_all_aliases().any(|a| a == word))
    };
    let mut i = 1;
    while i < args.len() {
        let word = args[i].to_string_lossy();
        if is_command(&word) {
            break;
        }
        if !word.starts_with("--") || matches!(word.as_ref(), "--help" | "--version") {
            return args;
        }
        i += if word.contains('=') { 1 } else { 2 };
    }
    if i <= 1 || i >= args.len() {
        return args;
    }
    let mut moved = vec![args[0].clone(), args[i].clone()];
    moved.extend_from_slice(&args[1..i]);
    moved.extend_from_slice(&args[i + 1..]);
    moved
}

/// Runs the command.
fn run(cli: Cli) -> Result<(), String> {
    match &cli.command {
        Command::Stability(c) => c.run(),
        Command::Steer(c) => c.run(false),
        Command::Tensions(c) => c.run(true),
        Command::Converge(c) => c.run(),
        Command::Bench(c) => c.run(),
        Command::Wind(c) => c.run(),
        Command::Foils(c) => c.run(),
        Command::Trim(c) => c.run(),
        Command::Envelope(c) => c.run(),
        Command::Impact(c) => c.run(),
        Command::Line(c) => c.run(),
        Command::Track(c) => c.run(),
        Command::Power(c) => c.run(),
        Command::Sweep(c) => c.run(),
        Command::SmallestStable(c) => c.run(),
        Command::Merge(c) => c.run(),
        Command::Reproduce(c) => c.run(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;
    use clap::error::ErrorKind;

    /// Every option that takes a value refuses `NaN` unless it takes a
    /// name, a path or a list of words: an option for a number added
    /// without its check at the door fails here.
    #[test]
    fn every_numeric_option_refuses_nan() {
        let words = ["design", "out", "param", "shard"];
        let cli = Cli::command();
        let mut refused = 0;
        for sub in cli.get_subcommands() {
            for arg in sub.get_arguments() {
                let Some(long) = arg.get_long() else { continue };
                if !arg.get_action().takes_values() {
                    continue;
                }
                let flag = format!("--{long}=NaN");
                let args = ["airtens_lab", sub.get_name(), flag.as_str()];
                let kind = Cli::try_parse_from(args).err().map(|e| e.kind());
                let refused_here = matches!(
                    kind,
                    Some(ErrorKind::ValueValidation | ErrorKind::InvalidValue)
                );
                assert!(
                    refused_here || words.contains(&long),
                    "{} --{long} takes NaN ({kind:?})",
                    sub.get_name()
                );
                refused += usize::from(refused_here);
            }
        }
        assert!(refused > 100, "{refused} refusals");
    }

    /// A seeded fuzz of whole command lines: 5,000 draws of a command and up
    /// to four of its options (its own and the shared groups it takes), with values inside, on and
    /// past every range, malformed lists and words. Each parses, or is
    /// refused with an error that names the flag; none that parses took a
    /// non-finite number for an option that is not a word.
    #[test]
    fn thousands_of_drawn_command_lines_parse_or_name_the_flag() {
        use rand::{RngExt, SeedableRng};
        let words = ["design", "out", "param", "shard"];
        let values = [
            "NaN",
            "inf",
            "-inf",
            "0",
            "-0",
            "1",
            "-1",
            "1e308",
            "1e-308",
            "0.5",
            "6",
            "60",
            "61",
            "200",
            "201",
            "3",
            "2",
            "x",
            "",
            "1,2",
            "1,,2",
            "a,b",
            "2,14,0.25",
            "power:0.2",
            "log:NaN",
            "steady",
            "noise,gusts",
            "implicit",
            "A+",
            "0/4",
            "5/4",
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let cli = Cli::command();
        let long = |a: &clap::Arg| a.get_long().is_some();
        let commands: Vec<clap::Command> = cli.get_subcommands().cloned().collect();
        let (mut parsed, mut refused) = (0, 0);
        for _ in 0..5000 {
            let command = &commands[rng.random_range(0..commands.len())];
            let own: Vec<clap::Arg> = command
                .get_arguments()
                .filter(|a| long(a))
                .cloned()
                .collect();
            let mut args = vec!["airtens_lab".to_owned(), command.get_name().to_owned()];
            let mut non_finite = Vec::new();
            for _ in 0..rng.random_range(0..5) {
                if own.is_empty() {
                    break;
                }
                let arg = &own[rng.random_range(0..own.len())];
                let name = arg.get_long().expect("a long flag");
                if arg.get_action().takes_values() {
                    let value = values[rng.random_range(0..values.len())];
                    if value.parse::<f64>().is_ok_and(|x| !x.is_finite()) && !words.contains(&name)
                    {
                        non_finite.push(name);
                    }
                    args.push(format!("--{name}={value}"));
                } else {
                    args.push(format!("--{name}"));
                }
            }
            match Cli::try_parse_from(&args) {
                Ok(_) => {
                    parsed += 1;
                    assert!(
                        non_finite.is_empty(),
                        "{args:?} took a non-finite {non_finite:?}"
                    );
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::ValueValidation | ErrorKind::InvalidValue
                    ) =>
                {
                    refused += 1;
                    let text = e.to_string();
                    assert!(
                        text.contains("'--"),
                        "{args:?}: the refusal names no flag: {text}"
                    );
                }
                Err(_) => {}
            }
        }
        assert!(
            parsed > 500 && refused > 500,
            "{parsed} parsed, {refused} refused"
        );
    }

    /// Options before the command are moved after it, values that are
    /// command names included; anything else is left as it was.
    #[test]
    fn options_before_the_command_are_moved_after_it() {
        let words = |s: &str| s.split(' ').map(OsString::from).collect::<Vec<_>>();
        let moved = |s: &str| command_first(words(s));
        assert_eq!(
            moved("lab --dt 0.004 --out sweep sweep --param x"),
            words("lab sweep --dt 0.004 --out sweep --param x")
        );
        assert_eq!(moved("lab --wind=8 steer"), words("lab steer --wind=8"));
        for same in [
            "lab steer --dt 0.004",
            "lab --help",
            "lab --dt 0.004",
            "lab",
            "lab -x steer",
        ] {
            assert_eq!(moved(same), words(same), "{same}");
        }
        // Each command's help lists only its own options.
        let help = |name: &str| {
            Cli::command()
                .find_subcommand_mut(name)
                .expect("a command")
                .render_long_help()
                .to_string()
        };
        assert!(help("wind").contains("--turbulence-cells"));
        assert!(!help("wind").contains("--nodes"));
        assert!(!help("merge").contains("--wind"));
        assert!(!help("impact").contains("--winds"));
        assert!(help("stability").contains("--winds"));
    }

    /// Every command's defaults pass their own range checks (clap parses a
    /// default through the option's parser).
    #[test]
    fn every_commands_defaults_pass_the_checks_at_the_door() {
        let names: Vec<String> = Cli::command()
            .get_subcommands()
            .map(|c| c.get_name().to_owned())
            .collect();
        assert!(names.len() > 10, "{names:?}");
        for name in names {
            if let Err(e) = Cli::try_parse_from(["airtens_lab", &name]) {
                assert!(
                    !matches!(
                        e.kind(),
                        ErrorKind::ValueValidation | ErrorKind::InvalidValue
                    ),
                    "{name}: {e}"
                );
            }
        }
    }
}
