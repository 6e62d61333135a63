//! `shadegrade debug` in words: the student's lines with the values computed on them, at the
//! triangle's three vertices and at the pixel, the first NaN or Inf, and the lecture's formula
//! at the same pixel. The data is `grade::debug`'s.
//!
//! Tests: `tests/debug.rs`.

use std::fmt::Write;

use crate::grade::debug::{PixelDebug, ProbeDebug, StageTrace, VertexDebug};

/// A number as a person reads it: four significant digits, NaN and Inf by name.
fn number(value: f64) -> String {
    if value.is_nan() {
        return "NaN".to_owned();
    }
    if value.is_infinite() {
        return if value > 0.0 { "Inf".to_owned() } else { "-Inf".to_owned() };
    }
    if value == value.round() && value.abs() < 1e6 {
        return format!("{value:.0}");
    }
    let text = format!("{value:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" || text == "0" { format!("{value:.2e}") } else { text.to_owned() }
}

fn vector(values: &[f64]) -> String {
    match values {
        [single] => number(*single),
        _ => format!(
            "({})",
            values.iter().map(|&value| number(value)).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// A colour's RGB as the 8-bit window shows it.
fn eight_bit(color: &[f64; 4]) -> String {
    let channels: Vec<String> =
        color[..3].iter().map(|&value| crate::phong::raster::unorm8(value).to_string()).collect();
    channels.join(", ")
}

fn stage_text(out: &mut String, trace: &StageTrace, invocations: &str) {
    let _ = writeln!(out, "\n{} shader, {invocations}:", trace.stage);
    let width = trace.lines.iter().map(|line| line.line.to_string().len()).max().unwrap_or(1);
    let mut file = "";
    for line in &trace.lines {
        if line.file != file {
            file = &line.file;
            let _ = writeln!(out, "  {file}");
        }
        let _ = writeln!(out, "  {:>width$} | {}", line.line, line.text.trim_end());
        for expression in &line.expressions {
            let values: Vec<String> = expression
                .values
                .iter()
                .map(|value| value.as_deref().map_or_else(|| "-".to_owned(), vector))
                .collect();
            let mark = if expression.non_finite { "  <- NaN/Inf" } else { "" };
            let shown: String = expression.expression.chars().take(80).collect();
            let _ = writeln!(out, "  {:>width$} |     {shown} = {}{mark}", "", values.join(" | "));
        }
    }
    if let Some(first) = &trace.first_non_finite {
        let _ = writeln!(
            out,
            "  the first NaN or Inf: {}:{}: {}",
            first.file, first.line, first.operation
        );
    }
    if let Some(error) = &trace.error {
        let _ = writeln!(out, "  did not finish: {error}");
    }
}

/// The debugger's output for a terminal.
pub fn to_text(debug: &PixelDebug, path: &str) -> String {
    let mut out = String::new();
    let [x, y] = debug.pixel;
    let _ = writeln!(out, "shadegrade debug: {path}, scene {}, pixel ({x}, {y})", debug.scene);
    if !debug.covered {
        match debug.nearest {
            Some([nx, ny]) => {
                let _ = writeln!(
                    out,
                    "your program draws nothing at this pixel; the nearest pixel it draws is ({nx}, {ny})"
                );
            }
            None => {
                let _ = writeln!(out, "your program draws nothing at all in this scene");
            }
        }
    }
    if let (Some(triangle), Some([a, b, c]), Some([wa, wb, wc])) =
        (debug.triangle, debug.vertices, debug.weights)
    {
        let _ = writeln!(
            out,
            "triangle {triangle} (vertices {a}, {b}, {c}), weights {} {} {} at the pixel",
            number(wa),
            number(wb),
            number(wc)
        );
    }
    if let Some(vertex) = &debug.vertex {
        let [a, b, c] = debug.vertices.unwrap_or([0; 3]);
        stage_text(&mut out, vertex, &format!("at vertices {a} | {b} | {c}"));
        if let (Some(lecture), Some(_)) = (&debug.reference_vertices, &debug.reference) {
            let _ = writeln!(out, "  the lecture's vertex shader there (f64):");
            let row =
                |name: &str, values: [String; 3]| format!("    {name:<9} = {}", values.join(" | "));
            let rows = [
                row("N", lecture.each_ref().map(|v| vector(&v.normal))),
                row("L", lecture.each_ref().map(|v| vector(&v.light))),
                row("d", lecture.each_ref().map(|v| number(v.distance))),
                row("l.n", lecture.each_ref().map(|v| number(v.n_dot_l))),
                row("1/denom", lecture.each_ref().map(|v| number(v.attenuation))),
                row("ambient", lecture.each_ref().map(|v| vector(&v.ambient))),
                row("diffuse", lecture.each_ref().map(|v| vector(&v.diffuse))),
                row("vColor", lecture.each_ref().map(|v| vector(&v.color))),
            ];
            for line in rows {
                let _ = writeln!(out, "{line}");
            }
        }
    }
    if let Some(fragment) = &debug.fragment {
        stage_text(&mut out, fragment, "at the pixel");
    }
    if let Some(color) = debug.color {
        let _ = writeln!(out, "\nyour colour: {} (8-bit {})", vector(&color), eight_bit(&color));
    }
    if let Some(reference) = &debug.reference {
        let _ = writeln!(
            out,
            "the lecture's formula here (f64, per vertex): l.n = {}, d = {}, 1/(a + b d + c d^2) = {},\n  \
             ambient = {}, diffuse = {}, colour = {} (8-bit {})",
            number(reference.n_dot_l),
            number(reference.distance),
            number(reference.attenuation),
            vector(&reference.ambient),
            vector(&reference.diffuse),
            vector(&reference.color),
            eight_bit(&reference.color)
        );
    }
    out
}

/// The student's colour at a point, or that the fragment was discarded.
fn your_colour(out: &mut String, color: Option<[f64; 4]>) {
    let _ = match color {
        Some(color) => {
            writeln!(out, "\nyour colour: {} (8-bit {})", vector(&color), eight_bit(&color))
        }
        None => writeln!(out, "\nyour program discards the fragment"),
    };
}

/// The debugger at a probe (`shadegrade debug --probe ID`) for a terminal.
pub fn probe_text(debug: &ProbeDebug, path: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "shadegrade debug: {path}, probe {} (l.n = {}, d = {})",
        debug.probe,
        number(debug.n_dot_l),
        number(debug.distance)
    );
    for (name, values) in &debug.inputs {
        let _ = writeln!(out, "  {name} = {}", vector(values));
    }
    stage_text(&mut out, &debug.vertex, "at the probe's point");
    stage_text(&mut out, &debug.fragment, "at the probe's point");
    your_colour(&mut out, debug.color);
    let [r, g, b] = debug.expected;
    let _ = writeln!(
        out,
        "the lecture's formula here: {} (8-bit {})",
        vector(&[r, g, b]),
        eight_bit(&[r, g, b, 1.0])
    );
    if let Some(leaves) = &debug.leaves {
        let _ = writeln!(
            out,
            "the first computation here that leaves the lecture's formula: {} line {}: `{}` = {}",
            leaves.file,
            leaves.line,
            leaves.expression,
            vector(&leaves.value)
        );
    }
    out
}

/// The debugger at a vertex (`shadegrade debug --vertex N`) for a terminal.
pub fn vertex_text(debug: &VertexDebug, path: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "shadegrade debug: {path}, scene {}, vertex {} at {} with normal {}",
        debug.scene,
        debug.vertex,
        vector(&debug.position),
        vector(&debug.normal)
    );
    stage_text(&mut out, &debug.vertex_trace, &format!("at vertex {}", debug.vertex));
    stage_text(&mut out, &debug.fragment, "as a fragment exactly at the vertex");
    your_colour(&mut out, debug.color);
    let _ = writeln!(
        out,
        "the lecture's vertex shader here (f64): l.n = {}, d = {}, colour = {} (8-bit {})",
        number(debug.reference_n_dot_l),
        number(debug.reference_distance),
        vector(&debug.reference_color),
        eight_bit(&debug.reference_color)
    );
    out
}
