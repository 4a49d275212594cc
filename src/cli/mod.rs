//! The command line: clap definitions and one function per subcommand.

mod bench;
mod eval;
mod presets;
mod reproduce;
mod simulate;
mod train;
mod tui;

use clap::{Parser, Subcommand};

use musclelab::Result;

#[derive(Parser, Debug)]
#[command(
    name = "musclelab",
    version,
    about = "A muscle-driven arm that learns to reach (Izawa, Kondo & Ito 2003)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// The plant alone under a constant command, from rest at the reference
    /// posture, no noise; CSV on stdout.
    Simulate(simulate::SimulateArgs),
    /// List the embedded presets, or print one as RON.
    Presets(presets::PresetsArgs),
    /// Headless training; progress bar on stderr, summary on stdout.
    Train(train::TrainArgs),
    /// Greedy trials of a checkpoint (no exploration, no learning).
    Eval(eval::EvalArgs),
    /// Full-training throughput on one thread; last line `steps_per_sec=N`.
    Bench(bench::BenchArgs),
    /// The paper's experiments (MODEL.md section 4) for several seeds on all
    /// cores: CSVs, SVG figures, a Markdown report of the claims.
    Reproduce(reproduce::ReproduceArgs),
    /// The terminal lab (also what `musclelab` alone opens).
    Tui(tui::TuiArgs),
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Simulate(args)) => simulate::run(&args),
        Some(Command::Presets(args)) => presets::run(&args),
        Some(Command::Train(args)) => train::run(&args),
        Some(Command::Eval(args)) => eval::run(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Reproduce(args)) => reproduce::run(&args),
        Some(Command::Tui(args)) => tui::run(&args),
        None => tui::run(&tui::TuiArgs::default()),
    }
}
