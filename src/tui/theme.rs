//! Colours and glyphs, chosen once from `NO_COLOR`, `--ascii` /
//! `--unicode` and the locale's character set.

use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols;

/// How the lab draws: with or without colour, braille or plain ASCII.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    /// Colours on (off when `NO_COLOR` is set and not empty).
    pub color: bool,
    /// Plain ASCII glyphs in the arm view, the sparklines and the bars.
    pub ascii: bool,
}

/// Which glyphs the lab and the monitor draw with (`--ascii`,
/// `--unicode`, or neither).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Glyphs {
    /// By the locale: plain ASCII unless its character set is UTF-8
    /// ([`super::locale`]).
    #[default]
    Locale,
    /// Plain ASCII whatever the locale (`--ascii`).
    Ascii,
    /// Braille and box drawing whatever the locale (`--unicode`).
    Unicode,
}

impl Glyphs {
    /// `true` when these glyphs are plain ASCII, the locale being UTF-8
    /// or not (`utf8_locale`).
    pub fn ascii(self, utf8_locale: bool) -> bool {
        match self {
            Self::Locale => !utf8_locale,
            Self::Ascii => true,
            Self::Unicode => false,
        }
    }
}

/// ASCII levels for sparklines.
pub const ASCII_BARS: symbols::bar::Set<'static> = symbols::bar::Set {
    full: "#",
    seven_eighths: "#",
    three_quarters: "=",
    five_eighths: "=",
    half: "-",
    three_eighths: "-",
    one_quarter: "_",
    one_eighth: "_",
    empty: " ",
};

/// ASCII levels for a baseline's bars, drawn behind the current run's.
pub const ASCII_BASELINE_BARS: symbols::bar::Set<'static> = symbols::bar::Set {
    full: ":",
    seven_eighths: ":",
    three_quarters: ":",
    five_eighths: ":",
    half: ".",
    three_eighths: ".",
    one_quarter: ".",
    one_eighth: ".",
    empty: " ",
};

/// Shaded levels for a baseline's bars (distinct without colour too).
pub const BASELINE_BARS: symbols::bar::Set<'static> = symbols::bar::Set {
    full: "░",
    seven_eighths: "░",
    three_quarters: "░",
    five_eighths: "░",
    half: "░",
    three_eighths: "·",
    one_quarter: "·",
    one_eighth: "·",
    empty: " ",
};

impl Theme {
    /// The theme for this process: `NO_COLOR` and the locale (for
    /// [`Glyphs::Locale`]) from the environment.
    pub fn from_env(glyphs: Glyphs) -> Self {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        Self {
            color: !no_color,
            ascii: glyphs.ascii(super::locale::from_env()),
        }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    }

    /// Panel borders.
    pub fn border(&self) -> Style {
        self.fg(Color::DarkGray)
    }

    /// Panel titles.
    pub fn title(&self) -> Style {
        self.fg(Color::Cyan).add_modifier(Modifier::BOLD)
    }

    /// Labels and secondary text.
    pub fn dim(&self) -> Style {
        if self.color {
            Style::new().fg(Color::Gray)
        } else {
            Style::new().add_modifier(Modifier::DIM)
        }
    }

    /// Values.
    pub fn value(&self) -> Style {
        self.fg(Color::White).add_modifier(Modifier::BOLD)
    }

    /// The selected row.
    pub fn selected(&self) -> Style {
        if self.color {
            Style::new().fg(Color::Black).bg(Color::Cyan)
        } else {
            Style::new().add_modifier(Modifier::REVERSED)
        }
    }

    /// Keys in the footer and the help.
    pub fn key(&self) -> Style {
        self.fg(Color::Yellow).add_modifier(Modifier::BOLD)
    }

    /// Information messages.
    pub fn info(&self) -> Style {
        self.fg(Color::Green)
    }

    /// Warnings.
    pub fn warn(&self) -> Style {
        self.fg(Color::Yellow).add_modifier(Modifier::BOLD)
    }

    /// Errors.
    pub fn error(&self) -> Style {
        self.fg(Color::Red).add_modifier(Modifier::BOLD)
    }

    /// The arm (colour of canvas shapes; `Reset` without colour).
    pub fn arm(&self) -> Color {
        self.color_or(Color::White)
    }

    /// The internal model's ghost arm.
    pub fn ghost(&self) -> Color {
        self.color_or(Color::DarkGray)
    }

    /// The goal circle and the start mark.
    pub fn goal(&self) -> Color {
        self.color_or(Color::Green)
    }

    /// The other targets' circles, with several targets (the goal colour
    /// marks the target of the trial shown).
    pub fn other_goal(&self) -> Color {
        self.color_or(Color::DarkGray)
    }

    /// The hand trail.
    pub fn trail(&self) -> Color {
        self.color_or(Color::Yellow)
    }

    /// The working area.
    pub fn area(&self) -> Color {
        self.color_or(Color::DarkGray)
    }

    /// Sparklines and bars.
    pub fn chart(&self) -> Style {
        self.fg(Color::Cyan)
    }

    /// A baseline's curves, drawn dim behind the current run's.
    pub fn baseline(&self) -> Style {
        if self.color {
            Style::new().fg(Color::DarkGray)
        } else {
            Style::new().add_modifier(Modifier::DIM)
        }
    }

    /// Bar glyphs of a baseline's curves.
    pub fn baseline_bars(&self) -> symbols::bar::Set<'static> {
        if self.ascii {
            ASCII_BASELINE_BARS
        } else {
            BASELINE_BARS
        }
    }

    /// A baseline's greedy hand path in the arm view.
    pub fn baseline_path(&self) -> Color {
        self.color_or(Color::Magenta)
    }

    /// The current run's greedy hand path in the arm view.
    pub fn greedy_path(&self) -> Color {
        self.color_or(Color::Cyan)
    }

    /// The force-field arrow.
    pub fn field(&self) -> Color {
        self.color_or(Color::Red)
    }

    fn color_or(&self, c: Color) -> Color {
        if self.color {
            c
        } else {
            Color::Reset
        }
    }

    /// Bar glyphs for sparklines.
    pub fn bars(&self) -> symbols::bar::Set<'static> {
        if self.ascii {
            ASCII_BARS
        } else {
            symbols::bar::NINE_LEVELS
        }
    }
}
