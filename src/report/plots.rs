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
    /// The lines, or the bars' series.
    pub series: Vec<Series>,
    /// Label x ticks as integers.
    pub integer_x: bool,
    /// Label y ticks as integers (one tick per unit).
    pub integer_y: bool,
    /// Fixed y range, if any (else from the data).
    pub y_range: Option<(f64, f64)>,
    /// Draw grouped bars, one group per category (a series' point `(i, y)`
    /// is its bar in category `i`), each bar labelled with its value: for
    /// categories, between which a line would mean nothing, and so that a
    /// bar at 0 or at the top is still seen.
    pub categories: Option<Vec<String>>,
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

/// Height of one legend row under the plot, in pixels.
const LEGEND_ROW: u32 = 28;

/// Legend entries per row under the plot.
const LEGEND_COLUMNS: usize = 2;

/// The legend's rows: under the plot, never over the data.
fn legend_rows(chart: &Chart) -> u32 {
    chart.series.len().div_ceil(LEGEND_COLUMNS) as u32
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let legend_h = legend_rows(chart) * LEGEND_ROW + 12;
    let (plot, legend) = root.split_vertically(SIZE.1 - legend_h);
    match &chart.categories {
        Some(cats) => draw_bars(&plot, chart, cats)?,
        None => draw_lines(&plot, chart)?,
    }
    draw_legend(&legend, chart)?;
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// The legend: a swatch (a line, dashed for dashed series, or a block for
/// bars) and the label of every series, in rows under the plot.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let col_w = (w as i32 - 60) / LEGEND_COLUMNS as i32;
    let font = ("sans-serif", 17).into_font();
    for (i, s) in chart.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let x = 60 + (i % LEGEND_COLUMNS) as i32 * col_w;
        let y = 6 + (i / LEGEND_COLUMNS) as i32 * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        if chart.categories.is_some() {
            area.draw(&Rectangle::new(
                [(x, y - 8), (x + 24, y + 8)],
                color.filled(),
            ))
            .map_err(|e| e.to_string())?;
        } else if s.dashed {
            for k in 0..3 {
                area.draw(&PathElement::new(
                    vec![(x + k * 9, y), (x + k * 9 + 6, y)],
                    color.stroke_width(3),
                ))
                .map_err(|e| e.to_string())?;
            }
        } else {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 24, y)],
                color.stroke_width(3),
            ))
            .map_err(|e| e.to_string())?;
        }
        area.draw(&Text::new(
            s.label.clone(),
            (x + 32, y - 9),
            font.clone().color(&BLACK),
        ))
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The chart's titled plotting area over `x` and `y`.
fn plot_area<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<
    ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    String,
>
where
    DB::ErrorType: 'static,
{
    ChartBuilder::on(root)
        .caption(
            &chart.title,
            ("sans-serif", 26).into_font().style(FontStyle::Bold),
        )
        .margin(18)
        .x_label_area_size(58)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())
}

fn draw_lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = ranges(chart);
    let mut c = plot_area(root, chart, x0..x1, y0..y1)?;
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
    let (y_fmt, n_y) = y_ticks(chart, y0, y1);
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
        if s.markers_only {
            c.draw_series(
                points
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 7, color.filled())),
            )
            .map_err(|e| e.to_string())?;
        } else if s.dashed {
            c.draw_series(DashedLineSeries::new(points.clone(), 10, 6, style))
                .map_err(|e| e.to_string())?;
        } else {
            c.draw_series(LineSeries::new(points.clone(), style))
                .map_err(|e| e.to_string())?;
        }
        c.draw_series(
            points
                .iter()
                .map(|&(x, y)| Circle::new((x, y), 5, color.filled())),
        )
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The y tick formatter and count of a chart.
fn y_ticks(chart: &Chart, y0: f64, y1: f64) -> (impl Fn(&f64) -> String, usize) {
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
    (y_fmt, n_y)
}

/// Grouped bars: in category `i`, series `j`'s bar, labelled with its
/// value; a bar of height 0 is drawn as a thin bar so that its colour and
/// label still show.
fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    cats: &[String],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let n = cats.len().max(1) as f64;
    let (_, (y0, y1)) = ranges(chart);
    // Room above the tallest bar for its label.
    let y1 = y0 + (y1 - y0).max(1e-9) * 1.12;
    let mut c = plot_area(root, chart, 0.0..n, y0..y1)?;
    let labels: Vec<String> = cats.to_vec();
    let x_fmt = move |x: &f64| {
        let i = (x - 0.5).round();
        if (x - 0.5 - i).abs() < 1e-6 && i >= 0.0 {
            labels.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    let (y_fmt, n_y) = y_ticks(chart, y0, y1);
    c.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", 20))
        .label_style(("sans-serif", 17))
        .x_labels(2 * cats.len() + 1)
        .x_label_formatter(&x_fmt)
        .disable_x_mesh()
        .y_labels(n_y)
        .y_label_formatter(&y_fmt)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    let k = chart.series.len().max(1) as f64;
    let width = 0.8 / k;
    let thin = (y1 - y0) * 0.006;
    for (j, s) in chart.series.iter().enumerate() {
        let color = PALETTE[j % PALETTE.len()];
        for &(i, y) in &s.points {
            let left = i + 0.1 + j as f64 * width;
            let right = left + width * 0.92;
            let top = if y - y0 < thin { y0 + thin } else { y };
            c.draw_series(std::iter::once(Rectangle::new(
                [(left, y0), (right, top)],
                color.filled(),
            )))
            .map_err(|e| e.to_string())?;
            let label = if chart.integer_y {
                format!("{}", y.round() as i64)
            } else {
                format!("{}", (y * 10.0).round() / 10.0)
            };
            c.draw_series(std::iter::once(Text::new(
                label,
                ((left + right) / 2.0, top + (y1 - y0) * 0.05),
                ("sans-serif", 15).into_font().color(&BLACK).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Top,
                    ),
                ),
            )))
            .map_err(|e| e.to_string())?;
        }
    }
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
    let backend =
        super::glyphs::Glyphs::new(BitMapBackend::new(path, SIZE)).ok_or_else(|| PlotError {
            title: chart.title.clone(),
            message: "the bundled font does not parse".into(),
        })?;
    draw(backend.into_drawing_area(), chart).map_err(|message| PlotError {
        title: chart.title.clone(),
        message,
    })
}
