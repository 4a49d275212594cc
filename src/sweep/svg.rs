//! Hand-written SVG line charts: the figures of a sweep's report.

use std::fmt::Write;

mod legend;

use legend::{Drawn, Rect};

/// Line colours, one per series (seed), cycled: Tableau's ten, so that a
/// paper-scale reproduction's 10 seeds each have their own.
pub(crate) const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
    "#7f7f7f", "#bcbd22",
];

/// One line of a chart, with an optional band around it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// `(x, low, high)`: a shaded band in the line's colour (a 95% interval).
    pub band: Vec<(f64, f64, f64)>,
}

/// A circle in data coordinates (the goal), with an optional tag written
/// in it (a target's number). Circles of one label share a legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Circle {
    pub centre: (f64, f64),
    pub radius: f64,
    pub label: String,
    pub tag: Option<String>,
}

/// A cross in data coordinates (the start).
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    pub at: (f64, f64),
    pub label: String,
}

/// A line chart with labelled axes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub circles: Vec<Circle>,
    pub marks: Vec<Mark>,
    /// Same scale on both axes (a hand path in the plane).
    pub equal_aspect: bool,
    /// Include zero in the y range.
    pub y_from_zero: bool,
}

/// Width and height of one chart panel, px.
pub const PANEL: (f64, f64) = (640.0, 400.0);
const MARGIN_LEFT: f64 = 70.0;
const MARGIN_RIGHT: f64 = 20.0;
const MARGIN_TOP: f64 = 36.0;
const MARGIN_BOTTOM: f64 = 50.0;

pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Tick positions covering `[lo, hi]` at a 1-2-5 step.
pub(crate) fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 7.0)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

