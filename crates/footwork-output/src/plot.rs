//! Plots as hand-written SVG (line charts, top-down maps, polar charts), rasterized to PNG
//! with resvg and the DejaVu Sans font embedded in the binary, so no system library or font
//! is needed.

use std::fmt::Write as _;

/// Colours of successive series (colour-blind safe, Okabe-Ito).
pub const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442",
];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A polyline.
    Line,
    /// A dashed polyline.
    Dashed,
    /// A dot at each point, no line.
    Dots,
}

/// One data series of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y) in data units; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Stroke or fill colour (CSS).
    pub color: String,
    /// How it is drawn.
    pub style: SeriesStyle,
}

impl Series {
    /// A line series in colour `index` of the palette.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, index: usize) -> Self {
        Self {
            label: label.into(),
            points,
            color: PALETTE[index % PALETTE.len()].to_string(),
            style: SeriesStyle::Line,
        }
    }

    /// The same series drawn with another style.
    pub fn styled(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }
}

/// An x-y chart with axes, ticks, labels and a legend.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis, with its unit.
    pub x_label: String,
    /// Label of the vertical axis, with its unit.
    pub y_label: String,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Same scale on both axes (maps).
    pub equal_aspect: bool,
    /// Values grow to the left (a top view with +Z up on the page has +X on the left).
    pub x_reversed: bool,
    /// Width and height of the image, px.
    pub size_px: (f64, f64),
}

