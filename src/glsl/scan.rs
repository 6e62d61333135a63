//! A small GLSL scanner: tokens with byte ranges, and the global declarations of a shader
//! (the `#version` line, uniforms, attributes, varyings, structs, functions), which is all the
//! rewrite needs to know. It never fails: text it does not understand is left for naga to
//! report with a real error.
//!
//! Tests: unit tests below; the rewrite's tests in `tests/glsl.rs` cover it end to end.

use std::ops::Range;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TokenKind {
    Identifier,
    Number,
    /// One punctuation character (`{`, `;`, `=`, ...). Multi-character operators come as
    /// several tokens, which is all a declaration scan needs.
    Punct(u8),
    /// A whole preprocessor line, continuations included.
    Directive,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Token {
    pub kind: TokenKind,
    pub range: Range<usize>,
}

/// Splits GLSL into tokens, dropping whitespace and comments.
pub fn tokenize(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut index = 0;
    // A directive starts with `#` as the first non-blank character of a line.
    let mut at_line_start = true;
    while index < bytes.len() {
        let byte = bytes[index];
        let start = index;
        match byte {
            b'\n' => {
                at_line_start = true;
                index += 1;
            }
            b' ' | b'\t' | b'\r' | 0x0b | 0x0c => index += 1,
            b'/' if bytes.get(index + 1) == Some(&b'/') => {
                while index < bytes.len() && bytes[index] != b'\n' {
                    // A line comment ends at the newline unless a backslash continues it.
                    if bytes[index] == b'\\' && bytes.get(index + 1) == Some(&b'\n') {
                        index += 1;
                    }
                    index += 1;
                }
            }
            b'/' if bytes.get(index + 1) == Some(&b'*') => {
                index += 2;
                while index < bytes.len()
                    && !(bytes[index] == b'*' && bytes.get(index + 1) == Some(&b'/'))
                {
                    index += 1;
                }
                index = (index + 2).min(bytes.len());
            }
            b'#' if at_line_start => {
                while index < bytes.len() && bytes[index] != b'\n' {
                    if bytes[index] == b'\\' && bytes.get(index + 1) == Some(&b'\n') {
                        index += 1;
                    } else if bytes[index] == b'/' && bytes.get(index + 1) == Some(&b'/') {
                        break;
                    }
                    index += 1;
                }
                let mut end = index;
                while end > start && bytes[end - 1].is_ascii_whitespace() {
                    end -= 1;
                }
                tokens.push(Token { kind: TokenKind::Directive, range: start..end });
            }
            _ if byte.is_ascii_alphabetic() || byte == b'_' => {
                while index < bytes.len()
                    && (bytes[index].is_ascii_alphanumeric() || bytes[index] == b'_')
                {
                    index += 1;
                }
                tokens.push(Token { kind: TokenKind::Identifier, range: start..index });
            }
            _ if byte.is_ascii_digit()
                || (byte == b'.' && bytes.get(index + 1).is_some_and(u8::is_ascii_digit)) =>
            {
                while index < bytes.len() {
                    let current = bytes[index];
                    let exponent_sign = (current == b'+' || current == b'-')
                        && matches!(bytes[index - 1], b'e' | b'E')
                        && !text[start..index].starts_with("0x");
                    if current.is_ascii_alphanumeric() || current == b'.' || exponent_sign {
                        index += 1;
                    } else {
                        break;
                    }
                }
                tokens.push(Token { kind: TokenKind::Number, range: start..index });
            }
            _ if byte.is_ascii() => {
                index += 1;
                tokens.push(Token { kind: TokenKind::Punct(byte), range: start..index });
            }
            _ => {
                // Non-ASCII text outside comments: skip the whole character; naga reports it.
                index += 1;
                while index < bytes.len() && !text.is_char_boundary(index) {
                    index += 1;
                }
            }
        }
        // Whitespace and comments leave a line start as it was (a C preprocessor replaces a
        // comment by a space before it looks for directives); anything else ends it.
        if tokens.last().is_some_and(|token| token.range.start == start) {
            at_line_start = false;
        }
    }
    tokens
}

/// What a global variable declaration declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    Uniform,
    /// `attribute` (legacy vertex input).
    Attribute,
    /// `varying` (legacy, an output of the vertex stage and an input of the fragment stage).
    Varying,
    In,
    Out,
    /// A global without a storage qualifier, or `const`.
    Plain,
    /// `buffer` or `shared`: not used by the course, left to naga.
    Other,
}

