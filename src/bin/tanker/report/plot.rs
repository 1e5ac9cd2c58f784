//! Small plotting layer over plotters' SVG backend: figures of line panels. Text is written as SVG
//! `<text>` elements (plotters' built-in font metrics; no system fonts are read).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

/// Colours of T1..T5 (and a sixth for the ordinary truck).
pub const TANK_COLORS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];
/// Colour of the ordinary (rigid-cargo) truck.
pub const ORDINARY_COLOR: RGBColor = RGBColor(60, 60, 60);
/// Three further colours (e.g. for accelerations or release angles).
pub const EXTRA_COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// One curve of a panel.
pub struct Line<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: Vec<f64>,
    pub color: RGBColor,
    pub dashed: bool,
}

impl<'a> Line<'a> {
    pub fn new(label: impl Into<String>, x: &'a [f64], y: Vec<f64>, color: RGBColor) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            color,
            dashed: false,
        }
    }
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// One chart: title, axis labels, curves, optional horizontal reference line.
pub struct Panel<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line<'a>>,
    pub reference: Option<f64>,
    pub legend: SeriesLabelPosition,
}

impl<'a> Panel<'a> {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            lines: Vec::new(),
            reference: None,
            legend: SeriesLabelPosition::UpperRight,
        }
    }
    pub fn line(mut self, l: Line<'a>) -> Self {
        self.lines.push(l);
        self
    }
    pub fn reference(mut self, y: f64) -> Self {
        self.reference = Some(y);
        self
    }
    pub fn legend(mut self, p: SeriesLabelPosition) -> Self {
        self.legend = p;
        self
    }
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn bounds(p: &Panel) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for l in &p.lines {
        for (&x, &y) in l.x.iter().zip(&l.y) {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if let Some(r) = p.reference {
        y0 = y0.min(r);
        y1 = y1.max(r);
    }
    if !(x0 < x1) {
        x1 = x0 + 1.0;
    }
    let span = if y1 > y0 { y1 - y0 } else { y0.abs().max(1e-9) };
    (x0, x1, y0 - 0.06 * span, y1 + 0.06 * span)
}

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, p: &Panel) -> Result<(), String> {
    let (x0, x1, y0, y1) = bounds(p);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .light_line_style(RGBColor(235, 235, 235))
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    if let Some(r) = p.reference {
        chart
            .draw_series(LineSeries::new(
                [(x0, r), (x1, r)],
                BLACK.mix(0.5).stroke_width(1),
            ))
            .map_err(err)?;
    }
    for l in &p.lines {
        let style = l.color.stroke_width(2);
        let pts: Vec<(f64, f64)> =
            l.x.iter()
                .zip(&l.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| (x, y))
                .collect();
        let anno = if l.dashed {
            // Own dashing in pixel space (plotters' dashed element drops dashes on dense data).
            let area = chart.plotting_area();
            let dashes = dash(&pts, |p| area.map_coordinate(p), 8.0, 5.0);
            chart
                .draw_series(dashes.into_iter().map(|d| PathElement::new(d, style)))
                .map_err(err)?
        } else {
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(err)?
        };
        if !l.label.is_empty() {
            let dashed = l.dashed;
            anno.label(l.label.as_str()).legend(move |(x, y)| {
                let end = if dashed { x + 10 } else { x + 22 };
                PathElement::new(vec![(x, y), (end, y)], style)
            });
        }
    }
    if p.lines.iter().any(|l| !l.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(p.legend.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// Splits a polyline into dashes of `on` pixels separated by gaps of `off` pixels (lengths measured
/// after mapping to pixels with `px`); returns the dashes in data coordinates.
fn dash(
    pts: &[(f64, f64)],
    px: impl Fn(&(f64, f64)) -> (i32, i32),
    on: f64,
    off: f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let (mut drawing, mut left) = (true, on);
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (pa, pb) = (px(&a), px(&b));
        let len = (((pb.0 - pa.0) as f64).powi(2) + ((pb.1 - pa.1) as f64).powi(2)).sqrt();
        let mut t = 0.0;
        if drawing && cur.is_empty() {
            cur.push(a);
        }
        while len > 0.0 && (1.0 - t) * len > left {
            t += left / len;
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if drawing {
                cur.push(p);
                out.push(std::mem::take(&mut cur));
            } else {
                cur.push(p);
            }
            drawing = !drawing;
            left = if drawing { on } else { off };
        }
        left -= (1.0 - t) * len;
        if drawing {
            cur.push(b);
        } else {
            cur.clear();
        }
    }
    if drawing && cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Writes a figure of `panels` on a `rows` x `cols` grid to `path`.
pub fn figure(
    path: &Path,
    title: &str,
    (rows, cols): (usize, usize),
    panel_size: (u32, u32),
    panels: &[Panel],
) -> Result<(), String> {
    let size = (panel_size.0 * cols as u32, panel_size.1 * rows as u32 + 40);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 21)).map_err(err)?;
    let areas = root.split_evenly((rows, cols));
    for (area, p) in areas.iter().zip(panels) {
        draw_panel(area, p)?;
    }
    root.present()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}
