//! The bench report as one SVG, written by hand: time per submission against disagreement with
//! `exact` per preset (the trade), and the growth curves as small multiples below it.
//! Hand-written rather than through plotters: plotters lays out text through a system font
//! library loaded at run time (`ttf`) or a font embedded in the binary (`ab_glyph`), and this
//! plot needs neither (README: Decisions where the design is silent).

use std::fmt::Write;

use super::{BenchReport, preset_name};
use crate::grade::Quality;

const WIDTH: f64 = 960.0;
const HEIGHT: f64 = 720.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// One axis: its data range, linear or logarithmic.
#[derive(Debug, Clone, Copy)]
struct Axis {
    min: f64,
    max: f64,
    log: bool,
}

impl Axis {
    /// An axis over `values` (non-positive values are left out of a log axis), padded a little.
    fn over(values: impl IntoIterator<Item = f64>, log: bool, from_zero: bool) -> Axis {
        let values: Vec<f64> =
            values.into_iter().filter(|v| v.is_finite() && (!log || *v > 0.0)).collect();
        let (mut min, mut max) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        if !min.is_finite() {
            (min, max) = if log { (0.1, 10.0) } else { (0.0, 1.0) };
        }
        if log {
            if max / min < 1.5 {
                (min, max) = (min / 1.5, max * 1.5);
            }
            Axis { min: min / 1.25, max: max * 1.25, log }
        } else {
            if from_zero {
                min = min.min(0.0);
            }
            if max - min < 1e-12 {
                max = min + 1.0;
            }
            let pad = (max - min) * 0.08;
            Axis { min: if from_zero { min } else { min - pad }, max: max + pad, log }
        }
    }

    fn fraction(&self, value: f64) -> f64 {
        if self.log {
            (value.max(f64::MIN_POSITIVE).ln() - self.min.ln()) / (self.max.ln() - self.min.ln())
        } else {
            (value - self.min) / (self.max - self.min)
        }
    }

    /// Tick values inside the range: decades with 2 and 5 between them on a log axis (all
    /// integers 1 to 9 when the range spans less than a decade), 1-2-5 steps on a linear one.
    fn ticks(&self) -> Vec<f64> {
        let inside =
            |value: &f64| *value >= self.min * (1.0 - 1e-9) && *value <= self.max * (1.0 + 1e-9);
        if self.log {
            let (first, last) = (self.min.log10().floor() as i32, self.max.log10().ceil() as i32);
            // Decades alone if that gives three ticks, else with 2 and 5, else every integer.
            let sets: [(&[f64], usize); 3] = [
                (&[1.0], 3),
                (&[1.0, 2.0, 5.0], 2),
                (&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 0),
            ];
            for (multipliers, enough) in sets {
                let ticks: Vec<f64> = (first..=last)
                    .flat_map(|decade| multipliers.iter().map(move |m| m * 10f64.powi(decade)))
                    .filter(inside)
                    .collect();
                if ticks.len() >= enough {
                    return ticks;
                }
            }
            Vec::new()
        } else {
            let raw = (self.max - self.min) / 4.0;
            let magnitude = 10f64.powf(raw.log10().floor());
            let step = [1.0, 2.0, 5.0, 10.0]
                .iter()
                .map(|m| m * magnitude)
                .find(|step| *step >= raw)
                .unwrap_or(magnitude * 10.0);
            let mut ticks = Vec::new();
            let mut value = (self.min / step).ceil() * step;
            while value <= self.max + step * 1e-9 {
                ticks.push(if value.abs() < step * 1e-9 { 0.0 } else { value });
                value += step;
            }
            ticks
        }
    }
}

