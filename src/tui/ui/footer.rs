//! The footer: key hints from a key table, the help and quit hints
//! always, the others while they fit (the spare ones giving way first).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::tui::keys::Binding;
use crate::tui::theme::Theme;

/// The footer hints of the key table `keys`, the last two (help, quit)
/// always shown.
pub(crate) struct Footer<'a, A: 'static> {
    pub(crate) theme: &'a Theme,
    pub(crate) keys: &'static [Binding<A>],
    /// Actions whose hints are left out here (a key with nothing to do
    /// for this run; the help still lists it).
    pub(crate) hide: &'a [A],
}

impl<A: PartialEq> Widget for Footer<'_, A> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let width = usize::from(area.width);
        let mut items: Vec<(&str, &str, bool)> = self
            .keys
            .iter()
            .filter(|b| !self.hide.contains(&b.action))
            .filter_map(|b| b.hint)
            .map(|h| (h.keys.get(theme.ascii), h.text, h.spare))
            .collect();
        let text = |items: &[(&str, &str, bool)]| -> usize {
            items
                .iter()
                .map(|(k, h, _)| k.chars().count() + h.chars().count() + 1)
                .sum()
        };
        // Spare hints give way first (the last of them first) when not
        // all fit even one space apart.
        while text(&items) + items.len() > width + 1 {
            match items.iter().rposition(|(_, _, spare)| *spare) {
                Some(i) => {
                    items.remove(i);
                }
                None => break,
            }
        }
        let items: Vec<(&str, &str)> = items.into_iter().map(|(k, h, _)| (k, h)).collect();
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
