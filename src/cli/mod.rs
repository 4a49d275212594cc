//! The command line: clap definitions and one function per subcommand.

/// `println!` for the commands' output on stdout: when the reader has gone
/// (`musclelab presets | head`), the process ends quietly with exit code 0
/// instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::print_line(format_args!($($arg)*))
    };
}

mod bench;
mod eval;
mod presets;
mod reproduce;
mod simulate;
mod sweep;
mod train;
mod tui;

use std::io::Write;

use clap::Parser;

/// Writes one line of output (see [`out!`]); a closed pipe ends the process
/// quietly, any other write error is reported (exit code 1).
pub fn print_line(args: std::fmt::Arguments<'_>) {
    let result = writeln!(std::io::stdout().lock(), "{args}");
    if let Err(e) = result {
        exit_on_write_error(&e);
    }
}

/// Writes `text` as it is (several lines, or none) to stdout, like
/// [`print_line`]: a closed pipe ends the process quietly.
pub fn print_text(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        exit_on_write_error(&e);
    }
}

/// Ends the process after a failed write to stdout: quietly (exit code 0)
/// when the reader has gone, with a message (exit code 1) otherwise.
pub fn exit_on_write_error(e: &std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("musclelab: writing the output: {e}");
    std::process::exit(1);
}

/// A clap value parser for a whole number in `lo..=hi` whose message says
/// which bound was broken (negative numbers reach it: the flags that use it
/// set `allow_negative_numbers`).
pub fn count(lo: u64, hi: u64) -> impl Fn(&str) -> std::result::Result<u64, String> + Clone {
    move |text: &str| {
        let n: i128 = text
            .trim()
            .parse()
            .map_err(|_| format!("must be a whole number, got {text:?}"))?;
        if n < i128::from(lo) {
            Err(format!("must be at least {lo}, got {n}"))
        } else if n > i128::from(hi) {
            Err(format!("must be at most {hi}, got {n}"))
        } else {
            Ok(n as u64)
        }
    }
}

use musclelab::simd;
use musclelab::Result;

#[derive(Parser, Debug)]
#[command(
    name = "musclelab",
    version,
    about = "A muscle-driven arm that learns to reach (Izawa, Kondo & Ito 2003)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub verb: Option<Verb>,
}

/// What `musclelab <verb>` does (clap's subcommands; distinct from the
/// learner's and the TUI trainer's `Command`s).
#[derive(clap::Subcommand, Debug)]
pub enum Verb {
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
    /// The paper's experiments (docs/MODEL.md section 4) for several seeds on all
    /// cores: CSVs, SVG figures, a Markdown report of the claims.
    Reproduce(reproduce::ReproduceArgs),
    /// Many conditions x many seeds: plan, run (all cores or Slurm), status, gather.
    Sweep(sweep::SweepArgs),
    /// The terminal lab (also what `musclelab` alone opens).
    Tui(tui::TuiArgs),
}

/// Runs the parsed command line. The commands that train (or run greedy
/// trials) first check `MUSCLELAB_SIMD` ([`simd::check_env`]; `sweep run`
/// checks it itself).
pub fn run(cli: Cli) -> Result<()> {
    if matches!(
        cli.verb,
        None | Some(
            Verb::Train(_) | Verb::Eval(_) | Verb::Bench(_) | Verb::Reproduce(_) | Verb::Tui(_)
        )
    ) {
        simd::check_env().map_err(musclelab::Error::input)?;
    }
    match cli.verb {
        Some(Verb::Simulate(args)) => simulate::run(&args),
        Some(Verb::Presets(args)) => presets::run(&args),
        Some(Verb::Train(args)) => train::run(&args),
        Some(Verb::Eval(args)) => eval::run(&args),
        Some(Verb::Bench(args)) => bench::run(&args),
        Some(Verb::Reproduce(args)) => reproduce::run(&args),
        Some(Verb::Sweep(args)) => sweep::run(&args),
        Some(Verb::Tui(args)) => tui::run(&args),
        None => tui::run(&tui::TuiArgs::default()),
    }
}
