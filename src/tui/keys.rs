//! The one table of keys: it maps key presses to actions and drives the
//! footer hints and the `?` help overlay, in Unicode and in plain ASCII, so
//! help cannot drift from behaviour.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

/// What a key asks the lab to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Pause or resume training.
    Pause,
    /// Select the knob (or list item) above.
    KnobUp,
    /// Select the knob (or list item) below.
    KnobDown,
    /// Turn the selected knob down.
    Decrease,
    /// Turn the selected knob up.
    Increase,
    /// Save a checkpoint.
    Save,
    /// Open a checkpoint.
    Open,
    /// Pick a preset.
    Preset,
    /// Run a greedy trial.
    Greedy,
    /// Pick the target the replays show (all, 1, ..., n, all).
    Target,
    /// Switch braille / ASCII.
    Ascii,
    /// Pick a checkpoint to compare against.
    Baseline,
    /// Replay faster.
    ReplayFaster,
    /// Replay slower.
    ReplaySlower,
    /// Show / hide the help.
    Help,
    /// Pick the highlighted item of a list.
    Confirm,
    /// Close the help or a list.
    Cancel,
    /// Quit.
    Quit,
}

/// A key as the table spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// A key without Ctrl.
    Code(KeyCode),
    /// Ctrl and a letter.
    Ctrl(char),
}

/// Text for the screen, with its plain-ASCII variant for `--ascii`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Label {
    /// The text with arrows.
    pub unicode: &'static str,
    /// The text in plain ASCII.
    pub ascii: &'static str,
}

impl Label {
    /// Text that is plain ASCII already.
    pub const fn plain(text: &'static str) -> Self {
        Self {
            unicode: text,
            ascii: text,
        }
    }

    /// Text with arrows, and its ASCII spelling.
    pub const fn arrows(unicode: &'static str, ascii: &'static str) -> Self {
        Self { unicode, ascii }
    }

    /// The text to draw: the ASCII spelling when `ascii`.
    pub fn get(self, ascii: bool) -> &'static str {
        if ascii {
            self.ascii
        } else {
            self.unicode
        }
    }
}

/// A footer hint: the keys, short, and a word for what they do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Hint {
    /// The keys as the footer shows them.
    pub keys: Label,
    /// What they do, in a word.
    pub text: &'static str,
    /// Gives way first when the footer is short ([`Hint::spare`]).
    pub spare: bool,
}

impl Hint {
    /// The hint `keys text`.
    pub const fn new(keys: Label, text: &'static str) -> Self {
        Self {
            keys,
            text,
            spare: false,
        }
    }

    /// The hint `keys text`, the first to give way on a short footer (a
    /// key the help lists all the same).
    pub const fn spare(keys: Label, text: &'static str) -> Self {
        Self {
            keys,
            text,
            spare: true,
        }
    }
}

/// One row of a key table (the lab's [`KEYS`], or another view's table of
/// its own actions `A`).
#[derive(Clone, Copy, Debug)]
pub struct Binding<A: 'static = Action> {
    /// What the keys do.
    pub action: A,
    /// The keys that do it.
    pub keys: &'static [Key],
    /// The keys as the help shows them.
    pub label: Label,
    /// What it does, for the help.
    pub help: &'static str,
    /// The footer's hint (`None`: not in the footer).
    pub hint: Option<Hint>,
}

use Key::{Code, Ctrl};
use KeyCode::{BackTab, Char, Down, Enter, Esc, Left, Right, Tab, Up};

