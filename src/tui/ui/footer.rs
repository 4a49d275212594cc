//! The footer: key hints from a key table, the help and quit hints
//! always, the others while they fit.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::tui::keys::{hints_in, Binding};
use crate::tui::theme::Theme;

/// The footer hints of the key table `keys`, the last two (help, quit)
/// always shown.
pub(crate) struct Footer<'a, A: 'static> {
    pub(crate) theme: &'a Theme,
    pub(crate) keys: &'static [Binding<A>],
}

impl<A> Widget for Footer<'_, A> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let items: Vec<(&str, &str)> = hints_in(self.keys, theme.ascii).collect();
        let width = usize::from(area.width);
        let text_len: usize = items
            .iter()
            .map(|(k, h)| k.chars().count() + h.chars().count() + 1)
            .sum();
        // Two spaces between hints when they all fit, else one; then the
        // last two (help, quit) always show and the rest while they fit.
        let gap = if text_len + 2 * items.len() < width {
            2
        } else {
            1
        };
        let len = |(k, h): &(&str, &str)| k.chars().count() + h.chars().count() + 1 + gap;
        let (rest, tail) = items.split_at(items.len().saturating_sub(2));
        let lead = gap - 1;
        // The last hint's trailing gap may fall off the edge.
        let mut used: usize = tail.iter().map(len).sum::<usize>() + lead - gap;
        let mut shown: Vec<&(&str, &str)> = Vec::new();
        for item in rest {
            if used + len(item) > width {
                break;
            }
            used += len(item);
            shown.push(item);
        }
        shown.extend(tail.iter());
        let mut spans = vec![Span::raw(" ".repeat(lead))];
        for (k, h) in shown {
            spans.push(Span::styled(*k, theme.key()));
            spans.push(Span::styled(
                format!(" {h}{}", " ".repeat(gap)),
                theme.dim(),
            ));
        }
        Line::from(spans).render(area, buf);
    }
}
