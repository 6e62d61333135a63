//! `shadegrade debug`: the values of a student's lines at one pixel (the triangle's three
//! vertices and the fragment), against the f64 reference's quantities there; the first NaN on
//! its line; a pixel the model does not cover.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use shadegrade::grade::debug::{PixelDebug, debug_pixel};
use shadegrade::scene::rubric::Rubric;

fn debug_at(path: &Path, scene: &str, pixel: [u32; 2]) -> PixelDebug {
    let rubric = Rubric::builtin();
    let submission = shadegrade::intake::load(path).unwrap();
    let pair = shadegrade::intake::pick_pair(&submission, None, None).unwrap();
    let program = shadegrade::glsl::compile_program(&submission, pair.vertex, pair.fragment);
    assert!(program.linked());
    let bindings = shadegrade::bind::bind(&rubric, &BTreeMap::new(), &program, &submission);
    let prepared = shadegrade::grade::scenes::prepare(rubric.scene(scene).unwrap(), None).unwrap();
    debug_pixel(&submission, &program, &bindings, &prepared, pixel).unwrap()
}

fn shaders(name: &str, vertex: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("debug").join(name);
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("shader.vert"), vertex).unwrap();
    std::fs::write(folder.join("shader.frag"), shadegrade::reference::FRAGMENT_SHADER).unwrap();
    folder
}

/// A traced scalar's values at a triangle's three vertices, weighted as the pixel's fragment
/// gets them: the value the fragment's interpolated input has.
fn weighted(values: &[Option<Vec<f64>>], weights: [f64; 3]) -> f64 {
    values.iter().zip(weights).map(|(value, weight)| value.as_ref().unwrap()[0] * weight).sum()
}

#[test]
fn the_lecture_s_lines_at_a_pixel_carry_the_reference_s_values() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let debug =
        debug_at(&root.join("submissions/kim_reference.c"), "diffuse_ambient_2", [250, 250]);
    assert!(debug.covered, "the teapot covers the image's center");
    let weights = debug.weights.unwrap();
    assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{weights:?}");
    let reference = debug.reference.as_ref().expect("the reference covers it too");
    let vertex = debug.vertex.as_ref().unwrap();
    // `float d = length(...)` at the three vertices, weighted as the pixel's fragment is, is
    // the reference's d there (f32 against f64).
    let line = vertex.lines.iter().find(|line| line.text.contains("float d = length(")).unwrap();
    assert_eq!(line.file, "kim_reference.c");
    let text = std::fs::read_to_string(root.join("submissions/kim_reference.c")).unwrap();
    assert!(text.lines().nth(line.line as usize - 1).unwrap().contains("float d = length("));
    let d = &line.expressions[0];
    assert!(d.expression.starts_with("length("), "{}", d.expression);
    let at_pixel = weighted(&d.values, weights);
    assert!((at_pixel - reference.distance).abs() < 1e-4, "{at_pixel} vs {}", reference.distance);
    // The colour the fragment writes is the reference's.
    let color = debug.color.unwrap();
    for channel in 0..3 {
        assert!(
            (color[channel] - reference.color[channel]).abs() < 1e-4,
            "{color:?} {reference:?}"
        );
    }
    assert!(
        vertex.first_non_finite.is_none()
            && debug.fragment.as_ref().unwrap().first_non_finite.is_none()
    );
    // The text shows the line with its three values.
    let shown = shadegrade::report::debug::to_text(&debug, "kim_reference.c");
    assert!(shown.contains(&format!("{} |", line.line)) && shown.contains("length("), "{shown}");
}

#[test]
fn a_per_fragment_program_is_traced_at_the_pixel() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let debug = debug_at(&root.join("submissions/park_per_fragment.c"), "diffuse", [250, 250]);
    let fragment = debug.fragment.as_ref().unwrap();
    let normalize = fragment
        .lines
        .iter()
        .flat_map(|line| &line.expressions)
        .find(|expression| expression.expression.starts_with("normalize("))
        .expect("the fragment stage normalizes N or L");
    let value = normalize.values[0].as_ref().unwrap();
    let length: f64 = value.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((length - 1.0).abs() < 1e-5, "a normalized vector: {value:?}");
    let reference = debug.reference.as_ref().unwrap();
    let color = debug.color.unwrap();
    // Per-fragment shading against the per-vertex reference: close, not equal.
    assert!((color[0] - reference.color[0]).abs() < 0.05, "{color:?} {reference:?}");
}

