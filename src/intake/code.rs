//! Small helpers for reading C statements from a token list: matching brackets, splitting a
//! call's arguments, the variable an assignment writes, and which call or initializer each
//! token sits in (so that `InitShader("v.glsl", "f.glsl")` links its two shaders).
//! Tests: `tests/intake.rs` (through shader names, references and student values).

use super::lexer::{Token, TokenKind};

/// C and C++ keywords that can stand where a type or a variable name is looked for.
pub(crate) fn is_keyword(word: &str) -> bool {
    matches!(
        word,
        "return"
            | "else"
            | "case"
            | "sizeof"
            | "if"
            | "while"
            | "for"
            | "switch"
            | "do"
            | "new"
            | "delete"
            | "throw"
            | "goto"
            | "typedef"
            | "using"
            | "namespace"
            | "co_return"
    )
}

/// The index of the bracket that closes the one at `open` (`(`, `[` or `{`), if any.
pub(crate) fn matching_close(tokens: &[Token], open: usize) -> Option<usize> {
    let (opening, closing) = match tokens.get(open)?.text.as_str() {
        "(" => (b'(', b')'),
        "[" => (b'[', b']'),
        "{" => (b'{', b'}'),
        _ => return None,
    };
    let mut depth = 0usize;
    for (index, token) in tokens.iter().enumerate().skip(open) {
        if token.is_punct(opening) {
            depth += 1;
        } else if token.is_punct(closing) {
            depth -= 1;
            if depth == 0 {
                return Some(index);
            }
        }
    }
    None
}

/// The index of the bracket that opens the one at `close`, searching backwards.
pub(crate) fn matching_open(tokens: &[Token], close: usize) -> Option<usize> {
    let (opening, closing) = match tokens.get(close)?.text.as_str() {
        ")" => (b'(', b')'),
        "]" => (b'[', b']'),
        "}" => (b'{', b'}'),
        _ => return None,
    };
    let mut depth = 0usize;
    for index in (0..=close).rev() {
        let token = &tokens[index];
        if token.is_punct(closing) {
            depth += 1;
        } else if token.is_punct(opening) {
            depth -= 1;
            if depth == 0 {
                return Some(index);
            }
        }
    }
    None
}

/// The arguments of the call whose `(` is at `open`, as index ranges (top-level commas split
/// them), and the index of the `)`.
pub(crate) fn split_arguments(
    tokens: &[Token],
    open: usize,
) -> Option<(Vec<std::ops::Range<usize>>, usize)> {
    let close = matching_close(tokens, open)?;
    let mut arguments = Vec::new();
    let mut start = open + 1;
    let mut depth = 0usize;
    for (index, token) in tokens.iter().enumerate().take(close).skip(open + 1) {
        if token.kind != TokenKind::Punct {
            continue;
        }
        match token.text.as_str() {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => depth = depth.saturating_sub(1),
            "," if depth == 0 => {
                arguments.push(start..index);
                start = index + 1;
            }
            _ => {}
        }
    }
    if start < close || !arguments.is_empty() {
        arguments.push(start..close);
    }
    Some((arguments, close))
}

/// The string literal that is the last argument of a call to one of `functions` starting at
/// `start` (`glGetUniformLocation(program, "NAME")`): NAME.
pub(crate) fn last_literal_of_call(
    tokens: &[Token],
    start: usize,
    functions: &[&str],
) -> Option<String> {
    let call = tokens.get(start)?;
    if !functions.iter().any(|function| call.is_identifier(function)) {
        return None;
    }
    let (arguments, _) = split_arguments(tokens, start + 1)?;
    match &tokens[arguments.last()?.clone()] {
        [literal] => literal.string.as_ref().map(|value| value.text.clone()),
        _ => None,
    }
}

/// The spelling of some tokens run together (`my.loc`, `locs[2]`, `p->loc`): how intake
/// compares the variable a location is stored in with the one a `glUniform*` call reads.
pub(crate) fn spelling(tokens: &[Token]) -> String {
    tokens.iter().map(|token| token.text.as_str()).collect()
}

/// The start index of the variable written by an `=` at `equals`: a name, possibly with
/// members and subscripts (`loc`, `light.position`, `locs[i]`, `p->loc`).
pub(crate) fn lvalue_start(tokens: &[Token], equals: usize) -> Option<usize> {
    let mut index = equals.checked_sub(1)?;
    loop {
        let token = &tokens[index];
        if token.is_punct(b']') {
            index = matching_open(tokens, index)?.checked_sub(1)?;
            continue;
        }
        if token.kind != TokenKind::Identifier || is_keyword(&token.text) {
            return None;
        }
        // A member access continues to the left: `a.b`, `a->b`, `ns::b`.
        let before = index.checked_sub(1).map(|i| &tokens[i]);
        let before_two = index.checked_sub(2).map(|i| &tokens[i]);
        match (before_two, before) {
            (Some(first), Some(second)) if first.is_punct(b'-') && second.is_punct(b'>') => {
                index = index.checked_sub(3)?;
            }
            (Some(first), Some(second)) if first.is_punct(b':') && second.is_punct(b':') => {
                index = index.checked_sub(3)?;
            }
            (_, Some(dot)) if dot.is_punct(b'.') => index = index.checked_sub(2)?,
            _ => return Some(index),
        }
    }
}

