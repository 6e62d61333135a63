//! Intake: finding GLSL in submissions. One small C program or shader file per embedding style
//! under `tests/data/intake/`; each test checks the extracted text exactly, the stage, and the
//! source map (the line and column of a token in the extracted GLSL is its line and column in
//! the student's file). The corpus test runs over `../shared/corpus/submissions` when present.

use std::path::{Path, PathBuf};

use shadegrade::intake::{self, ShaderSource, Stage, Submission};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/intake").join(name)
}

fn load(name: &str) -> Submission {
    intake::load(&data(name)).expect("test data is readable")
}

/// The 1-based line and column, in the shader's own file, of the first `needle` in its text.
fn position_of(sub: &Submission, shader: &ShaderSource, needle: &str) -> (u32, u32) {
    let index =
        shader.text.find(needle).unwrap_or_else(|| panic!("{needle:?} not in {}", shader.name));
    let position = sub.file_of(shader).line_column(shader.map[index] as usize);
    (position.line, position.column)
}

/// The shader with this name.
fn shader<'a>(sub: &'a Submission, name: &str) -> &'a ShaderSource {
    sub.shaders.iter().find(|shader| shader.name == name).unwrap_or_else(|| {
        let names: Vec<&str> = sub.shaders.iter().map(|shader| shader.name.as_str()).collect();
        panic!("no shader {name:?}; found {names:?}")
    })
}

/// Every map is as long as the text and points inside the file; every byte that is not from an
/// escape (or a space standing for a gap in a stringified macro argument) is the file's byte.
fn assert_map_valid(sub: &Submission) {
    for shader in &sub.shaders {
        let file = sub.file_of(shader).text.as_bytes();
        assert_eq!(shader.map.len(), shader.text.len(), "{}", shader.name);
        for (index, (&offset, &byte)) in shader.map.iter().zip(shader.text.as_bytes()).enumerate() {
            let offset = offset as usize;
            assert!(offset < file.len(), "{}: byte {index} maps past the end", shader.name);
            let original = file[offset];
            let from_escape = original == b'\\';
            let gap = byte == b' ' && (original.is_ascii_whitespace() || original == b'/');
            assert!(
                original == byte || from_escape || gap,
                "{}: text byte {index} {:?} maps to {:?}",
                shader.name,
                byte as char,
                original as char
            );
        }
    }
}

/// The names of the shaders, in order.
fn names(sub: &Submission) -> Vec<&str> {
    sub.shaders.iter().map(|shader| shader.name.as_str()).collect()
}

fn messages(sub: &Submission) -> Vec<&str> {
    sub.diagnostics.iter().map(|diagnostic| diagnostic.message.as_str()).collect()
}

#[test]
fn adjacent_literals_are_joined_across_lines_and_comments() {
    let sub = load("adjacent_literals.c");
    assert_eq!(names(&sub), ["vsSource", "fsSource"]);
    let vs = shader(&sub, "vsSource");
    assert_eq!(
        vs.text,
        "#version 140\nin vec4 aPosition;\nout vec4 vColor;\nuniform vec4 light_ambient;\n\
         void main(void) {\n  vColor = light_ambient;\n  gl_Position = aPosition;\n}\n"
    );
    assert_eq!((vs.stage, vs.stage_reason.as_str()), (Stage::Vertex, "variable name vsSource"));
    assert_eq!(position_of(&sub, vs, "vColor = light"), (10, 8));
    let fs = shader(&sub, "fsSource");
    assert_eq!(
        fs.text,
        "#version 140\nin vec4 vColor;\nvoid main(void) { gl_FragColor = vColor; }\n"
    );
    assert_eq!(fs.stage, Stage::Fragment);
    assert_eq!(position_of(&sub, fs, "gl_FragColor"), (15, 50));
    assert_map_valid(&sub);
    assert!(sub.diagnostics.is_empty(), "{:?}", messages(&sub));
}

