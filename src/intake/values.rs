//! The student's own uniform values, read from the C program the way the course writes them:
//!
//! ```c
//! GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
//! loc = glGetUniformLocation(prog, "light_position");
//! glUniform4fv(loc, 1, light_pos);
//! glUniform4f(glGetUniformLocation(prog, "light_ambient"), 0.3, 0.3, 0.3, 1.0);
//! ```
//!
//! The file is read in order, like straight-line code: an array or a scalar keeps the value of
//! its last initializer or assignment, a location variable names the uniform of its last
//! `glGetUniformLocation`. Values the program computes at run time are not guessed: a call
//! whose values are not all literal numbers is left out. Also read: Angel-style
//! `color4 light_ambient(0.2, 0.2, 0.2, 1.0)`, `glm::vec3 x = glm::vec3(...)`, and
//! wrapper calls with the uniform's name first, `shader.setVec3("lightPos", 1.2f, 1.0f, 2.0f)`.
//! Tests: `tests/intake.rs`.

use std::collections::HashMap;

use super::StudentValue;
use super::code::{self, lvalue_start, split_arguments};
use super::lexer::{Token, TokenKind};
use crate::source::SourceFile;

/// Arrays and scalars with known values, by variable name.
pub(crate) type Arrays = HashMap<String, Vec<f64>>;

/// Every array and scalar initialized with literal numbers in a file's active code (the last
/// one of each name), for resolving a name another file declares.
pub(crate) fn declared_arrays(tokens: &[Token]) -> Arrays {
    let tokens: Vec<Token> = tokens.iter().filter(|token| token.active).cloned().collect();
    let mut arrays = Arrays::new();
    for index in 0..tokens.len() {
        if let Some((name, values)) = declaration_at(&tokens, index) {
            arrays.insert(name, values);
        }
    }
    arrays
}

