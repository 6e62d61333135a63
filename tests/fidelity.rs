//! Fidelity: shadegrade's wgpu render against the machine's real OpenGL (Mesa llvmpipe over
//! EGL, through `tests/gl/glrender.c`) for the same shaders, model and uniform values, in
//! several GLSL dialects. Goal (issue 3): mean channel difference under 0.5/255 and FLIP mean
//! under 0.01 for every case.
//!
//! The C program is built by the test with gcc against Debian's `libegl-dev libgl-dev`
//! (`.ci/run` installs them); without them the test fails and says so.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use shadegrade::intake::{self, Submission};
use shadegrade::model::{self, Mesh};
use shadegrade::render::{AttributeSource, PipelineOptions, RenderInput, Renderer};
use shadegrade::scene::rubric::Rubric;
use shadegrade::{compare, glsl};

/// The goal of issue 3, and the thresholds these tests hold (set on lavapipe vs Mesa llvmpipe
/// GL, Mesa 22.3.6; both rasterize with the same Mesa code, so most cases are exact).
const MAX_MEAN_CHANNEL: f64 = 0.5;
const MAX_FLIP_MEAN: f64 = 0.01;

fn glrender() -> &'static Path {
    static BINARY: OnceLock<PathBuf> = OnceLock::new();
    BINARY.get_or_init(|| {
        let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gl/glrender.c");
        let binary = Path::new(env!("CARGO_TARGET_TMPDIR")).join("glrender");
        let output = Command::new("gcc")
            .args(["-O2", "-Wall", "-o"])
            .arg(&binary)
            .arg(&source)
            .args(["-lEGL", "-lGL", "-lX11"])
            .output()
            .unwrap_or_else(|error| panic!("gcc could not run ({error}): install gcc"));
        assert!(
            output.status.success(),
            "building tests/gl/glrender.c failed; install Debian's libegl-dev libgl-dev libx11-dev \
             (and libegl-mesa0 libgl1-mesa-dri to run it):\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        binary
    })
}

fn renderer() -> &'static Renderer {
    static RENDERER: OnceLock<Renderer> = OnceLock::new();
    RENDERER
        .get_or_init(|| Renderer::new().unwrap_or_else(|error| panic!("no wgpu adapter: {error}")))
}

/// One scene drawn by real OpenGL: the 8-bit image, row 0 at the top.
fn render_with_opengl(
    case: &Case,
    attributes: &[(String, AttributeSource)],
    resolution: [u32; 2],
    background: [f32; 4],
) -> Vec<u8> {
    let name = case.name.replace('/', "_");
    let directory = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fidelity").join(&name);
    std::fs::create_dir_all(&directory).unwrap();
    let (vertex_path, fragment_path) =
        (directory.join("shader.vert"), directory.join("shader.frag"));
    std::fs::write(&vertex_path, &case.vertex).unwrap();
    std::fs::write(&fragment_path, &case.fragment).unwrap();
    let model_path = directory.join("model.txt");
    let mut model_file = std::fs::File::create(&model_path).unwrap();
    model::write_course_format(&case.mesh, &mut model_file).unwrap();
    let mut lines = format!(
        "@resolution {} {}\n@background {} {} {} {}\n",
        resolution[0], resolution[1], background[0], background[1], background[2], background[3]
    );
    for (attribute, source) in attributes {
        match source {
            AttributeSource::Position => {
                lines.push_str(&format!("@attribute {attribute} position\n"))
            }
            AttributeSource::Normal => lines.push_str(&format!("@attribute {attribute} normal\n")),
            AttributeSource::Unfed => {}
        }
    }
    for (uniform, values) in &case.uniforms {
        let numbers: Vec<String> = values.iter().map(|value| format!("{value:.9}")).collect();
        lines.push_str(&format!("{uniform} {}\n", numbers.join(" ")));
    }
    let uniforms_path = directory.join("uniforms.txt");
    std::fs::write(&uniforms_path, lines).unwrap();
    let out = directory.join("opengl.rgba");
    let output = Command::new(glrender())
        .args([&vertex_path, &fragment_path, &model_path, &uniforms_path, &out])
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{name}: real OpenGL failed (needs libegl-mesa0 libgl1-mesa-dri):\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read(out).unwrap()
}

/// The same scene drawn by shadegrade: the 8-bit image, the coverage mask, and how the
/// attributes were bound (so that real OpenGL is fed the same data).
fn render_with_shadegrade(
    submission: &Submission,
    mesh: &Mesh,
    uniforms: &BTreeMap<String, Vec<f32>>,
    resolution: [u32; 2],
    background: [f32; 4],
) -> (Vec<u8>, Vec<bool>, Vec<(String, AttributeSource)>) {
    let pair = intake::pick_pair(submission, None, None).expect("a pair");
    let program = glsl::compile_program(submission, pair.vertex, pair.fragment);
    assert!(program.linked(), "{:?}", program.diagnostics);
    let pipeline = renderer().pipeline(&program, &PipelineOptions::default()).expect("a pipeline");
    let frame = renderer()
        .render(&pipeline, &RenderInput { mesh: mesh.into(), uniforms, resolution, background })
        .expect("a frame");
    let attributes = pipeline
        .attributes()
        .iter()
        .map(|binding| (binding.name.clone(), binding.source))
        .collect();
    (frame.rgba8, frame.coverage, attributes)
}