#[test]
fn escapes_decode_and_map_to_their_backslash() {
    let sub = load("escapes.c");
    let vs = shader(&sub, "vsSource");
    assert_eq!(
        vs.text,
        "#version 120\r\n\tattribute vec4 aPosition;\r\n\tvarying vec4 vColor; // say \"hi\" and C:\\temp\r\n\
         #define SCALE 1.0\r\nvoid main() { vColor = aPosition * SCALE; gl_Position = aPosition; }\r\n"
    );
    assert_eq!(vs.stage, Stage::Vertex);
    // `\043` (octal '#') maps to its backslash; so does the hex `\x23` of `#define`.
    assert_eq!(position_of(&sub, vs, "#version"), (2, 26));
    assert_eq!(position_of(&sub, vs, "#define"), (4, 6));
    assert_eq!(position_of(&sub, vs, "attribute"), (2, 47));
    assert_eq!(position_of(&sub, vs, "SCALE; gl_Position"), (5, 41));
    assert_eq!(
        shader(&sub, "fsSource").text,
        "varying vec4 vColor;\nvoid main() { gl_FragColor = vColor; }\n"
    );
    assert_map_valid(&sub);
}

#[test]
fn continuation_with_and_without_newline_escapes() {
    let sub = load("continuation.c");
    let vs = shader(&sub, "vsSource");
    // Backslash + CRLF is spliced away: no `\r` reaches the text.
    assert_eq!(
        vs.text,
        "#version 140 \nin vec4 aPosition; \nout vec4 vColor; \nvoid main(void) { \n  vColor = aPosition; \n\
         //vColor = vec4(1.0);\n  gl_Position = aPosition; \n}"
    );
    assert_eq!(position_of(&sub, vs, "gl_Position"), (9, 3));
    assert_eq!(position_of(&sub, vs, "//vColor"), (8, 1));
    let fs = shader(&sub, "FRAGMENT_SHADER_SOURCE");
    // Without `\n` the whole shader is one line, yet every token maps to its own line.
    assert_eq!(fs.text, "\tin vec4 vColor;\tvoid main()\t{\t\tgl_FragColor = vColor;\t}");
    assert_eq!(
        (fs.stage, fs.stage_reason.as_str()),
        (Stage::Fragment, "variable name FRAGMENT_SHADER_SOURCE")
    );
    assert_eq!(position_of(&sub, fs, "gl_FragColor"), (16, 3));
    assert_map_valid(&sub);
}

#[test]
fn raw_strings_keep_quotes_backslashes_and_delimiters() {
    let sub = load("raw_strings.cpp");
    assert_eq!(names(&sub), ["vertexShaderSource", "fragmentShaderSource"]);
    let vs = shader(&sub, "vertexShaderSource");
    assert_eq!(
        vs.text,
        "#version 330 core\nlayout (location = 0) in vec3 aPos;\nout vec3 vNormal; // \"not a C string\"\n\
         void main() { vNormal = aPos; gl_Position = vec4(aPos, 1.0); }\n"
    );
    assert_eq!(vs.stage, Stage::Vertex);
    assert_eq!(position_of(&sub, vs, "vNormal = aPos"), (8, 15));
    let fs = shader(&sub, "fragmentShaderSource");
    assert_eq!(
        fs.text,
        "#version 330 core\nin vec3 vNormal; // a comment with )\" and \\n in it\nout vec4 FragColor;\n\
         void main() { FragColor = vec4(normalize(vNormal), 1.0); }\n"
    );
    assert_eq!(fs.stage, Stage::Fragment);
    assert_eq!(position_of(&sub, fs, "normalize(vNormal)"), (14, 32));
    // A raw string maps byte for byte.
    let file = sub.file_of(fs);
    assert!(
        fs.map
            .iter()
            .zip(fs.text.bytes())
            .all(|(&offset, byte)| file.text.as_bytes()[offset as usize] == byte)
    );
}

#[test]
fn stringify_macro_in_a_vsh_file_is_c() {
    let sub = load("stringify.vsh");
    assert_eq!(names(&sub), ["TextureVertexShader"]);
    let vs = &sub.shaders[0];
    // As the preprocessor stringifies: comments gone, each gap one space, one line.
    assert_eq!(
        vs.text,
        "attribute vec4 Position; varying vec4 vColor; void main() { vColor = Position; gl_Position = Position; }"
    );
    assert_eq!(
        (vs.stage, vs.stage_reason.as_str()),
        (Stage::Vertex, "variable name TextureVertexShader")
    );
    assert_eq!(position_of(&sub, vs, "attribute"), (5, 1));
    assert_eq!(position_of(&sub, vs, "varying"), (6, 1));
    assert_eq!(position_of(&sub, vs, "gl_Position"), (11, 5));
    assert_map_valid(&sub);
}

