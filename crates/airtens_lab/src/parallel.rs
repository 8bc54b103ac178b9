//! Running independent flights on all cores, with a progress bar.

use airtens_harness::{Flight, FlightRecord};
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs every flight, `threads` at a time (0: one per core), and returns the
/// records in the order of `flights`. The bar counts simulated seconds.
pub fn run_flights(flights: &[Flight], threads: usize, label: &str) -> Vec<FlightRecord> {
    let threads = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .min(flights.len().max(1));
    let total: f64 = flights.iter().map(|f| f.duration).sum();
    let bar = ProgressBar::new(total.ceil() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} simulated s, {elapsed} ({eta} left)",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(label.to_owned());
    let next = AtomicUsize::new(0);
    let done = Mutex::new(vec![None; flights.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(flight) = flights.get(i) else { break };
                    let mut shown = 0.0;
                    let record = flight.run_with_progress(|fraction| {
                        let now = fraction * flight.duration;
                        bar.inc((now - shown).floor() as u64);
                        shown += (now - shown).floor();
                    });
                    done.lock().expect("no worker panicked")[i] = Some(record);
                }
            });
        }
    });
    bar.finish();
    done.into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|r| r.expect("every flight ran"))
        .collect()
}

/// Runs `work` on every item, `threads` at a time (0: one per core), and
/// returns the results in the order of `items`. The bar counts items.
pub fn map<T: Sync, R: Send>(
    threads: usize,
    items: &[T],
    label: &str,
    work: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let threads = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .min(items.len().max(1));
    let bar = ProgressBar::new(items.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len}, {elapsed} ({eta} left)")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix(label.to_owned());
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    let result = work(item);
                    done.lock().expect("no worker panicked")[i] = Some(result);
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish();
    done.into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|r| r.expect("every item ran"))
        .collect()
}
