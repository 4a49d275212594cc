//! The look by the locale, through the real binary in a pseudo-terminal:
//! under `LANG=C LC_ALL=C` the lab and the monitor send plain ASCII only
//! (not one byte >= 0x80), under a UTF-8 locale braille and box drawing as
//! before, and `--unicode` forces them under C. Waits are bounded; nothing
//! asserts on timing.

mod common;

use std::path::Path;

use common::musclelab_path;
use common::tui::{pty_command, Pty};

/// `musclelab ARGS` in a pty in `dir` with the locale variables `env`
/// (`LC_ALL`, `LC_CTYPE`, `LANG`: each given, or removed).
fn spawn(dir: &Path, args: &[&str], env: [Option<&str>; 3]) -> Pty {
    let mut cmd = pty_command(dir, musclelab_path(), args);
    for (name, value) in ["LC_ALL", "LC_CTYPE", "LANG"].iter().zip(env) {
        match value {
            Some(v) => cmd.env(name, v),
            None => cmd.env_remove(name),
        }
    }
    Pty::spawn(cmd)
}

/// Waits until the program has drawn its screen (`quit` in the footer)
/// and sent at least `bytes` bytes; quits it with `q`; every byte it sent.
fn bytes_sent(mut pty: Pty, bytes: usize) -> Vec<u8> {
    pty.wait_for("the screen", |s| s.contains("quit"));
    pty.wait_until("the bytes", |p| p.bytes().len() >= bytes);
    pty.send(b"q");
    let (code, bytes) = pty.exit();
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&bytes));
    bytes
}

fn non_ascii(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b >= 0x80).count()
}

/// Braille (U+2800..U+28FF: E2 A0..A3) in UTF-8 bytes.
fn has_braille(bytes: &[u8]) -> bool {
    bytes
        .windows(2)
        .any(|w| w[0] == 0xE2 && (0xA0..=0xA3).contains(&w[1]))
}

/// Box drawing (U+2500..U+257F: E2 94..95) in UTF-8 bytes.
fn has_box_drawing(bytes: &[u8]) -> bool {
    bytes
        .windows(2)
        .any(|w| w[0] == 0xE2 && (0x94..=0x95).contains(&w[1]))
}

const C: [Option<&str>; 3] = [Some("C"), None, Some("C")];
const UTF8: [Option<&str>; 3] = [None, None, Some("en_US.UTF-8")];

#[test]
fn under_the_c_locale_the_lab_sends_no_byte_above_ascii() {
    let dir = tempfile::tempdir().unwrap();
    let lab = ["tui", "--preset", "fig5-no-delay", "--autosave", "0"];
    for env in [
        C,
        [None, None, None],
        [None, Some("POSIX"), Some("en_US.UTF-8")],
    ] {
        let bytes = bytes_sent(spawn(dir.path(), &lab, env), 60_000);
        assert_eq!(
            non_ascii(&bytes),
            0,
            "{env:?}: {}",
            String::from_utf8_lossy(&bytes)
        );
    }
    // A UTF-8 locale: braille and box drawing, as before.
    for env in [
        UTF8,
        [None, None, Some("C.UTF-8")],
        [Some("x.utf8"), None, Some("C")],
    ] {
        let bytes = bytes_sent(spawn(dir.path(), &lab, env), 60_000);
        assert!(has_braille(&bytes) && has_box_drawing(&bytes), "{env:?}");
    }
    // --unicode forces them under C; --ascii keeps ASCII under UTF-8.
    let mut unicode = lab.to_vec();
    unicode.push("--unicode");
    let bytes = bytes_sent(spawn(dir.path(), &unicode, C), 60_000);
    assert!(has_braille(&bytes) && has_box_drawing(&bytes));
    let mut ascii = lab.to_vec();
    ascii.push("--ascii");
    let bytes = bytes_sent(spawn(dir.path(), &ascii, UTF8), 60_000);
    assert_eq!(non_ascii(&bytes), 0);
}

#[test]
fn under_the_c_locale_the_monitor_sends_no_byte_above_ascii() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = common::sweep::plan(
        dir.path(),
        "sweep",
        r#"(base: "fig5-no-delay", trials: 20, seeds: [1, 2])"#,
    );
    let monitor = ["tui", "--sweep", sweep.to_str().unwrap()];
    let bytes = bytes_sent(spawn(dir.path(), &monitor, C), 500);
    assert_eq!(non_ascii(&bytes), 0, "{}", String::from_utf8_lossy(&bytes));
    let bytes = bytes_sent(spawn(dir.path(), &monitor, UTF8), 500);
    assert!(has_box_drawing(&bytes));
    let mut unicode = monitor.to_vec();
    unicode.push("--unicode");
    let bytes = bytes_sent(spawn(dir.path(), &unicode, C), 500);
    assert!(has_box_drawing(&bytes));
}

#[test]
fn ascii_and_unicode_together_are_refused() {
    common::refused(
        common::musclelab()
            .args(["tui", "--ascii", "--unicode"])
            .assert(),
        "--unicode",
    );
}
