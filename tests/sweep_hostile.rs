//! Sweep directories as a hostile user makes them, through the real
//! binary: paths that try to inject commands into the generated Slurm
//! scripts, the printed hint and REPORT.md (the scripts executed by a fake
//! `sbatch` on PATH), a plan that must never remove or overwrite a file it
//! did not write (a full disk, a `sweep.ron` already there), an interrupted
//! plan, and condition names and sizes every output can carry.

mod common;

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{musclelab, musclelab_path, read_text, refused};
use predicates::prelude::PredicateBooleanExt;

/// Two runs of 20 trials: fast enough to run many times.
const SWEEP: &str = r#"(base: "fig5-no-delay", trials: 20, seeds: [1, 2], autosave: 10)"#;

/// A fake `sbatch`: records its arguments (their count, then one a line)
/// in `$FAKE_SBATCH_LOG` and prints a job id; with `FAKE_SBATCH_RUN=1` it
/// runs every array task of the script in turn as Slurm would (bash, with
/// SLURM_ARRAY_TASK_ID set), its output where the script's
/// `#SBATCH --output="..."` line says (`%A`, `%a`, `%j`, `%%` expanded).
const FAKE_SBATCH: &str = r#"#!/bin/bash
set -eu
script="${@: -1}"
{ echo "$#"; printf '%s\n' "$@"; } >> "$FAKE_SBATCH_LOG"
id=$(grep -c '' "$FAKE_SBATCH_LOG")
echo "$id"
[ "${FAKE_SBATCH_RUN:-0}" = 1 ] || exit 0
last=$(sed -n 's/^#SBATCH --array=0-\([0-9]*\).*/\1/p' "$script")
out=$(sed -n 's/^#SBATCH --output="\(.*\)"$/\1/p' "$script")
for t in $(seq 0 "${last:-0}"); do
  f=${out//%%/$'\001'}; f=${f//%A/$id}; f=${f//%a/$t}; f=${f//%j/$id}; f=${f//$'\001'/%}
  SLURM_ARRAY_TASK_ID=$t SLURM_CPUS_PER_TASK=1 bash "$script" >> "$f" 2>&1
done
"#;

/// A directory with the fake `sbatch` in `bin/` and a `work/` directory
/// every command runs in (where an injected `touch PWNED` would land).
struct Lab {
    tmp: tempfile::TempDir,
}

impl Lab {
    fn new() -> Lab {
        let tmp = tempfile::tempdir().unwrap();
        let bin = tmp.path().join("bin");
        std::fs::create_dir(&bin).unwrap();
        std::fs::create_dir(tmp.path().join("work")).unwrap();
        let sbatch = bin.join("sbatch");
        std::fs::write(&sbatch, FAKE_SBATCH).unwrap();
        std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
        Lab { tmp }
    }
    fn work(&self) -> PathBuf {
        self.tmp.path().join("work")
    }
    fn log(&self) -> PathBuf {
        self.tmp.path().join("sbatch.log")
    }
    /// PATH with the fake `sbatch` first.
    fn path_var(&self) -> String {
        format!(
            "{}:{}",
            self.tmp.path().join("bin").display(),
            std::env::var("PATH").unwrap_or_default()
        )
    }
    /// `musclelab ARGS` in `work/`, the fake `sbatch` on PATH (`run`:
    /// whether it runs the scripts).
    fn musclelab(&self, args: &[&str], run: bool) -> assert_cmd::Command {
        let mut c = musclelab();
        c.current_dir(self.work())
            .env("PATH", self.path_var())
            .env("FAKE_SBATCH_LOG", self.log())
            .env("FAKE_SBATCH_RUN", if run { "1" } else { "0" })
            .args(args)
            .timeout(Duration::from_secs(120));
        c
    }
    /// Every file named PWNED anywhere under the lab, and in the crate's
    /// directory (where a test's commands would run by default).
    fn pwned(&self) -> Vec<PathBuf> {
        let mut found = Vec::new();
        find(self.tmp.path(), "PWNED", &mut found);
        if Path::new("PWNED").exists() {
            found.push("PWNED".into());
        }
        found
    }
    /// The argument lists `sbatch` was called with.
    fn sbatch_calls(&self) -> Vec<Vec<String>> {
        let text = std::fs::read_to_string(self.log()).unwrap_or_default();
        let mut lines = text.lines();
        let mut calls = Vec::new();
        while let Some(n) = lines.next() {
            let n: usize = n.parse().unwrap();
            calls.push((0..n).map(|_| lines.next().unwrap().to_string()).collect());
        }
        calls
    }
}

fn find(dir: &Path, name: &str, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if e.file_name() == name {
            out.push(p.clone());
        }
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            find(&p, name, out);
        }
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn plan_into(lab: &Lab, dir: &Path) {
    let file = lab.work().join("s.ron");
    std::fs::write(&file, SWEEP).unwrap();
    lab.musclelab(&["sweep", "plan", s(&file), "--out", s(dir)], false)
        .assert()
        .success();
}

fn done_runs(lab: &Lab, dir: &Path) -> u64 {
    let out = lab
        .musclelab(&["sweep", "status", "--json", s(dir)], false)
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["states"]["done"].as_u64().unwrap()
}

/// Names a shell, an `#SBATCH` line or Slurm's `%` patterns would take
/// apart if they were not quoted.
const HOSTILE: [&str; 10] = [
    "d$(touch PWNED)",
    "a b",
    "q'uote",
    "semi;touch PWNED",
    "back`touch PWNED`tick",
    "pct%j%A%%",
    "hash #x",
    "star*?[x]",
    "~tilde",
    "-dash & touch PWNED",
];

#[test]
fn hostile_directory_names_reach_scripts_hints_and_reports_as_one_word() {
    for name in HOSTILE {
        let lab = Lab::new();
        let dir = lab.work().join(name);
        plan_into(&lab, &dir);
        // The scripts, submitted and run as Slurm would run them.
        lab.musclelab(&["sweep", "slurm", "--submit", s(&dir)], true)
            .assert()
            .success();
        assert!(lab.pwned().is_empty(), "{name}: {:?}", lab.pwned());
        assert_eq!(done_runs(&lab, &dir), 2, "{name}");
        assert!(dir.join("REPORT.md").exists(), "{name}: the gather job ran");
        let outputs: Vec<String> = std::fs::read_dir(dir.join("slurm"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(outputs.len(), 3, "{name}: {outputs:?}");
        let calls = lab.sbatch_calls();
        assert_eq!(
            calls[0],
            [
                "--parsable".to_string(),
                s(&dir.join("sweep.sbatch")).into()
            ],
            "{name}"
        );
        assert_eq!(calls[1].last().unwrap(), s(&dir.join("gather.sbatch")));

        // The printed hint, pasted into a shell: one word per path.
        let out = lab
            .musclelab(&["sweep", "slurm", s(&dir)], false)
            .output()
            .unwrap();
        assert!(out.status.success());
        let stdout = String::from_utf8(out.stdout).unwrap();
        let hint = stdout
            .lines()
            .find_map(|l| l.strip_prefix("submit with: "))
            .unwrap_or_else(|| panic!("{name}: no hint in {stdout}"));
        let ok = Command::new("bash")
            .args(["-c", hint])
            .current_dir(lab.work())
            .env("PATH", lab.path_var())
            .env("FAKE_SBATCH_LOG", lab.log())
            .stdout(Stdio::null())
            .status()
            .unwrap();
        assert!(ok.success(), "{name}: {hint}");
        assert!(lab.pwned().is_empty(), "{name}: {hint}");
        let calls = lab.sbatch_calls();
        assert_eq!(
            calls[2].last().unwrap(),
            s(&dir.join("sweep.sbatch")),
            "{hint}"
        );
        assert_eq!(
            calls[3].last().unwrap(),
            s(&dir.join("gather.sbatch")),
            "{hint}"
        );

        // REPORT.md's "Produced with" line, pasted into a shell.
        let report = read_text(dir.join("REPORT.md"));
        let command = report
            .lines()
            .skip_while(|l| !l.starts_with("```sh"))
            .nth(1)
            .unwrap();
        let words = Command::new("bash")
            .args([
                "-c",
                &format!("musclelab() {{ printf '%s\\n' \"$@\"; }}; {command}"),
            ])
            .current_dir(lab.work())
            .output()
            .unwrap();
        assert_eq!(
            String::from_utf8(words.stdout).unwrap(),
            format!("sweep\ngather\n{}\n", dir.display()),
            "{name}: {command}"
        );
        assert!(lab.pwned().is_empty(), "{name}: {command}");
    }
}

#[test]
fn control_characters_and_unwritable_characters_are_refused_before_any_script() {
    let lab = Lab::new();
    let file = lab.work().join("s.ron");
    std::fs::write(&file, SWEEP).unwrap();
    for bad in ["x\ntouch PWNED #", "esc\u{1b}[2J", "tab\tx", "cr\rx"] {
        let dir = lab.work().join(bad);
        refused(
            lab.musclelab(&["sweep", "plan", s(&file), "--out", s(&dir)], false)
                .assert(),
            "control character",
        );
        assert!(!dir.exists(), "{bad:?}: nothing is made");
    }
    // A planned sweep moved to such a name: `sweep slurm` writes nothing.
    let good = lab.work().join("good");
    plan_into(&lab, &good);
    let moved = lab.work().join("moved\ntouch PWNED #");
    std::fs::rename(&good, &moved).unwrap();
    refused(
        lab.musclelab(&["sweep", "slurm", "--submit", s(&moved)], true)
            .assert(),
        "control character",
    );
    assert!(!moved.join("sweep.sbatch").exists());
    assert!(lab.sbatch_calls().is_empty());
    // `"` and `\` cannot be carried by a #SBATCH line: refused, named.
    for odd in ["dq\"x", "bs\\x"] {
        let dir = lab.work().join(odd);
        plan_into(&lab, &dir);
        refused(
            lab.musclelab(&["sweep", "slurm", s(&dir)], false).assert(),
            "#SBATCH line",
        );
        assert!(!dir.join("sweep.sbatch").exists());
    }
    // Options that go into #SBATCH lines: one plain word.
    let dir = lab.work().join("opts");
    plan_into(&lab, &dir);
    for (flag, v) in [
        ("--partition", "a b"),
        ("--partition", "a#b"),
        ("--partition", "a\ntouch PWNED"),
        ("--partition", "x\"y"),
        ("--time", "1:00 #"),
        ("--time", "1:00\nx"),
    ] {
        refused(
            lab.musclelab(&["sweep", "slurm", flag, v, s(&dir)], false)
                .assert(),
            flag,
        );
    }
    lab.musclelab(
        &[
            "sweep",
            "slurm",
            "--partition",
            "short,long",
            "--time",
            "2-00:00:00",
            s(&dir),
        ],
        false,
    )
    .assert()
    .success();
    let script = read_text(dir.join("sweep.sbatch"));
    assert!(
        script.contains("#SBATCH --partition=short,long\n"),
        "{script}"
    );
    assert!(script.contains("#SBATCH --time=2-00:00:00\n"), "{script}");
    assert!(lab.pwned().is_empty());
}

#[test]
fn reproduce_on_slurm_quotes_its_directory_too() {
    let lab = Lab::new();
    let dir = lab.work().join("r $(touch PWNED) 'x'");
    lab.musclelab(
        &[
            "reproduce",
            "--trials",
            "20",
            "--seeds",
            "1",
            "--only",
            "fig5-no-delay",
            "--slurm",
            "--out",
            s(&dir),
        ],
        true,
    )
    .assert()
    .success();
    assert!(lab.pwned().is_empty(), "{:?}", lab.pwned());
    assert!(dir.join("REPORT.md").exists());
    assert_eq!(done_runs(&lab, &dir), 1);
}

/// Fills the file system of `dir` (a file `dir/filler`, written until the
/// disk is full).
fn fill(dir: &Path) {
    use std::io::Write;
    let mut f = std::fs::File::create(dir.join("filler")).unwrap();
    let block = vec![7u8; 4096];
    while f.write_all(&block).is_ok() {}
    while f.write_all(&block[..1]).is_ok() {}
}

#[test]
fn a_failed_plan_removes_nothing_it_did_not_make_and_overwrites_nothing() {
    let lab = Lab::new();
    let file = lab.work().join("s.ron");
    std::fs::write(&file, SWEEP).unwrap();
    // A sweep.ron of the user's in the directory: another sweep's text is
    // refused, this sweep's own text is kept as it is.
    let dir = lab.work().join("d");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("sweep.ron"), "my notes\n").unwrap();
    refused(
        lab.musclelab(&["sweep", "plan", s(&file), "--out", s(&dir)], false)
            .assert(),
        "sweep.ron: exists and is not this sweep file",
    );
    assert_eq!(read_text(dir.join("sweep.ron")), "my notes\n");
    assert!(!dir.join("runs").exists() && !dir.join("manifest.json").exists());
    // Files a sweep writes later (gather's, slurm's) are refused up front.
    let other = lab.work().join("o");
    std::fs::create_dir(&other).unwrap();
    std::fs::write(other.join("REPORT.md"), "mine\n").unwrap();
    refused(
        lab.musclelab(&["sweep", "plan", s(&file), "--out", s(&other)], false)
            .assert(),
        "holds REPORT.md",
    );
    assert_eq!(read_text(other.join("REPORT.md")), "mine\n");
    // Planned into the sweep file's own directory: the file is the input.
    let here = lab.work().join("here");
    std::fs::create_dir(&here).unwrap();
    std::fs::write(here.join("sweep.ron"), SWEEP).unwrap();
    let mut c = musclelab();
    c.current_dir(&here)
        .args(["sweep", "plan", "sweep.ron", "--out", "."])
        .assert()
        .success();
    assert_eq!(read_text(here.join("sweep.ron")), SWEEP);
    assert!(here.join("manifest.json").exists());

    // On a full disk the plan fails and the user's sweep.ron stays.
    let mnt = lab.work().join("full");
    std::fs::create_dir(&mnt).unwrap();
    if !common::mount_tmpfs(&mnt, 64) {
        eprintln!("skipped the full-disk part: mount -t tmpfs is not possible here");
        return;
    }
    std::fs::write(mnt.join("sweep.ron"), SWEEP).unwrap();
    fill(&mnt);
    let out = musclelab()
        .current_dir(&mnt)
        .args(["sweep", "plan", "sweep.ron", "--out", "."])
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    let sweep_after = std::fs::read(mnt.join("sweep.ron"));
    let mut left: Vec<String> = std::fs::read_dir(&mnt)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    // Free the disk and plan again: it works, and nothing was lost.
    std::fs::remove_file(mnt.join("filler")).unwrap();
    let again = musclelab()
        .current_dir(&mnt)
        .args(["sweep", "plan", "sweep.ron", "--out", "."])
        .output()
        .unwrap();
    let umounted = Command::new("umount").arg(&mnt).status().unwrap().success();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        matches!(out.status.code(), Some(1 | 2)),
        "{:?}: {stderr}",
        out.status
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(
        sweep_after.unwrap(),
        SWEEP.as_bytes(),
        "the user's sweep.ron"
    );
    assert_eq!(left, ["filler", "sweep.ron"], "{stderr}");
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert!(umounted);
}

#[test]
fn an_interrupted_plan_is_cleaned_up_by_the_same_command() {
    let lab = Lab::new();
    let conditions: Vec<String> = (0..400)
        .map(|i| format!("(name: \"c{i}\", set: {{\"sensing.delay\": 0.05}})"))
        .collect();
    let text = format!(
        "(base: \"fig6-delay50-nomodel\", trials: 20, seeds: [1], conditions: [{}])",
        conditions.join(", ")
    );
    let file = lab.work().join("many.ron");
    std::fs::write(&file, &text).unwrap();
    let dir = lab.work().join("d");
    let mut child = Command::new(musclelab_path())
        .args(["sweep", "plan", s(&file), "--out", s(&dir)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Killed while it writes the runs' presets.
    let start = Instant::now();
    while std::fs::read_dir(dir.join("runs")).map_or(0, |d| d.count()) < 5 {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the plan did not start"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    if dir.join("manifest.json").exists() {
        eprintln!("the plan finished before it was killed; nothing to check");
        return;
    }
    assert!(dir.join(".musclelab-planning").exists());
    // `sweep run` and `status` refuse the half-made plan, saying what it is.
    for cmd in ["status", "run"] {
        refused(
            musclelab().args(["sweep", cmd]).arg(&dir).assert(),
            "a plan that was interrupted before it wrote manifest.json: run the same",
        );
    }
    // The same plan again: it cleans up what the killed one made, plans.
    let out = musclelab()
        .args(["sweep", "plan", s(&file), "--out", s(&dir)])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted plan was cleaned up"));
    assert!(!dir.join(".musclelab-planning").exists());
    // Byte for byte what an uninterrupted plan writes.
    let fresh = lab.work().join("fresh");
    musclelab()
        .args(["sweep", "plan", s(&file), "--out", s(&fresh)])
        .assert()
        .success();
    common::assert_same_tree(
        &common::tree(&fresh, &[]),
        &common::tree(&dir, &[]),
        "a plan after an interrupted one and a fresh plan",
    );
    // A marker of a live planner is not touched.
    let busy = lab.work().join("busy");
    std::fs::create_dir(&busy).unwrap();
    let host = read_text("/proc/sys/kernel/hostname");
    std::fs::write(
        busy.join(".musclelab-planning"),
        format!("{} {}\nruns\n", std::process::id(), host.trim()),
    )
    .unwrap();
    std::fs::create_dir(busy.join("runs")).unwrap();
    std::fs::write(busy.join("runs/keep"), "x").unwrap();
    refused(
        musclelab()
            .args(["sweep", "plan", s(&file), "--out", s(&busy)])
            .assert(),
        "being planned by another musclelab",
    );
    assert!(busy.join("runs/keep").exists());
}

#[test]
fn condition_names_are_what_every_output_can_carry() {
    let lab = Lab::new();
    let named = |name: &str| {
        format!(
            "(base: \"fig5-no-delay\", trials: 20, seeds: [1], conditions: [(name: {name}), (name: \"plain\")])"
        )
    };
    for (ron_name, why) in [
        (r#""a\nb""#, "printable ASCII"),
        (r#""nul\u{0}""#, "printable ASCII"),
        (r#""esc\u{1b}[31m""#, "printable ASCII"),
        (r#""""#, "cannot be empty"),
        (r#"" lead""#, "start or end with a space"),
        (r#""bidi\u{202e}x""#, "printable ASCII"),
    ] {
        let file = lab.work().join("n.ron");
        std::fs::write(&file, named(ron_name)).unwrap();
        let dir = lab.work().join("n");
        refused(
            musclelab()
                .args(["sweep", "plan", s(&file), "--out", s(&dir)])
                .assert(),
            why,
        )
        .stderr(predicates::str::contains("\u{1b}").not());
        assert!(!dir.exists(), "{ron_name}");
    }
    // A forged manifest's name is refused the same way, never printed raw.
    let forged = common::sweep::plan(&lab.work(), "forged", &named("\"x\""));
    let manifest = read_text(forged.join("manifest.json"))
        .replace("\"name\": \"x\"", "\"name\": \"x\\u001b[2J\"");
    std::fs::write(forged.join("manifest.json"), manifest).unwrap();
    for cmd in ["status", "run", "gather"] {
        refused(
            musclelab().args(["sweep", cmd]).arg(&forged).assert(),
            "manifest.json: condition 0: \"x\\u{1b}[2J\": a condition's name may hold only printable ASCII",
        )
        .stderr(predicates::str::contains("\u{1b}").not());
    }
    // Commas, quotes, pipes and markup are carried through every output.
    let text = r#"(base: "fig5-no-delay", trials: 20, seeds: [1, 2], control: "c0", conditions: [
        (name: "c0"), (name: "a,b \"q\" |p| <x>&y"), (name: "delay=0.1,motor_noise=Constant(0.014)")])"#;
    let dir = common::sweep::plan(&lab.work(), "ok", text);
    common::sweep::run_and_gather(&dir, &["--jobs", "2"]);
    let runs = read_text(dir.join("runs.csv"));
    assert_eq!(runs.lines().count(), 7, "{runs}");
    assert!(runs.contains(r#","a,b ""q"" |p| <x>&y","#), "{runs}");
    let conditions = read_text(dir.join("conditions.csv"));
    assert!(
        conditions.contains(r#""a,b ""q"" |p| <x>&y""#),
        "{conditions}"
    );
    for svg in std::fs::read_dir(dir.join("figures")).unwrap() {
        let text = read_text(svg.unwrap().path());
        assert!(!text.contains("<x>&y"), "unescaped markup in an SVG");
    }
    let report = read_text(dir.join("REPORT.md"));
    assert!(report.contains(r"\|p\|"), "{report}");
}

#[test]
fn sizes_are_counted_before_values_are_checked() {
    let lab = Lab::new();
    // The last value is bad: checking values before counting would say so.
    let mut values = vec!["0.1"; 200_000];
    values[199_999] = "-1.0";
    let values = values.join(",");
    let text = format!(
        "(base: \"fig6-delay50-nomodel\", trials: 20, seeds: [1, 2], axes: {{\"sensing.delay\": [{values}]}})"
    );
    let file = lab.work().join("big.ron");
    std::fs::write(&file, text).unwrap();
    refused(
        musclelab()
            .args(["sweep", "plan", s(&file), "--out", s(&lab.work().join("b"))])
            .timeout(Duration::from_secs(60))
            .assert(),
        "400000 runs (200000 conditions x 2 seeds), more than the 100000",
    );
    assert!(!lab.work().join("b").exists());
}

#[test]
fn text_read_from_a_sweep_directory_never_reaches_the_terminal_raw() {
    let lab = Lab::new();
    let dir = lab.work().join("d");
    plan_into(&lab, &dir);
    // A forged failure message and lock holder: shown escaped.
    let run = dir.join("runs/fig5-no-delay-seed1");
    std::fs::write(run.join("failed"), "boom \u{1b}]0;owned\u{7} \u{1b}[2J\n").unwrap();
    let out = musclelab()
        .args(["sweep", "status"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        !stdout.contains('\u{1b}') && !stdout.contains('\u{7}'),
        "{stdout:?}"
    );
    assert!(stdout.contains(r"boom \u{1b}]0;owned\u{7}"), "{stdout}");
    // A manifest whose other texts carry escape sequences is refused.
    let manifest = read_text(dir.join("manifest.json"));
    let forged = manifest.replacen("\"planned_by\": \"", "\"planned_by\": \"\\u001b[2J", 1);
    assert_ne!(forged, manifest);
    std::fs::write(dir.join("manifest.json"), forged).unwrap();
    refused(
        musclelab().args(["sweep", "run"]).arg(&dir).assert(),
        "`planned_by` \"\\u{1b}[2J",
    )
    .stderr(predicates::str::contains("\u{1b}").not());
}
