//! Where a chart's legend goes: in a corner of the plot area that covers no
//! data (no line, band, circle or mark passes under it), else outside the
//! plot, to its right (the plot area narrowed to make room).

/// A rectangle in pixels: left, top, width, height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl Rect {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x && x <= self.x + self.w && y >= self.y && y <= self.y + self.h
    }

    /// Whether the segment `a`-`b` passes through the rectangle
    /// (Liang-Barsky clipping).
    pub fn meets_segment(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, a.0 - self.x),
            (dx, self.x + self.w - a.0),
            (-dy, a.1 - self.y),
            (dy, self.y + self.h - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }

    /// Whether the disc of `radius` around `centre` overlaps the rectangle.
    pub fn meets_disc(&self, centre: (f64, f64), radius: f64) -> bool {
        let nx = centre.0.clamp(self.x, self.x + self.w);
        let ny = centre.1.clamp(self.y, self.y + self.h);
        (nx - centre.0).hypot(ny - centre.1) <= radius
    }
}

/// What a chart draws, in pixels: the obstacles a legend must not cover.
#[derive(Clone, Debug, Default)]
pub struct Drawn {
    /// Polylines (each series' line; a band's outline).
    pub lines: Vec<Vec<(f64, f64)>>,
    /// Closed polygons (bands), covered inside as well.
    pub areas: Vec<Vec<(f64, f64)>>,
    /// Discs: centre and radius (circles; marks as their half-diagonal).
    pub discs: Vec<((f64, f64), f64)>,
}

impl Drawn {
    /// Whether `r` covers anything drawn.
    pub fn covered_by(&self, r: &Rect) -> bool {
        let meets_line = |line: &Vec<(f64, f64)>| {
            line.iter().any(|&p| r.contains(p))
                || line.windows(2).any(|w| r.meets_segment(w[0], w[1]))
        };
        self.lines.iter().any(meets_line)
            || self.areas.iter().any(|a| {
                meets_line(a)
                    || a.last()
                        .zip(a.first())
                        .is_some_and(|(&p, &q)| r.meets_segment(p, q))
                    || inside(a, (r.x + r.w / 2.0, r.y + r.h / 2.0))
            })
            || self.discs.iter().any(|&(c, rad)| r.meets_disc(c, rad))
    }
}

/// Whether `p` is inside the polygon `poly` (even-odd rule).
fn inside(poly: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut odd = false;
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) / (b.1 - a.1) * (b.0 - a.0) {
            odd = !odd;
        }
    }
    odd
}

/// The legend's box of `size` in the first corner of `plot` (top right,
/// top left, bottom right, bottom left, each `inset` px in) that covers
/// nothing drawn; `None` when every corner would.
pub fn free_corner(plot: &Rect, size: (f64, f64), inset: f64, drawn: &Drawn) -> Option<Rect> {
    let (w, h) = size;
    let (l, r) = (plot.x + inset, plot.x + plot.w - w - inset);
    let (t, b) = (plot.y + inset, plot.y + plot.h - h - inset);
    [(r, t), (l, t), (r, b), (l, b)]
        .into_iter()
        .map(|(x, y)| Rect { x, y, w, h })
        .find(|rect| !drawn.covered_by(rect))
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Rect = Rect {
        x: 10.0,
        y: 10.0,
        w: 20.0,
        h: 10.0,
    };

    #[test]
    fn segments_meet_a_rectangle_only_when_they_cross_it() {
        assert!(
            R.meets_segment((0.0, 15.0), (40.0, 15.0)),
            "straight through"
        );
        assert!(R.meets_segment((15.0, 12.0), (16.0, 13.0)), "inside");
        assert!(!R.meets_segment((0.0, 0.0), (40.0, 5.0)), "above");
        assert!(!R.meets_segment((0.0, 0.0), (9.0, 30.0)), "to the left");
        assert!(R.meets_segment((0.0, 30.0), (40.0, 0.0)), "diagonal across");
    }

    #[test]
    fn discs_and_bands_count_as_covered() {
        assert!(R.meets_disc((35.0, 15.0), 6.0));
        assert!(!R.meets_disc((40.0, 15.0), 6.0));
        let band = vec![(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)];
        let drawn = Drawn {
            areas: vec![band],
            ..Drawn::default()
        };
        assert!(drawn.covered_by(&R), "a rectangle inside a band is covered");
    }

    #[test]
    fn the_first_free_corner_is_taken_and_none_when_all_are_covered() {
        let plot = Rect {
            x: 0.0,
            y: 0.0,
            w: 100.0,
            h: 100.0,
        };
        // A line along the top: the bottom right corner is the first free one.
        let top = Drawn {
            lines: vec![vec![(0.0, 5.0), (100.0, 5.0)]],
            ..Drawn::default()
        };
        let r = free_corner(&plot, (30.0, 20.0), 3.0, &top).unwrap();
        assert_eq!((r.x, r.y), (67.0, 77.0));
        // Both diagonals cover every corner.
        let cross = Drawn {
            lines: vec![
                vec![(0.0, 0.0), (100.0, 100.0)],
                vec![(0.0, 100.0), (100.0, 0.0)],
            ],
            ..Drawn::default()
        };
        assert_eq!(free_corner(&plot, (30.0, 20.0), 3.0, &cross), None);
    }
}
