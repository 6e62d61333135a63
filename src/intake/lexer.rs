//! A small C/C++ lexer: just enough of the language to find string literals the way a compiler
//! does, and to read the few statements intake cares about (`glGetUniformLocation`, `glUniform*`,
//! array initializers, `#define`, `#include`, `#if`).
//!
//! It follows the compiler's translation phases where they matter for finding shaders:
//! backslash-newline is spliced away everywhere first (phase 2, so a `//` comment ending in `\`
//! continues on the next line, and `"...\n\` continues a string), comments are dropped
//! (phase 3), and preprocessor lines are kept apart from the code. Raw strings `R"d(...)d"` are
//! read from the unspliced text, as the standard says. The lexer never fails: an unterminated
//! string ends at the end of its line, an unterminated comment or raw string at the end of the
//! file. It is also used on GLSL text, whose comments and preprocessor lines are the same.
//!
//! Every token and every byte of a string's value keeps its byte offset in the file's decoded
//! text, which is what the shaders' source maps are built from.
//! Tests: the unit tests at the end of this file, and `tests/intake.rs`.

/// What kind of token.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TokenKind {
    Identifier,
    /// A preprocessing number: `1`, `1.0f`, `.5`, `1e-3`, `0x1F`.
    Number,
    /// A string literal of any kind: `"..."`, `L"..."`, `u8"..."`, `R"d(...)d"`.
    String,
    /// A character literal: `'a'`, `'"'`, `L'x'`.
    Character,
    /// One punctuation byte (`(`, `=`, `-`, ...). Two-byte operators are two tokens.
    Punct,
}

/// The decoded value of a string literal with a source map.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct StringValue {
    /// The value after escapes (raw strings: exactly as written).
    pub text: String,
    /// For every byte of `text`, its byte offset in the file (an escape maps to its backslash).
    pub map: Vec<u32>,
    /// A raw string `R"d(...)d"`.
    pub raw: bool,
}

/// One token of code or of a preprocessor line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Token {
    pub kind: TokenKind,
    /// The spelling after line splicing (for a string: prefix and quotes included).
    pub text: String,
    /// Byte offset in the file of the first byte, and one past the last byte.
    pub offset: usize,
    pub end: usize,
    /// Logical (spliced) index range; with [`Lexed::origin`] it maps each spelling byte back.
    pub logical: std::ops::Range<usize>,
    /// Whitespace or a comment came between the previous token and this one. `#x` turns
    /// exactly these gaps into single spaces.
    pub space_before: bool,
    /// False when `#if`/`#ifdef` switches this code off; set by `conditionals`.
    pub active: bool,
    /// The decoded value, for [`TokenKind::String`].
    pub string: Option<StringValue>,
}

impl Token {
    pub fn is_punct(&self, byte: u8) -> bool {
        self.kind == TokenKind::Punct && self.text.as_bytes() == [byte]
    }

    pub fn is_identifier(&self, name: &str) -> bool {
        self.kind == TokenKind::Identifier && self.text == name
    }
}

/// A preprocessor line: `#` at the start of a line, a name, and the rest of the logical line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Directive {
    /// `define`, `include`, `if`, ... (empty for a lone `#`).
    pub name: String,
    /// The tokens after the name.
    pub tokens: Vec<Token>,
    /// Byte offset of the `#` in the file.
    pub offset: usize,
    /// Index into [`Lexed::tokens`] of the first code token after this line.
    pub next_token: usize,
    /// False inside a group that `#if` switches off; set by `conditionals`.
    pub active: bool,
}

/// A lexed file: code tokens and preprocessor lines, apart.
#[derive(Debug, Clone, Default)]
pub(crate) struct Lexed {
    pub tokens: Vec<Token>,
    pub directives: Vec<Directive>,
    /// The file after line splicing, and for each of its bytes the offset in the file.
    pub logical: Vec<u8>,
    pub origin: Vec<u32>,
}

impl Lexed {
    /// For each byte of a token's spelling (after splicing), its offset in the file.
    pub fn spelling_map(&self, token: &Token) -> &[u32] {
        &self.origin[token.logical.clone()]
    }
}

