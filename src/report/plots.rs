//! Line charts for the evidence report, drawn with plotters as SVG (for the
//! HTML page) and PNG (for slides).
//!
//! Text is rendered with DejaVu Sans bundled in the binary (the `dejavu`
//! crate), registered once with plotters' ab_glyph backend, so plots look
//! the same on a fresh machine without font packages or fontconfig.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::FontStyle;

/// One line of a chart.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Dashed line (for bounds and references).
    pub dashed: bool,
    /// Markers alone, no line: for points of categories, between which a
    /// line would mean nothing.
    pub markers_only: bool,
}

/// A chart description.
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// X axis label, with units.
    pub x_label: String,
    /// Y axis label, with units.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Label x ticks as integers.
    pub integer_x: bool,
    /// Label y ticks as integers (one tick per unit).
    pub integer_y: bool,
    /// Fixed y range, if any (else from the data).
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes (away from the data).
    pub legend: Legend,
}

/// Legend placement.
#[derive(Clone, Copy, Debug)]
pub enum Legend {
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Middle of the right edge.
    MiddleRight,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // Both styles map to DejaVu Sans; failure leaves plotters' default,
        // which only matters for text metrics.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Why a chart could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the chart `{title}`: {message}")]
pub struct PlotError {
    /// The chart.
    pub title: String,
    /// What went wrong.
    pub message: String,
}

fn ranges(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let pts = chart.series.iter().flat_map(|s| s.points.iter());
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
    let (y0, y1) = chart.y_range.unwrap_or_else(|| {
        let lo = y0.min(0.0);
        let hi = if y1 - lo < 1e-9 {
            lo + 1.0
        } else {
            y1 + (y1 - lo) * 0.08
        };
        (lo, hi)
    });
    ((x0, x1), (y0, y1))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let ((x0, x1), (y0, y1)) = ranges(chart);
    let mut c = ChartBuilder::on(&root)
        .caption(
            &chart.title,
            ("sans-serif", 26).into_font().style(FontStyle::Bold),
        )
        .margin(18)
        .x_label_area_size(58)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    let integer_x = chart.integer_x;
    let x_fmt = move |x: &f64| {
        if integer_x {
            format!("{}", x.round() as i64)
        } else {
            format!("{x}")
        }
    };
    let n_x = if integer_x {
        ((x1 - x0).round() as usize + 1).clamp(2, 12)
    } else {
        8
    };
    let integer_y = chart.integer_y;
    let y_fmt = move |y: &f64| {
        if integer_y || y.abs() >= 100.0 || y.fract() == 0.0 {
            format!("{}", y.round() as i64)
        } else {
            // Enough decimals to tell neighbouring ticks apart (0.05, not
            // 0.1 twice), without trailing zeros.
            let t = format!("{y:.3}");
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        }
    };
    let n_y = if integer_y {
        ((y1 - y0).round() as usize + 1).clamp(2, 12)
    } else {
        10
    };
    c.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", 20))
        .label_style(("sans-serif", 17))
        .x_labels(n_x)
        .x_label_formatter(&x_fmt)
        .y_labels(n_y)
        .y_label_formatter(&y_fmt)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, s) in chart.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = color.stroke_width(3);
        let points = s.points.clone();
        let anno = if s.markers_only {
            c.draw_series(
                points
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 7, color.filled())),
            )
            .map_err(|e| e.to_string())?
        } else if s.dashed {
            c.draw_series(DashedLineSeries::new(points.clone(), 10, 6, style))
                .map_err(|e| e.to_string())?
        } else {
            c.draw_series(LineSeries::new(points.clone(), style))
                .map_err(|e| e.to_string())?
        };
        anno.label(s.label.clone()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
        });
        c.draw_series(
            points
                .iter()
                .map(|&(x, y)| Circle::new((x, y), 5, color.filled())),
        )
        .map_err(|e| e.to_string())?;
    }
    c.configure_series_labels()
        .label_font(("sans-serif", 17))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .position(match chart.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
        })
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// Size of every chart in pixels (16:10, readable on a slide).
pub const SIZE: (u32, u32) = (960, 600);

/// Renders the chart as an SVG document.
pub fn to_svg(chart: &Chart) -> Result<String, PlotError> {
    register_font();
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, SIZE).into_drawing_area();
        draw(root, chart).map_err(|message| PlotError {
            title: chart.title.clone(),
            message,
        })?;
    }
    Ok(s)
}

/// Renders the chart as a PNG file.
pub fn to_png(chart: &Chart, path: &Path) -> Result<(), PlotError> {
    register_font();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    draw(root, chart).map_err(|message| PlotError {
        title: chart.title.clone(),
        message,
    })
}