struct Case {
    name: String,
    vertex: String,
    fragment: String,
    mesh: Mesh,
    uniforms: BTreeMap<String, Vec<f32>>,
}

fn to_f32(values: BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Vec<f32>> {
    values
        .into_iter()
        .map(|(name, values)| (name, values.into_iter().map(|v| v as f32).collect()))
        .collect()
}

/// The mesh scaled into 90% of the view, so that shaders with any matrix names can be drawn
/// with identity matrices.
fn fitted_teapot() -> Mesh {
    let mut mesh = model::builtin_teapot();
    let (scale, translate) = shadegrade::scene::fit_transform(&mesh, 0.9);
    for position in &mut mesh.positions {
        for axis in 0..3 {
            position[axis] =
                ((f64::from(position[axis]) + translate[12 + axis]) * scale[axis * 5]) as f32;
        }
    }
    mesh
}

/// Values for any shader's uniforms: identity matrices, a light up and to the right in front,
/// and colours and coefficients from the name, so both renderers get the same numbers.
fn uniforms_for_any_shader(submission: &Submission) -> BTreeMap<String, Vec<f32>> {
    let pair = intake::pick_pair(submission, None, None).expect("a pair");
    let program = glsl::compile_program(submission, pair.vertex, pair.fragment);
    let mut values = BTreeMap::new();
    for uniform in program.vertex.uniforms.iter().chain(&program.fragment.uniforms) {
        if uniform.name.starts_with("gl_") {
            continue;
        }
        let hash =
            uniform.name.bytes().fold(7u32, |h, b| h.wrapping_mul(31).wrapping_add(u32::from(b)));
        let level = 0.3 + f32::from((hash % 61) as u8) / 100.0;
        let lower = uniform.name.to_ascii_lowercase();
        let numbers: Vec<f32> = match uniform.glsl_type.as_str() {
            "mat4" => glam::Mat4::IDENTITY.to_cols_array().to_vec(),
            "mat3" => glam::Mat3::IDENTITY.to_cols_array().to_vec(),
            "vec4" if lower.contains("pos") => vec![2.0, 2.0, -2.0, 1.0],
            "vec3" if lower.contains("pos") || lower.contains("dir") => vec![2.0, 2.0, -2.0],
            "vec4" => vec![level, level * 0.8, level * 0.6, 1.0],
            "vec3" => vec![level, level * 0.8, level * 0.6],
            "float" if lower.contains("shin") => vec![16.0],
            "float" => vec![level],
            "int" | "bool" => vec![1.0],
            _ => continue,
        };
        values.insert(uniform.name.clone(), numbers);
    }
    values
}

fn shader_files(folder: &str) -> Option<(String, String)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/glsl");
    Some((
        std::fs::read_to_string(path.join(format!("{folder}.vert"))).ok()?,
        std::fs::read_to_string(path.join(format!("{folder}.frag"))).ok()?,
    ))
}

fn submission_of_texts(vertex: &str, fragment: &str) -> Submission {
    intake::from_files(
        Path::new("case"),
        vec![
            shadegrade::source::SourceFile::from_text("case/shader.vert", vertex),
            shadegrade::source::SourceFile::from_text("case/shader.frag", fragment),
        ],
    )
}

