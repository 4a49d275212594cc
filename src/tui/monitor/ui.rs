//! Drawing the monitor: `impl Widget for &Monitor`. The table of runs (a
//! summary line, the headings, one line per run shown), the message line,
//! the footer from the key table, the help over them; an opened run drawn
//! by the lab's own panels with the monitor's footer; below 80x24 a
//! notice. Nothing here changes state.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

use super::app::{Monitor, Screen};
use super::keys::KEYS;
use super::table::{table_rows, Column};
use super::watch::RunRow;
use crate::sweep::status::State;
use crate::tui::theme::Theme;
use crate::tui::trainer::Level;
use crate::tui::ui::footer::Footer;
use crate::tui::ui::help::HelpView;
use crate::tui::ui::layout::centered;
use crate::tui::ui::panel::block;
use crate::tui::ui::{too_small, MIN_HEIGHT, MIN_WIDTH};

/// `text` cut to `width` characters, the cut marked.
fn fit(text: &str, width: usize, ascii: bool) -> String {
    if text.chars().count() <= width {
        return format!("{text:<width$}");
    }
    let cut: String = text.chars().take(width.saturating_sub(1)).collect();
    format!("{cut}{}", if ascii { "~" } else { "…" })
}

fn state_style(theme: &Theme, s: State) -> Style {
    match s {
        State::Done => theme.info(),
        State::Running => theme.value(),
        State::Failed => theme.error(),
        State::Interrupted => theme.warn(),
        State::NotStarted => theme.dim(),
    }
}

fn number(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(|| "-".to_string(), f)
}

/// The widths of the columns on a table `width` cells wide: condition,
/// seed, status, trials, success, reward, force, and the note (0: none).
fn widths(width: usize, rows: &[RunRow]) -> [usize; 8] {
    let trials = rows
        .iter()
        .map(|r| format!("{}/{}", r.trials, r.trials).len())
        .max()
        .unwrap_or(6)
        .max(6);
    let fixed = 2 + 6 + 11 + trials + 7 + 9 + 8 + 7;
    let rest = width.saturating_sub(fixed).max(9);
    let (condition, note) = if rest >= 45 {
        (rest * 3 / 5, rest - rest * 3 / 5 - 1)
    } else {
        (rest, 0)
    };
    [condition, 6, 11, trials, 7, 9, 8, note]
}

fn heading(m: &Monitor, w: &[usize; 8]) -> Line<'static> {
    let theme = &m.theme;
    let arrow = match (m.table.descending, theme.ascii) {
        (false, false) => "▲",
        (true, false) => "▼",
        (false, true) => "^",
        (true, true) => "v",
    };
    let mut spans = vec![Span::raw("  ")];
    for (i, c) in Column::ALL.iter().enumerate() {
        let name = if *c == m.table.column {
            format!("{}{arrow}", c.name())
        } else {
            c.name().to_string()
        };
        let cell = if i == 0 || i == 2 {
            fit(&name, w[i], theme.ascii)
        } else {
            format!("{name:>width$}", width = w[i])
        };
        let style = if *c == m.table.column {
            theme.title()
        } else {
            theme.dim()
        };
        spans.push(Span::styled(cell, style));
        spans.push(Span::raw(" "));
    }
    if w[7] > 0 {
        spans.push(Span::styled(fit("note", w[7], theme.ascii), theme.dim()));
    }
    Line::from(spans)
}

fn run_line(theme: &Theme, r: &RunRow, w: &[usize; 8], selected: bool) -> Line<'static> {
    let l = &r.latest;
    let cells = [
        fit(&r.condition, w[0], theme.ascii),
        format!("{:>width$}", r.seed, width = w[1]),
        fit(r.state.name(), w[2], theme.ascii),
        format!(
            "{:>width$}",
            if r.trials_unknown {
                format!("?/{}", r.trials)
            } else {
                format!("{}/{}", r.trials_done, r.trials)
            },
            width = w[3]
        ),
        format!(
            "{:>width$}",
            number(l.success, |v| format!("{:.0}%", 100.0 * v)),
            width = w[4]
        ),
        format!(
            "{:>width$}",
            number(l.reward, |v| format!("{v:.1}")),
            width = w[5]
        ),
        format!(
            "{:>width$}",
            number(l.force, |v| format!("{v:.0}")),
            width = w[6]
        ),
    ];
    let mut spans = vec![Span::raw(if selected { "> " } else { "  " })];
    for (i, c) in cells.into_iter().enumerate() {
        let style = if i == 2 {
            state_style(theme, r.state)
        } else {
            Style::new()
        };
        spans.push(Span::styled(c, style));
        spans.push(Span::raw(" "));
    }
    if w[7] > 0 {
        let note = r.note.as_deref().unwrap_or("");
        spans.push(Span::styled(fit(note, w[7], theme.ascii), theme.dim()));
    }
    let line = Line::from(spans);
    if selected {
        line.style(theme.selected())
    } else {
        line
    }
}

