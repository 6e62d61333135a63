//! Choosing the vertex and fragment shader that draw the lit model, when a submission has
//! several (a Gouraud and a Phong pair, a skybox pair, an embedded copy of a shader file).
//!
//! A user names them with `--vs NAME` / `--fs NAME`; otherwise [`pick_pair`] ranks every
//! vertex/fragment combination. The ranking is lexicographic, strongest evidence first, so that
//! its reason can be said in one sentence:
//!
//! 1. how many of the two the program itself uses: named in code that `#if` does not switch
//!    off (`fopen("phong.vert")`, `glShaderSource(vs, 1, &vsSource, 0)`);
//! 2. whether the program names the two together, in one call or one initializer list
//!    (`InitShader("vshader53.glsl", "fshader53.glsl")`, a `LoadShaders` table);
//! 3. whether their names match once stage words are dropped (`vsSource`/`fsSource`,
//!    `Phong.vert`/`Phong.frag`, `3D.shader#vertex`/`3D.shader#fragment`);
//! 4. whether every input the fragment shader reads is an output of the vertex shader (a
//!    pair that cannot link is not what the program draws with);
//! 5. how much lighting they do: distinct lighting words among their identifiers (light,
//!    normal, diffuse, ambient, attenuation, specular, ...), since the homework is lighting;
//! 6. file order, first found first, so that the choice is stable.
//!
//! When the user names one of the two, the other is ranked by the same evidence but with (1)
//! last: naming a shader usually means choosing a branch the program switched off, and its
//! partner is then the one named with it or after it, not the one the program uses now.
//!
//! Tests: `tests/intake.rs`.

use std::collections::{BTreeSet, HashMap};

use super::lexer::{Token, TokenKind, lex};
use super::stage::words;
use super::{ShaderReference, ShaderSource, Stage, Submission};

/// Why no pair could be chosen.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PickError {
    /// `--vs`/`--fs` named a shader the submission does not have.
    #[error("no {stage} shader named {name:?}; the {stage} shaders found are: {}", list(available))]
    NotFound { name: String, stage: Stage, available: Vec<String> },
    /// `--vs`/`--fs` named a shader of the other stage.
    #[error("{name:?} is a {actual} shader, not a {wanted} shader")]
    WrongStage { name: String, wanted: Stage, actual: Stage },
    /// The submission has no shader of a stage.
    #[error("no {stage} shader found; the shaders found are: {}", list(available))]
    Missing { stage: Stage, available: Vec<String> },
}

fn list(names: &[String]) -> String {
    if names.is_empty() { "none".to_owned() } else { names.join(", ") }
}

/// The pair chosen, and why, for `extract` and the report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PairChoice {
    /// Indices into [`Submission::shaders`].
    pub vertex: usize,
    pub fragment: usize,
    /// One sentence: "vertex shader phong.vert and fragment shader phong.frag: ...".
    pub reason: String,
}

/// The vertex and fragment shader to grade (indices into [`Submission::shaders`]) and why.
/// `vs` and `fs` are names given by the user, matched exactly or else ignoring case; without
/// them the pair is ranked as this module's documentation describes.
pub fn pick_pair(
    sub: &Submission,
    vs: Option<&str>,
    fs: Option<&str>,
) -> Result<PairChoice, PickError> {
    let vertices = candidates(sub, Stage::Vertex, vs)?;
    let fragments = candidates(sub, Stage::Fragment, fs)?;
    let interfaces: Vec<Interface> = sub.shaders.iter().map(Interface::of).collect();
    let usage = Usage::of(sub);
    let one_named = vs.is_some() != fs.is_some();
    let mut best: Option<(Score, usize, usize)> = None;
    for &vertex in &vertices {
        for &fragment in &fragments {
            let score = Score::of(sub, &usage, &interfaces, vertex, fragment);
            // Strictly better only: on a tie the earlier pair stays.
            if best.as_ref().is_none_or(|(best, _, _)| score.key(one_named) > best.key(one_named)) {
                best = Some((score, vertex, fragment));
            }
        }
    }
    let Some((score, vertex, fragment)) = best else {
        // `candidates` never returns an empty list, so there is always a pair.
        return Err(PickError::Missing { stage: Stage::Vertex, available: names(sub, None) });
    };
    let n_pairs = vertices.len() * fragments.len();
    let reason = score.sentence(
        &sub.shaders[vertex],
        &sub.shaders[fragment],
        n_pairs,
        vs.is_some(),
        fs.is_some(),
    );
    Ok(PairChoice { vertex, fragment, reason })
}

