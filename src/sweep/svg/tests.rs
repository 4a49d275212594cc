//! The charts' unit tests.
use super::*;

#[test]
fn ticks_are_round_and_cover_the_range() {
    assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    let t = ticks(-0.37, 1.21);
    assert!(t.len() >= 3 && t.len() <= 8, "{t:?}");
    assert!(t.iter().all(|v| (-0.37..=1.21).contains(v)));
    assert_eq!(ticks(1.0, 1.0), vec![1.0]);
    assert_eq!(tick_label(0.30000000000000004), "0.3");
    assert_eq!(tick_label(-0.0), "0");
}

#[test]
fn a_document_is_well_formed_and_skips_non_finite_points() {
    let chart = Chart {
        title: "a <b> & c".into(),
        x_label: "x (cm)".into(),
        y_label: "y (cm)".into(),
        series: vec![Series {
            label: "seed 1".into(),
            points: vec![(0.0, 0.0), (1.0, f64::NAN), (2.0, 1.0), (3.0, 2.0)],
            band: vec![(0.0, -1.0, 1.0), (2.0, 0.5, 1.5), (3.0, 1.0, 3.0)],
        }],
        circles: vec![Circle {
            centre: (2.0, 1.0),
            radius: 0.5,
            label: "goal".into(),
            tag: None,
        }],
        marks: vec![Mark {
            at: (0.0, 0.0),
            label: "start".into(),
        }],
        equal_aspect: true,
        y_from_zero: false,
    };
    let svg = document(&[chart.clone(), chart]);
    assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
    assert!(svg.contains("a &lt;b&gt; &amp; c"));
    assert!(!svg.contains("NaN"));
    assert_eq!(
        svg.matches("<path d=\"M").count(),
        6,
        "a band, a line and a mark, twice"
    );
    assert_eq!(svg.matches("<circle").count(), 2);
    assert_eq!(
        svg.matches("fill-opacity=\"0.18\"").count(),
        2,
        "a band, twice"
    );
}

#[test]
fn circles_of_one_label_share_a_legend_entry_and_show_their_tags() {
    let target = |k: usize| Circle {
        centre: (k as f64, 0.0),
        radius: 0.2,
        label: "targets".into(),
        tag: Some(format!("{k}")),
    };
    let chart = Chart {
        series: vec![Series {
            label: "seed 1".into(),
            points: vec![(0.0, 0.0), (1.0, 1.0)],
            ..Series::default()
        }],
        circles: (0..3).map(target).collect(),
        ..Chart::default()
    };
    let svg = document(&[chart]);
    assert_eq!(svg.matches(">targets</text>").count(), 1, "{svg}");
    assert_eq!(svg.matches("<circle ").count(), 3);
    for k in 0..3 {
        assert!(
            svg.contains(&format!("paint-order=\"stroke\">{k}</text>")),
            "{k}"
        );
    }
}
