//! The library part of the piglit example: runs piglit's GLSL execution tests (`.shader_test`
//! files, as `tests/shaders/shader_runner.c` runs them) through shadegrade's compile and render
//! path, on whichever backend the given [`Renderer`] draws with.
//!
//! The subset of shader_runner it models, as piglit defines it:
//! - `[require]`: `GLSL >= 1.10` or `1.20`, `GL >= 2.0` to `2.1`, `SIZE W H`; an extension, a
//!   newer version or anything else that needs more is unsupported (`rlimit` and the uniform
//!   component limits are ignored: shadegrade has no such limits to check);
//! - `[vertex shader]`, `[vertex shader passthrough]` (piglit's `piglit_vertex` pass-through),
//!   `[fragment shader]`, one of each at most; a missing stage is GL's fixed function (the
//!   vertex transformed by `ftransform()` with the current colour, or `gl_FragColor =
//!   gl_Color`); a shader without `#version` gets the one `[require]` names, as shader_runner
//!   adds it;
//! - `[test]`: `clear color R G B A`, `clear`, `color R G B A`, `ortho` (window coordinates) and
//!   `ortho L R B T`, `uniform TYPE NAME VALUES` (`0x` floats are bit patterns, as piglit's
//!   `strtof_hex` reads them), `draw rect X Y W H`, `probe rgb|rgba X Y ...`, `relative probe
//!   rgb|rgba (X, Y) (...)`, `probe all rgb|rgba ...`, `probe rect rgb|rgba (X, Y, W, H) (...)`;
//!   any other command makes the file unsupported, before anything is drawn.
//!
//! Drawing: the window is 250 x 250 (`DEFAULT_WINDOW_WIDTH`) unless `SIZE` says otherwise, and
//! starts as zeros. `draw rect` is piglit_draw_rect's triangle strip (corners `(x, y, 0, 1)`,
//! `(x + w, y)`, `(x, y + h)`, `(x + w, y + h)`) as two triangles, fed to `gl_Vertex` (or
//! `piglit_vertex`), under the projection `ortho` set (identity until then: clip coordinates)
//! and an identity model-view. Each draw is one render with the uniforms set so far, and its
//! covered pixels (where a fragment was written) are copied into the window: piglit draws
//! without depth test or blending, so a later draw replaces an earlier one where both land.
//!
//! Probes follow piglit-util-gl.c with its default tolerance, `piglit_tolerance = 0.01` per
//! channel (shader_runner never calls `piglit_set_tolerance_for_bits`): a pixel probe reads the
//! 8-bit value as a float (`byte / 255`) and fails where `|probe - expected| > 0.01`; a
//! rectangle probe (`probe all`, `probe rect`) compares bytes, with the expected value truncated
//! (`(GLubyte)(f * 255)`) and the tolerance rounded up (`ceil(0.01 * 255) = 3`), failing where
//! the difference is more than 3. Coordinates are GL window coordinates, y up.
//!
//! Used by `examples/piglit.rs` and by `tests/piglit.rs` (through `#[path]`).

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use shadegrade::glsl::{self, Program};
use shadegrade::render::{MeshRef, PipelineOptions, RenderError, RenderInput, Renderer};

/// piglit's `DEFAULT_WINDOW_WIDTH` and `DEFAULT_WINDOW_HEIGHT`.
pub const DEFAULT_WINDOW: [u32; 2] = [250, 250];

/// `piglit_tolerance`'s default, per channel.
const TOLERANCE: f32 = 0.01;

/// The name of the uniform that carries the current colour (`color R G B A`) into the vertex
/// stage made for a test without a vertex shader (GL's fixed function).
const CURRENT_COLOR: &str = "piglit_current_color";

/// What one test file came to.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Every probe passed (or, without probes, the shaders compiled and linked).
    Passed,
    /// The failed probes, one line each (or why the test could not finish).
    Failed(Vec<String>),
    /// Why the test needs more than this runner or shadegrade models.
    Unsupported(String),
}

/// One file and its verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub path: PathBuf,
    pub verdict: Verdict,
}

