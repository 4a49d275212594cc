//! The trial panel: the shown trial's hand-speed profile (drawn up to the
//! frame shown) and its six muscle tensions as bars.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Sparkline, Widget};

use super::numbers::{num, resample};
use super::panel::block;
use super::replay_state;
use crate::sim::MUSCLE_NAMES;
use crate::tui::app::App;
use crate::tui::theme::Theme;
use crate::tui::trainer::Replay;

/// The shown trial: speed profile and muscle forces.
pub(super) struct TrialPanel<'a>(pub(super) &'a App);

/// Force at the right end of the muscle bars, N (more when a trial needs it).
const FORCE_SCALE: f64 = 600.0;

impl Widget for TrialPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let shown = replay_state(app);
        let targets = app
            .snapshot
            .as_ref()
            .map_or(1, |s| s.run.scene.targets.len());
        let mut b = block(
            theme,
            title(shown.map(|(r, _, _)| r), targets, usize::from(area.width)),
        );
        // The target picked with `t`, for as long as the pick lasts.
        if let Some(k) = app.replay_target {
            b = b.title_bottom(Line::styled(
                format!(" replays: target {} only (t) ", k + 1),
                theme.dim(),
            ));
        }
        let inner = b.inner(area);
        b.render(area, buf);
        let Some((r, i, f)) = shown else {
            return;
        };
        // Six rows of muscles when there is room, else three rows of two.
        let bar_rows = if inner.height >= 8 { 6 } else { 3 };
        let [head, speed, bars] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Fill(1),
            Constraint::Length(bar_rows),
        ])
        .areas(inner);
        let speeds: Vec<f64> = r.frames.iter().map(|f| f.speed).collect();
        let peak = speeds.iter().copied().fold(0.0, f64::max);
        let scale = r
            .frames
            .iter()
            .flat_map(|f| f.tension)
            .fold(FORCE_SCALE, f64::max);
        Line::from(vec![
            Span::styled("speed ", theme.dim()),
            Span::styled(format!("{} cm/s", num(f.speed)), theme.value()),
            Span::styled(
                format!(" (peak {}), bars 0-{} N", num(peak), num(scale)),
                theme.dim(),
            ),
        ])
        .render(head, buf);
        render_profile(theme, &speeds, peak, i, speed, buf);
        Paragraph::new(muscle_lines(theme, &f.tension, scale, bar_rows, bars.width))
            .render(bars, buf);
    }
}

/// The panel's title: the trial's number, greedy or not, its field tag,
/// with several targets (`targets`) the one it reached for (`target 3/8`),
/// its reward and outcome; the reward gives way when the title does not
/// fit `width` with its frame. A plain title when no trial is shown.
fn title(shown: Option<&Replay>, targets: usize, width: usize) -> String {
    let Some(r) = shown else {
        return " Shown trial ".to_string();
    };
    let m = &r.metrics;
    // The field tag: a catch trial (field off, unannounced)
    // in the field phase, or the field on.
    let field = if m.catch_trial {
        " CATCH"
    } else if m.field_on {
        " [field]"
    } else {
        ""
    };
    let head = format!(
        " Trial {}{}{field}",
        r.trial + 1,
        if r.greedy { " (greedy)" } else { "" },
    );
    let outcome = if m.reached { "reached" } else { "missed" };
    let reward = num(m.cumulative_reward);
    if targets <= 1 {
        return format!("{head}: reward {reward}, {outcome} ");
    }
    let target = format!("target {}/{targets}", super::arm::shown_target(r) + 1);
    let long = format!("{head}, {target}: reward {reward}, {outcome} ");
    if long.chars().count() + 2 <= width {
        long
    } else {
        format!("{head}, {target}: {outcome} ")
    }
}

/// Draws the speed profile `speeds` (scaled to `peak`) into `area`: up to
/// frame `i` in the chart's style, the rest dimmed.
fn render_profile(
    theme: &Theme,
    speeds: &[f64],
    peak: f64,
    i: usize,
    area: Rect,
    buf: &mut Buffer,
) {
    let cols = usize::from(area.width);
    let profile = resample(speeds, cols);
    let upto = if speeds.is_empty() {
        0
    } else {
        ((i + 1) * profile.len()).div_ceil(speeds.len())
    };
    let peak = peak.max(1e-9);
    let bar = |v: &f64| 1 + (v / peak * 999.0).round() as u64;
    let done: Vec<u64> = profile[..upto].iter().map(bar).collect();
    let rest: Vec<u64> = profile[upto..].iter().map(bar).collect();
    let w = done.len() as u16;
    Sparkline::default()
        .data(done)
        .max(1000)
        .bar_set(theme.bars())
        .style(theme.chart())
        .render(
            Rect::new(area.x, area.y, w.min(area.width), area.height),
            buf,
        );
    if w < area.width {
        Sparkline::default()
            .data(rest)
            .max(1000)
            .bar_set(theme.bars())
            .style(theme.dim())
            .render(
                Rect::new(area.x + w, area.y, area.width - w, area.height),
                buf,
            );
    }
}

/// The six muscle tensions as bars from 0 to `scale` N: one a row with
/// full names when `bar_rows` is 6, else two a row with short names, to
/// fit `width` columns.
fn muscle_lines(
    theme: &Theme,
    tension: &[f64; 6],
    scale: f64,
    bar_rows: u16,
    width: u16,
) -> Vec<Line<'static>> {
    let (full, empty) = if theme.ascii {
        ("#", ".")
    } else {
        ("█", "░")
    };
    let bar = |name: &str, name_w: usize, bar_w: usize, t: f64| {
        let n = ((t / scale).clamp(0.0, 1.0) * bar_w as f64).round() as usize;
        vec![
            Span::styled(format!("{name:<name_w$}"), theme.dim()),
            Span::styled(full.repeat(n), theme.chart()),
            Span::styled(empty.repeat(bar_w - n), theme.border()),
            Span::styled(format!("{:>5} N", format!("{t:.0}")), theme.value()),
        ]
    };
    if bar_rows == 6 {
        let name_w = 21usize;
        let bar_w = usize::from(width).saturating_sub(name_w + 7).min(60);
        return MUSCLE_NAMES
            .iter()
            .zip(tension)
            .map(|(name, &t)| Line::from(bar(name, name_w, bar_w, t)))
            .collect();
    }
    // Two muscles a row (flexor, extensor), short names.
    let half = usize::from(width) / 2;
    let name_w = 8usize;
    let bar_w = half.saturating_sub(name_w + 7 + 1).min(30);
    (0..3)
        .map(|row| {
            let mut spans = bar(SHORT_NAMES[2 * row], name_w, bar_w, tension[2 * row]);
            spans.push(Span::raw(" "));
            spans.extend(bar(
                SHORT_NAMES[2 * row + 1],
                name_w,
                bar_w,
                tension[2 * row + 1],
            ));
            Line::from(spans)
        })
        .collect()
}

/// The muscles' short names, in the order of [`MUSCLE_NAMES`].
pub const SHORT_NAMES: [&str; 6] = [
    "sh flex", "sh ext", "el flex", "el ext", "bi flex", "bi ext",
];
