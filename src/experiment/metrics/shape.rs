//! The shape metrics of a trial (docs/REFERENCE.md "Metrics CSV"): the peak
//! and peak-to-mean ratio of the tangential speed, the vibration of the end
//! point around its own low-pass-filtered path, and the co-contraction of
//! the antagonist pairs. Pure functions of the samples the `Recorder`
//! keeps; none allocates.

use nalgebra::Vector2;

use crate::sim::Tension;

/// Fraction of the peak speed above which the hand counts as moving
/// ([`peak_to_mean_speed`]).
pub const MOVING_FRACTION: f64 = 0.05;
/// Peak speed below which the hand never moved, m/s (0.1 cm/s): no
/// peak-to-mean ratio.
pub const STILL_PEAK: f64 = 0.001;
/// The trailing window the endpoint vibration is evaluated on, s.
pub const VIBRATION_WINDOW: f64 = 0.5;
/// Width of the centred moving average the vibration is measured against,
/// s: two periods of 5 Hz ([`endpoint_vibration`]).
pub const VIBRATION_AVERAGE: f64 = 0.4;

/// The largest of `speed` (0 for none).
pub fn peak_speed(speed: &[f64]) -> f64 {
    speed.iter().copied().fold(0.0, f64::max)
}

/// Rise and fall, m/s, a speed peak needs at the least (1 cm/s; see
/// [`SpeedPeaks`]).
pub const PEAK_MIN_RISE: f64 = 0.01;

/// The peaks of a tangential speed profile, as the indices of their
/// samples in order: rises of at least `h` from the last valley followed
/// by a fall of at least `h` (or the end of the trial), with `h` the larger
/// of [`PEAK_MIN_RISE`] and 10% of the [`peak_speed`]. A peak's index is
/// the first sample of its largest speed. The one definition of a speed
/// peak: [`speed_peaks`] counts them, [`oscillation`] starts after the
/// first.
#[derive(Clone, Debug)]
pub struct SpeedPeaks<'a> {
    speed: &'a [f64],
    h: f64,
    next: usize,
    valley: f64,
    /// The index and speed of the highest sample since the last valley,
    /// once the rise from it reached `h`.
    candidate: Option<(usize, f64)>,
}

impl<'a> SpeedPeaks<'a> {
    /// The peaks of `speed`, found as the iterator advances.
    pub fn new(speed: &'a [f64]) -> Self {
        Self {
            speed,
            h: (0.1 * peak_speed(speed)).max(PEAK_MIN_RISE),
            next: 0,
            valley: f64::INFINITY,
            candidate: None,
        }
    }
}

impl Iterator for SpeedPeaks<'_> {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        while let Some(&v) = self.speed.get(self.next) {
            let k = self.next;
            self.next += 1;
            match self.candidate {
                None if v < self.valley => self.valley = v,
                None if v - self.valley >= self.h => self.candidate = Some((k, v)),
                None => {}
                Some((_, c)) if v > c => self.candidate = Some((k, v)),
                Some((peak, c)) if c - v >= self.h => {
                    self.candidate = None;
                    self.valley = v;
                    return Some(peak);
                }
                Some(_) => {}
            }
        }
        self.candidate.take().map(|(peak, _)| peak)
    }
}

/// How many [`SpeedPeaks`] the speed profile has.
pub fn speed_peaks(speed: &[f64]) -> u32 {
    SpeedPeaks::new(speed).fold(0, |n, _| n + 1)
}

