//! What `shadegrade extract` shows: each shader found, where it came from, what it declares,
//! the student's own values and the diagnostics, as text for a person or JSON for a tool
//! (DESIGN.md gives the JSON fields that stay).

use serde::Serialize;

use crate::diag::{self, Diagnostic};
use crate::glsl::{self, CompiledStage, Uniform};
use crate::intake::{self, Stage, Submission};

/// The extract report of one submission.
#[derive(Debug, Serialize)]
pub struct ExtractReport {
    pub path: String,
    pub shaders: Vec<ShaderReport>,
    /// The pair grading would use: indices into `shaders`, and why.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub program: Option<ProgramReport>,
    /// The student's own uniform values by GLSL name.
    pub values: serde_json::Map<String, serde_json::Value>,
    /// The roles read from names other than the lecture's (as grading reads them), and the
    /// review reasons, when the pair links.
    pub bindings: Vec<crate::result::BindingResult>,
    pub review: Vec<String>,
    pub diagnostics: Vec<Diagnostic>,
}

#[derive(Debug, Serialize)]
pub struct ShaderReport {
    pub stage: Stage,
    pub name: String,
    pub file: String,
    pub line: u32,
    pub stage_reason: String,
    /// The `#version` as written (110 when there is none) and its profile.
    pub version: u32,
    #[serde(skip_serializing_if = "String::is_empty")]
    pub profile: String,
    pub compiled: bool,
    pub uniforms: Vec<Uniform>,
    pub attributes: Vec<InterfaceReport>,
    pub varyings: Vec<InterfaceReport>,
    /// The rewritten GLSL that naga compiled (`--adapted`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adapted: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct InterfaceReport {
    pub name: String,
    #[serde(rename = "type")]
    pub glsl_type: String,
    pub location: u32,
}

#[derive(Debug, Serialize)]
pub struct ProgramReport {
    pub vertex: usize,
    pub fragment: usize,
    pub linked: bool,
    pub reason: String,
}

/// Chooses the pair, compiles every shader and builds the report.
pub fn build(
    submission: &Submission,
    vertex_name: Option<&str>,
    fragment_name: Option<&str>,
    with_adapted: bool,
    rubric: &crate::scene::rubric::Rubric,
    command_line: &std::collections::BTreeMap<String, String>,
) -> ExtractReport {
    let mut diagnostics = submission.diagnostics.clone();
    let mut bindings = Vec::new();
    let mut review = Vec::new();
    let mut compiled: Vec<Option<CompiledStage>> = vec![None; submission.shaders.len()];
    let mut program_report = None;
    match intake::pick_pair(submission, vertex_name, fragment_name) {
        Ok(pair) => {
            let program = glsl::compile_program(submission, pair.vertex, pair.fragment);
            diagnostics.extend(program.diagnostics.iter().cloned());
            program_report = Some(ProgramReport {
                vertex: pair.vertex,
                fragment: pair.fragment,
                linked: program.linked(),
                reason: pair.reason.clone(),
            });
            if program.linked() {
                let bound = crate::bind::bind(rubric, command_line, &program, submission);
                bindings = bound
                    .reported()
                    .map(|binding| crate::result::BindingResult {
                        role: binding.role.clone(),
                        name: binding.name.clone(),
                        evidence: super::words::binding_message(binding),
                    })
                    .collect();
                review = bound.review.iter().map(super::words::review_message).collect();
            }
            compiled[pair.vertex] = Some(program.vertex);
            compiled[pair.fragment] = Some(program.fragment);
        }
        Err(error) => {
            if !submission.shaders.is_empty() || (vertex_name.is_some() || fragment_name.is_some())
            {
                diagnostics.push(Diagnostic::general(diag::Severity::Error, error.to_string()));
            }
        }
    }
    for (index, slot) in compiled.iter_mut().enumerate() {
        if slot.is_none() {
            let (stage, stage_diagnostics) = glsl::compile_shader(submission, index);
            diagnostics.extend(stage_diagnostics);
            *slot = Some(stage);
        }
    }
    let shaders = submission
        .shaders
        .iter()
        .zip(compiled)
        .map(|(shader, stage)| {
            let stage = stage.expect("every shader was compiled above");
            let file = submission.file_of(shader);
            let line =
                shader.map.first().map_or(1, |&offset| file.line_column(offset as usize).line);
            let interface = |list: &[glsl::Interface]| {
                list.iter()
                    .map(|item| InterfaceReport {
                        name: item.name.clone(),
                        glsl_type: item.glsl_type.clone(),
                        location: item.location,
                    })
                    .collect()
            };
            ShaderReport {
                stage: shader.stage,
                name: shader.name.clone(),
                file: file.path.display().to_string(),
                line,
                stage_reason: shader.stage_reason.clone(),
                version: stage.adapted.version,
                profile: stage.adapted.profile.clone(),
                compiled: stage.compiled(),
                uniforms: stage.uniforms.clone(),
                attributes: interface(&stage.adapted.attributes),
                varyings: interface(&stage.adapted.varyings),
                adapted: with_adapted.then(|| stage.adapted.text.clone()),
            }
        })
        .collect();
    let values = submission
        .values
        .iter()
        .map(|value| (value.name.clone(), serde_json::json!(value.values)))
        .collect();
    ExtractReport {
        path: submission.path.display().to_string(),
        shaders,
        program: program_report,
        values,
        bindings,
        review,
        diagnostics,
    }
}