/// The counts of a run: `run` is `passed + failed`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    pub run: usize,
    pub passed: usize,
    pub failed: usize,
    pub unsupported: usize,
}

impl Counts {
    pub fn of(outcomes: &[Outcome]) -> Counts {
        let mut counts = Counts::default();
        for outcome in outcomes {
            match outcome.verdict {
                Verdict::Passed => counts.passed += 1,
                Verdict::Failed(_) => counts.failed += 1,
                Verdict::Unsupported(_) => counts.unsupported += 1,
            }
        }
        counts.run = counts.passed + counts.failed;
        counts
    }
}

impl fmt::Display for Counts {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            formatter,
            "piglit: {} run, {} passed, {} failed, {} unsupported",
            self.run, self.passed, self.failed, self.unsupported
        )
    }
}

/// Every `.shader_test` file under `dir`, recursively, sorted by path.
pub fn test_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder)? {
            let path = entry?.path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|extension| extension == "shader_test") {
                found.push(path);
            }
        }
    }
    found.sort();
    Ok(found)
}

/// Runs every test file under `dir` (see [`test_files`]) on `renderer`.
pub fn run_folder(dir: &Path, renderer: &Renderer) -> std::io::Result<Vec<Outcome>> {
    test_files(dir)?
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path)?;
            // A backend that panics on one test (naga's SPIR-V writer has been seen to) fails
            // that test, not the run.
            let verdict = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                run_test(&text, renderer)
            }))
            .unwrap_or_else(|panic| {
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|text| (*text).to_owned()))
                    .unwrap_or_default();
                Verdict::Failed(vec![format!("the backend panicked: {message}")])
            });
            Ok(Outcome { verdict, path })
        })
        .collect()
}

/// Runs one test file's text on `renderer`.
pub fn run_test(text: &str, renderer: &Renderer) -> Verdict {
    let test = match parse(text) {
        Ok(test) => test,
        Err(reason) => return Verdict::Unsupported(reason),
    };
    let (program, submission) = match test.program() {
        Ok(compiled) => compiled,
        Err(reason) => return Verdict::Unsupported(reason),
    };
    if !program.linked() {
        let messages = shadegrade::diag::render(&program.diagnostics, &submission.files, false);
        let first = messages.lines().next().unwrap_or("").to_owned();
        return Verdict::Unsupported(format!("does not compile: {first}"));
    }
    let options = PipelineOptions { float_image: false, ..PipelineOptions::default() };
    let pipeline = match renderer.pipeline(&program, &options) {
        Ok(pipeline) => pipeline,
        Err(error @ RenderError::Unsupported { .. }) => {
            return Verdict::Unsupported(error.to_string());
        }
        Err(error) => return Verdict::Failed(vec![format!("no pipeline: {error}")]),
    };
    let mut window = Window::new(test.size);
    let mut state = State {
        clear_color: [0.0; 4],
        current_color: [1.0; 4],
        projection: IDENTITY,
        uniforms: BTreeMap::new(),
    };
    let mut failures = Vec::new();
    for command in &test.commands {
        let at = |message: String| format!("line {}: {}: {message}", command.line, command.text);
        match &command.kind {
            Command::ClearColor(color) => state.clear_color = *color,
            Command::Clear => window.clear(state.clear_color),
            Command::Color(color) => state.current_color = *color,
            Command::Ortho([left, right, bottom, top]) => {
                state.projection = ortho(*left, *right, *bottom, *top);
            }
            Command::OrthoWindow => {
                state.projection = ortho(0.0, test.size[0] as f32, 0.0, test.size[1] as f32);
            }
            Command::Uniform { glsl_type, name, values } => {
                if let Err(message) = state.set_uniform(&program, glsl_type, name, values) {
                    failures.push(at(message));
                    return Verdict::Failed(failures);
                }
            }
            Command::DrawRect(rect) => {
                if let Err(error) = draw_rect(renderer, &pipeline, &state, &mut window, *rect) {
                    if let RenderError::Unsupported { .. } = error {
                        return Verdict::Unsupported(error.to_string());
                    }
                    failures.push(at(error.to_string()));
                    return Verdict::Failed(failures);
                }
            }
            Command::ProbePixel { x, y, expected } => {
                if let Err(message) = window.probe_pixel(*x, *y, expected) {
                    failures.push(at(message));
                }
            }
            Command::ProbeRect { rect, expected } => {
                if let Err(message) = window.probe_rect(*rect, expected) {
                    failures.push(at(message));
                }
            }
        }
    }
    if failures.is_empty() { Verdict::Passed } else { Verdict::Failed(failures) }
}

