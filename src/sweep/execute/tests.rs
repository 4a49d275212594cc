use super::*;

/// A run given up on is marked failed only under its lock: not while
/// another worker holds the run (it may be finishing it), and a marker
/// already there is left as it is.
#[test]
fn a_run_is_marked_failed_only_under_its_lock() {
    let tmp = tempfile::tempdir().unwrap();
    let root = Confined::new(tmp.path()).unwrap();
    root.create_dir_all(Path::new("runs/r")).unwrap();
    root.create_dir_all(Path::new("locks")).unwrap();
    let spec = RunSpec {
        id: "r".into(),
        condition: 0,
        seed: 1,
        trials: 10,
        preset_fnv: None,
        reused_from: None,
    };
    let failed = Layout::run_file("r", run_files::FAILED);
    let lock_rel = Layout::lock_rel("r");
    let other = KernelLock::try_acquire_file(root.open_lock(&lock_rel).unwrap(), &lock_rel)
        .unwrap()
        .unwrap();
    assert!(mark_failed(&root, &spec, "disk full"));
    assert!(
        !root.exists(&failed).unwrap(),
        "marked under another's lock"
    );
    drop(other);
    assert!(mark_failed(&root, &spec, "disk full"));
    assert_eq!(root.read(&failed, 100, "marker").unwrap(), "disk full\n");
    assert!(mark_failed(&root, &spec, "another"));
    assert_eq!(root.read(&failed, 100, "marker").unwrap(), "disk full\n");
}

#[test]
fn temp_files_name_their_writer() {
    assert_eq!(temp_pid(".checkpoint.ckpt.tmp-123"), Some(123));
    assert_eq!(temp_pid(".a.tmp-b.tmp-7"), Some(7));
    assert_eq!(temp_pid("checkpoint.ckpt.tmp-123"), None);
    assert_eq!(temp_pid(".checkpoint.ckpt.tmp-"), None);
    assert_eq!(temp_pid(".x.tmp-12x"), None);
}

#[test]
fn tidy_removes_only_what_the_dead_left() {
    let tmp = tempfile::tempdir().unwrap();
    let root = Confined::new(tmp.path()).unwrap();
    root.create_dir_all(Path::new("runs/r")).unwrap();
    let me = std::process::id();
    let dead = u32::MAX - 1;
    let file = |name: &str| Layout::run_file("r", name);
    root.write(&file(&format!(".checkpoint.ckpt.tmp-{me}")), "live")
        .unwrap();
    root.write(&file(&format!(".checkpoint.ckpt.tmp-{dead}")), "dead")
        .unwrap();
    root.write(
        &file("checkpoint.ckpt.lock"),
        format!("{me} {}\n", files::host()),
    )
    .unwrap();
    tidy(&root, "r", None);
    assert!(root
        .exists(&file(&format!(".checkpoint.ckpt.tmp-{me}")))
        .unwrap());
    assert!(!root
        .exists(&file(&format!(".checkpoint.ckpt.tmp-{dead}")))
        .unwrap());
    assert!(root.exists(&file("checkpoint.ckpt.lock")).unwrap());
    root.write(
        &file("checkpoint.ckpt.lock"),
        format!("{dead} {}\n", files::host()),
    )
    .unwrap();
    tidy(&root, "r", None);
    assert!(!root.exists(&file("checkpoint.ckpt.lock")).unwrap());
    // Another host's lock is never taken for dead.
    root.write(
        &file("checkpoint.ckpt.lock"),
        format!("{dead} elsewhere-host\n"),
    )
    .unwrap();
    tidy(&root, "r", None);
    assert!(root.exists(&file("checkpoint.ckpt.lock")).unwrap());
    // Unless it is the worker that held the run before (a node lost
    // with the run, requeued on another).
    tidy(&root, "r", Some("77 other-host\n"));
    assert!(root.exists(&file("checkpoint.ckpt.lock")).unwrap());
    tidy(&root, "r", Some(&format!("{dead} elsewhere-host\n")));
    assert!(!root.exists(&file("checkpoint.ckpt.lock")).unwrap());
}