impl Chart {
    /// A chart of 720 x 400 px.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            equal_aspect: false,
            x_reversed: false,
            size_px: (720.0, 400.0),
        }
    }

    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = self.size_px;
        let (left, right, top, bottom) = (70.0, 20.0, 40.0, 55.0);
        let (pw, ph) = (w - left - right, h - top - bottom);
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if x1 - x0 < 1e-9 {
            x0 -= 0.5;
            x1 += 0.5;
        }
        if y1 - y0 < 1e-9 {
            y0 -= 0.5;
            y1 += 0.5;
        }
        // A little headroom on y; on maps on x too, so dots at the edge are not cut.
        let pad = 0.05 * (y1 - y0);
        y0 -= pad;
        y1 += pad;
        if self.equal_aspect {
            let pad = 0.05 * (x1 - x0);
            x0 -= pad;
            x1 += pad;
        }
        if self.equal_aspect {
            let sx = (x1 - x0) / pw;
            let sy = (y1 - y0) / ph;
            let s = sx.max(sy);
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            x0 = cx - 0.5 * s * pw;
            x1 = cx + 0.5 * s * pw;
            y0 = cy - 0.5 * s * ph;
            y1 = cy + 0.5 * s * ph;
        }
        let xs = ticks(x0, x1, 8);
        let ys = ticks(y0, y1, 6);
        let reversed = self.x_reversed;
        let px = |x: f64| {
            let f = (x - x0) / (x1 - x0);
            left + if reversed { 1.0 - f } else { f } * pw
        };
        let py = |y: f64| top + ph - (y - y0) / (y1 - y0) * ph;
        // Legend: inside the plot in the first corner (top right, top left, bottom right,
        // bottom left) that no data crosses; below the axis label, outside, if every corner
        // has data (the image grows by the legend's height).
        let labelled: Vec<&Series> = self.series.iter().filter(|s| !s.label.is_empty()).collect();
        let lw = 12.0
            + 7.0
                * labelled
                    .iter()
                    .map(|s| s.label.chars().count())
                    .max()
                    .unwrap_or(0) as f64
            + 30.0;
        let lh = 8.0 + 18.0 * labelled.len() as f64;
        let corners = [
            (left + pw - lw - 8.0, top + 8.0),
            (left + 8.0, top + 8.0),
            (left + pw - lw - 8.0, top + ph - lh - 8.0),
            (left + 8.0, top + ph - lh - 8.0),
        ];
        let fits = lw + 16.0 <= pw && lh + 16.0 <= ph;
        let inside = corners.iter().copied().find(|&(lx, ly)| {
            fits && !self.series.iter().any(|series| {
                let pts: Vec<(f64, f64)> = series
                    .points
                    .iter()
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|&(x, y)| (px(x), py(y)))
                    .collect();
                let rect = (lx - 4.0, ly - 4.0, lx + lw + 4.0, ly + lh + 4.0);
                match series.style {
                    SeriesStyle::Dots => pts.iter().any(|&p| point_in_rect(p, rect, 4.0)),
                    SeriesStyle::Line | SeriesStyle::Dashed => {
                        pts.iter().any(|&p| point_in_rect(p, rect, 1.0))
                            || pts.windows(2).any(|w| segment_hits_rect(w[0], w[1], rect))
                    }
                }
            })
        });
        let (legend_xy, h) = match inside {
            _ if labelled.is_empty() => ((0.0, 0.0), h),
            Some(xy) => (xy, h),
            None => ((left, h - 4.0), h + lh + 8.0),
        };
        let label_y = top + ph + 41.0;
        let mut s = svg_header(w, h);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="24" font-size="16" text-anchor="middle" font-weight="bold">{}</text>"#,
            w / 2.0,
            esc(&self.title)
        );
        let _ = writeln!(
            s,
            r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="#fbfbfb" stroke="#444"/>"##
        );
        for &t in &xs {
            let x = px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="#e3e3e3"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"##,
                top + ph,
                top + ph + 16.0,
                fmt_tick(t)
            );
        }
        for &t in &ys {
            let y = py(t);
            let _ = writeln!(
                s,
                r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e3e3e3"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"##,
                left + pw,
                left - 6.0,
                y + 4.0,
                fmt_tick(t)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{}</text>"#,
            left + pw / 2.0,
            label_y,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="16" y="{:.1}" font-size="13" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
            top + ph / 2.0,
            top + ph / 2.0,
            esc(&self.y_label)
        );
        let _ = writeln!(
            s,
            r#"<clipPath id="plot"><rect x="{left}" y="{top}" width="{pw}" height="{ph}"/></clipPath><g clip-path="url(#plot)">"#
        );
        for series in &self.series {
            match series.style {
                SeriesStyle::Dots => {
                    for &(x, y) in series
                        .points
                        .iter()
                        .filter(|(x, y)| x.is_finite() && y.is_finite())
                    {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{}" fill-opacity="0.8"/>"#,
                            px(x),
                            py(y),
                            series.color
                        );
                    }
                }
                SeriesStyle::Line | SeriesStyle::Dashed => {
                    let dash = if series.style == SeriesStyle::Dashed {
                        r#" stroke-dasharray="6 4""#
                    } else {
                        ""
                    };
                    for run in series
                        .points
                        .split(|(x, y)| !x.is_finite() || !y.is_finite())
                    {
                        if run.is_empty() {
                            continue;
                        }
                        let mut d = String::with_capacity(run.len() * 14);
                        for (i, &(x, y)) in run.iter().enumerate() {
                            let _ = write!(
                                d,
                                "{}{:.1},{:.1} ",
                                if i == 0 { "M" } else { "L" },
                                px(x),
                                py(y)
                            );
                        }
                        let _ = writeln!(
                            s,
                            r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.8"{dash}/>"#,
                            series.color
                        );
                    }
                }
            }
        }
        s.push_str("</g>\n");
        if !labelled.is_empty() {
            let (lx, ly) = legend_xy;
            let _ = writeln!(
                s,
                r##"<rect x="{lx:.1}" y="{ly:.1}" width="{lw:.1}" height="{lh:.1}" fill="#ffffff" fill-opacity="0.85" stroke="#999"/>"##
            );
            for (i, series) in labelled.iter().enumerate() {
                let y = ly + 16.0 + 18.0 * i as f64;
                match series.style {
                    SeriesStyle::Dots => {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{:.1}" cy="{:.1}" r="4" fill="{}"/>"#,
                            lx + 18.0,
                            y - 4.0,
                            series.color
                        );
                    }
                    _ => {
                        let dash = if series.style == SeriesStyle::Dashed {
                            r#" stroke-dasharray="6 4""#
                        } else {
                            ""
                        };
                        let _ = writeln!(
                            s,
                            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="2.5"{dash}/>"#,
                            lx + 8.0,
                            y - 4.0,
                            lx + 30.0,
                            y - 4.0,
                            series.color
                        );
                    }
                }
                let _ = writeln!(
                    s,
                    r#"<text x="{:.1}" y="{y:.1}" font-size="12">{}</text>"#,
                    lx + 36.0,
                    esc(&series.label)
                );
            }
        }
        s.push_str("</svg>\n");
        s
    }
}

