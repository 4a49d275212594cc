//! Byte-level mutations (flip, insert, delete, splice) of every embedded
//! preset and of a real checkpoint: the parsers never panic, refuse bad
//! input with a message (an input error, exit code 2), and
//! whatever they accept passed validation, so it runs within the limits.

mod common;

use std::path::Path;
use std::sync::OnceLock;
use std::time::Duration;

use musclelab::config::limits;
use musclelab::experiment::{checkpoint, checkpoint_writer};
use musclelab::{preset, Error};
use proptest::prelude::*;

/// One edit of a byte string; positions are taken modulo its length.
#[derive(Clone, Debug)]
enum Mutation {
    Flip(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    /// Copies `len` bytes from `from` over to `to` (inserted).
    Splice {
        from: usize,
        to: usize,
        len: usize,
    },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Bytes that matter to RON more often than chance.
    let byte = prop_oneof![
        any::<u8>(),
        prop::sample::select(b"()[],:.-+e0123456789\"\\/*\n #".to_vec()),
    ];
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(p, b)| Mutation::Flip(p, b)),
        (any::<usize>(), byte).prop_map(|(p, b)| Mutation::Insert(p, b)),
        (any::<usize>(), 1usize..16).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (any::<usize>(), any::<usize>(), 1usize..64).prop_map(|(from, to, len)| Mutation::Splice {
            from,
            to,
            len
        }),
    ]
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    let n = bytes.len().max(1);
    match *m {
        Mutation::Flip(p, bit) => {
            if !bytes.is_empty() {
                bytes[p % n] ^= 1 << bit;
            }
        }
        Mutation::Insert(p, b) => bytes.insert(p % (bytes.len() + 1), b),
        Mutation::Delete(p, len) => {
            let start = p % n;
            let end = (start + len).min(bytes.len());
            bytes.drain(start.min(end)..end);
        }
        Mutation::Splice { from, to, len } => {
            let start = from % n;
            let end = (start + len).min(bytes.len());
            let piece: Vec<u8> = bytes[start.min(end)..end].to_vec();
            let at = to % (bytes.len() + 1);
            bytes.splice(at..at, piece);
        }
    }
}

fn mutated(text: &[u8], edits: &[Mutation]) -> Vec<u8> {
    let mut bytes = text.to_vec();
    for m in edits {
        apply(&mut bytes, m);
    }
    bytes
}

/// A checkpoint of 2 trials of each of two presets (with and without the
/// forward model), made through the library: the snapshot's text and its
/// history file's.
fn checkpoints() -> &'static [(String, String); 2] {
    static TEXT: OnceLock<[(String, String); 2]> = OnceLock::new();
    TEXT.get_or_init(|| {
        ["fig5-no-delay", "fig9-mme-delay100"].map(|name| {
            let mut run = musclelab::experiment::Run::new(preset::load(name).unwrap());
            run.train_trial();
            run.train_trial();
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("c.ckpt");
            checkpoint_writer::save(&path, &run, &[]).unwrap();
            let history = musclelab::experiment::history::history_path(&path);
            (
                std::fs::read_to_string(&path).unwrap(),
                std::fs::read_to_string(history).unwrap(),
            )
        })
    })
}

/// Writes a checkpoint's mutated snapshot `bytes` to `dir/name` with the
/// unmutated `history` beside it.
fn write_checkpoint(dir: &Path, name: &str, bytes: &[u8], history: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let beside = musclelab::experiment::history::history_path(&path);
    std::fs::write(beside, history).unwrap();
    path
}

fn check_preset(text: &str) -> Result<(), TestCaseError> {
    let result = preset::parse(text, "fuzz.ron");
    match result {
        Ok(config) => {
            prop_assert!(config.task.steps_per_trial() <= limits::MAX_STEPS_PER_TRIAL);
            prop_assert!(limits::weight_steps(&config) <= limits::MAX_WEIGHT_STEPS_PER_TRIAL);
        }
        Err(Error::Input(m)) => prop_assert!(m.starts_with("fuzz.ron"), "{m}"),
        Err(e) => prop_assert!(false, "not an input error: {e}"),
    }
    Ok(())
}

fn check_checkpoint(dir: &Path, bytes: &[u8], history: &str) -> Result<(), TestCaseError> {
    let path = write_checkpoint(dir, "fuzz.ckpt", bytes, history);
    let result = checkpoint::load(&path);
    match result {
        Ok(loaded) => {
            let c = &loaded.run.config;
            prop_assert!(limits::weight_steps(c) <= limits::MAX_WEIGHT_STEPS_PER_TRIAL);
            prop_assert_eq!(loaded.run.history.len() as u64, loaded.run.trials_done);
        }
        Err(Error::Input(m)) => prop_assert!(m.contains("fuzz.ckpt"), "{m}"),
        Err(e) => prop_assert!(false, "not an input error: {e}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn mutated_presets_are_parsed_or_refused(
        which in 0..preset::EMBEDDED.len(),
        edits in prop::collection::vec(mutation(), 1..6),
    ) {
        let bytes = mutated(preset::EMBEDDED[which].1.as_bytes(), &edits);
        check_preset(&String::from_utf8_lossy(&bytes))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn mutated_checkpoints_are_loaded_or_refused(
        which in 0..2usize,
        edits in prop::collection::vec(mutation(), 1..6),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let (text, history) = &checkpoints()[which];
        let bytes = mutated(text.as_bytes(), &edits);
        check_checkpoint(dir.path(), &bytes, history)?;
    }

    #[test]
    fn mutated_headers_of_checkpoints_are_loaded_or_refused(
        edits in prop::collection::vec(mutation(), 1..6),
    ) {
        // The weights are most of the file; mutate the part before them.
        let (text, history) = &checkpoints()[1];
        let head = text.find("hidden_weights").unwrap();
        let mut bytes = mutated(&text.as_bytes()[..head], &edits);
        bytes.extend_from_slice(&text.as_bytes()[head..]);
        let dir = tempfile::tempdir().unwrap();
        check_checkpoint(dir.path(), &bytes, history)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn the_binary_never_panics_on_mutated_files(
        which in 0..preset::EMBEDDED.len(),
        edits in prop::collection::vec(mutation(), 1..4),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.ron");
        std::fs::write(&p, mutated(preset::EMBEDDED[which].1.as_bytes(), &edits)).unwrap();
        let (text, history) = &checkpoints()[0];
        let c = write_checkpoint(dir.path(), "c.ckpt", &mutated(text.as_bytes(), &edits), history);
        for args in [
            vec!["simulate", "--activation", "0,0,0,0,0,0", "--duration", "0.1", "--preset", p.to_str().unwrap()],
            vec!["eval", "--checkpoint", c.to_str().unwrap()],
        ] {
            let out = common::musclelab().args(&args).timeout(Duration::from_secs(20)).output().unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            prop_assert!(!stderr.contains("panicked"), "{stderr}");
            let code = out.status.code();
            prop_assert!(code == Some(0) || (code == Some(2) && !stderr.is_empty()), "{code:?} {stderr}");
        }
    }
}
