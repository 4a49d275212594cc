//! The Fitts figure (`figures/fitts.svg`): movement time against the index
//! of difficulty, one panel per measure (last 1,000 trials, greedy), each
//! run a dot and each group's fitted line in the group's colour, the
//! legend to the right of the plot area, outside the data.

use std::fmt::Write;

use super::{Fitts, MEASURES};
use crate::sweep::svg::{escape, range, tick_label, ticks, PALETTE};

/// Width and height of the plot area, and the margins around it, px.
const PLOT: (f64, f64) = (520.0, 300.0);
const LEFT: f64 = 70.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 50.0;
/// The legend's column right of the plot area, px: at the least.
const LEGEND: f64 = 320.0;

/// The SVG document of the figure.
pub fn figure(f: &Fitts) -> String {
    let panel_h = TOP + PLOT.1 + BOTTOM;
    // Wide enough for the longest legend line (about 6.5 px a character
    // at 12 px).
    let longest = f
        .groups
        .iter()
        .map(|g| g.label.chars().count() + 36)
        .max()
        .unwrap_or(0);
    let width = LEFT + PLOT.0 + 20.0 + LEGEND.max(20.0 + 6.5 * longest as f64);
    let height = panel_h * MEASURES.len() as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"##
    );
    let _ = writeln!(
        out,
        r##"<rect width="{width:.0}" height="{height:.0}" fill="white"/>"##
    );
    for (m, (_, measure)) in MEASURES.iter().enumerate() {
        panel(&mut out, f, m, measure, panel_h * m as f64);
    }
    out.push_str("</svg>\n");
    out
}

/// Where a panel's plot area is and the data ranges it shows.
struct Frame {
    left: f64,
    top: f64,
    xlo: f64,
    xhi: f64,
    ylo: f64,
    yhi: f64,
}

impl Frame {
    fn sx(&self, x: f64) -> f64 {
        self.left + (x - self.xlo) / (self.xhi - self.xlo) * PLOT.0
    }
    fn sy(&self, y: f64) -> f64 {
        self.top + PLOT.1 - (y - self.ylo) / (self.yhi - self.ylo) * PLOT.1
    }
}

/// One measure's panel with its top at `y0`.
fn panel(out: &mut String, f: &Fitts, m: usize, measure: &str, y0: f64) {
    let xs = f
        .groups
        .iter()
        .flat_map(|g| g.points[m].iter().map(|p| p.0));
    let ys = f
        .groups
        .iter()
        .flat_map(|g| g.points[m].iter().map(|p| p.1));
    let (xlo, xhi) = range(xs, false);
    let (ylo, yhi) = range(ys, true);
    let fr = Frame {
        left: LEFT,
        top: y0 + TOP,
        xlo,
        xhi,
        ylo,
        yhi,
    };
    let (left, top) = (fr.left, fr.top);
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" font-size="15" text-anchor="middle" font-weight="bold">movement time against the index of difficulty ({})</text>"##,
        left + PLOT.0 / 2.0,
        y0 + 24.0,
        escape(measure)
    );
    axes(out, &fr);
    let _ = writeln!(
        out,
        r##"<clipPath id="fitts{m}"><rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}"/></clipPath>"##,
        PLOT.0, PLOT.1
    );
    for (k, group) in f.groups.iter().enumerate() {
        series(out, &fr, m, k, group);
    }
}

/// The plot area, its ticks and grid lines, and the axis labels.
fn axes(out: &mut String, fr: &Frame) {
    let (left, top) = (fr.left, fr.top);
    let (xlo, xhi) = (fr.xlo, fr.xhi);
    let sx = |x: f64| fr.sx(x);
    let sy = |y: f64| fr.sy(y);
    let (ylo, yhi) = (fr.ylo, fr.yhi);
    let _ = writeln!(
        out,
        r##"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="white" stroke="#444"/>"##,
        PLOT.0, PLOT.1
    );
    for t in ticks(xlo, xhi) {
        let _ = writeln!(
            out,
            r##"<line x1="{0:.1}" y1="{top:.1}" x2="{0:.1}" y2="{1:.1}" stroke="#eee"/><text x="{0:.1}" y="{2:.1}" font-size="11" text-anchor="middle">{3}</text>"##,
            sx(t),
            top + PLOT.1,
            top + PLOT.1 + 16.0,
            tick_label(t)
        );
    }
    for t in ticks(ylo, yhi) {
        let _ = writeln!(
            out,
            r##"<line x1="{left:.1}" y1="{0:.1}" x2="{1:.1}" y2="{0:.1}" stroke="#eee"/><text x="{2:.1}" y="{3:.1}" font-size="11" text-anchor="end">{4}</text>"##,
            sy(t),
            left + PLOT.0,
            left - 6.0,
            sy(t) + 4.0,
            tick_label(t)
        );
    }
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">index of difficulty log2(2D/W) (bits)</text>"##,
        left + PLOT.0 / 2.0,
        top + PLOT.1 + 38.0
    );
    let _ = writeln!(
        out,
        r##"<text x="16" y="{0:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 16 {0:.1})">movement time (s)</text>"##,
        top + PLOT.1 / 2.0
    );
}

/// Group `k`'s dots and fitted line of measure `m` (clipped to the plot
/// area), and its legend line.
fn series(out: &mut String, fr: &Frame, m: usize, k: usize, group: &super::Group) {
    let (left, top) = (fr.left, fr.top);
    let (xlo, xhi) = (fr.xlo, fr.xhi);
    let sx = |x: f64| fr.sx(x);
    let sy = |y: f64| fr.sy(y);
    let colour = PALETTE[k % PALETTE.len()];
    let _ = writeln!(out, r##"<g clip-path="url(#fitts{m})">"##);
    for &(x, y) in group.points[m].iter().filter(|p| p.1.is_finite()) {
        let _ = writeln!(
            out,
            r##"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{colour}" fill-opacity="0.6"/>"##,
            sx(x),
            sy(y)
        );
    }
    let line = group.fits[m];
    if let Some(fit) = line {
        let (a, b) = (fit.intercept, fit.slope);
        let _ = writeln!(
            out,
            r##"<path d="M{:.1},{:.1} L{:.1},{:.1}" stroke="{colour}" stroke-width="2"/>"##,
            sx(xlo),
            sy(a + b * xlo),
            sx(xhi),
            sy(a + b * xhi)
        );
    }
    out.push_str("</g>\n");
    let text = match line {
        Some(fit) => format!(
            "{}: b = {:.3} s/bit, r² = {:.2}",
            group.label, fit.slope, fit.r2
        ),
        None => format!("{}: no fit", group.label),
    };
    let (lx, ly) = (left + PLOT.0 + 20.0, top + 12.0 + 18.0 * k as f64);
    let _ = writeln!(
        out,
        r##"<circle cx="{:.1}" cy="{:.1}" r="4" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-size="12">{}</text>"##,
        lx + 4.0,
        ly - 4.0,
        lx + 14.0,
        ly,
        escape(&text)
    );
}
