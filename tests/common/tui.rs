//! Helpers shared by the terminal lab's tests: a lab with nothing received,
//! a key press, a trainer on a real run, the text of a drawn screen, and
//! [`Pty`], the real binary in a pseudo-terminal.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

use musclelab::experiment::Run;
use musclelab::preset;
use musclelab::tui::app::{App, Msg};
use musclelab::tui::theme::Theme;
use musclelab::tui::trainer::Trainer;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::Terminal;

/// A lab drawn with `theme`, looking for checkpoints in `.`.
pub fn app_with(theme: Theme) -> App {
    App::new(theme, PathBuf::from("."))
}

/// A lab in colour and braille, looking for checkpoints in `.`.
pub fn app() -> App {
    app_with(Theme {
        color: true,
        ascii: false,
    })
}

/// A press of `code` without modifiers.
pub fn key(code: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

/// A fresh run of `fig5-no-delay`, with `seed` instead of the preset's.
pub fn fig5(seed: Option<u64>) -> Run {
    let mut config = preset::load("fig5-no-delay").unwrap();
    if let Some(s) = seed {
        config.seed = s;
    }
    Run::new(config)
}

/// A trainer for `run` that saves in `dir`.
pub fn trainer_in(dir: &Path, run: Run) -> Trainer {
    Trainer::new(run, Vec::new(), None, dir.to_path_buf())
}

/// A trainer for a fresh run of `fig5-no-delay` that saves in a new
/// temporary directory (removed when the returned guard is dropped: keep
/// it alive as long as the trainer).
pub fn fig5_trainer() -> (tempfile::TempDir, Trainer) {
    let dir = tempfile::tempdir().unwrap();
    let trainer = trainer_in(dir.path(), fig5(None));
    (dir, trainer)
}

/// `app` drawn on a `width` x `height` test terminal.
pub fn render(app: &App, width: u16, height: u16) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| f.render_widget(app, f.area())).unwrap();
    terminal.backend().buffer().clone()
}

/// The buffer's text, one line per row.
pub fn text(buf: &Buffer) -> String {
    text_in(buf, buf.area)
}

/// The text inside `rect` of `buf`, one line per row.
pub fn text_in(buf: &Buffer, rect: Rect) -> String {
    let mut out = String::new();
    for y in rect.top()..rect.bottom() {
        for x in rect.left()..rect.right() {
            out.push_str(buf[(x, y)].symbol());
        }
        out.push('\n');
    }
    out
}

/// Rows of a [`Pty`]'s terminal.
pub const ROWS: u16 = 30;
/// Columns of a [`Pty`]'s terminal.
pub const COLS: u16 = 100;

fn nonzero(n: u16) -> std::num::NonZeroU16 {
    std::num::NonZeroU16::new(n).expect("a size of at least 1")
}

/// A program in a pseudo-terminal of [`ROWS`] x [`COLS`]: every byte it
/// wrote, and the screen a terminal emulator shows for them.
pub struct Pty {
    bytes: Arc<Mutex<Vec<u8>>>,
    /// The terminal emulator fed with the program's output.
    pub parser: Arc<Mutex<vt100::Parser>>,
    child: Box<dyn portable_pty::Child + Send + Sync>,
    writer: Box<dyn Write + Send>,
    master: Box<dyn portable_pty::MasterPty + Send>,
    reader: thread::JoinHandle<()>,
    /// How long [`Pty::wait_for`] waits (slow machines: generous).
    pub start: Duration,
    /// How long [`Pty::exit`] and [`Pty::quit`] wait for the exit.
    pub exit: Duration,
}

/// `program ARGS` in `dir` with `TERM=xterm-256color`, ready for more
/// settings before [`Pty::spawn`].
pub fn pty_command(dir: &Path, program: &str, args: &[&str]) -> portable_pty::CommandBuilder {
    let mut cmd = portable_pty::CommandBuilder::new(program);
    cmd.args(args);
    cmd.cwd(dir);
    cmd.env("TERM", "xterm-256color");
    cmd
}