/// One name declared by a global declaration: `a` or `a[3]` or `a = 1.0`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Declarator {
    pub name: Range<usize>,
    /// `[3]` including brackets, when the name has an array suffix.
    pub array: Option<Range<usize>>,
    /// The initializer expression after `=`, when there is one.
    pub initializer: Option<Range<usize>>,
}

/// A global declaration statement, such as `varying vec4 vColor;` or
/// `layout(location = 0) in vec3 aPos, aNormal;`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Declaration {
    /// The whole statement, up to and including the `;`.
    pub range: Range<usize>,
    pub storage: Storage,
    /// `layout(...)` including its parentheses.
    pub layout: Option<Range<usize>>,
    /// Interpolation and other qualifiers to keep (`flat`, `smooth`, `invariant`, `highp`...).
    pub kept_qualifiers: Vec<Range<usize>>,
    /// Where the qualifiers end and the type begins.
    pub type_start: usize,
    /// The type name, with an array suffix if written on the type (`float[3]`).
    pub type_range: Range<usize>,
    pub declarators: Vec<Declarator>,
}

impl Declaration {
    /// Whether the declaration is `const` (`text` is the scanned text).
    pub fn is_const(&self, text: &str) -> bool {
        text[self.range.start..self.type_start].split_whitespace().any(|word| word == "const")
    }
}

/// Everything the rewrite needs to know about a shader's global scope.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Scan {
    pub tokens: Vec<Token>,
    /// The `#version` directive and its number (and profile, e.g. `es` or `core`).
    pub version: Option<(Range<usize>, u32, String)>,
    /// Byte offset of the first token that is not a preprocessor directive.
    pub first_code: Option<usize>,
    pub declarations: Vec<Declaration>,
    /// `uniform Name { ... } instance;` blocks: the range of the statement and of its layout.
    pub uniform_blocks: Vec<(Range<usize>, Option<Range<usize>>)>,
    /// Struct declarations: name and whole statement range.
    pub structs: Vec<(String, Range<usize>)>,
    /// Function definitions: the name's range and the body's range (braces included).
    pub functions: Vec<(Range<usize>, Range<usize>)>,
    /// A `;` standing alone at global scope (such as the `};` after `main` in the lecture's
    /// code), which drivers accept and naga does not.
    pub stray_semicolons: Vec<Range<usize>>,
}

impl Scan {
    /// The range of the `main` function's name, if the shader defines it.
    pub fn main_name(&self, text: &str) -> Option<Range<usize>> {
        self.functions
            .iter()
            .map(|(name, _)| name.clone())
            .find(|name| &text[name.clone()] == "main")
    }
}

const QUALIFIERS_KEPT: &[&str] = &[
    "flat",
    "smooth",
    "noperspective",
    "centroid",
    "sample",
    "invariant",
    "precise",
    "highp",
    "mediump",
    "lowp",
    "patch",
];

