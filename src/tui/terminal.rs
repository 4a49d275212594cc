//! The terminal the lab and the monitor draw on, and the signals that
//! concern it.
//!
//! [`Tty::open`] refuses to start without a terminal (stdin and stdout must
//! both be one), then enters raw mode and the alternate screen and hides
//! the cursor; dropping the [`Tty`] leaves the alternate screen, ends raw
//! mode and shows the cursor again, whichever way the event loop ended. A
//! panic restores the terminal before its message is printed.
//!
//! Signals only set flags (nothing else runs in a signal handler); the
//! event loop reads them with [`Tty::signal`] once per poll:
//! - SIGINT, SIGTERM, SIGHUP, SIGQUIT end the loop ([`Signal::End`]); the
//!   process then exits with 128 + the signal's number (after SIGHUP and
//!   SIGTERM the lab first saves its run: [`crate::tui::run`]). Once the terminal is
//!   restored, another one (while the lab shuts down) ends the process at
//!   once, with its code; one that comes before is the same ending.
//! - SIGTSTP (`kill -TSTP`, a job-control stop; Ctrl-Z in raw mode is a
//!   key) restores the terminal and stops the process; on SIGCONT it
//!   returns to raw mode and the alternate screen and asks for a full
//!   redraw ([`Signal::Redraw`]). A SIGCONT after a stop it did not see
//!   (SIGSTOP) does the same.
//! - SIGWINCH reaches the loops as crossterm's resize event.

use std::io::{self, IsTerminal, Write};
use std::ops::{Deref, DerefMut};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Once};

use ratatui::crossterm::cursor::{Hide, Show};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{
    disable_raw_mode, enable_raw_mode, EnterAlternateScreen, LeaveAlternateScreen,
};
use ratatui::DefaultTerminal;
use signal_hook::consts::signal::{SIGCONT, SIGINT, SIGQUIT, SIGSTOP, SIGTSTP};
pub use signal_hook::consts::signal::{SIGHUP, SIGTERM};

use crate::error::{Error, Result};

/// The signals that end the lab.
pub const ENDING_SIGNALS: [i32; 4] = [SIGINT, SIGTERM, SIGHUP, SIGQUIT];

/// The message (exit code 2) when stdin or stdout is not a terminal.
pub const NEEDS_A_TERMINAL: &str = "musclelab tui needs a terminal: stdin and stdout must both be one (not a pipe, a file or /dev/null); run it in a terminal, or use `musclelab train` for headless training";

/// What the event loop must do after the signals that came since its last
/// look.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// Nothing came.
    None,
    /// The process was stopped and continued: the screen was cleared and
    /// must be drawn again in full.
    Redraw,
    /// A signal that ends the lab came (its number).
    End(i32),
}

/// The exit code of a process ended by `signal` (128 + its number: 130 for
/// SIGINT, 143 for SIGTERM, 129 for SIGHUP, 131 for SIGQUIT).
pub fn exit_code(signal: i32) -> i32 {
    128 + signal
}

/// The ending signal's flag, readable after the [`Tty`] is gone (a signal
/// that comes while the threads are joined counts too).
#[derive(Clone)]
pub struct Ending(Arc<AtomicUsize>);

impl Ending {
    /// The last ending signal that came, if any.
    pub fn signal(&self) -> Option<i32> {
        match self.0.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s as i32),
        }
    }
}

/// The flags the signal handlers set.
struct Flags {
    /// The number of the last ending signal (0: none yet).
    ended: Arc<AtomicUsize>,
    /// Set once the terminal is restored (the [`Tty`] dropped): arms the
    /// immediate exit on a signal that comes while the lab shuts down. Not
    /// set by the handlers, so two quick signals before the event loop has
    /// looked cannot end the process with the terminal still raw.
    ending: Arc<AtomicBool>,
    /// SIGTSTP came.
    suspend: Arc<AtomicBool>,
    /// SIGCONT came.
    resumed: Arc<AtomicBool>,
}

impl Flags {
    /// Registers the handlers. They stay registered for the rest of the
    /// process (the lab and the monitor run once per process), so a signal
    /// that comes while the threads are joined still counts.
    fn register() -> io::Result<Self> {
        use signal_hook::flag;
        let flags = Self {
            ended: Arc::new(AtomicUsize::new(0)),
            ending: Arc::new(AtomicBool::new(false)),
            suspend: Arc::new(AtomicBool::new(false)),
            resumed: Arc::new(AtomicBool::new(false)),
        };
        for signal in ENDING_SIGNALS {
            // The exit must be registered first: it runs only when an
            // earlier signal has set `ending`.
            flag::register_conditional_shutdown(
                signal,
                exit_code(signal),
                Arc::clone(&flags.ending),
            )?;
            flag::register_usize(signal, Arc::clone(&flags.ended), signal as usize)?;
        }
        flag::register(SIGTSTP, Arc::clone(&flags.suspend))?;
        flag::register(SIGCONT, Arc::clone(&flags.resumed))?;
        Ok(flags)
    }
}