/// A short label for a tick value: 1k, 10M, 0.05, 2.5.
fn tick_label(value: f64) -> String {
    let trim = |text: String| {
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        }
    };
    let magnitude = value.abs();
    if magnitude >= 1e6 {
        format!("{}M", trim(format!("{:.1}", value / 1e6)))
    } else if magnitude >= 1e4 {
        format!("{}k", trim(format!("{:.1}", value / 1e3)))
    } else if magnitude >= 1.0 || magnitude == 0.0 {
        trim(format!("{value:.1}"))
    } else {
        trim(format!("{value:.3}"))
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A plotting rectangle in pixels, with its two axes.
struct Panel {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    x: Axis,
    y: Axis,
    /// Ticks on the x axis other than the axis's own (the measured sizes).
    x_ticks: Option<Vec<f64>>,
}

impl Panel {
    fn px(&self, value: f64) -> f64 {
        self.left + self.x.fraction(value) * self.width
    }

    fn py(&self, value: f64) -> f64 {
        self.top + (1.0 - self.y.fraction(value)) * self.height
    }

    /// The frame, grid, ticks, title and axis labels.
    fn draw_axes(&self, svg: &mut String, title: &str, x_label: &str, y_label: &str) {
        let (left, top, right, bottom) =
            (self.left, self.top, self.left + self.width, self.top + self.height);
        let _ = writeln!(
            svg,
            r##"<text x="{left:.1}" y="{:.1}" font-size="14" font-weight="bold">{}</text>"##,
            top - 10.0,
            escape(title)
        );
        for tick in self.x_ticks.clone().unwrap_or_else(|| self.x.ticks()) {
            let x = self.px(tick);
            let _ = writeln!(
                svg,
                r##"<line x1="{x:.1}" y1="{top:.1}" x2="{x:.1}" y2="{bottom:.1}" stroke="#e4e4e4"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle" fill="#444">{}</text>"##,
                bottom + 14.0,
                tick_label(tick)
            );
        }
        for tick in self.y.ticks() {
            let y = self.py(tick);
            let _ = writeln!(
                svg,
                r##"<line x1="{left:.1}" y1="{y:.1}" x2="{right:.1}" y2="{y:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end" fill="#444">{}</text>"##,
                left - 5.0,
                y + 4.0,
                tick_label(tick)
            );
        }
        let _ = writeln!(
            svg,
            r##"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#888"/>"##,
            self.width, self.height
        );
        let _ = writeln!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#222">{}</text>"##,
            left + self.width / 2.0,
            bottom + 32.0,
            escape(x_label)
        );
        let (label_x, label_y) = (left - 42.0, top + self.height / 2.0);
        let _ = writeln!(
            svg,
            r##"<text x="{label_x:.1}" y="{label_y:.1}" font-size="12" text-anchor="middle" fill="#222" transform="rotate(-90 {label_x:.1} {label_y:.1})">{}</text>"##,
            escape(y_label)
        );
    }

    /// A polyline with a dot at each point, and its legend entry (entry `index` of the panel).
    fn draw_series(
        &self,
        svg: &mut String,
        index: usize,
        label: &str,
        color: &str,
        points: &[(f64, f64)],
    ) {
        let visible: Vec<(f64, f64)> = points
            .iter()
            .filter(|(x, y)| {
                x.is_finite()
                    && y.is_finite()
                    && (!self.x.log || *x > 0.0)
                    && (!self.y.log || *y > 0.0)
            })
            .map(|&(x, y)| (self.px(x), self.py(y)))
            .collect();
        if visible.len() > 1 {
            let path: Vec<String> = visible.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            let _ = writeln!(
                svg,
                r##"<polyline points="{}" fill="none" stroke="{color}" stroke-width="2"/>"##,
                path.join(" ")
            );
        }
        for (x, y) in &visible {
            let _ = writeln!(svg, r##"<circle cx="{x:.1}" cy="{y:.1}" r="3" fill="{color}"/>"##);
        }
        let (x, y) = (self.left + 8.0, self.top + 14.0 + 15.0 * index as f64);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="3"/><text x="{:.1}" y="{y:.1}" font-size="11" fill="#222">{}</text>"##,
            y - 4.0,
            x + 16.0,
            y - 4.0,
            x + 21.0,
            escape(label)
        );
    }

    fn note(&self, svg: &mut String, text: &str) {
        let _ = writeln!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#a00">{}</text>"##,
            self.left + self.width / 2.0,
            self.top + self.height / 2.0,
            escape(text)
        );
    }
}