/// Peak over mean tangential speed of a movement sampled at a fixed rate
/// (docs/MODEL.md section 7).
///
/// The movement starts at the first sample whose speed is at least
/// [`MOVING_FRACTION`] of the trial's peak, moved back while the speed
/// keeps falling (to the onset, where the hand was at rest). It ends at
/// `entry`, the first sample with the hand in the goal, moved on while the
/// speed keeps falling (the deceleration the hand enters the goal in); a
/// hand that never enters the goal ends at the last sample at least
/// [`MOVING_FRACTION`] of the peak, moved on the same way. So vibration in
/// the goal after the arrival is not part of the movement. The mean is the
/// trapezoidal time average of the speed over the movement and the peak
/// its largest sample. A sampled minimum-jerk reach gives 1.875 (Flash &
/// Hogan 1985). `None` when the peak is below [`STILL_PEAK`].
pub fn peak_to_mean_speed(speed: &[f64], entry: Option<usize>) -> Option<f64> {
    let peak = peak_speed(speed);
    if peak < STILL_PEAK {
        return None;
    }
    let threshold = MOVING_FRACTION * peak;
    let mut first = speed.iter().position(|&v| v >= threshold)?;
    let mut last = match entry {
        Some(e) if e < speed.len() => e.max(first),
        _ => speed.iter().rposition(|&v| v >= threshold)?,
    };
    while first > 0 && speed[first - 1] < speed[first] {
        first -= 1;
    }
    while last + 1 < speed.len() && speed[last + 1] < speed[last] {
        last += 1;
    }
    if first == last {
        return Some(1.0);
    }
    let window = &speed[first..=last];
    let area: f64 = window.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
    Some(peak_speed(window) / (area / (last - first) as f64))
}

/// The movement time of a trial sampled every `dt` s (docs/MODEL.md section
/// 7): from the onset, the first sample whose speed reaches
/// [`MOVING_FRACTION`] of the trial's peak, to `entry`, the first sample
/// with the hand in the goal, in s. An onset after the entry (the hand
/// crept into the goal and sped up later) gives 0. `None` when the hand
/// never entered the goal.
pub fn movement_time(speed: &[f64], entry: Option<usize>, dt: f64) -> Option<f64> {
    let entry = entry.filter(|&e| e < speed.len())?;
    let threshold = MOVING_FRACTION * peak_speed(speed);
    let onset = speed[..=entry]
        .iter()
        .position(|&v| v >= threshold)
        .unwrap_or(entry);
    Some((entry - onset) as f64 * dt)
}

/// The signed perpendicular distance of the hand from the line from
/// `start` to `goal` at the sample of peak tangential speed (the first, if
/// several share it), in the units of `hand`; positive to the left of the
/// start-to-goal direction (docs/MODEL.md section 7). `hand[k]` and `speed[k]`
/// are the same sample; 0 for no samples.
pub fn lateral_error(
    start: &Vector2<f64>,
    goal: &Vector2<f64>,
    hand: &[Vector2<f64>],
    speed: &[f64],
) -> f64 {
    let mut peak = 0;
    for (k, &v) in speed.iter().enumerate() {
        if v > speed[peak] {
            peak = k;
        }
    }
    let Some(p) = hand.get(peak) else {
        return 0.0;
    };
    let axis = goal - start;
    let rel = p - start;
    (axis[0] * rel[1] - axis[1] * rel[0]) / axis.norm()
}

/// `Σ_pairs min(T_flexor, T_extensor)` over the three antagonist pairs
/// (shoulder, elbow, bi-articular: `T1/T2`, `T3/T4`, `T5/T6`), N.
pub fn cocontraction(tension: &Tension) -> f64 {
    tension[0].min(tension[1]) + tension[2].min(tension[3]) + tension[4].min(tension[5])
}

/// Samples in the vibration window at control step `dt`.
pub fn vibration_window_samples(dt: f64) -> usize {
    ((VIBRATION_WINDOW / dt).round() as usize).max(1)
}

/// Half-width, in samples, of the vibration's moving average at control
/// step `dt`.
pub fn vibration_half_width(dt: f64) -> usize {
    (0.5 * VIBRATION_AVERAGE / dt).round() as usize
}

