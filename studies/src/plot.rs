//! Line plots of named series, drawn with plotters: each plot is written
//! twice, as a PNG to look at and as an SVG beside it (same name, `.svg`)
//! for reports and papers; the SVG's curves are thinned to what a page can
//! show (their extremes kept).
//!
//! Text is rendered with DejaVu Sans bundled in `studies/assets/` (licence
//! beside it) and registered with plotters' `ab_glyph` font backend, so plots
//! render on a machine with no system fonts.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

/// DejaVu Sans 2.37 from Debian's fonts-dejavu-core (Bitstream Vera licence,
/// `assets/DejaVuSans-LICENSE.txt`).
const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Picture size in pixels.
const WIDTH: u32 = 1200;
const HEIGHT: u32 = 800;

/// Distinguishable line colours (the "tab10" palette of matplotlib).
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One named curve: points (x[i], y[i]) joined in order.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    pub name: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

/// A plot: title, axis labels (with units, e.g. "bolster displacement [mm]")
/// and the series to draw, each in its own colour and named in the legend.
#[derive(Clone, Copy, Debug)]
pub struct PlotSpec<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: &'a [Series<'a>],
}

/// Why a plot was not written.
#[derive(Debug, Clone, PartialEq)]
pub enum PlotError {
    /// The spec has no series, or only empty ones.
    NoData { title: String },
    /// A series' x and y differ in length.
    LengthMismatch { series: String, x: usize, y: usize },
    /// A series contains NaN or an infinity (a failed run should not be drawn).
    NotFinite { series: String, index: usize },
    /// The bundled font could not be loaded.
    Font,
    /// Drawing or writing the file failed.
    Draw { path: String, reason: String },
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::NoData { title } => write!(f, "plot '{title}': no data to draw"),
            PlotError::LengthMismatch { series, x, y } => {
                write!(f, "plot series '{series}': {x} x values but {y} y values")
            }
            PlotError::NotFinite { series, index } => {
                write!(f, "plot series '{series}': value {index} is not finite")
            }
            PlotError::Font => write!(f, "the bundled plot font could not be loaded"),
            PlotError::Draw { path, reason } => write!(f, "cannot draw {path}: {reason}"),
        }
    }
}

impl std::error::Error for PlotError {}

/// Registers the bundled font once per process.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    ok.then_some(()).ok_or(PlotError::Font)
}

/// An axis range (min, max).
type Range = (f64, f64);

/// Checks the series and returns the padded data ranges of x and y.
fn data_range(spec: &PlotSpec) -> Result<(Range, Range), PlotError> {
    let mut x_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y_range = (f64::INFINITY, f64::NEG_INFINITY);
    for s in spec.series {
        if s.x.len() != s.y.len() {
            return Err(PlotError::LengthMismatch {
                series: s.name.to_string(),
                x: s.x.len(),
                y: s.y.len(),
            });
        }
        for (index, (&x, &y)) in s.x.iter().zip(s.y).enumerate() {
            if !x.is_finite() || !y.is_finite() {
                return Err(PlotError::NotFinite {
                    series: s.name.to_string(),
                    index,
                });
            }
            x_range = (x_range.0.min(x), x_range.1.max(x));
            y_range = (y_range.0.min(y), y_range.1.max(y));
        }
    }
    if x_range.0 > x_range.1 {
        return Err(PlotError::NoData {
            title: spec.title.to_string(),
        });
    }
    Ok((padded(x_range), padded(y_range)))
}

