//! The sweep monitor's one key table: it maps key presses to actions and
//! drives the monitor's footer and its `?` help, like the lab's
//! [`KEYS`](crate::tui::keys::KEYS) (the same [`Binding`] rows).

use ratatui::crossterm::event::KeyCode::{Char, Down, End, Enter, Esc, Home, PageDown, PageUp, Up};

use crate::tui::keys::Key::{Code, Ctrl};
use crate::tui::keys::{Binding, Hint, Label};

/// What a key asks the monitor to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Select the run above.
    Up,
    /// Select the run below.
    Down,
    /// One screen up.
    PageUp,
    /// One screen down.
    PageDown,
    /// The first run.
    Top,
    /// The last run.
    Bottom,
    /// Open the selected run: its curves and its greedy trial.
    Open,
    /// Type a filter on the condition (or run id).
    Filter,
    /// Sort by the next column.
    Sort,
    /// Reverse the order.
    Reverse,
    /// Replay faster (in a run).
    Faster,
    /// Replay slower (in a run).
    Slower,
    /// Back: from a run to the table, close the help, clear the filter.
    Back,
    /// Show / hide the help.
    Help,
    /// Quit.
    Quit,
}

/// Every key of the sweep monitor.
pub const KEYS: &[Binding<Action>] = &[
    Binding {
        action: Action::Up,
        keys: &[Code(Up), Code(Char('k'))],
        label: Label::arrows("↑ / k", "up / k"),
        help: "select the run above",
        hint: None,
    },
    Binding {
        action: Action::Down,
        keys: &[Code(Down), Code(Char('j'))],
        label: Label::arrows("↓ / j", "down / j"),
        help: "select the run below",
        hint: Some(Hint::new(Label::arrows("↑↓", "j/k"), "run")),
    },
    Binding {
        action: Action::PageUp,
        keys: &[Code(PageUp)],
        label: Label::plain("PgUp"),
        help: "one screen of runs up",
        hint: None,
    },
    Binding {
        action: Action::PageDown,
        keys: &[Code(PageDown)],
        label: Label::plain("PgDn"),
        help: "one screen of runs down",
        hint: None,
    },
    Binding {
        action: Action::Top,
        keys: &[Code(Home), Code(Char('g'))],
        label: Label::plain("Home / g"),
        help: "the first run",
        hint: None,
    },
    Binding {
        action: Action::Bottom,
        keys: &[Code(End), Code(Char('G'))],
        label: Label::plain("End / G"),
        help: "the last run",
        hint: None,
    },
    Binding {
        action: Action::Open,
        keys: &[Code(Enter)],
        label: Label::plain("Enter"),
        help: "open the run: its curves and its greedy trial (read-only)",
        hint: Some(Hint::new(Label::plain("Enter"), "open")),
    },
    Binding {
        action: Action::Filter,
        keys: &[Code(Char('/'))],
        label: Label::plain("/"),
        help: "filter by condition or run id (Enter keeps it, Esc clears it)",
        hint: Some(Hint::new(Label::plain("/"), "filter")),
    },
    Binding {
        action: Action::Sort,
        keys: &[Code(Char('s'))],
        label: Label::plain("s"),
        help: "sort by the next column",
        hint: Some(Hint::new(Label::plain("s"), "sort")),
    },
    Binding {
        action: Action::Reverse,
        keys: &[Code(Char('r'))],
        label: Label::plain("r"),
        help: "reverse the order",
        hint: Some(Hint::new(Label::plain("r"), "reverse")),
    },
    Binding {
        action: Action::Faster,
        keys: &[Code(Char('+')), Code(Char('='))],
        label: Label::plain("+ / ="),
        help: "in a run: replay faster",
        hint: None,
    },
    Binding {
        action: Action::Slower,
        keys: &[Code(Char('-'))],
        label: Label::plain("-"),
        help: "in a run: replay slower",
        hint: None,
    },
    Binding {
        action: Action::Back,
        keys: &[Code(Esc)],
        label: Label::plain("Esc"),
        help: "back to the table; close the help; clear the filter",
        hint: Some(Hint::new(Label::plain("Esc"), "back")),
    },
    Binding {
        action: Action::Help,
        keys: &[Code(Char('?'))],
        label: Label::plain("?"),
        help: "show / hide this help",
        hint: Some(Hint::new(Label::plain("?"), "help")),
    },
    Binding {
        action: Action::Quit,
        keys: &[Code(Char('q')), Ctrl('c')],
        label: Label::plain("q / Ctrl-C"),
        help: "quit (the runs go on: the monitor only reads)",
        hint: Some(Hint::new(Label::plain("q"), "quit")),
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::keys::markdown_table;

    #[test]
    fn the_reference_lists_every_key_of_the_monitor_as_the_table_has_it() {
        let reference = include_str!("../../../docs/REFERENCE.md");
        let table = markdown_table(KEYS);
        assert!(
            reference.contains(&table),
            "docs/REFERENCE.md's table of the monitor's keys must read:\n{table}"
        );
    }
}
