//! The GLSL rewrite and naga compile, one pair of shader files per dialect under
//! `tests/data/glsl/`: each pair's reflection and rendered diagnostics are an insta snapshot,
//! and the tests below assert what must hold whatever the snapshots say.

use std::path::Path;

use shadegrade::glsl::{self, Program};
use shadegrade::intake::{ShaderSource, Stage, Submission};
use shadegrade::source::SourceFile;

/// A submission made of shader files given directly, with the identity source map.
pub fn submission_of(paths: &[&Path]) -> Submission {
    let mut submission = Submission::default();
    for (index, path) in paths.iter().enumerate() {
        let file = SourceFile::read(path).expect("test data is readable");
        let stage = if path.extension().is_some_and(|ext| ext == "vert") {
            Stage::Vertex
        } else {
            Stage::Fragment
        };
        submission.shaders.push(ShaderSource {
            stage,
            name: path.file_name().unwrap().to_string_lossy().into_owned(),
            text: file.text.clone(),
            file: index,
            map: (0..file.text.len() as u32).collect(),
            stage_reason: "test".into(),
        });
        submission.files.push(file);
    }
    submission
}

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/glsl").join(name)
}

fn compile_pair(name: &str) -> (Submission, Program) {
    let vertex = data(&format!("{name}.vert"));
    let fragment = data(&format!("{name}.frag"));
    let submission = submission_of(&[&vertex, &fragment]);
    let program = glsl::compile_program(&submission, 0, 1);
    (submission, program)
}

/// Reflection and diagnostics of a pair, as text, with paths relative to the data folder.
fn report(submission: &Submission, program: &Program) -> String {
    let mut out = String::new();
    for stage in [&program.vertex, &program.fragment] {
        out.push_str(&format!(
            "{}: compiled {}\n",
            glsl::stage_word(stage.stage),
            stage.compiled()
        ));
        for uniform in &stage.uniforms {
            out.push_str(&format!(
                "  uniform {} {} binding {} offset {} size {}{}\n",
                uniform.glsl_type,
                uniform.name,
                uniform.binding,
                uniform.offset,
                uniform.size,
                uniform.initializer.as_ref().map_or(String::new(), |value| format!(" = {value}"))
            ));
        }
        for attribute in &stage.adapted.attributes {
            out.push_str(&format!(
                "  attribute {} {} location {}\n",
                attribute.glsl_type, attribute.name, attribute.location
            ));
        }
        for varying in &stage.adapted.varyings {
            out.push_str(&format!(
                "  varying {} {} location {}\n",
                varying.glsl_type, varying.name, varying.location
            ));
        }
    }
    let rendered = shadegrade::diag::render(&program.diagnostics, &submission.files, false);
    out.push_str(&rendered.replace(&format!("{}/", data("").parent().unwrap().display()), ""));
    out
}

#[test]
fn every_dialect_pair_matches_its_snapshot() {
    insta::glob!("data/glsl/*.vert", |path| {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let (submission, program) = compile_pair(&name);
        insta::assert_snapshot!(name.clone(), report(&submission, &program));
    });
}

#[test]
fn correct_shaders_of_every_dialect_compile_without_errors() {
    for name in [
        "seed_ambient",
        "seed_diffuse",
        "legacy110",
        "compat120",
        "core330",
        "es300",
        "layouts",
        "fragdata",
    ] {
        let (submission, program) = compile_pair(name);
        let errors: Vec<_> = program.diagnostics.iter().filter(|d| d.is_error()).collect();
        assert!(program.linked(), "{name} did not link: {}", report(&submission, &program));
        assert!(errors.is_empty(), "{name}: {errors:?}");
    }
}

