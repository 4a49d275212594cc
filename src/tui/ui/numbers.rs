//! Numbers fitted to the screen: a short format, series resampled to a
//! width, and their finite range.

/// Short number: 3 significant digits, no exponent for ordinary sizes.
pub(super) fn num(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".to_string();
    }
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// `values` stretched or averaged to `width` points.
pub(super) fn resample(values: &[f64], width: usize) -> Vec<f64> {
    if values.is_empty() || width == 0 {
        return Vec::new();
    }
    if values.len() <= width {
        return (0..width)
            .map(|i| values[i * values.len() / width])
            .collect();
    }
    (0..width)
        .map(|i| {
            let a = i * values.len() / width;
            let b = ((i + 1) * values.len() / width).max(a + 1);
            let part: Vec<f64> = values[a..b]
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            if part.is_empty() {
                f64::NAN
            } else {
                part.iter().sum::<f64>() / part.len() as f64
            }
        })
        .collect()
}

/// Finite min and max of `values`.
pub(super) fn range(values: &[f64]) -> Option<(f64, f64)> {
    values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}
