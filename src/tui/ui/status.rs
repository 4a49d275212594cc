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
        let mut save = vec![
            Span::styled("  save: ", theme.dim()),
            Span::styled(s.save_path.clone(), theme.value()),
        ];
        if let Some((path, trial)) = &s.last_checkpoint {
            if *path == s.save_path {
                save.push(Span::styled(format!(" (saved at {trial})"), theme.dim()));
            } else {
                save.push(Span::styled(
                    format!("  last: {path} ({trial})"),
                    theme.dim(),
                ));
            }
        }
        let width = |spans: &[Span]| spans.iter().map(|s| s.width()).sum::<usize>();
        let fit = usize::from(area.width);
        let mut spans: Vec<Span> = Vec::new();
        let all = width(&who) + width(&main) + width(&success) + width(&save);
        if all <= fit {
            spans.extend(who);
            spans.extend(main);
            spans.extend(success);
        } else if width(&main) + width(&success) + width(&save) <= fit {
            spans.extend(main);
            spans.extend(success);
        } else {
            spans.extend(main);
        }
        spans.extend(save);
        Line::from(spans).render(area, buf);
    }
}
