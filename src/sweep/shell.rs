//! Words and paths quoted for a POSIX shell: the scripts `slurm` writes
//! and the command lines messages suggest.

use std::path::Path;

/// Quotes a word for a POSIX shell: as it is when it holds only characters
/// no shell treats specially, else in single quotes (a `'` inside written
/// `'\''`), so a pasted command line sees exactly one word.
pub fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// [`shell_quote`] of a path shown lossily: for command lines printed to
/// people (a path that is not UTF-8 is shown with U+FFFD; scripts refuse it).
pub fn quote_path(path: &Path) -> String {
    shell_quote(&path.to_string_lossy())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_one_shell_word() {
        assert_eq!(shell_quote("/a/b-c"), "/a/b-c");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), "'it'\\''s'");
        assert_eq!(quote_path(Path::new("/x y")), "'/x y'");
    }
}
