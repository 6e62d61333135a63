//! Which code `#if`, `#ifdef` and friends switch off, and the `#define`s of one file.
//!
//! Students toggle between shaders with `#define SHADER_PHONG` and `#if defined(SHADER_PHONG)`;
//! the pair the program really uses is in the active branch. This evaluates conditions the
//! way the preprocessor does for the macros defined in the same file (an unknown macro is 0,
//! as in C), and marks every token and directive active or not. Function-like macros are not
//! expanded in conditions; such a condition counts as false.
//! Tests: the unit tests at the end of this file, and `tests/intake.rs`.

use std::collections::HashMap;

use super::lexer::{Lexed, Token, TokenKind};

/// A `#define` of one file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Define {
    /// The parameter names of a function-like macro; `None` for an object-like macro.
    pub parameters: Option<Vec<String>>,
    pub body: Vec<Token>,
}

/// Marks the active tokens and directives of `lexed` and returns the defines seen in active
/// code, last definition winning.
pub(crate) fn evaluate(lexed: &mut Lexed) -> HashMap<String, Define> {
    let mut defines: HashMap<String, Define> = HashMap::new();
    let mut stack: Vec<Group> = Vec::new();
    let mut active = true;
    let mut token_index = 0;
    for directive_index in 0..lexed.directives.len() {
        let next_token = lexed.directives[directive_index].next_token;
        for token in &mut lexed.tokens[token_index..next_token] {
            token.active = active;
        }
        token_index = next_token;

        let directive = &mut lexed.directives[directive_index];
        let name = directive.name.as_str();
        let is_conditional = matches!(
            name,
            "if" | "ifdef" | "ifndef" | "elif" | "elifdef" | "elifndef" | "else" | "endif"
        );
        directive.active = active || is_conditional;
        match name {
            "if" | "ifdef" | "ifndef" => {
                let condition = active && condition_holds(name, &directive.tokens, &defines);
                stack.push(Group { parent_active: active, taken: condition });
                active = active && condition;
            }
            "elif" | "elifdef" | "elifndef" => {
                if let Some(group) = stack.last_mut() {
                    let kind = match name {
                        "elifdef" => "ifdef",
                        "elifndef" => "ifndef",
                        _ => "if",
                    };
                    let condition = group.parent_active
                        && !group.taken
                        && condition_holds(kind, &directive.tokens, &defines);
                    group.taken |= condition;
                    active = condition;
                }
            }
            "else" => {
                if let Some(group) = stack.last_mut() {
                    active = group.parent_active && !group.taken;
                    group.taken = true;
                }
            }
            "endif" => {
                if let Some(group) = stack.pop() {
                    active = group.parent_active;
                }
            }
            "define" if active => {
                if let Some((name, define)) = parse_define(&directive.tokens) {
                    defines.insert(name, define);
                }
            }
            "undef" if active => {
                if let Some(token) = directive.tokens.first() {
                    defines.remove(&token.text);
                }
            }
            _ => {}
        }
    }
    for token in &mut lexed.tokens[token_index..] {
        token.active = active;
    }
    defines
}

struct Group {
    parent_active: bool,
    /// A branch of this `#if` chain was already taken.
    taken: bool,
}

/// `NAME body` or `NAME(a, b) body`: a function-like macro has its `(` right after the name.
fn parse_define(tokens: &[Token]) -> Option<(String, Define)> {
    let name = tokens.first().filter(|token| token.kind == TokenKind::Identifier)?;
    let mut rest = &tokens[1..];
    let mut parameters = None;
    if rest.first().is_some_and(|token| token.is_punct(b'(') && !token.space_before) {
        let close = rest.iter().position(|token| token.is_punct(b')'))?;
        parameters = Some(
            rest[1..close]
                .iter()
                .filter(|token| !token.is_punct(b','))
                .map(|token| token.text.clone())
                .collect(),
        );
        rest = &rest[close + 1..];
    }
    Some((name.text.clone(), Define { parameters, body: rest.to_vec() }))
}

fn condition_holds(kind: &str, tokens: &[Token], defines: &HashMap<String, Define>) -> bool {
    match kind {
        "ifdef" => tokens.first().is_some_and(|token| defines.contains_key(&token.text)),
        "ifndef" => tokens.first().is_some_and(|token| !defines.contains_key(&token.text)),
        _ => {
            let Some(items) = expression_items(tokens, defines, 0) else { return false };
            let mut parser = Parser { items: &items, position: 0, depth: 0 };
            match parser.conditional() {
                Some(value) if parser.position == items.len() => value != 0,
                _ => false,
            }
        }
    }
}