/// Every key of the lab.
pub const KEYS: &[Binding] = &[
    Binding {
        action: Action::Pause,
        keys: &[Code(Char(' '))],
        label: Label::plain("space"),
        help: "pause / resume training",
        hint: Some(Hint::new(Label::plain("space"), "pause")),
    },
    Binding {
        action: Action::KnobUp,
        keys: &[Code(Up), Code(BackTab), Code(Char('k'))],
        label: Label::arrows("↑ / shift-Tab / k", "up / shift-Tab / k"),
        help: "select the knob above (or the item above in a list)",
        hint: None,
    },
    Binding {
        action: Action::KnobDown,
        keys: &[Code(Down), Code(Tab), Code(Char('j'))],
        label: Label::arrows("↓ / Tab / j", "down / Tab / j"),
        help: "select the knob below (or the item below in a list)",
        hint: Some(Hint::new(Label::arrows("↑↓", "j/k"), "knob")),
    },
    Binding {
        action: Action::Decrease,
        keys: &[Code(Left), Code(Char('h'))],
        label: Label::arrows("← / h", "left / h"),
        help: "turn the selected knob down (applies at the next trial)",
        hint: None,
    },
    Binding {
        action: Action::Increase,
        keys: &[Code(Right), Code(Char('l'))],
        label: Label::arrows("→ / l", "right / l"),
        help: "turn the selected knob up (applies at the next trial)",
        hint: Some(Hint::new(Label::arrows("←→", "h/l"), "set")),
    },
    Binding {
        action: Action::Save,
        keys: &[Code(Char('s'))],
        label: Label::plain("s"),
        help: "save a checkpoint (never overwrites another run's file)",
        hint: Some(Hint::new(Label::plain("s"), "save")),
    },
    Binding {
        action: Action::Open,
        keys: &[Code(Char('o'))],
        label: Label::plain("o"),
        help: "open a checkpoint (*.ckpt in the current directory)",
        hint: Some(Hint::spare(Label::plain("o"), "open")),
    },
    Binding {
        action: Action::Preset,
        keys: &[Code(Char('p'))],
        label: Label::plain("p"),
        help: "pick a preset and start a fresh run of it",
        hint: Some(Hint::new(Label::plain("p"), "preset")),
    },
    Binding {
        action: Action::Greedy,
        keys: &[Code(Char('g'))],
        label: Label::plain("g"),
        help: "replay a greedy trial (no exploration, no learning)",
        hint: Some(Hint::new(Label::plain("g"), "greedy")),
    },
    Binding {
        action: Action::Target,
        keys: &[Code(Char('t'))],
        label: Label::plain("t"),
        help: "replay one target: all, 1, 2, ..., n, all (g too)",
        hint: Some(Hint::spare(Label::plain("t"), "target")),
    },
    Binding {
        action: Action::Ascii,
        keys: &[Code(Char('a'))],
        label: Label::plain("a"),
        help: "switch the whole screen: Unicode or plain ASCII",
        hint: Some(Hint::spare(Label::plain("a"), "ascii")),
    },
    Binding {
        action: Action::Baseline,
        keys: &[Code(Char('b'))],
        label: Label::plain("b"),
        help: "compare against a checkpoint (read only)",
        hint: Some(Hint::new(Label::plain("b"), "baseline")),
    },
    Binding {
        action: Action::ReplayFaster,
        keys: &[Code(Char('+')), Code(Char('='))],
        label: Label::plain("+ / ="),
        help: "replay faster",
        hint: None,
    },
    Binding {
        action: Action::ReplaySlower,
        keys: &[Code(Char('-'))],
        label: Label::plain("-"),
        help: "replay slower",
        hint: None,
    },
    Binding {
        action: Action::Help,
        keys: &[Code(Char('?'))],
        label: Label::plain("?"),
        help: "show / hide this help",
        hint: Some(Hint::new(Label::plain("?"), "help")),
    },
    Binding {
        action: Action::Confirm,
        keys: &[Code(Enter)],
        label: Label::plain("Enter"),
        help: "in a list: open the selected item",
        hint: None,
    },
    Binding {
        action: Action::Cancel,
        keys: &[Code(Esc)],
        label: Label::plain("Esc"),
        help: "close the help or a list",
        hint: None,
    },
    Binding {
        action: Action::Quit,
        keys: &[Code(Char('q')), Ctrl('c')],
        label: Label::plain("q / Ctrl-C"),
        help: "quit (quitting does not save: press s first)",
        hint: Some(Hint::new(Label::plain("q"), "quit")),
    },
];

fn matches(key: &Key, event: &KeyEvent) -> bool {
    let ctrl = event.modifiers.contains(KeyModifiers::CONTROL);
    match key {
        Key::Ctrl(c) => ctrl && event.code == Char(*c),
        Key::Code(code) => {
            !ctrl
                && (event.code == *code
                    // Some terminals send shift-Tab as Tab with SHIFT.
                    || (*code == BackTab
                        && event.code == Tab
                        && event.modifiers.contains(KeyModifiers::SHIFT)))
        }
    }
}

/// The action of a key press, if the table has one.
pub fn action_for(event: &KeyEvent) -> Option<Action> {
    action_in(KEYS, event)
}

/// The action of a key press in `table`, if it has one.
pub fn action_in<A: Copy>(table: &[Binding<A>], event: &KeyEvent) -> Option<A> {
    if event.kind == KeyEventKind::Release {
        return None;
    }
    table
        .iter()
        .find(|b| b.keys.iter().any(|k| matches(k, event)))
        .map(|b| b.action)
}

/// The footer hints `(keys, what they do)`, in table order, in plain ASCII
/// when `ascii`.
pub fn hints(ascii: bool) -> impl Iterator<Item = (&'static str, &'static str)> {
    hints_in(KEYS, ascii)
}

/// The footer hints of `table` (see [`hints`]).
pub fn hints_in<A>(
    table: &'static [Binding<A>],
    ascii: bool,
) -> impl Iterator<Item = (&'static str, &'static str)> {
    hints_with_spare(table, ascii).map(|(k, t, _)| (k, t))
}

/// [`hints_in`], each with whether it is spare ([`Hint::spare`]).
pub fn hints_with_spare<A>(
    table: &'static [Binding<A>],
    ascii: bool,
) -> impl Iterator<Item = (&'static str, &'static str, bool)> {
    table
        .iter()
        .filter_map(|b| b.hint)
        .map(move |h| (h.keys.get(ascii), h.text, h.spare))
}

/// The key table `table` as a Markdown table (`| key | does |`, each key
/// of a row's label in backticks), as docs/REFERENCE.md shows it.
pub fn markdown_table<A>(table: &[Binding<A>]) -> String {
    let mut out = String::from("| key | does |\n|---|---|\n");
    for b in table {
        let keys: Vec<String> = b
            .label
            .unicode
            .split(" / ")
            .map(|k| format!("`{k}`"))
            .collect();
        out.push_str(&format!("| {} | {} |\n", keys.join(" / "), b.help));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_lists_every_key_of_the_lab_as_the_table_has_it() {
        let reference = include_str!("../../docs/REFERENCE.md");
        let table = markdown_table(KEYS);
        assert!(
            reference.contains(&table),
            "docs/REFERENCE.md's table of the lab's keys must read:\n{table}"
        );
    }

    #[test]
    fn every_key_of_the_lab_is_a_row_of_its_markdown_table() {
        let table = markdown_table(KEYS);
        assert_eq!(table.lines().count(), KEYS.len() + 2);
        assert!(table.contains("| `b` | compare against a checkpoint (read only) |"));
        assert!(table.contains("| `q` / `Ctrl-C` | quit"));
    }
}
