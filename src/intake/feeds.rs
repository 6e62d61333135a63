//! Which buffer feeds which attribute in the student's C program, read the way the course
//! writes it:
//!
//! ```c
//! glBindBuffer(GL_ARRAY_BUFFER, vbo_normals);
//! glBufferData(GL_ARRAY_BUFFER, sizeof(normals), normals, GL_STATIC_DRAW);
//! loc = glGetAttribLocation(prog, "aNormal");      // or layout(location = 1) and a 1 below
//! glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
//! ```
//!
//! Straight-line reading, as for the values (`values`): the buffer bound last before a
//! `glVertexAttribPointer` is the one it reads, a location variable names the attribute of its
//! last `glGetAttribLocation`. What the buffer holds is said by its name and the name of the
//! array uploaded into it; the binding step (`bind`) reads those words.
//!
//! Tests: `tests/bind.rs`.

use std::collections::HashMap;

use super::code::{self, lvalue_start, split_arguments};
use super::lexer::{Token, TokenKind};
use super::{AttributeFeed, FedAttribute};
use crate::source::SourceFile;

/// Reads one file's `glVertexAttribPointer` calls, appending them to `feeds`.
pub(crate) fn read_feeds(
    file_index: usize,
    file: &SourceFile,
    tokens: &[Token],
    feeds: &mut Vec<AttributeFeed>,
) {
    let tokens: Vec<Token> = tokens.iter().filter(|token| token.active).cloned().collect();
    let mut bound_locations: HashMap<u32, String> = HashMap::new();
    let mut bound: Option<String> = None;
    let mut uploaded: HashMap<String, String> = HashMap::new();
    let mut locations: HashMap<String, String> = HashMap::new();
    for index in 0..tokens.len() {
        let token = &tokens[index];
        if code::is_assignment(&tokens, index)
            && let Some(start) = lvalue_start(&tokens, index)
        {
            let variable = code::spelling(&tokens[start..index]);
            match attribute_location_at(&tokens, index + 1) {
                Some(name) => {
                    locations.insert(variable, name);
                }
                None => {
                    locations.remove(&variable);
                }
            }
        }
        if token.kind != TokenKind::Identifier
            || !tokens.get(index + 1).is_some_and(|next| next.is_punct(b'('))
        {
            continue;
        }
        let Some((arguments, _)) = split_arguments(&tokens, index + 1) else { continue };
        let argument = |at: usize| arguments.get(at).map(|range| &tokens[range.clone()]);
        match token.text.as_str() {
            "glBindBuffer" | "glBindBufferARB"
                if argument(0)
                    .is_some_and(|target| code::spelling(target) == "GL_ARRAY_BUFFER") =>
            {
                bound = argument(1).map(code::spelling).filter(|name| name != "0");
            }
            "glBufferData" | "glBufferDataARB" | "glBufferSubData" => {
                let data = if token.text == "glBufferSubData" { argument(3) } else { argument(2) };
                if let (Some(buffer), Some(data)) = (&bound, data.and_then(array_name)) {
                    uploaded.insert(buffer.clone(), data);
                }
            }
            "glBindAttribLocation" | "glBindAttribLocationARB" => {
                if let (Some([number]), Some([name])) = (argument(1), argument(2))
                    && let (Ok(location), Some(name)) =
                        (number.text.parse::<u32>(), name.string.as_ref())
                {
                    bound_locations.insert(location, name.text.clone());
                }
            }
            "glVertexAttribPointer" | "glVertexAttribPointerARB" => {
                let (Some(buffer), Some(first)) = (&bound, argument(0)) else { continue };
                let attribute = if let Some(name) =
                    attribute_location_at(&tokens, arguments[0].start)
                {
                    FedAttribute::Name(name)
                } else if let [number] = first
                    && number.kind == TokenKind::Number
                    && let Ok(location) = number.text.trim_end_matches(['u', 'U']).parse::<u32>()
                {
                    match bound_locations.get(&location) {
                        Some(name) => FedAttribute::Name(name.clone()),
                        None => FedAttribute::Location(location),
                    }
                } else if let Some(name) = locations.get(&code::spelling(first)) {
                    FedAttribute::Name(name.clone())
                } else {
                    continue;
                };
                feeds.push(AttributeFeed {
                    attribute,
                    buffer: buffer.clone(),
                    data: uploaded.get(buffer).cloned(),
                    file: file_index,
                    line: file.line_column(token.offset).line,
                });
            }
            _ => {}
        }
    }
}

/// `glGetAttribLocation(program, "NAME")` starting at `start`: the attribute name.
fn attribute_location_at(tokens: &[Token], start: usize) -> Option<String> {
    code::last_literal_of_call(tokens, start, &["glGetAttribLocation", "glGetAttribLocationARB"])
}

/// The array an upload reads: `normals`, `&normals[0]`, `normals.data()`, `(void*)normals`.
fn array_name(tokens: &[Token]) -> Option<String> {
    tokens
        .iter()
        .find(|token| {
            token.kind == TokenKind::Identifier
                && !code::is_keyword(&token.text)
                && !matches!(token.text.as_str(), "void" | "GLvoid" | "float" | "GLfloat" | "data")
        })
        .map(|token| token.text.clone())
}