pub(crate) fn tick_label(v: f64) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Data range of the chart, padded, never empty.
pub(crate) fn range(values: impl Iterator<Item = f64>, from_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if from_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if hi - lo < 1e-9 {
        let pad = if hi.abs() > 1e-9 { 0.1 * hi.abs() } else { 1.0 };
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (if from_zero && lo >= 0.0 { lo } else { lo - pad }, hi + pad)
}

/// Where a chart's plot area is and what it shows: the panel's corner,
/// the plot area's top-left corner and size, px, and the data ranges.
#[derive(Clone, Copy)]
struct Frame {
    x0: f64,
    y0: f64,
    left: f64,
    top: f64,
    pw: f64,
    ph: f64,
    xlo: f64,
    xhi: f64,
    ylo: f64,
    yhi: f64,
}

impl Frame {
    /// The x pixel of data `x`.
    fn sx(&self, x: f64) -> f64 {
        self.left + (x - self.xlo) / (self.xhi - self.xlo) * self.pw
    }

    /// The plot area, px.
    fn plot(&self) -> Rect {
        Rect {
            x: self.left,
            y: self.top,
            w: self.pw,
            h: self.ph,
        }
    }

    /// The y pixel of data `y`.
    fn sy(&self, y: f64) -> f64 {
        self.top + self.ph - (y - self.ylo) / (self.yhi - self.ylo) * self.ph
    }
}

impl Chart {
    /// Draws the chart into `out` with its top-left corner at `(x0, y0)`.
    /// The legend takes the first corner of the plot area that covers no
    /// data, else a column to the right of a narrowed plot area.
    pub fn render_into(&self, out: &mut String, x0: f64, y0: f64) {
        let entries = self.legend_entries();
        let size = legend_size(&entries);
        let mut f = self.frame(x0, y0, 0.0);
        let corner = legend::free_corner(&f.plot(), size, 6.0, &self.drawn(&f));
        let place = corner.unwrap_or_else(|| {
            f = self.frame(x0, y0, size.0 + 12.0);
            Rect {
                x: f.left + f.pw + 8.0,
                y: f.top,
                w: size.0,
                h: size.1,
            }
        });
        self.axes(out, &f);
        let _ = writeln!(out, r##"<g clip-path="url(#clip{})">"##, clip_id(x0, y0));
        self.circles(out, &f);
        self.bands(out, &f);
        self.lines(out, &f);
        self.marks(out, &f);
        self.tags(out, &f);
        let _ = writeln!(out, "</g>");
        if !entries.is_empty() {
            legend(out, &entries, &place);
        }
    }

    /// The plot area of the panel at `(x0, y0)` and the data ranges: every
    /// point, band, circle and mark inside (one scale on both axes when
    /// `equal_aspect`), `reserve` px narrower than the panel allows.
    fn frame(&self, x0: f64, y0: f64, reserve: f64) -> Frame {
        let (w, h) = PANEL;
        let (pw, ph) = (
            w - MARGIN_LEFT - MARGIN_RIGHT - reserve,
            h - MARGIN_TOP - MARGIN_BOTTOM,
        );
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(
                self.circles
                    .iter()
                    .flat_map(|c| [c.centre.0 - c.radius, c.centre.0 + c.radius]),
            )
            .chain(self.marks.iter().map(|m| m.at.0));
        let ys = self
            .series
            .iter()
            .flat_map(|s| {
                s.points
                    .iter()
                    .map(|p| p.1)
                    .chain(s.band.iter().flat_map(|b| [b.1, b.2]))
            })
            .chain(
                self.circles
                    .iter()
                    .flat_map(|c| [c.centre.1 - c.radius, c.centre.1 + c.radius]),
            )
            .chain(self.marks.iter().map(|m| m.at.1));
        let (mut xlo, mut xhi) = range(xs, false);
        let (mut ylo, mut yhi) = range(ys, self.y_from_zero);
        if self.equal_aspect {
            // Widen the narrower range so one data unit is as long on both axes.
            let scale = (pw / (xhi - xlo)).min(ph / (yhi - ylo));
            let (cx, cy) = ((xlo + xhi) / 2.0, (ylo + yhi) / 2.0);
            (xlo, xhi) = (cx - pw / scale / 2.0, cx + pw / scale / 2.0);
            (ylo, yhi) = (cy - ph / scale / 2.0, cy + ph / scale / 2.0);
        }
        Frame {
            x0,
            y0,
            left: x0 + MARGIN_LEFT,
            top: y0 + MARGIN_TOP,
            pw,
            ph,
            xlo,
            xhi,
            ylo,
            yhi,
        }
    }

    /// The title, the plot area, the ticks and grid lines, the axis labels
    /// and the plot area's clip path.
    fn axes(&self, out: &mut String, f: &Frame) {
        let Frame {
            x0,
            y0,
            left,
            top,
            pw,
            ph,
            xlo,
            xhi,
            ylo,
            yhi,
        } = *f;
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-size="15" text-anchor="middle" font-weight="bold">{}</text>"##,
            left + pw / 2.0,
            y0 + 22.0,
            escape(&self.title)
        );
        let _ = writeln!(
            out,
            r##"<rect x="{left:.1}" y="{top:.1}" width="{pw:.1}" height="{ph:.1}" fill="white" stroke="#444"/>"##
        );
        for t in ticks(xlo, xhi) {
            let x = f.sx(t);
            let _ = writeln!(
                out,
                r##"<line x1="{x:.1}" y1="{top:.1}" x2="{x:.1}" y2="{:.1}" stroke="#e4e4e4"/><text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"##,
                top + ph,
                top + ph + 16.0,
                tick_label(t)
            );
        }
        for t in ticks(ylo, yhi) {
            let y = f.sy(t);
            let _ = writeln!(
                out,
                r##"<line x1="{left:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">{}</text>"##,
                left + pw,
                left - 6.0,
                y + 4.0,
                tick_label(t)
            );
        }
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{}</text>"##,
            left + pw / 2.0,
            top + ph + 38.0,
            escape(&self.x_label)
        );
        let (lx, ly) = (x0 + 18.0, top + ph / 2.0);
        let _ = writeln!(
            out,
            r##"<text x="{lx:.1}" y="{ly:.1}" font-size="13" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"##,
            escape(&self.y_label)
        );
        let _ = writeln!(
            out,
            r##"<clipPath id="clip{}"><rect x="{left:.1}" y="{top:.1}" width="{pw:.1}" height="{ph:.1}"/></clipPath>"##,
            clip_id(x0, y0)
        );
    }

    /// The circles (the goal).
    fn circles(&self, out: &mut String, f: &Frame) {
        let (xlo, xhi, pw) = (f.xlo, f.xhi, f.pw);
        for c in &self.circles {
            let r = c.radius / (xhi - xlo) * pw;
            let _ = writeln!(
                out,
                r##"<circle cx="{:.1}" cy="{:.1}" r="{r:.1}" fill="#ffe9a8" stroke="#b8860b" stroke-width="1.5"/>"##,
                f.sx(c.centre.0),
                f.sy(c.centre.1)
            );
        }
    }

    /// The circles' tags, over the lines (a white halo keeps them legible).
    fn tags(&self, out: &mut String, f: &Frame) {
        for c in &self.circles {
            if let Some(tag) = &c.tag {
                let _ = writeln!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" font-size="13" font-weight="bold" text-anchor="middle" fill="#8b6508" stroke="white" stroke-width="3" paint-order="stroke">{}</text>"##,
                    f.sx(c.centre.0),
                    f.sy(c.centre.1) + 4.5,
                    escape(tag)
                );
            }
        }
    }

    /// Each series' band, shaded in its colour (only finite corners).
    fn bands(&self, out: &mut String, f: &Frame) {
        for (i, s) in self.series.iter().enumerate() {
            let colour = PALETTE[i % PALETTE.len()];
            let band: Vec<&(f64, f64, f64)> = s
                .band
                .iter()
                .filter(|b| b.0.is_finite() && b.1.is_finite() && b.2.is_finite())
                .collect();
            if band.len() > 1 {
                let mut d = String::new();
                for (k, b) in band.iter().enumerate() {
                    let _ = write!(
                        d,
                        "{}{:.1},{:.1} ",
                        if k == 0 { "M" } else { "L" },
                        f.sx(b.0),
                        f.sy(b.2)
                    );
                }
                for b in band.iter().rev() {
                    let _ = write!(d, "L{:.1},{:.1} ", f.sx(b.0), f.sy(b.1));
                }
                let _ = writeln!(
                    out,
                    r##"<path d="{}Z" fill="{colour}" fill-opacity="0.18" stroke="none"/>"##,
                    d
                );
            }
        }
    }

    /// Each series' line, lifted over non-finite points.
    fn lines(&self, out: &mut String, f: &Frame) {
        for (i, s) in self.series.iter().enumerate() {
            let colour = PALETTE[i % PALETTE.len()];
            let mut d = String::new();
            let mut pen_down = false;
            for &(x, y) in &s.points {
                if !(x.is_finite() && y.is_finite()) {
                    pen_down = false;
                    continue;
                }
                let _ = write!(
                    d,
                    "{}{:.1},{:.1} ",
                    if pen_down { "L" } else { "M" },
                    f.sx(x),
                    f.sy(y)
                );
                pen_down = true;
            }
            if !d.is_empty() {
                let _ = writeln!(
                    out,
                    r##"<path d="{}" fill="none" stroke="{colour}" stroke-width="1.6"/>"##,
                    d.trim_end()
                );
            }
        }
    }

    /// The marks (the start), a cross each.
    fn marks(&self, out: &mut String, f: &Frame) {
        for m in &self.marks {
            let (x, y) = (f.sx(m.at.0), f.sy(m.at.1));
            let _ = writeln!(
                out,
                r##"<path d="M{:.1},{:.1} L{:.1},{:.1} M{:.1},{:.1} L{:.1},{:.1}" stroke="black" stroke-width="2"/>"##,
                x - 6.0,
                y - 6.0,
                x + 6.0,
                y + 6.0,
                x - 6.0,
                y + 6.0,
                x + 6.0,
                y - 6.0
            );
        }
    }

    /// The legend's entries: the series, then the circles and marks, each
    /// with its colour.
    fn legend_entries(&self) -> Vec<(String, &'static str)> {
        let mut entries: Vec<(String, &'static str)> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, s)| (s.label.clone(), PALETTE[i % PALETTE.len()]))
            .collect();
        let mut circle_labels: Vec<&str> = Vec::new();
        for c in &self.circles {
            if !circle_labels.contains(&c.label.as_str()) {
                circle_labels.push(&c.label);
                entries.push((c.label.clone(), "#b8860b"));
            }
        }
        entries.extend(
            self.marks
                .iter()
                .map(|m| (format!("× {}", m.label), "black")),
        );
        entries
    }

    /// What the chart draws inside `f`, in pixels (what the legend must
    /// not cover): the lines between non-finite points, the bands, the
    /// circles, the marks.
    fn drawn(&self, f: &Frame) -> Drawn {
        let px = |(x, y): (f64, f64)| (f.sx(x), f.sy(y));
        let mut drawn = Drawn::default();
        for s in &self.series {
            for run in s.points.split(|p| !(p.0.is_finite() && p.1.is_finite())) {
                drawn.lines.push(run.iter().copied().map(px).collect());
            }
            let band: Vec<_> = s
                .band
                .iter()
                .filter(|b| b.0.is_finite() && b.1.is_finite() && b.2.is_finite())
                .collect();
            if band.len() > 1 {
                let upper = band.iter().map(|b| px((b.0, b.2)));
                let lower = band.iter().rev().map(|b| px((b.0, b.1)));
                drawn.areas.push(upper.chain(lower).collect());
            }
        }
        for c in &self.circles {
            let r = c.radius / (f.xhi - f.xlo) * f.pw;
            drawn.discs.push((px(c.centre), r));
        }
        for m in &self.marks {
            drawn.discs.push((px(m.at), 6.0 * std::f64::consts::SQRT_2));
        }
        drawn
    }
}