/// Reads the values one file sets, appending to `values` (a name set again keeps its place and
/// takes the new value). `other_files` resolves arrays declared elsewhere, such as a header.
pub(crate) fn read_values(
    file_index: usize,
    file: &SourceFile,
    tokens: &[Token],
    other_files: &Arrays,
    values: &mut Vec<StudentValue>,
) {
    let tokens: Vec<Token> = tokens.iter().filter(|token| token.active).cloned().collect();
    let mut arrays = Arrays::new();
    let mut locations: HashMap<String, String> = HashMap::new();
    for index in 0..tokens.len() {
        let token = &tokens[index];
        if let Some((name, found)) = declaration_at(&tokens, index) {
            arrays.insert(name, found);
        }
        if code::is_assignment(&tokens, index)
            && let Some(start) = lvalue_start(&tokens, index)
        {
            let variable = code::spelling(&tokens[start..index]);
            // `projection = glm::frustum(l, r, ...)`: the variable no longer holds the numbers
            // it was declared with.
            if start + 1 == index && declaration_at(&tokens, start).is_none() {
                arrays.remove(&variable);
            }
            match uniform_location_at(&tokens, index + 1) {
                Some(uniform) => {
                    locations.insert(variable, uniform);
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
        let resolve = |name: &str| arrays.get(name).or_else(|| other_files.get(name)).cloned();
        let found = if let Some(call) = UniformCall::parse(&token.text) {
            call.values(&tokens, index + 1, &locations, &resolve)
        } else {
            wrapper_values(&tokens, index, &resolve)
        };
        if let Some(Read { name, numbers, variable, location }) = found {
            let line = file.line_column(token.offset).line;
            let value =
                StudentValue { name, values: numbers, file: file_index, line, variable, location };
            match values.iter_mut().find(|existing| existing.name == value.name) {
                Some(existing) => *existing = value,
                None => values.push(value),
            }
        }
    }
}

/// What one call sets: the uniform, its numbers, and the C names they came through.
struct Read {
    name: String,
    numbers: Vec<f64>,
    /// The array or variable holding the numbers (`light_pos`), when there is one.
    variable: Option<String>,
    /// The variable holding the location (`loc_light`), when the location is not a direct
    /// `glGetUniformLocation` call.
    location: Option<String>,
}

/// `glUniform{1,2,3,4}{f,i,ui,d}[v]` and `glUniformMatrix{2,3,4}[x{2,3,4}]{f,d}v`.
#[derive(Debug, Clone, Copy)]
struct UniformCall {
    /// Numbers per element (4 for `glUniform4f`, 16 for `glUniformMatrix4fv`).
    components: usize,
    vector: bool,
    matrix: bool,
}

impl UniformCall {
    fn parse(name: &str) -> Option<UniformCall> {
        let rest = name.strip_prefix("glUniform")?;
        if let Some(shape) = rest.strip_prefix("Matrix") {
            let shape = shape.strip_suffix("fv").or_else(|| shape.strip_suffix("dv"))?;
            let components = match shape.as_bytes() {
                [n] => (n.checked_sub(b'0')? as usize).pow(2),
                [columns, b'x', rows] => {
                    (columns.checked_sub(b'0')? as usize) * (rows.checked_sub(b'0')? as usize)
                }
                _ => return None,
            };
            return (4..=16).contains(&components).then_some(UniformCall {
                components,
                vector: true,
                matrix: true,
            });
        }
        let components = (*rest.as_bytes().first()?).checked_sub(b'0')? as usize;
        if !(1..=4).contains(&components) {
            return None;
        }
        let kind = &rest[1..];
        let (kind, vector) = match kind.strip_suffix('v') {
            Some(kind) => (kind, true),
            None => (kind, false),
        };
        matches!(kind, "f" | "i" | "ui" | "d").then_some(UniformCall {
            components,
            vector,
            matrix: false,
        })
    }

    /// The uniform name and values of the call whose `(` is at `open`.
    fn values(
        self,
        tokens: &[Token],
        open: usize,
        locations: &HashMap<String, String>,
        resolve: &dyn Fn(&str) -> Option<Vec<f64>>,
    ) -> Option<Read> {
        let (arguments, _) = split_arguments(tokens, open)?;
        let location = arguments.first()?;
        let location_name = code::spelling(&tokens[location.clone()]);
        let (name, location_variable) = match uniform_location_at(tokens, location.start) {
            Some(name) => (name, None),
            None => (locations.get(&location_name).cloned()?, Some(location_name)),
        };
        if !self.vector {
            if arguments.len() != 1 + self.components {
                return None;
            }
            let numbers: Option<Vec<f64>> = arguments[1..]
                .iter()
                .map(|argument| {
                    number_expression(&tokens[argument.clone()]).or_else(|| {
                        let name = simple_name(&tokens[argument.clone()])?;
                        match resolve(&name)?.as_slice() {
                            [single] => Some(*single),
                            _ => None,
                        }
                    })
                })
                .collect();
            let variable = match arguments[1..] {
                [ref first, ..] => simple_name(&tokens[first.clone()]),
                [] => None,
            };
            return Some(Read { name, numbers: numbers?, variable, location: location_variable });
        }
        let pointer = arguments.get(if self.matrix { 3 } else { 2 })?;
        let count = arguments.get(1).and_then(|count| number_expression(&tokens[count.clone()]));
        let variable = pointer_target(&tokens[pointer.clone()]);
        let array = variable.as_deref().and_then(resolve)?;
        // Fewer numbers than the call reads means the variable is not what it seems (a
        // function's result, or a student's bug that makes GL read past the array).
        let wanted = self.components * count.map_or(1, |count| count.max(1.0) as usize);
        (array.len() >= wanted).then(|| Read {
            name,
            numbers: array[..wanted].to_vec(),
            variable,
            location: location_variable,
        })
    }
}

/// `glGetUniformLocation(program, "NAME")` starting at `start`: the uniform name.
fn uniform_location_at(tokens: &[Token], start: usize) -> Option<String> {
    code::last_literal_of_call(tokens, start, &["glGetUniformLocation", "glGetUniformLocationARB"])
}

/// `obj.setVec3("lightPos", 1.2f, 1.0f, 2.0f)`, `setUniform("light_ambient", light_amb)`: a
/// call named `set...` or `uniform...` whose first argument is a string literal and whose other
/// arguments all resolve to numbers.
fn wrapper_values(
    tokens: &[Token],
    index: usize,
    resolve: &dyn Fn(&str) -> Option<Vec<f64>>,
) -> Option<Read> {
    let lowercase = tokens[index].text.to_ascii_lowercase();
    if !(lowercase.starts_with("set") || lowercase.starts_with("uniform")) {
        return None;
    }
    let (arguments, _) = split_arguments(tokens, index + 1)?;
    let (first, rest) = arguments.split_first()?;
    let name = match &tokens[first.clone()] {
        [literal] => literal.string.as_ref()?.text.clone(),
        _ => return None,
    };
    if rest.is_empty()
        || name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '.' || c == '[' || c == ']')
    {
        return None;
    }
    let mut numbers = Vec::new();
    let mut variable = None;
    for argument in rest {
        let argument = &tokens[argument.clone()];
        match number_expression(argument) {
            Some(number) => numbers.push(number),
            None => {
                let target = pointer_target(argument)?;
                numbers.extend(resolve(&target)?);
                variable.get_or_insert(target);
            }
        }
    }
    let numbers = match wrapper_components(&lowercase) {
        Some(components) if numbers.len() < components => return None,
        Some(components) => numbers[..components].to_vec(),
        None => numbers,
    };
    Some(Read { name, numbers, variable, location: None })
}

/// How many numbers a wrapper's name says it sets: `setVec3` 3, `setMat4` 16, `setFloat` 1,
/// `setUniform4f` 4; `None` when the name does not say.
fn wrapper_components(lowercase_name: &str) -> Option<usize> {
    for (word, size) in [("vec", 1), ("mat", 2)] {
        if let Some(position) = lowercase_name.find(word) {
            let digit = lowercase_name[position + 3..].chars().next()?.to_digit(10)? as usize;
            return (2..=4).contains(&digit).then_some(digit.pow(size));
        }
    }
    if ["float", "int", "bool", "double"].iter().any(|word| lowercase_name.ends_with(word)) {
        return Some(1);
    }
    let bytes = lowercase_name.as_bytes();
    match bytes {
        [.., digit @ b'1'..=b'4', b'f' | b'i'] | [.., digit @ b'1'..=b'4', b'f' | b'i', b'v'] => {
            Some((digit - b'0') as usize)
        }
        _ => None,
    }
}

/// A declaration or assignment of literal numbers at `index`, which is the variable's name:
/// `light_pos[4] = { ... }`, `x = 0.5`, `light_ambient( 0.2, ... )` after a type,
/// `lightPos = glm::vec3(...)`, `v{ ... }`.
fn declaration_at(tokens: &[Token], index: usize) -> Option<(String, Vec<f64>)> {
    let name = &tokens[index];
    if name.kind != TokenKind::Identifier || code::is_keyword(&name.text) {
        return None;
    }
    let member =
        index > 0 && (tokens[index - 1].is_punct(b'.') || tokens[index - 1].is_punct(b'>'));
    if member {
        return None;
    }
    let mut next = index + 1;
    // `GLfloat light_pos[4] = ...` declares an array; `light_pos[0] = 1.0` (no type) sets one
    // element, which this does not follow.
    while tokens.get(next)?.is_punct(b'[') {
        if !type_before(tokens, index) {
            return None;
        }
        next = code::matching_close(tokens, next)? + 1;
    }
    let after = tokens.get(next)?;
    let (values, end) = if after.is_punct(b'=') && code::is_assignment(tokens, next) {
        value_at(tokens, next + 1)?
    } else if (after.is_punct(b'(') || after.is_punct(b'{')) && type_before(tokens, index) {
        let close = code::matching_close(tokens, next)?;
        let numbers = number_list(&tokens[next + 1..close])?;
        (constructed(&tokens[index - 1].text, numbers), close + 1)
    } else {
        return None;
    };
    let terminator = tokens.get(end)?;
    (terminator.is_punct(b';') || terminator.is_punct(b',')).then(|| (name.text.clone(), values))
}

/// Whether the token before a declared name is a type (`GLfloat`, `color4`, `glm::vec3`, `*`).
fn type_before(tokens: &[Token], index: usize) -> bool {
    let Some(previous) = index.checked_sub(1).map(|i| &tokens[i]) else { return false };
    (previous.kind == TokenKind::Identifier && !code::is_keyword(&previous.text))
        || previous.is_punct(b'*')
}

/// A value starting at `start`: `{ numbers }` (nested braces flattened), `Type(numbers)`,
/// `ns::Type(numbers)`, or one number. Returns the numbers and the index after the value.
fn value_at(tokens: &[Token], start: usize) -> Option<(Vec<f64>, usize)> {
    let first = tokens.get(start)?;
    if first.is_punct(b'{') {
        let close = code::matching_close(tokens, start)?;
        return Some((number_list(&tokens[start + 1..close])?, close + 1));
    }
    if first.kind == TokenKind::Identifier {
        let mut index = start;
        while tokens.get(index + 1).is_some_and(|t| t.is_punct(b':'))
            && tokens.get(index + 2).is_some_and(|t| t.is_punct(b':'))
            && tokens.get(index + 3).is_some_and(|t| t.kind == TokenKind::Identifier)
        {
            index += 3;
        }
        let open = index + 1;
        if !tokens.get(open)?.is_punct(b'(') {
            return None;
        }
        let close = code::matching_close(tokens, open)?;
        let numbers = number_list(&tokens[open + 1..close])?;
        return Some((constructed(&tokens[index].text, numbers), close + 1));
    }
    let end = (start..tokens.len())
        .find(|&index| tokens[index].is_punct(b';') || tokens[index].is_punct(b','))
        .unwrap_or(tokens.len());
    Some((vec![number_expression(&tokens[start..end])?], end))
}

/// The numbers a constructor with one argument makes, as GLSL and GLM define them:
/// `mat4(1.0)` is the identity (16 numbers, column-major), `vec3(0.5)` is three 0.5s. Other
/// calls keep their numbers as written.
fn constructed(type_name: &str, numbers: Vec<f64>) -> Vec<f64> {
    let [single] = numbers[..] else { return numbers };
    let size = type_name.chars().last().and_then(|last| last.to_digit(10)).unwrap_or(0) as usize;
    if !(2..=4).contains(&size) {
        return numbers;
    }
    if type_name.ends_with(&format!("mat{size}")) {
        return (0..size * size)
            .map(|index| if index % (size + 1) == 0 { single } else { 0.0 })
            .collect();
    }
    vec![single; size]
}

/// Comma-separated numbers, braces flattened: `1.0, 0.5f, -2` or `{1,0}, {0,1}`.
fn number_list(tokens: &[Token]) -> Option<Vec<f64>> {
    let mut numbers = Vec::new();
    let mut start = 0;
    for index in 0..=tokens.len() {
        if index == tokens.len() || tokens[index].is_punct(b',') {
            let item: Vec<&Token> = tokens[start..index]
                .iter()
                .filter(|token| !token.is_punct(b'{') && !token.is_punct(b'}'))
                .collect();
            if !item.is_empty() {
                let item: Vec<Token> = item.into_iter().cloned().collect();
                numbers.push(number_expression(&item)?);
            }
            start = index + 1;
        }
    }
    (!numbers.is_empty()).then_some(numbers)
}

/// One literal number with optional signs and casts: `1.0f`, `.5`, `-2`, `1e-3`,
/// `(GLfloat)0.5`, `+1`.
fn number_expression(tokens: &[Token]) -> Option<f64> {
    let mut sign = 1.0;
    let mut index = 0;
    loop {
        let token = tokens.get(index)?;
        if token.is_punct(b'-') {
            sign = -sign;
            index += 1;
        } else if token.is_punct(b'+') {
            index += 1;
        } else if token.is_punct(b'(')
            && tokens.get(index + 1).is_some_and(|t| t.kind == TokenKind::Identifier)
            && tokens.get(index + 2).is_some_and(|t| t.is_punct(b')'))
        {
            index += 3;
        } else {
            break;
        }
    }
    match &tokens[index..] {
        [number] if number.kind == TokenKind::Number => Some(sign * parse_number(&number.text)?),
        _ => None,
    }
}

/// A C number literal as f64: suffixes `f`, `l`, `u` dropped, hex and digit separators read.
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let text = text.replace('\'', "");
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        let digits = hex.trim_end_matches(['u', 'U', 'l', 'L']);
        return u64::from_str_radix(digits, 16).ok().map(|value| value as f64);
    }
    let digits = text.trim_end_matches(['f', 'F', 'l', 'L', 'u', 'U']);
    let number: f64 = digits.parse().ok()?;
    number.is_finite().then_some(number)
}

