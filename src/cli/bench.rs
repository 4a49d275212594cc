//! `musclelab bench`: full-training throughput on one thread.

use std::time::Instant;

use clap::Args;

use musclelab::experiment::Run;
use musclelab::simd;
use musclelab::{preset, Result};

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Preset name or path to a .ron file.
    #[arg(long, default_value = preset::DEFAULT_PRESET)]
    preset: String,
    /// Control steps of training to time (whole trials, at least this many).
    #[arg(long, default_value_t = 1_000_000, value_parser = super::count(1, 10_000_000_000), allow_negative_numbers = true)]
    steps: u64,
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let config = preset::load(&args.preset)?;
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
