//! The lab as a user runs it: a flight that froze is reported on stderr,
//! marked in the CSV, and the command exits non-zero; the report's per-step
//! noise refuses a large step with the reason, the other winds take it.

use std::path::PathBuf;
use std::process::Command;

/// The lab run with `args` from the workspace's root.
fn run_lab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_airtens_lab"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .output()
        .expect("the lab runs")
}

/// The lab's exit code and stderr.
fn lab(args: &[&str]) -> (i32, String) {
    let out = run_lab(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the lab, which must succeed (its stderr in the panic if not), and
/// returns what it printed.
fn lab_prints(args: &[&str]) -> String {
    let out = run_lab(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airtens_lab_cli_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_flight_that_freezes_is_reported_marked_and_fails_the_command() {
    let dir = scratch("frozen");
    let reference = include_str!("../../../assets/kites/reference.kite.ron");
    // A rod stiffness the explicit step cannot carry at this step.
    let design = dir.join("stiff.kite.ron");
    std::fs::write(
        &design,
        reference.replace("stiffness: 20000.0,", "stiffness: 1e9,"),
    )
    .unwrap();
    let out = dir.to_str().unwrap();
    let (code, stderr) = lab(&[
        "--design",
        design.to_str().unwrap(),
        "--out",
        out,
        "--integrator",
        "explicit",
        "--winds",
        "steady",
        "tensions",
        "--turn-start",
        "0.5",
        "--turn-end",
        "1.0",
        "--turn-duration",
        "1.5",
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("the turn in steady wind: the flight failed at t ="),
        "{stderr}"
    );
    assert!(stderr.contains("became non-finite"), "{stderr}");
    let csv = std::fs::read_to_string(dir.join("tensions.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.ends_with(",failed"), "{header}");
    let last = csv.lines().last().unwrap();
    assert!(
        last.ends_with(",1"),
        "the last row is marked failed: {last}"
    );
}

#[test]
fn the_reports_noise_refuses_a_large_step_and_the_other_winds_take_it() {
    let dir = scratch("step");
    let out = dir.to_str().unwrap();
    let turn = [
        "--turn-start",
        "1",
        "--turn-end",
        "3",
        "--turn-duration",
        "4",
    ];
    let (code, stderr) = lab(&[&["--out", out, "--dt", "0.016", "steer"], &turn[..]].concat());
    assert_ne!(code, 0);
    assert!(stderr.contains("redrawn every step"), "{stderr}");
    assert!(stderr.contains("--winds steady,gusts"), "{stderr}");
    let (code, stderr) = lab(&[
        &[
            "--out",
            out,
            "--dt",
            "0.016",
            "--winds",
            "steady,gusts",
            "steer",
        ],
        &turn[..],
    ]
    .concat());
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("steer.csv")).unwrap();
    assert!(
        csv.starts_with("time_s,steering_input,angle_steady_deg,angle_gusts_deg"),
        "{csv}"
    );
}

#[test]
fn the_wind_command_writes_the_fields_statistics_beside_their_targets() {
    let dir = scratch("wind");
    let out = dir.to_str().unwrap();
    let (code, stderr) = lab(&["--out", out, "--turbulence-cells", "256,16,16", "wind"]);
    assert_eq!(code, 0, "{stderr}");
    let md = std::fs::read_to_string(dir.join("turbulence.md")).unwrap();
    for needle in [
        "| u |",
        "| v |",
        "| w |",
        "target",
        "continuum model",
        "generated in",
    ] {
        assert!(md.contains(needle), "{needle} in {md}");
    }
    for file in [
        "turbulence_spectra.csv",
        "turbulence_spectra.png",
        "turbulence_correlation.csv",
        "turbulence_correlation.png",
        "turbulence_slices.png",
    ] {
        let len = std::fs::metadata(dir.join(file)).unwrap().len();
        assert!(len > 100, "{file}: {len} bytes");
    }
}

#[test]
fn the_size_study_over_seeds_writes_each_seed_and_a_summary() {
    let dir = scratch("seeds");
    let out = dir.to_str().unwrap();
    let (code, stderr) = lab(&[
        "--out",
        out,
        "--dt",
        "0.016",
        "--winds",
        "turbulence",
        "--shear",
        "power:0.2:25",
        "--turbulence-cells",
        "128,16,16",
        "stability",
        "--sizes",
        "2.9",
        "--duration",
        "4",
        "--seeds",
        "2",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("stability.csv")).unwrap();
    assert!(csv.starts_with("wind_model,size_m,seed,time_s"), "{csv}");
    let seeds: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(seeds.into_iter().collect::<Vec<_>>(), ["1", "2"]);
    let md = std::fs::read_to_string(dir.join("stability_summary.md")).unwrap();
    assert!(md.contains("| IEC turbulence | 2.9 | 2 |"), "{md}");
}

#[test]
fn a_bad_shear_is_refused_with_what_is_wrong() {
    let dir = scratch("shear");
    let out = dir.to_str().unwrap();
    for (shear, says) in [
        ("log:0", "roughness"),
        ("power:abc", "exponent `abc` is not a number"),
        ("cubic:1", "expected none, power"),
    ] {
        let (code, stderr) = lab(&["--out", out, "--shear", shear, "foils"]);
        assert_ne!(code, 0, "{shear}");
        assert!(stderr.contains(says), "{shear}: {stderr}");
    }
}

#[test]
fn figure_eights_are_flown_measured_and_a_bad_path_is_refused() {
    let dir = scratch("eights");
    let out = dir.to_str().unwrap();
    let common = [
        "--out",
        out,
        "--design",
        "assets/kites/power.kite.ron",
        "track",
        "--figure-eight",
        "--winds",
        "steady",
    ];
    let mut args = common.to_vec();
    args.extend([
        "--centre-elevation",
        "30",
        "--width",
        "50",
        "--height",
        "16",
        "--minutes",
        "3",
    ]);
    let (code, stderr) = lab(&args);
    assert_eq!(code, 0, "{stderr}");
    let md = std::fs::read_to_string(dir.join("eights.md")).unwrap();
    // The power kite by course in steady wind at the chosen step: round the
    // eight's both lobes, up at the ends, about three times faster than the
    // wind in the middle, near the point it should be at.
    let row = md
        .lines()
        .find(|l| l.starts_with("| steady wind | 1 | by course |"))
        .expect("a row");
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let number = |k: usize| cells[k].parse::<f64>().unwrap();
    assert!(number(4) >= 2.0, "loops: {row}");
    assert!(number(5) < 4.0, "phase error: {row}");
    assert!(number(6) <= number(5), "nearest-point error: {row}");
    assert!(number(7) >= 0.8 && number(8) >= 0.8, "cover: {row}");
    for turns in [cells[9], cells[10]] {
        let (up, down) = turns.split_once('/').unwrap();
        let (up, down): (u32, u32) = (up.parse().unwrap(), down.parse().unwrap());
        assert!(up >= 1 && down == 0, "end turns: {row}");
    }
    assert!(number(11) >= 2.5, "speed ratio: {row}");
    assert_eq!(cells[14], "no", "{row}");
    let csv = std::fs::read_to_string(dir.join("eights.csv")).unwrap();
    assert!(
        csv.lines().count() > 2 * 1700,
        "ten samples a second, two runs"
    );
    assert!(dir.join("eights.png").exists());
    // Winds and seeds are for the eights only.
    let (code, stderr) = lab(&["--out", out, "track", "--winds", "steady"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--figure-eight"), "{stderr}");
    for (bad, says) in [
        (["--width", "0"], "width"),
        (["--centre-elevation", "2"], "ground"),
        (["--period=-1", "--look-ahead=0.05"], "--period"),
    ] {
        let mut args = common.to_vec();
        args.extend(bad);
        let (code, stderr) = lab(&args);
        assert_eq!(code, 2, "{bad:?}");
        assert!(stderr.contains(says), "{bad:?}: {stderr}");
    }
}

#[test]
fn the_collision_study_runs_at_its_own_step_and_refuses_too_few_cases() {
    let dir = scratch("impact");
    let out = dir.to_str().unwrap();
    // No --dt: the study's own 10 us, not the flights' 125 us.
    let (code, stderr) = lab(&["--out", out, "impact", "--cases", "3"]);
    // It exits 1 if a median of these three cases moved by 5 % at half the
    // step; what this test is about is the step it ran at.
    assert!(
        code == 0 || (code == 1 && stderr.contains("have not converged")),
        "{code}: {stderr}"
    );
    let md = std::fs::read_to_string(dir.join("impact.md")).unwrap();
    assert!(md.contains("implicit step 0.00001 s"), "{md}");
    assert!(md.contains("| tensegrity | all | 3 |"), "{md}");
    assert!(md.contains("| rigid | all |"), "{md}");
    assert!(md.contains("at 0.00001 s and 0.000005 s"), "{md}");
    let csv = std::fs::read_to_string(dir.join("impact.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 3);
    let (code, stderr) = lab(&["--out", out, "impact", "--cases", "2"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("--cases must be at least 3"), "{stderr}");
}

#[test]
fn the_world_bench_writes_its_table_and_ends_on_the_machine_readable_line() {
    let dir = scratch("world");
    let stdout = lab_prints(&[
        "--out",
        dir.to_str().unwrap(),
        "--turbulence-cells",
        "256,16,16",
        "bench",
        "--world",
        "--repeats",
        "1",
        "--world-seconds",
        "0.25",
        "--world-turn-seconds",
        "1.5",
    ]);
    let last = stdout.lines().last().unwrap_or_default();
    // `world: <factor>x real time at dt <step> ms`, the step the chosen one.
    let rest = last.strip_prefix("world: ").expect(last);
    let (factor, step) = rest.split_once("x real time at dt ").expect(last);
    assert!(factor.parse::<f64>().unwrap() > 0.0, "{last}");
    assert_eq!(step, "15.625 ms", "{last}");
    let md = std::fs::read_to_string(dir.join("world.md")).unwrap();
    for row in [
        "| plain kite |",
        "| + 30-segment line |",
        "| + IEC turbulence and shear |",
        "| + 100 static obstacles |",
    ] {
        let line = md.lines().find(|l| l.starts_with(row)).expect(row);
        assert!(line.contains("one step per tick"), "{line}");
        assert!(
            line.contains(" vs "),
            "each turn against the 1 ms run: {line}"
        );
    }
}

#[test]
fn numbers_that_are_not_finite_or_out_of_range_are_refused_at_the_door() {
    for (bad, flag, range) in [
        (["--wind", "1e308"], "--wind", "[0, 60] m/s, got 1e308"),
        (["--wind", "NaN"], "--wind", "[0, 60] m/s"),
        (["--dt", "0"], "--dt", "(0, 0.05] s"),
        (["--nodes", "2"], "--nodes", "[3, 200]"),
        (["--gust-time", "inf"], "--gust-time", "(0, 3600] s"),
    ] {
        let mut args = bad.to_vec();
        args.extend(["--winds", "steady", "steer"]);
        let (code, stderr) = lab(&args);
        assert_eq!(code, 2, "{bad:?}: {stderr}");
        assert!(
            stderr.contains(flag) && stderr.contains(range),
            "{bad:?}: {stderr}"
        );
    }
    // A command's own option too.
    let (code, stderr) = lab(&["track", "--figure-eight", "--width", "NaN"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--width") && stderr.contains("(0, 180] degrees"),
        "{stderr}"
    );
}

#[test]
fn pumping_cycles_report_their_power_against_loyd() {
    let dir = scratch("power");
    let out = dir.to_str().unwrap();
    let (code, stderr) = lab(&[
        "--out",
        out,
        "--design",
        "assets/kites/power.kite.ron",
        "power",
        "--speeds",
        "8",
        "--winds",
        "steady",
        "--minutes",
        "5",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let md = std::fs::read_to_string(dir.join("power.md")).unwrap();
    let last = md.lines().last().unwrap();
    // `mean power at 8 m/s: <W> W (<ratio> of Loyd)`
    let rest = last.strip_prefix("mean power at 8 m/s: ").expect(last);
    let (watts, rest) = rest.split_once(" W (").expect(last);
    let ratio = rest.strip_suffix(" of Loyd)").expect(last);
    let (watts, ratio): (f64, f64) = (watts.parse().unwrap(), ratio.parse().unwrap());
    assert!(watts > 50.0 && ratio > 0.05 && ratio < 1.0, "{last}");
    let row = md
        .lines()
        .find(|l| l.starts_with("| 8 | steady wind | 1 |"))
        .expect("a row");
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert!(cells[4].parse::<u32>().unwrap() >= 2, "cycles: {row}");
    assert_eq!(cells[14], "no", "{row}");
    for f in [
        "power.csv",
        "power_cycle.csv",
        "power.png",
        "power_cycle.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let cycle = std::fs::read_to_string(dir.join("power_cycle.csv")).unwrap();
    for phase in ["reel-out", "to reel-in", "reel-in", "to reel-out"] {
        assert!(cycle.contains(&format!(",{phase},")), "{phase}");
    }
    let (code, stderr) = lab(&["--out", out, "power", "--speeds", "0"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--speeds"), "{stderr}");
}

#[test]
fn the_crowd_bench_writes_its_table_and_ends_on_the_machine_readable_line() {
    let dir = scratch("crowd");
    let stdout = lab_prints(&[
        "--out",
        dir.to_str().unwrap(),
        "bench",
        "--crowd",
        "--kites",
        "1,3",
        "--crowd-nodes",
        "5",
        "--repeats",
        "1",
        "--steps",
        "1",
    ]);
    // `<kites> kites: <factor>x real time`, for the largest crowd.
    let last = stdout.lines().last().unwrap_or_default();
    let factor = last
        .strip_prefix("3 kites: ")
        .and_then(|r| r.strip_suffix("x real time"))
        .expect(last);
    assert!(factor.parse::<f64>().unwrap() > 0.0, "{last}");
    let md = std::fs::read_to_string(dir.join("crowd.md")).unwrap();
    for kites in ["1", "3"] {
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| {kites} |")))
            .expect(kites);
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        // One step a tick at the chosen step, and a heap per kite measured.
        assert_eq!(cells[3], "1", "{row}");
        assert!(cells[8].parse::<f64>().unwrap() > 1.0, "{row}");
        assert!(!row.contains("unhealthy"), "{row}");
    }
}

#[test]
fn a_closed_output_pipe_stops_the_lab_with_the_shells_code_and_one_line() {
    let dir = scratch("broken_pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_airtens_lab"))
        .args(["--out", dir.to_str().unwrap(), "foils"])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the lab runs");
    // As `airtens_lab foils | head -0` does: nobody reads what it prints.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "{stderr}");
    assert!(stderr.contains("standard output was closed"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
