//! Paper-scale learning checks. They take tens of seconds each, so they are
//! `#[ignore]`d in the default suite; run them with
//! `cargo test --release --test paper_scale -- --ignored`.

use musclelab::experiment::metrics::last_window;
use musclelab::experiment::metrics::summary::SUCCESS_RATE;
use musclelab::experiment::Run;
use musclelab::preset;

#[test]
#[ignore = "paper scale: about 25 s"]
fn fig5_no_delay_learns_the_reach_within_30000_trials() {
    let config = preset::load("fig5-no-delay").unwrap();
    let mut run = Run::new(config);
    for _ in 0..30_000 {
        run.train_trial();
    }
    let last = last_window(run.history.last_window(), 1000);
    assert!(
        last.real(&SUCCESS_RATE) >= 0.7,
        "success {:.3}",
        last.real(&SUCCESS_RATE)
    );
    let greedy = run.greedy_trial(0, None);
    assert!(greedy.reached && greedy.held_goal, "{greedy:?}");
}