/// The endpoint vibration of the hand path `hand` (sampled every `dt` from
/// the trial's start, where the hand is at rest), in the units of `hand`:
/// the RMS, over the last [`VIBRATION_WINDOW`] (`m = round(0.5/dt)`
/// samples, or all of a shorter trial), of the distance between the hand
/// and its low-pass-filtered path.
///
/// The filter is a centred moving average over [`VIBRATION_AVERAGE`]
/// (`2h + 1` samples, `h = round(0.2/dt)`). Its gain at frequency `f` is
/// `sinc(f W) = sin(π f W)/(π f W)`, so the fraction `1 - sinc(f W)` of an
/// oscillation stays in the residual: all of it at 2.5, 5, 7.5 and 10 Hz
/// (the gain's zeros), at least 77% from 2 Hz up (at most 122%, at 3.6 Hz),
/// under 20% below 1 Hz; a constant and a linear drift are reproduced
/// exactly, and its memory is finite: a reach that ended `h` samples before
/// the window does not count at all. Where the average reaches past the
/// trial, the path is continued: before the start by the start position
/// (the trial starts at rest), after the end by the least-squares line
/// through the last `2h + 1` samples (a drift or a rest goes on; no
/// oscillation is invented). The average's sum slides along the window
/// (O(window + average) per trial); sums in a fixed order, no allocation.
pub fn endpoint_vibration(hand: &[Vector2<f64>], dt: f64) -> f64 {
    let n = hand.len();
    if n == 0 {
        return 0.0;
    }
    let m = vibration_window_samples(dt).min(n);
    let h = vibration_half_width(dt);
    // Positions relative to the start (a still hand is exactly 0).
    let origin = hand[0];
    // The least-squares line `centre + slope (j - j_mean)` through the last
    // `fit` samples, `j` counted from the first of them.
    let fit = (2 * h + 1).min(n);
    let first_fit = n - fit;
    let j_mean = (fit - 1) as f64 / 2.0;
    let centre = hand[first_fit..]
        .iter()
        .fold(Vector2::zeros(), |s, x| s + (x - origin))
        / fit as f64;
    let (mut sxx, mut sxy) = (0.0, Vector2::zeros());
    for (j, x) in hand[first_fit..].iter().enumerate() {
        let d = j as f64 - j_mean;
        sxx += d * d;
        sxy += (x - origin - centre) * d;
    }
    let slope = if sxx > 0.0 {
        sxy / sxx
    } else {
        Vector2::zeros()
    };
    let at = |i: isize| -> Vector2<f64> {
        if i < 0 {
            Vector2::zeros()
        } else if (i as usize) < n {
            hand[i as usize] - origin
        } else {
            centre + slope * ((i as usize - first_fit) as f64 - j_mean)
        }
    };
    // The average's sum over `[i - h, i + h]`, slid along the window.
    let h = h as isize;
    let first = (n - m) as isize;
    let mut window = Vector2::zeros();
    for k in (first - h)..=(first + h) {
        window += at(k);
    }
    let width = (2 * h + 1) as f64;
    let mut sum = 0.0;
    for i in first..n as isize {
        if i > first {
            window += at(i + h) - at(i - h - 1);
        }
        sum += (at(i) - window / width).norm_squared();
    }
    (sum / m as f64).sqrt()
}

/// Time after the first speed peak at which the oscillation's window
/// starts, s ([`oscillation`]).
pub const OSCILLATION_AFTER_PEAK: f64 = 0.1;
/// Step of the frequency grid of the oscillation's periodogram, Hz.
pub const OSCILLATION_HZ_STEP: f64 = 0.1;

/// The oscillation of the hand about its final position (docs/MODEL.md
/// section 7), in the units of the path and in Hz.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Oscillation {
    /// RMS distance of the hand from its final position over the window.
    pub rms: f64,
    /// Dominant frequency of that distance signal, Hz (0: none).
    pub hz: f64,
}

