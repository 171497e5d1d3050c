//! Line charts as SVG and PNG.
//!
//! The SVG is written directly, its text in the generic `sans-serif` family
//! so that whatever views it draws it. PNG is that SVG rendered by resvg with
//! the DejaVu Sans font embedded in the binary (`fonts/`, with its licence):
//! no system font is looked up, so a PNG has its text on a machine without
//! fonts and the same bytes on every machine.
//!
//! Layout rules, for people reading the plots: each axis has its quantity and
//! unit; tick labels of one axis share one format; the legend goes in the
//! first corner of the plot where it covers no line or marker, else below
//! the plot; named vertical markers (a turnout's panels) are labelled in a
//! band above the plot, so their names cover no data either.

use std::fmt::Write;
use std::path::Path;

mod axis;
mod png;

use axis::{linear_ticks, tick_labels};
pub use png::svg_to_png;

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// A labelled point drawn on top of the lines (a peak).
#[derive(Debug, Clone)]
pub struct Marker {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Text beside the point.
    pub label: String,
    /// Index of the series whose colour the marker takes.
    pub series: usize,
}

/// A named vertical line across the plot (where a turnout panel begins).
#[derive(Debug, Clone)]
pub struct XMarker {
    /// Abscissa.
    pub x: f64,
    /// Name written above the plot.
    pub label: String,
}

/// A chart with linear or logarithmic axes.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// Whether the x axis is logarithmic (abscissae that are not positive
    /// are left out).
    pub log_x: bool,
    /// Whether the y axis is logarithmic.
    pub log_y: bool,
    /// The lines.
    pub series: Vec<Series>,
    /// Points to mark.
    pub markers: Vec<Marker>,
    /// Named vertical lines.
    pub x_markers: Vec<XMarker>,
}

/// The file formats a chart is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// A bitmap, rendered from the SVG.
    Png,
}

impl Format {
    /// The format a file name asks for by its extension, or a message saying
    /// what is allowed.
    pub fn of_path(path: &Path) -> Result<Self, String> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("svg") => Ok(Self::Svg),
            Some(e) if e.eq_ignore_ascii_case("png") => Ok(Self::Png),
            _ => Err("plots are written as SVG or PNG: name the file *.svg or *.png".to_owned()),
        }
    }
}

/// A chart that could not be rendered as PNG.
#[derive(Debug, thiserror::Error)]
#[error("cannot render the plot as PNG: {0}")]
pub struct RenderError(String);

const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];
const WIDTH: f64 = 900.0;
const PLOT_HEIGHT: f64 = 430.0;
const LEFT: f64 = 90.0;
const RIGHT: f64 = 30.0;
const TITLE_BAND: f64 = 50.0;
/// Two rows of marker names above the plot.
const MARKER_BAND: f64 = 36.0;
const BOTTOM: f64 = 60.0;
const FONT_PX: f64 = 13.0;
/// An upper bound of DejaVu Sans' advance per character at 13 px (its
/// widest common glyphs, `m` and `W`, are about 0.9 em; the average is
/// 0.55 em): text boxes estimated with it are never too small for the
/// legend's usual words.
const CHAR_PX: f64 = 0.62 * FONT_PX;
const LEGEND_ROW: f64 = 18.0;

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// An axis-aligned box in SVG pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

