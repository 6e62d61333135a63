//! How deeply a shader nests and how many globals it declares, bounded before naga sees it.
//!
//! naga's GLSL front end is a recursive-descent parser, and its preprocessor evaluates `#if`
//! the same way: every bracket, every prefix operator, every `if` without braces and every
//! term of an operator chain is another call on the stack (lowering recurses over the same
//! tree again). A shader nested a few thousand deep (`((((...`, `{{{{...`, `!!!!...`) overflows
//! a thread's stack, and Rust aborts the whole process on a stack overflow: no `catch_unwind`
//! can turn it into an error. So [`check`] estimates that recursion from the tokens, as
//! [`Depth`] describes, and a shader past [`MAX_DEPTH`] is reported instead of compiled.
//!
//! naga also takes time quadratic in the number of global declarations: every constant
//! expression it parses (a `layout(location = N)`, which the rewrite gives each varying, an
//! array size, a `const` initializer) starts a context that copies every global declared so
//! far. One line of `varying vec3 a, x, x, x, ...` 16 000 names long (a fuzz case) took 24 s
//! of a release build. So [`check_globals`] reports a shader past [`MAX_GLOBALS`].
//!
//! naga lays out every struct and block member in `u32` bytes, unchecked: an array of two
//! billion `mat4`s (`mat4 m[2000000000];`, a fuzz case) overflows that multiplication, which
//! panics in a debug build and wraps in a release one. So [`check_array_sizes`] reports an
//! array written with more than [`MAX_ARRAY_ELEMENTS`] elements.
//!
//! Tests: unit tests below; `tests/fuzz.rs` feeds it mutated real shaders.

use std::ops::Range;

use super::scan::{Token, TokenKind, tokenize};

/// The deepest a shader may nest. Measured with a debug build of shadegrade (naga at
/// opt-level 2) on a 2 MiB thread, Rust's default for a spawned thread and the smallest stack
/// shadegrade compiles on: naga needs at most about 2 KiB of stack per unit (`{` blocks, the
/// most costly), and overflowed at 1078 nested blocks, 623 nested calls, 1317 parentheses,
/// 1451 `!`. At 256 it needs about 0.5 MiB, a quarter of that stack. Real shaders stay far
/// below: the deepest of the 173 shaders of the corpus, the example class and the test data
/// reaches 58 (a fragment shader with an `else if` chain of eight).
pub const MAX_DEPTH: u32 = 256;

/// A place where the shader nests past [`MAX_DEPTH`], and what to tell the student.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TooDeep {
    /// The token (in the checked text) where the depth first passes the limit.
    pub range: Range<usize>,
    pub message: String,
}

/// The recursion a parser spends on the tokens so far: each token of a run (an operand, an
/// operator, `if`, `?`) costs one, an opening bracket starts a level that costs one more than
/// the run around it, a closing `)` or `]` returns to the run around it as one operand, and
/// `,`, `;` and a closing `}` start a new item of the level they are in, since a parser reads
/// the items of a list and the statements of a block in a loop. An `else` continues the
/// statement before it (an `else if` chain is one recursion deeper per `else`). Characters that
/// are not GLSL cost nothing. Multi-character operators come as several tokens from
/// [`tokenize`], which only over-counts.
#[derive(Debug, Default)]
struct Depth {
    /// The run's cost where each open bracket opened.
    open: Vec<u32>,
    run: u32,
    /// The cost of the statement the last `;` or `}` ended, for an `else` after it.
    ended: Option<u32>,
}

impl Depth {
    /// Adds a token (`word` is its text); returns the cost after it.
    fn feed(&mut self, kind: TokenKind, word: &str) -> u32 {
        let ended = self.ended.take();
        match kind {
            TokenKind::Punct(b'(' | b'[' | b'{') => {
                self.open.push(self.run);
                self.run += 1;
            }
            TokenKind::Punct(b')' | b']') => self.run = self.open.pop().unwrap_or(0) + 1,
            TokenKind::Punct(b'}') => {
                self.ended = Some(self.open.pop().unwrap_or(0) + 1);
                self.run = self.base();
            }
            TokenKind::Punct(b';') => {
                self.ended = Some(self.run);
                self.run = self.base();
            }
            TokenKind::Punct(b',') => self.run = self.base(),
            // Not GLSL: naga's lexer reports them and its parser never sees them.
            TokenKind::Punct(b'\\' | b'@' | b'$' | b'`' | b'"' | b'\'') => {}
            TokenKind::Identifier if word == "else" => self.run = ended.unwrap_or(self.run) + 1,
            _ => self.run += 1,
        }
        self.run
    }