/// A parsed test file.
struct Test {
    glsl_version: u32,
    size: [u32; 2],
    vertex: Option<String>,
    fragment: Option<String>,
    commands: Vec<CommandLine>,
}

struct CommandLine {
    line: usize,
    text: String,
    kind: Command,
}

enum Command {
    ClearColor([f32; 4]),
    Clear,
    Color([f32; 4]),
    Ortho([f32; 4]),
    OrthoWindow,
    Uniform {
        glsl_type: String,
        name: String,
        values: Vec<f32>,
    },
    DrawRect([f32; 4]),
    /// Window coordinates, and 3 or 4 expected channels.
    ProbePixel {
        x: i64,
        y: i64,
        expected: Vec<f32>,
    },
    /// `x, y, w, h` in window coordinates, and 3 or 4 expected channels.
    ProbeRect {
        rect: [i64; 4],
        expected: Vec<f32>,
    },
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Require,
    Vertex,
    Passthrough,
    Fragment,
    Test,
}

/// Reads a file's sections and its test script; `Err` says what it needs that is not modelled.
fn parse(text: &str) -> Result<Test, String> {
    let mut test = Test {
        glsl_version: 0,
        size: DEFAULT_WINDOW,
        vertex: None,
        fragment: None,
        commands: Vec::new(),
    };
    let mut section = Section::None;
    let mut vertex_sections = 0;
    let mut fragment_sections = 0;
    let mut shader_text = String::new();
    let finish = |section: Section, shader_text: &mut String, test: &mut Test| {
        let taken = std::mem::take(shader_text);
        match section {
            Section::Vertex => test.vertex = Some(taken),
            Section::Fragment => test.fragment = Some(taken),
            _ => {}
        }
    };
    for (index, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') && trimmed.ends_with(']') {
            finish(section, &mut shader_text, &mut test);
            section = match trimmed {
                "[require]" => Section::Require,
                "[vertex shader]" => Section::Vertex,
                "[vertex shader passthrough]" => Section::Passthrough,
                "[fragment shader]" => Section::Fragment,
                "[test]" => Section::Test,
                other => return Err(format!("section {other}")),
            };
            match section {
                Section::Vertex | Section::Passthrough => vertex_sections += 1,
                Section::Fragment => fragment_sections += 1,
                _ => {}
            }
            if vertex_sections > 1 || fragment_sections > 1 {
                return Err("several shaders of one stage, linked together".to_owned());
            }
            if section == Section::Passthrough {
                test.vertex = Some(
                    "attribute vec4 piglit_vertex;\nvoid main() { gl_Position = piglit_vertex; }\n"
                        .to_owned(),
                );
            }
            continue;
        }
        match section {
            Section::None | Section::Passthrough => {}
            Section::Require => require(trimmed, &mut test)?,
            Section::Vertex | Section::Fragment => {
                shader_text.push_str(line);
                shader_text.push('\n');
            }
            Section::Test => {
                if trimmed.is_empty() || trimmed.starts_with('#') {
                    continue;
                }
                let kind = command(trimmed, test.size)
                    .ok_or_else(|| format!("command `{trimmed}` (line {})", index + 1))?;
                test.commands.push(CommandLine { line: index + 1, text: trimmed.to_owned(), kind });
            }
        }
    }
    finish(section, &mut shader_text, &mut test);
    if test.glsl_version == 0 {
        return Err("no GLSL version in [require]".to_owned());
    }
    Ok(test)
}