#[test]
fn the_first_nan_is_named_at_its_line() {
    let vertex = shadegrade::reference::VERTEX_SHADER.replace(
        "vec3 L = normalize(light_position.xyz - vPosition.xyz);",
        "vec3 L = normalize(light_position.xyz - light_position.xyz);",
    );
    assert_ne!(vertex, shadegrade::reference::VERTEX_SHADER);
    let debug = debug_at(&shaders("nan", &vertex), "diffuse", [250, 250]);
    let trace = debug.vertex.as_ref().unwrap();
    let first = trace.first_non_finite.as_ref().expect("a NaN");
    let line = vertex.lines().position(|line| line.contains("vec3 L = normalize")).unwrap() + 1;
    assert_eq!((first.file.as_str(), first.line), ("shader.vert", line as u32));
    assert!(first.operation.contains("normalize"), "{}", first.operation);
    let marked = trace.lines.iter().find(|l| l.line == line as u32).unwrap();
    assert!(marked.expressions.iter().any(|expression| expression.non_finite));
}

#[test]
fn a_pixel_the_model_does_not_cover_names_the_nearest_one() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let debug = debug_at(&root.join("submissions/kim_reference.c"), "diffuse", [0, 0]);
    assert!(!debug.covered && debug.vertex.is_none());
    let [x, y] = debug.nearest.expect("the teapot is somewhere");
    let near = debug_at(&root.join("submissions/kim_reference.c"), "diffuse", [x, y]);
    assert!(near.covered, "({x}, {y}) is covered");
    let shown = shadegrade::report::debug::to_text(&debug, "kim_reference.c");
    assert!(shown.contains(&format!("the nearest pixel it draws is ({x}, {y})")), "{shown}");
}

