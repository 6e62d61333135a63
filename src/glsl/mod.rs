//! From a student's GLSL (any version a driver takes) to validated naga modules, with every
//! error and warning at the student's own file, line and column.
//!
//! The stages, in order:
//! 1. [`scan`]: tokens and global declarations of the extracted text;
//! 2. [`adapt`]: the line-preserving rewrite to Vulkan GLSL 450 (see its docs for what changes);
//! 3. [`depth`]: a shader nested too deeply for naga's recursive parser is reported, not parsed;
//! 4. naga's GLSL front end and validator;
//! 5. reflection: uniforms with their std140 offsets, attributes, varyings;
//! 6. link checks between the stages, and [`portability`] warnings for what naga takes but a
//!    strict driver would reject.
//!
//! Positions go back through two maps: the rewrite's (adapted byte -> extracted byte) and
//! intake's (extracted byte -> file byte). Tests: `tests/glsl.rs` and `tests/diagnostics.rs`.

pub mod adapt;
pub mod depth;
pub mod portability;
pub mod scan;

use std::ops::Range;

use crate::diag::{Diagnostic, Severity};
use crate::intake::{ShaderSource, Stage, Submission};

pub use adapt::{Adapted, Interface};

/// A uniform a stage declares, as a scene sets it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Uniform {
    /// The GLSL name (the GL name for compatibility matrices such as `gl_ModelViewMatrix`).
    pub name: String,
    /// The type as the student wrote it: `vec4`, `mat4`, `float[3]`, `bool`, a struct name.
    #[serde(rename = "type")]
    pub glsl_type: String,
    /// The uniform buffer binding and the byte offset and size inside it (std140).
    pub binding: u32,
    pub offset: u32,
    pub size: u32,
    /// The initializer of `uniform float x = 1.0;`: GL's value until the program sets one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initializer: Option<String>,
}

/// One stage after compiling.
#[derive(Debug, Clone)]
pub struct CompiledStage {
    pub stage: Stage,
    /// Index into [`Submission::shaders`].
    pub shader: usize,
    pub adapted: Adapted,
    /// The validated module, when the stage compiled.
    pub module: Option<(naga::Module, naga::valid::ModuleInfo)>,
    /// Uniforms with std140 offsets; empty when the stage did not parse.
    pub uniforms: Vec<Uniform>,
    /// The size of each uniform buffer the stage uses, by binding.
    pub buffer_sizes: Vec<(u32, u32)>,
}

impl CompiledStage {
    pub fn compiled(&self) -> bool {
        self.module.is_some()
    }
}

/// A vertex and a fragment shader compiled and linked together.
#[derive(Debug, Clone)]
pub struct Program {
    pub vertex: CompiledStage,
    pub fragment: CompiledStage,
    /// Every diagnostic of both stages and of the link, in the student's files.
    pub diagnostics: Vec<Diagnostic>,
}

