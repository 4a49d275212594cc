//! The delay the learner does not know (docs/MODEL.md section 7,
//! docs/UNKNOWN-DELAY.md): the presets, the estimate on the Run and in the
//! metrics, exact resumption with the estimator's state, and bad values.

mod common;

use common::{musclelab, read_bytes, read_text, refused};
use musclelab::experiment::Run;
use musclelab::preset;

/// The `estimated_delay_ms` cells of a metrics CSV.
fn estimates(csv: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = header
        .iter()
        .position(|h| *h == "estimated_delay_ms")
        .unwrap();
    lines
        .map(|l| l.split(',').nth(at).unwrap().to_string())
        .collect()
}

#[test]
fn train_metrics_have_the_estimate_column_empty_when_the_delay_is_known() {
    let dir = tempfile::tempdir().unwrap();
    for (preset, trials) in [("unknown-delay200", "20"), ("fig7-delay200-model", "3")] {
        let csv = dir.path().join(format!("{preset}.csv"));
        musclelab()
            .args(["train", "--preset", preset, "--trials", trials, "--metrics"])
            .arg(&csv)
            .assert()
            .success();
        let cells = estimates(&read_text(&csv));
        assert_eq!(cells.len(), trials.parse::<usize>().unwrap());
        if preset == "fig7-delay200-model" {
            assert!(cells.iter().all(|c| c.is_empty()), "{cells:?}");
        } else {
            // The prior (50 ms) until enough data, then a lag of the range.
            assert_eq!(cells[0], "50");
            assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{cells:?}");
        }
    }
}

#[test]
fn the_run_exposes_the_estimate_and_it_leaves_a_wrong_prior() {
    let mut run = Run::new(preset::load("unknown-delay100").unwrap());
    assert_eq!(run.estimated_delay(), Some(0.3));
    for _ in 0..200 {
        run.train_trial();
    }
    let estimate = run.estimated_delay().unwrap();
    assert!((estimate - 0.1).abs() < 0.015, "estimate {estimate} s");
    assert_eq!(
        run.history.last().unwrap().estimated_delay_ms,
        Some((estimate * 100.0).round() * 10.0)
    );
    let known = Run::new(preset::load("fig7-delay200-model").unwrap());
    assert_eq!(known.estimated_delay(), None);
}

#[test]
fn a_reconfigured_run_keeps_its_estimate_and_the_learner_is_not_told() {
    let mut run = Run::new(preset::load("unknown-delay100").unwrap());
    for _ in 0..30 {
        run.train_trial();
    }
    let before = run.delay_estimator().cloned().unwrap();
    let mut config = run.config.clone();
    config.sensing = musclelab::config::Sensing::new(0.2, config.sensing.estimator(), 0.01)
        .unwrap()
        .with_delay_estimate(config.sensing.delay_estimate(), 0.01)
        .unwrap();
    run.reconfigure(config).unwrap();
    assert_eq!(run.delay_estimator(), Some(&before));
}

#[test]
fn train_then_resume_equals_one_longer_run_with_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let train = |args: &[&str]| {
        musclelab().args(args).assert().success();
    };
    train(&["train", "--preset", "unknown-delay100", "--trials", "40"]);
    train(&[
        "train",
        "--preset",
        "unknown-delay100",
        "--trials",
        "40",
        "--save",
        &p("a.ckpt"),
        "--metrics",
        &p("a.csv"),
    ]);
    train(&[
        "train",
        "--preset",
        "unknown-delay100",
        "--trials",
        "15",
        "--save",
        &p("b.ckpt"),
        "--metrics",
        &p("b.csv"),
    ]);
    let mid = read_text(p("b.ckpt"));
    assert!(
        mid.contains("delay_estimator"),
        "the estimator's state is saved"
    );
    train(&[
        "train",
        "--resume",
        &p("b.ckpt"),
        "--trials",
        "25",
        "--save",
        &p("b.ckpt"),
        "--metrics",
        &p("b.csv"),
    ]);
    for f in ["ckpt", "ckpt.history", "csv"] {
        assert_eq!(
            read_bytes(p(&format!("a.{f}"))),
            read_bytes(p(&format!("b.{f}"))),
            "{f}"
        );
    }
    // The estimate moved off its 300 ms prior within the 40 trials, so the
    // resume carried a state that matters.
    let cells = estimates(&read_text(p("a.csv")));
    assert_eq!(cells[0], "300");
    assert_ne!(cells.last().unwrap(), "300");
    // `eval --json` reports it.
    let out = musclelab()
        .args([
            "eval",
            "--checkpoint",
            &p("a.ckpt"),
            "--trials",
            "1",
            "--json",
        ])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        json["estimated_delay_ms"].as_f64().map(|v| v.to_string()),
        Some(cells.last().unwrap().clone())
    );
}

