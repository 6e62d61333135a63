//! Portability warnings: what naga (and so shadegrade) accepts but a strict driver would reject
//! under the `#version` the student wrote, such as `inverse()` under `#version 130` (inverse is
//! GLSL 1.40; Mesa says "no function with name 'inverse'"). Each is a warning with its line: the
//! grade does not depend on it, but the student's program may not run on the course machines.
//!
//! The rules come from the GLSL specifications 1.10 to 4.60 and were checked against Mesa 22.3
//! (a compatibility-profile context, as freeglut gives the course's program) and against
//! glslangValidator over the corpus (`tests/glsl.rs`, the oracle test, lists the differences).
//! Deprecated features (`gl_FragColor`, `attribute`, `varying` under `#version 150` and later)
//! are not warned about: only a forward-compatible context removes them, and both Mesa and
//! glslang accept them.
//!
//! Tests: `tests/glsl.rs` (with glslangValidator as the oracle) and the unit test below.

use std::ops::Range;

use super::scan::{Scan, Storage, TokenKind};

pub struct Warning {
    /// Range in the extracted text.
    pub range: Range<usize>,
    pub message: String,
}

/// Built-in functions newer than GLSL 1.10, with the version that added them.
const FUNCTIONS_SINCE: &[(&str, u32)] = &[
    ("transpose", 120),
    ("outerProduct", 120),
    ("round", 130),
    ("roundEven", 130),
    ("trunc", 130),
    ("modf", 130),
    ("isnan", 130),
    ("isinf", 130),
    ("sinh", 130),
    ("cosh", 130),
    ("tanh", 130),
    ("asinh", 130),
    ("acosh", 130),
    ("atanh", 130),
    ("texture", 130),
    ("inverse", 140),
    ("determinant", 150),
    ("fma", 400),
];

fn version_text(version: u32) -> String {
    format!("{}.{:02}", version / 100, version % 100)
}

