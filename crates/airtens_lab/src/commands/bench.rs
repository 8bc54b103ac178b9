//! `bench`: speed (time per step, stable step and accuracy at several N with
//! both integrators, cost per kite as kites are added, memory per kite),
//! and the world, changes and churn tables.

use super::options::*;
use airtens_lab::checked::{above, count, within};
use airtens_lab::experiments::Lab;
use clap::Args;

/// The speed benchmark.
#[derive(Args, Clone)]
pub struct Bench {
    #[command(flatten)]
    pub args: BenchArgs,
    #[command(flatten)]
    pub design: DesignOption,
    #[command(flatten)]
    pub seed: SeedOption,
    #[command(flatten)]
    pub grid: TurbulenceGridOptions,
    #[command(flatten)]
    pub output: Output,
}

impl Bench {
    /// The lab these options describe.
    fn lab(&self) -> Result<Lab, String> {
        let kite = KiteOptions {
            design: self.design.clone(),
            ..defaults()
        };
        LabOptions {
            kite: Some(&kite),
            seed: Some(&self.seed),
            grid: Some(&self.grid),
            output: Some(&self.output),
            ..LabOptions::default()
        }
        .lab()
    }

    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, b) = (&self.lab()?, &self.args);
        use airtens_harness::{SUBSTEPS, Workload, steady_turn};
        use airtens_lab::bench::*;
        if b.world {
            return world_bench(lab, b);
        }
        if b.churn {
            return churn_bench(lab, b);
        }
        if b.changes {
            return changes_bench(lab, b);
        }
        if b.pumping {
            return pumping_bench(lab, b);
        }
        if b.crowd {
            return crowd_bench(lab, b);
        }
        let plan = BenchPlan {
            design: lab.design.clone(),
            resolutions: b.resolutions.clone(),
            implicit_dt: b.implicit_dt,
            explicit_fraction: b.explicit_fraction,
            steps: b.steps,
            repeats: b.repeats.max(1),
            search_stability: !b.no_stability_search,
            accuracy_seconds: b.accuracy_seconds,
        };
        let reference = (b.accuracy_seconds > 0.0).then(|| {
            eprintln!("reference turn: N = 40, explicit, half the stability estimate");
            let w = Workload::Design(Box::new(lab.design.clone()));
            let dt =
                0.5 * stability_estimate(&w, 40, airtens_physics::sim::Integrator::SymplecticEuler);
            steady_turn(
                &lab.design,
                40,
                airtens_physics::sim::Integrator::SymplecticEuler,
                dt,
                b.accuracy_seconds,
            )
            .map(|s| (40, dt, s))
        });
        let reference = reference.flatten();
        let rows = step_table(&plan, |what| eprintln!("timing {what}"));
        let mut md = format!(
            "Step table (medians of {} runs of {} steps, {} substeps per fixed tick, one core):\n\n",
            plan.repeats, plan.steps, SUBSTEPS
        );
        md += &step_table_markdown(&rows, reference);
        if !b.no_wind_table {
            eprintln!("timing the winds");
            let winds = wind_table(
                lab,
                b.scaling_nodes,
                b.implicit_dt,
                plan.steps,
                plan.repeats,
            );
            md += &format!(
                "\nWinds (reference kite, N = {}, implicit rods, dt = {} ms, full right input; \
             shear: power law 0.2 at 25 m; turbulence: intensity {} %, {:?} cells):\n\n",
                b.scaling_nodes,
                b.implicit_dt * 1e3,
                100.0 * airtens_lab::bench::BENCH_TURBULENCE_INTENSITY,
                lab.turbulence.grid.cells
            );
            md += &wind_markdown(&winds);
        }
        eprintln!("timing obstacles");
        md += &format!(
            "\nObstacles (reference kite, N = {}, implicit rods, dt = {} ms, full right input, steady wind; poles and boxes nearby, none touched):\n\n",
            b.scaling_nodes,
            b.implicit_dt * 1e3
        );
        md += &obstacle_table(
            lab,
            b.scaling_nodes,
            b.implicit_dt,
            plan.steps,
            plan.repeats,
        );
        eprintln!("timing segmented tethers");
        md += &format!(
            "\nThe tether as a chain ({}, N = {}, implicit, dt = {} ms, full right input, the `line` \
         study's line: 2.5 g/m, 2 mm, sagging and dragged), through the plugin:\n\n",
            lab.design.name,
            b.scaling_nodes,
            b.implicit_dt * 1e3,
        );
        md += &airtens_lab::bench::line_table(
            lab,
            b.scaling_nodes,
            b.implicit_dt,
            (plan.steps, plan.repeats),
            plan.search_stability,
        );
        eprintln!("timing the trim and stability analysis");
        md += &format!(
            "\nTrim from launch and stability analysis ({}, steady 6 m/s, medians of {} runs, one core):\n\n",
            lab.design.name, plan.repeats
        );
        md += &analysis_table(&lab.design, &[10, 20], plan.repeats);
        let (crowd, line) = crowd_section(lab, b)?;
        md += "\n";
        md += &crowd;
        std::fs::write(lab.out.join("bench.md"), &md).map_err(|e| e.to_string())?;
        print!("{md}");
        println!("wrote {}", lab.out.join("bench.md").display());
        println!("{line}");
        crowd_verdict(&md)
    }
}

