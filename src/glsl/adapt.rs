//! The line-preserving rewrite from the GLSL a driver takes (versions 110 to 460, loose
//! uniforms, `attribute`/`varying`, `gl_FragColor`, compatibility built-ins) to the Vulkan GLSL
//! 450 that naga takes, with a byte map back to the text as extracted.
//!
//! No line ever moves: declarations are rewritten on their own line, removed ones are blanked
//! with spaces, and new declarations go on the line of the first code token. The only text
//! added after the student's last line is a new `main` that runs the initializers of the
//! student's non-`const` globals (naga keeps only constant ones; `Rewriter::late_initializers`),
//! calls the student's `main`, and then does what GL does after a vertex shader and wgpu does
//! not:
//! - the clip-space z remap from GL's [-w, w] to wgpu's [0, w], and
//! - the clamp of `gl_FrontColor` that legacy GL applies.
//!
//! The fragment stage's colour always goes out through two outputs the rewrite declares: the
//! 8-bit target at location 0 and an unclamped float copy at location 1, so NaN and Inf can be
//! seen before quantizing. The student's own outputs become plain globals.
//!
//! Uniforms: all loose uniforms of a stage become one anonymous std140 block, binding 0 for the
//! vertex stage and 1 for the fragment stage (so the two stages never need the same layout);
//! the student's own uniform blocks get bindings from 2 on, matched by block name. A `bool`
//! uniform is stored as `uint` (naga does not put `bool` in a uniform buffer) and its uses are
//! rewritten to `(name != 0u)`.
//!
//! Tests: `tests/glsl.rs`.

use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;

use super::scan::{Declaration, Scan, Storage, Token, TokenKind};
use crate::intake::Stage;

/// Names the rewrite introduces. They start with `sg_` so they never meet a student's names
/// (GLSL reserves `gl_` and naga's own use `naga_`).
pub const STUDENT_MAIN: &str = "sg_main";
pub const COLOR_OUTPUT: &str = "sg_Color";
pub const FLOAT_COLOR_OUTPUT: &str = "sg_FloatColor";
/// The locations of the fragment stage's two colour outputs: the 8-bit target, and the
/// unclamped copy that shows NaN and Inf. Location 1 is the renderer's coverage output
/// (`render::coverage`), so that the one optional target, the float image, is the last: wgpu's
/// GL backend (wgpu-hal 30, `gles::CommandEncoder::begin_render_pass`) binds colour attachment
/// `i` at `COLOR_ATTACHMENT0 + i` but clears it as draw buffer "position among the attachments
/// present", so a gap before the coverage left it uncleared, holding every earlier render's
/// silhouette.
pub const COLOR_LOCATION: u32 = 0;
pub const FLOAT_COLOR_LOCATION: u32 = 2;
pub const FRAG_COLOR: &str = "sg_FragColor";
pub const FRONT_COLOR: &str = "sg_FrontColor";
pub const FRONT_COLOR_VARYING: &str = "sg_FrontColorVarying";

/// Compatibility-profile built-ins that become ordinary attributes and uniforms a scene sets.
/// (GL name, name in the rewrite, GLSL type, is it an attribute)
const COMPATIBILITY_INPUTS: &[(&str, &str, &str, bool)] = &[
    ("gl_Vertex", "sg_Vertex", "vec4", true),
    ("gl_Normal", "sg_Normal", "vec3", true),
    ("gl_ModelViewMatrix", "sg_ModelViewMatrix", "mat4", false),
    ("gl_ProjectionMatrix", "sg_ProjectionMatrix", "mat4", false),
    ("gl_ModelViewProjectionMatrix", "sg_ModelViewProjectionMatrix", "mat4", false),
    ("gl_NormalMatrix", "sg_NormalMatrix", "mat3", false),
];

/// Compatibility built-ins shadegrade does not model: the fixed-function light and material
/// state, texture coordinates and fog. A shader using them gets a clear error naming them.
const UNSUPPORTED_BUILTINS: &[&str] = &[
    "gl_LightSource",
    "gl_FrontMaterial",
    "gl_BackMaterial",
    "gl_FrontLightProduct",
    "gl_BackLightProduct",
    "gl_LightModel",
    "gl_FrontLightModelProduct",
    "gl_BackLightModelProduct",
    "gl_TexCoord",
    "gl_MultiTexCoord0",
    "gl_MultiTexCoord1",
    "gl_MultiTexCoord2",
    "gl_MultiTexCoord3",
    "gl_SecondaryColor",
    "gl_BackColor",
    "gl_FrontSecondaryColor",
    "gl_BackSecondaryColor",
    "gl_FogCoord",
    "gl_Fog",
    "gl_FogFragCoord",
    "gl_ClipVertex",
    "gl_EyePlaneS",
    "gl_ObjectPlaneS",
];

/// One uniform as the rewrite declared it, before naga computes its offset.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformDeclaration {
    /// The name a scene uses: the student's name, or the GL name of a compatibility matrix.
    pub name: String,
    /// The member name inside the block.
    pub member: String,
    /// The GLSL type as the student wrote it (`vec4`, `float[3]`, `Light`).
    pub glsl_type: String,
    /// The initializer text of `uniform float x = 1.0;`, GL's value until the program sets one.
    pub initializer: Option<String>,
    /// Where the student declared it, in the extracted text (`None` for a compatibility matrix).
    pub declared_at: Option<Range<usize>>,
}

/// An attribute or varying with the location the rewrite gave it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Interface {
    /// The student's name (the GL name for `gl_Vertex`, `gl_Normal`, `gl_FrontColor`).
    pub name: String,
    pub glsl_type: String,
    pub location: u32,
    /// Where it is declared in the extracted text; for a built-in, its first use.
    pub declared_at: Range<usize>,
}

/// A problem the rewrite itself found: a built-in it cannot model, a sampler.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdaptProblem {
    pub range: Range<usize>,
    pub message: String,
    /// naga's messages that mention this name are dropped, since this one says it better.
    pub name: String,
}

