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

/// One chart: title, axis labels, curves, optional horizontal reference line, points marked past
/// the model's range of validity, and a shaded band of values not to be read. The legend is placed
/// clear of the data ([`legend_place`]).
pub struct Panel<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line<'a>>,
    pub reference: Option<f64>,
    /// Points drawn as open circles, with their legend entry (results past validity).
    pub marks: Vec<(f64, f64)>,
    pub marks_label: String,
    /// Points drawn as crosses, with their legend entry (a second kind of marked result).
    pub crosses: Vec<(f64, f64)>,
    pub crosses_label: String,
    /// Values of y above this are shaded, with their legend entry (a region to ignore).
    pub shade_above: Option<(f64, String)>,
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
            marks: Vec::new(),
            marks_label: String::new(),
            crosses: Vec::new(),
            crosses_label: String::new(),
            shade_above: None,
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
    /// Marks `points` as open circles under the legend entry `label`.
    pub fn marks(mut self, points: Vec<(f64, f64)>, label: impl Into<String>) -> Self {
        self.marks = points;
        self.marks_label = label.into();
        self
    }
    /// Marks `points` as crosses under the legend entry `label` (they count in the axes' range).
    pub fn crosses(mut self, points: Vec<(f64, f64)>, label: impl Into<String>) -> Self {
        self.crosses = points;
        self.crosses_label = label.into();
        self
    }
    /// Shades the values of y above `y` (when the data reach them), legend entry `label`.
    pub fn shade_above(mut self, y: f64, label: impl Into<String>) -> Self {
        self.shade_above = Some((y, label.into()));
        self
    }
    /// The legend's entries: labelled curves, the marks and the shaded band when drawn.
    fn legend_labels(&self, y1: f64) -> Vec<&str> {
        let mut v: Vec<&str> = self
            .lines
            .iter()
            .filter(|l| !l.label.is_empty())
            .map(|l| l.label.as_str())
            .collect();
        if !self.marks.is_empty() {
            v.push(&self.marks_label);
        }
        if !self.crosses.is_empty() {
            v.push(&self.crosses_label);
        }
        if let Some((y, label)) = &self.shade_above {
            if *y < y1 {
                v.push(label);
            }
        }
        v
    }
}

/// The legend's corner, and the top of the y range: the first of the four corners (upper right,
/// upper left, lower right, lower left) whose legend box covers no data point (the curves sampled
/// along their segments, and the marks), else the upper corner with the fewest after the y range
/// is raised so that the data stay below the box. `b` is the data range (x0, x1, y0, y1), `plot`
/// the plotting area in pixels, `labels` the legend's entries.
pub fn legend_place(
    p: &Panel,
    b: (f64, f64, f64, f64),
    plot: (f64, f64),
    labels: &[&str],
) -> (SeriesLabelPosition, f64) {
    let (x0, x1, y0, y1) = b;
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    // plotters' legend: 12 px font (about 6.5 px a character), a 22 px sample, 18 px a row, its
    // margin from the plotting area's edge, and 10 px of clearance.
    let fw = ((60.0 + 6.5 * longest) / plot.0).min(0.95);
    let fh = ((24.0 + 18.0 * labels.len() as f64) / plot.1).min(0.95);
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let norm = |x: f64, y: f64| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
    for l in &p.lines {
        let line: Vec<(f64, f64)> =
            l.x.iter()
                .zip(&l.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| norm(x, y))
                .collect();
        pts.extend(line.iter().copied());
        for w in line.windows(2) {
            for k in 1..16 {
                let t = k as f64 / 16.0;
                pts.push((
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                ));
            }
        }
    }
    pts.extend(p.marks.iter().map(|&(x, y)| norm(x, y)));
    pts.extend(p.crosses.iter().map(|&(x, y)| norm(x, y)));
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let covered = |right: bool, upper: bool, pts: &[(f64, f64)]| {
        pts.iter()
            .filter(|(x, y)| {
                let in_x = if right { *x >= 1.0 - fw } else { *x <= fw };
                let in_y = if upper { *y >= 1.0 - fh } else { *y <= fh };
                in_x && in_y
            })
            .count()
    };
    if let Some((pos, _, _)) = corners.iter().find(|(_, r, u)| covered(*r, *u, &pts) == 0) {
        return (pos.clone(), y1);
    }
    // Raise the top so that the data fill the lower 1 - fh of the height (at most doubling it).
    let keep = (1.0 - fh).max(0.5);
    let raised = y0 + (y1 - y0) / keep;
    let squeezed: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x, y * keep)).collect();
    let right = covered(true, true, &squeezed) <= covered(false, true, &squeezed);
    let pos = if right {
        SeriesLabelPosition::UpperRight
    } else {
        SeriesLabelPosition::UpperLeft
    };
    (pos, raised)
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
    for &(x, y) in &p.crosses {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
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
    let labels = p.legend_labels(y1);
    // The plotting area: the panel less the axis label areas, the margins and the caption.
    let (w, h) = area.dim_in_pixel();
    let plot = (
        (w as f64 - 70.0 - 20.0).max(50.0),
        (h as f64 - 40.0 - 20.0 - 25.0).max(50.0),
    );
    // The legend goes where it covers no data (`legend_place`).
    let (legend, y1) = if labels.is_empty() {
        (SeriesLabelPosition::UpperRight, y1)
    } else {
        legend_place(p, (x0, x1, y0, y1), plot, &labels)
    };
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
    if let Some((y, label)) = &p.shade_above {
        if *y < y1 {
            let fill = RGBColor(120, 120, 120).mix(0.18).filled();
            chart
                .draw_series(std::iter::once(Rectangle::new([(x0, *y), (x1, y1)], fill)))
                .map_err(err)?
                .label(label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 22, y + 5)], fill));
        }
    }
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
    if !p.marks.is_empty() {
        let style = BLACK.stroke_width(2);
        chart
            .draw_series(p.marks.iter().map(|&pt| Circle::new(pt, 5, style)))
            .map_err(err)?
            .label(p.marks_label.as_str())
            .legend(move |(x, y)| Circle::new((x + 11, y), 5, style));
    }
    if !p.crosses.is_empty() {
        let style = BLACK.stroke_width(2);
        chart
            .draw_series(p.crosses.iter().map(|&pt| Cross::new(pt, 5, style)))
            .map_err(err)?
            .label(p.crosses_label.as_str())
            .legend(move |(x, y)| Cross::new((x + 11, y), 5, style));
    }
    if !labels.is_empty() {
        chart
            .configure_series_labels()
            .position(legend)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A rising line leaves the upper-left corner free, a falling one the upper-right; data that
    /// fill every corner make room above themselves (the y range is raised, the box sits over
    /// empty space).
    #[test]
    fn the_legend_goes_where_there_is_no_data() {
        let x: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
        let place = |y: Vec<f64>| {
            let p = Panel::new("", "", "").line(Line::new("a curve", &x, y, BLACK));
            let b = bounds(&p);
            let (pos, y1) = legend_place(&p, b, (400.0, 300.0), &["a curve"]);
            (format!("{pos:?}"), y1 > b.3)
        };
        assert_eq!(place(x.clone()), ("UpperLeft".to_string(), false));
        assert_eq!(
            place(x.iter().map(|v| 1.0 - v).collect()),
            ("UpperRight".to_string(), false)
        );
        // A fast oscillation between the extremes covers all four corners.
        let wave: Vec<f64> = (0..=100)
            .map(|i| if i % 2 == 0 { 0.0 } else { 1.0 })
            .collect();
        assert!(place(wave).1, "the y range is raised over the data");
    }
}