/// Widens a range by 5% each side; a single value gets a visible span.
fn padded((lo, hi): Range) -> Range {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else if lo != 0.0 {
        0.1 * lo.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

/// Draws with `draw` into RGB pixels and writes them to `path` as a PNG
/// (by the `png` crate: plotters' own encoder brings the whole `image`
/// crate into the build).
fn write_png(
    path: &Path,
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let mut pixels = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    draw(&BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area())?;
    let failed = |reason: String| PlotError::Draw {
        path: path.display().to_string(),
        reason,
    };
    let file = std::fs::File::create(path).map_err(|e| failed(e.to_string()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), WIDTH, HEIGHT);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Adaptive filtering, as plotters' encoder had: a plot's flat areas
    // then compress to a fraction.
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header().map_err(|e| failed(e.to_string()))?;
    writer
        .write_image_data(&pixels)
        .and_then(|()| writer.finish())
        .map_err(|e| failed(e.to_string()))
}

/// Draws the series of `spec` as lines into a PNG at `path` and an SVG
/// beside it.
pub fn lines(path: &Path, spec: &PlotSpec) -> Result<(), PlotError> {
    lines_both(path, spec, false)
}

/// As [`lines`], with the y axis from zero and the legend at the lower right:
/// for amplitudes, whose curves sit near the top and whose size against zero
/// is the point (the source's Figure 2.8).
pub fn lines_from_zero(path: &Path, spec: &PlotSpec) -> Result<(), PlotError> {
    lines_both(path, spec, true)
}

fn lines_both(path: &Path, spec: &PlotSpec, from_zero: bool) -> Result<(), PlotError> {
    write_png(path, |root| {
        draw_lines(root, spec, &path.display().to_string(), from_zero)
    })?;
    let svg = svg_path(path);
    let thinned: Vec<(Vec<f64>, Vec<f64>)> = spec
        .series
        .iter()
        .map(|s| thinned(s.x, s.y, SVG_POINTS))
        .collect();
    let series: Vec<Series> = spec
        .series
        .iter()
        .zip(&thinned)
        .map(|(s, (x, y))| Series { name: s.name, x, y })
        .collect();
    let root = SVGBackend::new(&svg, (WIDTH, HEIGHT)).into_drawing_area();
    draw_lines(
        &root,
        &PlotSpec {
            series: &series,
            ..*spec
        },
        &svg.display().to_string(),
        from_zero,
    )
}

/// The SVG written beside the PNG at `path`.
pub fn svg_path(path: &Path) -> std::path::PathBuf {
    path.with_extension("svg")
}

/// Points per curve in an SVG: a page 1200 pixels wide shows no more.
const SVG_POINTS: usize = 4000;

/// At most about `max` points of the curve (x, y): the first and last
/// points and, in each of `max / 2` runs of consecutive points, the lowest
/// and the highest in their order, so peaks and envelopes survive.
fn thinned(x: &[f64], y: &[f64], max: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n <= max {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let runs = (max / 2).max(1);
    let mut keep: Vec<usize> = vec![0];
    for r in 0..runs {
        let (a, b) = (r * n / runs, ((r + 1) * n / runs).max(r * n / runs + 1));
        let run = a..b.min(n);
        let lo = run
            .clone()
            .min_by(|&i, &j| y[i].total_cmp(&y[j]))
            .unwrap_or(a);
        let hi = run.max_by(|&i, &j| y[i].total_cmp(&y[j])).unwrap_or(a);
        keep.extend(if lo <= hi { [lo, hi] } else { [hi, lo] });
    }
    keep.push(n - 1);
    keep.dedup();
    (
        keep.iter().map(|&i| x[i]).collect(),
        keep.iter().map(|&i| y[i]).collect(),
    )
}

/// A white picture with the title, the axes over the ranges and their labels.
fn chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    (x0, x1): Range,
    (y0, y1): Range,
) -> Result<
    ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    DrawingAreaErrorKind<DB::ErrorType>,
> {
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FAMILY, 30))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FAMILY, 18))
        .axis_desc_style((FAMILY, 22))
        .draw()?;
    Ok(chart)
}

