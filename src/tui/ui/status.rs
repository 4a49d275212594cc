//! The status line: what is training, how far and how fast, and where `s`
//! saves.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::tui::app::App;
use crate::tui::knobs::Speed;

/// The status line: preset, seed, trial, trials/s, the success rate, the
/// learner's delay estimate (when it is not told the delay), where `s`
/// saves, the last checkpoint. Preset and seed (also in the knobs title and
/// the save name), then the success rate and the estimate (also beside the
/// delay knob) give way first on a narrow screen.
pub(super) struct StatusLine<'a>(pub(super) &'a App);

impl Widget for StatusLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let Some(s) = &app.snapshot else {
            Line::styled(" starting...", theme.dim()).render(area, buf);
            return;
        };
        let run = &s.run;
        let who = vec![
            Span::styled(format!(" {}", run.preset), theme.value()),
            Span::styled(format!(" seed {}", run.seed), theme.dim()),
        ];
        let mut main = vec![
            Span::styled(" trial ", theme.dim()),
            Span::styled(format!("{}", run.trials_done), theme.value()),
            Span::styled(format!("  {:.0} trials/s", s.trials_per_sec), theme.dim()),
        ];
        if let Some(k) = app.knobs {
            if k.speed != Speed::Full {
                main.push(Span::styled(
                    format!(" [{}]", k.speed.label()),
                    theme.warn(),
                ));
            }
        }
        let mut success = vec![
            Span::styled("  success ", theme.dim()),
            Span::styled(format!("{:.0}%", 100.0 * run.success_rate), theme.value()),
        ];
        // The learner's estimate of a delay it is not told.
        if let Some(ms) = run.latest.as_ref().and_then(|m| m.estimated_delay_ms) {
            success.push(Span::styled("  delay est ", theme.dim()));
            success.push(Span::styled(format!("{ms:.0} ms"), theme.value()));
        }
        let (path, saved) = save_parts(app, s);
        let width = |spans: &[Span]| spans.iter().map(|s| s.width()).sum::<usize>();
        let fit = usize::from(area.width);
        let saved_w = saved.iter().map(|t| t.chars().count()).sum::<usize>();
        let save_w = "  save: ".len() + path.chars().count() + saved_w;
        let mut spans: Vec<Span> = Vec::new();
        if width(&who) + width(&main) + width(&success) + save_w <= fit {
            spans.extend(who);
            spans.extend(main);
            spans.extend(success);
        } else if width(&main) + width(&success) + save_w <= fit {
            spans.extend(main);
            spans.extend(success);
        } else {
            spans.extend(main);
        }
        // The path gives way (its start elided) before what was saved.
        let room = fit.saturating_sub(width(&spans) + "  save: ".len() + saved_w);
        spans.push(Span::styled("  save: ", theme.dim()));
        spans.push(Span::styled(
            elide_start(&path, room, theme.ascii),
            theme.value(),
        ));
        spans.extend(saved.into_iter().map(|t| Span::styled(t, theme.dim())));
        Line::from(spans).render(area, buf);
    }
}

/// The file `s` saves to, and what follows it: when it was last saved (and
/// the autosave interval), or the last checkpoint when it was another file.
fn save_parts(app: &App, s: &crate::tui::trainer::Snapshot) -> (String, Vec<String>) {
    let dot = if app.theme.ascii { "," } else { " \u{b7}" };
    let autosave = (app.autosave_every > 0).then(|| format!("autosave {}", app.autosave_every));
    let mut saved = Vec::new();
    match (&s.last_checkpoint, autosave) {
        (Some((path, trial)), auto) if *path == s.save_path => match auto {
            Some(a) => saved.push(format!(" ({a}{dot} saved at {trial})")),
            None => saved.push(format!(" (saved at {trial})")),
        },
        (last, auto) => {
            if let Some(a) = auto {
                saved.push(format!(" ({a})"));
            }
            if let Some((path, trial)) = last {
                saved.push(format!("  last: {path} ({trial})"));
            }
        }
    }
    (s.save_path.clone(), saved)
}

/// `text` in at most `room` columns: whole, or its end after `...` (`…`
/// with Unicode).
fn elide_start(text: &str, room: usize, ascii: bool) -> String {
    let n = text.chars().count();
    if n <= room {
        return text.to_string();
    }
    let mark = if ascii { "..." } else { "\u{2026}" };
    let keep = room.saturating_sub(mark.chars().count());
    let tail: String = text.chars().skip(n - keep).collect();
    format!("{mark}{tail}")
}
