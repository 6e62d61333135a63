//! Rendered diagnostics of whole submissions (shaders embedded in C, raw strings, continued
//! literals, files opened by the program), as the student sees them: insta snapshots of
//! `diag::render`, plus the positions that must hold whatever the snapshots say.

use std::path::{Path, PathBuf};

use shadegrade::{diag, glsl, intake};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/diagnostics").join(name)
}

/// Every diagnostic of a submission's chosen pair, rendered, with paths made relative.
fn rendered(path: &Path) -> (Vec<diag::Diagnostic>, String) {
    let submission = intake::load(path).expect("test data is readable");
    let pair = intake::pick_pair(&submission, None, None).expect("a vertex and a fragment shader");
    let program = glsl::compile_program(&submission, pair.vertex, pair.fragment);
    let text = diag::render(&program.diagnostics, &submission.files, false);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/diagnostics");
    (program.diagnostics, text.replace(&format!("{}/", root.display()), ""))
}

#[test]
fn every_submission_renders_its_diagnostics_as_the_snapshot_says() {
    insta::glob!("data/diagnostics/*", |path| {
        let (_, text) = rendered(path);
        insta::assert_snapshot!(text);
    });
}

#[test]
fn a_missing_semicolon_in_a_c_literal_is_at_the_c_files_line_and_column() {
    let (diagnostics, _) = rendered(&data("missing_semicolon.c"));
    let error = diagnostics.iter().find(|d| d.is_error()).expect("an error");
    assert!(error.file.as_ref().unwrap().ends_with("missing_semicolon.c"));
    // naga sees the missing `;` at the next token, `vColor` on line 10, column 10 of the .c file
    // (inside the literal `"    vColor = ...`), as every GLSL compiler does.
    assert_eq!((error.line, error.column), (10, 10), "{error:?}");
}

#[test]
fn positions_inside_one_literal_with_escapes_count_the_c_columns() {
    let (diagnostics, _) = rendered(&data("escapes_on_one_line.c"));
    let error = diagnostics.iter().find(|d| d.is_error()).expect("an error");
    // `vColor = aPosition;` assigns a vec4 to a vec3, on line 2 of the .c file.
    let line = std::fs::read_to_string(data("escapes_on_one_line.c"))
        .unwrap()
        .lines()
        .nth(1)
        .unwrap()
        .to_owned();
    let column = line.find("aPosition;\\n  gl_Position").unwrap() + 1;
    assert_eq!((error.line, error.column as usize), (2, column), "{error:?}");
}

#[test]
fn errors_in_files_the_program_opens_point_into_those_files() {
    let (diagnostics, _) = rendered(&data("fopen_files"));
    let link = diagnostics.iter().find(|d| d.message.contains("link error")).expect("a link error");
    assert!(link.file.as_ref().unwrap().ends_with("phong.frag"), "{link:?}");
    assert_eq!(link.line, 2);
}

#[test]
fn raw_strings_and_continued_literals_map_back_exactly() {
    let (diagnostics, _) = rendered(&data("raw_string.cpp"));
    let error = diagnostics.iter().find(|d| d.is_error()).expect("an error");
    assert_eq!((error.line, error.column), (8, 13), "{error:?}");
    let (diagnostics, _) = rendered(&data("continuation.c"));
    let error =
        diagnostics.iter().find(|d| d.message.contains("gl_LightSource")).expect("an error");
    assert_eq!((error.line, error.column), (6, 28), "{error:?}");
}

/// A submission of one file made in memory, and every diagnostic of compiling each shader.
fn compiled_alone(name: &str, text: &str) -> (intake::Submission, Vec<diag::Diagnostic>) {
    let root = Path::new("memory");
    let file = shadegrade::source::SourceFile::from_text(root.join(name), text);
    let submission = intake::from_files(root, vec![file]);
    let diagnostics = (0..submission.shaders.len())
        .flat_map(|shader| glsl::compile_shader(&submission, shader).1)
        .collect();
    (submission, diagnostics)
}

/// Found by the fuzz test: naga's errors in code the rewrite appends after the student's last
/// byte (here after a `main` that never closes) pointed one byte past the end of the file.
#[test]
fn an_unterminated_main_is_reported_inside_the_file() {
    let text = "#version 330 core\nout vec4 color;\nvoid main() {\n    color = vec4(1.0);\n";
    let (_, diagnostics) = compiled_alone("open.frag", text);
    assert!(diagnostics.iter().any(diag::Diagnostic::is_error), "{diagnostics:?}");
    for diagnostic in &diagnostics {
        let range = diagnostic.range.clone().expect("a place in the file");
        assert!(range.start <= range.end && range.end <= text.len(), "{diagnostic:?}");
    }
}

/// Found by the fuzz test: naga reports each character it cannot read as an error, and each
/// was rendered with its whole line. A line of 262 144 backslashes was 87 000 errors and,
/// rendered, over 10 GB; now the first twenty are shown and a note counts the rest, and a line
/// too long to show is named by its position. (naga gives these errors no position, so they
/// are at line 1, the long line here.)
#[test]
fn a_line_of_stray_characters_is_twenty_errors_and_a_note_rendered_without_the_line() {
    let text = format!(
        "{}\nout vec4 color;\nvoid main() {{ color = vec4(1.0); }}\n",
        "\\".repeat(100_000)
    );
    let (submission, diagnostics) = compiled_alone("stray.frag", &text);
    let errors = diagnostics.iter().filter(|d| d.is_error()).count();
    assert!((1..=20).contains(&errors), "{errors} errors");
    assert!(diagnostics.iter().any(|d| d.message.contains("more errors")), "{diagnostics:?}");
    let rendered = diag::render(&diagnostics, &submission.files, false);
    assert!(rendered.len() < 20_000, "{} bytes rendered", rendered.len());
    assert!(rendered.contains("stray.frag:1:1 (a line too long to show)"), "{rendered:.2000}");
}