impl Program {
    /// Both stages compiled and the link found no error.
    pub fn linked(&self) -> bool {
        self.vertex.compiled()
            && self.fragment.compiled()
            && !self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Compiles one shader on its own (as `extract` shows it), with locations from that stage alone.
pub fn compile_shader(submission: &Submission, shader: usize) -> (CompiledStage, Vec<Diagnostic>) {
    let source = &submission.shaders[shader];
    let scan = scan::scan(&source.text);
    let link = adapt::link_table(&[(&source.text, &scan, source.stage)]);
    let mut diagnostics = Vec::new();
    let stage = compile_stage(submission, shader, &scan, &link, &mut diagnostics);
    (stage, diagnostics)
}

thread_local! {
    /// Programs compiled on this thread, for [`programs_compiled_on_this_thread`].
    static PROGRAMS_COMPILED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// How many programs [`compile_program`] compiled on this thread so far: what a test counts to
/// show that the viewer compiles a submission once per grade, not once per render.
pub fn programs_compiled_on_this_thread() -> usize {
    PROGRAMS_COMPILED.with(std::cell::Cell::get)
}

/// Compiles and links a vertex and a fragment shader of a submission.
pub fn compile_program(submission: &Submission, vertex: usize, fragment: usize) -> Program {
    PROGRAMS_COMPILED.with(|count| count.set(count.get() + 1));
    let vertex_source = &submission.shaders[vertex];
    let fragment_source = &submission.shaders[fragment];
    let vertex_scan = scan::scan(&vertex_source.text);
    let fragment_scan = scan::scan(&fragment_source.text);
    let link = adapt::link_table(&[
        (&vertex_source.text, &vertex_scan, Stage::Vertex),
        (&fragment_source.text, &fragment_scan, Stage::Fragment),
    ]);
    let mut diagnostics = Vec::new();
    let vertex_stage = compile_stage(submission, vertex, &vertex_scan, &link, &mut diagnostics);
    let fragment_stage =
        compile_stage(submission, fragment, &fragment_scan, &link, &mut diagnostics);
    // GL links only what compiled; a link error on top of a compile error is noise.
    if vertex_stage.compiled() && fragment_stage.compiled() {
        link_check(submission, &vertex_stage, &fragment_stage, &mut diagnostics);
    }
    Program { vertex: vertex_stage, fragment: fragment_stage, diagnostics }
}

fn compile_stage(
    submission: &Submission,
    shader: usize,
    scan: &scan::Scan,
    link: &adapt::LinkTable,
    diagnostics: &mut Vec<Diagnostic>,
) -> CompiledStage {
    let source = &submission.shaders[shader];
    let adapted = adapt::adapt(&source.text, scan, source.stage, link);
    let place = |range: Range<usize>| file_range(source, &adapted, range);
    let at = |severity, range: Range<usize>, message: String| {
        Diagnostic::at(severity, submission.file_of(source), place(range), message)
    };

    for problem in &adapted.problems {
        let range = extracted_to_file(source, problem.range.clone());
        diagnostics.push(Diagnostic::at(
            Severity::Error,
            submission.file_of(source),
            range,
            problem.message.clone(),
        ));
    }
    for warning in portability::check(&source.text, scan) {
        let range = extracted_to_file(source, warning.range);
        diagnostics.push(Diagnostic::at(
            Severity::Warning,
            submission.file_of(source),
            range,
            warning.message,
        ));
    }
    if !adapted.has_main {
        let end = source.text.len();
        diagnostics.push(Diagnostic::at(
            Severity::Error,
            submission.file_of(source),
            extracted_to_file(source, end..end),
            format!("the {} shader has no `main` function", stage_word(source.stage)),
        ));
    }
    let is_covered =
        |message: &str| adapted.problems.iter().any(|problem| message.contains(&problem.name));

    let mut stage = CompiledStage {
        stage: source.stage,
        shader,
        adapted: adapted.clone(),
        module: None,
        uniforms: Vec::new(),
        buffer_sizes: Vec::new(),
    };
    // Past this depth naga's parser could overflow the stack, which aborts the process.
    // Past so many globals naga's time grows with their square.
    // Past so many array elements naga's layout overflows.
    let too_big = || depth::check_globals(&source.text, &scan.tokens);
    let too_long = || depth::check_array_sizes(&source.text, &scan.tokens);
    if let Some(too_deep) =
        depth::check(&source.text, &scan.tokens).or_else(too_big).or_else(too_long)
    {
        diagnostics.push(Diagnostic::at(
            Severity::Error,
            submission.file_of(source),
            extracted_to_file(source, too_deep.range),
            too_deep.message,
        ));
        return stage;
    }
    let options = naga::front::glsl::Options::from(naga_stage(source.stage));
    let module = match naga::front::glsl::Frontend::default().parse(&options, &adapted.text) {
        Ok(module) => module,
        Err(errors) => {
            let mut shown = 0;
            let mut not_shown = None;
            for error in errors.errors {
                let range = error.meta.to_range().unwrap_or(0..0);
                // Past the limit the rest are only counted: making each one readable costs
                // more than naga took to find them all.
                if shown == MAX_PARSE_ERRORS {
                    not_shown.get_or_insert((range, 0)).1 += 1;
                    continue;
                }
                let mut message = error.kind.to_string();
                // "found TypeName(Type { .. })" is naga's token; the student's own text says it.
                if let Some(at) = message.find(", found ")
                    && let Some(found) =
                        adapted.text.get(range.clone()).filter(|found| !found.trim().is_empty())
                {
                    message = format!("{}, found `{}`", &message[..at], found.trim());
                }
                let message = humanize(&message);
                if is_covered(&message) {
                    continue;
                }
                shown += 1;
                diagnostics.push(at(Severity::Error, range, message));
            }
            if let Some((range, count)) = not_shown {
                let message = format!(
                    "naga reported {count} more error{} in the {} shader from here on, not \
                     shown: fix the ones above first",
                    if count == 1 { "" } else { "s" },
                    stage_word(source.stage)
                );
                diagnostics.push(at(Severity::Note, range, message));
            }
            return stage;
        }
    };
    stage.uniforms = reflect_uniforms(&module, &adapted);
    stage.buffer_sizes = buffer_sizes(&module);
    let mut validator =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities());
    match validator.validate(&module) {
        Ok(info) => {
            if adapted.problems.is_empty() && adapted.has_main {
                stage.module = Some((module, info));
            }
        }
        Err(error) => {
            let message = humanize(&error_chain(error.as_inner()));
            if !is_covered(&message) {
                // The last span is the most specific one (NOTES.md).
                let range =
                    error.spans().last().and_then(|(span, _)| span.to_range()).unwrap_or(0..0);
                diagnostics.push(at(Severity::Error, range, message));
            }
        }
    }
    stage
}

/// naga reports every character it cannot read as an error of its own (a line of 100 000
/// stray backslashes is 100 000 errors); a stage shows this many and counts the rest in a note,
/// since a student fixes the first errors first and each one shown renders its source line.
const MAX_PARSE_ERRORS: usize = 20;

/// What shadegrade lets a shader use: what every wgpu adapter supports (no 64-bit floats:
/// lavapipe's wgpu device does not enable them, so a `double` is reported, not rendered wrong).
fn capabilities() -> naga::valid::Capabilities {
    naga::valid::Capabilities::default() | naga::valid::Capabilities::CLIP_DISTANCES
}

fn naga_stage(stage: Stage) -> naga::ShaderStage {
    match stage {
        Stage::Vertex => naga::ShaderStage::Vertex,
        Stage::Fragment => naga::ShaderStage::Fragment,
    }
}

pub fn stage_word(stage: Stage) -> &'static str {
    match stage {
        Stage::Vertex => "vertex",
        Stage::Fragment => "fragment",
    }
}

/// Maps a range of extracted text to the student's file.
fn extracted_to_file(source: &ShaderSource, range: Range<usize>) -> Range<usize> {
    let map = |offset: usize| -> usize {
        if source.map.is_empty() {
            return 0;
        }
        match source.map.get(offset) {
            Some(&file_offset) => file_offset as usize,
            None => source.map[source.map.len() - 1] as usize + 1,
        }
    };
    let start = map(range.start);
    let end = if range.end > range.start { map(range.end - 1) + 1 } else { start };
    start..end.max(start)
}

/// Maps a range of adapted text (naga's spans) to the student's file.
fn file_range(source: &ShaderSource, adapted: &Adapted, range: Range<usize>) -> Range<usize> {
    let to_extracted = |offset: usize| -> usize {
        match adapted.map.get(offset) {
            Some(&extracted) => extracted as usize,
            None => source.text.len(),
        }
    };
    let start = to_extracted(range.start);
    let end = if range.end > range.start { to_extracted(range.end - 1) + 1 } else { start };
    extracted_to_file(source, start..end.max(start))
}

/// Maps a range of adapted text to the student's file, or `None` when it lies in text the
/// rewrite added (its `main`, the declarations it inserts): the rewrite copies the student's
/// bytes one to one, while each byte it adds maps to the same extracted byte as its neighbours.
pub fn student_range(
    source: &ShaderSource,
    adapted: &Adapted,
    range: Range<usize>,
) -> Option<Range<usize>> {
    let map = &adapted.map;
    let copied = |index: usize| {
        (index > 0 && map.get(index) == map.get(index - 1).map(|&before| before + 1).as_ref())
            || map.get(index + 1) == map.get(index).map(|&here| here + 1).as_ref()
    };
    let inside = range.start < range.end && range.end <= map.len();
    (inside && copied(range.start) && copied(range.end - 1))
        .then(|| file_range(source, adapted, range))
}

/// A validation error with its causes, as one sentence.
fn error_chain(error: &dyn std::error::Error) -> String {
    let mut message = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        message.push_str(": ");
        message.push_str(&cause.to_string());
        source = cause.source();
    }
    message
}

