//! Which pipeline stage a piece of GLSL is, and whether a string is GLSL at all.
//!
//! The stage comes from the name the program gives the shader (the C variable `vsSource`, the
//! file `phong.vert`, the section marker `#shader vertex`) and else from what the text does:
//! only a vertex shader writes `gl_Position`; only a fragment shader writes `gl_FragColor`
//! or uses `discard`. When the text is decisive and contradicts the name, the text wins,
//! because a mislabeled variable is a student's slip while the text is what the GPU sees.
//! Tests: the unit tests at the end of this file, and `tests/intake.rs`.

use std::collections::HashSet;

use super::Stage;
use super::lexer::{TokenKind, lex};

/// A stage, including the ones shadegrade does not run (they are noted and skipped).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AnyStage {
    Runs(Stage),
    Geometry,
    Tessellation,
    Compute,
}

impl AnyStage {
    pub fn word(self) -> &'static str {
        match self {
            AnyStage::Runs(Stage::Vertex) => "vertex",
            AnyStage::Runs(Stage::Fragment) => "fragment",
            AnyStage::Geometry => "geometry",
            AnyStage::Tessellation => "tessellation",
            AnyStage::Compute => "compute",
        }
    }
}

/// The words of an identifier or file stem, lowercase: `vsSource` -> `vs source`,
/// `VERTEX_SHADER_SOURCE` -> `vertex shader source`, `cubeFSH` -> `cube fsh`,
/// `vshader53` -> `vshader 53`, `VShader` -> `v shader`.
pub(crate) fn words(name: &str) -> Vec<String> {
    let characters: Vec<char> = name.chars().collect();
    let mut words = Vec::new();
    let mut current = String::new();
    for (index, &character) in characters.iter().enumerate() {
        if !character.is_alphanumeric() {
            if !current.is_empty() {
                words.push(std::mem::take(&mut current));
            }
            continue;
        }
        if let Some(&previous) = index.checked_sub(1).and_then(|i| characters.get(i)) {
            let next = characters.get(index + 1).copied();
            let lower_to_upper = previous.is_lowercase() && character.is_uppercase();
            let acronym_end = previous.is_uppercase()
                && character.is_uppercase()
                && next.is_some_and(|next| next.is_lowercase());
            let digit_boundary = previous.is_ascii_digit() != character.is_ascii_digit();
            if (lower_to_upper || acronym_end || digit_boundary) && !current.is_empty() {
                words.push(std::mem::take(&mut current));
            }
        }
        current.extend(character.to_lowercase());
    }
    if !current.is_empty() {
        words.push(current);
    }
    words
}

/// The stage a name says, with the word that says it; `None` when it says none or several.
pub(crate) fn stage_from_name(name: &str) -> Option<(AnyStage, String)> {
    let words = words(name);
    let mut found: Vec<(AnyStage, String)> = Vec::new();
    for (index, word) in words.iter().enumerate() {
        let next = words.get(index + 1).map(String::as_str);
        let shader_word_follows =
            matches!(next, Some("shader" | "source" | "src" | "sh" | "program"));
        let stage = match word.as_str() {
            "vertex" | "vert" | "vs" | "vsh" | "vshader" | "vtx" | "vertexshader"
            | "vertshader" => Some(AnyStage::Runs(Stage::Vertex)),
            "v" if shader_word_follows => Some(AnyStage::Runs(Stage::Vertex)),
            "fragment" | "frag" | "fs" | "fsh" | "fshader" | "pixel" | "ps" | "fragmentshader"
            | "fragshader" | "pixelshader" => Some(AnyStage::Runs(Stage::Fragment)),
            "f" | "p" if shader_word_follows => Some(AnyStage::Runs(Stage::Fragment)),
            "geometry" | "geom" | "gs" | "gshader" => Some(AnyStage::Geometry),
            "g" if shader_word_follows => Some(AnyStage::Geometry),
            "compute" | "comp" => Some(AnyStage::Compute),
            "tess" | "tesc" | "tese" | "tessellation" => Some(AnyStage::Tessellation),
            _ => None,
        };
        if let Some(stage) = stage
            && !found.iter().any(|(seen, _)| *seen == stage)
        {
            found.push((stage, word.clone()));
        }
    }
    match found.as_slice() {
        [single] => Some(single.clone()),
        _ => None,
    }
}

/// The stage a shader file's extension says: `.vert .vs .vsh` and so on.
pub(crate) fn stage_from_extension(extension: &str) -> Option<AnyStage> {
    Some(match extension.to_ascii_lowercase().as_str() {
        "vert" | "vs" | "vsh" | "glslv" => AnyStage::Runs(Stage::Vertex),
        "frag" | "fs" | "fsh" | "glslf" => AnyStage::Runs(Stage::Fragment),
        "geom" | "gs" | "gsh" | "glslg" => AnyStage::Geometry,
        "tesc" | "tese" => AnyStage::Tessellation,
        "comp" => AnyStage::Compute,
        _ => return None,
    })
}

/// What the text of a shader says about its stage, read from its identifiers (comments do not
/// count: a fragment shader may well mention `gl_Position` in a comment).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ContentStage {
    pub stage: AnyStage,
    /// True when the text can only be this stage (it writes a built-in of this stage only).
    pub decisive: bool,
    pub reason: String,
}