/// Draws on any backend; `target` names it in errors.
fn draw_lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &PlotSpec,
    target: &str,
    from_zero: bool,
) -> Result<(), PlotError> {
    ensure_font()?;
    let ((x0, x1), (mut y0, y1)) = data_range(spec)?;
    if from_zero {
        y0 = y0.min(0.0);
    }
    let text = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::Draw {
        path: target.to_string(),
        reason: e.to_string(),
    };
    let mut chart = chart(
        root,
        spec.title,
        spec.x_label,
        spec.y_label,
        (x0, x1),
        (y0, y1),
    )
    .map_err(text)?;
    for (i, s) in spec.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let points = s.x.iter().copied().zip(s.y.iter().copied());
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))
            .map_err(text)?
            .label(s.name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
            });
    }
    chart
        .configure_series_labels()
        .label_font((FAMILY, 18))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(if from_zero {
            SeriesLabelPosition::LowerRight
        } else {
            SeriesLabelPosition::UpperRight
        })
        .draw()
        .map_err(text)?;
    root.present().map_err(text)
}

/// A scatter plot: one marker per point, coloured by a value (the speed
/// of a root locus) on the viridis scale, whose ends and a few steps
/// between are named in the legend; `lines` are drawn under the points
/// (e.g. the imaginary axis).
#[derive(Clone, Copy, Debug)]
pub struct ScatterSpec<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
    /// The value of each point, and its name with unit (`speed [m/s]`).
    pub value: &'a [f64],
    pub value_label: &'a str,
    pub lines: &'a [Series<'a>],
}

/// Draws `spec` into a PNG at `path` and an SVG beside it.
pub fn scatter(path: &Path, spec: &ScatterSpec) -> Result<(), PlotError> {
    write_png(path, |root| {
        draw_scatter(root, spec, &path.display().to_string())
    })?;
    let svg = svg_path(path);
    let root = SVGBackend::new(&svg, (WIDTH, HEIGHT)).into_drawing_area();
    draw_scatter(&root, spec, &svg.display().to_string())
}