#[test]
fn a_folder_pulls_in_the_header_its_program_includes() {
    let sub = load("header");
    assert_eq!(sub.files.len(), 2);
    assert!(sub.files[1].path.ends_with("header_shaders.h"));
    assert_eq!(names(&sub), ["vertex_shader", "fragment_shader"]);
    let vs = shader(&sub, "vertex_shader");
    assert_eq!(vs.text, "attribute vec4 aPosition;\nvoid main() { gl_Position = aPosition; }\n");
    assert_eq!(vs.file, 1);
    assert_eq!(position_of(&sub, vs, "gl_Position"), (5, 20));
    assert_eq!(shader(&sub, "fragment_shader").stage, Stage::Fragment);
    // glShaderSource(vs, 1, &vertex_shader, NULL) in the .c file uses the header's shader.
    let uses: Vec<(&str, &str)> = sub
        .references
        .iter()
        .filter(|reference| reference.file == 0)
        .map(|reference| {
            (
                sub.shaders[reference.shader].name.as_str(),
                reference.function.as_deref().unwrap_or(""),
            )
        })
        .collect();
    assert_eq!(
        uses,
        [
            ("vertex_shader", "#include"),
            ("fragment_shader", "#include"),
            ("vertex_shader", "glShaderSource"),
            ("fragment_shader", "glShaderSource")
        ]
    );
}

#[test]
fn macro_named_include_of_a_raw_string_file() {
    let sub = load("include_macro");
    assert_eq!(names(&sub), ["shader.frag", "shader.vert"]);
    let vs = shader(&sub, "shader.vert");
    assert_eq!(
        vs.text,
        "\r\n#version 330 core\r\nlayout(location = 0) in vec3 position;\r\n\
         void main() { gl_Position = vec4(position, 1.0); }\r\n"
    );
    assert_eq!((vs.stage, vs.stage_reason.as_str()), (Stage::Vertex, "file name shader.vert"));
    assert_eq!(position_of(&sub, vs, "#version"), (2, 1));
    assert_eq!(
        shader(&sub, "shader.frag").text,
        "\r\n#version 330 core\r\nout vec4 color;\r\nvoid main() { color = vec4(1.0); }\r\n"
    );
    assert!(
        sub.references.iter().any(|reference| reference.function.as_deref() == Some("#include"))
    );
}

#[test]
fn shader_files_in_a_folder_and_the_names_the_program_opens() {
    let sub = load("shader_files");
    assert_eq!(names(&sub), ["Phong.frag", "phong.vert"]);
    let vs = shader(&sub, "phong.vert");
    assert_eq!(vs.text, std::fs::read_to_string(data("shader_files/phong.vert")).unwrap());
    assert_eq!((vs.stage, vs.stage_reason.as_str()), (Stage::Vertex, "file name phong.vert"));
    assert_eq!(position_of(&sub, vs, "gl_Position"), (8, 3));
    let fs = shader(&sub, "Phong.frag");
    assert_eq!(
        fs.text,
        "#version 140\r\nin vec4 vColor;\r\nvoid main(void) {\r\n  gl_FragColor = vColor;\r\n}\r\n"
    );
    // fopen("PHONG.VERT") and an absolute Windows path both name files of the submission.
    let main = sub.files.iter().position(|file| file.path.ends_with("main.c")).unwrap();
    let named: Vec<(&str, &str)> = sub
        .references
        .iter()
        .map(|reference| {
            (
                sub.shaders[reference.shader].name.as_str(),
                reference.function.as_deref().unwrap_or(""),
            )
        })
        .collect();
    assert_eq!(named, [("phong.vert", "fopen"), ("Phong.frag", "readShaderSource")]);
    assert!(sub.references.iter().all(|reference| reference.file == main && reference.active));
    let position = sub.files[main].line_column(sub.references[0].range.start);
    assert_eq!((position.line, position.column), (7, 22));
    // The geometry shader is noted and skipped; the missing toon.frag is a warning at its line;
    // teapot.obj is not a shader and is not mentioned.
    let messages = messages(&sub);
    assert!(
        messages
            .iter()
            .any(|m| m.starts_with("outline.geom is a geometry shader (file name outline.geom)")),
        "{messages:?}"
    );
    let missing: Vec<_> =
        sub.diagnostics.iter().filter(|d| d.message.contains("not in the submission")).collect();
    assert_eq!(missing.len(), 1, "{messages:?}");
    assert_eq!(
        missing[0].message,
        "main.c reads shaders with readShaderSource(\"C:\\Users\\student\\Desktop\\hw22\\toon.frag\") but that file is not in the submission"
    );
    assert_eq!((missing[0].line, missing[0].column), (9, 37));
    assert_map_valid(&sub);
    assert_eq!(
        intake::pick_pair(&sub, None, None).map(|pair| (pair.vertex, pair.fragment)),
        Ok((1, 0))
    );
}

