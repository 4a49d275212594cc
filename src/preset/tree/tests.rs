use super::*;
use crate::preset::{self, EMBEDDED};

/// Every field path of `node` (sections included), and which are left out.
fn paths(node: &Node, prefix: &str, out: &mut Vec<(String, bool)>) {
    if let Node::Section { fields, .. } = node {
        for (name, child) in fields {
            let path = if prefix.is_empty() {
                (*name).to_string()
            } else {
                format!("{prefix}.{name}")
            };
            out.push((path.clone(), child.is_none()));
            if let Some(child) = child {
                paths(child, &path, out);
            }
        }
    }
}

fn tree_of(name: &str) -> Node {
    Node::of(&PresetFile::from(&preset::load(name).unwrap()))
}

/// The tree's text parsed back.
fn reparsed(node: &Node) -> PresetFile {
    preset::read_file(&node.to_ron()).unwrap()
}

#[test]
fn the_tree_is_the_file_it_came_from() {
    for (name, _) in EMBEDDED {
        let file = PresetFile::from(&preset::load(name).unwrap());
        assert_eq!(reparsed(&Node::of(&file)), file, "{name}");
    }
}

#[test]
fn the_tree_knows_every_field_a_file_leaves_out() {
    // The default file leaves every `skip_serializing_if` field out; the
    // embedded presets write some of them. Every path any preset has
    // (outside a struct variant's fields), the default tree has.
    let default = preset::parse("(version: 1, name: \"d\")", "d").unwrap();
    let mut known = Vec::new();
    paths(&Node::of(&PresetFile::from(&default)), "", &mut known);
    let left_out: Vec<&str> = known
        .iter()
        .filter(|(_, out)| *out)
        .map(|(p, _)| p.as_str())
        .collect();
    assert!(left_out.contains(&"sensing.delay_change"), "{left_out:?}");
    assert!(left_out.contains(&"task.force_field"), "{left_out:?}");
    let default_text = preset::to_ron(&default);
    for path in &left_out {
        let name = path.rsplit('.').next().unwrap();
        assert!(!default_text.contains(&format!("{name}:")), "{path}");
    }
    for (name, _) in EMBEDDED {
        let mut theirs = Vec::new();
        paths(&tree_of(name), "", &mut theirs);
        for (path, _) in theirs {
            let in_variant =
                path.starts_with("sensing.delay_estimate.") || path.starts_with("task.targets.");
            assert!(
                in_variant || known.iter().any(|(p, _)| *p == path),
                "{name}: {path}"
            );
        }
    }
}

#[test]
fn each_field_left_out_can_be_set_to_what_a_preset_gives_it() {
    let default = preset::parse("(version: 1, name: \"d\")", "d").unwrap();
    let base = Node::of(&PresetFile::from(&default));
    let mut known = Vec::new();
    paths(&base, "", &mut known);
    let values = [
        ("task.force_field", "Curl(13.0)"),
        (
            "task.force_field_schedule",
            "Some((on: 1, off: 2, catch: 0.5))",
        ),
        ("sensing.delay_estimate", "Online(max: 0.3, prior: 0.1)"),
        ("sensing.delay_change", "Some((at: 5, delay: 0.2))"),
        (
            "task.targets",
            "Some(CentreOut(n: 4, distance: 0.1, radius: 0.02))",
        ),
        (
            "learner.receptive_fields.shoulder_to_target",
            "Some((count: 3, range: [0.0, 0.2], width: 1.0))",
        ),
        (
            "learner.receptive_fields.elbow_to_target",
            "Some((count: 3, range: [0.2, 0.4], width: 1.0))",
        ),
    ];
    for (path, left_out) in &known {
        if !left_out {
            continue;
        }
        let value = values
            .iter()
            .find(|(p, _)| p == path)
            .unwrap_or_else(|| panic!("no test value for the left-out field {path}"))
            .1;
        let mut tree = base.clone();
        tree.set(path, value).unwrap();
        let text = tree.to_ron();
        assert!(text.contains(value), "{path}: {text}");
        preset::read_file(&text).unwrap_or_else(|e| panic!("{path}: {e:?}"));
    }
}

#[test]
fn fields_are_set_at_any_depth() {
    let mut tree = tree_of("unknown-delay100");
    tree.set("sensing.delay", "0.2").unwrap();
    tree.set("motor_noise", " Constant(0.014) ").unwrap();
    tree.set("reward.criterion_weight.final", "10.0").unwrap();
    tree.set("sensing.delay_estimate.max", "0.4").unwrap();
    tree.set("name", "\"x, (y)\"").unwrap();
    let file = reparsed(&tree);
    assert_eq!(file.sensing.delay, 0.2);
    assert_eq!(
        file.motor_noise,
        crate::preset::file::MotorNoiseFile::Constant(0.014)
    );
    assert_eq!(file.reward.criterion_weight.final_, 10.0);
    assert!(matches!(
        file.sensing.delay_estimate,
        crate::preset::file::DelayEstimateFile::Online { max, .. } if max == 0.4
    ));
    assert_eq!(file.name, "x, (y)");
}

#[test]
fn unknown_paths_name_the_missing_part_and_the_fields() {
    let mut tree = tree_of("fig5-no-delay");
    let e = tree.set("sensing.dleay", "1").unwrap_err().to_string();
    assert_eq!(
        e,
        "`sensing.dleay`: `sensing` has no field `dleay` (its fields: delay, estimator, delay_estimate, delay_change)"
    );
    let e = tree.set("colour", "1").unwrap_err().to_string();
    assert!(
        e.starts_with("`colour`: the preset has no field `colour` (its fields: version, name,"),
        "{e}"
    );
    let e = tree.set("motor_noise.sd", "1").unwrap_err().to_string();
    assert_eq!(
        e,
        "`motor_noise.sd`: `motor_noise` is a value, not a section with fields"
    );
    let e = tree.set("sensing..delay", "1").unwrap_err().to_string();
    assert_eq!(e, "`sensing..delay` is not a field path (section.field)");
    assert_eq!(
        tree,
        tree_of("fig5-no-delay"),
        "a refused path changes nothing"
    );
}
