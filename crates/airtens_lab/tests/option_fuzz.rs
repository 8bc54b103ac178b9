//! A seeded, bounded fuzz of the lab's options, run as a user runs the lab:
//! short flights of the flying commands with options drawn from their whole
//! ranges and past them (NaN, infinities, negative, huge, malformed lists),
//! each in its own output folder under a deadline. Whatever is drawn, the
//! lab must not panic or hang; a refused command line exits 2 and names a
//! flag; a command that fails exits 1 and says why on stderr; and a command
//! that exits 0 wrote no NaN or infinity anywhere a number was promised (a
//! row with a NaN must be marked failed, and then the command fails).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs of the lab per seed, and the deadline of each.
const RUNS: usize = 200;
const DEADLINE: Duration = Duration::from_secs(60);

/// Numbers that sit inside, on and past the ranges the lab takes.
fn number(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> String {
    match rng.random_range(0..24) {
        0 => ["NaN", "inf", "-inf", "1e308", "-1e308", "0", "-1", "x", ""][rng.random_range(0..9)]
            .to_owned(),
        1 => format!("{}", hi * 10.0 + 1.0),
        2..=4 => format!("{lo}"),
        5..=7 => format!("{hi}"),
        _ => format!("{:.4}", rng.random_range(lo..=hi)),
    }
}

/// A comma-separated list of 1 to `most` numbers.
fn list(rng: &mut ChaCha8Rng, lo: f64, hi: f64, most: usize) -> String {
    let n = rng.random_range(1..=most);
    (0..n)
        .map(|_| number(rng, lo, hi))
        .collect::<Vec<_>>()
        .join(",")
}

/// A short flying command with some of its options drawn.
fn command_line(rng: &mut ChaCha8Rng) -> Vec<String> {
    let mut args: Vec<String> = Vec::new();
    let push = |args: &mut Vec<String>, flag: &str, value: String| {
        args.push(flag.to_owned());
        args.push(value);
    };
    let command = ["stability", "steer", "tensions", "converge"][rng.random_range(0..4)];
    args.push(command.to_owned());
    match command {
        "stability" => {
            push(&mut args, "--sizes", list(rng, 0.5, 8.0, 2));
            push(&mut args, "--duration", number(rng, 0.1, 3.0));
            if rng.random_bool(0.3) {
                push(&mut args, "--yaw-kick", number(rng, -90.0, 90.0));
            }
        }
        "steer" | "tensions" => {
            push(&mut args, "--turn-start", number(rng, 0.0, 1.0));
            push(&mut args, "--turn-end", number(rng, 0.5, 2.0));
            push(&mut args, "--turn-duration", number(rng, 0.1, 3.0));
        }
        _ => {
            push(
                &mut args,
                "--resolutions",
                list(rng, 3.0, 8.0, 2).replace('.', ""),
            );
            push(&mut args, "--duration", number(rng, 0.1, 2.0));
        }
    }
    // The shared options, each drawn now and then.
    if rng.random_bool(0.5) {
        push(
            &mut args,
            "--nodes",
            ["3", "5", "8", "12", "3", "5", "2", "x"][rng.random_range(0..8)].into(),
        );
    } else {
        push(&mut args, "--nodes", "5".into());
    }
    // (Steps over 1 ms are refused in the report's noise, a default wind.)
    match rng.random_range(0..4) {
        0 => push(&mut args, "--dt", number(rng, 1e-4, 1e-3)),
        1 => push(&mut args, "--dt", number(rng, 1e-4, 0.05)),
        _ => {}
    }
    if rng.random_bool(0.4) {
        push(&mut args, "--wind", number(rng, 0.0, 60.0));
    }
    // (converge flies in steady wind: it takes none of the wind's models.)
    let models = command != "converge";
    if models && rng.random_bool(0.3) {
        push(&mut args, "--gust-speed", number(rng, 0.0, 30.0));
    }
    if models && rng.random_bool(0.2) {
        push(&mut args, "--gust-time", number(rng, 0.0, 3600.0));
    }
    if models && rng.random_bool(0.3) {
        let lo = rng.random_range(0.0..10.0);
        push(&mut args, "--noise-min", format!("{lo:.2}"));
        push(&mut args, "--noise-max", number(rng, 0.0, 12.0));
    }
    if rng.random_bool(0.2) && command != "converge" {
        let winds = [
            "steady",
            "noise",
            "gusts",
            "eog",
            "edc",
            "steady,gusts",
            "calm",
        ];
        push(
            &mut args,
            "--winds",
            winds[rng.random_range(0..winds.len())].into(),
        );
    }
    if rng.random_bool(0.2) {
        let shears = [
            "none",
            "power:0.2",
            "power:0.2:25",
            "log:0.03",
            "power:NaN",
            "log:-1",
            "power",
        ];
        push(
            &mut args,
            "--shear",
            shears[rng.random_range(0..shears.len())].into(),
        );
    }
    if rng.random_bool(0.2) {
        push(
            &mut args,
            "--integrator",
            ["implicit", "explicit"][rng.random_range(0..2)].into(),
        );
    }
    if rng.random_bool(0.2) {
        push(
            &mut args,
            "--foil-model",
            ["report", "flat-plate"][rng.random_range(0..2)].into(),
        );
    }
    if rng.random_bool(0.1) {
        push(
            &mut args,
            "--seed",
            ["0", "7", "18446744073709551615", "-1"][rng.random_range(0..4)].into(),
        );
    }
    args
}

/// What a finished run did.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

/// Runs the lab with `args` into `out`, killed at the deadline.
fn run(args: &[String], out: &Path) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_airtens_lab"))
        .args(args)
        .arg("--out")
        .arg(out)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the lab starts");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("the lab runs").is_some() {
            break;
        }
        if start.elapsed() > DEADLINE {
            child.kill().ok();
            panic!("hung for {DEADLINE:?}: {}", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let output = child.wait_with_output().expect("the lab's output");
    Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// Every cell of every CSV in `dir` that parses as a number but is not
/// finite, in a row not marked failed; and the rows marked failed.
fn silent_non_finite(dir: &Path) -> (Vec<String>, usize) {
    let (mut silent, mut failed_rows) = (Vec::new(), 0);
    let Ok(entries) = std::fs::read_dir(dir) else {
        return (silent, failed_rows);
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().is_none_or(|e| e != "csv") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let failed = header.iter().position(|h| *h == "failed");
        for (row, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            let marked = failed.is_some_and(|k| cells.get(k).is_some_and(|c| *c != "0"));
            failed_rows += usize::from(marked);
            for (k, cell) in cells.iter().enumerate() {
                if let Ok(x) = cell.trim().parse::<f64>()
                    && !x.is_finite()
                    && !marked
                {
                    silent.push(format!(
                        "{} row {} column {}: {cell}",
                        path.display(),
                        row + 2,
                        header.get(k).unwrap_or(&"?")
                    ));
                }
            }
        }
    }
    (silent, failed_rows)
}

/// Whether `text` holds a word that is a non-finite number (`NaN`, `inf`).
fn prints_non_finite(text: &str) -> bool {
    text.split(|c: char| !(c.is_alphanumeric() || c == '.' || c == '-' || c == '+'))
        .any(|word| word.parse::<f64>().is_ok_and(|x| !x.is_finite()))
}

#[test]
fn the_check_for_printed_non_finite_numbers_sees_them() {
    assert!(prints_non_finite("angle NaN deg"));
    assert!(prints_non_finite("tension -inf N"));
    assert!(!prints_non_finite("resonance, infinite, info: 1.5e3"));
}

#[test]
fn drawn_options_never_panic_hang_or_write_a_silent_nan() {
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    let root = std::env::temp_dir().join(format!("airtens_lab_fuzz_{}", std::process::id()));
    let started = Instant::now();
    let mut seen = [0usize; 3];
    for case in 0..RUNS {
        let args = command_line(&mut rng);
        let out: PathBuf = root.join(format!("case{case}"));
        let r = run(&args, &out);
        let line = args.join(" ");
        assert!(
            matches!(r.code, 0..=2),
            "exit {} (a panic is 101): {line}\n{}",
            r.code,
            r.stderr
        );
        seen[r.code as usize] += 1;
        let (silent, failed_rows) = silent_non_finite(&out);
        assert!(
            silent.is_empty(),
            "{line}: not finite and not marked failed:\n{}",
            silent.join("\n")
        );
        match r.code {
            0 => {
                assert_eq!(failed_rows, 0, "{line}: rows marked failed, yet exit 0");
                for text in [&r.stdout, &r.stderr] {
                    assert!(
                        !prints_non_finite(text),
                        "{line}: a non-finite number printed with exit 0:\n{text}"
                    );
                }
            }
            1 => assert!(
                r.stderr.contains("error:"),
                "{line}: exit 1 says nothing:\n{}",
                r.stderr
            ),
            _ => assert!(
                r.stderr.contains("error:") && r.stderr.contains("--"),
                "{line}: a refusal that names no flag:\n{}",
                r.stderr
            ),
        }
    }
    std::fs::remove_dir_all(&root).ok();
    // The draw reaches all three outcomes.
    assert!(seen.iter().all(|&n| n > 0), "exits 0, 1, 2: {seen:?}");
    eprintln!(
        "{RUNS} runs in {:.1} s: exits 0, 1, 2: {seen:?}",
        started.elapsed().as_secs_f64()
    );
}