/// Replaces naga's internal names with the student's.
pub fn humanize(message: &str) -> String {
    let mut text = message
        .replace(adapt::STUDENT_MAIN, "main")
        .replace(adapt::FRAG_COLOR, "gl_FragColor")
        .replace(adapt::FRONT_COLOR_VARYING, "gl_Color")
        .replace(adapt::FRONT_COLOR, "gl_FrontColor")
        .replace("sg_bool_", "")
        .replace("sg_Uniforms", "the uniforms")
        .replace("sg_", "gl_");
    // "Expression [46]", "Function [1]", "Type [3]": IR handles mean nothing to a student.
    for kind in [
        "Expression",
        "Function",
        "Type",
        "Global variable",
        "Constant",
        "Local variable",
        "Argument",
    ] {
        while let Some(start) = text.find(&format!("{kind} [")) {
            let after = start + kind.len() + 2;
            let Some(close) = text[after..].find(']') else { break };
            if !text[after..after + close].chars().all(|c| c.is_ascii_digit()) {
                break;
            }
            text.replace_range(start + kind.len()..after + close + 1, "");
        }
    }
    // Messages that name handles with nothing to replace them: say what they mean.
    if text.contains("Uniform are not met") && text.contains("not host-shareable") {
        return "a `bool` (or another type without a memory layout) inside a uniform struct is not \
                supported by shadegrade yet: use `int` or `float` for that member"
            .to_owned();
    }
    if text.contains("doesn't match the type stored in") {
        return "the value's type does not match the variable's type (GLSL does not convert between \
                vector sizes: write `vec3(...)`, `vec4(..., 1.0)` or `.xyz`)"
            .to_owned();
    }
    let mut cleaned = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(open) = rest.find('[') {
        let close = rest[open..].find(']').map(|close| open + close);
        match close {
            Some(close)
                if close > open + 1
                    && rest[open + 1..close].chars().all(|c| c.is_ascii_digit()) =>
            {
                cleaned.push_str(rest[..open].trim_end());
                cleaned.push_str(" a value");
                rest = &rest[close + 1..];
            }
            _ => {
                cleaned.push_str(&rest[..=open]);
                rest = &rest[open + 1..];
            }
        }
    }
    cleaned.push_str(rest);
    for (prefix, suffix) in
        [("Unknown variable: ", "is not declared"), ("Unknown type: ", "is not a type GLSL knows")]
    {
        if let Some(name) = cleaned.strip_prefix(prefix) {
            cleaned = format!("`{name}` {suffix}");
        }
    }
    // naga's token names, as a student reads them.
    let mut cleaned = cleaned.replace("  ", " ");
    for (token, shown) in [
        ("Semicolon", "`;`"),
        ("Comma", "`,`"),
        ("LeftParen", "`(`"),
        ("RightParen", "`)`"),
        ("LeftBrace", "`{`"),
        ("RightBrace", "`}`"),
        ("LeftBracket", "`[`"),
        ("RightBracket", "`]`"),
        ("Assign", "`=`"),
        ("Dot", "`.`"),
    ] {
        for prefix in ["Expected ", " or ", ", found ", "found "] {
            cleaned = cleaned.replace(&format!("{prefix}{token}"), &format!("{prefix}{shown}"));
        }
    }
    while let Some(start) = cleaned.find("Identifier(\"") {
        let Some(end) = cleaned[start + 12..].find("\")").map(|end| start + 12 + end) else {
            break;
        };
        let name = cleaned[start + 12..end].to_owned();
        cleaned.replace_range(start..end + 2, &format!("`{name}`"));
    }
    cleaned
}