/// Draws a scatter plot on any backend; `target` names it in errors.
fn draw_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &ScatterSpec,
    target: &str,
) -> Result<(), PlotError> {
    use plotters::style::colors::colormaps::ViridisRGB;
    ensure_font()?;
    if spec.value.len() != spec.x.len() {
        return Err(PlotError::LengthMismatch {
            series: spec.value_label.to_string(),
            x: spec.x.len(),
            y: spec.value.len(),
        });
    }
    if let Some(index) = spec.value.iter().position(|v| !v.is_finite()) {
        return Err(PlotError::NotFinite {
            series: spec.value_label.to_string(),
            index,
        });
    }
    let mut all = vec![Series {
        name: "points",
        x: spec.x,
        y: spec.y,
    }];
    all.extend_from_slice(spec.lines);
    let ((x0, x1), (y0, y1)) = data_range(&PlotSpec {
        title: spec.title,
        x_label: spec.x_label,
        y_label: spec.y_label,
        series: &all,
    })?;
    let (v0, v1) = spec
        .value
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let colour = |v: f64| {
        let h = if v1 > v0 { (v - v0) / (v1 - v0) } else { 0.5 };
        ViridisRGB.get_color(h as f32)
    };
    let text = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::Draw {
        path: target.to_string(),
        reason: e.to_string(),
    };
    let mut chart = chart(
        root,
        spec.title,
        spec.x_label,
        spec.y_label,
        (x0, x1),
        (y0, y1),
    )
    .map_err(text)?;
    for (i, s) in spec.lines.iter().enumerate() {
        let c = COLOURS[(i + 7) % COLOURS.len()];
        let points = s.x.iter().copied().zip(s.y.iter().copied());
        chart
            .draw_series(LineSeries::new(points, c.stroke_width(1)))
            .map_err(text)?;
    }
    chart
        .draw_series(
            spec.x
                .iter()
                .zip(spec.y)
                .zip(spec.value)
                .map(|((&x, &y), &v)| Circle::new((x, y), 3, colour(v).filled())),
        )
        .map_err(text)?;
    // The legend: the value scale in five steps.
    for k in 0..5 {
        let v = v0 + (v1 - v0) * k as f64 / 4.0;
        let c = colour(v);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(text)?
            .label(format!("{} {v:.2}", spec.value_label))
            .legend(move |(x, y)| Circle::new((x + 12, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .label_font((FAMILY, 18))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(text)?;
    root.present().map_err(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec_of<'a>(series: &'a [Series<'a>]) -> PlotSpec<'a> {
        PlotSpec {
            title: "Force against displacement",
            x_label: "bolster displacement [mm]",
            y_label: "vertical force [kN]",
            series,
        }
    }

    /// Renders into memory and returns the RGB pixels.
    fn render(spec: &PlotSpec) -> Vec<u8> {
        let mut pixels = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area();
            draw_lines(&root, spec, "memory", false).unwrap();
        }
        pixels
    }

    fn count(pixels: &[u8], wanted: impl Fn(u8, u8, u8) -> bool) -> usize {
        pixels
            .chunks(3)
            .filter(|p| wanted(p[0], p[1], p[2]))
            .count()
    }

    #[test]
    fn each_series_is_drawn_in_its_colour_and_text_is_rendered() {
        let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
        let sine: Vec<f64> = x.iter().map(|t| t.sin()).collect();
        let cosine: Vec<f64> = x.iter().map(|t| t.cos()).collect();
        let series = [
            Series {
                name: "sin",
                x: &x,
                y: &sine,
            },
            Series {
                name: "cos",
                x: &x,
                y: &cosine,
            },
        ];
        let pixels = render(&spec_of(&series));
        for colour in &COLOURS[..2] {
            let n = count(&pixels, |r, g, b| {
                (r, g, b) == (colour.0, colour.1, colour.2)
            });
            // A 2 px line across ~1000 px of width: at least a thousand pixels.
            assert!(n > 1000, "{colour:?}: {n} pixels");
        }
        // Glyphs: dark pixels in the caption band above the plot area (the
        // mesh and axes start below it), so the bundled font was used.
        let band = &pixels[..(WIDTH * 50 * 3) as usize];
        let dark = count(band, |r, g, b| r < 80 && g < 80 && b < 80);
        assert!(dark > 200, "title has {dark} dark pixels");
    }

    #[test]
    fn bad_series_are_refused_with_their_name() {
        let x = [0.0, 1.0];
        let short = [0.0];
        let nan = [0.0, f64::NAN];
        let root_spec = |s: &[Series]| data_range(&spec_of(s)).unwrap_err().to_string();
        assert_eq!(
            root_spec(&[Series {
                name: "Kc = 58 MN/m",
                x: &x,
                y: &short
            }]),
            "plot series 'Kc = 58 MN/m': 2 x values but 1 y values"
        );
        assert!(root_spec(&[Series {
            name: "a",
            x: &x,
            y: &nan
        }])
        .contains("not finite"));
        assert!(root_spec(&[]).contains("no data"));
    }

    #[test]
    fn a_scatter_refuses_a_value_it_cannot_colour() {
        let path = std::env::temp_dir().join(format!("scatter-{}.png", std::process::id()));
        let spec = |value: &'static [f64]| ScatterSpec {
            title: "Root locus",
            x_label: "real part [1/s]",
            y_label: "damped frequency [Hz]",
            x: &[-1.0, 0.5],
            y: &[1.0, 2.0],
            value,
            value_label: "speed [m/s]",
            lines: &[],
        };
        let err = scatter(&path, &spec(&[5.0, f64::NAN])).unwrap_err();
        assert!(err.to_string().contains("speed [m/s]"), "{err}");
        assert!(
            scatter(&path, &spec(&[5.0])).is_err(),
            "one value per point"
        );
        scatter(&path, &spec(&[5.0, 40.0])).unwrap();
        assert!(
            std::fs::metadata(&path).unwrap().len() > 10_000,
            "a drawn picture"
        );
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn a_constant_series_gets_a_visible_range() {
        assert_eq!(padded((2.0, 2.0)), (1.8, 2.2));
        assert_eq!(padded((0.0, 0.0)), (-1.0, 1.0));
        assert_eq!(padded((0.0, 10.0)), (-0.5, 10.5));
    }
}