#[test]
fn the_rewrite_keeps_every_line_in_place() {
    for name in [
        "seed_diffuse",
        "legacy110",
        "compat120",
        "core330",
        "layouts",
        "err_semicolon",
        "short_circuit",
    ] {
        for extension in ["vert", "frag"] {
            let path = data(&format!("{name}.{extension}"));
            let submission = submission_of(&[&path]);
            let (stage, _) = glsl::compile_shader(&submission, 0);
            let original = &submission.shaders[0].text;
            let adapted = &stage.adapted.text;
            let original_lines = original.lines().count();
            // The student's lines come first, unmoved; only the new `main` follows them.
            assert_eq!(
                adapted.lines().count(),
                original_lines + 1,
                "{name}.{extension}:\n{adapted}"
            );
            for (line_number, (adapted_line, original_line)) in
                adapted.lines().zip(original.lines()).enumerate()
            {
                let start =
                    adapted.lines().take(line_number).map(|line| line.len() + 1).sum::<usize>();
                let mapped = stage.adapted.map[start.min(stage.adapted.map.len() - 1)] as usize;
                let mapped_line = original[..mapped].matches('\n').count();
                assert_eq!(
                    mapped_line, line_number,
                    "line {line_number} of {name}: {adapted_line:?} vs {original_line:?}"
                );
            }
        }
    }
}

/// One fragment shader given as text, compiled alone.
fn fragment_stage(
    text: &str,
) -> (Submission, glsl::CompiledStage, Vec<shadegrade::diag::Diagnostic>) {
    let file = SourceFile::from_text("shader.frag", text);
    let mut submission = Submission::default();
    submission.shaders.push(ShaderSource {
        stage: Stage::Fragment,
        name: "shader.frag".into(),
        text: file.text.clone(),
        file: 0,
        map: (0..file.text.len() as u32).collect(),
        stage_reason: "test".into(),
    });
    submission.files.push(file);
    let (stage, diagnostics) = glsl::compile_shader(&submission, 0);
    (submission, stage, diagnostics)
}

#[test]
fn and_and_or_with_an_effect_on_the_right_become_conditionals_and_nothing_else_changes() {
    let body = "\
        bool f(float v) { return v > 0.0; }\n\
        bool g(inout float v) { v += 1.0; return v > 1.0; }\n\
        void main() {\n\
        float x = 0.5; int n = 0; bool a = x > 0.0, b = true;\n\
        if (a && ++n > 0) x = 1.0;\n\
        b = x > 0.0 || f(x);\n\
        b = a && f(1.0) && g(x);\n\
        b = a || b && g(x);\n\
        b = f(a ^^ g(x) ? 1.0 : 0.0);\n\
        b = (x = 2.0) > 1.0 && (n += 2) > 1;\n\
        b = a && x <= 1.0 && n == 0 || x >= 2.0 && n != 1 && dot(vec2(x), vec2(1.0)) > 0.0;\n\
        b = f(x) && (a || (x *= 2.0) > 0.0), x--;\n\
        b = n << 1 > 0 && (n <<= 1) > 0;\n\
        gl_FragColor = vec4(x);\n\
        }\n";
    let (_, stage, diagnostics) = fragment_stage(body);
    assert!(stage.compiled(), "{diagnostics:?}\n{}", stage.adapted.text);
    let lines: Vec<&str> = stage.adapted.text.lines().collect();
    let expected = [
        (4, "if (((a )?( ++n > 0):false)) x = 1.0;"),
        (5, "b = ((x > 0.0 )?true:( f(x)));"),
        (6, "b = ((((a )?( f(1.0)):false) )?( g(x)):false);"),
        (7, "b = ((a )?true:( ((b )?( g(x)):false)));"),
        // `^^` always evaluates both sides.
        (8, "b = f(a ^^ g(x) ? 1.0 : 0.0);"),
        (9, "b = (((x = 2.0) > 1.0 )?( (n += 2) > 1):false);"),
        // No effect on any right side: as written.
        (10, "b = a && x <= 1.0 && n == 0 || x >= 2.0 && n != 1 && dot(vec2(x), vec2(1.0)) > 0.0;"),
        (11, "b = ((f(x) )?( (((a )?true:( (x *= 2.0) > 0.0)))):false), x--;"),
        (12, "b = ((n << 1 > 0 )?( (n <<= 1) > 0):false);"),
    ];
    // The operands keep their bytes, spaces included.
    for (line, text) in expected {
        assert_eq!(lines[line].trim(), text, "line {}", line + 1);
    }
}

