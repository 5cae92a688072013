//! SVG plots of a report, drawn with plotters into strings so that the page
//! can inline them.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use models::{Params, Sample, Trajectory};

use compare::convergence::{Point, Study};
use compare::difference::PerQuantity;
use compare::shadow::Shadow;

const WIDTH: u32 = 900;
const HEIGHT: u32 = 420;
/// Lines are thinned to about this many points: enough for a smooth curve
/// at this width, and it keeps each inline SVG small.
const MAX_POINTS: usize = 1500;
/// Errors below this are drawn at it on log axes (exact zeros occur).
const LOG_FLOOR: f64 = 1e-16;

/// The engine's colour from the registry, so every plot reads alike.
fn engine_color(engine: &str) -> RGBColor {
    let (r, g, b) = crate::engines::color(engine);
    RGBColor(r, g, b)
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type LogChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

fn thin(samples: &[Sample]) -> impl Iterator<Item = &Sample> {
    let every = samples.len().div_ceil(MAX_POINTS).max(1);
    samples
        .iter()
        .enumerate()
        .filter(move |(i, _)| i % every == 0 || *i + 1 == samples.len())
        .map(|(_, s)| s)
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

/// A figure plotters could not draw: its backend's error, as plotters
/// reports it (its error types are generic over the backend, so the text
/// is what can be kept).
#[derive(Debug, thiserror::Error)]
#[error("plotting failed: {0}")]
pub struct PlotError(String);

/// A report whose figure cannot be drawn is a run that could not finish.
impl From<PlotError> for crate::error::CliError {
    fn from(e: PlotError) -> Self {
        crate::error::CliError::Run(e.to_string())
    }
}

fn draw_err(e: impl std::fmt::Debug) -> PlotError {
    PlotError(format!("{e:?}"))
}

/// The tail's path for every engine, and the landfish drawn from the
/// reference at evenly timed snapshots (as in the paper's Figs 3, 5, 7, 10).
pub fn trajectory(
    params: &Params,
    runs: &[&Trajectory],
    snapshots: usize,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, WIDTH * 2 / 3)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let points = runs.iter().flat_map(|t| {
            t.samples.iter().flat_map(|s| {
                let (hx, hy) = s.state.head_position(params);
                let (wx, wy) = s.state.wheel_position(params);
                [(s.state.x, s.state.y), (hx, hy), (wx, wy)]
            })
        });
        let pts: Vec<(f64, f64)> = points.collect();
        let (x0, x1) = range(pts.iter().map(|p| p.0));
        let (y0, y1) = range(pts.iter().map(|p| p.1));
        // Equal scales on both axes, so the landfish is not distorted.
        let aspect = (WIDTH as f64 - 80.0) / (WIDTH as f64 * 2.0 / 3.0 - 60.0);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let half_h = ((y1 - y0) / 2.0).max((x1 - x0) / 2.0 / aspect);
        let half_w = half_h * aspect;
        let mut chart = ChartBuilder::on(&root)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(cx - half_w..cx + half_w, cy - half_h..cy + half_h)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .draw()
            .map_err(draw_err)?;
        for t in runs {
            engine_line(
                &mut chart,
                &t.engine,
                thin(&t.samples).map(|s| (s.state.x, s.state.y)),
            )?;
        }
        if let Some(reference) = runs.first() {
            draw_snapshots(&mut chart, params, reference, snapshots)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// One engine's line in its colour, with its legend entry.
fn engine_line<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    engine: &str,
    points: impl IntoIterator<Item = (f64, f64)>,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let color = engine_color(engine);
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(2)))
        .map_err(draw_err)?
        .label(engine)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}

/// The legend box every plot shares.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(draw_err)
}

fn draw_snapshots(
    chart: &mut Chart,
    params: &Params,
    run: &Trajectory,
    count: usize,
) -> Result<(), PlotError> {
    let n = run.samples.len();
    for k in 0..count {
        let s = &run.samples[(k * (n - 1)) / (count - 1).max(1)].state;
        let shade = RGBColor(90, 90, 90).mix(0.35 + 0.65 * k as f64 / (count - 1).max(1) as f64);
        let tail = (s.x, s.y);
        let head = s.head_position(params);
        let wheel = s.wheel_position(params);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![wheel, tail],
                shade.stroke_width(4),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![tail, head],
                shade.stroke_width(2),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series([
                Circle::new(head, 4, shade.filled()),
                Circle::new(wheel, 3, RED.mix(0.7).filled()),
            ])
            .map_err(draw_err)?;
    }
    Ok(())
}