/// Writes `text` as a preset file and trains one trial on it.
fn train_with(text: &str) -> (assert_cmd::assert::Assert, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ron");
    std::fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap().to_string();
    let assert = musclelab()
        .args(["train", "--trials", "1", "--preset", &path])
        .assert();
    (assert, path)
}

#[test]
fn bad_delay_estimates_are_refused_with_the_field_named() {
    let base = preset::embedded("unknown-delay100").unwrap();
    let with = |estimate: &str| base.replace("Online(max: 0.5, prior: 0.3)", estimate);
    for (text, message) in [
        (
            with("Online(max: 0.5, prior: 0.6)"),
            "`sensing.delay_estimate.prior` must be in [0, max]",
        ),
        (
            with("Online(max: 0.5, prior: -0.1)"),
            "`sensing.delay_estimate.prior` must be in [0, max]",
        ),
        (
            with("Online(max: 0.5, prior: 0.015)"),
            "`sensing.delay_estimate.prior` must be a multiple",
        ),
        (
            with("Online(max: 0.505, prior: 0.1)"),
            "`sensing.delay_estimate.max` must be a multiple",
        ),
        (
            with("Online(max: 0.0, prior: 0.0)"),
            "`sensing.delay_estimate.max` must be in (0, 2]",
        ),
        (
            with("Online(max: 6.0, prior: 0.1)"),
            "`sensing.delay_estimate.max` must be in (0, 2]",
        ),
        (
            base.replace("ForwardModel(OpenLoop)", "Delayed"),
            "`sensing.delay_estimate` `Online(..)` estimates the delay with the forward model",
        ),
    ] {
        let (assert, path) = train_with(&text);
        refused(assert, message).stderr(predicates::str::contains(path));
    }
    // A RON error in the field names file, line and column.
    let text = with("Online(max: 0.5, priro: 0.1)");
    let line = text.lines().position(|l| l.contains("priro")).unwrap() + 1;
    let (assert, path) = train_with(&text);
    refused(assert, &format!("{path}:{line}:"));
    let (assert, path) = train_with(&with("Guess"));
    refused(assert, &format!("{path}:{line}:"));
}

/// The measurement of docs/UNKNOWN-DELAY.md "When the delay changes" (not
/// a check; a few minutes in release): `cargo test --release --test
/// unknown_delay -- --ignored --nocapture`.
#[test]
#[ignore]
fn measure_following_a_changed_delay() {
    for seed in [1] {
        let mut config = preset::load("unknown-delay100").unwrap();
        config.seed = seed;
        let mut run = Run::new(config);
        let mut log = Vec::new();
        for (at, delay) in [(0, 0.1), (12_000, 0.2), (14_000, 0.05)] {
            if at > 0 {
                let mut config = run.config.clone();
                config.sensing =
                    musclelab::config::Sensing::new(delay, config.sensing.estimator(), 0.01)
                        .unwrap()
                        .with_delay_estimate(config.sensing.delay_estimate(), 0.01)
                        .unwrap();
                run.reconfigure(config).unwrap();
            }
            let mut followed = None;
            for k in 0..2_000 {
                run.train_trial();
                let e = run.estimated_delay().unwrap();
                if (e - delay).abs() > 0.0105 {
                    followed = None;
                } else if followed.is_none() {
                    followed = Some(k + 1);
                }
            }
            if at == 0 {
                while run.trials_done < 12_000 {
                    run.train_trial();
                }
            }
            let success = run
                .history
                .last_window()
                .iter()
                .filter(|m| m.reached)
                .count();
            log.push(format!(
                "seed {seed}: delay {} ms from trial {at}: within 10 ms for good after {followed:?} trials; success over the last 1000: {success}",
                delay * 1000.0
            ));
        }
        for l in log {
            println!("{l}");
        }
    }
}

