//! Markdown for places that render it (Gradescope's `md` output, GitHub's job summary): text
//! that came from a student (file names, identifiers, diagnostics quoting their source) must
//! show as written and never become a link, an image, raw HTML or a heading.
//!
//! Tests: the unit tests below, and `tests/report.rs` (Gradescope).

/// `text` as Markdown that shows it as written. Our messages quote code in backticks; a
/// backtick pair stays a code span (CommonMark shows a code span's content literally), and
/// outside one every character that can start inline markup (emphasis, links, images, raw
/// HTML, entities, tables, strikethrough) is backslash-escaped, and so is whatever would make
/// a line a heading, a list item, a quote or a rule. With an odd number of backticks the spans
/// cannot be told apart, so every backtick is escaped too. Line breaks are kept.
pub fn escape(text: &str) -> String {
    const INLINE: &str = "\\`*_[]<>|~&";
    let spans_balanced = text.matches('`').count().is_multiple_of(2);
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    let mut in_code = false;
    for (number, line) in text.split('\n').enumerate() {
        if number > 0 {
            // A hard line break (trailing spaces would be lost to trimming; a backslash is not).
            out.push_str(if in_code { " " } else { "\\\n" });
        }
        let indent = line.len() - line.trim_start().len();
        out.push_str(&line[..indent]);
        let line = &line[indent..];
        // A line that would open a block: `#`, `>`, `+`, `-`, `=` or `1.` / `1)` first.
        let digits = line.bytes().take_while(u8::is_ascii_digit).count();
        let block = match line.as_bytes().get(digits) {
            Some(b'.' | b')') if digits > 0 && !in_code => Some(digits),
            Some(b'#' | b'>' | b'+' | b'-' | b'=') if digits == 0 && !in_code => Some(0),
            _ => None,
        };
        for (at, character) in line.char_indices() {
            if character == '`' && spans_balanced {
                in_code = !in_code;
                out.push('`');
            } else if !in_code && (INLINE.contains(character) || block == Some(at)) {
                out.push('\\');
                out.push(character);
            } else {
                out.push(character);
            }
        }
    }
    out
}

/// `text` as a fenced code block, fenced by more backticks than any run inside it.
pub fn code_block(text: &str) -> String {
    let longest = text.split(|character| character != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest.max(2) + 1);
    format!("{fence}text\n{}\n{fence}\n", text.trim_end())
}

/// A table cell: one line, as [`escape`] makes it, with every `|` escaped so that it stays one
/// cell (a GFM table splits its row at a `|` inside a code span too, unless escaped).
pub fn cell(text: &str) -> String {
    let escaped = escape(&text.split_whitespace().collect::<Vec<_>>().join(" "));
    let mut out = String::with_capacity(escaped.len());
    let mut previous = ' ';
    for character in escaped.chars() {
        if character == '|' && previous != '\\' {
            out.push('\\');
        }
        out.push(character);
        previous = character;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_text_cannot_become_markup() {
        assert_eq!(escape("[x](http://e) <b> &lt;"), "\\[x\\](http://e) \\<b\\> \\&lt;");
        assert_eq!(escape("# a_b *c*"), "\\# a\\_b \\*c\\*");
        assert_eq!(escape("1. one\n  - two\n3) x = 2.5"), "1\\. one\\\n  \\- two\\\n3\\) x = 2.5");
        // Code spans stay spans, their content untouched; an odd backtick is escaped.
        assert_eq!(escape("your `u_light[0]` is"), "your `u_light[0]` is");
        assert_eq!(escape("a ` b_c"), "a \\` b\\_c");
        assert_eq!(escape("one\ntwo"), "one\\\ntwo");
        assert_eq!(cell("a | `b|c`\n d"), "a \\| `b\\|c` d");
    }

    #[test]
    fn a_code_block_outfences_its_content() {
        assert_eq!(code_block("x"), "```text\nx\n```\n");
        assert_eq!(code_block("a ```` b"), "`````text\na ```` b\n`````\n");
    }
}
