//! The sweep from the command line: its shards, merged, are the unsharded
//! run byte for byte, whichever way the shard index comes (argument, Slurm
//! array, Kubernetes indexed Job); bad arguments exit with code 2 and write
//! nothing. (`scripts/slurm-sweep.sh` does the same through a real Slurm.)

use std::path::Path;
use std::process::Command;

const LAB: &str = env!("CARGO_BIN_EXE_airtens_lab");

const DESIGN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/kites/allround.kite.ron"
);

fn sweep(out: &Path, extra: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    let mut c = Command::new(LAB);
    c.args(["--dt", "0.008", "--design", DESIGN, "--out"])
        .arg(out)
        .args([
            "sweep",
            "--param",
            "steering.stroke=0.3:0.6:2",
            "--param",
            "wind.speed=5:7:2",
            "--duration",
            "11",
        ])
        .args(extra)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .env_remove("SLURM_ARRAY_TASK_STEP")
        .env_remove("JOB_COMPLETION_INDEX");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("the lab runs")
}

#[test]
fn shards_merge_into_the_unsharded_run_and_bad_arguments_exit_2() {
    let dir = std::env::temp_dir().join(format!("airtens-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (whole, shards, merged) = (dir.join("whole"), dir.join("shards"), dir.join("merged"));
    let ok = |o: std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    ok(sweep(&whole, &[], &[]));
    // Three shards of the four runs, each index given another way.
    ok(sweep(&shards, &["--shard", "0/3"], &[]));
    ok(sweep(
        &shards,
        &[],
        &[
            // An array numbered from 1 (`--array=1-3`): task 2 is shard 1.
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    ));
    ok(sweep(
        &shards,
        &["--shards", "3"],
        &[("JOB_COMPLETION_INDEX", "2")],
    ));
    let shard = |i: usize| shards.join(format!("sweep.shard-{i}-of-3.csv"));
    let merge = |files: &[std::path::PathBuf]| {
        Command::new(LAB)
            .args(["--out"])
            .arg(&merged)
            .arg("merge")
            .args(files)
            .output()
            .unwrap()
    };
    let same_as_whole = |other: &Path| {
        for file in ["sweep.csv", "sweep.png"] {
            assert_eq!(
                std::fs::read(whole.join(file)).unwrap(),
                std::fs::read(other.join(file)).unwrap(),
                "{file} differs in {}",
                other.display()
            );
        }
    };
    ok(merge(&[shard(2), shard(0), shard(1)]));
    same_as_whole(&merged);
    // The folder the shards are in (what a Slurm job leaves): the same
    // bytes. Merging reads no design, and takes no --design.
    let from_folder = dir.join("from_folder");
    ok(Command::new(LAB)
        .args(["--out"])
        .arg(&from_folder)
        .arg("merge")
        .arg(&shards)
        .output()
        .unwrap());
    same_as_whole(&from_folder);
    let o = Command::new(LAB)
        .args(["merge", "--design", "no/such/design.kite.ron"])
        .arg(&shards)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unexpected argument '--design'"));
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = merge(std::slice::from_ref(&empty));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no sweep.shard-I-of-N.csv"));
    let csv = std::fs::read_to_string(whole.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.starts_with("run,steering.stroke,wind.speed,seed,crashed"));

    // A missing shard, a repeated one, a field that is not there, a count
    // that is not positive, a shard out of range: code 2, nothing merged.
    std::fs::remove_dir_all(&merged).unwrap();
    let code = |o: std::process::Output| {
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    for (o, says) in [
        (merge(&[shard(0), shard(1)]), "missing"),
        (merge(&[shard(0), shard(0), shard(1), shard(2)]), "twice"),
        (
            sweep(
                &dir.join("bad"),
                &["--param", "rods.spar.bendng=1:2:2"],
                &[],
            ),
            "names no field",
        ),
        (
            sweep(&dir.join("bad"), &["--param", "steering.stroke=1:2:0"], &[]),
            "count must be positive",
        ),
        (
            sweep(&dir.join("bad"), &["--shard", "3/3"], &[]),
            "out of range",
        ),
        (
            sweep(&dir.join("bad"), &["--param", "rods.spar.mass=-1:1:2"], &[]),
            "run 0",
        ),
    ] {
        let (status, err) = code(o);
        assert_eq!(status, Some(2), "{err}");
        assert!(err.contains(says), "{err}");
    }
    assert!(!merged.join("sweep.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