/// `unknown-delay-change` with its change moved to trial `at`.
fn delay_change_at(at: u64) -> String {
    preset::embedded("unknown-delay-change")
        .unwrap()
        .replace("at: 15000", &format!("at: {at}"))
}

#[test]
fn a_scheduled_delay_change_is_followed_and_resumes_exactly_across_it() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    std::fs::write(p("change.ron"), delay_change_at(40)).unwrap();
    let train = |args: &[&str]| {
        musclelab().args(args).assert().success();
    };
    let preset = p("change.ron");
    train(&[
        "train",
        "--preset",
        &preset,
        "--trials",
        "100",
        "--save",
        &p("a.ckpt"),
        "--metrics",
        &p("a.csv"),
    ]);
    // Saved before the change, at it, and after it: each resumes exactly.
    for cut in ["30", "40", "55"] {
        let b = p(&format!("b{cut}.ckpt"));
        let csv = p(&format!("b{cut}.csv"));
        train(&["train", "--preset", &preset, "--trials", cut, "--save", &b]);
        let rest = (100 - cut.parse::<u32>().unwrap()).to_string();
        train(&[
            "train",
            "--resume",
            &b,
            "--trials",
            &rest,
            "--save",
            &b,
            "--metrics",
            &csv,
        ]);
        assert_eq!(read_bytes(p("a.csv")), read_bytes(&csv), "cut at {cut}");
        assert_eq!(read_bytes(p("a.ckpt")), read_bytes(&b), "cut at {cut}");
    }
    // The estimate found 100 ms before the change and 200 ms after it (the
    // learner was told neither); the checkpoint holds the new delay.
    let cells = estimates(&read_text(p("a.csv")));
    assert_eq!(cells[39], "100", "{cells:?}");
    assert_eq!(cells[99], "200", "{cells:?}");
    assert!(read_text(p("a.ckpt")).contains("delay: 0.2"));
}

#[test]
fn bad_delay_changes_are_refused_with_the_field_named() {
    let base = delay_change_at(15000);
    let with = |change: &str| base.replace("Some((at: 15000, delay: 0.2))", change);
    for (text, message) in [
        (
            with("Some((at: 0, delay: 0.2))"),
            "`sensing.delay_change.at` must be at least 1",
        ),
        (
            with("Some((at: 10, delay: 0.015))"),
            "`sensing.delay_change.delay` must be a multiple of the control step",
        ),
        (
            with("Some((at: 10, delay: -1.0))"),
            "`sensing.delay_change.delay` must be in [0, 2] s",
        ),
        (
            with("Some((at: 10, delay: 0.2))")
                .replace("estimator: ForwardModel(OpenLoop)", "estimator: None")
                .replace("delay: 0.1,", "delay: 0.0,")
                .replace("delay_estimate: Online(max: 0.5, prior: 0.3),", ""),
            "`sensing.delay_change.delay` needs an estimator",
        ),
    ] {
        let (assert, path) = train_with(&text);
        refused(assert, message).stderr(predicates::str::contains(path));
    }
    let text = with("Some((at: 10, dely: 0.2))");
    let line = text.lines().position(|l| l.contains("dely")).unwrap() + 1;
    let (assert, path) = train_with(&text);
    refused(assert, &format!("{path}:{line}:"));
}