#[test]
fn an_error_on_the_right_of_a_rewritten_and_is_reported_at_the_student_s_text() {
    let (submission, _, diagnostics) = fragment_stage(
        "void main() {\n    float x = 0.5;\n    if (x > 0.0 && ++x > vec2(0.0))\n        x = 1.0;\n    gl_FragColor = vec4(x);\n}\n",
    );
    let error = diagnostics.iter().find(|d| d.is_error()).expect("an error");
    let rendered = shadegrade::diag::render(&diagnostics, &submission.files, false);
    assert_eq!(error.line, 3, "{rendered}");
    assert!(error.column >= 20, "{rendered}");
    assert!(!rendered.contains("sg_") && !rendered.contains("?("), "{rendered}");
}

#[test]
fn std140_offsets_follow_the_rules() {
    let (_, program) = compile_pair("layouts");
    let offset = |name: &str| {
        let uniform = program
            .vertex
            .uniforms
            .iter()
            .find(|u| u.name == name)
            .unwrap_or_else(|| panic!("{name}"));
        (uniform.offset, uniform.size)
    };
    // float at 0, vec3 aligned to 16, float packs after the vec3, vec2 aligned to 8,
    // float[3] has a 16-byte stride, vec4[2], mat3 as three vec4 columns, then the struct.
    assert_eq!(offset("f"), (0, 4));
    assert_eq!(offset("v3"), (16, 12));
    assert_eq!(offset("g"), (28, 4));
    assert_eq!(offset("v2"), (32, 8));
    assert_eq!(offset("arr"), (48, 48));
    assert_eq!(offset("v4s"), (96, 32));
    assert_eq!(offset("m3"), (128, 48));
    assert_eq!(offset("light").0, 176);
    assert!(program.vertex.uniforms.iter().any(|u| u.name == "transform.mvp" && u.binding == 2));
}

#[test]
fn a_missing_semicolon_is_reported_where_the_compiler_sees_it() {
    let (_, program) = compile_pair("err_semicolon");
    let error = program.diagnostics.iter().find(|d| d.is_error()).expect("an error");
    // Like every GLSL compiler, naga sees the missing `;` at the next token: line 7, column 5.
    assert_eq!((error.line, error.column), (7, 5), "{error:?}");
    assert!(error.file.as_ref().unwrap().ends_with("err_semicolon.vert"));
}

#[test]
fn an_error_in_a_global_initializer_is_reported_at_the_student_s_text() {
    // The rewrite moves the initializer's evaluation into a function; its bytes stay put.
    let (submission, program) = compile_pair("err_global_init");
    let error = program.diagnostics.iter().find(|d| d.is_error()).expect("an error");
    let rendered = shadegrade::diag::render(&program.diagnostics, &submission.files, false);
    assert_eq!((error.line, error.column), (9, 32), "{rendered}");
    assert!(error.file.as_ref().unwrap().ends_with("err_global_init.vert"));
    assert!(rendered.contains("materal_ambient"), "{rendered}");
}

#[test]
fn internal_names_never_reach_the_student() {
    for name in ["err_semicolon", "err_link", "err_fixed_function", "err_types", "err_global_init"]
    {
        let (submission, program) = compile_pair(name);
        let rendered = shadegrade::diag::render(&program.diagnostics, &submission.files, false);
        assert!(!program.diagnostics.is_empty(), "{name} has errors");
        for internal in
            ["sg_", "naga_", "Expression [", "Function [", "Handle", "Identifier(", "Semicolon"]
        {
            assert!(!rendered.contains(internal), "{name} shows {internal}:\n{rendered}");
        }
        for message in program.diagnostics.iter().map(|d| &d.message) {
            let handle = message.match_indices('[').any(|(at, _)| {
                let digits: String =
                    message[at + 1..].chars().take_while(char::is_ascii_digit).collect();
                !digits.is_empty() && message[at + 1 + digits.len()..].starts_with(']')
            });
            assert!(!handle, "{name} shows an IR handle: {message}");
        }
    }
}

#[test]
fn link_errors_name_the_varying() {
    let (_, program) = compile_pair("err_link");
    let messages: Vec<_> =
        program.diagnostics.iter().map(|d| (d.line, d.message.as_str())).collect();
    assert!(
        messages.iter().any(|(line, m)| *line == 2 && m.contains("`vColor` is `vec3`")),
        "{messages:?}"
    );
    assert!(
        messages.iter().any(|(line, m)| *line == 3 && m.contains("no output named `vNormal`")),
        "{messages:?}"
    );
    assert!(!program.linked());
}

