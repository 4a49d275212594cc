//! `musclelab tui` (and `musclelab` alone): the terminal lab.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use musclelab::preset::DEFAULT_PRESET;
use musclelab::tui::theme::Glyphs;
use musclelab::tui::{self, terminal, Options, Start};
use musclelab::Result;

#[derive(Args, Debug)]
pub struct TuiArgs {
    /// Preset name or path to a .ron file (default: the lab's default preset).
    #[arg(long, conflicts_with = "resume")]
    preset: Option<String>,
    /// Continue the run saved in this checkpoint.
    #[arg(long, value_name = "CKPT")]
    resume: Option<PathBuf>,
    /// Draw with plain ASCII (no braille, no box drawing); the default
    /// when the locale (LC_ALL, LC_CTYPE, LANG) is not UTF-8.
    #[arg(long, conflicts_with = "unicode")]
    ascii: bool,
    /// Draw with braille and box drawing even when the locale is not UTF-8.
    #[arg(long)]
    unicode: bool,
    /// Autosave the run every K trials to the file `s` saves to (0: never).
    #[arg(long, value_name = "K", default_value_t = tui::DEFAULT_AUTOSAVE, conflicts_with = "sweep")]
    autosave: u64,
    /// Compare against the run saved in this checkpoint (read only): its
    /// curves dim behind the run's, its greedy hand path in the arm view.
    #[arg(long, value_name = "CKPT")]
    baseline: Option<PathBuf>,
    /// Watch the sweep planned in DIR (read-only) instead of training.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["preset", "resume", "baseline"])]
    sweep: Option<PathBuf>,
}

/// `musclelab` alone: the lab on the default preset, flags at their defaults.
impl Default for TuiArgs {
    fn default() -> Self {
        Self {
            preset: None,
            resume: None,
            ascii: false,
            unicode: false,
            autosave: tui::DEFAULT_AUTOSAVE,
            baseline: None,
            sweep: None,
        }
    }
}

/// The look the flags ask for.
fn glyphs(args: &TuiArgs) -> Glyphs {
    match (args.ascii, args.unicode) {
        (true, _) => Glyphs::Ascii,
        (_, true) => Glyphs::Unicode,
        _ => Glyphs::Locale,
    }
}

/// Runs the lab (or the monitor); after an ending signal the process exits
/// with 128 + its number, once the terminal is restored (and, after SIGHUP
/// or SIGTERM, the lab's run saved).
pub fn run(args: &TuiArgs) -> Result<()> {
    if let Some(dir) = &args.sweep {
        let signal = tui::monitor::run(dir, glyphs(args))?;
        exit_on_signal(signal);
        return Ok(());
    }
    let start = match (&args.resume, &args.preset) {
        (Some(path), _) => Start::Resume(path.clone()),
        (None, Some(spec)) => Start::Preset(spec.clone()),
        (None, None) => Start::Preset(DEFAULT_PRESET.to_string()),
    };
    let ended = tui::run(&Options {
        start,
        glyphs: glyphs(args),
        baseline: args.baseline.clone(),
        autosave_every: args.autosave,
    })?;
    let summary = ended.totals;
    // Rates over the time spent training: a paused lab does not lower them.
    let train_s = summary.train_s.max(1e-9);
    // Not `eprintln!`: after a hang-up stderr may be gone, and a failed
    // write must not turn the signal's exit into a panic.
    let _ = writeln!(
        std::io::stderr(),
        "musclelab: trained {} trials, {} steps in {:.1} s of training ({:.0} trials/s, {:.0} steps/s; the lab was open {:.1} s)",
        summary.trials,
        summary.steps,
        summary.train_s,
        summary.trials as f64 / train_s,
        summary.steps as f64 / train_s,
        summary.wall_s,
    );
    if let Some(saved) = &ended.saved {
        let _ = writeln!(std::io::stderr(), "musclelab: {}", saved.text);
    }
    exit_on_signal(ended.signal);
    Ok(())
}

/// Ends the process with 128 + `signal` when a signal ended the session,
/// saying so on stderr.
fn exit_on_signal(signal: Option<i32>) {
    if let Some(s) = signal {
        let _ = writeln!(
            std::io::stderr(),
            "musclelab: stopped by {}",
            signal_name(s)
        );
        std::process::exit(terminal::exit_code(s));
    }
}

/// `SIGTERM` for 15, and so on (`signal N` for one the lab does not handle).
fn signal_name(signal: i32) -> String {
    signal_hook::low_level::signal_name(signal)
        .map_or_else(|| format!("signal {signal}"), String::from)
}
