//! Field checks shared by preset validation and the lab's knobs: each
//! names the field and quotes the bad value.

/// `Ok` when `ok`, else "`field` what, got value".
pub fn check(ok: bool, field: &str, what: &str, value: impl std::fmt::Debug) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("`{field}` {what}, got {value:?}"))
    }
}

/// A finite number > 0.
pub fn positive(field: &str, v: f64) -> Result<(), String> {
    check(
        v.is_finite() && v > 0.0,
        field,
        "must be a positive number",
        v,
    )
}

/// A finite number >= 0.
pub fn non_negative(field: &str, v: f64) -> Result<(), String> {
    check(v.is_finite() && v >= 0.0, field, "must be a number >= 0", v)
}

/// A finite number in `[lo, hi]`, the message saying so.
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    check(
        v.is_finite() && (lo..=hi).contains(&v),
        field,
        &format!("must be in [{lo}, {hi}]"),
        v,
    )
}

/// `true` when `x` is a whole multiple of `step` (to rounding error).
pub fn is_multiple(x: f64, step: f64) -> bool {
    let n = (x / step).round();
    (x - n * step).abs() <= 1e-9 * step.max(x.abs())
}