/// One line of `[require]`, as shader_runner's `process_requirement` reads it.
fn require(line: &str, test: &mut Test) -> Result<(), String> {
    let version = |text: &str| -> Option<(u32, u32)> {
        let text = text.trim().strip_prefix(">=")?.trim();
        let (major, minor) = text.split_once('.')?;
        Some((major.parse().ok()?, minor.trim().parse().ok()?))
    };
    if let Some(rest) = line.strip_prefix("GLSL") {
        let (major, minor) = version(rest).ok_or_else(|| format!("requirement `{line}`"))?;
        let number = major * 100 + minor;
        if number > 120 {
            return Err(format!("requirement `{line}`"));
        }
        test.glsl_version = number;
    } else if line.starts_with("GL_MAX_") || line.starts_with("rlimit") {
        // Limits of a driver: shadegrade has none to check.
    } else if line.starts_with("GL_") || line.starts_with("!GL_") {
        return Err(format!("requirement `{line}`"));
    } else if let Some(rest) = line.strip_prefix("GL") {
        let (major, minor) = version(rest).ok_or_else(|| format!("requirement `{line}`"))?;
        if major * 10 + minor > 21 {
            return Err(format!("requirement `{line}`"));
        }
    } else if let Some(rest) = line.strip_prefix("SIZE") {
        let numbers: Vec<u32> = rest.split_whitespace().filter_map(|n| n.parse().ok()).collect();
        let [width, height] = numbers[..] else { return Err(format!("requirement `{line}`")) };
        test.size = [width, height];
    }
    // Anything else is ignored, as process_requirement ignores it.
    Ok(())
}

/// piglit's `strtof_hex`: a `0x` number is the bits of an f32, anything else a decimal float.
fn number(text: &str) -> Option<f32> {
    match text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        Some(hex) => u32::from_str_radix(hex, 16).ok().map(f32::from_bits),
        None => text.parse::<f32>().ok(),
    }
}

/// The numbers at the start of `text`, as piglit's `parse_floats` reads them: one after the
/// other (spaces, commas and parentheses between them), up to the first word that does not
/// start with a number (`2.0;` is 2). What follows is ignored, as shader_runner ignores it.
fn numbers(text: &str) -> Vec<f32> {
    let mut found = Vec::new();
    for word in text.split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')') {
        if word.is_empty() {
            continue;
        }
        if let Some(value) = number(word) {
            found.push(value);
            continue;
        }
        let end = word
            .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+')))
            .unwrap_or(word.len());
        if let Some(value) = number(&word[..end]) {
            found.push(value);
        }
        break;
    }
    found
}

/// The first `N` numbers of `text` (see [`numbers`]); `None` when there are fewer.
fn first<const N: usize>(text: &str) -> Option<[f32; N]> {
    numbers(text).get(..N)?.try_into().ok()
}