impl Rect {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x && x <= self.x + self.w && y >= self.y && y <= self.y + self.h
    }

    /// Whether the segment from `p` to `q` passes through the box
    /// (Liang–Barsky clipping).
    pub fn meets_segment(&self, p: (f64, f64), q: (f64, f64)) -> bool {
        if self.contains(p) || self.contains(q) {
            return true;
        }
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (denominator, numerator) in [
            (-dx, p.0 - self.x),
            (dx, self.x + self.w - p.0),
            (-dy, p.1 - self.y),
            (dy, self.y + self.h - p.1),
        ] {
            if denominator == 0.0 {
                if numerator < 0.0 {
                    return false;
                }
            } else {
                let t = numerator / denominator;
                if denominator < 0.0 {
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
}

/// Where everything goes: the data's ranges mapped to pixels, and the boxes.
struct Layout {
    x_lo: f64,
    x_hi: f64,
    ty_lo: f64,
    ty_hi: f64,
    top: f64,
    plot_w: f64,
    plot_h: f64,
    height: f64,
    legend: Option<Rect>,
    /// The legend sits below the plot (no corner was free).
    legend_below: bool,
}

impl Layout {
    fn px(&self, x: f64) -> f64 {
        LEFT + (x - self.x_lo) / (self.x_hi - self.x_lo) * self.plot_w
    }
}

/// A chart's points in axis coordinates (log10 on a logarithmic axis);
/// `None` where a point cannot be drawn (not finite, or not positive on a
/// logarithmic axis): the pen lifts there.
type Points = Vec<Vec<Option<(f64, f64)>>>;

impl Chart {
    fn transform(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let axis = |v: f64, log: bool| match (v.is_finite(), log) {
            (true, false) => Some(v),
            (true, true) if v > 0.0 => Some(v.log10()),
            _ => None,
        };
        Some((axis(x, self.log_x)?, axis(y, self.log_y)?))
    }

    fn points(&self) -> Points {
        self.series
            .iter()
            .map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .map(|(&x, &y)| self.transform(x, y))
                    .collect()
            })
            .collect()
    }

    fn layout(&self, points: &Points) -> Layout {
        let all = || points.iter().flatten().flatten();
        let fold = |it: &mut dyn Iterator<Item = f64>| {
            it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
        };
        let (x_lo, x_hi) = fold(&mut all().map(|p| p.0));
        let (y_lo, y_hi) = fold(&mut all().map(|p| p.1));
        let (x_lo, x_hi) = if x_lo.is_finite() && x_hi > x_lo {
            (x_lo, x_hi)
        } else if x_lo.is_finite() {
            (x_lo - 0.5, x_lo + 0.5)
        } else {
            (0.0, 1.0)
        };
        let (y_lo, y_hi) = if y_lo.is_finite() && y_hi > y_lo {
            (y_lo, y_hi)
        } else if y_lo.is_finite() {
            (y_lo - 0.5, y_lo + 0.5)
        } else {
            (0.0, 1.0)
        };
        let (ty_lo, ty_hi) = if self.log_y {
            (y_lo.floor(), y_hi.ceil().max(y_lo.floor() + 1.0))
        } else {
            let pad = 0.05 * (y_hi - y_lo);
            (y_lo - pad, y_hi + pad)
        };
        let has_x_markers = self.x_markers.iter().any(|m| {
            self.transform(m.x, 1.0)
                .is_some_and(|(x, _)| x >= x_lo && x <= x_hi)
        });
        let top = TITLE_BAND + if has_x_markers { MARKER_BAND } else { 0.0 };
        let plot_w = WIDTH - LEFT - RIGHT;
        let plot_h = PLOT_HEIGHT;
        let mut layout = Layout {
            x_lo,
            x_hi,
            ty_lo,
            ty_hi,
            top,
            plot_w,
            plot_h,
            height: top + plot_h + BOTTOM,
            legend: None,
            legend_below: false,
        };
        if self.series.is_empty() {
            return layout;
        }
        let longest = self
            .series
            .iter()
            .map(|s| s.name.chars().count())
            .max()
            .unwrap_or(0);
        let (w, h) = (
            42.0 + longest as f64 * CHAR_PX,
            10.0 + LEGEND_ROW * self.series.len() as f64,
        );
        let inset = 8.0;
        let (left, right) = (LEFT + inset, LEFT + plot_w - inset - w);
        let (upper, lower) = (top + inset, top + plot_h - inset - h);
        let candidates = [
            (right, upper),
            (left, upper),
            (right, lower),
            (left, lower),
            (LEFT + 0.5 * (plot_w - w), upper),
            (LEFT + 0.5 * (plot_w - w), lower),
        ];
        let pixels = self.pixel_points(&layout, points);
        let marker_boxes: Vec<Rect> = self
            .markers
            .iter()
            .filter_map(|m| {
                let (x, y) = self.transform(m.x, m.y)?;
                let (x, y) = (layout.px(x), layout.py(y));
                Some(Rect {
                    x: x - 5.0,
                    y: y - 20.0,
                    w: 12.0 + m.label.chars().count() as f64 * CHAR_PX,
                    h: 25.0,
                })
            })
            .collect();
        let overlaps = |r: &Rect| {
            let meets_line = pixels.iter().any(|line| {
                line.windows(2).any(|pair| match (pair[0], pair[1]) {
                    (Some(p), Some(q)) => r.meets_segment(p, q),
                    (Some(p), None) | (None, Some(p)) => r.contains(p),
                    (None, None) => false,
                })
            }) || pixels.iter().any(|line| {
                // A series of one point has no segment.
                line.len() == 1 && line[0].is_some_and(|p| r.contains(p))
            });
            let meets_marker = marker_boxes
                .iter()
                .any(|m| m.x < r.x + r.w && r.x < m.x + m.w && m.y < r.y + r.h && r.y < m.y + m.h);
            meets_line || meets_marker
        };
        let free = candidates
            .iter()
            .map(|&(x, y)| Rect { x, y, w, h })
            .find(|r| r.x >= LEFT && r.y >= top && !overlaps(r));
        match free {
            Some(r) => layout.legend = Some(r),
            None => {
                layout.legend = Some(Rect {
                    x: LEFT,
                    y: layout.height,
                    w,
                    h,
                });
                layout.legend_below = true;
                layout.height += h + 10.0;
            }
        }
        layout
    }

    fn pixel_points(&self, layout: &Layout, points: &Points) -> Vec<Vec<Option<(f64, f64)>>> {
        points
            .iter()
            .map(|line| {
                line.iter()
                    .map(|p| p.map(|(x, y)| (layout.px(x), layout.py(y))))
                    .collect()
            })
            .collect()
    }

    /// Where the legend goes, in SVG pixels (`None` without series).
    pub fn legend_box(&self) -> Option<Rect> {
        self.layout(&self.points()).legend
    }

    /// Every drawn point of every series, in SVG pixels.
    pub fn data_pixels(&self) -> Vec<(f64, f64)> {
        let points = self.points();
        let layout = self.layout(&points);
        self.pixel_points(&layout, &points)
            .into_iter()
            .flatten()
            .flatten()
            .collect()
    }

    /// The chart in `format`.
    pub fn encode(&self, format: Format) -> Result<Vec<u8>, RenderError> {
        match format {
            Format::Svg => Ok(self.to_svg().into_bytes()),
            Format::Png => self.to_png(),
        }
    }

    /// The chart as a PNG image, rendered from its SVG with the embedded font.
    pub fn to_png(&self) -> Result<Vec<u8>, RenderError> {
        svg_to_png(&self.to_svg())
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let points = self.points();
        let l = self.layout(&points);
        let (top, plot_w, plot_h) = (l.top, l.plot_w, l.plot_h);
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{h}" viewBox="0 0 {WIDTH} {h}" font-family="sans-serif" font-size="{FONT_PX}">"#,
            h = l.height
        );
        let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="28" text-anchor="middle" font-size="16">{}</text>"#,
            WIDTH / 2.0,
            escape(&self.title)
        );
        // Grid and ticks.
        let x_ticks: Vec<(f64, String)> = if self.log_x {
            ((l.x_lo.ceil() as i32)..=(l.x_hi.floor() as i32))
                .map(|e| (e as f64, format!("1e{e}")))
                .collect()
        } else {
            let (ticks, step) = linear_ticks(l.x_lo, l.x_hi, 8);
            let labels = tick_labels(&ticks, step);
            ticks.into_iter().zip(labels).collect()
        };
        for (t, label) in x_ticks {
            let x = l.px(t);
            let _ = writeln!(
                svg,
                r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{label}</text>"##,
                top + plot_h,
                top + plot_h + 18.0,
            );
        }
        let y_ticks: Vec<(f64, String)> = if self.log_y {
            ((l.ty_lo as i32)..=(l.ty_hi as i32))
                .map(|e| (e as f64, format!("1e{e}")))
                .collect()
        } else {
            let (ticks, step) = linear_ticks(l.ty_lo, l.ty_hi, 8);
            let labels = tick_labels(&ticks, step);
            ticks.into_iter().zip(labels).collect()
        };
        for (t, label) in &y_ticks {
            let y = l.py(*t);
            let _ = writeln!(
                svg,
                r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"##,
                LEFT + plot_w,
                LEFT - 6.0,
                y + 4.0,
            );
            if self.log_y && *t < l.ty_hi {
                for m in 2..10 {
                    let y = l.py(t + (m as f64).log10());
                    let _ = writeln!(
                        svg,
                        r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#f0f0f0"/>"##,
                        LEFT + plot_w
                    );
                }
            }
        }
        let _ = writeln!(
            svg,
            r#"<rect x="{LEFT}" y="{top}" width="{plot_w}" height="{plot_h}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            svg,
            r#"<text class="x-label" x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            LEFT + plot_w / 2.0,
            top + plot_h + BOTTOM - 15.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            svg,
            r#"<text class="y-label" transform="translate(22 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
            top + plot_h / 2.0,
            escape(&self.y_label)
        );
        // Named vertical markers, their names in two rows above the plot so
        // that neighbours' names do not overlap and no name covers data.
        let mut row_end = [f64::NEG_INFINITY; 2];
        for m in &self.x_markers {
            let Some((x, _)) = self.transform(m.x, 1.0) else {
                continue;
            };
            if x < l.x_lo || x > l.x_hi {
                continue;
            }
            let x = l.px(x);
            let width = m.label.chars().count() as f64 * CHAR_PX;
            let row = if x + 3.0 > row_end[0] { 0 } else { 1 };
            row_end[row] = x + 3.0 + width + 6.0;
            let _ = writeln!(
                svg,
                r##"<line class="x-marker" x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#555" stroke-dasharray="5 4"/><text class="x-marker-label" x="{:.1}" y="{:.1}" fill="#333">{}</text>"##,
                top - 18.0 * row as f64 - 2.0,
                top + plot_h,
                x + 3.0,
                top - 6.0 - 18.0 * row as f64,
                escape(&m.label)
            );
        }
        // Lines, clipped to the plot area.
        let _ = writeln!(
            svg,
            r#"<clipPath id="plot"><rect x="{LEFT}" y="{top}" width="{plot_w}" height="{plot_h}"/></clipPath><g clip-path="url(#plot)">"#
        );
        for (k, line) in self.pixel_points(&l, &points).iter().enumerate() {
            let mut d = String::new();
            let mut pen_down = false;
            for p in line {
                let Some((x, y)) = p else {
                    pen_down = false;
                    continue;
                };
                let _ = write!(d, "{}{x:.2},{y:.2} ", if pen_down { "L" } else { "M" });
                pen_down = true;
            }
            // A lone point is drawn as a dot.
            let dots = line.len() == 1;
            let _ = writeln!(
                svg,
                r#"<path class="series" d="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linecap="round"/>"#,
                d.trim_end(),
                COLOURS[k % COLOURS.len()],
                if dots { 6 } else { 2 }
            );
        }
        let _ = writeln!(svg, "</g>");
        // Markers and their labels stay unclipped so a label at the top edge shows.
        for m in &self.markers {
            let Some((x, y)) = self.transform(m.x, m.y) else {
                continue;
            };
            let (x, y) = (l.px(x), l.py(y));
            let colour = COLOURS[m.series % COLOURS.len()];
            let _ = writeln!(
                svg,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="none" stroke="{colour}" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" fill="{colour}" font-size="12">{}</text>"#,
                x + 6.0,
                y - 6.0,
                escape(&m.label)
            );
        }
        if let Some(r) = l.legend {
            let _ = writeln!(
                svg,
                r##"<rect class="legend" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="white" fill-opacity="0.85" stroke="#999"/>"##,
                r.x, r.y, r.w, r.h
            );
            for (k, s) in self.series.iter().enumerate() {
                let y = r.y + 5.0 + LEGEND_ROW * (k as f64 + 0.5);
                let x = r.x + 8.0;
                let _ = writeln!(
                    svg,
                    r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                    x + 24.0,
                    COLOURS[k % COLOURS.len()],
                    x + 30.0,
                    y + 4.5,
                    escape(&s.name)
                );
            }
        }
        svg.push_str("</svg>\n");
        svg
    }
}

