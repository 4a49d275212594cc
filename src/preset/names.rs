//! The preset's section names for the types a preset file is read into:
//! ron's messages name the type (`SensingFile`); the user wrote a section
//! (`sensing`).

/// Each preset type and the section of the file it reads.
const SECTIONS: [(&str, &str); 17] = [
    ("PresetFile", "the preset"),
    ("ArmFile", "arm"),
    ("LinkFile", "arm.upper_arm / arm.forearm"),
    ("MusclesFile", "muscles"),
    ("TaskFile", "task"),
    ("WorkingAreaFile", "task.working_area"),
    ("SensingFile", "sensing"),
    ("DelayEstimateFile", "sensing.delay_estimate"),
    ("DelayChangeFile", "sensing.delay_change"),
    ("MotorNoiseFile", "motor_noise"),
    ("RewardFile", "reward"),
    ("CriterionScheduleFile", "reward.criterion_weight"),
    ("LearnerFile", "learner"),
    ("ReceptiveFieldsFile", "learner.receptive_fields"),
    ("FieldRowFile", "a learner.receptive_fields row"),
    ("ExplorationFile", "learner.exploration"),
    ("ForwardModelFile", "forward_model"),
];

/// The section a type named `name` reads: from the table, else (a type
/// `SomethingFile` not in it) `something` in snake case; `None` for a
/// name that is not a file type.
fn section(name: &str) -> Option<String> {
    if let Some((_, s)) = SECTIONS.iter().find(|(t, _)| *t == name) {
        return Some((*s).to_string());
    }
    let stem = name.strip_suffix("File").filter(|s| !s.is_empty())?;
    if !stem.starts_with(|c: char| c.is_ascii_uppercase())
        || !stem.chars().all(|c| c.is_ascii_alphanumeric())
    {
        return None;
    }
    let mut out = String::new();
    for (i, c) in stem.chars().enumerate() {
        if c.is_ascii_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_lowercase());
    }
    Some(out)
}

/// `message` with every `` `TypeFile` `` named by its section instead.
pub(super) fn with_section_names(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut parts = message.split('`');
    if let Some(first) = parts.next() {
        out.push_str(first);
    }
    // Odd parts are inside backticks.
    for (i, part) in parts.enumerate() {
        out.push('`');
        match section(part).filter(|_| i % 2 == 0) {
            Some(s) => out.push_str(&s),
            None => out.push_str(part),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_names_become_section_names() {
        assert_eq!(
            with_section_names("Unexpected field named `dealy` in `SensingFile`, expected `delay`"),
            "Unexpected field named `dealy` in `sensing`, expected `delay`"
        );
        assert_eq!(
            with_section_names("missing field in `WorkingAreaFile` and `NewThingFile`"),
            "missing field in `task.working_area` and `new_thing`"
        );
        // Field names and other words stay.
        assert_eq!(
            with_section_names("`File` `x` `profile`"),
            "`File` `x` `profile`"
        );
    }
}
