//! Statistics over the seeds of a condition: mean, sample standard
//! deviation and the 95% confidence interval of the mean (Student's t with
//! n - 1 degrees of freedom).

/// Mean, spread and 95% interval of some values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stat {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n - 1); 0 for one value.
    pub sd: f64,
    /// The 95% confidence interval of the mean; the mean itself when n = 1.
    pub lo: f64,
    pub hi: f64,
}

/// Per-seed values of one metric: `(seed, value)`.
pub type BySeed = [(u64, f64)];

/// The statistics of `values` over the seeds in `seeds`.
pub fn over_seeds(values: &BySeed, seeds: &[u64]) -> Option<Stat> {
    let v: Vec<f64> = values
        .iter()
        .filter(|(s, _)| seeds.contains(s))
        .map(|(_, v)| *v)
        .collect();
    Stat::of(&v)
}

/// `f(a) - f(b)` seed by seed, over the seeds both have (and, if given,
/// only those of `seeds`), in `a`'s order.
pub fn paired_by_seed(
    a: &BySeed,
    b: &BySeed,
    seeds: Option<&[u64]>,
    f: impl Fn(f64) -> f64,
) -> Option<Stat> {
    let d: Vec<f64> = a
        .iter()
        .filter(|(s, _)| seeds.is_none_or(|k| k.contains(s)))
        .filter_map(|(s, v)| b.iter().find(|(t, _)| t == s).map(|(_, c)| f(*v) - f(*c)))
        .collect();
    Stat::of(&d)
}

/// The seeds whose value is at least `threshold`.
pub fn seeds_at_least(values: &BySeed, threshold: f64) -> Vec<u64> {
    values
        .iter()
        .filter(|(_, v)| *v >= threshold)
        .map(|(s, _)| *s)
        .collect()
}

impl Stat {
    /// The statistics of `values` (`None` when there are none). Values are
    /// summed in the order given, so the result does not depend on where
    /// they were computed.
    pub fn of(values: &[f64]) -> Option<Stat> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        if n == 1 {
            return Some(Stat {
                n,
                mean,
                sd: 0.0,
                lo: mean,
                hi: mean,
            });
        }
        let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
        let sd = (ss / (n - 1) as f64).sqrt();
        let half = t_quantile_975((n - 1) as f64) * sd / (n as f64).sqrt();
        Some(Stat {
            n,
            mean,
            sd,
            lo: mean - half,
            hi: mean + half,
        })
    }

    /// `mean [lo, hi]` with `digits` decimals.
    pub fn show(&self, digits: usize) -> String {
        if self.n < 2 {
            return format!("{:.digits$} (n = 1)", self.mean);
        }
        format!(
            "{:.digits$} [{:.digits$}, {:.digits$}]",
            self.mean, self.lo, self.hi
        )
    }

    /// As [`show`](Self::show), in percent.
    pub fn show_pct(&self, digits: usize) -> String {
        let p = Stat {
            mean: 100.0 * self.mean,
            sd: 100.0 * self.sd,
            lo: 100.0 * self.lo,
            hi: 100.0 * self.hi,
            ..*self
        };
        if self.n < 2 {
            return format!("{:.digits$}% (n = 1)", p.mean);
        }
        format!(
            "{:.digits$}% [{:.digits$}, {:.digits$}]",
            p.mean, p.lo, p.hi
        )
    }

    /// `true` when the interval lies wholly above (below) zero.
    pub fn excludes_zero(&self) -> bool {
        self.n >= 2 && (self.lo > 0.0 || self.hi < 0.0)
    }
}

/// The 0.975 quantile of Student's t distribution with `df` degrees of
/// freedom (the half-width factor of a two-sided 95% interval), found by
/// bisection on the distribution function.
pub fn t_quantile_975(df: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1000.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if t_cdf(mid, df) < 0.975 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Student's t distribution function at `t >= 0`.
fn t_cdf(t: f64, df: f64) -> f64 {
    let x = df / (df + t * t);
    1.0 - 0.5 * incomplete_beta(0.5 * df, 0.5, x)
}

/// The regularised incomplete beta function I_x(a, b) (continued fraction,
/// Numerical Recipes 6.4).
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_fraction(b, a, 1.0 - x) / b
    }
}

fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_the_tables() {
        // Two-sided 95% critical values of Student's t.
        for (df, t) in [
            (1.0, 12.706),
            (2.0, 4.303),
            (4.0, 2.776),
            (9.0, 2.262),
            (19.0, 2.093),
            (29.0, 2.045),
            (120.0, 1.980),
            (1e6, 1.960),
        ] {
            let q = t_quantile_975(df);
            assert!((q - t).abs() < 1e-3, "df {df}: {q} against {t}");
        }
    }

    #[test]
    fn stats_of_hand_computed_values() {
        assert!(Stat::of(&[]).is_none());
        let one = Stat::of(&[2.5]).unwrap();
        assert_eq!(
            (one.n, one.mean, one.sd, one.lo, one.hi),
            (1, 2.5, 0.0, 2.5, 2.5)
        );
        assert!(!one.excludes_zero());
        // 1, 2, 3, 4, 5: mean 3, sd sqrt(2.5), half-width 2.776 sd / sqrt(5).
        let s = Stat::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(s.mean, 3.0);
        assert!((s.sd - 2.5_f64.sqrt()).abs() < 1e-12);
        let half = 2.776_445 * 2.5_f64.sqrt() / 5_f64.sqrt();
        assert!((s.hi - 3.0 - half).abs() < 1e-4 && (3.0 - s.lo - half).abs() < 1e-4);
        assert!(s.excludes_zero());
        assert!(!Stat::of(&[-1.0, 1.0, 0.5]).unwrap().excludes_zero());
        assert_eq!(s.show(1), "3.0 [1.0, 5.0]");
    }
}
