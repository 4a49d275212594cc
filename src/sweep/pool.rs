//! A pool of worker threads over independent jobs: each worker pulls the
//! next job from a shared counter, and the results come back in the jobs'
//! order whatever the number of threads. It knows nothing of what a job is.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// Runs `work` on every job on up to `threads` scoped threads named
/// `<name>-<k>`, and returns the results in the order of `jobs`. A job whose
/// work panics (a bug) gives an error naming it by `describe`.
pub fn run_all<J, T>(
    name: &str,
    threads: usize,
    jobs: &[J],
    describe: impl Fn(&J) -> String + Sync,
    work: impl Fn(&J) -> Result<T> + Sync,
) -> Vec<Result<T>>
where
    J: Sync,
    T: Send,
{
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<T>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let threads = threads.clamp(1, jobs.len().max(1));
    let worker = || loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        let Some(job) = jobs.get(i) else { break };
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(job)))
            .unwrap_or_else(|panic| {
                let why = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                Err(Error::failure(format!(
                    "{}: the run panicked: {why}",
                    describe(job)
                )))
            });
        if let Ok(mut slots) = results.lock() {
            slots[i] = Some(r);
        }
    };
    std::thread::scope(|scope| {
        let mut spawned = 0;
        for k in 0..threads {
            let builder = std::thread::Builder::new().name(format!("{name}-{k}"));
            if builder.spawn_scoped(scope, worker).is_ok() {
                spawned += 1;
            }
        }
        if spawned == 0 {
            worker();
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(Error::failure("a worker stopped"))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_job_order_and_a_panic_names_its_job() {
        let jobs: Vec<u64> = (0..20).collect();
        for threads in [1, 3] {
            let results = run_all(
                "test",
                threads,
                &jobs,
                |j| format!("job {j}"),
                |&j| {
                    if j == 7 {
                        panic!("seven");
                    }
                    Ok(j * j)
                },
            );
            assert_eq!(results.len(), 20);
            for (j, r) in jobs.iter().zip(&results) {
                match r {
                    Ok(v) => assert_eq!(*v, j * j),
                    Err(e) => {
                        assert_eq!(*j, 7);
                        assert_eq!(e.to_string(), "job 7: the run panicked: seven");
                    }
                }
            }
        }
        assert!(run_all("test", 2, &[] as &[u8], |_| String::new(), |_| Ok(())).is_empty());
    }
}