#[test]
fn the_command_prints_a_real_mistake_beside_the_lecture_s_formula() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_shadegrade"))
        .args([
            "debug",
            "submissions/seo_light_reversed.c",
            "--scene",
            "diffuse",
            "--pixel",
            "250,250",
            "--reference",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("vertex shader, at vertices"), "{stdout}");
    assert!(stdout.contains("the lecture's formula here"), "{stdout}");
    let json = std::process::Command::new(env!("CARGO_BIN_EXE_shadegrade"))
        .args([
            "debug",
            "submissions/seo_light_reversed.c",
            "--scene",
            "diffuse",
            "--pixel",
            "250,250",
            "--json",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let value: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(value["covered"], true);
    assert!(value["vertex"]["lines"].as_array().is_some_and(|lines| !lines.is_empty()));
}

/// `debug --probe ID` replays the probe a grade's evidence names: the student's lines at the
/// probe's point, their colour as the evidence gives it, and the lecture's colour; a wrong id
/// is refused with examples of the names.
#[test]
fn a_probe_from_the_evidence_is_replayed_line_by_line() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shadegrade"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .output()
            .unwrap()
    };
    let program = "submissions/oh_attenuation_missing.c";
    let checked = run(&["check", program, "--json"]);
    let graded: serde_json::Value = serde_json::from_slice(&checked.stdout).unwrap();
    let evidence = graded["submissions"][0]["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|check| check.get("evidence"))
        .expect("the missing attenuation is shown by a probe")
        .clone();
    let id = evidence["probe"].as_str().unwrap();

    let text = run(&["debug", program, "--probe", id]);
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert_eq!(text.status.code(), Some(0), "{}", String::from_utf8_lossy(&text.stderr));
    assert!(stdout.starts_with(&format!("shadegrade debug: {program}, probe {id}")), "{stdout}");
    assert!(stdout.contains("vertex shader, at the probe's point"), "{stdout}");
    assert!(stdout.contains("NdotL * light_diffuse * material_diffuse ="), "{stdout}");
    assert!(stdout.contains("the lecture's formula here"), "{stdout}");

    let json = run(&["debug", program, "--probe", id, "--json"]);
    let value: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(value["probe"], id);
    let got: Vec<f64> =
        evidence["got"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let color: Vec<f64> =
        value["color"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    for channel in 0..3 {
        assert!((got[channel] - color[channel].clamp(0.0, 1.0)).abs() < 1e-6, "{got:?} {color:?}");
    }
    let expected: Vec<f64> =
        evidence["expected"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    for channel in 0..3 {
        assert!((expected[channel] - value["expected"][channel].as_f64().unwrap()).abs() < 1e-9);
    }

    // The missing attenuation computes nothing a line shows: no line is named.
    assert!(value.get("leaves").is_none(), "{value:#}");
    // A reversed light vector is named at the student's line, in the text and the JSON.
    let reversed = "submissions/seo_light_reversed.c";
    let text = run(&["debug", reversed, "--probe", "diffuse.-0.5"]);
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert!(
        stdout.contains(
            "leaves the lecture's formula: seo_light_reversed.c line 37: \
             `vPosition.xyz - light_position.xyz`"
        ),
        "{stdout}"
    );
    let json = run(&["debug", reversed, "--probe", "diffuse.-0.5", "--json"]);
    let value: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(value["leaves"]["line"], 37, "{value:#}");

    let unknown = run(&["debug", program, "--probe", "no.such.probe"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("no probe `no.such.probe`"));
    let neither = run(&["debug", program]);
    assert_eq!(neither.status.code(), Some(2), "--scene/--pixel or --probe is required");
}

/// `debug --vertex N` traces vertex N of the scene's model through both stages: its vertex
/// values are those a pixel's trace shows for the same vertex, and beside them the lecture's
/// vertex shader there (for the reversed light vector, l.n with the other sign); a vertex past
/// the model's last is refused with the count.
#[test]
fn a_vertex_is_traced_as_a_pixel_trace_shows_it_beside_the_lecture() {
    let run = |args: &[&str]| {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_shadegrade"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .output()
            .unwrap();
        (output.status.code(), output.stdout, String::from_utf8_lossy(&output.stderr).into_owned())
    };
    let program = "submissions/seo_light_reversed.c";
    let (code, stdout, stderr) =
        run(&["debug", program, "--scene", "diffuse", "--pixel", "250,250", "--json"]);
    assert_eq!(code, Some(0), "{stderr}");
    let pixel: serde_json::Value = serde_json::from_slice(&stdout).unwrap();
    let vertex = pixel["vertices"][2].as_u64().unwrap().to_string();
    let value_of = |stage: &serde_json::Value, expression: &str, invocation: usize| {
        stage["lines"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|line| line["expressions"].as_array().unwrap().iter())
            .find(|found| found["expression"] == expression)
            .map(|found| found["values"][invocation].clone())
            .unwrap_or_else(|| panic!("no {expression} in {stage:#}"))
    };
    let (code, stdout, stderr) =
        run(&["debug", program, "--scene", "diffuse", "--vertex", &vertex, "--json"]);
    assert_eq!(code, Some(0), "{stderr}");
    let traced: serde_json::Value = serde_json::from_slice(&stdout).unwrap();
    let position = "uscale * utranslate * aPosition";
    assert_eq!(
        value_of(&traced["vertex_stage"], position, 0),
        value_of(&pixel["vertex"], position, 2)
    );
    let student = value_of(&traced["vertex_stage"], "dot(L, N)", 0)[0].as_f64().unwrap();
    let lecture = traced["reference_n_dot_l"].as_f64().unwrap();
    assert!((student + lecture).abs() < 1e-5, "reversed: {student} against {lecture}");

    let (_, stdout, _) = run(&["debug", program, "--scene", "diffuse", "--vertex", &vertex]);
    let text = String::from_utf8_lossy(&stdout);
    assert!(text.contains(&format!("vertex {vertex} at")), "{text}");
    assert!(text.contains("the lecture's vertex shader here (f64)"), "{text}");

    let (code, _, stderr) = run(&["debug", program, "--scene", "diffuse", "--vertex", "99999"]);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("has 1178 vertices (0 to 1177)"), "{stderr}");
}

/// A student who puts the lighting in a helper with `out` parameters: the trace shows the
/// helper's own lines with their values at each vertex (inlined calls keep their spans), and
/// the result reaching `vColor` is the reference's colour.
#[test]
fn a_helper_with_out_parameters_is_traced_on_its_own_lines() {
    let vertex = "#version 140
in vec4 aPosition;
in vec4 aNormal;
out vec4 vColor;
uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

// the light vector and the distance, in one call
void lightAt(in vec3 p, out vec3 dir, out float dist) {
    vec3 toLight = light_position.xyz - p;
    dist = length(toLight);
    dir = toLight / dist;
}

void main(void) {
    vec4 vPosition = uscale * utranslate * aPosition;
    vec3 N = normalize((transpose(inverse(uscale * utranslate)) * aNormal).xyz);
    vec3 L;
    float d;
    lightAt(vPosition.xyz, L, d);
    float att = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);
    vColor = light_ambient * material_ambient
           + max(dot(L, N), 0.0) * att * light_diffuse * material_diffuse;
    gl_Position = vPosition;
}
";
    let debug = debug_at(&shaders("helper", vertex), "diffuse_ambient_2", [250, 250]);
    assert!(debug.covered);
    let trace = debug.vertex.as_ref().unwrap();
    let line_of =
        |text: &str| vertex.lines().position(|line| line.contains(text)).unwrap() as u32 + 1;
    // Inside the helper: `dist = length(toLight)` at each of the three vertices.
    let inside = trace.lines.iter().find(|line| line.line == line_of("dist = length(toLight)"));
    let inside = inside.unwrap_or_else(|| panic!("the helper's line is traced: {trace:#?}"));
    let length = inside.expressions.iter().find(|e| e.expression == "length(toLight)").unwrap();
    assert!(length.values.iter().all(|value| value.as_ref().is_some_and(|v| v[0] > 0.0)));
    // The distance the helper returns is the reference's at the pixel, weighted as the
    // fragment's inputs are.
    let weights = debug.weights.unwrap();
    let at_pixel = weighted(&length.values, weights);
    let reference = debug.reference.as_ref().unwrap();
    assert!((at_pixel - reference.distance).abs() < 1e-4, "{at_pixel} vs {}", reference.distance);
    let color = debug.color.unwrap();
    for channel in 0..3 {
        assert!(
            (color[channel] - reference.color[channel]).abs() < 1e-4,
            "{color:?} {reference:?}"
        );
    }
}

/// Beside the vertex lines, the lecture's vertex shader at the same three vertices: for the
/// lecture's own program its N, L and d are the values the lines compute, within f32 rounding.
#[test]
fn the_lecture_s_vertex_quantities_line_up_with_the_student_s() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let debug =
        debug_at(&root.join("submissions/kim_reference.c"), "diffuse_ambient_2", [250, 250]);
    let lecture = debug.reference_vertices.as_ref().expect("the triangle's vertices");
    let vertex = debug.vertex.as_ref().unwrap();
    let values = |prefix: &str| -> Vec<Vec<f64>> {
        let expression = vertex
            .lines
            .iter()
            .flat_map(|line| &line.expressions)
            .find(|expression| expression.expression.starts_with(prefix))
            .unwrap_or_else(|| panic!("{prefix}: {vertex:#?}"));
        expression.values.iter().map(|value| value.clone().unwrap()).collect()
    };
    let (n, l, d) =
        (values("normalize(vNormal"), values("normalize(light_position"), values("length("));
    for at in 0..3 {
        for axis in 0..3 {
            assert!((n[at][axis] - lecture[at].normal[axis]).abs() < 1e-5, "N at {at}");
            assert!((l[at][axis] - lecture[at].light[axis]).abs() < 1e-5, "L at {at}");
        }
        assert!((d[at][0] - lecture[at].distance).abs() < 1e-4, "d at {at}");
    }
    let text = shadegrade::report::debug::to_text(&debug, "kim_reference.c");
    assert!(text.contains("the lecture's vertex shader there (f64):\n    N         = ("), "{text}");
}