    /// The cost of a new item at the current level.
    fn base(&self) -> u32 {
        self.open.last().map_or(0, |&outer| outer + 1)
    }
}

/// Checks a shader's tokens (from [`tokenize`] of `text`), and the conditions of its `#if`
/// and `#elif` lines, which naga's preprocessor parses the same way.
pub fn check(text: &str, tokens: &[Token]) -> Option<TooDeep> {
    measure(text, tokens, MAX_DEPTH).err()
}

/// The deepest cost anywhere in a shader, as [`check`] counts it (for tests that show how far
/// real shaders are from the limit).
pub fn deepest(text: &str, tokens: &[Token]) -> u32 {
    measure(text, tokens, u32::MAX).unwrap_or(u32::MAX)
}

/// The deepest cost, or the first token past `limit`.
fn measure(text: &str, tokens: &[Token], limit: u32) -> Result<u32, TooDeep> {
    let mut deepest = 0;
    let mut code = Depth::default();
    for token in tokens {
        if token.kind == TokenKind::Directive {
            if let Some(condition) = condition_of(text, token.range.clone()) {
                let mut depth = Depth::default();
                let condition_text = &text[condition.clone()];
                for token in tokenize(condition_text) {
                    let cost = depth.feed(token.kind, &condition_text[token.range.clone()]);
                    if cost > limit {
                        let start = condition.start + token.range.start;
                        return Err(too_deep(start..condition.start + token.range.end));
                    }
                    deepest = deepest.max(cost);
                }
            }
            continue;
        }
        let cost = code.feed(token.kind, &text[token.range.clone()]);
        if cost > limit {
            return Err(too_deep(token.range.clone()));
        }
        deepest = deepest.max(cost);
    }
    Ok(deepest)
}

/// The condition of an `#if` or `#elif` directive.
fn condition_of(text: &str, directive: Range<usize>) -> Option<Range<usize>> {
    let line = &text[directive.clone()];
    let after_hash = line.strip_prefix('#')?;
    let keyword_start = after_hash.len() - after_hash.trim_start().len() + 1;
    let keyword_length =
        line[keyword_start..].bytes().take_while(|byte| byte.is_ascii_alphabetic()).count();
    let keyword = &line[keyword_start..keyword_start + keyword_length];
    matches!(keyword, "if" | "elif")
        .then(|| directive.start + keyword_start + keyword_length..directive.end)
}

/// The most global declarators a shader may have (each name of `uniform vec3 a, b;` is one).
/// Measured with a release build, one line of varyings: 510 names take 0.06 s, 1020 take
/// 0.22 s, 16 000 take 24 s. Real shaders stay far below: the most among the shaders of the
/// corpus, the example class and the test data is 37 (a corpus vertex shader).
pub const MAX_GLOBALS: usize = 512;

/// Counts the declarators at global scope (each `,` and `;` outside every bracket); the first
/// past [`MAX_GLOBALS`] is reported.
pub fn check_globals(text: &str, tokens: &[Token]) -> Option<TooDeep> {
    let (mut braces, mut brackets, mut count) = (0usize, 0usize, 0usize);
    for token in tokens {
        match (token.kind, &text[token.range.clone()]) {
            (TokenKind::Punct(b'{'), _) => braces += 1,
            (TokenKind::Punct(b'}'), _) => braces = braces.saturating_sub(1),
            (TokenKind::Punct(b'(' | b'['), _) => brackets += 1,
            (TokenKind::Punct(b')' | b']'), _) => brackets = brackets.saturating_sub(1),
            (TokenKind::Punct(b',' | b';'), _) if braces == 0 && brackets == 0 => {
                count += 1;
                if count > MAX_GLOBALS {
                    return Some(TooDeep {
                        range: token.range.clone(),
                        message: format!(
                            "this shader declares more than {MAX_GLOBALS} global names; the \
                             compiler's time grows with the square of that number, so it is \
                             not compiled (a real shader needs a few dozen)"
                        ),
                    });
                }
            }
            _ => {}
        }
    }
    None
}

/// The most elements an array that naga lays out or unrolls may have (a struct's or a block's
/// member, a loose uniform, which the rewrite puts in a block, a stage's input or output,
/// which naga's entry point copies element by element: `in vec3[2000000000] aPos;`, a fuzz
/// case, took gigabytes), over all its dimensions (`float a[N][M]` has N * M). A uniform
/// block holds 64 KiB (the limit both backends keep), at least 16 bytes an element in std140,
/// so a uniform array holds at most 4096, and a stage has a few dozen locations; this bound
/// keeps naga's layout (at most 64 bytes an element, a `mat4`, times this, times a few levels
/// of structs) far from `u32`'s end. Among the shader files of the corpus, the example class and the test
/// data, the largest array size written is 3, but for the test of a uniform block too large
/// (`uniform vec4 unused_table[20000];`), which the 64 KiB check reports after naga. Local
/// arrays are not laid out, and not bounded here.
pub const MAX_ARRAY_ELEMENTS: u64 = 1 << 16;

