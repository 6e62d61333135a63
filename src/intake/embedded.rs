//! GLSL embedded in C and C++: string literals, joined as the compiler joins them, and what
//! the program names them; plus the file names the program mentions (`fopen("phong.vert")`).
//!
//! A shader is a run of adjacent pieces that together look like GLSL. A piece is a string
//! literal of any kind (`"..."`, `R"d(...)d"`, `u8"..."`), a macro defined in the same file as a
//! string (`"#version " GLSL_VERSION "\n"`), or a stringified macro argument
//! (`STRINGIFY(void main() { ... })`, for any `#define NAME(x) #x`). A stringified argument is
//! turned into text as the preprocessor does it: comments are gone, each run of whitespace
//! between tokens becomes one space, so the shader is one line whose source map still points
//! at every token's own line. Text after an embedded NUL is dropped: `glShaderSource` with no
//! lengths stops there.
//! Tests: `tests/intake.rs`.

use std::collections::{HashMap, HashSet};

use super::code::{self, Frames};
use super::conditionals::Define;
use super::lexer::{Lexed, Token, TokenKind};
use super::stage::looks_like_shader;

/// GLSL found in the literals of one C file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EmbeddedShader {
    /// The variable or macro it is assigned to (`vsSource`, `shaders[1]`), if any.
    pub variable: Option<String>,
    /// The code token that declares that variable, which is not a use of it.
    pub declaration: Option<usize>,
    pub text: String,
    pub map: Vec<u32>,
    /// Byte offset in the file of its first piece.
    pub offset: usize,
    /// False when `#if` switches it off.
    pub active: bool,
}

/// A string literal that names a file: `fopen("phong.vert", "r")`, `#include "shaders.h"`,
/// `{ GL_VERTEX_SHADER, "Shaders/Phong.vert" }`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mention {
    /// The literal as written, after escapes.
    pub path: String,
    /// The last path component (after `/` or `\`), which is what intake matches.
    pub base_name: String,
    pub range: std::ops::Range<usize>,
    pub active: bool,
    /// From `#include`.
    pub include: bool,
    /// The function it is passed to, or `#define` for a macro's value.
    pub function: Option<String>,
    /// The code token of the literal, for its brackets; `None` in a preprocessor line.
    pub token: Option<usize>,
}

/// Everything found in the literals of one C file.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scan {
    pub shaders: Vec<EmbeddedShader>,
    pub mentions: Vec<Mention>,
    pub frames: Frames,
}

/// The names of stringifying macros: `#define NAME(x) #x`, and macros that hand their
/// argument to one (`#define XSTR(x) STR(x)`). `STRINGIFY` is always one, as the macro is
/// often defined in a file the student did not hand in.
pub(crate) fn stringify_macros<'a>(
    defines: impl Iterator<Item = (&'a String, &'a Define)> + Clone,
) -> HashSet<String> {
    let mut names: HashSet<String> = ["STRINGIFY".to_owned()].into();
    loop {
        let before = names.len();
        for (name, define) in defines.clone() {
            let Some([parameter]) = define.parameters.as_deref() else { continue };
            let body = &define.body;
            let direct = body.len() == 2 && body[0].is_punct(b'#') && body[1].text == *parameter;
            let forwarded = body.len() == 4
                && names.contains(&body[0].text)
                && body[1].is_punct(b'(')
                && body[2].text == *parameter
                && body[3].is_punct(b')');
            if direct || forwarded {
                names.insert(name.clone());
            }
        }
        if names.len() == before {
            return names;
        }
    }
}