/// One item of a condition after `defined` and macros are replaced: a number or an operator.
#[derive(Debug, Clone, PartialEq)]
enum Item {
    Number(i64),
    Operator(&'static str),
}

const OPERATORS: [&str; 23] = [
    "||", "&&", "==", "!=", "<=", ">=", "<<", ">>", "|", "^", "&", "<", ">", "+", "-", "*", "/",
    "%", "!", "~", "?", ":", "(",
];

/// Turns the tokens of a condition into items; `None` for something it cannot evaluate.
fn expression_items(
    tokens: &[Token],
    defines: &HashMap<String, Define>,
    depth: u32,
) -> Option<Vec<Item>> {
    if depth > 8 {
        return None;
    }
    let mut items = Vec::new();
    let mut index = 0;
    while index < tokens.len() {
        let token = &tokens[index];
        match token.kind {
            TokenKind::Identifier if token.text == "defined" => {
                let (name, next) = match tokens.get(index + 1) {
                    Some(open) if open.is_punct(b'(') => {
                        let name = tokens.get(index + 2)?;
                        tokens.get(index + 3).filter(|close| close.is_punct(b')'))?;
                        (name, index + 4)
                    }
                    Some(name) => (name, index + 2),
                    None => return None,
                };
                items.push(Item::Number(i64::from(defines.contains_key(&name.text))));
                index = next;
                continue;
            }
            TokenKind::Identifier => match defines.get(&token.text) {
                Some(define) if define.parameters.is_none() => {
                    let mut expanded = expression_items(&define.body, defines, depth + 1)?;
                    if expanded.is_empty() {
                        return None;
                    }
                    items.push(Item::Operator("("));
                    items.append(&mut expanded);
                    items.push(Item::Operator(")"));
                    if items.len() > MAX_CONDITION_ITEMS {
                        return None;
                    }
                }
                Some(_) => return None,
                None => items.push(Item::Number(i64::from(token.text == "true"))),
            },
            TokenKind::Number => items.push(Item::Number(parse_integer(&token.text)?)),
            TokenKind::Punct => {
                let next = tokens
                    .get(index + 1)
                    .filter(|next| next.kind == TokenKind::Punct && !next.space_before);
                let pair = next.map(|next| format!("{}{}", token.text, next.text));
                if let Some(operator) =
                    pair.and_then(|pair| OPERATORS.iter().find(|op| **op == pair))
                {
                    items.push(Item::Operator(operator));
                    index += 2;
                    continue;
                }
                if token.text == ")" {
                    items.push(Item::Operator(")"));
                } else {
                    let operator = OPERATORS.iter().find(|op| **op == token.text)?;
                    items.push(Item::Operator(operator));
                }
            }
            TokenKind::String | TokenKind::Character => return None,
        }
        index += 1;
    }
    Some(items)
}

/// An integer literal of a condition: decimal, hex, octal, with `u`/`l` suffixes.
fn parse_integer(text: &str) -> Option<i64> {
    let digits = text.trim_end_matches(['u', 'U', 'l', 'L']).replace('\'', "");
    if let Some(hex) = digits.strip_prefix("0x").or_else(|| digits.strip_prefix("0X")) {
        return i64::from_str_radix(hex, 16).ok();
    }
    if digits.len() > 1 && digits.starts_with('0') {
        return i64::from_str_radix(&digits[1..], 8).ok();
    }
    digits.parse().ok()
}

/// The deepest the parser may recurse in a condition (a parenthesis is two levels, a prefix
/// operator or a `?:` one); a deeper condition counts as false, like any condition this cannot
/// evaluate. A line of thousands of `(` would otherwise overflow the stack, which aborts the
/// process.
const MAX_CONDITION_DEPTH: u32 = 256;

/// The most items a condition may expand to: a macro whose body names another macro twice,
/// eight deep, would otherwise grow without bound.
const MAX_CONDITION_ITEMS: usize = 4096;

/// A precedence-climbing parser over the items of one condition.
struct Parser<'a> {
    items: &'a [Item],
    position: usize,
    /// How many `conditional` and `unary` calls are under way.
    depth: u32,
}