/// The shaders of one stage that may be chosen: the one named, or all of that stage.
fn candidates(sub: &Submission, stage: Stage, name: Option<&str>) -> Result<Vec<usize>, PickError> {
    let Some(name) = name else {
        let all: Vec<usize> =
            (0..sub.shaders.len()).filter(|&i| sub.shaders[i].stage == stage).collect();
        if all.is_empty() {
            return Err(PickError::Missing { stage, available: names(sub, None) });
        }
        return Ok(all);
    };
    let exact = sub.shaders.iter().position(|shader| shader.name == name);
    let found = exact
        .or_else(|| sub.shaders.iter().position(|shader| shader.name.eq_ignore_ascii_case(name)));
    match found {
        Some(index) if sub.shaders[index].stage == stage => Ok(vec![index]),
        Some(index) => Err(PickError::WrongStage {
            name: sub.shaders[index].name.clone(),
            wanted: stage,
            actual: sub.shaders[index].stage,
        }),
        None => Err(PickError::NotFound {
            name: name.to_owned(),
            stage,
            available: names(sub, Some(stage)),
        }),
    }
}

fn names(sub: &Submission, stage: Option<Stage>) -> Vec<String> {
    sub.shaders
        .iter()
        .filter(|shader| stage.is_none_or(|stage| shader.stage == stage))
        .map(|shader| shader.name.clone())
        .collect()
}

/// The evidence for one vertex/fragment pair.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Score {
    /// How many of the two the program uses in active code (0 to 2).
    used: u8,
    /// The function or list that names both, if one does.
    linked: Option<String>,
    names_match: bool,
    /// Fragment inputs the vertex shader does not output.
    unmatched_inputs: Vec<String>,
    lighting_words: usize,
}

impl Score {
    fn of(
        sub: &Submission,
        usage: &Usage,
        interfaces: &[Interface],
        vertex: usize,
        fragment: usize,
    ) -> Score {
        let used = u8::from(usage.used[vertex]) + u8::from(usage.used[fragment]);
        let unmatched_inputs = interfaces[fragment]
            .inputs
            .iter()
            .filter(|input| !interfaces[vertex].outputs.contains(*input))
            .cloned()
            .collect();
        let lighting_words =
            interfaces[vertex].lighting.union(&interfaces[fragment].lighting).count();
        Score {
            used,
            linked: usage.linked_by(vertex, fragment),
            names_match: stem(&sub.shaders[vertex].name) == stem(&sub.shaders[fragment].name),
            unmatched_inputs,
            lighting_words,
        }
    }

    /// The ranking, strongest first (see the module documentation).
    fn key(&self, one_named: bool) -> (u8, bool, bool, bool, usize, u8) {
        let fits = self.unmatched_inputs.is_empty();
        let linked = self.linked.is_some();
        if one_named {
            (0, linked, self.names_match, fits, self.lighting_words, self.used)
        } else {
            (self.used, linked, self.names_match, fits, self.lighting_words, 0)
        }
    }

    fn sentence(
        &self,
        vertex: &ShaderSource,
        fragment: &ShaderSource,
        n_pairs: usize,
        vs_named: bool,
        fs_named: bool,
    ) -> String {
        let mut reasons = Vec::new();
        match (vs_named, fs_named) {
            (true, true) => reasons.push("both named by the user".to_owned()),
            (true, false) => reasons.push("vertex shader named by the user".to_owned()),
            (false, true) => reasons.push("fragment shader named by the user".to_owned()),
            (false, false) => {}
        }
        if n_pairs == 1 && !(vs_named && fs_named) {
            reasons.push("the only possible pair".to_owned());
        }
        match self.used {
            2 => reasons.push("the program uses both".to_owned()),
            1 => reasons.push("the program uses one of them".to_owned()),
            _ => {}
        }
        if let Some(linked) = &self.linked {
            reasons.push(format!("named together in {linked}"));
        }
        if self.names_match {
            reasons.push("their names match".to_owned());
        }
        if self.unmatched_inputs.is_empty() {
            reasons.push("every fragment input is a vertex output".to_owned());
        } else {
            reasons.push(format!(
                "fragment inputs not written by the vertex shader: {}",
                self.unmatched_inputs.join(", ")
            ));
        }
        reasons.push(format!("{} lighting words", self.lighting_words));
        if n_pairs > 1 {
            reasons.push(format!("best of {n_pairs} pairs"));
        }
        format!(
            "vertex shader {} and fragment shader {}: {}",
            vertex.name,
            fragment.name,
            reasons.join("; ")
        )
    }
}