/// Finds the shaders and file names in one lexed C file.
pub(crate) fn scan(
    lexed: &Lexed,
    defines: &HashMap<String, Define>,
    stringify: &HashSet<String>,
) -> Scan {
    let string_macros: HashMap<&str, &[Token]> = defines
        .iter()
        .filter(|(_, define)| {
            define.parameters.is_none()
                && !define.body.is_empty()
                && define.body.iter().all(|token| token.kind == TokenKind::String)
        })
        .map(|(name, define)| (name.as_str(), define.body.as_slice()))
        .collect();
    let pieces = Pieces { lexed, stringify, string_macros: &string_macros };
    let frames = Frames::new(&lexed.tokens);
    let mut scan = Scan::default();
    let mut in_shader: HashSet<usize> = HashSet::new();

    for run in pieces.runs(&lexed.tokens) {
        if !looks_like_shader(&run.text) {
            continue;
        }
        in_shader.extend(run.tokens.clone());
        let variable = variable_before(&lexed.tokens, run.tokens.start);
        scan.shaders.push(EmbeddedShader {
            variable: variable.as_ref().map(|(name, _)| name.clone()),
            declaration: variable.map(|(_, token)| token),
            offset: lexed.tokens[run.tokens.start].offset,
            active: lexed.tokens[run.tokens.start].active,
            text: run.text,
            map: run.map,
        });
    }
    for directive in &lexed.directives {
        match directive.name.as_str() {
            "define" if directive.active && directive.tokens.len() > 1 => {
                let name = &directive.tokens[0];
                // A function-like macro's body is not a value; its literals may still be files.
                let function_like =
                    directive.tokens[1].is_punct(b'(') && !directive.tokens[1].space_before;
                let body = &directive.tokens[1..];
                if !function_like {
                    for run in pieces.runs(body) {
                        if looks_like_shader(&run.text) {
                            scan.shaders.push(EmbeddedShader {
                                variable: Some(name.text.clone()),
                                declaration: None,
                                offset: body[run.tokens.start].offset,
                                active: true,
                                text: run.text,
                                map: run.map,
                            });
                        }
                    }
                }
                for token in body {
                    if let Some(mention) =
                        mention(token, directive.active, false, Some("#define".to_owned()), None)
                    {
                        scan.mentions.push(mention);
                    }
                }
            }
            "include" | "import" => {
                let target = match directive.tokens.first() {
                    Some(token) if token.kind == TokenKind::String => Some(token),
                    // `#include VSHADER` with `#define VSHADER "shader.vert"`.
                    Some(token) if token.kind == TokenKind::Identifier => {
                        string_macros.get(token.text.as_str()).and_then(|body| body.first())
                    }
                    _ => None,
                };
                if let Some(token) = target
                    && let Some(mut found) =
                        mention(token, directive.active, true, Some("#include".to_owned()), None)
                {
                    // The place to point at is the directive, wherever the macro's value is.
                    let first = &directive.tokens[0];
                    found.range = first.offset..first.end;
                    scan.mentions.push(found);
                }
            }
            _ => {}
        }
    }
    for (index, token) in lexed.tokens.iter().enumerate() {
        if in_shader.contains(&index) {
            continue;
        }
        let function = frames.callee_of(index).map(str::to_owned);
        if let Some(mention) = mention(token, token.active, false, function, Some(index)) {
            scan.mentions.push(mention);
        }
    }
    scan.mentions.sort_by_key(|mention| mention.range.start);
    scan.frames = frames;
    scan
}

/// A string token that looks like a file name: one line, not long, with an extension.
fn mention(
    token: &Token,
    active: bool,
    include: bool,
    function: Option<String>,
    code_token: Option<usize>,
) -> Option<Mention> {
    let path = &token.string.as_ref()?.text;
    if path.is_empty()
        || path.len() > 260
        || path.contains(['\n', '\r', '\0', '%', '*', '?', '<', '>', '|'])
    {
        return None;
    }
    let base_name = super::files::base_name(path);
    let (stem, extension) = base_name.rsplit_once('.')?;
    let extension_ok = !extension.is_empty()
        && extension.len() <= 10
        && extension.chars().all(|character| character.is_ascii_alphanumeric());
    if stem.is_empty() || !extension_ok {
        return None;
    }
    Some(Mention {
        path: path.clone(),
        base_name: base_name.to_owned(),
        range: token.offset..token.end,
        active,
        include,
        function,
        token: code_token,
    })
}

/// A run of adjacent pieces and the text they make.
struct Run {
    /// Token index range of the whole run.
    tokens: std::ops::Range<usize>,
    text: String,
    map: Vec<u32>,
}

struct Pieces<'a> {
    lexed: &'a Lexed,
    stringify: &'a HashSet<String>,
    string_macros: &'a HashMap<&'a str, &'a [Token]>,
}

