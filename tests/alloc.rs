//! No allocation on the per-step path: after a few warm-up trials, a trial
//! allocates a small constant number of times (the weight snapshot it can
//! roll back to, the amortised growth of the history), whatever its length.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use musclelab::experiment::Run;
use musclelab::preset;

thread_local! {
    /// Allocations made by this thread.
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

/// The system allocator, counting the allocations of each thread.
struct Counting;

// SAFETY: every call is forwarded unchanged to the system allocator; the
// counter is a thread-local `Cell` with a const initialiser (it never
// allocates).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// `(steps, allocations)` of each of `trials` trials after `warm_up` ones.
fn per_trial(preset: &str, warm_up: usize, trials: usize) -> Vec<(u32, u64)> {
    let mut run = Run::new(preset::load(preset).unwrap());
    for _ in 0..warm_up {
        run.train_trial();
    }
    (0..trials)
        .map(|_| {
            let before = allocations();
            let steps = run.train_trial().steps;
            (steps, allocations() - before)
        })
        .collect()
}

#[test]
fn a_trial_allocates_a_small_constant_whatever_its_length() {
    for preset in ["fig5-no-delay", "fig7-delay200-model", "unknown-delay100"] {
        let trials = per_trial(preset, 5, 60);
        let steps: u32 = trials.iter().map(|t| t.0).sum();
        let most = trials.iter().map(|t| t.1).max().unwrap();
        let least = trials.iter().map(|t| t.1).min().unwrap();
        eprintln!("{preset}: {steps} steps in 60 trials, {least}..={most} allocations a trial");
        assert!(
            steps >= 60 * 20,
            "{preset}: trials too short to tell ({steps} steps)"
        );
        // The snapshot of the weights (one vector per layer and network)
        // plus, now and then, the history's growth: never one per step.
        assert!(
            most <= 8,
            "{preset}: up to {most} allocations in a trial: {trials:?}"
        );
        assert!(
            most - least <= 1,
            "{preset}: allocations vary with the trial: {trials:?}"
        );
    }
}