/// What the program's references in active code say, gathered once.
struct Usage<'a> {
    /// Whether each shader is named in active code.
    used: Vec<bool>,
    /// The active references to each shader.
    references: Vec<Vec<&'a ShaderReference>>,
    /// For each call or initializer list: the shaders named inside it.
    inside: HashMap<u32, BTreeSet<usize>>,
}

impl<'a> Usage<'a> {
    fn of(sub: &'a Submission) -> Usage<'a> {
        let mut usage = Usage {
            used: vec![false; sub.shaders.len()],
            references: vec![Vec::new(); sub.shaders.len()],
            inside: HashMap::new(),
        };
        for reference in sub.references.iter().filter(|reference| reference.active) {
            let Some(used) = usage.used.get_mut(reference.shader) else { continue };
            *used = true;
            usage.references[reference.shader].push(reference);
            for bracket in &reference.brackets {
                usage.inside.entry(bracket.id).or_default().insert(reference.shader);
            }
        }
        usage
    }

    /// The call or initializer list that names exactly this vertex and this fragment shader
    /// (and no other shader), if there is one: "one call to InitShader", "one initializer list".
    fn linked_by(&self, vertex: usize, fragment: usize) -> Option<String> {
        for reference in &self.references[vertex] {
            // From the innermost bracket out: the first that holds the fragment shader decides.
            for bracket in reference.brackets.iter().rev() {
                let inside = &self.inside[&bracket.id];
                if inside.contains(&fragment) {
                    if inside.len() == 2 {
                        return Some(match &bracket.callee {
                            Some(callee) => format!("one call to {callee}"),
                            None => "one initializer list".to_owned(),
                        });
                    }
                    break;
                }
            }
        }
        None
    }
}

/// A shader's name without stage words, extension, path, section or subscript:
/// `Phong.vert` and `Phong.frag` both give `phong`; `vsSource` and `fsSource` both give ``.
fn stem(name: &str) -> String {
    let name = name.split('#').next().unwrap_or(name);
    let name = name.split('[').next().unwrap_or(name);
    let name = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let name = match name.rsplit_once('.') {
        Some((stem, extension)) if extension.chars().all(|c| c.is_ascii_alphanumeric()) => stem,
        _ => name,
    };
    const DROPPED: [&str; 24] = [
        "vertex", "vert", "vs", "vsh", "vshader", "fragment", "frag", "fs", "fsh", "fshader",
        "pixel", "ps", "shader", "shaders", "source", "src", "program", "code", "glsl", "v", "f",
        "p", "vtx", "string",
    ];
    words(name)
        .into_iter()
        .filter(|word| !DROPPED.contains(&word.as_str()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// What pairing needs from a shader's text.
#[derive(Debug, Clone, Default)]
struct Interface {
    /// Global `out`/`varying` variables (a vertex shader's outputs).
    outputs: BTreeSet<String>,
    /// Global `in`/`varying` variables (a fragment shader's inputs).
    inputs: BTreeSet<String>,
    /// The lighting words among the identifiers.
    lighting: BTreeSet<&'static str>,
}

/// Word beginnings that mark lighting code (`light_position`, `normalize`, `kDiffuse`,
/// `attenuation`); `att` must be a whole word (`light_att`), as `attribute` is not lighting.
const LIGHTING_WORDS: [&str; 11] = [
    "light", "normal", "diffuse", "ambient", "atten", "specular", "shinin", "phong", "lambert",
    "reflect", "material",
];

impl Interface {
    fn of(shader: &ShaderSource) -> Interface {
        let lexed = lex(&shader.text);
        let mut interface = Interface::default();
        for token in lexed.tokens.iter().filter(|token| token.kind == TokenKind::Identifier) {
            for word in words(&token.text) {
                if word == "att" {
                    interface.lighting.insert("atten");
                }
                let found = LIGHTING_WORDS.iter().filter(|lighting| word.starts_with(**lighting));
                interface.lighting.extend(found);
            }
        }
        for statement in top_level_statements(&lexed.tokens) {
            let (qualifiers, names) = declaration(statement);
            let set = match shader.stage {
                Stage::Vertex if qualifiers.iter().any(|q| q == "out" || q == "varying") => {
                    &mut interface.outputs
                }
                Stage::Fragment if qualifiers.iter().any(|q| q == "in" || q == "varying") => {
                    &mut interface.inputs
                }
                _ => continue,
            };
            set.extend(names);
        }
        interface
    }
}

/// The global statements of a GLSL text that are plain declarations (no function bodies or
/// interface blocks), each without its `;`.
fn top_level_statements(tokens: &[Token]) -> Vec<&[Token]> {
    let mut statements = Vec::new();
    let mut start = 0;
    let mut depth = 0usize;
    let mut had_block = false;
    // Whether the statement so far has a `(`: kept as the tokens go, since looking back at
    // each `}` took time quadratic in a shader of many unbalanced braces (a fuzz case).
    let mut is_function = false;
    for (index, token) in tokens.iter().enumerate() {
        if token.is_punct(b'(') {
            is_function = true;
        } else if token.is_punct(b'{') {
            depth += 1;
            had_block = true;
        } else if token.is_punct(b'}') {
            depth = depth.saturating_sub(1);
            // A function body ends its statement; an interface block goes on to its `;`.
            if depth == 0
                && is_function
                && !tokens.get(index + 1).is_some_and(|next| next.is_punct(b';'))
            {
                start = index + 1;
                had_block = false;
                is_function = false;
            }
        } else if token.is_punct(b';') && depth == 0 {
            if !had_block {
                statements.push(&tokens[start..index]);
            }
            start = index + 1;
            had_block = false;
            is_function = false;
        }
    }
    statements
}

/// The qualifiers and declared names of a global declaration such as
/// `layout(location = 0) flat out vec4 vColor, vNormal;` (names: vColor, vNormal).
fn declaration(statement: &[Token]) -> (Vec<String>, Vec<String>) {
    const QUALIFIERS: [&str; 18] = [
        "in",
        "out",
        "varying",
        "attribute",
        "uniform",
        "flat",
        "smooth",
        "noperspective",
        "centroid",
        "invariant",
        "highp",
        "mediump",
        "lowp",
        "precise",
        "const",
        "sample",
        "patch",
        "inout",
    ];
    let mut tokens = statement;
    if tokens.first().is_some_and(|t| t.is_identifier("layout"))
        && let Some(close) = tokens.iter().position(|t| t.is_punct(b')'))
    {
        tokens = &tokens[close + 1..];
    }
    if tokens.iter().any(|t| t.is_punct(b'(')) {
        return (Vec::new(), Vec::new());
    }
    let mut qualifiers = Vec::new();
    let mut index = 0;
    while let Some(token) = tokens.get(index) {
        if token.kind == TokenKind::Identifier && QUALIFIERS.contains(&token.text.as_str()) {
            qualifiers.push(token.text.clone());
            index += 1;
        } else {
            break;
        }
    }
    // The type, then names separated by commas (array sizes skipped).
    let mut names = Vec::new();
    let mut expect_name = true;
    let mut depth = 0usize;
    for token in tokens.iter().skip(index + 1) {
        if token.is_punct(b'[') {
            depth += 1;
        } else if token.is_punct(b']') {
            depth = depth.saturating_sub(1);
        } else if depth == 0 && token.is_punct(b',') {
            expect_name = true;
        } else if depth == 0 && expect_name && token.kind == TokenKind::Identifier {
            names.push(token.text.clone());
            expect_name = false;
        }
    }
    (qualifiers, names)
}
