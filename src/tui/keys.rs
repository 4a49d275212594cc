//! The one table of keys: it maps key presses to actions and drives both the
//! footer hints and the `?` help overlay, so help cannot drift from behaviour.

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
    /// Switch braille / ASCII.
    Ascii,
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

/// One row of the table.
#[derive(Clone, Copy, Debug)]
pub struct Binding {
    /// What the keys do.
    pub action: Action,
    /// The keys that do it.
    pub keys: &'static [Key],
    /// The keys as the help shows them.
    pub label: &'static str,
    /// The footer hint (empty: not in the footer).
    pub hint: &'static str,
    /// What it does, for the help.
    pub help: &'static str,
}

use Key::{Code, Ctrl};
use KeyCode::{BackTab, Char, Down, Enter, Esc, Left, Right, Tab, Up};

/// Every key of the lab.
pub const KEYS: &[Binding] = &[
    Binding {
        action: Action::Pause,
        keys: &[Code(Char(' '))],
        label: "space",
        hint: "pause",
        help: "pause / resume training",
    },
    Binding {
        action: Action::KnobUp,
        keys: &[Code(Up), Code(BackTab), Code(Char('k'))],
        label: "↑ / shift-Tab / k",
        hint: "",
        help: "select the knob above (or the item above in a list)",
    },
    Binding {
        action: Action::KnobDown,
        keys: &[Code(Down), Code(Tab), Code(Char('j'))],
        label: "↓ / Tab / j",
        hint: "knob",
        help: "select the knob below (or the item below in a list)",
    },
    Binding {
        action: Action::Decrease,
        keys: &[Code(Left), Code(Char('h'))],
        label: "← / h",
        hint: "",
        help: "turn the selected knob down (applies at the next trial)",
    },
    Binding {
        action: Action::Increase,
        keys: &[Code(Right), Code(Char('l'))],
        label: "→ / l",
        hint: "set",
        help: "turn the selected knob up (applies at the next trial)",
    },
    Binding {
        action: Action::Save,
        keys: &[Code(Char('s'))],
        label: "s",
        hint: "save",
        help: "save a checkpoint (never overwrites another run's file)",
    },
    Binding {
        action: Action::Open,
        keys: &[Code(Char('o'))],
        label: "o",
        hint: "open",
        help: "open a checkpoint (*.ckpt in the current directory)",
    },
    Binding {
        action: Action::Preset,
        keys: &[Code(Char('p'))],
        label: "p",
        hint: "preset",
        help: "pick a preset and start a fresh run of it",
    },
    Binding {
        action: Action::Greedy,
        keys: &[Code(Char('g'))],
        label: "g",
        hint: "greedy",
        help: "replay a greedy trial (no exploration, no learning)",
    },
    Binding {
        action: Action::Ascii,
        keys: &[Code(Char('a'))],
        label: "a",
        hint: "ascii",
        help: "switch the arm view between braille and plain ASCII",
    },
    Binding {
        action: Action::ReplayFaster,
        keys: &[Code(Char('+')), Code(Char('='))],
        label: "+ / =",
        hint: "",
        help: "replay faster",
    },
    Binding {
        action: Action::ReplaySlower,
        keys: &[Code(Char('-'))],
        label: "-",
        hint: "",
        help: "replay slower",
    },
    Binding {
        action: Action::Help,
        keys: &[Code(Char('?'))],
        label: "?",
        hint: "help",
        help: "show / hide this help",
    },
    Binding {
        action: Action::Confirm,
        keys: &[Code(Enter)],
        label: "Enter",
        hint: "",
        help: "in a list: open the selected item",
    },
    Binding {
        action: Action::Cancel,
        keys: &[Code(Esc)],
        label: "Esc",
        hint: "",
        help: "close the help or a list",
    },
    Binding {
        action: Action::Quit,
        keys: &[Code(Char('q')), Ctrl('c')],
        label: "q / Ctrl-C",
        hint: "quit",
        help: "quit (quitting does not save: press s first)",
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
    if event.kind == KeyEventKind::Release {
        return None;
    }
    KEYS.iter()
        .find(|b| b.keys.iter().any(|k| matches(k, event)))
        .map(|b| b.action)
}

/// The keys of `b` as the help shows them, in plain ASCII when `ascii`.
pub fn label(b: &Binding, ascii: bool) -> String {
    if ascii {
        b.label
            .replace('↑', "up")
            .replace('↓', "down")
            .replace('←', "left")
            .replace('→', "right")
    } else {
        b.label.to_string()
    }
}

/// The footer hints `(keys, hint)`, in table order.
pub fn footer() -> Vec<(&'static str, &'static str)> {
    let short = |b: &Binding| match b.action {
        Action::KnobDown => "↑↓",
        Action::Increase => "←→",
        Action::Quit => "q",
        _ => b.label.split(' ').next().unwrap_or(b.label),
    };
    KEYS.iter()
        .filter(|b| !b.hint.is_empty())
        .map(|b| (short(b), b.hint))
        .collect()
}