impl Layout {
    fn py(&self, ty: f64) -> f64 {
        self.top + self.plot_h - (ty - self.ty_lo) / (self.ty_hi - self.ty_lo) * self.plot_h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(name: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            name: name.into(),
            x,
            y,
        }
    }

    #[test]
    fn the_legend_goes_where_no_line_is_or_else_below_the_plot() {
        // A line filling the upper right corner: the legend goes elsewhere.
        let chart = Chart {
            series: vec![
                line("rising", vec![0.0, 5.0, 10.0], vec![0.0, 0.0, 10.0]),
                line("flat", vec![0.0, 10.0], vec![1.0, 1.0]),
            ],
            ..Chart::default()
        };
        let legend = chart.legend_box().unwrap();
        assert!(legend.y + legend.h <= TITLE_BAND + PLOT_HEIGHT);
        assert!(legend.x < WIDTH / 2.0, "upper left: {legend:?}");
        // A zigzag through every corner: below the plot.
        let zigzag = Chart {
            series: vec![line(
                "zigzag",
                (0..=20).map(f64::from).collect(),
                (0..=20).map(|k| f64::from(k % 2)).collect(),
            )],
            ..Chart::default()
        };
        let legend = zigzag.legend_box().unwrap();
        assert!(legend.y >= TITLE_BAND + PLOT_HEIGHT, "{legend:?}");
        for chart in [&chart, &zigzag] {
            let legend = chart.legend_box().unwrap();
            let points = chart.data_pixels();
            for pair in points.windows(2) {
                assert!(!legend.meets_segment(pair[0], pair[1]));
            }
        }
    }