/// One command of `[test]` in a window of `size`, or `None` for one this runner does not model.
fn command(line: &str, size: [u32; 2]) -> Option<Command> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let rest_after = |count: usize| -> &str {
        let mut rest = line;
        for _ in 0..count {
            rest = rest.trim_start();
            rest = &rest[rest.find(char::is_whitespace).unwrap_or(rest.len())..];
        }
        rest
    };
    let channels = |text: &str, count: usize| -> Option<Vec<f32>> {
        Some(numbers(text).get(..count)?.to_vec())
    };
    Some(match words[..] {
        ["clear", "color", ..] => Command::ClearColor(first(rest_after(2))?),
        ["clear"] => Command::Clear,
        ["color", ..] => Command::Color(first(rest_after(1))?),
        ["ortho"] => Command::OrthoWindow,
        ["ortho", ..] => Command::Ortho(first(rest_after(1))?),
        ["uniform", glsl_type, name, ..] if !glsl_type.starts_with("sampler") => Command::Uniform {
            glsl_type: glsl_type.to_owned(),
            name: name.to_owned(),
            values: numbers(rest_after(3)),
        },
        ["draw", "rect", x, y, w, h] => {
            Command::DrawRect([number(x)?, number(y)?, number(w)?, number(h)?])
        }
        ["probe", format @ ("rgb" | "rgba"), ..] => {
            let count = if format == "rgb" { 3 } else { 4 };
            let values = channels(rest_after(2), 2 + count)?;
            Command::ProbePixel {
                x: values[0] as i64,
                y: values[1] as i64,
                expected: values[2..].to_vec(),
            }
        }
        ["relative", "probe", format @ ("rgb" | "rgba"), ..] => {
            let count = if format == "rgb" { 3 } else { 4 };
            let values = channels(rest_after(3), 2 + count)?;
            // shader_runner: `x = c * width`, the last pixel for anything past it.
            let resolve = |fraction: f32, extent: u32| {
                ((fraction * extent as f32) as i64).min(i64::from(extent) - 1)
            };
            Command::ProbePixel {
                x: resolve(values[0], size[0]),
                y: resolve(values[1], size[1]),
                expected: values[2..].to_vec(),
            }
        }
        ["probe", "all", format @ ("rgb" | "rgba"), ..] => {
            let count = if format == "rgb" { 3 } else { 4 };
            let rect = [0, 0, i64::from(size[0]), i64::from(size[1])];
            Command::ProbeRect { rect, expected: channels(rest_after(3), count)? }
        }
        ["probe", "rect", format @ ("rgb" | "rgba"), ..] => {
            let count = if format == "rgb" { 3 } else { 4 };
            let values = channels(rest_after(3), 4 + count)?;
            Command::ProbeRect {
                rect: std::array::from_fn(|index| values[index] as i64),
                expected: values[4..].to_vec(),
            }
        }
        _ => return None,
    })
}

const IDENTITY: [f32; 16] =
    [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];

/// `glOrtho(left, right, bottom, top, -1, 1)`, column-major.
fn ortho(left: f32, right: f32, bottom: f32, top: f32) -> [f32; 16] {
    let (near, far) = (-1.0f64, 1.0f64);
    let (l, r, b, t) = (f64::from(left), f64::from(right), f64::from(bottom), f64::from(top));
    let matrix = [
        2.0 / (r - l),
        0.0,
        0.0,
        0.0,
        0.0,
        2.0 / (t - b),
        0.0,
        0.0,
        0.0,
        0.0,
        -2.0 / (far - near),
        0.0,
        -(r + l) / (r - l),
        -(t + b) / (t - b),
        -(far + near) / (far - near),
        1.0,
    ];
    matrix.map(|value| value as f32)
}

impl Test {
    /// The program: the file's shaders, GL's fixed function for a missing stage, each with the
    /// `#version` of `[require]` when it has none.
    fn program(&self) -> Result<(Program, shadegrade::Submission), String> {
        let with_version = |text: &str| {
            if text.contains("#version ") {
                text.to_owned()
            } else {
                format!("#version {}\n{text}", self.glsl_version)
            }
        };
        let fragment = self
            .fragment
            .clone()
            .unwrap_or_else(|| "void main() { gl_FragColor = gl_Color; }\n".to_owned());
        let vertex = self.vertex.clone().unwrap_or_else(|| {
            if fragment.contains("gl_Color") {
                format!(
                    "uniform vec4 {CURRENT_COLOR};\n\
                     void main() {{ gl_Position = ftransform(); gl_FrontColor = {CURRENT_COLOR}; }}\n"
                )
            } else {
                "void main() { gl_Position = ftransform(); }\n".to_owned()
            }
        });
        let submission = shadegrade::reference::from_shaders(
            "piglit",
            &with_version(&vertex),
            &with_version(&fragment),
        );
        if submission.shaders.len() != 2 {
            return Err("the shaders were not found as one vertex and one fragment".to_owned());
        }
        let program = glsl::compile_program(&submission, 0, 1);
        Ok((program, submission))
    }
}

/// What the test script has set so far.
struct State {
    clear_color: [f32; 4],
    current_color: [f32; 4],
    projection: [f32; 16],
    /// Top-level uniform name -> all its numbers, as `RenderInput::uniforms` takes them.
    uniforms: BTreeMap<String, Vec<f32>>,
}