/// Lexes a whole file.
pub(crate) fn lex(text: &str) -> Lexed {
    let (logical, origin) = splice_lines(text.as_bytes());
    let mut lexer =
        Lexer { source: text.as_bytes(), logical: &logical, origin: &origin, position: 0 };
    let mut tokens = Vec::new();
    let mut directives = Vec::new();
    let mut at_line_start = true;
    loop {
        let gap = lexer.skip_space_and_comments();
        if gap.saw_newline {
            at_line_start = true;
        }
        let Some(&byte) = logical.get(lexer.position) else { break };
        if byte == b'#' && at_line_start {
            let offset = origin[lexer.position] as usize;
            lexer.position += 1;
            let mut line_tokens = Vec::new();
            let mut space_before = false;
            loop {
                let gap = lexer.skip_space_and_comments_in_line();
                space_before |= gap.saw_space;
                if gap.saw_newline || lexer.position >= logical.len() {
                    break;
                }
                let mut token = lexer.token(space_before);
                // A quoted header name is not a string literal: `#include "win\gl.h"` keeps
                // its backslashes.
                if line_tokens.len() == 1 && token.kind == TokenKind::String {
                    let first: &Token = &line_tokens[0];
                    if first.is_identifier("include") || first.is_identifier("import") {
                        token.string = Some(header_name(&token, &lexer));
                    }
                }
                line_tokens.push(token);
                space_before = false;
            }
            let (name, tokens_after_name) = match line_tokens.first() {
                Some(first) if first.kind == TokenKind::Identifier => {
                    (first.text.clone(), line_tokens.split_off(1))
                }
                _ => (String::new(), line_tokens),
            };
            directives.push(Directive {
                name,
                tokens: tokens_after_name,
                offset,
                next_token: tokens.len(),
                active: true,
            });
            at_line_start = true;
            continue;
        }
        at_line_start = false;
        tokens.push(lexer.token(gap.saw_space || gap.saw_newline));
    }
    Lexed { tokens, directives, logical, origin }
}

/// Phase 2: removes every backslash that ends a line (spaces between the backslash and the
/// line break are allowed, as GCC and Clang allow them), keeping each remaining byte's offset.
fn splice_lines(bytes: &[u8]) -> (Vec<u8>, Vec<u32>) {
    let mut logical = Vec::with_capacity(bytes.len());
    let mut origin = Vec::with_capacity(bytes.len());
    let mut index = 0;
    while index < bytes.len() {
        if bytes[index] == b'\\' {
            let mut after = index + 1;
            while after < bytes.len() && (bytes[after] == b' ' || bytes[after] == b'\t') {
                after += 1;
            }
            if bytes.get(after) == Some(&b'\r') && bytes.get(after + 1) == Some(&b'\n') {
                index = after + 2;
                continue;
            }
            if bytes.get(after) == Some(&b'\n') {
                index = after + 1;
                continue;
            }
        }
        logical.push(bytes[index]);
        origin.push(index as u32);
        index += 1;
    }
    (logical, origin)
}

/// What a run of whitespace and comments contained.
#[derive(Default)]
struct Gap {
    saw_space: bool,
    saw_newline: bool,
}

struct Lexer<'a> {
    /// The file as written (raw strings are read from here).
    source: &'a [u8],
    /// The file after splicing, and each byte's offset in `source`.
    logical: &'a [u8],
    origin: &'a [u32],
    /// Index into `logical`.
    position: usize,
}