impl Parser<'_> {
    /// Runs one level of the recursive descent, or gives up past [`MAX_CONDITION_DEPTH`].
    fn nested(&mut self, parse: impl FnOnce(&mut Self) -> Option<i64>) -> Option<i64> {
        if self.depth == MAX_CONDITION_DEPTH {
            return None;
        }
        self.depth += 1;
        let value = parse(self);
        self.depth -= 1;
        value
    }

    fn peek_operator(&self) -> Option<&'static str> {
        match self.items.get(self.position) {
            Some(Item::Operator(operator)) => Some(operator),
            _ => None,
        }
    }

    fn conditional(&mut self) -> Option<i64> {
        self.nested(Self::conditional_here)
    }

    fn conditional_here(&mut self) -> Option<i64> {
        let condition = self.binary(0)?;
        if self.peek_operator() == Some("?") {
            self.position += 1;
            let then = self.conditional()?;
            if self.peek_operator() != Some(":") {
                return None;
            }
            self.position += 1;
            let otherwise = self.conditional()?;
            return Some(if condition != 0 { then } else { otherwise });
        }
        Some(condition)
    }

    fn binary(&mut self, minimum_precedence: u8) -> Option<i64> {
        let mut left = self.unary()?;
        while let Some(operator) = self.peek_operator() {
            let Some(precedence) = precedence(operator) else { break };
            if precedence < minimum_precedence {
                break;
            }
            self.position += 1;
            let right = self.binary(precedence + 1)?;
            left = match operator {
                "||" => i64::from(left != 0 || right != 0),
                "&&" => i64::from(left != 0 && right != 0),
                "|" => left | right,
                "^" => left ^ right,
                "&" => left & right,
                "==" => i64::from(left == right),
                "!=" => i64::from(left != right),
                "<" => i64::from(left < right),
                ">" => i64::from(left > right),
                "<=" => i64::from(left <= right),
                ">=" => i64::from(left >= right),
                "<<" => left.wrapping_shl(right as u32),
                ">>" => left.wrapping_shr(right as u32),
                "+" => left.wrapping_add(right),
                "-" => left.wrapping_sub(right),
                "*" => left.wrapping_mul(right),
                "/" => left.checked_div(right)?,
                "%" => left.checked_rem(right)?,
                _ => return None,
            };
        }
        Some(left)
    }

    fn unary(&mut self) -> Option<i64> {
        self.nested(Self::unary_here)
    }

    fn unary_here(&mut self) -> Option<i64> {
        match self.items.get(self.position)? {
            Item::Number(value) => {
                self.position += 1;
                Some(*value)
            }
            Item::Operator("(") => {
                self.position += 1;
                let value = self.conditional()?;
                if self.peek_operator() != Some(")") {
                    return None;
                }
                self.position += 1;
                Some(value)
            }
            Item::Operator(operator @ ("!" | "-" | "+" | "~")) => {
                let operator = *operator;
                self.position += 1;
                let value = self.unary()?;
                Some(match operator {
                    "!" => i64::from(value == 0),
                    "-" => value.wrapping_neg(),
                    "~" => !value,
                    _ => value,
                })
            }
            Item::Operator(_) => None,
        }
    }
}

fn precedence(operator: &str) -> Option<u8> {
    Some(match operator {
        "||" => 1,
        "&&" => 2,
        "|" => 3,
        "^" => 4,
        "&" => 5,
        "==" | "!=" => 6,
        "<" | ">" | "<=" | ">=" => 7,
        "<<" | ">>" => 8,
        "+" | "-" => 9,
        "*" | "/" | "%" => 10,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::super::lexer::lex;
    use super::*;

    fn active_identifiers(text: &str) -> Vec<String> {
        let mut lexed = lex(text);
        evaluate(&mut lexed);
        lexed.tokens.iter().filter(|token| token.active).map(|token| token.text.clone()).collect()
    }

    #[test]
    fn branches_follow_defines() {
        let text = "#define PHONG\n#if defined(GOURAUD)\ng\n#elif defined(PHONG) && !defined(X)\np\n#else\ne\n#endif\nafter";
        assert_eq!(active_identifiers(text), ["p", "after"]);
        assert_eq!(active_identifiers("#if 0\na\n#if 1\nb\n#endif\n#else\nc\n#endif"), ["c"]);
        assert_eq!(active_identifiers("#define V 2\n#if V >= 2 && (1 ? 1 : 0)\na\n#endif"), ["a"]);
        assert_eq!(
            active_identifiers("#ifndef GUARD\n#define GUARD\nx\n#endif\n#ifdef GUARD\ny\n#endif"),
            ["x", "y"]
        );
        assert_eq!(active_identifiers("#if F(1)\na\n#endif\n#if 1/0\nb\n#endif\n#endif\nc"), ["c"]);
    }

    #[test]
    fn conditions_too_deep_or_too_large_count_as_false() {
        let deep = format!("#if {}1{}\na\n#endif\nb", "(".repeat(100_000), ")".repeat(100_000));
        assert_eq!(active_identifiers(&deep), ["b"]);
        assert_eq!(
            active_identifiers(&format!("#if {}1\na\n#endif\nb", "!".repeat(100_000))),
            ["b"]
        );
        let fine = format!("#if {}1{}\na\n#endif", "(".repeat(100), ")".repeat(100));
        assert_eq!(active_identifiers(&fine), ["a"]);
        // Each macro names the one before it 40 times: 40^8 items if expanded in full.
        let mut text = format!("#define A0 {}1\n", "1+".repeat(40));
        for level in 1..9 {
            let _ = std::fmt::Write::write_fmt(
                &mut text,
                format_args!("#define A{level} {}0\n", format!("A{}+", level - 1).repeat(40)),
            );
        }
        text.push_str("#if A8\na\n#endif\nb");
        assert_eq!(active_identifiers(&text), ["b"]);
    }

    #[test]
    fn defines_in_switched_off_code_do_not_count() {
        let mut lexed = lex("#if 0\n#define A 1\n#endif\n#define S(x) #x\n#define F \"a.vert\"");
        let defines = evaluate(&mut lexed);
        assert!(!defines.contains_key("A"));
        assert_eq!(defines["S"].parameters.as_deref(), Some(&["x".to_owned()][..]));
        assert_eq!(defines["F"].body[0].string.as_ref().unwrap().text, "a.vert");
    }
}