/// One quantity against t with every engine overlaid; samples where an
/// engine has no value (`None`) are left out of its line.
pub fn against_time(
    title: &str,
    y_label: &str,
    runs: &[&Trajectory],
    value: impl Fn(&Sample) -> Option<f64> + Copy,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let t_end = runs.iter().map(|t| t.last().state.t).fold(0.0, f64::max);
        let (y0, y1) = range(runs.iter().flat_map(|t| t.samples.iter().filter_map(value)));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end.max(1e-9), y0..y1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(y_label)
            .draw()
            .map_err(draw_err)?;
        for t in runs {
            engine_line(
                &mut chart,
                &t.engine,
                thin(&t.samples).filter_map(|s| Some((s.state.t, value(s)?))),
            )?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Error against the reference over time, on a log axis: max of |ΔJ_LT|,
/// |ΔJ_RW|, |Δθ| at each sample.
pub fn error_against_time(
    reference: &Trajectory,
    runs: &[&Trajectory],
) -> Result<String, PlotError> {
    let series: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|t| {
            let pts = t
                .samples
                .iter()
                .zip(&reference.samples)
                .map(|(a, b)| (a.state.t, PerQuantity::between(a, b).momentum_heading()))
                .collect();
            (t.engine.clone(), pts)
        })
        .collect();
    let t_end = reference.last().state.t;
    log_against_time(
        "error against the reference",
        "max |ΔJ_LT|, |ΔJ_RW|, |Δθ|",
        t_end,
        &series,
    )
}

/// Each engine's shadow-window errors against the window's start, on a log
/// axis.
pub fn shadow_windows(t_end: f64, shadows: &[(&str, &Shadow)]) -> Result<String, PlotError> {
    let series: Vec<(String, Vec<(f64, f64)>)> = shadows
        .iter()
        .map(|(engine, s)| {
            let pts = s.windows.iter().map(|w| (w.start, w.error)).collect();
            (engine.to_string(), pts)
        })
        .collect();
    log_against_time(
        "shadow windows: error over each window against the reference restarted there",
        "window's max |ΔJ_LT|, |ΔJ_RW|, |Δθ|",
        t_end,
        &series,
    )
}

/// Lines of (t, value) per engine on a log value axis; values below
/// [`LOG_FLOOR`] are drawn at it.
fn log_against_time(
    caption: &str,
    y_desc: &str,
    t_end: f64,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let floored = |v: f64| v.max(LOG_FLOOR);
        let (lo, hi) = log_range(
            series
                .iter()
                .flat_map(|(_, p)| p.iter().map(|q| floored(q.1))),
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end.max(1e-9), (lo..hi).log_scale())
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(y_desc)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(draw_err)?;
        for (engine, pts) in series {
            let every = pts.len().div_ceil(MAX_POINTS).max(1);
            engine_line(
                &mut chart,
                engine,
                pts.iter().step_by(every).map(|&(t, v)| (t, floored(v))),
            )?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return (1e-16, 1.0);
    }
    (lo / 3.0, hi * 3.0)
}

/// Log–log plot of one pair of study values per engine: error against dt,
/// or error against cost.
pub fn log_log(
    title: &str,
    x_label: &str,
    studies: &[Study],
    point: impl Fn(&Point) -> Option<(f64, f64)> + Copy,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let all: Vec<(f64, f64)> = studies
            .iter()
            .flat_map(|s| s.points.iter().filter_map(point))
            .map(|(x, y)| (x, y.max(LOG_FLOOR)))
            .collect();
        let (x0, x1) = log_range(all.iter().map(|p| p.0));
        let (y0, y1) = log_range(all.iter().map(|p| p.1));
        let mut chart: LogChart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("max |ΔJ_LT|, |ΔJ_RW|, |Δθ|")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(draw_err)?;
        for s in studies {
            let color = engine_color(&s.engine);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter_map(point)
                .map(|(x, y)| (x, y.max(LOG_FLOOR)))
                .collect();
            engine_line(&mut chart, &s.engine, pts.clone())?;
            chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled())))
                .map_err(draw_err)?;
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// A map of one figure over a two-axis sweep.
pub struct Heatmap<'a> {
    pub title: &'a str,
    /// The second axis, across (its name and each column's label).
    pub x: (&'a str, &'a [String]),
    /// The first axis, up (its name and each row's label).
    pub y: (&'a str, &'a [String]),
    /// Row-major from the first row (y) and column (x): cell index
    /// y_index·columns + x_index, as sweeps number their cells. `None`
    /// where the figure is missing (the run did not finish).
    pub values: &'a [Option<f64>],
    /// What the colour bar measures, with its unit.
    pub scale: &'a str,
}

const MAP_WIDTH: u32 = 460;
const MAP_HEIGHT: u32 = 360;
/// The colour bar's strip and its labels.
const BAR_WIDTH: u32 = 130;
const MISSING: RGBColor = RGBColor(215, 215, 215);