impl Pieces<'_> {
    /// Every maximal run of adjacent pieces in `tokens`.
    fn runs(&self, tokens: &[Token]) -> Vec<Run> {
        let mut runs = Vec::new();
        let mut index = 0;
        while index < tokens.len() {
            let start = index;
            let mut text = Vec::new();
            let mut map = Vec::new();
            while let Some(next) = self.piece(tokens, index, start, &mut text, &mut map) {
                index = next;
            }
            if index == start {
                index += 1;
                continue;
            }
            // glShaderSource without lengths reads up to the first NUL.
            if let Some(nul) = text.iter().position(|&byte| byte == 0) {
                text.truncate(nul);
                map.truncate(nul);
            }
            let text = match String::from_utf8(text) {
                Ok(text) => text,
                Err(error) => {
                    let text = String::from_utf8_lossy(error.as_bytes()).into_owned();
                    let last = map.last().copied().unwrap_or(0);
                    map.resize(text.len(), last);
                    text
                }
            };
            runs.push(Run { tokens: start..index, text, map });
        }
        runs
    }

    /// Appends the piece at `index`, if there is one, and returns the index after it.
    fn piece(
        &self,
        tokens: &[Token],
        index: usize,
        run_start: usize,
        text: &mut Vec<u8>,
        map: &mut Vec<u32>,
    ) -> Option<usize> {
        let token = tokens.get(index)?;
        match token.kind {
            TokenKind::String => {
                let value = token.string.as_ref()?;
                text.extend_from_slice(value.text.as_bytes());
                map.extend_from_slice(&value.map);
                Some(index + 1)
            }
            TokenKind::Identifier if self.stringify.contains(&token.text) => {
                let open = index + 1;
                if !tokens.get(open)?.is_punct(b'(') {
                    return None;
                }
                let close = code::matching_close(tokens, open)?;
                self.stringified(&tokens[open + 1..close], text, map);
                Some(close + 1)
            }
            TokenKind::Identifier => {
                // A string macro joins a run only next to a literal, so that a lone macro name
                // in code is not taken for its value.
                let body = self.string_macros.get(token.text.as_str())?;
                let next_is_string =
                    tokens.get(index + 1).is_some_and(|next| next.kind == TokenKind::String);
                if index == run_start && !next_is_string {
                    return None;
                }
                for literal in body.iter().filter_map(|literal| literal.string.as_ref()) {
                    text.extend_from_slice(literal.text.as_bytes());
                    map.extend_from_slice(&literal.map);
                }
                Some(index + 1)
            }
            _ => None,
        }
    }

    /// `#x` of a macro argument: the tokens' spellings, one space where there was any gap.
    fn stringified(&self, tokens: &[Token], text: &mut Vec<u8>, map: &mut Vec<u32>) {
        for (index, token) in tokens.iter().enumerate() {
            if index > 0 && token.space_before {
                text.push(b' ');
                map.push(tokens[index - 1].end as u32);
            }
            let spelling = &self.lexed.logical[token.logical.clone()];
            text.extend_from_slice(spelling);
            map.extend_from_slice(self.lexed.spelling_map(token));
        }
    }
}

/// The variable a run of literals starting at token `first` initializes, and its token:
/// `vsSource = "..."`, `char vs[] = "..."`, `std::string vs("...")`, or an element of an
/// array initializer `shaders[] = { "...", "..." }` (named `shaders[1]`).
fn variable_before(tokens: &[Token], first: usize) -> Option<(String, usize)> {
    let previous = tokens.get(first.checked_sub(1)?)?;
    if previous.is_punct(b'=') {
        return assigned_name(tokens, first - 1);
    }
    if previous.is_punct(b'(') || previous.is_punct(b'{') {
        let name_index = first.checked_sub(2)?;
        let name = &tokens[name_index];
        let type_before = name_index.checked_sub(1).map(|i| &tokens[i]).is_some_and(|type_token| {
            (type_token.kind == TokenKind::Identifier && !code::is_keyword(&type_token.text))
                || type_token.is_punct(b'*')
                || type_token.is_punct(b'&')
                || type_token.is_punct(b'>')
        });
        if name.kind == TokenKind::Identifier && !code::is_keyword(&name.text) && type_before {
            return Some((name.text.clone(), name_index));
        }
    }
    if previous.is_punct(b'{') || previous.is_punct(b',') {
        // An element of an initializer list: count the elements before it.
        let mut depth = 0usize;
        let mut element = 0;
        for index in (0..first).rev() {
            let token = &tokens[index];
            if token.is_punct(b')') || token.is_punct(b']') || token.is_punct(b'}') {
                depth += 1;
            } else if token.is_punct(b'(') || token.is_punct(b'[') {
                depth = depth.checked_sub(1)?;
            } else if token.is_punct(b'{') {
                if depth == 0 {
                    if !tokens.get(index.checked_sub(1)?)?.is_punct(b'=') {
                        return None;
                    }
                    let (name, name_token) = assigned_name(tokens, index - 1)?;
                    return Some((format!("{name}[{element}]"), name_token));
                }
                depth -= 1;
            } else if token.is_punct(b',') && depth == 0 {
                element += 1;
            } else if token.is_punct(b';') && depth == 0 {
                return None;
            }
        }
    }
    None
}

/// The variable name written by the `=` at `equals` (subscripts dropped: `vs[]` is `vs`).
fn assigned_name(tokens: &[Token], equals: usize) -> Option<(String, usize)> {
    let mut index = equals.checked_sub(1)?;
    if tokens[index].is_punct(b']') {
        index = code::matching_open(tokens, index)?.checked_sub(1)?;
    }
    let token = &tokens[index];
    (token.kind == TokenKind::Identifier && !code::is_keyword(&token.text))
        .then(|| (token.text.clone(), index))
}