impl Pty {
    /// Runs `cmd` in a new pseudo-terminal; waits of 60 s to start and
    /// 20 s to exit.
    pub fn spawn(cmd: portable_pty::CommandBuilder) -> Self {
        use portable_pty::{native_pty_system, PtySize};
        let pty = native_pty_system()
            .openpty(PtySize {
                rows: ROWS,
                cols: COLS,
                pixel_width: 0,
                pixel_height: 0,
            })
            .unwrap();
        let child = pty.slave.spawn_command(cmd).unwrap();
        drop(pty.slave);
        let bytes = Arc::new(Mutex::new(Vec::new()));
        let parser = Arc::new(Mutex::new(vt100::Parser::new(
            nonzero(ROWS),
            nonzero(COLS),
            0,
        )));
        let mut source = pty.master.try_clone_reader().unwrap();
        let (all, screen) = (Arc::clone(&bytes), Arc::clone(&parser));
        // Everything the program writes, until the pty closes.
        let reader = thread::spawn(move || {
            let mut buf = [0u8; 8192];
            loop {
                match source.read(&mut buf) {
                    Ok(0) | Err(_) => break,
                    Ok(n) => {
                        all.lock().unwrap().extend_from_slice(&buf[..n]);
                        screen.lock().unwrap().process(&buf[..n]);
                    }
                }
            }
        });
        let writer = pty.master.take_writer().unwrap();
        Self {
            bytes,
            parser,
            child,
            writer,
            master: pty.master,
            reader,
            start: Duration::from_secs(60),
            exit: Duration::from_secs(20),
        }
    }

    /// The lab (`musclelab ARGS`) in `dir`.
    pub fn lab(dir: &Path, args: &[&str]) -> Self {
        Self::spawn(pty_command(dir, super::musclelab_path(), args))
    }

    /// Every byte the program wrote so far.
    pub fn bytes(&self) -> Vec<u8> {
        self.bytes.lock().unwrap().clone()
    }

    /// The screen's text now.
    pub fn screen(&self) -> String {
        self.parser.lock().unwrap().screen().contents()
    }

    /// Waits until `pred` holds for the screen; kills the program and
    /// panics with the screen after [`Pty::start`].
    pub fn wait_for(&mut self, what: &str, pred: impl Fn(&str) -> bool) -> String {
        self.wait_until(what, |p| pred(&p.screen()));
        self.screen()
    }

    /// Waits until `pred` holds; kills the program and panics after
    /// [`Pty::start`].
    pub fn wait_until(&mut self, what: &str, pred: impl Fn(&Pty) -> bool) {
        let start = Instant::now();
        while !pred(self) {
            if start.elapsed() > self.start {
                let screen = self.screen();
                let _ = self.child.kill();
                panic!("timed out waiting for {what}; the screen:\n{screen}");
            }
            thread::sleep(Duration::from_millis(50));
        }
    }

    /// Types `bytes`.
    pub fn send(&mut self, bytes: &[u8]) {
        self.writer.write_all(bytes).unwrap();
        self.writer.flush().unwrap();
    }

    /// Sends `signal` (a name: `TERM`) with kill(1).
    pub fn signal(&self, signal: &str) {
        let pid = self.child.process_id().expect("the child has a pid");
        let status = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(pid.to_string())
            .status()
            .unwrap();
        assert!(status.success(), "kill -{signal} {pid} failed");
    }

    /// Resizes the terminal (the program gets SIGWINCH) and the emulator.
    pub fn resize(&self, rows: u16, cols: u16) {
        self.master
            .resize(portable_pty::PtySize {
                rows,
                cols,
                pixel_width: 0,
                pixel_height: 0,
            })
            .unwrap();
        self.parser
            .lock()
            .unwrap()
            .set_size(nonzero(rows), nonzero(cols));
    }

    /// `true` when the terminal is in cooked mode (canonical input, echo,
    /// signals from keys), as a shell wants it; `false` in raw mode.
    pub fn cooked(&self) -> bool {
        let termios = self.master.get_termios().expect("the pty's termios");
        let flags = format!("{:?}", termios.local_flags);
        ["ICANON", "ISIG", "ECHO"].iter().all(|f| flags.contains(f))
    }

    /// Waits (at most [`Pty::exit`]) for the program to exit and for the
    /// pty to hand over its last bytes; kills it and panics with the screen
    /// if it does not exit.
    pub fn wait_exit(&mut self) -> portable_pty::ExitStatus {
        let start = Instant::now();
        let status = loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > self.exit {
                let _ = self.child.kill();
                panic!("the program did not exit; the screen:\n{}", self.screen());
            }
            thread::sleep(Duration::from_millis(50));
        };
        let start = Instant::now();
        while !self.reader.is_finished() && start.elapsed() < self.exit {
            thread::sleep(Duration::from_millis(20));
        }
        status
    }

    /// [`Pty::wait_exit`]: the exit code and every byte.
    pub fn exit(&mut self) -> (u32, Vec<u8>) {
        let status = self.wait_exit();
        (status.exit_code(), self.bytes())
    }

    /// Sends `q` and checks that the program exits with success within
    /// [`Pty::exit`].
    pub fn quit(mut self) {
        self.send(b"q");
        let status = self.wait_exit();
        assert!(status.success(), "exit status {status:?}");
    }
}