/// `map` as an SVG heatmap (viridis, the colour bar at the right, cells
/// without a value grey).
pub fn heatmap(map: &Heatmap) -> Result<String, PlotError> {
    let (columns, rows) = (map.x.1.len(), map.y.1.len());
    let (lo, hi) = {
        let present = map.values.iter().flatten().copied();
        let (lo, hi) = present.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if lo > hi {
            (0.0, 1.0)
        } else if hi - lo < 1e-300 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    };
    let color = |v: f64| ViridisRGB::get_color_normalized(v, lo, hi);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (MAP_WIDTH, MAP_HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (plot, bar) = root.split_horizontally(MAP_WIDTH - BAR_WIDTH);

        let mut chart = ChartBuilder::on(&plot)
            .caption(map.title, ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(-0.5..columns as f64 - 0.5, -0.5..rows as f64 - 0.5)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(columns)
            .y_labels(rows)
            .x_label_formatter(&|v| tick(map.x.1, *v))
            .y_label_formatter(&|v| tick(map.y.1, *v))
            .x_desc(map.x.0)
            .y_desc(map.y.0)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .draw()
            .map_err(draw_err)?;
        chart
            .draw_series(map.values.iter().enumerate().map(|(i, v)| {
                let (row, column) = ((i / columns) as f64, (i % columns) as f64);
                let fill = v.map_or(MISSING, color);
                Rectangle::new(
                    [(column - 0.5, row - 0.5), (column + 0.5, row + 0.5)],
                    fill.filled(),
                )
            }))
            .map_err(draw_err)?;
        let mut strip = ChartBuilder::on(&bar)
            .margin_top(30)
            .margin_bottom(48)
            .margin_right(14)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(draw_err)?;
        strip
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(5)
            .y_label_formatter(&|v| bar_label(*v, hi - lo))
            .y_label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 12))
            .y_desc(map.scale)
            .draw()
            .map_err(draw_err)?;
        const STEPS: usize = 64;
        strip
            .draw_series((0..STEPS).map(|k| {
                let a = lo + (hi - lo) * k as f64 / STEPS as f64;
                let b = lo + (hi - lo) * (k + 1) as f64 / STEPS as f64;
                Rectangle::new([(0.0, a), (1.0, b)], color(0.5 * (a + b)).filled())
            }))
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// The label of the row or column at `v`, blank between them.
fn tick(labels: &[String], v: f64) -> String {
    let i = v.round();
    if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
        labels[i as usize].clone()
    } else {
        String::new()
    }
}

/// A colour-bar label with as many decimals as the bar's span needs.
fn bar_label(v: f64, span: f64) -> String {
    let decimals = (2.0 - span.abs().max(1e-300).log10().floor()).clamp(0.0, 12.0) as usize;
    format!("{v:.decimals$}")
}

/// What a point of a settings map is, for its marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SettingKind {
    /// The engine at the harness's default settings.
    Default,
    /// `mujoco[defaults]`: what an off-the-shelf MJCF gets.
    MujocoDefaults,
    Other,
}

/// One engine setting on a settings map: its cost (CPU s per simulated s)
/// and model error, and whether it is on the Pareto front.
pub struct SettingPoint {
    pub cost: f64,
    pub model_error: f64,
    pub kind: SettingKind,
    pub on_front: bool,
}

/// Cost against model error on log axes, the Pareto front (the settings no
/// other is both cheaper and closer to the paper's model) joined by a
/// line, the default and MuJoCo's defaults marked.
pub fn pareto(title: &str, points: &[SettingPoint]) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let y = |p: &SettingPoint| p.model_error.max(LOG_FLOOR);
        let (x0, x1) = log_range(points.iter().map(|p| p.cost));
        let (y0, y1) = log_range(points.iter().map(y));
        let mut chart: LogChart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("CPU time per simulated second (s/s)")
            .y_desc("model error (dt → 0)")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(draw_err)?;
        let mut front: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.on_front)
            .map(|p| (p.cost, y(p)))
            .collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(LineSeries::new(front, grey.stroke_width(2)))
            .map_err(draw_err)?
            .label("Pareto front")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2))
            });
        let of = |kind: SettingKind| points.iter().filter(move |p| p.kind == kind);
        let blue = RGBColor(31, 119, 180);
        chart
            .draw_series(
                of(SettingKind::Other).map(|p| Circle::new((p.cost, y(p)), 4, blue.filled())),
            )
            .map_err(draw_err)?
            .label("a setting")
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue.filled()));
        let red = RGBColor(214, 39, 40);
        chart
            .draw_series(
                of(SettingKind::Default)
                    .map(|p| TriangleMarker::new((p.cost, y(p)), 7, red.filled())),
            )
            .map_err(draw_err)?
            .label("the harness's default")
            .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, red.filled()));
        let black = BLACK;
        chart
            .draw_series(
                of(SettingKind::MujocoDefaults)
                    .map(|p| Cross::new((p.cost, y(p)), 7, black.stroke_width(2))),
            )
            .map_err(draw_err)?
            .label("mujoco[defaults]")
            .legend(move |(x, y)| Cross::new((x + 10, y), 7, black.stroke_width(2)));
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}