/// Uniforms with std140 offsets, from naga's layout of the rewrite's block.
fn reflect_uniforms(module: &naga::Module, adapted: &Adapted) -> Vec<Uniform> {
    let mut uniforms = Vec::new();
    for (_, global) in module.global_variables.iter() {
        if global.space != naga::AddressSpace::Uniform {
            continue;
        }
        let binding = global.binding.as_ref().map_or(0, |binding| binding.binding);
        let naga::TypeInner::Struct { members, .. } = &module.types[global.ty].inner else {
            continue;
        };
        for member in members {
            let member_name = member.name.clone().unwrap_or_default();
            let declared = adapted.uniforms.iter().find(|uniform| uniform.member == member_name);
            let size = module.types[member.ty].inner.size(module.to_ctx());
            // Members of the student's own named blocks are reported with the block's name.
            let (name, glsl_type, initializer) = match (declared, &global.name) {
                (Some(uniform), None) => {
                    (uniform.name.clone(), uniform.glsl_type.clone(), uniform.initializer.clone())
                }
                (_, Some(instance)) => {
                    (format!("{instance}.{member_name}"), type_name(module, member.ty), None)
                }
                (None, None) => (member_name.clone(), type_name(module, member.ty), None),
            };
            uniforms.push(Uniform {
                name,
                glsl_type,
                binding,
                offset: member.offset,
                size,
                initializer,
            });
        }
    }
    uniforms
}