/// `bench --crowd`: the crowd table alone, written to `crowd.md`; the last
/// line printed is the crowd's machine-readable one.
fn crowd_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    let (md, line) = crowd_section(lab, b)?;
    std::fs::write(lab.out.join("crowd.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    println!("wrote {}", lab.out.join("crowd.md").display());
    println!("{line}");
    crowd_verdict(&md)
}

/// The crowd table (`--kites` kites at N = `--crowd-nodes`) as markdown
/// ending in its machine-readable line, and that line.
fn crowd_section(lab: &Lab, b: &BenchArgs) -> Result<(String, String), String> {
    use airtens_lab::crowd::*;
    let rows = crowd_table(
        &lab.design,
        b.crowd_nodes,
        &b.kites,
        b.steps,
        b.repeats.max(1),
        Some(&live_bytes),
        |what| eprintln!("crowd: {what}"),
    );
    let empty = empty_frame_seconds(200);
    let mut md = format!(
        "Crowds ({}, N = {}, through the plugin at its defaults: the step it chooses, Bevy's 64 Hz \
         tick; full right input; anchors in rows of {CROWD_ROW}, {CROWD_ACROSS} m apart across the \
         wind, rows {CROWD_ALONG} m apart; medians of {} runs of whole ticks (`App::update`, which \
         with no kite takes {:.3} ms here), one thread and islands on both cores alternating, each \
         run after an untimed tick in its mode; the heap against the same app with no kite, after \
         {} ticks):\n\n",
        lab.design.name,
        b.crowd_nodes,
        b.repeats.max(1),
        empty * 1e3,
        1 + WARM_UP_TICKS,
    );
    md += &crowd_markdown(&rows);
    let line = crowd_line(&rows).ok_or("no crowd to time: give --kites")?;
    md += &format!("\n{line}\n");
    Ok((md, line))
}

/// Fails if a crowd went unhealthy (the table marks it).
fn crowd_verdict(md: &str) -> Result<(), String> {
    if md.contains("(went unhealthy)") {
        Err("a world went unhealthy (see the table)".to_owned())
    } else {
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct BenchArgs {
    /// Nodes per rod to time.
    #[arg(long, value_delimiter = ',', default_value = "5,10,20,40", value_parser = count(3usize, 200))]
    pub resolutions: Vec<usize>,
    /// The implicit integrator's step, s (the same at every N).
    #[arg(long, default_value_t = 16e-3, value_parser = above(0.0, 0.05, "s"))]
    pub implicit_dt: f64,
    /// Explicit rows run at this fraction of the plugin's stability estimate.
    #[arg(long, default_value_t = 0.9, value_parser = above(0.0, 1.0, ""))]
    pub explicit_fraction: f64,
    /// Steps per timing run.
    #[arg(long, default_value_t = 20_000, value_parser = count(1usize, 1_000_000_000))]
    pub steps: usize,
    /// Timing runs per configuration (the median is reported).
    #[arg(long, default_value_t = 9, value_parser = count(1usize, 10_000))]
    pub repeats: usize,
    /// Seconds of full right input for the steady turn of each row (0 skips).
    #[arg(long, default_value_t = 60.0, value_parser = within(0.0, 1e7, "s"))]
    pub accuracy_seconds: f64,
    /// Skip the search for the largest stable step.
    #[arg(long)]
    pub no_stability_search: bool,
    /// Kites per world for the crowd table (the last table; the last line is
    /// `<most> kites: <factor>x real time`).
    #[arg(long, value_delimiter = ',', default_value = "1,8,64,256", value_parser = count(1usize, 1_000_000))]
    pub kites: Vec<usize>,
    /// Nodes per rod in the crowd table.
    #[arg(long, default_value_t = 10, value_parser = count(3usize, 200))]
    pub crowd_nodes: usize,
    /// Only the crowd table: `--kites` kites of the design at N =
    /// `--crowd-nodes` through the plugin at its defaults (the chosen step,
    /// islands): spawn time, cost per kite-step on one thread and with
    /// islands, real-time factor, heap per kite. The last line is `<kites>
    /// kites: <factor>x real time`.
    #[arg(long)]
    pub crowd: bool,
    /// Nodes per rod in the wind, obstacle and tether tables.
    #[arg(long, default_value_t = 20, value_parser = count(3usize, 200))]
    pub scaling_nodes: usize,
    /// Skip the table of step cost per wind model.
    #[arg(long)]
    pub no_wind_table: bool,
    /// Only the game's world table: the reference kite through the plugin at
    /// its defaults on one core, plain and with a 30-segment line, IEC
    /// turbulence with shear and 100 static obstacles, each row's turn
    /// against a 1 ms run; the last line is `world: <factor>x real time at
    /// dt <ms> ms`.
    #[arg(long)]
    pub world: bool,
    /// Only the changes table: in worlds of `--change-kites` reference kites
    /// at the default step on one core, the extra time of the tick one kite
    /// or one obstacle is spawned or despawned in, and the plugin's systems
    /// against the engine's step.
    #[arg(long)]
    pub changes: bool,
    /// Only the churn soak: `--churn-kites` reference kites fly for
    /// `--churn-seconds` of simulated time while one kite and one obstacle
    /// are spawned and the previous ones despawned every simulated second;
    /// fails on any error, a non-finite state or a heap that grows. The last
    /// line is `churn: <kites> kites, <n> spawned and despawned over <h> h,
    /// heap <a> -> <half way> -> <b> MiB`.
    #[arg(long)]
    pub churn: bool,
    /// Only the pumping table: the design (give `--design
    /// assets/kites/power.kite.ron`) through the plugin at its chosen step on
    /// one core, plain, under the figure-eight pilot and under the pumping
    /// pilot on a winch, `--pumping-seconds` per run over whole cycles; the
    /// last line is `pumping: <ratio> of a plain flight's cost per step`.
    #[arg(long)]
    pub pumping: bool,
    /// Simulated seconds per timing run of the pumping table.
    #[arg(long, default_value_t = 120.0, value_parser = above(0.0, 1e7, "s"))]
    pub pumping_seconds: f64,
    /// Kites flying in the churn soak.
    #[arg(long, default_value_t = 100, value_parser = count(1usize, 1_000_000))]
    pub churn_kites: usize,
    /// Simulated seconds of the churn soak.
    #[arg(long, default_value_t = 3600.0, value_parser = above(0.0, 1e7, "s"))]
    pub churn_seconds: f64,
    /// Kites per world for the changes table.
    #[arg(long, value_delimiter = ',', default_value = "10,100,400,1000", value_parser = count(1usize, 1_000_000))]
    pub change_kites: Vec<usize>,
    /// Simulated seconds per timing run of the world table.
    #[arg(long, default_value_t = 40.0, value_parser = above(0.0, 1e7, "s"))]
    pub world_seconds: f64,
    /// Seconds of full right input for the world table's turns (the turn
    /// settles slowly: 90 s puts the steady wind's within 0.1% of its end).
    #[arg(long, default_value_t = 90.0, value_parser = above(0.0, 1e7, "s"))]
    pub world_turn_seconds: f64,
}

/// `bench --pumping`: the pumping cycle's cost per step against a plain
/// flight, written to `pumping.md`; fails when a flight went unhealthy.
fn pumping_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    use airtens_lab::pumping_cost::*;
    let repeats = b.repeats.max(1);
    eprintln!(
        "pumping: {} in steady {} m/s, {repeats} runs of {} s each after 30 s",
        lab.design.name, lab.wind_speed, b.pumping_seconds
    );
    let (rows, step, cycles) = pumping_cost(lab, 30.0, b.pumping_seconds, repeats);
    let mut md = format!(
        "Pumping's cost ({} in steady {} m/s, through the plugin at its chosen step ({step}), \
         Bevy's 64 Hz tick, one core; medians of {repeats} runs of {} s after 30 s of flight, the \
         flights taking turns; the ratios are the medians of each run's against the plain run \
         timed beside it; the pumping flight finished {cycles} cycles):\n\n",
        lab.design.name, lab.wind_speed, b.pumping_seconds,
    );
    md += &pumping_cost_markdown(&rows);
    std::fs::write(lab.out.join("pumping.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| !r.healthy)
        .map(|r| r.case.name())
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("these flights failed: {}", failed.join(", ")))
    }
}

/// `bench --world`: the game's world table, written to `world.md`; fails
/// when a world went unhealthy or did not fly its turn.
fn world_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    use airtens_lab::world::*;
    eprintln!(
        "world: the design of --design at N = {WORLD_NODES}, the implicit rods, the chosen step \
         and the worlds' own winds (the turbulence intensity is not used; its grid and seed are)"
    );
    let rows = world_table(
        lab,
        (10.0, b.world_seconds, b.repeats.max(1)),
        b.world_turn_seconds,
        |what| eprintln!("world: {what}"),
    );
    let mut md = format!(
        "The game's world ({}, N = {WORLD_NODES}, through the plugin at its default settings \
         (the step chosen), Bevy's 64 Hz tick, one core: single-threaded schedules, no islands; \
         medians of {} runs of {} s after 10 s of warm-up, full right input; the line: {WORLD_SEGMENTS} \
         segments of the `line` study's line; the wind: IEC turbulence at {} % with power-law \
         shear 0.2 at 25 m; the obstacles: poles and boxes 6 m apart around the anchor, clear of \
         the line. Plugin: the plugin's systems per tick; whole frame: `App::update`, Bevy's own \
         frame included. Turns: mean over the last third of {} s, against the same world at a \
         fixed 1 ms step):\n\n",
        lab.design.name,
        b.repeats.max(1),
        b.world_seconds,
        100.0 * WORLD_TURBULENCE_INTENSITY,
        b.world_turn_seconds,
    );
    md += &world_markdown(&rows);
    std::fs::write(lab.out.join("world.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    println!("wrote {}", lab.out.join("world.md").display());
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| {
            !r.healthy || r.turn.is_none() || r.reference.is_none() || r.cost.obstacle_contacts > 0
        })
        .map(|r| r.case.name)
        .collect();
    if let Some(line) = world_line(&rows) {
        println!("{line}");
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "these worlds went unhealthy, touched an obstacle or did not fly their turn: {}",
            failed.join(", ")
        ))
    }
}

