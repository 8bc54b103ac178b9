//! How islands reach other threads: a [`Parallel`] runs a handful of jobs to
//! completion, on whatever threads it has. The core has no thread pool of its
//! own; the Bevy plugin passes one over Bevy's task pools, a plain
//! program [`ScopedThreads`] (or [`Serial`], which never splits).

/// Runs jobs to completion, possibly at the same time.
pub trait Parallel: Sync {
    /// How many jobs it runs at once (the calling thread included); 1 means
    /// the step never splits into islands.
    fn threads(&self) -> usize;

    /// Runs every job and returns when all are done.
    fn run(&self, jobs: &mut [&mut (dyn FnMut() + Send)]);
}

/// Runs every closure of `runs` to completion on `pool` (see
/// [`Parallel::run`]).
pub(crate) fn run_each<F: FnMut() + Send>(pool: &dyn Parallel, runs: impl IntoIterator<Item = F>) {
    let mut runs: Vec<F> = runs.into_iter().collect();
    let mut jobs: Vec<&mut (dyn FnMut() + Send)> = runs
        .iter_mut()
        .map(|r| r as &mut (dyn FnMut() + Send))
        .collect();
    pool.run(&mut jobs);
}

/// Everything on the calling thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Parallel for Serial {
    fn threads(&self) -> usize {
        1
    }

    fn run(&self, jobs: &mut [&mut (dyn FnMut() + Send)]) {
        for job in jobs {
            job();
        }
    }
}

/// Up to `n` jobs at once on scoped standard-library threads (the calling
/// thread runs the first job).
#[derive(Clone, Copy, Debug)]
pub struct ScopedThreads(pub usize);

impl ScopedThreads {
    /// One job per core this machine reports.
    pub fn per_core() -> Self {
        ScopedThreads(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
}

impl Parallel for ScopedThreads {
    fn threads(&self) -> usize {
        self.0.max(1)
    }

    fn run(&self, jobs: &mut [&mut (dyn FnMut() + Send)]) {
        let Some((first, rest)) = jobs.split_first_mut() else {
            return;
        };
        std::thread::scope(|scope| {
            for job in rest.iter_mut() {
                scope.spawn(job);
            }
            first();
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn every_job_runs_once() {
        let count = AtomicUsize::new(0);
        for pool in [&Serial as &dyn Parallel, &ScopedThreads(3)] {
            count.store(0, Ordering::SeqCst);
            let mut a = || {
                count.fetch_add(1, Ordering::SeqCst);
            };
            let mut b = || {
                count.fetch_add(10, Ordering::SeqCst);
            };
            let mut c = || {
                count.fetch_add(100, Ordering::SeqCst);
            };
            pool.run(&mut [&mut a, &mut b, &mut c]);
            assert_eq!(count.load(Ordering::SeqCst), 111);
        }
    }
}