impl Lexer<'_> {
    fn peek(&self, ahead: usize) -> Option<u8> {
        self.logical.get(self.position + ahead).copied()
    }

    fn offset_of(&self, logical_index: usize) -> usize {
        match self.origin.get(logical_index) {
            Some(&offset) => offset as usize,
            None => self.source.len(),
        }
    }

    /// Skips whitespace and comments, newlines included.
    fn skip_space_and_comments(&mut self) -> Gap {
        let mut gap = Gap::default();
        loop {
            match self.peek(0) {
                Some(b'\n') => {
                    gap.saw_newline = true;
                    self.position += 1;
                }
                Some(b' ' | b'\t' | b'\r' | b'\x0b' | b'\x0c') => {
                    gap.saw_space = true;
                    self.position += 1;
                }
                Some(b'/') if self.skip_comment(&mut gap) => {}
                _ => return gap,
            }
        }
    }

    /// Skips whitespace and comments on a preprocessor line; stops at (and consumes) the line
    /// break. A block comment may carry the line on, as in the compiler.
    fn skip_space_and_comments_in_line(&mut self) -> Gap {
        let mut gap = Gap::default();
        loop {
            match self.peek(0) {
                Some(b'\n') => {
                    gap.saw_newline = true;
                    self.position += 1;
                    return gap;
                }
                Some(b' ' | b'\t' | b'\r' | b'\x0b' | b'\x0c') => {
                    gap.saw_space = true;
                    self.position += 1;
                }
                Some(b'/') => {
                    let mut inner = Gap::default();
                    if !self.skip_comment(&mut inner) {
                        return gap;
                    }
                    gap.saw_space = true;
                }
                _ => return gap,
            }
        }
    }

    /// Skips one comment starting at `/`, if there is one. A line comment stops before its
    /// line break.
    fn skip_comment(&mut self, gap: &mut Gap) -> bool {
        match self.peek(1) {
            Some(b'/') => {
                while let Some(byte) = self.peek(0) {
                    if byte == b'\n' {
                        break;
                    }
                    self.position += 1;
                }
                gap.saw_space = true;
                true
            }
            Some(b'*') => {
                self.position += 2;
                while self.position < self.logical.len() {
                    if self.peek(0) == Some(b'*') && self.peek(1) == Some(b'/') {
                        self.position += 2;
                        gap.saw_space = true;
                        return true;
                    }
                    self.position += 1;
                }
                gap.saw_space = true;
                true
            }
            _ => false,
        }
    }

    /// Lexes one token at the current position (which is not whitespace or a comment).
    fn token(&mut self, space_before: bool) -> Token {
        let start = self.position;
        let byte = self.logical[start];
        let mut string = None;
        let kind = if is_identifier_start(byte) {
            while self.peek(0).is_some_and(is_identifier_continue) {
                self.position += 1;
            }
            let word = &self.logical[start..self.position];
            match (self.peek(0), string_prefix(word)) {
                (Some(b'"'), Some(raw)) => {
                    string = Some(if raw { self.raw_string() } else { self.quoted(b'"') });
                    TokenKind::String
                }
                (Some(b'\''), Some(false)) => {
                    self.quoted(b'\'');
                    TokenKind::Character
                }
                _ => TokenKind::Identifier,
            }
        } else if byte.is_ascii_digit()
            || (byte == b'.' && self.peek(1).is_some_and(|b| b.is_ascii_digit()))
        {
            self.number();
            TokenKind::Number
        } else if byte == b'"' {
            string = Some(self.quoted(b'"'));
            TokenKind::String
        } else if byte == b'\'' {
            self.quoted(b'\'');
            TokenKind::Character
        } else {
            self.position += 1;
            TokenKind::Punct
        };
        let logical = start..self.position;
        let text = String::from_utf8_lossy(&self.logical[logical.clone()]).into_owned();
        let offset = self.offset_of(start);
        let end =
            if self.position > start { self.offset_of(self.position - 1) + 1 } else { offset };
        // A raw string's end is where its closing quote was found in the unspliced text.
        let end = match &string {
            Some(StringValue { raw: true, .. }) => {
                self.offset_of(self.position.saturating_sub(1)) + 1
            }
            _ => end,
        };
        Token { kind, text, offset, end, logical, space_before, active: true, string }
    }

    /// A preprocessing number: digits, letters, `_`, `.`, an exponent sign, digit separators.
    fn number(&mut self) {
        self.position += 1;
        while let Some(byte) = self.peek(0) {
            let previous = self.logical[self.position - 1];
            let exponent_sign =
                (byte == b'+' || byte == b'-') && matches!(previous, b'e' | b'E' | b'p' | b'P');
            let separator =
                byte == b'\'' && self.peek(1).is_some_and(|b| b.is_ascii_alphanumeric());
            if byte.is_ascii_alphanumeric()
                || byte == b'_'
                || byte == b'.'
                || exponent_sign
                || separator
            {
                self.position += 1;
            } else {
                break;
            }
        }
    }

    /// A string or character literal whose opening quote is at the current position. Decodes
    /// escapes; ends at the closing quote or, unterminated, before the end of the line.
    fn quoted(&mut self, quote: u8) -> StringValue {
        self.position += 1;
        let mut bytes = Vec::new();
        let mut map = Vec::new();
        while let Some(byte) = self.peek(0) {
            if byte == quote {
                self.position += 1;
                break;
            }
            if byte == b'\n' {
                break;
            }
            let offset = self.offset_of(self.position) as u32;
            if byte == b'\\' {
                self.position += 1;
                self.escape(offset, &mut bytes, &mut map);
            } else {
                bytes.push(byte);
                map.push(offset);
                self.position += 1;
            }
        }
        string_value(bytes, map, false)
    }

    /// One escape after its backslash (at file offset `offset`); appends its value.
    fn escape(&mut self, offset: u32, bytes: &mut Vec<u8>, map: &mut Vec<u32>) {
        let push_char = |character: char, bytes: &mut Vec<u8>, map: &mut Vec<u32>| {
            let mut buffer = [0; 4];
            for &byte in character.encode_utf8(&mut buffer).as_bytes() {
                bytes.push(byte);
                map.push(offset);
            }
        };
        let Some(byte) = self.peek(0) else { return };
        let simple = match byte {
            b'n' => Some(b'\n'),
            b't' => Some(b'\t'),
            b'r' => Some(b'\r'),
            b'a' => Some(0x07),
            b'b' => Some(0x08),
            b'f' => Some(0x0c),
            b'v' => Some(0x0b),
            b'e' => Some(0x1b),
            b'\\' | b'\'' | b'"' | b'?' => Some(byte),
            _ => None,
        };
        if let Some(value) = simple {
            self.position += 1;
            push_char(value as char, bytes, map);
            return;
        }
        let value = match byte {
            b'0'..=b'7' => {
                let mut value = 0u32;
                for _ in 0..3 {
                    match self.peek(0) {
                        Some(digit @ b'0'..=b'7') => {
                            value = value * 8 + u32::from(digit - b'0');
                            self.position += 1;
                        }
                        _ => break,
                    }
                }
                value & 0xff
            }
            b'x' => {
                self.position += 1;
                let mut value = 0u32;
                while let Some(digit) = self.peek(0).and_then(|b| (b as char).to_digit(16)) {
                    value = value.wrapping_mul(16).wrapping_add(digit);
                    self.position += 1;
                }
                value & 0xff
            }
            b'u' | b'U' => {
                self.position += 1;
                let length = if byte == b'u' { 4 } else { 8 };
                let mut value = 0u32;
                for _ in 0..length {
                    match self.peek(0).and_then(|b| (b as char).to_digit(16)) {
                        Some(digit) => {
                            value = value.wrapping_mul(16).wrapping_add(digit);
                            self.position += 1;
                        }
                        None => break,
                    }
                }
                value
            }
            _ => {
                // An unknown escape keeps its character, as compilers do (with a warning).
                // The character is copied by the caller's loop, byte by byte.
                return;
            }
        };
        // A byte value of 0x80 or more is not text on its own; it stands as U+FFFD so that
        // the shader text stays valid UTF-8 (GLSL is ASCII, so this only touches comments).
        let character = match char::from_u32(value) {
            Some(character) if value < 0x80 || byte == b'u' || byte == b'U' => character,
            _ => char::REPLACEMENT_CHARACTER,
        };
        push_char(character, bytes, map);
    }

    /// A raw string whose opening quote is at the current position: `"d( ... )d"`. Read from
    /// the unspliced text, so backslashes and line breaks inside stay exactly as written.
    fn raw_string(&mut self) -> StringValue {
        let quote = self.offset_of(self.position);
        let source = self.source;
        let mut open = quote + 1;
        while open < source.len() && open - quote <= 17 && is_raw_delimiter_byte(source[open]) {
            open += 1;
        }
        if source.get(open) != Some(&b'(') || open - quote > 17 {
            // Not a valid raw string opening: read it as an ordinary string, as a lenient
            // compiler would report and recover.
            return self.quoted(b'"');
        }
        let delimiter = &source[quote + 1..open];
        let content_start = open + 1;
        let mut closing = None;
        let mut index = content_start;
        while index < source.len() {
            if source[index] == b')'
                && source[index + 1..].starts_with(delimiter)
                && source.get(index + 1 + delimiter.len()) == Some(&b'"')
            {
                closing = Some(index);
                break;
            }
            index += 1;
        }
        let (content_end, after) = match closing {
            Some(index) => (index, index + delimiter.len() + 2),
            None => (source.len(), source.len()),
        };
        let bytes = source[content_start..content_end].to_vec();
        let map = (content_start as u32..content_end as u32).collect();
        self.position = self.origin.partition_point(|&origin| (origin as usize) < after);
        string_value(bytes, map, true)
    }
}