fn cases() -> Vec<Case> {
    let rubric = Rubric::builtin();
    let mut cases = Vec::new();
    // The lecture's own shaders (GLSL 1.40, in/out, gl_FragColor) under the rubric's scenes.
    for scene_name in [
        "diffuse_ambient_1",
        "diffuse_ambient_3",
        "colored",
        "quadratic",
        "off_center",
        "nonuniform_scale",
    ] {
        let scene = rubric.scene(scene_name).unwrap();
        let mesh = scene.load_model().unwrap();
        cases.push(Case {
            name: format!("reference/{scene_name}"),
            vertex: shadegrade::reference::VERTEX_SHADER.to_owned(),
            fragment: shadegrade::reference::FRAGMENT_SHADER.to_owned(),
            uniforms: to_f32(scene.uniforms_for(&mesh)),
            mesh,
        });
    }
    // Dialects of the project's own test data: 1.10 (no #version, attribute/varying, a float
    // array uniform), 1.20 with compatibility built-ins, 3.30 core with layouts and a bool
    // uniform initializer, ES 3.00, 1.10 globals initialized from uniforms and varyings, and
    // a `continue` inside a do-while, `&&` and `||` whose right sides have effects, an
    // `inout` argument indexed by a uniform, and `gl_FragCoord` (GL's origin).
    for name in [
        "legacy110",
        "compat120",
        "core330",
        "es300",
        "global_init",
        "do_while",
        "short_circuit",
        "inout_index",
        "fragcoord",
    ] {
        let (vertex, fragment) = shader_files(name).unwrap();
        let submission = submission_of_texts(&vertex, &fragment);
        let mut uniforms = uniforms_for_any_shader(&submission);
        if name == "legacy110" {
            uniforms.insert("light_att".into(), vec![1.0, 0.5, 0.2]);
        }
        cases.push(Case {
            name: format!("glsl/{name}"),
            vertex,
            fragment,
            mesh: fitted_teapot(),
            uniforms,
        });
    }
    // Real submissions from the corpus, when this checkout has it: the KNU HW#22 submission,
    // GLSL 1.20 attribute/varying with gl_FragColor, 1.30 in/out, and 3.30 core.
    let Some(corpus) = crate::support::corpus("fidelity") else { return cases };
    let corpus = corpus.join("submissions");
    for folder in [
        "ChangJin-Lee__GLSL_Shader_teapot__hw22_teapot_render",
        "bricktsre__rubiks_cube__rubik_lighting",
        "FallDownT__CS452-LAB4__lab4_two_lights",
        "dastasio__GLguide__include_rawstring",
    ] {
        let submission = intake::load(&corpus.join(folder)).expect("a corpus folder loads");
        let pair = intake::pick_pair(&submission, None, None).expect("a pair");
        let uniforms = uniforms_for_any_shader(&submission);
        cases.push(Case {
            name: format!("corpus/{}", folder.split("__").next().unwrap_or(folder)),
            vertex: submission.shaders[pair.vertex].text.clone(),
            fragment: submission.shaders[pair.fragment].text.clone(),
            mesh: fitted_teapot(),
            uniforms,
        });
    }
    cases
}

fn check_case(case: &Case) -> compare::Difference {
    let resolution = [256, 256];
    let background = [1.0, 1.0, 1.0, 1.0];
    let submission = submission_of_texts(&case.vertex, &case.fragment);
    let (ours, coverage, attributes) =
        render_with_shadegrade(&submission, &case.mesh, &case.uniforms, resolution, background);
    let theirs = render_with_opengl(case, &attributes, resolution, background);
    assert!(coverage.iter().filter(|&&c| c).count() > 1000, "{}: the model is drawn", case.name);
    let edges = compare::edge_mask(&[&coverage], resolution[0], resolution[1], 1);
    let difference = compare::difference(&theirs, &ours, resolution[0], resolution[1], &edges);
    if difference.n_differing > 0 {
        // For a person to look at: both images side by side in the test's folder.
        let directory = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("fidelity")
            .join(case.name.replace('/', "_"));
        for (image, name) in [(&theirs, "opengl.png"), (&ours, "shadegrade-actual.png")] {
            image::save_buffer(
                directory.join(name),
                image,
                resolution[0],
                resolution[1],
                image::ExtendedColorType::Rgba8,
            )
            .unwrap();
        }
    }
    difference
}

#[test]
fn shadegrade_renders_what_real_opengl_shows_in_every_dialect() {
    let mut table = String::from(
        "case | mean channel (1/255) | FLIP mean | max | max away from edges | pixels differing\n",
    );
    let mut failures = Vec::new();
    for case in cases() {
        let difference = check_case(&case);
        table.push_str(&format!(
            "{} | {:.4} | {:.5} | {} | {} | {}\n",
            case.name,
            difference.mean_channel,
            difference.flip_mean,
            difference.max_channel,
            difference.max_channel_interior,
            difference.n_differing
        ));
        if difference.mean_channel >= MAX_MEAN_CHANNEL || difference.flip_mean >= MAX_FLIP_MEAN {
            failures.push(case.name.clone());
        }
    }
    eprintln!("{table}");
    assert!(failures.is_empty(), "over the goal: {failures:?}\n{table}");
}

#[test]
fn a_broken_render_is_caught_by_the_comparison() {
    // After setting the thresholds: a shader with the wrong normal transform must fail them.
    let rubric = Rubric::builtin();
    let scene = rubric.scene("nonuniform_scale").unwrap();
    let mesh = scene.load_model().unwrap();
    let uniforms = to_f32(scene.uniforms_for(&mesh));
    let wrong = shadegrade::reference::VERTEX_SHADER
        .replace("transpose(inverse(uscale * utranslate))", "uscale * utranslate");
    let resolution = [256, 256];
    let background = [1.0, 1.0, 1.0, 1.0];
    let (right, coverage, _) = render_with_shadegrade(
        &shadegrade::reference::submission(),
        &mesh,
        &uniforms,
        resolution,
        background,
    );
    let (broken, _, _) = render_with_shadegrade(
        &submission_of_texts(&wrong, shadegrade::reference::FRAGMENT_SHADER),
        &mesh,
        &uniforms,
        resolution,
        background,
    );
    let edges = compare::edge_mask(&[&coverage], resolution[0], resolution[1], 1);
    let difference = compare::difference(&right, &broken, resolution[0], resolution[1], &edges);
    assert!(
        difference.mean_channel >= MAX_MEAN_CHANNEL || difference.flip_mean >= MAX_FLIP_MEAN,
        "{difference:?}"
    );
}