/// The rewritten shader.
#[derive(Debug, Clone, PartialEq)]
pub struct Adapted {
    pub stage: Stage,
    /// Vulkan GLSL 450 for naga.
    pub text: String,
    /// For every byte of `text`, the byte of the extracted text it came from.
    pub map: Vec<u32>,
    /// `#version` as the student wrote it: number (110 when absent) and profile.
    pub version: u32,
    pub profile: String,
    pub uniforms: Vec<UniformDeclaration>,
    /// Vertex inputs (vertex stage only).
    pub attributes: Vec<Interface>,
    /// Vertex outputs or fragment inputs.
    pub varyings: Vec<Interface>,
    /// The student's uniform blocks: block name and the binding given to it.
    pub blocks: Vec<(String, u32)>,
    pub problems: Vec<AdaptProblem>,
    /// Does the shader define `main`?
    pub has_main: bool,
}

/// What the rewrite of one stage needs to know about the program: the varying locations both
/// stages agree on, and the bindings of named uniform blocks.
#[derive(Debug, Clone, Default)]
pub struct LinkTable {
    pub varying_locations: BTreeMap<String, u32>,
    pub block_bindings: BTreeMap<String, u32>,
}

/// Uniform block bindings: the vertex stage's loose uniforms, the fragment stage's, then the
/// student's named blocks.
pub const VERTEX_BLOCK_BINDING: u32 = 0;
pub const FRAGMENT_BLOCK_BINDING: u32 = 1;
const FIRST_NAMED_BLOCK_BINDING: u32 = 2;

fn word<'a>(text: &'a str, token: &Token) -> &'a str {
    &text[token.range.clone()]
}

/// Builds the table both stages of a program are rewritten with, from their scans. Varyings
/// are matched by name, as GL links them; one the student placed with `layout(location = N)`
/// keeps N, the others get the lowest free locations in the vertex stage's order.
pub fn link_table(stages: &[(&str, &Scan, Stage)]) -> LinkTable {
    let mut explicit = BTreeMap::new();
    let mut names = Vec::new();
    let mut block_names = Vec::new();
    for &(text, scan, stage) in stages {
        for declaration in &scan.declarations {
            let is_varying = matches!(
                (stage, declaration.storage),
                (_, Storage::Varying)
                    | (Stage::Vertex, Storage::Out)
                    | (Stage::Fragment, Storage::In)
            );
            if !is_varying {
                continue;
            }
            let location = declaration
                .layout
                .as_ref()
                .and_then(|layout| layout_location(&text[layout.clone()]));
            let type_text = &text[declaration.type_range.clone()];
            for declarator in &declaration.declarators {
                let name = text[declarator.name.clone()].to_owned();
                let array = declarator.array.clone().map(|range| &text[range]);
                if let Some(location) = location {
                    explicit.entry(name.clone()).or_insert(location);
                }
                if !names.iter().any(|(known, _)| *known == name) {
                    names.push((name, location_count(type_text, array)));
                }
            }
        }
        let uses_front_color = scan.tokens.iter().any(|token| {
            let name = word(text, token);
            (stage == Stage::Vertex && name == "gl_FrontColor")
                || (stage == Stage::Fragment && name == "gl_Color")
        });
        if uses_front_color && !names.iter().any(|(name, _)| name == "gl_FrontColor") {
            names.push(("gl_FrontColor".to_owned(), 1));
        }
        for (range, _) in &scan.uniform_blocks {
            if let Some(name) = block_name(text, scan, range)
                && !block_names.contains(&name)
            {
                block_names.push(name);
            }
        }
    }
    let mut table = LinkTable::default();
    // Each varying takes one location per array element and matrix column, as GL counts them:
    // the placed ones first, then the lowest run of free locations long enough for each other.
    let mut used: Vec<u32> = Vec::new();
    for (name, count) in &names {
        if let Some(&location) = explicit.get(name) {
            used.extend(location..location.saturating_add(*count));
        }
    }
    for (name, count) in names {
        let location = match explicit.get(&name) {
            Some(&location) => location,
            None => {
                let free = (0u32..)
                    .find(|&start| {
                        (start..start.saturating_add(count)).all(|at| !used.contains(&at))
                    })
                    .unwrap_or(0);
                used.extend(free..free.saturating_add(count));
                free
            }
        };
        table.varying_locations.insert(name, location);
    }
    for (index, name) in block_names.into_iter().enumerate() {
        table.block_bindings.insert(name, FIRST_NAMED_BLOCK_BINDING + index as u32);
    }
    table
}

/// How many locations a varying of `type_text` (with its own array suffix `array`, such as
/// `[3]`) takes: one per array element and per matrix column (`mat3 m[2]` takes 6). A size
/// that is not a number (a macro) counts as 1, which leaves an overlap to naga's link check.
/// At most [`MAX_LOCATION_COUNT`]: more is far past any driver's limit, and naga refuses it.
fn location_count(type_text: &str, array: Option<&str>) -> u32 {
    let elements = |suffixes: &str| -> u32 {
        suffixes
            .split('[')
            .skip(1)
            .map(|size| size.trim_end_matches(|c: char| c == ']' || c.is_whitespace()).trim())
            .map(|size| size.parse::<u32>().ok().filter(|&size| size > 0).unwrap_or(1))
            .fold(1u32, u32::saturating_mul)
    };
    let (base, type_suffix) = match type_text.find('[') {
        Some(at) => (type_text[..at].trim(), &type_text[at..]),
        None => (type_text.trim(), ""),
    };
    let columns = base
        .strip_prefix("mat")
        .or_else(|| base.strip_prefix("dmat"))
        .and_then(|shape| shape.chars().next())
        .and_then(|columns| columns.to_digit(10))
        .unwrap_or(1);
    (columns * elements(type_suffix))
        .saturating_mul(elements(array.unwrap_or("")))
        .min(MAX_LOCATION_COUNT)
}

/// The most locations [`location_count`] gives one varying (GL guarantees 16 vec4 varyings,
/// Vulkan drivers 32 or so).
const MAX_LOCATION_COUNT: u32 = 256;