/// Checks one extracted shader against the rules of its own `#version`.
pub fn check(text: &str, scan: &Scan) -> Vec<Warning> {
    let (version, profile) =
        scan.version.as_ref().map_or((110, ""), |version| (version.1, version.2.as_str()));
    let es = profile == "es" || version == 100;
    let mut warnings = Vec::new();
    let mut warned = Vec::new();
    let mut warn_once = |key: String, range: Range<usize>, message: String| {
        if !warned.contains(&key) {
            warned.push(key);
            warnings.push(Warning { range, message });
        }
    };
    let shown = if scan.version.is_some() {
        format!(
            "`#version {version}{}`",
            if profile.is_empty() { String::new() } else { format!(" {profile}") }
        )
    } else {
        "GLSL 1.10 (no `#version` line)".to_owned()
    };

    let tokens = &scan.tokens;
    for (index, token) in tokens.iter().enumerate() {
        let word = &text[token.range.clone()];
        match token.kind {
            TokenKind::Identifier => {
                let called =
                    tokens.get(index + 1).is_some_and(|next| next.kind == TokenKind::Punct(b'('));
                if called
                    && !es
                    && let Some(&(_, since)) =
                        FUNCTIONS_SINCE.iter().find(|(name, _)| *name == word)
                    && version < since
                {
                    warn_once(
                        word.to_owned(),
                        token.range.clone(),
                        format!(
                            "`{word}()` is not in {shown}: it needs GLSL {} or later, and a strict driver \
                             (Mesa) rejects it with \"no function with name '{word}'\"",
                            version_text(since)
                        ),
                    );
                }
                if (word.starts_with("double")
                    || word.starts_with("dvec")
                    || word.starts_with("dmat"))
                    && version < 400
                {
                    warn_once(
                        "double".to_owned(),
                        token.range.clone(),
                        format!(
                            "`{word}` needs GLSL 4.00 or later; {shown} has no double-precision types"
                        ),
                    );
                }
            }
            TokenKind::Number if version < 120 || es => {
                let lower = word.to_ascii_lowercase();
                if !lower.starts_with("0x") && (lower.ends_with('f') || lower.ends_with("lf")) {
                    warn_once(
                        "suffix".to_owned(),
                        token.range.clone(),
                        format!(
                            "the float suffix in `{word}` is not in {shown} (it was added in GLSL 1.20)"
                        ),
                    );
                }
            }
            _ => {}
        }
    }

    // GLSL 1.10 builds a matrix only from scalars and vectors: `mat3(uModelView)` needs 1.20.
    if version < 120 && !es {
        let matrices: std::collections::HashSet<&str> = scan
            .declarations
            .iter()
            .filter(|declaration| text[declaration.type_range.clone()].starts_with("mat"))
            .flat_map(|declaration| {
                declaration.declarators.iter().map(|declarator| &text[declarator.name.clone()])
            })
            .collect();
        // Whether each `(` holds a single argument (no `,` directly inside it), in one pass:
        // scanning ahead from every token made a long shader take quadratic time.
        let mut single_argument = vec![true; tokens.len()];
        let mut open = Vec::new();
        for (index, token) in tokens.iter().enumerate() {
            match token.kind {
                TokenKind::Punct(b'(') => open.push(index),
                TokenKind::Punct(b')') => {
                    open.pop();
                }
                TokenKind::Punct(b',') => {
                    if let Some(&outer) = open.last() {
                        single_argument[outer] = false;
                    }
                }
                _ => {}
            }
        }
        for (index, token) in tokens.iter().enumerate() {
            let word = &text[token.range.clone()];
            let is_constructor = matches!(word, "mat2" | "mat3" | "mat4")
                && tokens.get(index + 1).is_some_and(|next| next.kind == TokenKind::Punct(b'('));
            if !is_constructor || !single_argument[index + 1] {
                continue;
            }
            let argument = tokens.get(index + 2).map(|argument| &text[argument.range.clone()]);
            let from_matrix = argument.is_some_and(|name| {
                matrices.contains(name) || (name.starts_with("gl_") && name.ends_with("Matrix"))
            });
            if from_matrix {
                warn_once(
                    "matrix from matrix".to_owned(),
                    token.range.clone(),
                    format!(
                        "`{word}(...)` of a matrix is not in {shown}: GLSL 1.10 builds matrices only from \
                         scalars and vectors (Mesa: \"cannot construct `{word}' from a matrix in GLSL 1.10\")"
                    ),
                );
            }
        }
    }

    for declaration in &scan.declarations {
        let storage_word = match declaration.storage {
            Storage::In => "in",
            Storage::Out => "out",
            Storage::Attribute => "attribute",
            Storage::Varying => "varying",
            _ => "",
        };
        if matches!(declaration.storage, Storage::In | Storage::Out) && version < 130 && !es {
            warn_once(
                "in/out".to_owned(),
                declaration.range.clone(),
                format!(
                    "global `{storage_word}` variables are not in {shown}: use `attribute`/`varying`, or write `#version 130` or later"
                ),
            );
        }
        if declaration.layout.is_some()
            && matches!(declaration.storage, Storage::In | Storage::Out)
            && version < 330
            && !es
        {
            warn_once(
                "layout".to_owned(),
                declaration.range.clone(),
                format!(
                    "`layout(location = ...)` needs GLSL 3.30 or later (or an extension); {shown} rejects it"
                ),
            );
        }
        if declaration.storage == Storage::Uniform
            && version < 120
            && declaration.declarators.iter().any(|declarator| declarator.initializer.is_some())
        {
            warn_once(
                "uniform initializer".to_owned(),
                declaration.range.clone(),
                format!("uniform initializers are not in {shown} (they were added in GLSL 1.20)"),
            );
        }
    }
    // GLSL ES wants a global's initializer to be a constant expression; desktop GLSL (and
    // Mesa, and shadegrade's rewrite, which runs it at the start of `main`) takes any.
    if es {
        let variables: std::collections::HashSet<&str> = scan
            .declarations
            .iter()
            .filter(|declaration| !declaration.is_const(text))
            .flat_map(|declaration| {
                declaration.declarators.iter().map(|declarator| &text[declarator.name.clone()])
            })
            .collect();
        for declaration in &scan.declarations {
            if declaration.storage != Storage::Plain || declaration.is_const(text) {
                continue;
            }
            for declarator in &declaration.declarators {
                let Some(initializer) = &declarator.initializer else { continue };
                // The initializer's tokens (sorted by position: found by bisection, so that
                // many globals in a long shader do not take quadratic time).
                let first = tokens.partition_point(|token| token.range.start < initializer.start);
                let variable = tokens[first..]
                    .iter()
                    .take_while(|token| token.range.start < initializer.end)
                    .find(|token| {
                        token.kind == TokenKind::Identifier
                            && variables.contains(&text[token.range.clone()])
                    });
                if let Some(token) = variable {
                    let (name, global) =
                        (&text[token.range.clone()], &text[declarator.name.clone()]);
                    warn_once(
                        format!("global initializer {global}"),
                        token.range.clone(),
                        format!(
                            "in {shown} a global's initializer must be a constant expression, and \
                             `{name}` is a variable: a GLSL ES compiler rejects `{global}`'s \
                             initializer (set it at the start of `main`)"
                        ),
                    );
                }
            }
        }
    }
    if !scan.uniform_blocks.is_empty() && version < 140 && !es {
        warn_once(
            "block".to_owned(),
            scan.uniform_blocks[0].0.clone(),
            format!("uniform blocks need GLSL 1.40 or later; {shown} rejects them"),
        );
    }
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by the fuzz test: a shader of 56 000 `1.0+` terms took minutes, since the check
    /// for `mat3(matrix)` scanned ahead from every token to its closing parenthesis. It takes
    /// one pass now, and still finds the constructor.
    #[test]
    fn a_long_shader_is_checked_in_one_pass() {
        let text = format!(
            "uniform mat4 m;\nvoid main() {{ float x = {}1.0; mat3 n = mat3(m); }}\n",
            "1.0+".repeat(100_000)
        );
        let warnings = check(&text, &super::super::scan::scan(&text));
        assert!(warnings.iter().any(|warning| warning.message.contains("of a matrix")));
    }

    /// GLSL ES takes only constant global initializers; desktop GLSL takes any.
    #[test]
    fn a_global_initialized_from_a_variable_is_warned_in_glsl_es_only() {
        let body = "uniform vec4 light_ambient;\nconst vec4 white = vec4(1.0);\n\
                    vec4 ambient = light_ambient * 0.5;\nvec4 plain = white;\n\
                    void main() { gl_Position = ambient + plain; }\n";
        for (version, expected) in [("#version 300 es\n", 1), ("#version 330\n", 0), ("", 0)] {
            let text = format!("{version}{body}");
            let warnings = check(&text, &super::super::scan::scan(&text));
            let found: Vec<&str> = warnings
                .iter()
                .filter(|warning| warning.message.contains("initializer must be a constant"))
                .map(|warning| &text[warning.range.clone()])
                .collect();
            assert_eq!(found.len(), expected, "{version:?}: {found:?}");
            for warning in &warnings {
                assert!(
                    !warning.message.contains("  "),
                    "one space between words: {}",
                    warning.message
                );
            }
            if expected == 1 {
                assert_eq!(found[0], "light_ambient", "the warning points at the variable");
            }
        }
    }
}