/// Scans the global declarations of a shader.
pub fn scan(text: &str) -> Scan {
    let tokens = tokenize(text);
    let mut scan = Scan { first_code: None, ..Scan::default() };
    let word = |token: &Token| &text[token.range.clone()];
    let mut index = 0;
    while index < tokens.len() {
        let token = &tokens[index];
        if token.kind == TokenKind::Directive {
            let directive = word(token);
            let mut parts = directive[1..].split_whitespace();
            if parts.next() == Some("version") {
                let number = parts.next().and_then(|n| n.parse().ok()).unwrap_or(0);
                let profile = parts.next().unwrap_or("").to_owned();
                scan.version.get_or_insert((token.range.clone(), number, profile));
            }
            index += 1;
            continue;
        }
        scan.first_code.get_or_insert(token.range.start);
        if token.kind == TokenKind::Punct(b';') {
            scan.stray_semicolons.push(token.range.clone());
            index += 1;
            continue;
        }
        // One statement at global scope: from here to a `;` at depth 0, or to the end of a
        // function body.
        let start = index;
        let mut depth = 0i32;
        let mut end = index;
        let mut function_body = None;
        while end < tokens.len() {
            match tokens[end].kind {
                TokenKind::Punct(b'{') | TokenKind::Punct(b'(') | TokenKind::Punct(b'[') => {
                    depth += 1
                }
                TokenKind::Punct(b'}') | TokenKind::Punct(b')') | TokenKind::Punct(b']') => {
                    depth -= 1
                }
                TokenKind::Punct(b';') if depth <= 0 => break,
                TokenKind::Directive if depth <= 0 => break,
                _ => {}
            }
            // A `{` right after the `)` of a parameter list opens a function body.
            if depth == 1
                && tokens[end].kind == TokenKind::Punct(b'{')
                && end > start
                && tokens[end - 1].kind == TokenKind::Punct(b')')
            {
                let body_start = end;
                let mut body_depth = 0i32;
                while end < tokens.len() {
                    match tokens[end].kind {
                        TokenKind::Punct(b'{') => body_depth += 1,
                        TokenKind::Punct(b'}') => {
                            body_depth -= 1;
                            if body_depth == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                    end += 1;
                }
                function_body = Some(body_start);
                break;
            }
            end += 1;
        }
        let last = end.min(tokens.len() - 1);
        let statement = &tokens[start..=last];
        let range = statement[0].range.start..statement[statement.len() - 1].range.end;
        if let Some(body_start) = function_body {
            // The name is the identifier before the parameter list's `(`.
            let open = (start..body_start).find(|&i| tokens[i].kind == TokenKind::Punct(b'('));
            if let Some(open) = open.filter(|&open| open > start) {
                let body = tokens[body_start].range.start..statement[statement.len() - 1].range.end;
                scan.functions.push((tokens[open - 1].range.clone(), body));
            }
        } else {
            classify_statement(text, statement, range, &mut scan);
        }
        index = last + 1;
        if tokens.get(last).is_some_and(|token| token.kind == TokenKind::Directive) {
            // A statement cut short by a directive: let the directive be seen.
            index = last;
            if last == start {
                index += 1;
            }
        }
    }
    scan.tokens = tokens;
    scan
}

fn classify_statement(text: &str, statement: &[Token], range: Range<usize>, scan: &mut Scan) {
    let word = |token: &Token| &text[token.range.clone()];
    let mut position = 0;
    let mut layout = None;
    let mut storage = Storage::Plain;
    let mut kept_qualifiers = Vec::new();
    if word(&statement[0]) == "struct" {
        if let Some(name) = statement.get(1).filter(|t| t.kind == TokenKind::Identifier) {
            scan.structs.push((word(name).to_owned(), range.clone()));
        }
        return;
    }
    if word(&statement[0]) == "precision" {
        return;
    }
    while position < statement.len() {
        let token = &statement[position];
        match word(token) {
            "layout" => {
                let open = position + 1;
                let mut close = open;
                while close < statement.len() && statement[close].kind != TokenKind::Punct(b')') {
                    close += 1;
                }
                if close < statement.len() {
                    layout = Some(token.range.start..statement[close].range.end);
                }
                position = close + 1;
                continue;
            }
            "uniform" => storage = Storage::Uniform,
            "attribute" => storage = Storage::Attribute,
            "varying" => storage = Storage::Varying,
            "in" => storage = Storage::In,
            "out" => storage = Storage::Out,
            "buffer" | "shared" => storage = Storage::Other,
            "const" | "inout" => {}
            qualifier if QUALIFIERS_KEPT.contains(&qualifier) => {
                kept_qualifiers.push(token.range.clone())
            }
            _ => break,
        }
        position += 1;
    }
    if position >= statement.len() {
        // Only qualifiers, e.g. `layout(early_fragment_tests) in;`: nothing to record.
        return;
    }
    let type_start = statement[position].range.start;
    if statement.get(position + 1).is_some_and(|t| t.kind == TokenKind::Punct(b'{')) {
        if storage == Storage::Uniform {
            scan.uniform_blocks.push((range, layout));
        }
        return;
    }
    // The type: an identifier and an optional array suffix.
    let mut type_end = statement[position].range.end;
    position += 1;
    while statement.get(position).is_some_and(|t| t.kind == TokenKind::Punct(b'[')) {
        while position < statement.len() && statement[position].kind != TokenKind::Punct(b']') {
            position += 1;
        }
        if let Some(close) = statement.get(position) {
            type_end = close.range.end;
        }
        position += 1;
    }
    let mut declarators = Vec::new();
    while position < statement.len() {
        let name_token = &statement[position];
        if name_token.kind != TokenKind::Identifier {
            break;
        }
        let mut declarator =
            Declarator { name: name_token.range.clone(), array: None, initializer: None };
        position += 1;
        if statement.get(position).is_some_and(|t| t.kind == TokenKind::Punct(b'[')) {
            let open = position;
            while position < statement.len() && statement[position].kind != TokenKind::Punct(b']') {
                position += 1;
            }
            if let Some(close) = statement.get(position) {
                declarator.array = Some(statement[open].range.start..close.range.end);
            }
            position += 1;
        }
        if statement.get(position).is_some_and(|t| t.kind == TokenKind::Punct(b'=')) {
            position += 1;
            let initializer_start = position;
            let mut depth = 0i32;
            while position < statement.len() {
                match statement[position].kind {
                    TokenKind::Punct(b'(') | TokenKind::Punct(b'{') | TokenKind::Punct(b'[') => {
                        depth += 1
                    }
                    TokenKind::Punct(b')') | TokenKind::Punct(b'}') | TokenKind::Punct(b']') => {
                        depth -= 1
                    }
                    TokenKind::Punct(b',') | TokenKind::Punct(b';') if depth == 0 => break,
                    _ => {}
                }
                position += 1;
            }
            if position > initializer_start {
                declarator.initializer = Some(
                    statement[initializer_start].range.start..statement[position - 1].range.end,
                );
            }
        }
        declarators.push(declarator);
        if statement.get(position).is_some_and(|t| t.kind == TokenKind::Punct(b',')) {
            position += 1;
        } else {
            break;
        }
    }
    if declarators.is_empty() {
        return;
    }
    scan.declarations.push(Declaration {
        range,
        storage,
        layout,
        kept_qualifiers,
        type_start,
        type_range: type_start..type_end,
        declarators,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scans_the_lectures_vertex_shader() {
        let text = "#version 130 \n\nin vec4 aPosition; \nuniform mat4 uscale, utranslate;\n\
                    /* uniform vec4 fake; */ varying vec4 vColor;\n\
                    void main(void) { vColor = vec4(1); gl_Position = aPosition; };\n";
        let scan = scan(text);
        assert_eq!(scan.version.as_ref().map(|v| v.1), Some(130));
        let names: Vec<_> = scan
            .declarations
            .iter()
            .flat_map(|d| d.declarators.iter().map(|n| (d.storage, &text[n.name.clone()])))
            .collect();
        assert_eq!(
            names,
            [
                (Storage::In, "aPosition"),
                (Storage::Uniform, "uscale"),
                (Storage::Uniform, "utranslate"),
                (Storage::Varying, "vColor")
            ]
        );
        assert_eq!(scan.main_name(text).map(|r| &text[r]), Some("main"));
        assert_eq!(scan.stray_semicolons.len(), 1);
    }

    #[test]
    fn reads_layouts_arrays_and_initializers() {
        let text = "layout (location = 0) in vec3 aPos;\nuniform float w[3];\nuniform bool on = false;\n\
                    uniform Light { vec4 p; } light;\nstruct S { float a; };\n";
        let scan = scan(text);
        assert_eq!(&text[scan.declarations[0].layout.clone().unwrap()], "layout (location = 0)");
        assert_eq!(&text[scan.declarations[1].declarators[0].array.clone().unwrap()], "[3]");
        assert_eq!(
            &text[scan.declarations[2].declarators[0].initializer.clone().unwrap()],
            "false"
        );
        assert_eq!(scan.uniform_blocks.len(), 1);
        assert_eq!(scan.structs[0].0, "S");
    }
}