/// The number in `layout(location = N)`, if the layout names one.
pub fn layout_location(layout: &str) -> Option<u32> {
    let inner = layout.split_once('(')?.1.trim_end_matches(')');
    inner.split(',').find_map(|part| {
        let (key, value) = part.split_once('=')?;
        (key.trim() == "location").then(|| value.trim().parse().ok()).flatten()
    })
}

fn block_name(text: &str, scan: &Scan, range: &Range<usize>) -> Option<String> {
    let tokens = &scan.tokens;
    let first = tokens.iter().position(|token| token.range.start >= range.start)?;
    let open = (first..tokens.len()).find(|&index| tokens[index].kind == TokenKind::Punct(b'{'))?;
    (open > first).then(|| word(text, &tokens[open - 1]).to_owned())
}

/// A text edit: replace `range` of the original with `text`.
struct Edit {
    range: Range<usize>,
    text: String,
}

/// Blanks a range, keeping its line breaks, so nothing after it moves.
fn blank(original: &str, range: Range<usize>) -> Edit {
    let text = original[range.clone()]
        .chars()
        .map(|c| if c == '\n' || c == '\r' { c } else { ' ' })
        .collect();
    Edit { range, text }
}

/// Applies edits sorted by position and builds the byte map. Bytes of a same-length
/// replacement map one to one (so blanked text keeps exact positions); other replacements map
/// to the start of what they replace.
fn apply(original: &str, mut edits: Vec<Edit>) -> (String, Vec<u32>) {
    edits.sort_by_key(|edit| (edit.range.start, edit.range.end));
    let mut text = String::with_capacity(original.len() + 256);
    let mut map = Vec::with_capacity(original.len() + 256);
    let mut position = 0;
    for edit in edits {
        if edit.range.start < position {
            continue; // Overlapping edits cannot come from one scan; keep the first.
        }
        text.push_str(&original[position..edit.range.start]);
        map.extend((position..edit.range.start).map(|offset| offset as u32));
        let same_length = edit.text.len() == edit.range.len();
        for (index, _) in edit.text.bytes().enumerate() {
            let source = if same_length { edit.range.start + index } else { edit.range.start };
            map.push(source as u32);
        }
        text.push_str(&edit.text);
        position = edit.range.end;
    }
    text.push_str(&original[position..]);
    map.extend((position..original.len()).map(|offset| offset as u32));
    (text, map)
}

/// Rewrites one stage. `text` is the GLSL as extracted; `scan` its scan.
pub fn adapt(text: &str, scan: &Scan, stage: Stage, link: &LinkTable) -> Adapted {
    let mut rewriter = Rewriter::new(text, scan, stage, link);
    rewriter.version();
    rewriter.declarations();
    rewriter.built_ins();
    rewriter.do_while_loops();
    rewriter.short_circuits();
    rewriter.derivatives_y_up();
    rewriter.compatibility_inputs();
    rewriter.front_color();
    rewriter.uniform_block();
    rewriter.named_blocks();
    rewriter.main_wrapper();
    rewriter.finish()
}

/// The rewrite of one stage, one method per phase ([`adapt`] runs them in order). Each phase
/// adds edits (which never move a line) and declarations for the prelude, and records what the
/// stage declares in the [`Adapted`] it builds.
struct Rewriter<'a> {
    text: &'a str,
    scan: &'a Scan,
    stage: Stage,
    link: &'a LinkTable,
    edits: Vec<Edit>,
    /// Declarations the rewrite adds, on the line of the first code token.
    prelude: String,
    adapted: Adapted,
    /// The student's loose uniform declarations, blanked and declared again in one block.
    loose_uniforms: Vec<&'a Declaration>,
    /// Names of `bool` uniforms, stored as `uint` in the block.
    bool_uniforms: Vec<String>,
    /// Attribute locations taken: the student's own, then those handed out.
    attribute_locations_used: BTreeSet<u32>,
    /// No location below this one is free (a search from 0 for each attribute took time
    /// quadratic in their number: a fuzz case).
    attribute_locations_from: u32,
    /// The compatibility inputs the shader uses, with their first use.
    compatibility_uses: BTreeMap<&'static str, Range<usize>>,
    fragment_color_written: bool,
    front_color_used: Option<Range<usize>>,
    /// The rewrite's own `main`, appended after the student's last line.
    wrapper: String,
    /// Globals whose initializers run at the start of the rewrite's `main`, in order: their
    /// names (`sg_init_NAME()` returns each one's value).
    late_initialized: Vec<String>,
}

