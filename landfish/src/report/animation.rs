//! The landfish in motion: one scenario's runs on every engine as a
//! self-contained animated SVG (SMIL: no scripts, plays offline in a
//! browser), each engine's links and wheel in its colour over the same
//! clock, with a time readout. A viewer that does not animate shows the
//! still frame the elements are written in: every engine at the end of the
//! run, over the paths it took.
//!
//! Written by hand rather than with plotters, which draws still images
//! only; the page is in the world frame (x right, y up, in m).

use std::fmt::Write;

use models::{Params, State, Trajectory};

/// Frames per animation: enough for smooth motion at a few frames a second
/// of simulated time, small enough to keep the page light (about 6 kB an
/// engine).
const FRAMES: usize = 80;
/// How long one pass of the animation plays (s).
const PLAY: f64 = 12.0;
/// Time readouts shown in turn.
const READOUTS: usize = 20;
const WIDTH: f64 = 900.0;
const HEIGHT: f64 = 600.0;

/// The animated SVG of `runs` (the reference first) of a scenario with
/// these parameters.
pub fn animation(title: &str, params: &Params, runs: &[&Trajectory]) -> String {
    let points: Vec<(f64, f64)> = runs
        .iter()
        .flat_map(|t| t.samples.iter())
        .flat_map(|s| {
            let st = &s.state;
            [
                (st.x, st.y),
                st.head_position(params),
                st.wheel_position(params),
            ]
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = points.iter().fold(
        (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
        |(a, b, c, d), (x, y)| (a.min(*x), b.max(*x), c.min(*y), d.max(*y)),
    );
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
        (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
    }
    // Equal scales, a margin of 5 % and room for the title and legend.
    let pad = 0.05 * (x1 - x0).max(y1 - y0).max(1e-6);
    let (w, h) = (x1 - x0 + 2.0 * pad, y1 - y0 + 2.0 * pad);
    let scale = (WIDTH / w).min((HEIGHT - 60.0) / h);
    let px = |x: f64| (x - x0 + pad) * scale;
    let py = |y: f64| 40.0 + (y1 + pad - y) * scale;
    let stroke = (0.004 * w.max(h) * scale).clamp(1.5, 4.0);

    let mut svg = String::new();
    let _ = writeln!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" viewBox=\"0 0 {WIDTH} {HEIGHT}\" class=\"animation\">"
    );
    let _ = writeln!(svg, "<title>{}</title>", super::markup::escape(title));
    let _ = writeln!(
        svg,
        "<rect width=\"{WIDTH}\" height=\"{HEIGHT}\" fill=\"white\"/>"
    );
    let _ = writeln!(
        svg,
        "<text x=\"10\" y=\"20\" font-family=\"sans-serif\" font-size=\"15\">{}</text>",
        super::markup::escape(title)
    );
    let duration = runs.first().map_or(0.0, |t| t.last().state.t);
    for (i, run) in runs.iter().enumerate() {
        let (r, g, b) = crate::engines::color(&run.engine);
        let color = format!("rgb({r},{g},{b})");
        let samples = &run.samples;
        // The path, faint, as a still trace.
        let every = samples.len().div_ceil(400).max(1);
        let path: Vec<String> = samples
            .iter()
            .step_by(every)
            .chain(samples.last())
            .map(|s| format!("{:.1},{:.1}", px(s.state.x), py(s.state.y)))
            .collect();
        let _ = writeln!(
            svg,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{color}\" stroke-opacity=\"0.35\" stroke-width=\"1\"/>",
            path.join(" ")
        );
        // The frames: the run's samples at evenly spaced times.
        let frames: Vec<&State> = (0..FRAMES)
            .map(|k| &samples[k * (samples.len() - 1) / (FRAMES - 1)].state)
            .collect();
        let last = *frames.last().expect("FRAMES > 0");
        let at = |f: &dyn Fn(&State) -> f64| -> String {
            frames
                .iter()
                .map(|s| format!("{:.1}", f(s)))
                .collect::<Vec<_>>()
                .join(";")
        };
        let animate = |attribute: &str, f: &dyn Fn(&State) -> f64| {
            format!(
                "<animate attributeName=\"{attribute}\" dur=\"{PLAY}s\" repeatCount=\"indefinite\" values=\"{}\"/>",
                at(f)
            )
        };
        let wheel = |s: &State| s.wheel_position(params);
        let head = |s: &State| s.head_position(params);
        let link = |from: &dyn Fn(&State) -> (f64, f64),
                    to: &dyn Fn(&State) -> (f64, f64),
                    width: f64| {
            let (a, b) = (from(last), to(last));
            format!(
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{color}\" stroke-width=\"{width:.1}\" stroke-linecap=\"round\">{}{}{}{}</line>",
                px(a.0),
                py(a.1),
                px(b.0),
                py(b.1),
                animate("x1", &|s| px(from(s).0)),
                animate("y1", &|s| py(from(s).1)),
                animate("x2", &|s| px(to(s).0)),
                animate("y2", &|s| py(to(s).1)),
            )
        };
        let tail = |s: &State| (s.x, s.y);
        let _ = writeln!(svg, "<g class=\"engine\">");
        let _ = writeln!(svg, "{}", link(&wheel, &tail, 2.0 * stroke));
        let _ = writeln!(svg, "{}", link(&tail, &head, stroke));
        let (wx, wy) = wheel(last);
        let _ = writeln!(
            svg,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" fill=\"{color}\">{}{}</circle>",
            px(wx),
            py(wy),
            1.5 * stroke,
            animate("cx", &|s| px(wheel(s).0)),
            animate("cy", &|s| py(wheel(s).1)),
        );
        let _ = writeln!(svg, "</g>");
        // The legend, down the right edge.
        let _ = writeln!(
            svg,
            "<text x=\"{:.0}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"13\" fill=\"{color}\">{}</text>",
            WIDTH - 170.0,
            20 + 16 * i,
            super::markup::escape(&run.engine),
        );
    }
    // The time readout: one text a slot, visible in its slot only; the
    // still frame shows the end time.
    for k in 0..READOUTS {
        let t = duration * k as f64 / READOUTS as f64;
        let (from, to) = (k as f64 / READOUTS as f64, (k + 1) as f64 / READOUTS as f64);
        let _ = writeln!(
            svg,
            "<text x=\"10\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"14\" visibility=\"hidden\">t = {t:.1} s<animate attributeName=\"visibility\" dur=\"{PLAY}s\" repeatCount=\"indefinite\" calcMode=\"discrete\" keyTimes=\"0;{from:.3};{to:.3}\" values=\"hidden;visible;hidden\"/></text>",
            HEIGHT - 12.0
        );
    }
    let _ = writeln!(
        svg,
        "<text x=\"10\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"14\">t = {duration:.1} s<set attributeName=\"visibility\" to=\"hidden\" begin=\"0s\"/></text>",
        HEIGHT - 12.0
    );
    svg.push_str("</svg>\n");
    svg
}