/// The legend box's size for `entries`: wide enough for the longest label
/// (about 7 px a character of 12 px sans-serif), at least 144 px; 16 px a
/// row.
fn legend_size(entries: &[(String, &str)]) -> (f64, f64) {
    let longest = entries
        .iter()
        .map(|(l, _)| l.chars().count())
        .max()
        .unwrap_or(0);
    let width = (30.0 + 7.0 * longest as f64).max(144.0);
    (width, 16.0 * entries.len() as f64 + 4.0)
}

/// Draws the legend's box at `at` and its entries in it.
fn legend(out: &mut String, entries: &[(String, &str)], at: &Rect) {
    let _ = writeln!(
        out,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="white" fill-opacity="0.8" stroke="#ccc"/>"##,
        at.x, at.y, at.w, at.h
    );
    for (k, (label, colour)) in entries.iter().enumerate() {
        let y = at.y + 11.0 + 16.0 * k as f64;
        let x = at.x + 6.0;
        let _ = writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="3"/><text x="{:.1}" y="{y:.1}" font-size="12">{}</text>"##,
            y - 4.0,
            x + 18.0,
            y - 4.0,
            x + 24.0,
            escape(label)
        );
    }
}

fn clip_id(x0: f64, y0: f64) -> String {
    format!("{}_{}", x0 as i64, y0 as i64)
}

/// An SVG document with the charts stacked vertically.
pub fn document(charts: &[Chart]) -> String {
    let (w, h) = PANEL;
    let total = h * charts.len().max(1) as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{total:.0}" viewBox="0 0 {w:.0} {total:.0}" font-family="sans-serif">"##
    );
    let _ = writeln!(
        out,
        r##"<rect width="{w:.0}" height="{total:.0}" fill="white"/>"##
    );
    for (i, c) in charts.iter().enumerate() {
        c.render_into(&mut out, 0.0, h * i as f64);
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests;