/// The variable a `glUniform*v` pointer argument points at: `light_pos`, `&light_pos[0]`,
/// `(GLfloat*)light_pos`, `glm::value_ptr(lightPos)`, `&shininess`, `lightPos.data()`.
fn pointer_target(tokens: &[Token]) -> Option<String> {
    let mut tokens = tokens;
    loop {
        match tokens {
            [ampersand, rest @ ..] if ampersand.is_punct(b'&') => tokens = rest,
            [open, type_name, star, close, rest @ ..]
                if open.is_punct(b'(')
                    && type_name.kind == TokenKind::Identifier
                    && star.is_punct(b'*')
                    && close.is_punct(b')') =>
            {
                tokens = rest
            }
            [open, rest @ .., close] if open.is_punct(b'(') && close.is_punct(b')') => {
                tokens = rest
            }
            _ => break,
        }
    }
    // `glm::value_ptr(x)` and `value_ptr(x)`.
    if let Some(open) = tokens.iter().position(|token| token.is_punct(b'('))
        && tokens[..open].last().is_some_and(|name| name.is_identifier("value_ptr"))
    {
        let close = code::matching_close(tokens, open)?;
        return pointer_target(&tokens[open + 1..close]);
    }
    let name = tokens.first().filter(|token| token.kind == TokenKind::Identifier)?;
    let rest = &tokens[1..];
    let plain = rest.is_empty()
        || matches!(rest, [open, zero, close] if open.is_punct(b'[') && zero.text == "0" && close.is_punct(b']'))
        || matches!(rest, [dot, data, open, close] if dot.is_punct(b'.') && data.is_identifier("data") && open.is_punct(b'(') && close.is_punct(b')'));
    plain.then(|| name.text.clone())
}

/// A lone variable name used as a value.
fn simple_name(tokens: &[Token]) -> Option<String> {
    match tokens {
        [name] if name.kind == TokenKind::Identifier => Some(name.text.clone()),
        _ => None,
    }
}