fn preset_color(preset: Quality) -> &'static str {
    match preset {
        Quality::Fast => "#1b9e77",
        Quality::Standard => "#d95f02",
        Quality::Exact => "#7570b3",
    }
}

/// One measured quantity of a resolution point, in seconds.
type Measure = fn(&super::ResolutionPoint) -> f64;

const SERIES_COLORS: [&str; 4] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"];

/// An SVG of the report: at the top, each preset's time per submission (x, log; the faint dots
/// are the single submissions, the large dot the median) against the fraction of check
/// verdicts that differ from `exact` (y), with the peer's time for one submission's images
/// and a tenth of it (the goal) as vertical lines; below, the growth curves.
pub fn plot_svg(report: &BenchReport) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="{FONT}">"##
    );
    let _ = writeln!(svg, r##"<rect width="100%" height="100%" fill="white"/>"##);
    let _ = writeln!(
        svg,
        r##"<text x="20" y="24" font-size="15" font-weight="bold" fill="#222">shadegrade bench: {} submissions, {} build{}</text>"##,
        report.submissions.len(),
        escape(&report.build),
        if report.small { ", small setting" } else { "" }
    );
    let _ = writeln!(
        svg,
        r##"<text x="20" y="42" font-size="12" fill="#444">{}, {} cores; {}</text>"##,
        escape(&report.machine.cpu),
        report.machine.cores,
        escape(&report.machine.adapter)
    );

    // The trade.
    let peer = report.peer.available.then_some(report.peer.peer_seconds);
    let times = report
        .presets
        .iter()
        .flat_map(|preset| preset.submissions.iter().map(|timing| timing.seconds))
        .chain(peer.into_iter().flat_map(|seconds| [seconds, seconds / 10.0]));
    let largest =
        report.presets.iter().map(|preset| preset.verdicts_differ * 100.0).fold(0.0, f64::max);
    let trade = Panel {
        left: 80.0,
        top: 70.0,
        width: 840.0,
        height: 290.0,
        x: Axis::over(times, true, false),
        // A little below zero, so that the points of full agreement stand clear of the frame.
        y: Axis { min: -largest.max(5.0) * 0.06, max: largest.max(5.0) * 1.15, log: false },
        x_ticks: None,
    };
    trade.draw_axes(
        &mut svg,
        "cost against accuracy, per preset",
        "time to grade one submission (s, log scale; faint: each submission, large: median)",
        "check verdicts differing from exact (%)",
    );
    if let Some(seconds) = peer {
        for (value, label, dash) in [
            (seconds, "peer: 12 GL processes", "6 3"),
            (seconds / 10.0, "goal: 1/10 of the peer", "2 3"),
        ] {
            let x = trade.px(value);
            let _ = writeln!(
                svg,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#555" stroke-dasharray="{dash}"/><text x="{:.1}" y="{:.1}" font-size="11" fill="#555" text-anchor="end">{label}</text>"##,
                trade.top,
                trade.top + trade.height,
                x - 4.0,
                trade.top + trade.height - 8.0
            );
        }
    }
    for (index, preset) in report.presets.iter().enumerate() {
        let color = preset_color(preset.preset);
        let y = trade.py(preset.verdicts_differ * 100.0);
        for timing in &preset.submissions {
            let _ = writeln!(
                svg,
                r##"<circle cx="{:.1}" cy="{y:.1}" r="3" fill="{color}" fill-opacity="0.35"/>"##,
                trade.px(timing.seconds)
            );
        }
        // The name above the median, staggered so that presets at one place stay readable;
        // the numbers in the legend.
        let x = trade.px(preset.median_seconds);
        let label_y = y - 12.0 - 15.0 * index as f64;
        // Near the right edge the name goes to the left of its line.
        let (label_x, anchor) =
            if x > trade.left + 0.8 * trade.width { (x - 3.0, "end") } else { (x + 3.0, "start") };
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{y:.1}" x2="{x:.1}" y2="{:.1}" stroke="{color}" stroke-width="1"/><circle cx="{x:.1}" cy="{y:.1}" r="7" fill="{color}" stroke="white" stroke-width="1.5"/><text x="{label_x:.1}" y="{label_y:.1}" font-size="13" font-weight="bold" fill="{color}" text-anchor="{anchor}">{}</text>"##,
            label_y + 3.0,
            preset_name(preset.preset)
        );
        let (legend_x, legend_y) = (trade.left + 12.0, trade.top + 20.0 + 17.0 * index as f64);
        let _ = writeln!(
            svg,
            r##"<circle cx="{legend_x:.1}" cy="{:.1}" r="5" fill="{color}"/><text x="{:.1}" y="{legend_y:.1}" font-size="12" fill="#222"><tspan font-weight="bold" fill="{color}">{}</tspan>: {:.2} s per submission (median), {} px, {} sample(s); differs from exact in {:.1}% of verdicts, {:.1}% of scores</text>"##,
            legend_y - 4.0,
            legend_x + 10.0,
            preset_name(preset.preset),
            preset.median_seconds,
            preset.resolution[0],
            preset.samples,
            preset.verdicts_differ * 100.0,
            preset.scores_differ * 100.0
        );
    }

    // Growth, as small multiples.
    let (top, height, width) = (460.0, 190.0, 240.0);
    let resolution = &report.resolution_growth;
    let panel = Panel {
        left: 80.0,
        top,
        width,
        height,
        x: Axis::over(resolution.iter().map(|p| f64::from(p.side)), true, false),
        y: Axis::over(
            resolution.iter().flat_map(|p| {
                [p.render_seconds, p.render_msaa_seconds, p.flip_seconds, p.agreement_seconds]
                    .map(|s| s * 1000.0)
            }),
            true,
            false,
        ),
        x_ticks: Some(resolution.iter().map(|p| f64::from(p.side)).collect()),
    };
    panel.draw_axes(&mut svg, "one scene vs resolution", "side (pixels)", "ms");
    let series: [(&str, Measure); 4] = [
        ("render 1x", |p| p.render_seconds),
        ("render 4x MSAA", |p| p.render_msaa_seconds),
        ("FLIP map", |p| p.flip_seconds),
        ("checks' agreement", |p| p.agreement_seconds),
    ];
    for (index, (label, value)) in series.iter().enumerate() {
        let points: Vec<(f64, f64)> =
            resolution.iter().map(|p| (f64::from(p.side), value(p) * 1000.0)).collect();
        panel.draw_series(&mut svg, index, label, SERIES_COLORS[index], &points);
    }

    let mesh = &report.mesh_growth;
    let panel = Panel {
        left: 390.0,
        top,
        width,
        height,
        x: Axis::over(mesh.iter().map(|p| p.triangles as f64), true, false),
        y: Axis::over(mesh.iter().map(|p| p.render_seconds * 1000.0), true, false),
        x_ticks: None,
    };
    panel.draw_axes(&mut svg, "one scene vs mesh size", "triangles", "ms");
    let points: Vec<(f64, f64)> =
        mesh.iter().map(|p| (p.triangles as f64, p.render_seconds * 1000.0)).collect();
    panel.draw_series(&mut svg, 0, "render 1x, 500x500", SERIES_COLORS[0], &points);

    let class = &report.class_growth;
    let panel = Panel {
        left: 700.0,
        top,
        width: 220.0,
        height,
        x: Axis { min: 0.5, max: 2.5, log: false },
        y: Axis::over(class.points.iter().map(|p| p.seconds), false, true),
        x_ticks: Some(vec![1.0, 2.0]),
    };
    panel.draw_axes(
        &mut svg,
        &format!("class of {} vs jobs", report.submissions.len()),
        "worker processes",
        "s",
    );
    if class.points.is_empty() {
        panel.note(&mut svg, "not measured");
    } else {
        let points: Vec<(f64, f64)> =
            class.points.iter().map(|p| (p.jobs as f64, p.seconds)).collect();
        panel.draw_series(&mut svg, 0, "grade --out, wall", SERIES_COLORS[0], &points);
    }
    svg.push_str("</svg>\n");
    svg
}