/// The report as text for a terminal.
pub fn to_text(report: &ExtractReport, submission: &Submission, color: bool) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(out, "{}: {} shader(s) found", report.path, report.shaders.len());
    for (index, shader) in report.shaders.iter().enumerate() {
        let chosen = report
            .program
            .as_ref()
            .is_some_and(|program| program.vertex == index || program.fragment == index);
        let _ = writeln!(
            out,
            "\n{} {} shader `{}` at {}:{} ({}), GLSL {}{}: {}",
            if chosen { "*" } else { "-" },
            glsl::stage_word(shader.stage),
            shader.name,
            shader.file,
            shader.line,
            shader.stage_reason,
            shader.version,
            if shader.profile.is_empty() { String::new() } else { format!(" {}", shader.profile) },
            if shader.compiled { "compiles" } else { "does not compile" }
        );
        for uniform in &shader.uniforms {
            let _ = writeln!(out, "    uniform   {} {}", uniform.glsl_type, uniform.name);
        }
        for attribute in &shader.attributes {
            let _ = writeln!(
                out,
                "    attribute {} {} (location {})",
                attribute.glsl_type, attribute.name, attribute.location
            );
        }
        for varying in &shader.varyings {
            let direction = if shader.stage == Stage::Vertex { "out" } else { "in " };
            let _ = writeln!(
                out,
                "    {direction}       {} {} (location {})",
                varying.glsl_type, varying.name, varying.location
            );
        }
        if let Some(adapted) = &shader.adapted {
            let _ = writeln!(out, "    --- adapted GLSL (what naga compiles) ---");
            for (number, line) in adapted.lines().enumerate() {
                let _ = writeln!(out, "    {:>4} | {line}", number + 1);
            }
        }
    }
    if let Some(program) = &report.program {
        let _ = writeln!(
            out,
            "\nprogram (*): {} + {}, {}; {}",
            report.shaders[program.vertex].name,
            report.shaders[program.fragment].name,
            if program.linked { "links" } else { "does not link" },
            program.reason
        );
    }
    if !report.values.is_empty() {
        let _ = writeln!(out, "\nthe program's own uniform values:");
        for (name, value) in &report.values {
            let _ = writeln!(out, "    {name} = {value}");
        }
    }
    if !report.bindings.is_empty() {
        let _ = writeln!(out, "\nhow its inputs are read (roles not by the lecture's names):");
        for binding in &report.bindings {
            let _ = writeln!(out, "    {} = {}: {}", binding.role, binding.name, binding.evidence);
        }
    }
    if !report.review.is_empty() {
        let _ = writeln!(out, "\nfor the instructor's review:");
        for reason in &report.review {
            let _ = writeln!(out, "    {reason}");
        }
    }
    if !report.diagnostics.is_empty() {
        out.push('\n');
        out.push_str(&diag::render(&report.diagnostics, &submission.files, color));
    }
    out
}