impl<'a> Rewriter<'a> {
    fn new(text: &'a str, scan: &'a Scan, stage: Stage, link: &'a LinkTable) -> Rewriter<'a> {
        let adapted = Adapted {
            stage,
            text: String::new(),
            map: Vec::new(),
            version: scan.version.as_ref().map_or(110, |version| version.1),
            profile: scan.version.as_ref().map_or_else(String::new, |version| version.2.clone()),
            uniforms: Vec::new(),
            attributes: Vec::new(),
            varyings: Vec::new(),
            blocks: Vec::new(),
            problems: Vec::new(),
            has_main: false,
        };
        // Attributes the student placed keep their locations; the others get the lowest free
        // ones.
        let attribute_locations_used = scan
            .declarations
            .iter()
            .filter(|declaration| {
                stage == Stage::Vertex
                    && matches!(declaration.storage, Storage::In | Storage::Attribute)
            })
            .filter_map(|declaration| {
                declaration
                    .layout
                    .as_ref()
                    .and_then(|layout| layout_location(&text[layout.clone()]))
            })
            .collect();
        Rewriter {
            text,
            scan,
            stage,
            link,
            edits: Vec::new(),
            prelude: String::new(),
            adapted,
            loose_uniforms: Vec::new(),
            bool_uniforms: Vec::new(),
            attribute_locations_used,
            attribute_locations_from: 0,
            compatibility_uses: BTreeMap::new(),
            fragment_color_written: false,
            front_color_used: None,
            wrapper: String::new(),
            late_initialized: Vec::new(),
        }
    }

    fn varying_location(&self, name: &str) -> u32 {
        self.link.varying_locations.get(name).copied().unwrap_or(0)
    }

    fn next_attribute_location(&mut self) -> u32 {
        let used = &self.attribute_locations_used;
        let free = (self.attribute_locations_from..)
            .find(|location| !used.contains(location))
            .unwrap_or(0);
        self.attribute_locations_used.insert(free);
        self.attribute_locations_from = free + 1;
        free
    }

    /// The version line becomes 450 in place (a shader without one is taken as naga's
    /// default), and stray semicolons at global scope are blanked.
    fn version(&mut self) {
        if let Some((range, _, _)) = &self.scan.version {
            self.edits.push(Edit { range: range.clone(), text: "#version 450".to_owned() });
        }
        for range in &self.scan.stray_semicolons {
            self.edits.push(blank(self.text, range.clone()));
        }
    }

    /// Global declarations: loose uniforms are collected (and declared again in one block
    /// later), attributes and varyings get locations, the fragment stage's own colour output
    /// becomes a plain global.
    fn declarations(&mut self) {
        let (text, stage) = (self.text, self.stage);
        for declaration in &self.scan.declarations {
            let type_text = &text[declaration.type_range.clone()];
            let kept: String = declaration
                .kept_qualifiers
                .iter()
                .map(|range| format!("{} ", &text[range.clone()]))
                .collect();
            match (stage, declaration.storage) {
                (_, Storage::Uniform) => {
                    if is_texture_type(type_text) {
                        // Reported once per shader with the other texture uses, in built_ins.
                        self.edits.push(blank(text, declaration.range.clone()));
                        continue;
                    }
                    self.loose_uniforms.push(declaration);
                    for declarator in &declaration.declarators {
                        let name = text[declarator.name.clone()].to_owned();
                        let array =
                            declarator.array.as_ref().map_or("", |range| &text[range.clone()]);
                        let glsl_type = format!("{type_text}{array}");
                        let member = if type_text == "bool" {
                            self.bool_uniforms.push(name.clone());
                            format!("sg_bool_{name}")
                        } else {
                            name.clone()
                        };
                        self.adapted.uniforms.push(UniformDeclaration {
                            name,
                            member,
                            glsl_type,
                            initializer: declarator
                                .initializer
                                .as_ref()
                                .map(|range| text[range.clone()].trim().to_owned()),
                            declared_at: Some(declaration.range.clone()),
                        });
                    }
                }
                (Stage::Vertex, Storage::Attribute | Storage::In) => {
                    let mut replacement = String::new();
                    let explicit = declaration
                        .layout
                        .as_ref()
                        .and_then(|layout| layout_location(&text[layout.clone()]));
                    for (index, declarator) in declaration.declarators.iter().enumerate() {
                        let location = match explicit {
                            Some(location) => location.saturating_add(index as u32),
                            None => self.next_attribute_location(),
                        };
                        let name = &text[declarator.name.clone()];
                        self.adapted.attributes.push(Interface {
                            name: name.to_owned(),
                            glsl_type: type_text.to_owned(),
                            location,
                            declared_at: declaration.range.clone(),
                        });
                        replacement.push_str(&format!(
                            "layout(location = {location}) {kept}in {type_text} {name};"
                        ));
                    }
                    self.edits.push(replace_keeping_length(
                        text,
                        declaration.range.clone(),
                        replacement,
                    ));
                }
                (Stage::Vertex, Storage::Varying | Storage::Out)
                | (Stage::Fragment, Storage::Varying | Storage::In) => {
                    let direction = if stage == Stage::Vertex { "out" } else { "in" };
                    let mut replacement = String::new();
                    for declarator in &declaration.declarators {
                        let name = &text[declarator.name.clone()];
                        let array =
                            declarator.array.as_ref().map_or("", |range| &text[range.clone()]);
                        let location = self.varying_location(name);
                        self.adapted.varyings.push(Interface {
                            name: name.to_owned(),
                            glsl_type: format!("{type_text}{array}"),
                            location,
                            declared_at: declaration.range.clone(),
                        });
                        replacement.push_str(&format!(
                            "layout(location = {location}) {kept}{direction} {type_text} {name}{array};"
                        ));
                    }
                    self.edits.push(replace_keeping_length(
                        text,
                        declaration.range.clone(),
                        replacement,
                    ));
                }
                (Stage::Fragment, Storage::Out) => {
                    // The student's colour output becomes a plain global; the rewrite's own
                    // outputs carry it to the targets.
                    let start = declaration
                        .layout
                        .as_ref()
                        .map_or(declaration.range.start, |layout| layout.start);
                    self.edits.push(blank(text, start..declaration.type_start));
                }
                (_, Storage::Plain) => self.late_initializers(declaration),
                _ => {}
            }
        }
    }

    /// A global that is not `const` and has an initializer (`vec4 c = a + b;`, `vec3 L =
    /// normalize(light_position.xyz);`, which GLSL 1.10 and Mesa take): naga keeps the
    /// initializer only when it is a constant expression and silently drops any other (the
    /// global starts at zero). GL runs it before `main`, so the rewrite does: the declaration
    /// becomes `vec4 c; vec4 sg_init_c() { return a + b; }` on its own line, the expression's
    /// bytes where they were (errors and traces point at the student's text), and the
    /// rewrite's `main` assigns `c = sg_init_c();` before calling the student's.
    fn late_initializers(&mut self, declaration: &Declaration) {
        let text = self.text;
        if declaration.is_const(text) {
            return;
        }
        let type_text = &text[declaration.type_range.clone()];
        for (index, declarator) in declaration.declarators.iter().enumerate() {
            let Some(initializer) = declarator.initializer.clone() else { continue };
            let array = declarator.array.as_ref().map_or("", |range| &text[range.clone()]);
            let return_type = format!("{type_text}{array}");
            if return_type.contains("[]") {
                continue; // An unsized array's type cannot be written as a return type.
            }
            let name = &text[declarator.name.clone()];
            let declared_end = declarator.array.as_ref().map_or(declarator.name.end, |a| a.end);
            self.edits.push(Edit {
                range: declared_end..initializer.start,
                text: format!("; {return_type} sg_init_{name}() {{ return "),
            });
            // Up to the next declarator's name (`, b`): the declaration goes on with its type.
            let (end, rest) = match declaration.declarators.get(index + 1) {
                Some(next) => (next.name.start, format!("; }} {type_text} ")),
                None => (declaration.range.end, "; }".to_owned()),
            };
            self.edits.push(Edit { range: initializer.end..end, text: rest });
            self.late_initialized.push(name.to_owned());
        }
    }

    /// `do { ... continue; ... } while (c);`: naga's GLSL front end lowers the condition to
    /// the end of the loop's body, so a `continue` jumps past it and the loop goes on without
    /// testing `c` (piglit's `glsl-fs-continue-inside-do-while`). GLSL's `continue` goes to the
    /// condition. The rewrite makes the body a loop of one pass, which a `continue` ends,
    /// and carries a `break` out of it: `do { bool sg_broke = true; for (; sg_broke; sg_broke
    /// = false) { ... } if (sg_broke) break; } while (c);`, on the lines of the braces, the
    /// body and the condition where they were. Only a braced body with a `continue` in it.
    fn do_while_loops(&mut self) {
        let (text, tokens) = (self.text, &self.scan.tokens);
        let punct = |index: usize, c: u8| {
            tokens.get(index).is_some_and(|token| token.kind == TokenKind::Punct(c))
        };
        let keyword = |index: usize, name: &str| {
            tokens.get(index).is_some_and(|token| {
                token.kind == TokenKind::Identifier && word(text, token) == name
            })
        };
        for index in 0..tokens.len() {
            if !keyword(index, "do") || !punct(index + 1, b'{') {
                continue;
            }
            // The body's closing brace.
            let mut depth = 0usize;
            let mut close = None;
            for (offset, token) in tokens[index + 1..].iter().enumerate() {
                match token.kind {
                    TokenKind::Punct(b'{') => depth += 1,
                    TokenKind::Punct(b'}') => {
                        depth -= 1;
                        if depth == 0 {
                            close = Some(index + 1 + offset);
                            break;
                        }
                    }
                    _ => {}
                }
            }
            let Some(close) = close else { continue };
            let has_continue = (index + 2..close).any(|inner| keyword(inner, "continue"));
            if !has_continue || !keyword(close + 1, "while") {
                continue;
            }
            let open = tokens[index + 1].range.end;
            self.edits.push(Edit {
                range: open..open,
                text: " bool sg_broke = true; for (; sg_broke; sg_broke = false) {".to_owned(),
            });
            self.edits.push(Edit {
                range: tokens[close].range.clone(),
                text: "} if (sg_broke) break; }".to_owned(),
            });
        }
    }

    /// `a && b` and `a || b` whose right side has a side effect (`++x`, an assignment, a call
    /// of one of the student's functions, which may write a global or an `out` argument):
    /// naga's GLSL front end evaluates both sides, where GLSL evaluates the right one only when
    /// the left does not decide (piglit's `and-operator-short-circuit`). naga lowers `?:` to an
    /// `if`, so the rewrite writes such an operator as one: `((a)?(b):false)` and
    /// `((a)?true:(b))`, on the operands' own lines. An operator whose right side cannot have
    /// an effect is left as the student wrote it: both readings give the same value.
    fn short_circuits(&mut self) {
        let (text, tokens) = (self.text, &self.scan.tokens);
        let punct = |index: usize, c: u8| {
            tokens.get(index).is_some_and(|token| token.kind == TokenKind::Punct(c))
        };
        // Tokens `index` and `index + 1` are one operator written `cc`.
        let pair = |index: usize, c: u8| {
            punct(index, c)
                && punct(index + 1, c)
                && tokens[index].range.end == tokens[index + 1].range.start
        };
        let adjacent_before = |index: usize, c: u8| {
            index > 0
                && punct(index - 1, c)
                && tokens[index - 1].range.end == tokens[index].range.start
        };
        // A `=` that assigns (`=`, `+=`, `<<=`), not one of `==`, `!=`, `<=`, `>=`.
        let assigns = |index: usize| {
            if !punct(index, b'=') || pair(index, b'=') || adjacent_before(index, b'=') {
                return false;
            }
            if adjacent_before(index, b'!') {
                return false;
            }
            for c in [b'<', b'>'] {
                if adjacent_before(index, c) {
                    return adjacent_before(index - 1, c);
                }
            }
            true
        };
        let user_functions: BTreeSet<&str> =
            self.scan.functions.iter().map(|(name, _)| &text[name.clone()]).collect();
        let has_effect = |index: usize| {
            pair(index, b'+')
                || pair(index, b'-')
                || assigns(index)
                || (tokens[index].kind == TokenKind::Identifier
                    && user_functions.contains(word(text, &tokens[index]))
                    && punct(index + 1, b'('))
        };
        let ends_expression = |index: usize| {
            let token = &tokens[index];
            matches!(
                token.kind,
                TokenKind::Directive | TokenKind::Punct(b';' | b',' | b'?' | b':' | b'{' | b'}')
            ) || assigns(index)
                || (token.kind == TokenKind::Identifier
                    && matches!(word(text, token), "return" | "else" | "do"))
        };
        // Text inserted before a token (`((`) and after one (the closings, innermost first:
        // the shorter span).
        let mut openings: BTreeMap<usize, String> = BTreeMap::new();
        let mut closings: BTreeMap<usize, Vec<(usize, &str)>> = BTreeMap::new();
        for (_, body) in &self.scan.functions {
            let first = tokens.partition_point(|token| token.range.start <= body.start);
            let last = tokens.partition_point(|token| token.range.end < body.end);
            for index in first..last {
                let and = pair(index, b'&');
                if !and && !pair(index, b'|') {
                    continue;
                }
                // The right operand: up to an operator that binds less (`||` for both, and
                // `&&` and `^^` for `&&`), or the end of the expression.
                let right_stops = |at: usize| {
                    ends_expression(at)
                        || pair(at, b'|')
                        || (and && (pair(at, b'&') || pair(at, b'^')))
                };
                // The left operand: back to an operator that binds less, or the expression's
                // start (`a && b && c` is `(a && b) && c`, so a chain stays in it).
                let left_stops = |at: usize| {
                    ends_expression(at)
                        || (and && at > 0 && (pair(at - 1, b'|') || pair(at - 1, b'^')))
                };
                let right_end = operand_end(tokens, index + 2..last, true, right_stops);
                let left_start = operand_end(tokens, first..index, false, left_stops);
                let (Some(left_start), Some(right_end)) = (left_start, right_end) else {
                    continue;
                };
                if !(index + 2..=right_end).any(has_effect) {
                    continue;
                }
                let (start, end) = (tokens[left_start].range.start, tokens[right_end].range.end);
                openings.entry(start).or_default().push_str("((");
                let (operator, closing) =
                    if and { (")?(", "):false)") } else { (")?true:(", "))") };
                self.edits.push(Edit {
                    range: tokens[index].range.start..tokens[index + 1].range.end,
                    text: operator.to_owned(),
                });
                closings.entry(end).or_default().push((end - start, closing));
            }
        }
        for (at, text) in openings {
            self.edits.push(Edit { range: at..at, text });
        }
        for (at, mut texts) in closings {
            texts.sort_by_key(|&(span, _)| span);
            let text = texts.into_iter().map(|(_, closing)| closing).collect();
            self.edits.push(Edit { range: at..at, text });
        }
    }

    /// `dFdy` with GL's sign: GL's window y runs up, Vulkan's (and so naga's and wgpu's)
    /// down, so the rewrite writes `dFdy(v)` as `(-dFdy(v))` (and `dFdyFine`, `dFdyCoarse`) in
    /// a fragment shader, the call's bytes in place. `gl_FragCoord` gets GL's origin from the
    /// backends (`render::window`); `dFdx` and `fwidth` need nothing.
    fn derivatives_y_up(&mut self) {
        if self.stage != Stage::Fragment {
            return;
        }
        let (text, tokens) = (self.text, &self.scan.tokens);
        for index in 0..tokens.len() {
            let token = &tokens[index];
            let is_call = token.kind == TokenKind::Identifier
                && matches!(word(text, token), "dFdy" | "dFdyFine" | "dFdyCoarse")
                && tokens.get(index + 1).is_some_and(|t| t.kind == TokenKind::Punct(b'('));
            if !is_call {
                continue;
            }
            let mut depth = 0usize;
            let close = tokens[index + 1..].iter().find(|t| {
                match t.kind {
                    TokenKind::Punct(b'(') => depth += 1,
                    TokenKind::Punct(b')') => depth -= 1,
                    _ => {}
                }
                depth == 0
            });
            let Some(close) = close else { continue };
            // Replacements, not insertions, so that `short_circuits`' insertions at the same
            // places nest around them.
            let name = word(text, token);
            self.edits.push(Edit { range: token.range.clone(), text: format!("(-{name}") });
            self.edits.push(Edit { range: close.range.clone(), text: "))".to_owned() });
        }
    }

    /// Uses of built-ins: compatibility inputs and `ftransform()` renamed to the inputs a scene
    /// sets, `gl_FragColor` and `gl_FragData[0]` to the rewrite's colour, `gl_FrontColor` to
    /// a varying, `bool` uniforms read from their `uint`; textures and fixed-function state
    /// that shadegrade does not model are problems, each named once.
    fn built_ins(&mut self) {
        let (text, stage) = (self.text, self.stage);
        let tokens = &self.scan.tokens;
        let mut index = 0;
        while index < tokens.len() {
            let token = &tokens[index];
            if token.kind != TokenKind::Identifier {
                index += 1;
                continue;
            }
            let name = word(text, token);
            if let Some(&(gl_name, ours, _, _)) =
                COMPATIBILITY_INPUTS.iter().find(|entry| entry.0 == name)
            {
                self.compatibility_uses.entry(gl_name).or_insert(token.range.clone());
                self.edits.push(Edit { range: token.range.clone(), text: ours.to_owned() });
            } else if name == "ftransform"
                && tokens.get(index + 1).is_some_and(|t| t.kind == TokenKind::Punct(b'('))
                && tokens.get(index + 2).is_some_and(|t| t.kind == TokenKind::Punct(b')'))
            {
                self.compatibility_uses
                    .entry("gl_ModelViewProjectionMatrix")
                    .or_insert(token.range.clone());
                self.compatibility_uses.entry("gl_Vertex").or_insert(token.range.clone());
                let range = token.range.start..tokens[index + 2].range.end;
                self.edits.push(Edit {
                    range,
                    text: "(sg_ModelViewProjectionMatrix * sg_Vertex)".to_owned(),
                });
                index += 3;
                continue;
            } else if stage == Stage::Fragment && name == "gl_FragColor" {
                self.fragment_color_written = true;
                self.edits.push(Edit { range: token.range.clone(), text: FRAG_COLOR.to_owned() });
            } else if stage == Stage::Fragment
                && name == "gl_FragData"
                && tokens.get(index + 1).is_some_and(|t| t.kind == TokenKind::Punct(b'['))
                && tokens.get(index + 2).is_some_and(|t| word(text, t) == "0")
                && tokens.get(index + 3).is_some_and(|t| t.kind == TokenKind::Punct(b']'))
            {
                self.fragment_color_written = true;
                let range = token.range.start..tokens[index + 3].range.end;
                self.edits.push(Edit { range, text: FRAG_COLOR.to_owned() });
                index += 4;
                continue;
            } else if (stage == Stage::Vertex && name == "gl_FrontColor")
                || (stage == Stage::Fragment && name == "gl_Color")
            {
                self.front_color_used.get_or_insert(token.range.clone());
                let ours = if stage == Stage::Vertex { FRONT_COLOR } else { FRONT_COLOR_VARYING };
                self.edits.push(Edit { range: token.range.clone(), text: ours.to_owned() });
            } else if is_texture_type(name) {
                if !self.adapted.problems.iter().any(|problem| is_texture_type(&problem.name)) {
                    self.adapted.problems.push(AdaptProblem {
                        range: token.range.clone(),
                        message: format!(
                            "textures are not supported: `{name}` needs an image, and the HW#22 scenes provide none"
                        ),
                        name: name.to_owned(),
                    });
                }
            } else if UNSUPPORTED_BUILTINS.contains(&name)
                || (stage == Stage::Vertex && name == "gl_Color")
            {
                if !self.adapted.problems.iter().any(|problem| problem.name == name) {
                    self.adapted.problems.push(AdaptProblem {
                        range: token.range.clone(),
                        message: format!(
                            "`{name}` is fixed-function OpenGL state that shadegrade does not model: \
                             pass the value as a uniform (as the lecture's code does) instead"
                        ),
                        name: name.to_owned(),
                    });
                }
            } else if self.bool_uniforms.iter().any(|bool_name| bool_name == name)
                && !self.loose_uniforms.iter().any(|d| d.range.contains(&token.range.start))
            {
                self.edits.push(Edit {
                    range: token.range.clone(),
                    text: format!("(sg_bool_{name} != 0u)"),
                });
            }
            index += 1;
        }
    }

    /// The compatibility inputs used: attributes declared in the prelude (vertex stage),
    /// matrices added to the uniforms.
    fn compatibility_inputs(&mut self) {
        let uses: Vec<(&'static str, Range<usize>)> =
            self.compatibility_uses.iter().map(|(name, range)| (*name, range.clone())).collect();
        for (gl_name, first_use) in uses {
            let &(_, ours, glsl_type, is_attribute) =
                COMPATIBILITY_INPUTS.iter().find(|entry| entry.0 == gl_name).expect("listed");
            if is_attribute {
                if self.stage != Stage::Vertex {
                    continue;
                }
                let location = self.next_attribute_location();
                self.prelude
                    .push_str(&format!("layout(location = {location}) in {glsl_type} {ours}; "));
                self.adapted.attributes.push(Interface {
                    name: gl_name.to_owned(),
                    glsl_type: glsl_type.to_owned(),
                    location,
                    declared_at: first_use,
                });
            } else {
                self.adapted.uniforms.push(UniformDeclaration {
                    name: gl_name.to_owned(),
                    member: ours.to_owned(),
                    glsl_type: glsl_type.to_owned(),
                    initializer: None,
                    declared_at: None,
                });
            }
        }
    }

    /// `gl_FrontColor` becomes a varying (and, in the vertex stage, a global the wrapper
    /// clamps into it, as legacy GL clamps it).
    fn front_color(&mut self) {
        let Some(first_use) = self.front_color_used.clone() else { return };
        let location = self.varying_location("gl_FrontColor");
        let direction = if self.stage == Stage::Vertex { "out" } else { "in" };
        self.prelude.push_str(&format!(
            "layout(location = {location}) {direction} vec4 {FRONT_COLOR_VARYING}; "
        ));
        if self.stage == Stage::Vertex {
            self.prelude.push_str(&format!("vec4 {FRONT_COLOR} = vec4(0.0); "));
        }
        self.adapted.varyings.push(Interface {
            name: "gl_FrontColor".to_owned(),
            glsl_type: "vec4".to_owned(),
            location,
            declared_at: first_use,
        });
    }

    /// The block of loose uniforms, with the compatibility matrices the shader uses, on the line
    /// of a loose uniform declaration; the others are blanked.
    fn uniform_block(&mut self) {
        if self.adapted.uniforms.is_empty() {
            return;
        }
        let binding =
            if self.stage == Stage::Vertex { VERTEX_BLOCK_BINDING } else { FRAGMENT_BLOCK_BINDING };
        let members: String = self
            .adapted
            .uniforms
            .iter()
            .map(|uniform| {
                let (base, array) = split_array(&uniform.glsl_type);
                let base = if base == "bool" { "uint" } else { base };
                format!("{base} {}{array}; ", uniform.member)
            })
            .collect();
        let block = format!(
            "layout(std140, set = 0, binding = {binding}) uniform sg_Uniforms {{ {members}}};"
        );
        // The block goes where the first loose uniform was declared, or after the last struct
        // that one of its members uses, so every type is declared before the block.
        let last_struct_end = self
            .scan
            .structs
            .iter()
            .filter(|(name, _)| {
                self.adapted
                    .uniforms
                    .iter()
                    .any(|uniform| split_array(&uniform.glsl_type).0 == name)
            })
            .map(|(_, range)| range.end)
            .max();
        // Of those, the last one before the first function, so that a `#define` between
        // uniforms (`uniform Light lights[N_LIGHTS];`) is seen first as well.
        let first_function =
            self.scan.functions.iter().map(|(name, _)| name.start).min().unwrap_or(usize::MAX);
        let candidates: Vec<_> = self
            .loose_uniforms
            .iter()
            .filter(|declaration| last_struct_end.is_none_or(|end| declaration.range.start >= end))
            .collect();
        let host = candidates
            .iter()
            .rev()
            .find(|declaration| declaration.range.start < first_function)
            .or(candidates.first())
            .map(|declaration| declaration.range.clone());
        for declaration in &self.loose_uniforms {
            if Some(&declaration.range) != host.as_ref() {
                self.edits.push(blank(self.text, declaration.range.clone()));
            }
        }
        match host {
            Some(range) => self.edits.push(Edit { range, text: block }),
            None => {
                self.prelude.push_str(&block);
                self.prelude.push(' ');
            }
        }
    }

    /// The student's named uniform blocks get a std140 layout and a binding.
    fn named_blocks(&mut self) {
        for (range, layout) in &self.scan.uniform_blocks {
            let Some(name) = block_name(self.text, self.scan, range) else { continue };
            let binding =
                self.link.block_bindings.get(&name).copied().unwrap_or(FIRST_NAMED_BLOCK_BINDING);
            let ours = format!("layout(std140, set = 0, binding = {binding}) ");
            match layout {
                Some(layout) => self
                    .edits
                    .push(Edit { range: layout.clone(), text: ours.trim_end().to_owned() }),
                None => self.edits.push(Edit { range: range.start..range.start, text: ours }),
            }
            self.adapted.blocks.push((name, binding));
        }
    }

    /// The student's `main` is renamed, and the rewrite's own `main`, after the student's last
    /// line, calls it and does what GL does after the stage and wgpu does not: the clip-space z
    /// remap and the `gl_FrontColor` clamp (vertex), the colour outputs (fragment).
    fn main_wrapper(&mut self) {
        let main = self.scan.main_name(self.text);
        self.adapted.has_main = main.is_some();
        if let Some(range) = main {
            self.edits.push(Edit { range, text: STUDENT_MAIN.to_owned() });
        }
        let initializers: String = self
            .late_initialized
            .iter()
            .map(|name| format!("{name} = sg_init_{name}(); "))
            .collect();
        let mut wrapper = String::new();
        match self.stage {
            Stage::Vertex => {
                wrapper.push_str(&format!("void main() {{ {initializers}{STUDENT_MAIN}(); "));
                if self.front_color_used.is_some() {
                    wrapper.push_str(&format!(
                        "{FRONT_COLOR_VARYING} = clamp({FRONT_COLOR}, 0.0, 1.0); "
                    ));
                }
                // GL's clip-space z is in [-w, w], wgpu's in [0, w].
                wrapper.push_str("gl_Position.z = 0.5 * (gl_Position.z + gl_Position.w); }\n");
            }
            Stage::Fragment => {
                self.prelude.push_str(&format!(
                    "layout(location = {COLOR_LOCATION}) out vec4 {COLOR_OUTPUT}; layout(location = {FLOAT_COLOR_LOCATION}) out vec4 {FLOAT_COLOR_OUTPUT}; "
                ));
                let color = if self.fragment_color_written {
                    self.prelude.push_str(&format!("vec4 {FRAG_COLOR} = vec4(0.0); "));
                    FRAG_COLOR.to_owned()
                } else {
                    fragment_output_expression(self.text, self.scan)
                        .unwrap_or_else(|| "vec4(0.0)".to_owned())
                };
                wrapper.push_str(&format!(
                    "void main() {{ {initializers}{STUDENT_MAIN}(); {COLOR_OUTPUT} = {color}; {FLOAT_COLOR_OUTPUT} = {color}; }}\n"
                ));
            }
        }
        if self.adapted.has_main {
            let separator = if self.text.ends_with('\n') { "" } else { "\n" };
            self.wrapper = format!("{separator}{wrapper}");
        }
    }

    /// The prelude goes on the line of the first code token and the wrapper after the last
    /// line; the edits are applied.
    fn finish(mut self) -> Adapted {
        if !self.prelude.is_empty() {
            let at = self.scan.first_code.unwrap_or(self.text.len());
            self.edits.push(Edit { range: at..at, text: std::mem::take(&mut self.prelude) });
        }
        if !self.wrapper.is_empty() {
            let end = self.text.len();
            self.edits.push(Edit { range: end..end, text: std::mem::take(&mut self.wrapper) });
        }
        let (new_text, map) = apply(self.text, self.edits);
        self.adapted.text = new_text;
        self.adapted.map = map;
        self.adapted
    }
}

/// The last token of an operand that starts next to `within`'s start (`forward`) or end (not
/// `forward`), walking away from its operator: brackets nest, and the operand ends before a
/// bracket that closes the level it is in or, at its own level, a token `stops` says ends it.
/// `None` when the operand is empty.
fn operand_end(
    tokens: &[Token],
    within: Range<usize>,
    forward: bool,
    stops: impl Fn(usize) -> bool,
) -> Option<usize> {
    let (opens, closes) =
        if forward { ([b'(', b'['], [b')', b']']) } else { ([b')', b']'], [b'(', b'[']) };
    let mut depth = 0usize;
    let mut end = None;
    let mut remaining = within;
    while let Some(at) = if forward { remaining.next() } else { remaining.next_back() } {
        match tokens[at].kind {
            TokenKind::Punct(c) if opens.contains(&c) => depth += 1,
            TokenKind::Punct(c) if closes.contains(&c) => {
                if depth == 0 {
                    break;
                }
                depth -= 1;
            }
            _ if depth == 0 && stops(at) => break,
            _ => {}
        }
        end = Some(at);
    }
    end
}

/// A replacement of a declaration: padded with spaces when shorter, so that text after it on
/// the line keeps its columns where possible.
fn replace_keeping_length(original: &str, range: Range<usize>, mut replacement: String) -> Edit {
    let original_text = &original[range.clone()];
    if original_text.contains('\n') {
        // Keep the line breaks of a declaration written over several lines.
        let breaks = original_text.matches('\n').count();
        replacement.push_str(&"\n".repeat(breaks));
    } else if replacement.len() < range.len() {
        replacement.push_str(&" ".repeat(range.len() - replacement.len()));
    }
    Edit { range, text: replacement }
}

/// `sampler2D`, `samplerCube`, `sampler2DShadow`, `image2D`...: what needs a texture.
fn is_texture_type(name: &str) -> bool {
    let rest = name.strip_prefix('i').or_else(|| name.strip_prefix('u')).unwrap_or(name);
    (rest.starts_with("sampler") && rest.len() > "sampler".len())
        || (rest.starts_with("image")
            && rest[5..].starts_with(|c: char| c.is_ascii_digit() || c == 'C' || c == 'B'))
}

/// `float[3]` -> (`float`, `[3]`).
fn split_array(glsl_type: &str) -> (&str, &str) {
    match glsl_type.find('[') {
        Some(index) => (&glsl_type[..index], &glsl_type[index..]),
        None => (glsl_type, ""),
    }
}

/// The student's first fragment output, widened to vec4 as GL writes a smaller output.
fn fragment_output_expression(text: &str, scan: &Scan) -> Option<String> {
    let declaration =
        scan.declarations.iter().find(|declaration| declaration.storage == Storage::Out)?;
    let name = &text[declaration.declarators[0].name.clone()];
    let expression = match &text[declaration.type_range.clone()] {
        "vec4" => name.to_owned(),
        "vec3" => format!("vec4({name}, 1.0)"),
        "vec2" => format!("vec4({name}, 0.0, 1.0)"),
        "float" => format!("vec4({name}, 0.0, 0.0, 1.0)"),
        _ => return None,
    };
    Some(expression)
}
