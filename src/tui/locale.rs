//! Whether the locale's character set is UTF-8, as ncurses programs decide
//! it: the first of `LC_ALL`, `LC_CTYPE` and `LANG` that is set and not
//! empty names the locale; none (the "C" locale), `C` and `POSIX` are not
//! UTF-8; otherwise its codeset (after the `.`, before any `@modifier`)
//! is UTF-8 when it reads `utf8` once case, `-` and `_` are ignored
//! (`en_US.UTF-8`, `C.UTF-8`, `de_DE.utf8`). A locale without a codeset
//! (`en_US`) has its language's traditional one, not UTF-8; a bare
//! `UTF-8` (macOS's `LC_CTYPE`) is UTF-8.

/// The variables that name the locale's character set, first wins.
pub const LOCALE_VARIABLES: [&str; 3] = ["LC_ALL", "LC_CTYPE", "LANG"];

/// The locale named by the first of `values` (`LC_ALL`, `LC_CTYPE`,
/// `LANG`, in that order) that is set and not empty.
pub fn effective<'a>(values: &[Option<&'a str>]) -> Option<&'a str> {
    values.iter().flatten().copied().find(|v| !v.is_empty())
}

/// `true` when the locale `name` has the UTF-8 character set.
pub fn is_utf8(name: &str) -> bool {
    if name == "C" || name == "POSIX" {
        return false;
    }
    let codeset = match name.split_once('.') {
        Some((_, rest)) => rest,
        None if name.contains('_') => return false,
        None => name,
    };
    let codeset = codeset.split('@').next().unwrap_or_default();
    let plain: String = codeset
        .chars()
        .filter(|c| !matches!(c, '-' | '_'))
        .map(|c| c.to_ascii_lowercase())
        .collect();
    plain == "utf8"
}

/// `true` when this process's locale (its environment) is UTF-8.
pub fn from_env() -> bool {
    let values: Vec<Option<String>> = LOCALE_VARIABLES
        .iter()
        .map(|v| std::env::var(v).ok())
        .collect();
    let values: Vec<Option<&str>> = values.iter().map(Option::as_deref).collect();
    effective(&values).is_some_and(is_utf8)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn utf8(values: [Option<&str>; 3]) -> bool {
        effective(&values).is_some_and(is_utf8)
    }

    #[test]
    fn utf8_codesets_in_any_spelling_are_utf8() {
        for name in [
            "en_US.UTF-8",
            "C.UTF-8",
            "x.utf8",
            "de_DE.utf-8",
            "fr_FR.UTF-8@euro",
            "UTF-8",
            "C.utf_8",
        ] {
            assert!(is_utf8(name), "{name}");
        }
    }

    #[test]
    fn c_posix_other_codesets_and_none_are_not() {
        for name in [
            "C",
            "POSIX",
            "en_US",
            "en_US.ISO-8859-1",
            "ja_JP.eucJP",
            "ru_RU.KOI8-R",
            "en_US.UTF-16",
            "utf8x",
            "",
        ] {
            assert!(!is_utf8(name), "{name}");
        }
    }

    #[test]
    fn the_first_set_variable_wins_and_empty_ones_are_skipped() {
        let u = Some("en_US.UTF-8");
        let c = Some("C");
        assert!(!utf8([c, u, u]), "LC_ALL=C wins");
        assert!(utf8([None, u, c]), "LC_CTYPE before LANG");
        assert!(utf8([Some(""), None, u]), "an empty LC_ALL is not set");
        assert!(!utf8([None, None, c]));
        assert!(!utf8([None, None, None]), "no locale: C");
        assert!(utf8([None, None, Some("C.UTF-8")]));
    }
}
