//! `musclelab bench`: full-training throughput on one thread, or (with
//! `--plant`) the plant alone, to compare it with other simulators.

use std::time::Instant;

use clap::Args;

use musclelab::config::Config;
use musclelab::experiment::Run;
use musclelab::sim::{Activation, ArmState};
use musclelab::simd;
use musclelab::{preset, Result};

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Preset name or path to a .ron file.
    #[arg(long, default_value = preset::DEFAULT_PRESET)]
    preset: String,
    /// Control steps to time (of training: whole trials, at least this many).
    #[arg(long, default_value_t = 1_000_000, value_parser = super::count(1, 10_000_000_000), allow_negative_numbers = true)]
    steps: u64,
    /// Time the plant alone (the arm and its six muscles, one control step
    /// of RK4 sub-steps each) under a changing command, without learning.
    #[arg(long)]
    plant: bool,
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let config = preset::load(&args.preset)?;
    if args.plant {
        return plant(&config, args.steps);
    }
    let mut run = Run::new(config);
    let start = Instant::now();
    while run.steps_done < args.steps {
        run.train_trial();
    }
    let wall = start.elapsed().as_secs_f64();
    out!("preset={}", run.config.name);
    out!("simd={}", simd::path().name());
    out!("trials={}", run.trials_done);
    out!("steps={}", run.steps_done);
    out!("wall_s={wall:.3}");
    out!(
        "steps_per_sec={:.0}",
        run.steps_done as f64 / wall.max(1e-9)
    );
    Ok(())
}

/// The command at control step `t`: each muscle's activation a sine
/// between 0 and 1, of its own period (0.37-1.1 s) and phase, so that
/// muscles go slack and taut as in a reach.
fn command(t: u64, dt: f64) -> Activation {
    let time = t as f64 * dt;
    Activation::from_fn(|i, _| {
        let period = 0.37 + 0.15 * i as f64;
        0.5 + 0.5 * (std::f64::consts::TAU * time / period + i as f64).sin()
    })
}

/// `bench --plant`: `steps` control steps of one arm from the task's start
/// at rest, the command changing every step; prints the rate and the final
/// state (which also keeps the work from being optimised away).
fn plant(config: &Config, steps: u64) -> Result<()> {
    let plant = &config.plant;
    let dt = plant.dt;
    // Computed before the clock starts: the commands of 1,000 steps, repeated.
    let commands: Vec<Activation> = (0..1000).map(|t| command(t, dt)).collect();
    let mut state = ArmState::at_rest(config.task.start_posture());
    let start = Instant::now();
    for u in commands.iter().cycle().take(steps as usize) {
        state = plant.step(&state, u);
    }
    let wall = start.elapsed().as_secs_f64();
    out!("preset={}", config.name);
    out!(
        "plant=one arm, {} RK4 sub-steps per control step of {dt} s",
        plant.substeps
    );
    out!("steps={steps}");
    out!("wall_s={wall:.3}");
    out!(
        "final_state={:?}",
        state.to_array().map(|x| (x * 1e6).round() / 1e6)
    );
    out!("steps_per_sec={:.0}", steps as f64 / wall.max(1e-9));
    Ok(())
}