/// `bench --churn`: the churn soak, written to `churn.md`; fails on an
/// error, a non-finite state or a growing heap.
fn churn_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    let r = airtens_lab::changes::churn_soak(
        &lab.design,
        b.scaling_nodes,
        b.churn_kites,
        b.churn_seconds,
        Some(&live_bytes),
        |what| eprintln!("churn: {what}"),
    );
    let mib = |b: usize| b as f64 / 1048576.0;
    let heap = r.heap.map_or(
        "not measured (under two minutes)".to_owned(),
        |[a, h, b]| format!("{:.2} -> {:.2} -> {:.2} MiB", mib(a), mib(h), mib(b)),
    );
    let md = format!(
        "Churn soak ({}, N = {}, the chosen step, one core): {} kites flying for {:.0} s of \
         simulated time while one kite and one obstacle were spawned and the previous ones \
         despawned every simulated second ({} of each), in {:.0} s of wall time. Errors: {}. \
         Every particle finite at every check: {}. Heap after the first minute, half way and \
         at the end: {heap}{}.\n",
        lab.design.name,
        b.scaling_nodes,
        r.kites,
        r.seconds,
        r.churned,
        r.wall_seconds,
        r.errors.len(),
        if r.finite { "yes" } else { "no" },
        if r.heap_flat() {
            " (flat over the second half)"
        } else {
            " (it grew over the second half)"
        },
    );
    std::fs::write(lab.out.join("churn.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    for e in r.errors.iter().take(10) {
        eprintln!("error: {e}");
    }
    println!(
        "churn: {} kites, {} spawned and despawned over {:.2} h, heap {heap}",
        r.kites,
        r.churned,
        r.seconds / 3600.0
    );
    if r.passed() {
        Ok(())
    } else {
        Err("the churn soak failed: an error, a non-finite state or a growing heap".to_owned())
    }
}