/// `Ok` when stdin and stdout are both terminals, else the error (exit
/// code 2) that says the lab needs one; nothing is written to stdout.
pub fn require_terminal() -> Result<()> {
    if io::stdin().is_terminal() && io::stdout().is_terminal() {
        Ok(())
    } else {
        Err(Error::input(NEEDS_A_TERMINAL))
    }
}

/// Puts the terminal in the lab's state: raw mode, the alternate screen, no
/// cursor.
fn enter() -> io::Result<()> {
    enable_raw_mode()?;
    execute!(io::stdout(), EnterAlternateScreen, Hide)
}

/// Puts the terminal back as the shell had it: raw mode off, the main
/// screen, the cursor shown. Each step is tried even when an earlier one
/// failed (a hung-up terminal fails them all; there is nothing to report
/// to then).
pub fn restore() {
    let _ = disable_raw_mode();
    let mut out = io::stdout();
    let _ = execute!(out, LeaveAlternateScreen, Show);
    let _ = out.flush();
}

/// Installs (once per process) a panic hook that restores the terminal
/// before the panic's message is printed.
fn restore_on_panic() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore();
            previous(info);
        }));
    });
}

/// The lab's terminal: the ratatui terminal (through `Deref`) and the
/// signal flags. Dropping it restores the terminal.
pub struct Tty {
    /// Always `Some` until the [`Tty`] is dropped.
    terminal: Option<DefaultTerminal>,
    flags: Flags,
}

impl Tty {
    /// Checks that stdin and stdout are terminals (exit code 2 if not),
    /// registers the signal handlers, installs the panic hook and enters
    /// raw mode and the alternate screen. On an error the terminal is left
    /// as it was.
    pub fn open() -> Result<Self> {
        require_terminal()?;
        let flags = Flags::register()
            .map_err(|e| Error::failure(format!("cannot handle the signals: {e}")))?;
        restore_on_panic();
        let opened = enter().and_then(|()| {
            ratatui::Terminal::new(ratatui::backend::CrosstermBackend::new(io::stdout()))
        });
        match opened {
            Ok(terminal) => Ok(Self {
                terminal: Some(terminal),
                flags,
            }),
            Err(e) => {
                restore();
                Err(Error::failure(format!("cannot open the terminal: {e}")))
            }
        }
    }

    /// What the signals since the last call ask for. An ending signal wins;
    /// a SIGTSTP restores the terminal and stops the process here, and once
    /// continued, the terminal is set up again and cleared (as after a
    /// SIGCONT alone): [`Signal::Redraw`].
    pub fn signal(&mut self) -> Signal {
        if let Some(s) = self.ending().signal() {
            return Signal::End(s);
        }
        if self.flags.suspend.swap(false, Ordering::SeqCst) {
            restore();
            // The default action of SIGTSTP, which its handler replaced.
            let _ = signal_hook::low_level::raise(SIGSTOP);
            // Continued: SIGCONT has come (or comes now); it is handled
            // right here.
            self.flags.resumed.store(true, Ordering::SeqCst);
        }
        if self.flags.resumed.swap(false, Ordering::SeqCst) {
            self.resume();
            return Signal::Redraw;
        }
        Signal::None
    }

    /// The ending signal's flag.
    pub fn ending(&self) -> Ending {
        Ending(Arc::clone(&self.flags.ended))
    }

    /// After a stop: raw mode again (whatever the shell set meanwhile), the
    /// alternate screen, no cursor, and a cleared screen so that the next
    /// draw writes every cell.
    fn resume(&mut self) {
        // Raw mode is switched off first: crossterm would otherwise keep
        // the mode it believes is still on.
        let _ = disable_raw_mode();
        let _ = enter();
        // Not `Terminal::clear`: it asks the terminal where the cursor is
        // and waits for the answer. A resize to the current size clears the
        // screen and forgets what was drawn, without asking.
        if let Ok(size) = self.size() {
            let _ = self.resize(size.into());
        }
    }
}

impl Deref for Tty {
    type Target = DefaultTerminal;

    fn deref(&self) -> &DefaultTerminal {
        self.terminal.as_ref().expect("set until dropped")
    }
}

impl DerefMut for Tty {
    fn deref_mut(&mut self) -> &mut DefaultTerminal {
        self.terminal.as_mut().expect("set until dropped")
    }
}

impl Drop for Tty {
    fn drop(&mut self) {
        // Not ratatui's own drop: when the terminal has hung up, showing
        // the cursor fails and it prints that with `eprintln!`, which
        // panics on a stderr that is gone. `restore` shows the cursor.
        std::mem::forget(self.terminal.take());
        restore();
        self.flags.ending.store(true, Ordering::SeqCst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ending_signal_gives_128_plus_its_number() {
        let codes: Vec<i32> = ENDING_SIGNALS.iter().map(|&s| exit_code(s)).collect();
        assert_eq!(codes, [130, 143, 129, 131]);
    }

    #[test]
    fn the_message_names_the_command_and_what_it_needs() {
        assert!(NEEDS_A_TERMINAL.starts_with("musclelab tui needs a terminal"));
    }
}