impl State {
    /// `uniform TYPE NAME VALUES`: `NAME` is a uniform, an element of an array (`x[2]`), a
    /// member of a struct (`s.m`) or of an element of an array of structs (`a[1].m`), as
    /// `glGetUniformLocation` takes them.
    fn set_uniform(
        &mut self,
        program: &Program,
        glsl_type: &str,
        name: &str,
        values: &[f32],
    ) -> Result<(), String> {
        let expected =
            type_numbers(glsl_type).ok_or_else(|| format!("uniform type {glsl_type}"))?;
        if values.is_empty() {
            return Err(format!("no value for the {glsl_type}"));
        }
        // parse_floats reads as many numbers as the type takes; those the line leaves out keep
        // whatever was on shader_runner's stack (here zero), and extra ones are ignored.
        let mut values = values.to_vec();
        values.resize(expected, 0.0);
        let leaves = shadegrade::render::uniform_leaves(program);
        let (uniform, start, total) = resolve(&leaves, name, expected)
            .ok_or_else(|| format!("cannot get location of uniform `{name}`"))?;
        if start + expected > total {
            return Err(format!("`{name}` is past the end of `{uniform}`"));
        }
        let numbers = self.uniforms.entry(uniform).or_insert_with(|| vec![0.0; total]);
        numbers[start..start + expected].copy_from_slice(&values);
        Ok(())
    }
}

/// The numbers a value of a shader_runner uniform type takes.
fn type_numbers(glsl_type: &str) -> Option<usize> {
    let size = |text: &str| text.parse::<usize>().ok().filter(|size| (2..=4).contains(size));
    Some(match glsl_type {
        "float" | "int" | "uint" | "bool" => 1,
        _ => {
            if let Some(rest) = glsl_type.strip_prefix("mat") {
                match rest.split_once('x') {
                    Some((columns, rows)) => size(columns)? * size(rows)?,
                    None => size(rest)? * size(rest)?,
                }
            } else {
                let rest = glsl_type
                    .strip_prefix("vec")
                    .or_else(|| glsl_type.strip_prefix("ivec"))
                    .or_else(|| glsl_type.strip_prefix("uvec"))
                    .or_else(|| glsl_type.strip_prefix("bvec"))?;
                size(rest)?
            }
        }
    })
}

/// Where `name` lies: its top-level uniform, the index of its first number there, and how many
/// numbers the whole uniform takes.
fn resolve(
    leaves: &[shadegrade::render::UniformLeaf],
    name: &str,
    count: usize,
) -> Option<(String, usize, usize)> {
    let found = |leaf: &shadegrade::render::UniformLeaf, start: usize| {
        Some((leaf.uniform.clone(), start, leaf.uniform_count))
    };
    if let Some(leaf) = leaves.iter().find(|leaf| leaf.name == name) {
        return found(leaf, leaf.start);
    }
    let (base, after) = name.split_once('[')?;
    let (index, rest) = after.split_once(']')?;
    let index: usize = index.trim().parse().ok()?;
    if rest.is_empty() {
        // An element of an array of scalars, vectors or matrices (or `x[0]` for `x` itself).
        let leaf = leaves.iter().find(|leaf| leaf.name == base)?;
        return found(leaf, leaf.start + index * count);
    }
    // A member of an element of an array of structs: the leaves name element 0's members.
    let first = format!("{base}[0]");
    let leaf = leaves.iter().find(|leaf| leaf.name == format!("{first}{rest}"))?;
    let element: usize = leaves
        .iter()
        .filter(|other| other.uniform == leaf.uniform && other.name.starts_with(&first))
        .map(|other| other.count)
        .sum();
    found(leaf, leaf.start + index * element)
}