/// Finds a size written as a number (`[2000000000]`, `[0x7fffffff]`, `[10u]`) of an array
/// naga lays out that, alone or times the sizes just before it (`[1000][1000]`), passes
/// [`MAX_ARRAY_ELEMENTS`]: inside the braces of a struct or block at global scope, or in a
/// global declaration with `uniform`, `in`, `out`, `attribute` or `varying` (not a function's
/// parameter). A size written as a constant's name or an expression is left to naga.
pub fn check_array_sizes(text: &str, tokens: &[Token]) -> Option<TooDeep> {
    let punct = |index: usize, c: u8| {
        tokens.get(index).is_some_and(|token| token.kind == TokenKind::Punct(c))
    };
    let (mut braces, mut parentheses) = (0usize, 0usize);
    // Whether the global braces open now are a struct's or a block's (not a function's body).
    let mut in_members = false;
    // Whether the global statement so far has said `uniform`, `in`, `out` and the like.
    let mut uniform = false;
    let mut elements: u64 = 1;
    for (index, token) in tokens.iter().enumerate() {
        match token.kind {
            TokenKind::Punct(b'{') => {
                if braces == 0 {
                    in_members = index == 0 || !punct(index - 1, b')');
                }
                braces += 1;
            }
            TokenKind::Punct(b'}') => {
                braces = braces.saturating_sub(1);
                if braces == 0 {
                    in_members = false;
                    uniform = false;
                }
            }
            TokenKind::Punct(b'(') => parentheses += 1,
            TokenKind::Punct(b')') => parentheses = parentheses.saturating_sub(1),
            TokenKind::Punct(b';') if braces == 0 => uniform = false,
            TokenKind::Identifier
                if braces == 0
                    && parentheses == 0
                    && matches!(
                        &text[token.range.clone()],
                        "uniform" | "in" | "out" | "attribute" | "varying"
                    ) =>
            {
                uniform = true;
            }
            _ => {}
        }
        let laid_out = if braces == 0 { uniform } else { in_members };
        if !laid_out || !punct(index, b'[') {
            continue;
        }
        // A dimension right after another one multiplies it; any other starts afresh.
        if index == 0 || !punct(index - 1, b']') {
            elements = 1;
        }
        let size = tokens.get(index + 1).filter(|token| token.kind == TokenKind::Number);
        let Some(size) = size.filter(|_| punct(index + 2, b']')) else {
            elements = 1;
            continue;
        };
        let written = &text[size.range.clone()];
        let digits = written.trim_end_matches(['u', 'U']);
        let value = if let Some(hex) = digits.strip_prefix("0x").or(digits.strip_prefix("0X")) {
            u64::from_str_radix(hex, 16)
        } else if digits.len() > 1 && digits.starts_with('0') {
            u64::from_str_radix(&digits[1..], 8)
        } else {
            digits.parse()
        };
        // Digits past u64 are too many elements too.
        elements = elements.saturating_mul(value.unwrap_or(u64::MAX));
        if elements > MAX_ARRAY_ELEMENTS {
            return Some(TooDeep {
                range: size.range.clone(),
                message: format!(
                    "a uniform, input, output, struct or block member array of more than \
                     {MAX_ARRAY_ELEMENTS} elements is more than shadegrade compiles: the \
                     compiler would lay it out or copy it element by element (a uniform \
                     block holds 64 KiB, 4096 vec4s; a stage has a few dozen locations)"
                ),
            });
        }
    }
    None
}

