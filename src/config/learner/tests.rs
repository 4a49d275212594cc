use super::*;

/// The paper's learner with `rates` once the criterion is on.
fn parts(rates: Option<(f64, f64)>) -> LearnerParts {
    let row = |count, lo, hi| FieldRow {
        count,
        lo,
        hi,
        width: 1.0,
    };
    LearnerParts {
        params: LearnerParams {
            discount: 0.99,
            trace_decay: 0.7,
            actor_rate: 0.15,
            critic_rate: 0.1,
        },
        actor_hidden: 18,
        critic_hidden: 12,
        init_weight: 0.1,
        actor_output_bias: 1.0,
        critic_output_bias: 0.0,
        rows: [
            row(15, -0.8, 1.2),
            row(15, 1.2, 2.8),
            row(10, -6.0, 6.0),
            row(6, 0.0, 1.0),
        ],
        cue_rows: None,
        exploration: ExplorationParts {
            initial_sd: 0.2,
            final_sd: 0.01,
            full_value: 1.0,
            time_constant: 0.1,
            with_criterion: None,
        },
        rates_with_criterion: rates,
    }
}

/// The rates once the criterion is on replace the learner's only while
/// the criterion weight is above 0, and are checked like its rates.
#[test]
fn the_rates_with_the_criterion_replace_the_rates_once_it_is_on() {
    let dt = 0.01;
    let l = Learner::new(parts(Some((0.05, 0.02))), dt).unwrap();
    let p = l.params();
    assert_eq!(l.params_under(0.0), p);
    let on = l.params_under(0.5);
    assert_eq!((on.actor_rate, on.critic_rate), (0.05, 0.02));
    assert_eq!((on.discount, on.trace_decay), (p.discount, p.trace_decay));
    let plain = Learner::new(parts(None), dt).unwrap();
    assert_eq!(plain.params_under(5.0), plain.params());
    for (rates, what) in [((11.0, 0.1), "actor"), ((0.1, f64::NAN), "critic")] {
        let e = Learner::new(parts(Some(rates)), dt).unwrap_err();
        let want = format!("`learner.rates_with_criterion` {what} rate must be in [0, 10]");
        assert!(e.starts_with(&want), "{e}");
    }
}