/// Draws `draw rect x y w h` into the window.
fn draw_rect(
    renderer: &Renderer,
    pipeline: &shadegrade::render::Pipeline,
    state: &State,
    window: &mut Window,
    [x, y, w, h]: [f32; 4],
) -> Result<(), RenderError> {
    let positions = [[x, y, 0.0], [x + w, y, 0.0], [x, y + h, 0.0], [x + w, y + h, 0.0]];
    let normals = [[0.0, 0.0, 1.0]; 4];
    // The triangle strip 0 1 2 3 as GL splits it: (0, 1, 2) and (2, 1, 3), each with its last
    // vertex as the provoking one.
    let triangles = [[0, 1, 2], [2, 1, 3]];
    let mut uniforms = state.uniforms.clone();
    uniforms.insert("gl_ProjectionMatrix".to_owned(), state.projection.to_vec());
    uniforms.insert("gl_ModelViewMatrix".to_owned(), IDENTITY.to_vec());
    uniforms.insert(CURRENT_COLOR.to_owned(), state.current_color.to_vec());
    let input = RenderInput {
        mesh: MeshRef { positions: &positions, normals: &normals, triangles: &triangles },
        uniforms: &uniforms,
        resolution: window.size,
        background: state.clear_color,
    };
    let frame = renderer.render(pipeline, &input)?;
    for (index, covered) in frame.coverage.iter().enumerate() {
        if *covered {
            window.pixels[index].copy_from_slice(&frame.rgba8[index * 4..index * 4 + 4]);
        }
    }
    Ok(())
}

/// The window's 8-bit pixels, row 0 at the top as in a `Frame`.
struct Window {
    size: [u32; 2],
    pixels: Vec<[u8; 4]>,
}

impl Window {
    fn new(size: [u32; 2]) -> Window {
        Window { size, pixels: vec![[0; 4]; (size[0] * size[1]) as usize] }
    }

    /// `glClear`: the colour converted to UNORM8 (clamped, rounded to nearest).
    fn clear(&mut self, color: [f32; 4]) {
        let byte = color.map(|channel| (channel.clamp(0.0, 1.0) * 255.0).round() as u8);
        self.pixels.fill(byte);
    }

    /// The pixel at window coordinates `(x, y)`, y up.
    fn at(&self, x: i64, y: i64) -> Option<[u8; 4]> {
        let [width, height] = self.size.map(i64::from);
        if !(0..width).contains(&x) || !(0..height).contains(&y) {
            return None;
        }
        Some(self.pixels[((height - 1 - y) * width + x) as usize])
    }

    fn probe_pixel(&self, x: i64, y: i64, expected: &[f32]) -> Result<(), String> {
        let pixel = self.at(x, y).ok_or_else(|| format!("({x}, {y}) is outside the window"))?;
        let probe: Vec<f32> = pixel.iter().map(|&byte| f32::from(byte) / 255.0).collect();
        let bad = expected.iter().zip(&probe).any(|(want, got)| (got - want).abs() > TOLERANCE);
        if bad {
            return Err(format!(
                "at ({x}, {y}) expected {}, observed {}",
                floats(expected),
                floats(&probe[..expected.len()])
            ));
        }
        Ok(())
    }

    fn probe_rect(&self, rect: [i64; 4], expected: &[f32]) -> Result<(), String> {
        let [x0, y0, width, height] = rect;
        // probe_rect_ubyte: the expected bytes truncated, the tolerance rounded up.
        let want: Vec<i32> = expected
            .iter()
            .map(|&channel| (channel * 255.0).clamp(0.0, 255.0) as u8 as i32)
            .collect();
        let tolerance = (TOLERANCE * 255.0).ceil() as i32;
        for y in y0..y0 + height {
            for x in x0..x0 + width {
                let pixel =
                    self.at(x, y).ok_or_else(|| format!("({x}, {y}) is outside the window"))?;
                let bad = want
                    .iter()
                    .zip(pixel)
                    .any(|(&want, got)| (i32::from(got) - want).abs() > tolerance);
                if bad {
                    return Err(format!(
                        "at ({x}, {y}) expected {}, observed {}",
                        floats(expected),
                        floats(
                            &pixel[..expected.len()]
                                .iter()
                                .map(|&byte| f32::from(byte) / 255.0)
                                .collect::<Vec<_>>()
                        )
                    ));
                }
            }
        }
        Ok(())
    }
}

fn floats(values: &[f32]) -> String {
    let parts: Vec<String> = values.iter().map(|value| format!("{value:.3}")).collect();
    format!("({})", parts.join(", "))
}