/// The oscillation of the hand path `hand` (sampled every `dt`, `speed[k]`
/// the tangential speed of `hand[k]`) about its final position, the last
/// sample. The window runs from [`OSCILLATION_AFTER_PEAK`] after the first
/// of the [`SpeedPeaks`] (`round(0.1/dt)` samples later) to the last
/// sample; `distance` receives the distance signal `d_k = |x_k - x_end|`
/// over it (a buffer reused, allocated only when it is too small).
///
/// `rms` is `sqrt(mean d_k²)`; `hz` is the [`dominant_frequency`] of `d`.
/// Both are 0 for an empty window (no speed peak, or a trial that ends
/// before the window starts). The distance is unsigned: an oscillation
/// symmetric about the final point shows at twice its frequency.
pub fn oscillation(
    hand: &[Vector2<f64>],
    speed: &[f64],
    dt: f64,
    distance: &mut Vec<f64>,
) -> Oscillation {
    distance.clear();
    let (Some(peak), Some(end)) = (SpeedPeaks::new(speed).next(), hand.last()) else {
        return Oscillation::default();
    };
    let first = peak + (OSCILLATION_AFTER_PEAK / dt).round() as usize;
    if first >= hand.len() {
        return Oscillation::default();
    }
    distance.extend(hand[first..].iter().map(|x| (x - end).norm()));
    let squares: f64 = distance.iter().map(|d| d * d).sum();
    Oscillation {
        rms: (squares / distance.len() as f64).sqrt(),
        hz: dominant_frequency(distance, dt),
    }
}

/// The frequency, Hz, at which the periodogram `|Σ_k x_k e^{-2πi f k dt}|²`
/// of `signal` less its mean (`x_k`, sampled every `dt`) is largest on the
/// grid `f = 1/T + j·`[`OSCILLATION_HZ_STEP`] up to the Nyquist limit
/// `1/(2 dt)`, `T = n·dt` the signal's length (the lowest frequency with
/// one full cycle in it); the lowest such frequency on ties. Each value is
/// the sum itself, evaluated by Goertzel's recurrence (a fixed order of f64
/// operations, no FFT). 0 for a flat signal (every `x_k` zero) and for a
/// signal too short for one cycle below the Nyquist limit.
pub fn dominant_frequency(signal: &[f64], dt: f64) -> f64 {
    let n = signal.len();
    if n == 0 {
        return 0.0;
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let lowest = 1.0 / (n as f64 * dt);
    let nyquist = 0.5 / dt;
    let grid = |j: u32| lowest + f64::from(j) * OSCILLATION_HZ_STEP;
    let (mut best_hz, mut best_power) = (0.0, 0.0);
    let mut j = 0;
    while grid(j) <= nyquist {
        let block: [u32; LANES] = std::array::from_fn(|l| j + l as u32);
        let power = periodograms(signal, mean, block.map(|k| grid(k) * dt));
        for (k, p) in block.into_iter().zip(power) {
            if grid(k) <= nyquist && p > best_power {
                (best_hz, best_power) = (grid(k), p);
            }
        }
        j += LANES as u32;
    }
    best_hz
}

/// Frequencies [`periodograms`] evaluates in one pass over the signal.
const LANES: usize = 8;

/// [`periodogram`] at each of `cycles` in one pass over `signal` (its
/// independent recurrences side by side: the same operations, so the same
/// values, each lane as [`periodogram`] gives it).
fn periodograms(signal: &[f64], mean: f64, cycles: [f64; LANES]) -> [f64; LANES] {
    let coefficient = cycles.map(|c| 2.0 * (2.0 * std::f64::consts::PI * c).cos());
    let (mut s1, mut s2) = ([0.0; LANES], [0.0; LANES]);
    for &v in signal {
        let x = v - mean;
        for l in 0..LANES {
            let s = x + coefficient[l] * s1[l] - s2[l];
            (s2[l], s1[l]) = (s1[l], s);
        }
    }
    std::array::from_fn(|l| s1[l] * s1[l] + s2[l] * s2[l] - coefficient[l] * s1[l] * s2[l])
}

/// `|Σ_k (signal_k - mean) e^{-2πi c k}|²` at `c` cycles per sample, by
/// Goertzel's recurrence, one frequency at a time (the reference the
/// tests hold [`periodograms`] to).
#[cfg(test)]
pub fn periodogram(signal: &[f64], mean: f64, cycles: f64) -> f64 {
    let coefficient = 2.0 * (2.0 * std::f64::consts::PI * cycles).cos();
    let (mut s1, mut s2) = (0.0, 0.0);
    for &v in signal {
        let s = (v - mean) + coefficient * s1 - s2;
        (s2, s1) = (s1, s);
    }
    s1 * s1 + s2 * s2 - coefficient * s1 * s2
}

#[cfg(test)]
mod tests;