/// The value of `#include "..."`: the bytes between the quotes, no escapes.
fn header_name(token: &Token, lexer: &Lexer) -> StringValue {
    let inner =
        token.logical.start + 1..token.logical.end.saturating_sub(1).max(token.logical.start + 1);
    let bytes = lexer.logical[inner.clone()].to_vec();
    let map = lexer.origin[inner].to_vec();
    string_value(bytes, map, false)
}

/// Builds a [`StringValue`], keeping `text` and `map` the same length even if the bytes are
/// somehow not UTF-8 (they always are: only ASCII is ever removed from valid UTF-8).
fn string_value(bytes: Vec<u8>, mut map: Vec<u32>, raw: bool) -> StringValue {
    let text = match String::from_utf8(bytes) {
        Ok(text) => text,
        Err(error) => {
            let text = String::from_utf8_lossy(error.as_bytes()).into_owned();
            let last = map.last().copied().unwrap_or(0);
            map.resize(text.len(), last);
            text
        }
    };
    StringValue { text, map, raw }
}

fn is_identifier_start(byte: u8) -> bool {
    byte.is_ascii_alphabetic() || byte == b'_' || byte == b'$' || byte >= 0x80
}

fn is_identifier_continue(byte: u8) -> bool {
    is_identifier_start(byte) || byte.is_ascii_digit()
}