/// A polar chart: one closed curve per series of (angle rad, radius) points, seen from above.
/// Angle 0 points up (the character's forward, +Z) and angles grow counter-clockwise toward
/// +X (its left, which is on the left of the page seen from above).
pub fn polar_svg(title: &str, radius_label: &str, series: &[Series]) -> String {
    let (w, h) = (680.0, 640.0);
    let (cx, cy, r_px) = (w / 2.0, h / 2.0 + 10.0, 230.0);
    let r_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|r| r.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let rings = ticks(0.0, r_max, 5);
    let r_top = rings.last().copied().unwrap_or(r_max).max(r_max);
    // Seen from above with forward up, +X (the character's left) is on the left of the page.
    let to_xy = |a: f64, r: f64| {
        (
            cx - r / r_top * r_px * a.sin(),
            cy - r / r_top * r_px * a.cos(),
        )
    };
    let mut s = svg_header(w, h);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" font-size="16" text-anchor="middle" font-weight="bold">{}</text>"#,
        w / 2.0,
        esc(title)
    );
    for &t in rings.iter().filter(|t| **t > 0.0) {
        let rr = t / r_top * r_px;
        let _ = writeln!(
            s,
            r##"<circle cx="{cx}" cy="{cy}" r="{rr:.1}" fill="none" stroke="#ddd"/><text x="{:.1}" y="{:.1}" font-size="11" fill="#666">{}</text>"##,
            cx + 4.0,
            cy - rr - 3.0,
            fmt_tick(t)
        );
    }
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        let (x, y) = to_xy(a, r_top);
        let (lx, ly) = to_xy(a, r_top * 1.14);
        let name = [
            "forward",
            "45",
            "left (+X)",
            "135",
            "backward",
            "225",
            "right (-X)",
            "315",
        ][k];
        let _ = writeln!(
            s,
            r##"<line x1="{cx}" y1="{cy}" x2="{x:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{lx:.1}" y="{:.1}" font-size="12" text-anchor="middle">{name}</text>"##,
            ly + 4.0
        );
    }
    for sr in series {
        let mut d = String::new();
        for (i, &(a, r)) in sr.points.iter().enumerate() {
            let (x, y) = to_xy(a, r.max(0.0));
            let _ = write!(d, "{}{x:.1},{y:.1} ", if i == 0 { "M" } else { "L" });
        }
        if !sr.points.is_empty() {
            d.push('Z');
        }
        let _ = writeln!(
            s,
            r#"<path d="{d}" fill="{}" fill-opacity="0.12" stroke="{}" stroke-width="2"/>"#,
            sr.color, sr.color
        );
        for &(a, r) in &sr.points {
            let (x, y) = to_xy(a, r.max(0.0));
            let _ = writeln!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="3.5" fill="{}"/>"#,
                sr.color
            );
        }
    }
    for (i, sr) in series.iter().enumerate() {
        let y = h - 40.0 + 18.0 * i as f64 - 18.0 * (series.len() as f64 - 1.0);
        let _ = writeln!(
            s,
            r#"<rect x="20" y="{:.1}" width="14" height="10" fill="{}"/><text x="40" y="{y:.1}" font-size="12">{}</text>"#,
            y - 9.0,
            sr.color,
            esc(&sr.label)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">radius: {}</text>"#,
        w - 20.0,
        h - 22.0,
        esc(radius_label)
    );
    s.push_str("</svg>\n");
    s
}

/// Whether pixel point `p` is within `pad` of the rectangle `(x0, y0, x1, y1)`.
fn point_in_rect(p: (f64, f64), r: (f64, f64, f64, f64), pad: f64) -> bool {
    p.0 >= r.0 - pad && p.0 <= r.2 + pad && p.1 >= r.1 - pad && p.1 <= r.3 + pad
}

/// Whether the segment `a`-`b` crosses the rectangle `(x0, y0, x1, y1)` (Liang-Barsky).
fn segment_hits_rect(a: (f64, f64), b: (f64, f64), r: (f64, f64, f64, f64)) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.0),
        (dx, r.2 - a.0),
        (-dy, a.1 - r.1),
        (dy, r.3 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

fn svg_header(w: f64, h: f64) -> String {
    format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, sans-serif">
<rect width="100%" height="100%" fill="#ffffff"/>
"##
    )
}