fn summary(m: &Monitor) -> Line<'static> {
    let theme = &m.theme;
    if !m.read {
        return Line::styled(
            format!(" reading {} runs...", m.table.rows.len()),
            theme.dim(),
        );
    }
    let mut counts = [0usize; 5];
    for r in &m.table.rows {
        if let Some(i) = State::ALL.iter().position(|s| *s == r.state) {
            counts[i] += 1;
        }
    }
    let mut spans = vec![Span::styled(
        format!(" {} runs:", m.table.rows.len()),
        theme.value(),
    )];
    for (i, (s, n)) in State::ALL.iter().zip(counts).enumerate() {
        let sep = if i == 0 { " " } else { ", " };
        spans.push(Span::raw(sep));
        spans.push(Span::styled(
            format!("{n} {}", s.name()),
            state_style(theme, *s),
        ));
    }
    Line::from(spans)
}

fn table(m: &Monitor, area: Rect, buf: &mut Buffer) {
    let theme = &m.theme;
    let t = &m.table;
    let height = usize::from(table_rows(area.height + 2));
    let first = t.offset.min(t.len());
    let last = (first + height).min(t.len());
    let position = if t.is_empty() {
        "no runs shown".to_string()
    } else {
        format!("runs {}-{} of {}", first + 1, last, t.len())
    };
    let title = format!(" Sweep {} ", m.dir);
    let width = usize::from(area.width).saturating_sub(4);
    let title = fit(&title, width, theme.ascii).trim_end().to_string() + " ";
    let (done, total) = t
        .rows
        .iter()
        .fold((0u64, 0u64), |(d, n), r| (d + r.trials_done, n + r.trials));
    let b = block(theme, title)
        .title_bottom(Line::styled(
            format!(" trials {done}/{total} "),
            theme.dim(),
        ))
        .title_bottom(Line::styled(format!(" {position} "), theme.dim()).right_aligned());
    let inner = b.inner(area);
    b.render(area, buf);
    let w = widths(usize::from(inner.width), &t.rows);
    let mut lines = vec![summary(m), heading(m, &w)];
    let selected = t.selected().map(|r| r.index);
    lines.extend(
        t.shown()
            .skip(first)
            .take(last - first)
            .map(|r| run_line(theme, r, &w, Some(r.index) == selected)),
    );
    if t.is_empty() && m.read {
        lines.push(Line::styled(
            format!("  no run's condition or id holds `{}`", t.filter),
            theme.dim(),
        ));
    }
    Paragraph::new(lines).render(inner, buf);
}

fn message(m: &Monitor, area: Rect, buf: &mut Buffer) {
    let theme = &m.theme;
    let t = &m.table;
    let mut spans = Vec::new();
    if m.editing {
        spans.push(Span::styled(" filter: ", theme.key()));
        spans.push(Span::styled(format!("{}_", t.filter), theme.value()));
        spans.push(Span::styled(
            format!(
                "  {} of {} runs (Enter keeps, Esc clears)",
                t.len(),
                t.rows.len()
            ),
            theme.dim(),
        ));
    } else if !t.filter.is_empty() {
        spans.push(Span::styled(" filter: ", theme.key()));
        spans.push(Span::styled(t.filter.clone(), theme.value()));
        spans.push(Span::styled(
            format!("  {} of {} runs (Esc clears)", t.len(), t.rows.len()),
            theme.dim(),
        ));
    }
    if let Some((level, text)) = &m.notice {
        let style = match level {
            Level::Info => theme.info(),
            Level::Warn => theme.warn(),
            Level::Error => theme.error(),
        };
        spans.push(Span::styled(format!(" {text}"), style));
    }
    if spans.is_empty() {
        spans.push(Span::styled(
            " read-only: refreshed every second from the run folders",
            theme.dim(),
        ));
    }
    Line::from(spans).render(area, buf);
}

impl Widget for &Monitor {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
            too_small(theme, "the monitor", area, buf);
            return;
        }
        let [main, msg, foot] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(area);
        match &self.screen {
            Screen::Run(lab) => {
                lab.as_ref().render(area, buf);
            }
            Screen::Table | Screen::Loading(_) => {
                table(self, main, buf);
                message(self, msg, buf);
            }
        }
        if let Screen::Loading(id) = &self.screen {
            let text = format!(" opening {id}: reading its checkpoint... ");
            let rect = centered(area, text.chars().count() as u16 + 2, 3);
            Clear.render(rect, buf);
            Paragraph::new(Line::styled(text, theme.value()))
                .block(block(theme, " Run "))
                .render(rect, buf);
        }
        Clear.render(foot, buf);
        Footer {
            theme,
            keys: KEYS,
            hide: &[],
        }
        .render(foot, buf);
        if self.help {
            HelpView {
                theme,
                keys: KEYS,
                note: "Read-only: it never writes into the sweep, never takes a run's lock.",
            }
            .render(area, buf);
        }
    }
}