#[test]
fn a_single_file_is_that_file_alone_and_says_where_the_rest_is() {
    // A single-file submission may lie in a class folder beside other students' files: the
    // files it opens are not read, but a warning names each one found beside it.
    let sub = load("shader_files/main.c");
    let files: Vec<String> = sub
        .files
        .iter()
        .map(|file| file.path.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(files, ["main.c"]);
    assert!(sub.shaders.is_empty());
    let beside: Vec<&str> = messages(&sub)
        .into_iter()
        .filter(|m| m.contains("lies next") && !m.starts_with("no GLSL"))
        .collect();
    assert_eq!(beside.len(), 2, "{:?}", messages(&sub));
    assert!(beside[0].starts_with("main.c reads shaders with fopen(\"PHONG.VERT\") but that file is not in the submission; phong.vert lies next to it"), "{beside:?}");
    let error = sub.diagnostics.last().unwrap();
    assert!(error.message.starts_with("no GLSL found: main.c reads shaders"), "{}", error.message);
}

#[test]
fn combined_files_split_at_their_markers() {
    let sub = load("combined_cherno.shader");
    assert_eq!(names(&sub), ["combined_cherno.shader#vertex", "combined_cherno.shader#fragment"]);
    let vs = &sub.shaders[0];
    assert_eq!(
        vs.text,
        "#version 330 core\nlayout(location = 0) in vec3 position;\nout vec3 vNormal;\n\
         void main() { vNormal = position; gl_Position = vec4(position, 1.0); }\n\n"
    );
    assert_eq!(
        (vs.stage, vs.stage_reason.as_str()),
        (Stage::Vertex, "section marker #shader vertex")
    );
    assert_eq!(position_of(&sub, vs, "vNormal = position"), (5, 15));
    let fs = &sub.shaders[1];
    assert_eq!(
        fs.text,
        "#version 330 core\nin vec3 vNormal;\nout vec4 color;\nvoid main() { color = vec4(vNormal, 1.0); }\n"
    );
    assert_eq!(fs.stage, Stage::Fragment);

    let sub = load("combined_dashes.glsl");
    assert_eq!(names(&sub), ["combined_dashes.glsl#vertex", "combined_dashes.glsl#fragment"]);
    let fs = &sub.shaders[1];
    assert_eq!(
        fs.text,
        "#version 330 core\nin vec3 vColor;\nout vec4 FragColor;\nvoid main() { FragColor = vec4(vColor, 1.0); }\n"
    );
    assert_eq!(
        (fs.stage, fs.stage_reason.as_str()),
        (Stage::Fragment, "section marker --Fragment--")
    );
    assert_eq!(position_of(&sub, fs, "FragColor = vec4"), (10, 15));
    assert_eq!(sub.shaders[0].stage, Stage::Vertex);
}

#[test]
fn comments_character_literals_and_switched_off_code_hide_nothing_real() {
    let sub = load("fake_in_comments.c");
    assert_eq!(names(&sub), ["vsSource", "fsSource"]);
    let vs = shader(&sub, "vsSource");
    assert_eq!(vs.text, "void main() { gl_Position = vec4(3.0); }");
    assert_eq!(position_of(&sub, vs, "vec4(3.0)"), (11, 53));
    assert_eq!(shader(&sub, "fsSource").text, "void main() { gl_FragColor = vec4(0.5); }");
    assert_eq!(messages(&sub), ["vsDisabled is in code that #if switches off; ignored"]);
    assert_eq!(sub.diagnostics[0].line, 8);
}

#[test]
fn euc_kr_bom_and_crlf_decode_without_panic() {
    let sub = load("euc_kr_crlf.c");
    // A UTF-8 byte-order mark decides, even over the EUC-KR bytes after it: they become U+FFFD.
    assert_eq!(sub.files[0].encoding, "UTF-8");
    assert!(sub.files[0].text.starts_with("/*"), "the BOM is dropped");
    let vs = shader(&sub, "vsSource");
    let replaced = vs.text.split("// ").nth(1).unwrap().split('\n').next().unwrap();
    assert!(
        !replaced.is_empty() && replaced.chars().all(|c| c == char::REPLACEMENT_CHARACTER),
        "{replaced:?}"
    );
    let expected = format!(
        "#version 140 \nin vec4 aPosition; // {replaced}\nout vec4 vColor; \nvoid main(void) {{ \n\
         \tvColor = aPosition; \n\tgl_Position = aPosition; \n}}"
    );
    assert_eq!(vs.text, expected);
    assert_eq!(position_of(&sub, vs, "gl_Position"), (7, 2));
    let fs = shader(&sub, "fsSource");
    assert_eq!(
        fs.text,
        "#version 140 \n in vec4 vColor; \n void main(void) { gl_FragColor = vColor; }"
    );
    assert_eq!(position_of(&sub, fs, "gl_FragColor"), (9, 79));
    assert_map_valid(&sub);
}

#[test]
fn binary_files_are_skipped_with_a_note() {
    let sub = load("binary.c");
    assert!(sub.shaders.is_empty() && sub.files.is_empty());
    let messages = messages(&sub);
    assert_eq!(messages.len(), 2, "{messages:?}");
    assert!(
        messages[0].ends_with("binary.c is a binary file (it has NUL bytes); skipped"),
        "{messages:?}"
    );
    assert_eq!(
        messages[1],
        "no GLSL found: the submission has no C, C++ or shader file that could be read"
    );
}

#[test]
fn no_shader_says_why() {
    let sub = load("no_shader.c");
    assert!(sub.shaders.is_empty());
    let why = "no_shader.c reads shaders with fopen(\"phong.vert\") but that file is not in the submission";
    assert_eq!(messages(&sub), [why.to_owned(), format!("no GLSL found: {why}")]);
    assert_eq!((sub.diagnostics[0].line, sub.diagnostics[0].column), (5, 31));
    assert!(sub.diagnostics[1].is_error());
    assert_eq!(sub.values.len(), 1);
    assert_eq!(sub.values[0].values, [0.3, 0.3, 0.3, 1.0]);
    assert!(matches!(
        intake::pick_pair(&sub, None, None),
        Err(intake::PickError::Missing { stage: Stage::Vertex, .. })
    ));

    let sub = load("adjacent_literals.c");
    assert!(!sub.diagnostics.iter().any(|d| d.message.starts_with("no GLSL found")));
}

#[test]
fn stage_from_content_when_names_say_nothing_or_the_wrong_thing() {
    let sub = load("content_stage.c");
    let found: Vec<(&str, Stage, &str)> =
        sub.shaders.iter().map(|s| (s.name.as_str(), s.stage, s.stage_reason.as_str())).collect();
    assert_eq!(
        found,
        [
            ("content_stage.c:2", Stage::Vertex, "contains gl_Position"),
            ("content_stage.c:3", Stage::Fragment, "contains gl_FragColor"),
            (
                "fsSource",
                Stage::Vertex,
                "contains gl_Position, although its variable name fsSource says fragment"
            ),
        ]
    );
    assert_eq!(position_of(&sub, &sub.shaders[1], "gl_FragColor"), (3, 55));
}

#[test]
fn the_pair_the_program_uses_is_chosen() {
    let sub = load("pairs");
    assert_eq!(
        names(&sub),
        ["gouraud.frag", "gouraud.vert", "phong.frag", "phong.vert", "skybox.frag", "skybox.vert"]
    );
    // #define USE_PHONG switches the gouraud InitShader off; the skybox pair is used too but
    // does no lighting.
    let pair = intake::pick_pair(&sub, None, None).unwrap();
    assert_eq!(
        (sub.shaders[pair.vertex].name.as_str(), sub.shaders[pair.fragment].name.as_str()),
        ("phong.vert", "phong.frag")
    );
    assert_eq!(
        pair.reason,
        "vertex shader phong.vert and fragment shader phong.frag: the program uses both; named together in one call to \
         InitShader; their names match; every fragment input is a vertex output; 4 lighting words; best of 9 pairs"
    );
    let gouraud = intake::pick_pair(&sub, Some("gouraud.vert"), Some("gouraud.frag")).unwrap();
    assert_eq!((gouraud.vertex, gouraud.fragment), (1, 0));
    // One name given (case ignored): its partner by name, though the program uses phong.frag.
    let gouraud = intake::pick_pair(&sub, Some("GOURAUD.VERT"), None).unwrap();
    assert_eq!((gouraud.vertex, gouraud.fragment), (1, 0));
    assert_eq!(
        intake::pick_pair(&sub, Some("toon.vert"), None).unwrap_err().to_string(),
        "no vertex shader named \"toon.vert\"; the vertex shaders found are: gouraud.vert, phong.vert, skybox.vert"
    );
    assert_eq!(
        intake::pick_pair(&sub, None, Some("phong.vert")).unwrap_err(),
        intake::PickError::WrongStage {
            name: "phong.vert".into(),
            wanted: Stage::Fragment,
            actual: Stage::Vertex
        }
    );
}

#[test]
fn without_a_program_the_pair_that_links_and_lights_is_chosen() {
    let sub = load("pairs_unlinked");
    let pair = intake::pick_pair(&sub, None, None).unwrap();
    assert_eq!(
        (sub.shaders[pair.vertex].name.as_str(), sub.shaders[pair.fragment].name.as_str()),
        ("lit.vert", "plain.frag")
    );
    assert!(
        pair.reason.contains("every fragment input is a vertex output; 4 lighting words"),
        "{}",
        pair.reason
    );
}

#[test]
fn student_values_in_every_form() {
    let sub = load("values.c");
    let found: Vec<(&str, &[f64], u32)> = sub
        .values
        .iter()
        .map(|value| (value.name.as_str(), value.values.as_slice(), value.line))
        .collect();
    let expected: [(&str, &[f64], u32); 7] = [
        // Set twice: keeps its place, takes the last value.
        ("light_position", &[1.5, 1.5, -1.0, 1.0], 33),
        ("light_ambient", &[0.3, 0.3, 0.3, 1.0], 16),
        ("material_diffuse", &[1.0, 0.5, 0.25, 1.0], 17),
        ("light_diffuse", &[0.1, 0.2, -3.0, 0.001], 19),
        ("eye", &[0.0, 0.0, 5.0], 20),
        ("shininess", &[32.0], 21),
        ("light_att", &[1.0, 0.0, 0.0, 1.0], 32),
    ];
    assert_eq!(found, expected);
    assert!(sub.values.iter().all(|value| value.file == 0));
}

#[test]
fn unreadable_path_is_an_error_and_loading_is_deterministic() {
    assert!(matches!(
        intake::load(&data("does_not_exist.c")),
        Err(intake::IntakeError::Unreadable { .. })
    ));
    let first = load("pairs");
    let second = load("pairs");
    assert_eq!(first.shaders, second.shaders);
    assert_eq!(first.references, second.references);
    assert_eq!(first.diagnostics, second.diagnostics);
}

/// Every test input cut short at many points (an unterminated string, raw string, comment,
/// macro call, initializer) still loads, and every map stays valid.
#[test]
fn truncated_inputs_never_panic() {
    let scratch =
        std::env::temp_dir().join(format!("shadegrade-intake-truncated-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let mut inputs = Vec::new();
    let mut folders = vec![data("")];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() { folders.push(path) } else { inputs.push(path) }
        }
    }
    inputs.sort();
    for input in inputs {
        let bytes = std::fs::read(&input).unwrap();
        let target = scratch.join(input.file_name().unwrap());
        let step = (bytes.len() / 150).max(1);
        for end in (0..=bytes.len()).step_by(step) {
            std::fs::write(&target, &bytes[..end]).unwrap();
            let sub = intake::load(&target).expect("a written file loads");
            assert_map_valid(&sub);
            let _ = intake::pick_pair(&sub, None, None);
        }
    }
    std::fs::remove_dir_all(&scratch).unwrap();
}

/// Every corpus folder loads without panic with valid maps; the summary (shaders with stage
/// and name, the chosen pair, the student's values, the notes) is a snapshot. The KNU HW#22
/// submission, the reference homework, must give exactly its two shaders and its own values.
#[test]
fn corpus_loads_and_maps() {
    let Some(folders) = crate::support::corpus_submissions("corpus_loads_and_maps") else {
        return;
    };
    let mut summary = String::new();
    for folder in &folders {
        let sub = intake::load(folder).expect("corpus folder loads");
        assert_map_valid(&sub);
        summary.push_str(&format!("{}\n", folder.file_name().unwrap().to_string_lossy()));
        for shader in &sub.shaders {
            summary.push_str(&format!(
                "  {:<8} {} ({})\n",
                shader.stage, shader.name, shader.stage_reason
            ));
        }
        match intake::pick_pair(&sub, None, None) {
            Ok(pair) => summary.push_str(&format!("  pair: {}\n", pair.reason)),
            Err(error) => summary.push_str(&format!("  pair: none: {error}\n")),
        }
        for value in &sub.values {
            summary.push_str(&format!(
                "  value {} = {:?} (line {})\n",
                value.name, value.values, value.line
            ));
        }
        for diagnostic in &sub.diagnostics {
            summary.push_str(&format!("  note {}: {}\n", diagnostic.line, diagnostic.message));
        }
    }
    eprintln!("{summary}");
    // Named without the module path, so that it is the same snapshot whether this file runs
    // inside `tests/tests.rs` or as its own test binary.
    insta::with_settings!({ prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("intake_corpus_summary", summary);
    });

    let hw22 =
        folders[0].parent().unwrap().join("ChangJin-Lee__GLSL_Shader_teapot__hw22_teapot_render");
    let sub = intake::load(&hw22).unwrap();
    let stages: Vec<(Stage, &str)> =
        sub.shaders.iter().map(|shader| (shader.stage, shader.name.as_str())).collect();
    assert_eq!(stages, [(Stage::Vertex, "vsSource"), (Stage::Fragment, "fsSource")]);
    let vs = shader(&sub, "vsSource");
    assert!(vs.text.starts_with("#version 140 \nin vec4 aPosition; \n"));
    assert_eq!(position_of(&sub, vs, "float denom"), (30, 3));
    let values: Vec<(&str, &[f64])> =
        sub.values.iter().map(|v| (v.name.as_str(), v.values.as_slice())).collect();
    let expected: [(&str, &[f64]); 6] = [
        ("light_position", &[1.5, 1.5, -1.0, 1.0]),
        ("light_ambient", &[0.3, 0.3, 0.3, 1.0]),
        ("light_diffuse", &[1.0, 1.0, 1.0, 1.0]),
        ("light_att", &[1.0, 0.0, 0.0, 1.0]),
        ("material_ambient", &[1.0, 1.0, 1.0, 1.0]),
        ("material_diffuse", &[1.0, 1.0, 1.0, 1.0]),
    ];
    assert_eq!(values, expected);
    assert!(sub.diagnostics.is_empty());
}

/// A Korean student's program (Korean in comments and in a C string the shaders do not use),
/// saved as UTF-8, CP949, and UTF-16 LE and BE with a byte-order mark (as Visual Studio can):
/// each reads as the same text, with the same shaders at the same lines and columns, and a
/// note says which encoding was assumed when it is not UTF-8.
#[test]
fn korean_programs_in_cp949_and_utf16_read_as_their_utf8_original() {
    let original = load("encodings/korean_utf8.c");
    assert_eq!(original.files[0].encoding, "UTF-8");
    assert!(messages(&original).is_empty(), "{:?}", messages(&original));
    assert!(original.files[0].text.contains("// 조명과 재질 값은 강의 코드와 같다"));
    for (file, encoding, note) in [
        ("korean_cp949.c", "EUC-KR", "read as EUC-KR (CP949)"),
        ("korean_utf16le.c", "UTF-16LE", "read as UTF-16LE"),
        ("korean_utf16be.c", "UTF-16BE", "read as UTF-16BE"),
    ] {
        let sub = load(&format!("encodings/{file}"));
        assert_eq!(sub.files[0].encoding, encoding, "{file}");
        assert_eq!(sub.files[0].text, original.files[0].text, "{file}");
        assert_eq!(names(&sub), ["vsSource", "fsSource"], "{file}");
        let vs = shader(&sub, "vsSource");
        assert_eq!(vs.text, shader(&original, "vsSource").text, "{file}");
        // The line of the file, and the column counted in characters.
        assert_eq!(position_of(&sub, vs, "gl_Position"), (38, 6), "{file}");
        let said = messages(&sub);
        assert!(
            said.len() == 1 && said[0].ends_with(&format!("is not UTF-8; it was {note}")),
            "{file}: {said:?}"
        );
        let pair = intake::pick_pair(&sub, None, None).expect("a pair");
        let program = shadegrade::glsl::compile_program(&sub, pair.vertex, pair.fragment);
        assert!(program.diagnostics.is_empty(), "{file}: {:?}", program.diagnostics);
    }
}

/// A name the C program asks GL for that no shader declares is a typo the student's own
/// machine hides (GL answers -1 and the value is never set): warned at the C line.
#[test]
fn a_location_name_no_shader_declares_is_warned_at_the_c_line() {
    let original = std::fs::read_to_string("submissions/kim_reference.c").unwrap();
    assert!(intake::load(Path::new("submissions/kim_reference.c")).unwrap().diagnostics.is_empty());
    let typos = original
        .replace(r#"(prog, "light_diffuse")"#, r#"(prog, "light_difuse")"#)
        .replace(r#"(prog, "aNormal")"#, r#"(prog, "aNormals")"#);
    let line_of = |needle: &str| typos.lines().position(|line| line.contains(needle)).unwrap();
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("intake-typos");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("main.c"), &typos).unwrap();
    let sub = intake::load(&folder.join("main.c")).unwrap();
    let warned: Vec<(usize, &str)> = sub
        .diagnostics
        .iter()
        .map(|diagnostic| (diagnostic.line as usize, diagnostic.message.as_str()))
        .collect();
    assert_eq!(
        warned,
        [
            (
                line_of("light_difuse") + 1,
                "no shader declares a uniform named `light_difuse`: glGetUniformLocation \
                 returns -1 for it, so on your machine it is never set (a typo?)"
            ),
            (
                line_of("aNormals") + 1,
                "no shader declares an attribute named `aNormals`: glGetAttribLocation returns \
                 -1 for it, so on your machine it is never fed (a typo?)"
            ),
        ]
    );
}

/// The program's own light makes the formula undefined: a direction (w = 0) has no distance,
/// an attenuation of (0, 0, 0) divides by zero. Warned at the line that sets it.
#[test]
fn an_own_light_with_w_zero_or_no_attenuation_is_warned_where_it_is_set() {
    let original = std::fs::read_to_string("submissions/kim_reference.c").unwrap();
    let position = "GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };";
    let attenuation = "GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };";
    assert!(original.contains(position) && original.contains(attenuation), "the data changed");
    let edited = original
        .replace(position, "GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 0.0 };")
        .replace(attenuation, "GLfloat light_att[4] = { 0.0, 0.0, 0.0, 1.0 };");
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("intake-own-light");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("main.c"), &edited).unwrap();
    let sub = intake::load(&folder.join("main.c")).unwrap();
    let set_line = |name: &str| {
        sub.values.iter().find(|value| value.name == name).map(|value| value.line).unwrap()
    };
    let warned: Vec<(u32, &str)> = sub
        .diagnostics
        .iter()
        .map(|diagnostic| (diagnostic.line, diagnostic.message.split(':').next().unwrap()))
        .collect();
    assert_eq!(
        warned,
        [
            (set_line("light_position"), "your program's `light_position` has w = 0"),
            (set_line("light_att"), "your program's `light_att` is (0, 0, 0)"),
        ]
    );
}
