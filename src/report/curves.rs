//! A measured curve (`result::CurveResult`) as a small SVG plot: the lecture's formula dashed,
//! the student's program solid, against the curve's input. Written by hand as the bench's plot
//! is (no font library); report.html embeds it, and `check --out` and `grade --out` write one file
//! per curve in the submission's folder (`curve-diffuse.svg`).
//!
//! Tests: `tests/report.rs`.

use std::fmt::Write;

use crate::result::CurveResult;

const WIDTH: f64 = 300.0;
const HEIGHT: f64 = 190.0;
const LEFT: f64 = 42.0;
const RIGHT: f64 = 12.0;
const TOP: f64 = 34.0;
const BOTTOM: f64 = 34.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Ticks at a round step covering `[min, max]`.
fn ticks(min: f64, max: f64) -> Vec<f64> {
    let span = (max - min).max(1e-9);
    let raw = span / 4.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|factor| factor * magnitude)
        .find(|step| span / step <= 5.0)
        .unwrap_or(10.0 * magnitude);
    let first = (min / step).ceil() as i64;
    let last = (max / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn number(value: f64) -> String {
    let text = format!("{value:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_owned() } else { text.to_owned() }
}

/// The range a plot of `curve` shows: `[x_min, x_max, y_min, y_max]`, the inputs' span and
/// the finite values' span with 0 and 1 always inside (the report's SVG and the viewer's plot
/// draw the same range).
pub fn bounds(curve: &CurveResult) -> [f64; 4] {
    let xs = curve.points.iter().map(|p| p.0);
    let ys = curve.points.iter().flat_map(|p| [Some(p.1), p.2]).flatten().filter(|y| y.is_finite());
    [
        xs.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
        ys.clone().fold(0.0, f64::min),
        ys.fold(1.0, f64::max),
    ]
}

/// The plot of `curve`, a standalone SVG document (`<svg>` with its namespace).
pub fn svg(curve: &CurveResult) -> String {
    svg_labelled(curve, ["lecture", "yours"])
}

/// [`svg`] with other names for the dashed and the solid curve (a figure of the docs).
pub fn svg_labelled(curve: &CurveResult, labels: [&str; 2]) -> String {
    let [x_min, x_max, y_min, y_max] = bounds(curve);
    let pad = (y_max - y_min) * 0.05;
    let (y_min, y_max) = (y_min - pad, y_max + pad);
    let px = |x: f64| LEFT + (x - x_min) / (x_max - x_min).max(1e-12) * (WIDTH - LEFT - RIGHT);
    let py = |y: f64| TOP + (y_max - y) / (y_max - y_min) * (HEIGHT - TOP - BOTTOM);
    let mut out = String::new();
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="{FONT}" font-size="10" role="img"><title>{quantity} against {input}: the lecture's {formula} and your program's</title>"##,
        quantity = curve.quantity,
        input = curve.input,
        formula = crate::report::html::escape_html(&curve.formula),
    );
    let _ = write!(out, r##"<rect width="{WIDTH}" height="{HEIGHT}" fill="#fff"/>"##);
    let _ = write!(
        out,
        r##"<text x="{LEFT}" y="14" font-size="11" font-weight="bold">{} against {}</text>"##,
        curve.quantity, curve.input
    );
    for x in ticks(x_min, x_max) {
        let _ = write!(
            out,
            r##"<line x1="{0:.1}" y1="{TOP}" x2="{0:.1}" y2="{1:.1}" stroke="#eee"/><text x="{0:.1}" y="{2:.1}" text-anchor="middle" fill="#555">{3}</text>"##,
            px(x),
            HEIGHT - BOTTOM,
            HEIGHT - BOTTOM + 12.0,
            number(x)
        );
    }
    for y in ticks(y_min, y_max) {
        let _ = write!(
            out,
            r##"<line x1="{LEFT}" y1="{0:.1}" x2="{1:.1}" y2="{0:.1}" stroke="{3}"/><text x="{2:.1}" y="{4:.1}" text-anchor="end" fill="#555">{5}</text>"##,
            py(y),
            WIDTH - RIGHT,
            LEFT - 4.0,
            if y == 0.0 { "#bbb" } else { "#eee" },
            py(y) + 3.5,
            number(y)
        );
    }
    let _ = write!(
        out,
        r##"<text x="{0:.1}" y="{1:.1}" text-anchor="middle" fill="#333">{2}</text>"##,
        (LEFT + WIDTH - RIGHT) / 2.0,
        HEIGHT - 4.0,
        curve.input
    );
    let line = |points: Vec<(f64, f64)>, style: &str| {
        let mut segments = String::new();
        let mut path = String::new();
        for (x, y) in points {
            let _ = write!(
                path,
                "{}{:.1},{:.1}",
                if path.is_empty() { "M" } else { " L" },
                px(x),
                py(y)
            );
        }
        if !path.is_empty() {
            let _ = write!(segments, r##"<path d="{path}" fill="none" {style}/>"##);
        }
        segments
    };
    out.push_str(&line(
        curve.points.iter().filter(|p| p.1.is_finite()).map(|p| (p.0, p.1)).collect(),
        r##"stroke="#777" stroke-width="2" stroke-dasharray="5 3""##,
    ));
    // The student's curve, broken where nothing could be read.
    let mut run: Vec<(f64, f64)> = Vec::new();
    for point in &curve.points {
        match point.2 {
            Some(y) if y.is_finite() => run.push((point.0, y)),
            _ => out.push_str(&line(
                std::mem::take(&mut run),
                r##"stroke="#d9480f" stroke-width="2""##,
            )),
        }
    }
    out.push_str(&line(run, r##"stroke="#d9480f" stroke-width="2""##));
    let legend_x = WIDTH - RIGHT - 150.0;
    let _ = write!(
        out,
        r##"<line x1="{0:.1}" y1="24" x2="{1:.1}" y2="24" stroke="#777" stroke-width="2" stroke-dasharray="5 3"/><text x="{2:.1}" y="27">{6}</text><line x1="{3:.1}" y1="24" x2="{4:.1}" y2="24" stroke="#d9480f" stroke-width="2"/><text x="{5:.1}" y="27">{7}</text>"##,
        legend_x,
        legend_x + 16.0,
        legend_x + 20.0,
        legend_x + 72.0,
        legend_x + 88.0,
        legend_x + 92.0,
        crate::report::html::escape_html(labels[0]),
        crate::report::html::escape_html(labels[1]),
    );
    out.push_str("</svg>");
    out
}
