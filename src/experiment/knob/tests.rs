use super::*;

/// Every value the lab can set from the knobs' levels (and a few it
/// cannot), as [`KnobValue`]s.
fn values() -> Vec<KnobValue> {
    let mut out = Vec::new();
    for ms in KnobId::Delay.levels() {
        out.push(KnobValue::Delay(*ms as u32));
    }
    out.extend(ESTIMATORS.map(KnobValue::Estimator));
    out.push(KnobValue::MotorNoise(MotorNoise::Off));
    for l in KnobId::MotorNoise.levels() {
        out.push(KnobValue::MotorNoise(MotorNoise::SignalDependent(*l)));
        out.push(KnobValue::MotorNoise(MotorNoise::Constant(*l)));
    }
    out.extend(
        KnobId::Criterion
            .levels()
            .iter()
            .map(|c| KnobValue::Criterion(*c)),
    );
    out.extend(
        KnobId::Exploration
            .levels()
            .iter()
            .map(|s| KnobValue::Exploration(*s)),
    );
    out.extend(KnobId::Field.levels().iter().map(|b| {
        KnobValue::Field(if *b == 0.0 {
            ForceField::Off
        } else {
            ForceField::Curl(*b)
        })
    }));
    out.push(KnobValue::Field(ForceField::Viscous([
        [-10.1, -11.2],
        [-11.2, 11.1],
    ])));
    out
}

#[test]
fn every_knob_is_found_by_its_recorded_name() {
    for k in KNOBS {
        assert_eq!(KnobId::named(k.name()), Ok(k));
    }
}

#[test]
fn an_unknown_name_is_refused_with_every_knob_listed() {
    assert_eq!(
        KnobId::named("volume").unwrap_err(),
        "unknown knob \"volume\" (knobs: delay_ms, estimator, motor_noise, \
         criterion_weight, exploration_sd, force_field)"
    );
}

#[test]
fn every_value_the_lab_writes_reads_back_as_itself() {
    let values = values();
    for k in KNOBS {
        assert!(values.iter().any(|v| v.knob() == k), "{k:?} untested");
    }
    for v in values {
        assert!(KNOBS.contains(&v.knob()), "{v:?}: its knob is not in KNOBS");
        let text = v.to_text();
        assert_eq!(v.knob().parse(&text, 0.01), Ok(v), "{text}");
    }
}

#[test]
fn every_level_is_ascending_and_steps_to_its_neighbours() {
    for k in KNOBS {
        let levels = k.levels();
        assert!(levels.windows(2).all(|w| w[0] < w[1]), "{k:?}");
        for (i, l) in levels.iter().enumerate() {
            assert_eq!(k.step(*l, 1), levels.get(i + 1).copied());
            assert_eq!(k.step(*l, -1), i.checked_sub(1).map(|j| levels[j]));
        }
    }
}

#[test]
fn a_value_is_checked_by_the_constructor_of_its_knob() {
    let e = KnobId::Delay.parse("15", 0.01).unwrap_err();
    assert!(e.starts_with("`sensing.delay` must be a multiple"), "{e}");
    let e = KnobId::Field.parse("Curl(1e9)", 0.01).unwrap_err();
    assert!(
        e.starts_with("knob `force_field` wants coefficients of at most"),
        "{e}"
    );
    assert!(e.ends_with("got \"Curl(1e9)\""), "{e}");
}

#[test]
fn applying_sets_each_value_on_the_config() {
    let config = crate::preset::load("fig9-mme-delay100").unwrap();
    let set = [
        KnobValue::Delay(50),
        KnobValue::Criterion(0.5),
        KnobValue::Field(ForceField::Curl(13.0)),
    ];
    let c = apply(&config, &set).unwrap();
    assert_eq!(c.sensing.delay(), 0.05);
    assert_eq!(
        c.reward.criterion_weight(),
        CriterionSchedule::constant(0.5).unwrap()
    );
    assert_eq!(c.task.force_field(), ForceField::Curl(13.0));
    assert!(c.task.force_field_schedule().is_none());
    assert_eq!(c.motor_noise, config.motor_noise);
}