/// `bench --changes`: what a change to the world costs, written to
/// `changes.md`.
fn changes_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    let rows = airtens_lab::changes::change_table(
        &lab.design,
        b.scaling_nodes,
        &b.change_kites,
        b.repeats.max(1),
        |what| eprintln!("changes: {what}"),
    );
    let md = format!(
        "Changes to the world ({}, N = {}, the chosen step, one core): the plugin's systems \
         per 64 Hz tick, the engine's step in it, their ratio in the same tick (medians of {} \
         plain ticks), and the extra time of the tick a kite or an obstacle is spawned or \
         despawned in (medians of {} changes each).\n\n{}",
        lab.design.name,
        b.scaling_nodes,
        5 * b.repeats.max(1),
        b.repeats.max(1),
        airtens_lab::changes::change_markdown(&rows)
    );
    std::fs::write(lab.out.join("changes.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    println!("wrote {}", lab.out.join("changes.md").display());
    Ok(())
}

/// Counts live heap bytes, for the memory per kite.
struct CountingAllocator;

static LIVE_BYTES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts sizes.
unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        LIVE_BYTES.fetch_add(layout.size(), std::sync::atomic::Ordering::Relaxed);
        // SAFETY: the caller's layout is passed on unchanged.
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        LIVE_BYTES.fetch_sub(layout.size(), std::sync::atomic::Ordering::Relaxed);
        // SAFETY: `ptr` came from `alloc` with this layout.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn live_bytes() -> usize {
    LIVE_BYTES.load(std::sync::atomic::Ordering::Relaxed)
}