fn too_deep(range: Range<usize>) -> TooDeep {
    TooDeep {
        range,
        message: format!(
            "this code is nested too deeply to compile: more than {MAX_DEPTH} levels of \
             brackets, blocks, operators or `if`s reach here, which would overflow the \
             compiler's stack (split it into smaller expressions or functions)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn depth_of(text: &str) -> u32 {
        let mut depth = Depth::default();
        let tokens = tokenize(text);
        tokens
            .iter()
            .map(|token| depth.feed(token.kind, &text[token.range.clone()]))
            .max()
            .unwrap_or(0)
    }

    fn checked(text: &str) -> Option<TooDeep> {
        check(text, &tokenize(text))
    }

    #[test]
    fn a_statement_costs_its_run_and_brackets_add_levels() {
        assert_eq!(depth_of("a = b;"), 3);
        // `c = max(a, b);`: c, =, max, then the call's level: one more than the run (4),
        // and each argument starts again from there.
        assert_eq!(depth_of("c = max(a, b);"), 5);
        // Statements and functions one after the other do not add up.
        assert_eq!(depth_of("{ x; } { y; }"), 2);
        assert_eq!(depth_of("void f() { x; } void g() { y; }"), 5);
        assert_eq!(depth_of(&format!("{}1{}", "(".repeat(10), ")".repeat(10))), 11);
        // Operands after a closed bracket continue the run around it.
        assert_eq!(depth_of("(a) + (b) + (c)"), 6);
        // An `else` continues its `if`: `else if` chains nest.
        assert_eq!(depth_of("if (a) x; else y;"), 5);
        assert_eq!(depth_of("if (a) { x; } else if (b) { y; } else { z; }"), 10);
    }

    #[test]
    fn deep_nesting_is_reported_where_it_passes_the_limit() {
        let limit = MAX_DEPTH as usize;
        let fine =
            format!("void main() {{ float x = {}1.0{}; }}", "(".repeat(200), ")".repeat(200));
        assert_eq!(checked(&fine), None);
        for deep in [
            format!("void main() {{ float x = {}1.0{}; }}", "(".repeat(limit), ")".repeat(limit)),
            format!("void main() {{ {}{} }}", "{".repeat(limit), "}".repeat(limit)),
            format!("void main() {{ bool b = {}true; }}", "!".repeat(limit)),
            format!("void main() {{ float x = {}1.0; }}", "1.0 + ".repeat(limit)),
            format!("void main() {{ {}return; }}", "if (true) ".repeat(limit)),
            format!("void main() {{ if (a) {{}} {}", "else if (a) {} ".repeat(limit)),
        ] {
            let found = checked(&deep).unwrap_or_else(|| panic!("not reported: {deep:.60}"));
            assert!(found.range.start > 12 && found.message.contains("nested too deeply"));
        }
    }

    #[test]
    fn a_shader_with_too_many_globals_is_reported_at_the_first_past_the_limit() {
        let names = |count: usize| vec!["x"; count].join(", ");
        let fine = format!(
            "varying vec3 {};\nvoid f(float a, float b) {{ float c, d; }}\n",
            names(MAX_GLOBALS)
        );
        assert_eq!(check_globals(&fine, &tokenize(&fine)), None);
        let many = format!("varying vec3 {};\n", names(MAX_GLOBALS + 1));
        let found = check_globals(&many, &tokenize(&many)).expect("reported");
        assert_eq!(&many[found.range.clone()], ";");
        assert!(found.message.contains("more than 512 global names"));
    }

    #[test]
    fn a_laid_out_array_past_the_limit_is_reported_at_its_size() {
        let found = |text: &str| {
            check_array_sizes(text, &tokenize(text)).map(|found| text[found.range].to_owned())
        };
        assert_eq!(found("uniform vec4 lights[8];\nstruct L { float t[100][3]; };"), None);
        assert_eq!(found("uniform float a[65536]; uniform B { float b[256][256]; };"), None);
        assert_eq!(found("uniform B { mat4 m[2000000000]; };"), Some("2000000000".into()));
        assert_eq!(found("uniform vec4 a, b[0x10001];"), Some("0x10001".into()));
        assert_eq!(found("struct S { float a[65537u]; };"), Some("65537u".into()));
        assert_eq!(found("out V { float a[1000][1000]; } v;"), Some("1000".into()));
        assert_eq!(
            found("uniform float a[99999999999999999999999];"),
            Some("99999999999999999999999".into())
        );
        assert_eq!(found("layout(location = 0) in vec3[2000000000] p;"), Some("2000000000".into()));
        assert_eq!(found("varying float d[100000];"), Some("100000".into()));
        // Local arrays, private globals and parameters are neither laid out nor copied; an
        // index is not a size; sizes that are names or expressions are naga's to check.
        assert_eq!(found("void main() { float big[200000000]; x = v[70000]; }"), None);
        assert_eq!(found("uniform float u;\nfloat g[70000];\nvoid f(in float p[70000]) {}"), None);
        assert_eq!(found("uniform float a[N]; uniform float b[2 * 40000];"), None);
    }

    #[test]
    fn conditions_of_if_lines_count_too() {
        let deep = format!("#version 450\n#if {}1{}\n#endif\n", "(".repeat(300), ")".repeat(300));
        let found = checked(&deep).expect("reported");
        assert_eq!(&deep[found.range], "(");
        let fine = format!("#if defined(X) && (X > 1)\n#elif {}1\n#endif\n", "(".repeat(200));
        assert_eq!(checked(&fine), None);
    }
}