#[test]
fn fixed_function_state_gets_a_clear_error_naming_the_builtin() {
    let (_, program) = compile_pair("err_fixed_function");
    let errors: Vec<_> = program
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| (d.line, d.message.clone()))
        .collect();
    assert!(
        errors.iter().any(|(line, m)| *line == 5 && m.contains("gl_LightSource")),
        "{errors:?}"
    );
    assert!(
        errors.iter().any(|(line, m)| *line == 6 && m.contains("gl_FrontMaterial")),
        "{errors:?}"
    );
    assert!(
        errors.iter().any(|(line, m)| *line == 2 && m.contains("textures are not supported")),
        "{errors:?}"
    );
    // gl_NormalMatrix, gl_Normal and ftransform() are modelled: no error names them.
    assert!(
        !errors.iter().any(|(_, m)| m.contains("gl_NormalMatrix") || m.contains("ftransform")),
        "{errors:?}"
    );
}

#[test]
fn portability_warnings_follow_the_students_version() {
    let (_, program) = compile_pair("portability");
    let warnings: Vec<_> = program
        .diagnostics
        .iter()
        .filter(|d| !d.is_error())
        .map(|d| (d.line, d.message.clone()))
        .collect();
    assert!(
        warnings
            .iter()
            .any(|(line, m)| *line == 7 && m.contains("`inverse()`") && m.contains("1.40")),
        "{warnings:?}"
    );
    assert!(
        !warnings.iter().any(|(_, m)| m.contains("transpose")),
        "transpose is GLSL 1.20: {warnings:?}"
    );
    assert!(program.linked(), "a portability warning does not stop the compile");
    // The lecture's own 1.40 code is portable.
    let (_, seed) = compile_pair("seed_diffuse");
    assert!(
        seed.diagnostics.iter().all(|d| !d.message.contains("inverse")),
        "{:?}",
        seed.diagnostics
    );
}

#[test]
fn compatibility_builtins_become_inputs_a_scene_sets() {
    let (_, program) = compile_pair("compat120");
    let attributes: Vec<_> =
        program.vertex.adapted.attributes.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(attributes, ["gl_Normal", "gl_Vertex"]);
    let uniforms: Vec<_> = program.vertex.uniforms.iter().map(|u| u.name.as_str()).collect();
    for name in
        ["light_position", "gl_ModelViewMatrix", "gl_ModelViewProjectionMatrix", "gl_NormalMatrix"]
    {
        assert!(uniforms.contains(&name), "{name} in {uniforms:?}");
    }
    // gl_FrontColor is clamped after the student's main, as legacy GL clamps it.
    assert!(program.vertex.adapted.text.contains("clamp(sg_FrontColor, 0.0, 1.0)"));
}

