//! Tests of the Fitts fit on numbers whose line is known.

use super::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn points_on_a_line_give_it_with_r2_one_and_a_zero_width_interval() {
    let points: Vec<(f64, f64)> = (0..6)
        .map(|k| {
            let x = 1.0 + k as f64;
            (x, 0.2 + 0.05 * x)
        })
        .collect();
    let f = fit_line(&points).unwrap();
    assert_eq!(f.n, 6);
    assert!(close(f.intercept, 0.2, 1e-12), "{f:?}");
    assert!(close(f.slope, 0.05, 1e-12), "{f:?}");
    assert!(close(f.r2, 1.0, 1e-12), "{f:?}");
    let (lo, hi) = f.slope_ci.unwrap();
    assert!(close(lo, 0.05, 1e-9) && close(hi, 0.05, 1e-9), "{f:?}");
}

/// y = 1 + 2x + e with residuals e = (+1, -1, -1, +1) at x = 0..3 (they
/// sum to 0 and are orthogonal to x, so the fit is exactly a = 1, b = 2):
/// SSE = 4, Sxx = 5, s² = 4/2 = 2, se(b) = sqrt(2/5), se(a) =
/// sqrt(2·(1/4 + 1.5²/5)); t(0.975, 2) = 4.302653; SST = Sxx·b² + SSE = 24.
#[test]
fn a_noisy_line_gives_the_textbook_intervals_and_r2() {
    let points = [(0.0, 2.0), (1.0, 2.0), (2.0, 4.0), (3.0, 8.0)];
    let f = fit_line(&points).unwrap();
    assert!(close(f.intercept, 1.0, 1e-12), "{f:?}");
    assert!(close(f.slope, 2.0, 1e-12), "{f:?}");
    assert!(close(f.r2, 1.0 - 4.0 / 24.0, 1e-12), "{f:?}");
    let t = 4.302_652_73;
    let se_b = (2.0f64 / 5.0).sqrt();
    let se_a = (2.0 * (0.25 + 2.25 / 5.0f64)).sqrt();
    let (lo, hi) = f.slope_ci.unwrap();
    assert!(
        close(lo, 2.0 - t * se_b, 1e-6) && close(hi, 2.0 + t * se_b, 1e-6),
        "{f:?}"
    );
    let (lo, hi) = f.intercept_ci.unwrap();
    assert!(
        close(lo, 1.0 - t * se_a, 1e-6) && close(hi, 1.0 + t * se_a, 1e-6),
        "{f:?}"
    );
    // Four points this far off the line: the slope's interval holds 0.
    assert!(f.slope_ci.unwrap().0 < 0.0);
}

#[test]
fn too_few_points_or_one_x_give_no_fit_and_two_no_interval() {
    assert_eq!(fit_line(&[]), None);
    assert_eq!(fit_line(&[(1.0, 1.0)]), None);
    assert_eq!(fit_line(&[(1.0, 1.0), (1.0, 2.0), (1.0, 3.0)]), None);
    let two = fit_line(&[(1.0, 1.0), (3.0, 2.0)]).unwrap();
    assert!(close(two.slope, 0.5, 1e-12));
    assert_eq!(two.slope_ci, None);
    assert_eq!(two.intercept_ci, None);
    // A flat line through equal y: slope 0, r² 1.
    let flat = fit_line(&[(1.0, 0.3), (2.0, 0.3), (3.0, 0.3)]).unwrap();
    assert_eq!(flat.slope, 0.0);
    assert_eq!(flat.r2, 1.0);
}

#[test]
fn the_index_of_difficulty_is_log2_of_2d_over_w() {
    // D = 10 cm, r = 0.5 cm: W = 1 cm, ID = log2(20).
    assert!(close(index_of_difficulty(10.0, 1.0), 20f64.log2(), 1e-12));
    assert_eq!(index_of_difficulty(8.0, 4.0), 2.0);
    assert_eq!(index_of_difficulty(30.0, 0.9375), 6.0);
}