/// Whether the `=` at `index` is an assignment (not `==`, `<=`, `+=`, ...).
pub(crate) fn is_assignment(tokens: &[Token], index: usize) -> bool {
    let token = &tokens[index];
    if !token.is_punct(b'=') {
        return false;
    }
    let next_is_equals =
        tokens.get(index + 1).is_some_and(|next| next.is_punct(b'=') && !next.space_before);
    let previous_joins = index > 0
        && !token.space_before
        && tokens[index - 1].kind == TokenKind::Punct
        && b"=!<>+-*/%&|^".contains(&tokens[index - 1].text.as_bytes()[0]);
    !next_is_equals && !previous_joins
}

/// What kind of bracket a frame is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FrameKind {
    /// `( ... )`: a call's arguments, a condition, a cast.
    Parentheses,
    /// `{ ... }` after `=`, `,` or `(`: an initializer list, such as a `LoadShaders` table.
    Initializer,
    /// `{ ... }` of a function or a statement.
    Block,
}

/// One open bracket around some tokens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Frame {
    pub parent: Option<usize>,
    pub kind: FrameKind,
    /// For parentheses: the function called (`fopen`), or the type constructed
    /// (`ifstream file("x")` gives `ifstream`).
    pub callee: Option<String>,
}

/// The brackets of a token list: for every token, the innermost frame it is inside.
#[derive(Debug, Clone, Default)]
pub(crate) struct Frames {
    pub frames: Vec<Frame>,
    pub of_token: Vec<Option<usize>>,
}

impl Frames {
    pub fn new(tokens: &[Token]) -> Frames {
        let mut frames: Vec<Frame> = Vec::new();
        let mut of_token = Vec::with_capacity(tokens.len());
        let mut current: Option<usize> = None;
        for (index, token) in tokens.iter().enumerate() {
            let closes = token.is_punct(b')') || token.is_punct(b'}');
            if closes {
                // Leave the innermost frame of the matching kind (a stray bracket in broken
                // code closes nothing, and unbalanced code never gets stuck).
                let wanted_parentheses = token.is_punct(b')');
                let mut frame = current;
                while let Some(frame_index) = frame {
                    let is_parentheses = frames[frame_index].kind == FrameKind::Parentheses;
                    if is_parentheses == wanted_parentheses {
                        current = frames[frame_index].parent;
                        break;
                    }
                    frame = frames[frame_index].parent;
                }
            }
            of_token.push(current);
            if token.is_punct(b'(') {
                frames.push(Frame {
                    parent: current,
                    kind: FrameKind::Parentheses,
                    callee: callee_before(tokens, index),
                });
                current = Some(frames.len() - 1);
            } else if token.is_punct(b'{') {
                let previous = index.checked_sub(1).map(|i| &tokens[i]);
                let inside_list =
                    current.is_some_and(|frame| frames[frame].kind != FrameKind::Block);
                let initializer = match previous {
                    Some(previous) if previous.kind == TokenKind::Punct => {
                        matches!(previous.text.as_str(), "=" | "(" | "[")
                            || (matches!(previous.text.as_str(), "," | "{") && inside_list)
                    }
                    Some(previous) => previous.is_identifier("return"),
                    None => false,
                };
                let kind = if initializer { FrameKind::Initializer } else { FrameKind::Block };
                frames.push(Frame { parent: current, kind, callee: None });
                current = Some(frames.len() - 1);
            }
        }
        Frames { frames, of_token }
    }

    /// The frames around a token, outermost first, as indices into `frames`.
    pub fn around(&self, token: usize) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut frame = self.of_token.get(token).copied().flatten();
        while let Some(index) = frame {
            chain.push(index);
            frame = self.frames[index].parent;
        }
        chain.reverse();
        chain
    }

    /// The function a token is passed to, when its innermost bracket is a call's.
    pub fn callee_of(&self, token: usize) -> Option<&str> {
        let frame = &self.frames[self.of_token.get(token).copied().flatten()?];
        match frame.kind {
            FrameKind::Parentheses => frame.callee.as_deref(),
            _ => None,
        }
    }
}

/// The name before a `(`: the function called, or the type of a constructed variable.
fn callee_before(tokens: &[Token], open: usize) -> Option<String> {
    let name = tokens.get(open.checked_sub(1)?)?;
    if name.kind != TokenKind::Identifier || is_keyword(&name.text) {
        return None;
    }
    let before = open.checked_sub(2).map(|i| &tokens[i]);
    match before {
        Some(type_name)
            if type_name.kind == TokenKind::Identifier && !is_keyword(&type_name.text) =>
        {
            Some(type_name.text.clone())
        }
        _ => Some(name.text.clone()),
    }
}