pub(crate) fn stage_from_content(text: &str) -> Option<ContentStage> {
    let lexed = lex(text);
    let identifiers: HashSet<&str> = lexed
        .tokens
        .iter()
        .filter(|token| token.kind == TokenKind::Identifier)
        .map(|token| token.text.as_str())
        .collect();
    let first_of =
        |names: &[&'static str]| names.iter().copied().find(|name| identifiers.contains(name));
    let decisive = |stage, name: &str| {
        Some(ContentStage { stage, decisive: true, reason: format!("contains {name}") })
    };
    if let Some(name) = first_of(&["EmitVertex", "EndPrimitive", "gl_in"]) {
        return decisive(AnyStage::Geometry, name);
    }
    if let Some(name) = first_of(&["gl_TessCoord", "gl_TessLevelOuter", "gl_TessLevelInner"]) {
        return decisive(AnyStage::Tessellation, name);
    }
    if let Some(name) = first_of(&[
        "gl_GlobalInvocationID",
        "gl_LocalInvocationID",
        "gl_WorkGroupID",
        "local_size_x",
    ]) {
        return decisive(AnyStage::Compute, name);
    }
    let vertex =
        first_of(&["gl_Position", "gl_Vertex", "ftransform", "gl_PointSize", "gl_VertexID"]);
    let fragment = first_of(&[
        "gl_FragColor",
        "gl_FragData",
        "discard",
        "gl_FragCoord",
        "gl_FrontFacing",
        "gl_FragDepth",
    ]);
    match (vertex, fragment) {
        (Some(name), None) => decisive(AnyStage::Runs(Stage::Vertex), name),
        (None, Some(name)) => decisive(AnyStage::Runs(Stage::Fragment), name),
        (Some(vertex), Some(_)) => Some(ContentStage {
            stage: AnyStage::Runs(Stage::Vertex),
            decisive: false,
            reason: format!("contains {vertex}"),
        }),
        (None, None) if identifiers.contains("main") => Some(ContentStage {
            stage: AnyStage::Runs(Stage::Fragment),
            decisive: false,
            reason: "has main() but no gl_Position".to_owned(),
        }),
        (None, None) => None,
    }
}

/// Whether a string is a shader rather than a message, a file name or a uniform name: it
/// starts with `#version`, has `void main(`, or writes a stage's built-in output
/// (`gl_Position =`). A message that only mentions `gl_Position` is not a shader.
pub(crate) fn looks_like_shader(text: &str) -> bool {
    if text.trim_start().starts_with("#version") {
        return true;
    }
    if !["main", "gl_Position", "gl_FragColor", "gl_FragData"]
        .iter()
        .any(|word| text.contains(word))
    {
        return false;
    }
    let lexed = lex(text);
    let tokens = &lexed.tokens;
    let is_written = |index: usize| {
        let mut next = index + 1;
        // `gl_FragData[0] =`, `gl_Position.xy =`
        if tokens.get(next).is_some_and(|t| t.is_punct(b'[')) {
            next += 2;
            while tokens.get(next).is_some_and(|t| !t.is_punct(b']')) && next < index + 8 {
                next += 1;
            }
            next += 1;
        } else if tokens.get(next).is_some_and(|t| t.is_punct(b'.')) {
            next += 2;
        }
        tokens.get(next).is_some_and(|t| t.is_punct(b'='))
            && !tokens.get(next + 1).is_some_and(|t| t.is_punct(b'=') && !t.space_before)
    };
    tokens.iter().enumerate().any(|(index, token)| {
        token.kind == TokenKind::Identifier
            && ((matches!(token.text.as_str(), "gl_Position" | "gl_FragColor" | "gl_FragData")
                && is_written(index))
                || (token.text == "main"
                    && index > 0
                    && tokens[index - 1].is_identifier("void")
                    && tokens.get(index + 1).is_some_and(|next| next.is_punct(b'('))))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_split_into_words() {
        assert_eq!(words("vsSource"), ["vs", "source"]);
        assert_eq!(words("VERTEX_SHADER_SOURCE"), ["vertex", "shader", "source"]);
        assert_eq!(words("cubeFSH"), ["cube", "fsh"]);
        assert_eq!(words("vshader53"), ["vshader", "53"]);
        assert_eq!(words("VShader"), ["v", "shader"]);
        assert_eq!(words("fragment_shader_phong.glsl"), ["fragment", "shader", "phong", "glsl"]);
    }

    #[test]
    fn stages_from_names() {
        let stage = |name| stage_from_name(name).map(|(stage, _)| stage.word());
        assert_eq!(stage("vsSource"), Some("vertex"));
        assert_eq!(stage("fShader"), Some("fragment"));
        assert_eq!(stage("TextureVertexShader"), Some("vertex"));
        assert_eq!(stage("fshader53"), Some("fragment"));
        assert_eq!(stage("perfrag"), None);
        assert_eq!(stage("geometryFSH"), None);
        assert_eq!(stage("light_ambient"), None);
    }

    #[test]
    fn stages_from_content() {
        let vertex = stage_from_content("void main() { gl_Position = vec4(0.0); }").unwrap();
        assert_eq!((vertex.stage, vertex.decisive), (AnyStage::Runs(Stage::Vertex), true));
        let fragment = stage_from_content(
            "// gl_Position is set elsewhere\nout vec4 c; void main() { c = vec4(1.0); }",
        )
        .unwrap();
        assert_eq!((fragment.stage, fragment.decisive), (AnyStage::Runs(Stage::Fragment), false));
        assert!(looks_like_shader("void main(void) {}"));
        assert!(!looks_like_shader("light_ambient"));
        assert!(!looks_like_shader("the main thing"));
        assert!(!looks_like_shader("gl_Position is not set"));
        assert!(looks_like_shader("gl_FragData[0] = vec4(1.0);"));
        assert!(looks_like_shader("#version 120\n"));
    }
}