fn is_raw_delimiter_byte(byte: u8) -> bool {
    byte.is_ascii_graphic() && !matches!(byte, b'(' | b')' | b'\\' | b'"')
}

/// Whether an identifier is a string or character literal prefix, and whether it makes a raw
/// string: `L u U u8` and `R LR uR UR u8R`.
fn string_prefix(word: &[u8]) -> Option<bool> {
    match word {
        b"L" | b"u" | b"U" | b"u8" => Some(false),
        b"R" | b"LR" | b"uR" | b"UR" | b"u8R" => Some(true),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(text: &str) -> Vec<String> {
        lex(text)
            .tokens
            .iter()
            .filter_map(|token| token.string.as_ref().map(|s| s.text.clone()))
            .collect()
    }

    #[test]
    fn escapes_and_their_map() {
        let source = r#"x = "a\n\t\"\\\101\x42\r";"#;
        let lexed = lex(source);
        let value = lexed.tokens[2].string.as_ref().unwrap();
        assert_eq!(value.text, "a\n\t\"\\AB\r");
        assert_eq!(value.map.len(), value.text.len());
        // `a` maps to itself, `\n` to its backslash.
        assert_eq!(value.map[0] as usize, source.find('a').unwrap());
        assert_eq!(source.as_bytes()[value.map[1] as usize], b'\\');
        assert_eq!(&source[value.map[5] as usize..value.map[5] as usize + 4], "\\101");
    }

    #[test]
    fn continuation_with_and_without_escape() {
        assert_eq!(strings("s = \"a \\n\\\r\nb\";"), ["a \nb"]);
        assert_eq!(strings("s = \"a\\\n\t\tb\";"), ["a\t\tb"]);
        let source = "s = \"a\\\n  b\";";
        let lexed = lex(source);
        let value = lexed.tokens[2].string.as_ref().unwrap();
        assert_eq!(value.map[1] as usize, source.find("  b").unwrap());
    }

    #[test]
    fn raw_strings_keep_everything() {
        assert_eq!(strings(r#"a = R"(x\n "y")";"#), [r#"x\n "y""#]);
        assert_eq!(strings("a = R\"FSH(x)\"\n)FSH\";"), ["x)\"\n"]);
        assert_eq!(strings(r#"a = u8R"(1)" LR"(2)";"#), ["1", "2"]);
        // A splice inside a raw string is not a splice.
        assert_eq!(strings("a = R\"(x\\\ny)\";"), ["x\\\ny"]);
        let lexed = lex("a = R\"(x)\" ; b");
        assert!(lexed.tokens.last().unwrap().is_identifier("b"));
    }

    #[test]
    fn comments_and_characters_do_not_start_strings() {
        assert_eq!(strings("/* \"a\" */ // \"b\"\n c = '\"'; d = \"e\";"), ["e"]);
        assert_eq!(strings("// line \\\n \"continued comment\"\n\"f\""), ["f"]);
        assert_eq!(strings("n = 1'000; s = \"g\";"), ["g"]);
    }

    #[test]
    fn directives_are_apart() {
        let lexed = lex("#include \"a\\b.h\"\n# define X(y) #y\nint z;");
        assert_eq!(lexed.directives.len(), 2);
        assert_eq!(lexed.directives[0].name, "include");
        assert_eq!(lexed.directives[0].tokens[0].string.as_ref().unwrap().text, "a\\b.h");
        assert_eq!(lexed.directives[1].name, "define");
        assert_eq!(lexed.directives[1].tokens.len(), 6);
        assert_eq!(lexed.tokens.len(), 3);
        assert_eq!(lexed.directives[1].next_token, 0);
    }

    #[test]
    fn truncated_inputs_never_panic() {
        let samples = [
            "s = \"abc",
            "s = R\"(abc",
            "s = R\"abc",
            "s = \"\\",
            "s = \"\\x",
            "s = \"\\u12",
            "/* open",
            "#define A \\",
            "'",
            "x = 1e+",
            "u8R\"",
            "\\",
        ];
        for sample in samples {
            for end in 0..=sample.len() {
                if sample.is_char_boundary(end) {
                    let lexed = lex(&sample[..end]);
                    for token in &lexed.tokens {
                        if let Some(value) = &token.string {
                            assert_eq!(value.text.len(), value.map.len());
                        }
                    }
                }
            }
        }
    }
}