/// What glslangValidator says of one extracted shader: `Ok` or its first error line.
fn glslang_verdict(text: &str, stage: Stage) -> Result<(), String> {
    let directory = std::env::temp_dir().join(format!("shadegrade-glslang-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let path = directory.join(if stage == Stage::Vertex { "shader.vert" } else { "shader.frag" });
    std::fs::write(&path, text).unwrap();
    // -d: a shader without #version is desktop GLSL 1.10, as a GL driver takes it (glslang's
    // own default is ES 1.00).
    let output = std::process::Command::new("glslangValidator").arg("-d").arg(&path).output().unwrap_or_else(|error| {
        panic!("glslangValidator could not run ({error}): install Debian's glslang-tools (.ci/run does)")
    });
    if output.status.success() {
        return Ok(());
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let first = stdout.lines().find(|line| line.starts_with("ERROR")).unwrap_or("error").to_owned();
    Err(first.replace(&format!("{}", directory.display()), ""))
}

/// Every disagreement between glslang and shadegrade about a corpus shader being valid, with
/// why it is intended. shadegrade calls a shader valid when it compiles with no error and no
/// portability warning (a warning means a strict driver would reject it).
/// Each rule matches a disagreement by (folder, shader name, shadegrade's first diagnostic,
/// glslang's error), where an empty field matches anything.
const KNOWN_DIFFERENCES: &[(&str, &str, &str, &str, &str)] = &[
    (
        "",
        "",
        "",
        "'inverse' : no matching overloaded function",
        "glslang adds inverse() only from GLSL 1.50; the GLSL 1.40 specification has it and Mesa \
         accepts it under #version 140 (checked with Mesa 22.3), so shadegrade does not warn",
    ),
    (
        "",
        "",
        "",
        "'extraneous semicolon'",
        "a `;` alone at global scope (the lecture's own `};` after main): glslang rejects it, Mesa \
         accepts it, and so does shadegrade, or the lecture's code would not compile",
    ),
    (
        "",
        "",
        "textures are not supported",
        "",
        "valid GLSL that samples a texture: HW#22 scenes have no images, so shadegrade cannot run it",
    ),
    (
        "",
        "",
        "is fixed-function OpenGL state that shadegrade does not model",
        "",
        "valid compatibility-profile GLSL using the fixed-function light and material state, which \
         shadegrade does not model (the course passes them as uniforms)",
    ),
    (
        "gkjohnson",
        "FRAGMENT_SHADER_SOURCE",
        "",
        "cannot convert from ' const int' to ' temp float'",
        "an int literal assigned to a float under GLSL 1.10, which has no implicit conversions: naga \
         converts silently and shadegrade does not yet warn (a known gap)",
    ),
    (
        "",
        "",
        "inside a uniform struct is not supported by shadegrade yet",
        "",
        "valid GLSL with a `bool` member in a struct-typed uniform (the Sogang CSE4170 template): \
         naga cannot put `bool` in a uniform buffer and the rewrite does not yet convert it (a known gap)",
    ),
];

fn explains(
    rule: &(&str, &str, &str, &str, &str),
    difference: &(String, String, String, String),
) -> bool {
    // An empty field matches anything; said here rather than left to `contains("")`.
    let part_of = |field: &str, text: &str| field.is_empty() || text.contains(field);
    let (folder, shader, ours, theirs, _) = rule;
    part_of(folder, &difference.0)
        && (shader.is_empty() || difference.1 == *shader)
        && part_of(ours, &difference.2)
        && part_of(theirs, &difference.3)
}

#[test]
fn every_known_difference_names_what_it_explains() {
    for rule in KNOWN_DIFFERENCES {
        let (folder, shader, ours, theirs, why) = rule;
        assert!(
            !(ours.is_empty() && theirs.is_empty()),
            "{rule:?}: a rule must name a diagnostic of either side, or it explains anything"
        );
        assert!(!why.is_empty(), "{rule:?}: say why the difference is intended");
        let nothing = (String::new(), String::new(), String::new(), String::new());
        assert!(!explains(rule, &nothing), "{folder} {shader}: matches an empty difference");
    }
}

#[test]
fn glslang_agrees_with_shadegrade_over_the_corpus_except_where_explained() {
    let Some(folders) = crate::support::corpus_submissions("glslang_agrees") else { return };
    let mut table = String::new();
    let mut differences = Vec::new();
    let (mut agree, mut total) = (0, 0);
    for folder in &folders {
        let folder_name = folder.file_name().unwrap().to_string_lossy().into_owned();
        let submission = shadegrade::intake::load(folder).expect("corpus folders are readable");
        for (index, shader) in submission.shaders.iter().enumerate() {
            let (stage, diagnostics) = glsl::compile_shader(&submission, index);
            let ours = stage.compiled()
                && diagnostics.iter().all(|d| d.severity != shadegrade::diag::Severity::Warning);
            let theirs = glslang_verdict(&shader.text, shader.stage);
            total += 1;
            let first_ours = diagnostics
                .first()
                .map_or(String::new(), |d| format!("{}:{} {}", d.line, d.column, d.message));
            table.push_str(&format!(
                "{folder_name} | {} | shadegrade {} | glslang {}\n",
                shader.name,
                if ours { "ok" } else { "rejects" },
                match &theirs {
                    Ok(()) => "ok".to_owned(),
                    Err(error) => format!("rejects ({error})"),
                }
            ));
            if ours == theirs.is_ok() {
                agree += 1;
            } else {
                differences.push((
                    folder_name.clone(),
                    shader.name.clone(),
                    first_ours,
                    theirs.err().unwrap_or_default(),
                ));
            }
        }
    }
    eprintln!("{table}\nglslang and shadegrade agree on {agree} of {total} corpus shaders");
    let unexplained: Vec<_> = differences
        .iter()
        .filter(|difference| !KNOWN_DIFFERENCES.iter().any(|rule| explains(rule, difference)))
        .collect();
    let stale: Vec<_> = KNOWN_DIFFERENCES
        .iter()
        .filter(|rule| !differences.iter().any(|difference| explains(rule, difference)))
        .collect();
    assert!(
        unexplained.is_empty() && stale.is_empty(),
        "unexplained disagreements (folder, shader, shadegrade's first diagnostic, glslang's error):\n{unexplained:#?}\n\
         listed in KNOWN_DIFFERENCES but no longer different:\n{stale:#?}"
    );
}

#[test]
fn glsl_110_warnings_name_what_1_20_added() {
    let (_, program) = compile_pair("portability110");
    let warnings: Vec<_> = program
        .diagnostics
        .iter()
        .filter(|d| !d.is_error())
        .map(|d| (d.line, d.column, d.message.clone()))
        .collect();
    assert!(
        warnings.iter().any(|(line, column, m)| (*line, *column) == (7, 15)
            && m.contains("`mat3(...)` of a matrix")),
        "{warnings:?}"
    );
    assert!(
        warnings.iter().any(|(line, _, m)| *line == 7 && m.contains("float suffix in `1.0f`")),
        "{warnings:?}"
    );
    assert!(program.linked());
}

/// Found by the fuzz test: naga's parser recurses once per nesting level, and a shader nested
/// thousands deep overflowed the stack, which aborts the process (this test runs on a 2 MiB
/// thread, the default). It is reported at the place it gets too deep instead.
#[test]
fn a_shader_nested_too_deeply_is_reported_not_compiled() {
    let root = Path::new("memory");
    for body in [
        format!("float x = {}1.0{};", "(".repeat(8000), ")".repeat(8000)),
        format!("{}{}", "{".repeat(8000), "}".repeat(8000)),
        format!("float x = {}1.0;", "1.0 + ".repeat(8000)),
    ] {
        let text = format!("#version 330 core\nout vec4 color;\nvoid main() {{\n{body}\n}}\n");
        let file = SourceFile::from_text(root.join("deep.frag"), text);
        let submission = shadegrade::intake::from_files(root, vec![file]);
        let (stage, diagnostics) = glsl::compile_shader(&submission, 0);
        assert!(!stage.compiled());
        let error = diagnostics.iter().find(|d| d.is_error()).expect("an error");
        assert!(error.message.contains("nested too deeply"), "{error:?}");
        assert_eq!(error.line, 4, "{error:?}");
    }
}

/// Varyings take one location per array element (and per matrix column, though naga 30
/// refuses matrix varyings), as GL counts them: an array varying no longer shares the
/// locations of the varyings after it (each varying took one location).
/// A location at the top of u32's range, or an array varying of billions of elements, is
/// an error naga reports, not an overflow in the rewrite's location table (found by the fuzz
/// test).
#[test]
fn absurd_varying_locations_and_sizes_are_errors_not_panics() {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("glsl-absurd-locations");
    std::fs::create_dir_all(&folder).unwrap();
    for (name, declaration) in [
        ("top", "layout(location = 4294967295) out vec4 vColor[2];"),
        ("huge", "out vec4 vColor[4294967295];"),
    ] {
        let vertex = folder.join(format!("{name}.vert"));
        let fragment = folder.join(format!("{name}.frag"));
        let input = declaration.replace("out", "in");
        std::fs::write(
            &vertex,
            format!("#version 330\n{declaration}\nvoid main() {{ gl_Position = vec4(0.0); }}\n"),
        )
        .unwrap();
        std::fs::write(
            &fragment,
            format!("#version 330\n{input}\nout vec4 c;\nvoid main() {{ c = vColor[0]; }}\n"),
        )
        .unwrap();
        let submission = submission_of(&[&vertex, &fragment]);
        let program = glsl::compile_program(&submission, 0, 1);
        assert!(!program.linked(), "{name}: a location past every limit cannot link");
        assert!(program.diagnostics.iter().any(|d| d.is_error()), "{name}: an error says why");
    }
}

#[test]
fn an_array_varying_takes_a_location_per_element() {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("glsl-array-varyings");
    std::fs::create_dir_all(&folder).unwrap();
    let vertex = folder.join("shade.vert");
    let fragment = folder.join("shade.frag");
    std::fs::write(
        &vertex,
        "#version 120\n\
         attribute vec4 aPosition;\n\
         varying vec4 colors[2];\n\
         varying vec3 basis;\n\
         varying float fade;\n\
         void main() {\n\
         \x20   colors[0] = vec4(1.0, 0.0, 0.0, 1.0);\n\
         \x20   colors[1] = vec4(0.0, 1.0, 0.0, 1.0);\n\
         \x20   basis = vec3(0.5);\n\
         \x20   fade = 0.25;\n\
         \x20   gl_Position = aPosition;\n\
         }\n",
    )
    .unwrap();
    std::fs::write(
        &fragment,
        "#version 120\n\
         varying vec4 colors[2];\n\
         varying vec3 basis;\n\
         varying float fade;\n\
         void main() {\n\
         \x20   gl_FragColor = colors[0] + colors[1] * basis.z + vec4(fade);\n\
         }\n",
    )
    .unwrap();
    let submission = submission_of(&[&vertex, &fragment]);
    let program = glsl::compile_program(&submission, 0, 1);
    let rendered = shadegrade::diag::render(&program.diagnostics, &submission.files, false);
    assert!(program.linked(), "{rendered}");
    let locations: Vec<(String, u32)> = program
        .vertex
        .adapted
        .varyings
        .iter()
        .map(|varying| (varying.name.clone(), varying.location))
        .collect();
    let expected = [("colors", 0), ("basis", 2), ("fade", 3)];
    for (name, location) in expected {
        assert!(
            locations.iter().any(|(found, at)| found == name && *at == location),
            "{name} at {location}: {locations:?}"
        );
    }
}

/// naga lays out struct and block members in `u32` bytes unchecked: a uniform array of two
/// billion elements (a fuzz case) overflowed it, a panic in a debug build; and it copies a
/// stage's input array element by element (another). Each is an error at the size instead,
/// and a local array past the bound is left to compile.
#[test]
fn an_array_too_large_to_lay_out_or_copy_is_an_error_at_its_size() {
    for (text, at) in [
        ("uniform vec4 table[2000000000];\nvoid main() { gl_FragColor = table[1]; }\n", (1, 20)),
        (
            "#version 330\nlayout(std140) uniform Lights { mat4 m[2000000000]; };\nout vec4 c;\nvoid main() { c = m[1][0]; }\n",
            (2, 40),
        ),
        ("struct S { float a[70000]; };\nvoid main() { gl_FragColor = vec4(0.0); }\n", (1, 20)),
        // naga's entry point copies an input element by element: gigabytes for this one.
        (
            "#version 330\nlayout(location = 0) in vec3[2000000000] vColor;\nout vec4 c;\nvoid main() { c = vec4(vColor[0], 1.0); }\n",
            (2, 30),
        ),
    ] {
        let (submission, stage, diagnostics) = fragment_stage(text);
        let rendered = shadegrade::diag::render(&diagnostics, &submission.files, false);
        assert!(!stage.compiled(), "{rendered}");
        let error = diagnostics.iter().find(|d| d.is_error()).expect("an error");
        assert_eq!((error.line, error.column), at, "{rendered}");
        assert!(rendered.contains("more than 65536 elements"), "{rendered}");
    }
    let local = "void main() { float big[70000]; big[1] = 1.0; gl_FragColor = vec4(big[1]); }\n";
    let (_, stage, diagnostics) = fragment_stage(local);
    assert!(stage.compiled(), "{diagnostics:?}");
}