fn buffer_sizes(module: &naga::Module) -> Vec<(u32, u32)> {
    module
        .global_variables
        .iter()
        .filter(|(_, global)| global.space == naga::AddressSpace::Uniform)
        .map(|(_, global)| {
            let binding = global.binding.as_ref().map_or(0, |binding| binding.binding);
            (binding, module.types[global.ty].inner.size(module.to_ctx()))
        })
        .collect()
}

/// The GLSL name of a naga type.
pub fn type_name(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
    use naga::{ScalarKind, TypeInner, VectorSize};
    let scalar_prefix = |scalar: naga::Scalar| match (scalar.kind, scalar.width) {
        (ScalarKind::Float, 8) => "d",
        (ScalarKind::Float, _) => "",
        (ScalarKind::Sint, _) => "i",
        (ScalarKind::Uint, _) => "u",
        (ScalarKind::Bool, _) => "b",
        _ => "",
    };
    let size = |size: VectorSize| size as u8;
    let inner = &module.types[ty];
    if let Some(name) = &inner.name {
        return name.clone();
    }
    match &inner.inner {
        TypeInner::Scalar(scalar) => match (scalar.kind, scalar.width) {
            (ScalarKind::Float, 8) => "double".into(),
            (ScalarKind::Float, _) => "float".into(),
            (ScalarKind::Sint, _) => "int".into(),
            (ScalarKind::Uint, _) => "uint".into(),
            (ScalarKind::Bool, _) => "bool".into(),
            _ => format!("{scalar:?}"),
        },
        TypeInner::Vector { size: n, scalar } => {
            format!("{}vec{}", scalar_prefix(*scalar), size(*n))
        }
        TypeInner::Matrix { columns, rows, scalar } if columns == rows => {
            format!("{}mat{}", scalar_prefix(*scalar), size(*columns))
        }
        TypeInner::Matrix { columns, rows, scalar } => {
            format!("{}mat{}x{}", scalar_prefix(*scalar), size(*columns), size(*rows))
        }
        TypeInner::Array { base, size: naga::ArraySize::Constant(count), .. } => {
            format!("{}[{count}]", type_name(module, *base))
        }
        TypeInner::Array { base, .. } => format!("{}[]", type_name(module, *base)),
        other => format!("{other:?}"),
    }
}

/// GL's link rules between the stages: every fragment input is fed by a vertex output of the
/// same name and type.
fn link_check(
    submission: &Submission,
    vertex: &CompiledStage,
    fragment: &CompiledStage,
    diagnostics: &mut Vec<Diagnostic>,
) {
    let fragment_source = &submission.shaders[fragment.shader];
    for input in &fragment.adapted.varyings {
        let output = vertex.adapted.varyings.iter().find(|output| output.name == input.name);
        let range = extracted_to_file(fragment_source, input.declared_at.clone());
        let file = submission.file_of(fragment_source);
        match output {
            None => diagnostics.push(Diagnostic::at(
                Severity::Error,
                file,
                range,
                format!(
                    "link error: the fragment shader reads `{}` but the vertex shader has no output named `{}`",
                    input.name, input.name
                ),
            )),
            Some(output) if output.glsl_type != input.glsl_type => diagnostics.push(Diagnostic::at(
                Severity::Error,
                file,
                range,
                format!(
                    "link error: `{}` is `{}` in the vertex shader but `{}` in the fragment shader",
                    input.name, output.glsl_type, input.glsl_type
                ),
            )),
            Some(_) => {}
        }
    }
    // A uniform declared in both stages must have one type, as GL links them.
    for uniform in &fragment.uniforms {
        if let Some(other) = vertex.uniforms.iter().find(|other| other.name == uniform.name)
            && other.glsl_type != uniform.glsl_type
        {
            let declared =
                fragment.adapted.uniforms.iter().find(|declared| declared.name == uniform.name);
            if let Some(range) = declared.and_then(|declared| declared.declared_at.clone()) {
                diagnostics.push(Diagnostic::at(
                    Severity::Error,
                    submission.file_of(fragment_source),
                    extracted_to_file(fragment_source, range),
                    format!(
                        "link error: uniform `{}` is `{}` in the vertex shader but `{}` in the fragment shader",
                        uniform.name, other.glsl_type, uniform.glsl_type
                    ),
                ));
            }
        }
    }
}
