//! The one place that chooses how the kernels run: the path, from the CPU
//! and [`SIMD_VARIABLE`].

use std::sync::OnceLock;

/// A way of running the kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// Plain code for the build target (SSE2 on x86-64).
    Portable,
    /// The same code compiled for AVX2 (x86-64 only).
    Avx2,
}

impl Path {
    /// Short name, as `musclelab bench` prints it (`simd=avx2`).
    pub fn name(self) -> &'static str {
        match self {
            Path::Portable => "portable",
            Path::Avx2 => "avx2",
        }
    }

    /// `true` when this CPU can run the path.
    pub fn available(self) -> bool {
        match self {
            Path::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Path::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            Path::Avx2 => false,
        }
    }
}

/// The environment variable that chooses the path: `auto` (or unset, or
/// empty) for the fastest one the CPU has, `off` (or `portable`) for the
/// portable path, `avx2` for AVX2; any case.
pub const SIMD_VARIABLE: &str = "MUSCLELAB_SIMD";

/// The values [`SIMD_VARIABLE`] accepts, as the messages list them.
pub const SIMD_VALUES: &str = "auto, off (or portable), avx2";

/// What [`SIMD_VARIABLE`] asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    /// The fastest path the CPU has.
    Auto,
    /// This path.
    Only(Path),
}

/// Reads a value of [`SIMD_VARIABLE`] (any case, spaces around ignored;
/// empty is `auto`); anything else is an error naming the variable, the
/// value and the accepted values.
pub fn parse_choice(value: &str) -> Result<Choice, String> {
    match value.trim().to_ascii_lowercase().as_str() {
        "" | "auto" => Ok(Choice::Auto),
        "off" | "portable" => Ok(Choice::Only(Path::Portable)),
        "avx2" => Ok(Choice::Only(Path::Avx2)),
        _ => Err(format!(
            "{SIMD_VARIABLE}={value:?} is not a kernel path: use one of {SIMD_VALUES}, or leave it unset"
        )),
    }
}

/// The choice the environment makes (unset: `auto`); see [`parse_choice`].
pub fn choice_from_env() -> Result<Choice, String> {
    match std::env::var_os(SIMD_VARIABLE) {
        None => Ok(Choice::Auto),
        Some(v) => match v.to_str() {
            Some(text) => parse_choice(text),
            None => Err(format!(
                "{SIMD_VARIABLE}={v:?} is not a kernel path: use one of {SIMD_VALUES}, or leave it unset"
            )),
        },
    }
}

/// The path a choice gives on this CPU: `auto` the fastest available, a
/// named path itself when available, the portable path otherwise.
pub fn resolve(choice: Choice) -> Path {
    match choice {
        Choice::Only(p) if p.available() => p,
        Choice::Only(_) => Path::Portable,
        Choice::Auto if Path::Avx2.available() => Path::Avx2,
        Choice::Auto => Path::Portable,
    }
}

/// Checks [`SIMD_VARIABLE`] before a command trains: a value it does not
/// accept, or a path this CPU cannot run, is an error whose message names
/// the variable (the commands report it as bad input, exit code 2).
/// Returns the path the process will use.
pub fn check_env() -> Result<Path, String> {
    let choice = choice_from_env()?;
    if let Choice::Only(p) = choice {
        if !p.available() {
            return Err(format!(
                "{SIMD_VARIABLE}={}: this CPU cannot run that path; use auto or off",
                p.name()
            ));
        }
    }
    Ok(resolve(choice))
}

/// The path this process uses, chosen on first use from [`SIMD_VARIABLE`]
/// (see [`resolve`]; a value it does not accept counts as `auto` here: the
/// commands refuse it before they train, with [`check_env`]).
pub fn path() -> Path {
    static PATH: OnceLock<Path> = OnceLock::new();
    *PATH.get_or_init(|| resolve(choice_from_env().unwrap_or(Choice::Auto)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_simd_variable_takes_its_values_in_any_case_and_nothing_else() {
        for v in ["", "auto", "AUTO", " Auto "] {
            assert_eq!(parse_choice(v), Ok(Choice::Auto), "{v:?}");
        }
        for v in ["off", "OFF", "Off", "portable", "PORTABLE"] {
            assert_eq!(parse_choice(v), Ok(Choice::Only(Path::Portable)), "{v:?}");
        }
        for v in ["avx2", "AVX2"] {
            assert_eq!(parse_choice(v), Ok(Choice::Only(Path::Avx2)), "{v:?}");
        }
        for v in ["0", "no", "false", "1", "on", "sse2", "avx512", "of f"] {
            let e = parse_choice(v).unwrap_err();
            assert!(e.contains(SIMD_VARIABLE) && e.contains(SIMD_VALUES), "{e}");
            assert!(e.contains(&format!("{v:?}")), "{e}");
        }
    }

    #[test]
    fn a_choice_resolves_to_a_path_this_cpu_runs() {
        assert_eq!(resolve(Choice::Only(Path::Portable)), Path::Portable);
        assert!(resolve(Choice::Auto).available());
        assert!(resolve(Choice::Only(Path::Avx2)).available());
        if Path::Avx2.available() {
            assert_eq!(resolve(Choice::Auto), Path::Avx2);
        }
    }
}