    #[test]
    fn segments_are_found_to_cross_a_box_or_to_pass_it() {
        let r = Rect {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 10.0,
        };
        assert!(r.meets_segment((-5.0, 5.0), (15.0, 5.0)));
        assert!(r.meets_segment((5.0, 5.0), (50.0, 50.0)));
        assert!(!r.meets_segment((-5.0, 11.0), (15.0, 11.0)));
        assert!(!r.meets_segment((11.0, 0.0), (20.0, 10.0)));
    }

    #[test]
    fn x_markers_are_named_above_the_plot() {
        let chart = Chart {
            x_label: "s [m]".into(),
            series: vec![line("Q", vec![0.0, 100.0], vec![50.0, 60.0])],
            x_markers: vec![
                XMarker {
                    x: 40.0,
                    label: "switch panel".into(),
                },
                XMarker {
                    x: 42.0,
                    label: "closure panel".into(),
                },
                XMarker {
                    x: 500.0,
                    label: "outside".into(),
                },
            ],
            ..Chart::default()
        };
        let svg = chart.to_svg();
        assert!(svg.contains(">switch panel</text>") && svg.contains(">closure panel</text>"));
        assert!(!svg.contains("outside"));
        assert_eq!(svg.matches(r#"class="x-marker""#).count(), 2);
        // The two close names are in different rows.
        let ys: Vec<&str> = svg
            .match_indices(r#"class="x-marker-label""#)
            .map(|(i, _)| {
                let rest = &svg[i..];
                let y = rest.find(" y=\"").unwrap() + 4;
                &rest[y..y + rest[y..].find('"').unwrap()]
            })
            .collect();
        assert_eq!(ys.len(), 2);
        assert_ne!(ys[0], ys[1]);
    }

    #[test]
    fn the_extension_chooses_the_format() {
        assert_eq!(Format::of_path(Path::new("a/r.svg")), Ok(Format::Svg));
        assert_eq!(Format::of_path(Path::new("r.PNG")), Ok(Format::Png));
        assert!(Format::of_path(Path::new("r.jpg")).is_err());
        assert!(Format::of_path(Path::new("r")).is_err());
    }

    /// Dark pixels in the band where the x axis label is drawn.
    fn dark_pixels_in_x_label(png: &[u8]) -> usize {
        let pixmap = resvg::tiny_skia::Pixmap::decode_png(png).unwrap();
        let y_base = (TITLE_BAND + PLOT_HEIGHT + BOTTOM - 15.0) as u32;
        let x_mid = (LEFT + 0.5 * (WIDTH - LEFT - RIGHT)) as u32;
        let mut dark = 0;
        for y in y_base - 12..y_base + 4 {
            for x in x_mid - 80..x_mid + 80 {
                let p = pixmap.pixel(x, y).unwrap();
                if u32::from(p.red()) + u32::from(p.green()) + u32::from(p.blue()) < 200 {
                    dark += 1;
                }
            }
        }
        dark
    }

    #[test]
    fn png_text_is_drawn_with_the_embedded_font() {
        let with_label = Chart {
            x_label: "position along the track s [m]".into(),
            // Legend inside the plot, not below it where the test looks.
            series: vec![line("a", vec![0.0, 1.0], vec![0.0, 0.0])],
            ..Chart::default()
        };
        let png = with_label.to_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let without = Chart {
            x_label: String::new(),
            ..with_label.clone()
        };
        assert!(dark_pixels_in_x_label(&png) > 100);
        assert_eq!(dark_pixels_in_x_label(&without.to_png().unwrap()), 0);
        // The same chart gives the same bytes.
        assert_eq!(png, with_label.to_png().unwrap());
    }

    #[test]
    fn svg_has_every_series_marker_and_escapes_text() {
        let chart = Chart {
            title: "a < b & c".into(),
            x_label: "f [Hz]".into(),
            y_label: "|H| [m/N]".into(),
            log_y: true,
            series: vec![
                line("one", vec![1.0, 2.0, 3.0], vec![1e-9, 2e-9, 1e-9]),
                line("two", vec![1.0, 2.0, 3.0], vec![1e-10, 0.0, 1e-10]),
            ],
            markers: vec![Marker {
                x: 2.0,
                y: 2e-9,
                label: "peak".into(),
                series: 0,
            }],
            ..Chart::default()
        };
        let svg = chart.to_svg();
        assert!(svg.starts_with("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<path").count(), 2);
        assert_eq!(svg.matches("<circle").count(), 1);
        assert!(svg.contains("a &lt; b &amp; c"));
        // The zero of series two cannot go on a log axis: the pen lifts.
        let second = svg.match_indices("<path").nth(1).unwrap().0;
        assert_eq!(
            svg[second..]
                .split('"')
                .nth(3)
                .unwrap()
                .matches('M')
                .count(),
            2
        );
        assert!(svg.contains(">1e-10</text>") && svg.contains(">1e-8</text>"));
    }
}