/// Escapes text for SVG and HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// "Nice" tick values covering [lo, hi] with about `n` ticks.
fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = (hi - lo).abs().max(1e-12);
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    (0..50)
        .map(|k| first + k as f64 * step)
        .take_while(|t| *t <= hi + 1e-9 * span)
        .map(|t| if t.abs() < 1e-9 * span { 0.0 } else { t })
        .collect()
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Rasterizes an SVG document to PNG bytes with the embedded DejaVu Sans font.
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let mut options = usvg::Options {
        font_family: "DejaVu Sans".to_string(),
        ..usvg::Options::default()
    };
    options
        .fontdb_mut()
        .load_font_data(dejavu::sans::regular().to_vec());
    options
        .fontdb_mut()
        .load_font_data(dejavu::sans::bold().to_vec());
    let tree =
        usvg::Tree::from_str(svg, &options).map_err(|e| format!("SVG not understood: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("cannot allocate a {}x{} image", size.width(), size.height()))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
        .encode_png()
        .map_err(|e| format!("PNG encoding failed: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let t = ticks(0.0, 1.0, 5);
        assert_eq!(t.len(), 6);
        assert!(t
            .iter()
            .zip([0.0, 0.2, 0.4, 0.6, 0.8, 1.0])
            .all(|(a, b)| (a - b).abs() < 1e-12));
        let t = ticks(-3.2, 7.9, 6);
        assert!(t[0] >= -3.2 && *t.last().unwrap() <= 7.9 && t.len() >= 4);
    }

    /// The legend box of a chart's SVG: (x, y) of its top-left corner, px.
    fn legend_xy(svg: &str) -> (f64, f64) {
        let line = svg
            .lines()
            .find(|l| l.contains("fill-opacity=\"0.85\""))
            .expect("a legend");
        let attr = |name: &str| -> f64 {
            let at = line.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            line[at..].split('"').next().unwrap().parse().unwrap()
        };
        (attr("x"), attr("y"))
    }

    /// The height attribute of an SVG document's root, px.
    fn svg_height(svg: &str) -> f64 {
        let at = svg.find(" height=\"").unwrap() + 9;
        svg[at..].split('"').next().unwrap().parse().unwrap()
    }

    #[test]
    fn legend_takes_a_corner_no_data_crosses() {
        // A diagonal crosses the top-right and bottom-left corners: top-left is free.
        let mut c = Chart::new("rise", "t (s)", "v (m/s)");
        c.series
            .push(Series::line("rise", vec![(0.0, 0.0), (1.0, 1.0)], 0));
        let svg = c.to_svg();
        let (x, y) = legend_xy(&svg);
        assert!(x < 200.0 && y < 100.0, "legend at ({x}, {y})");
        assert_eq!(svg_height(&svg), 400.0);
    }

    #[test]
    fn legend_goes_below_the_plot_when_data_crosses_every_corner() {
        // A path along the bottom, up the right side and back along the top (a walk forward
        // and back in the top view) crosses all four corners.
        let mut c = Chart::new("map", "x (m)", "z (m)");
        c.series.push(Series::line(
            "path",
            vec![(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)],
            0,
        ));
        let svg = c.to_svg();
        let (_, y) = legend_xy(&svg);
        assert!(y > 400.0 - 55.0, "legend at y = {y} is inside the plot");
        assert!(svg_height(&svg) > 400.0, "the image did not grow");
    }

    #[test]
    fn polar_plot_draws_the_characters_left_on_the_left_as_seen_from_above() {
        // One point at 90 degrees (toward +X, the character's left), radius 1.
        let svg = polar_svg(
            "t",
            "r",
            &[Series::line(
                "s",
                vec![(std::f64::consts::FRAC_PI_2, 1.0)],
                0,
            )],
        );
        let dot = svg
            .lines()
            .find(|l| l.starts_with("<circle cx=") && l.contains("r=\"3.5\""))
            .unwrap();
        let cx: f64 = dot.split('"').nth(1).unwrap().parse().unwrap();
        assert!(
            cx < 340.0 - 100.0,
            "the +X point is drawn at x = {cx}, right of the centre"
        );
        let label = svg.lines().find(|l| l.contains(">left (+X)<")).unwrap();
        let lx: f64 = label
            .split("text x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(lx < 340.0, "the left label is at x = {lx}");
    }

    #[test]
    fn chart_renders_to_a_png_with_text() {
        let mut c = Chart::new("speed", "time (s)", "speed (m/s)");
        c.series
            .push(Series::line("a", vec![(0.0, 0.0), (1.0, 1.0)], 0));
        let svg = c.to_svg();
        assert!(svg.contains("<path"));
        let png = svg_to_png(&svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}
