//! Scene files: the DESIGN.md form, defaults, `fit`, and errors at the TOML line.

use std::path::{Path, PathBuf};

use shadegrade::scene::{self, ModelSource, SceneError};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/scene").join(name)
}

/// The error of an invalid scene file as (line, column, message).
fn error_of(name: &str) -> (u32, u32, String) {
    match scene::load(&data(name)) {
        Err(SceneError::Invalid { path, line, column, message }) => {
            assert!(path.ends_with(name), "{path:?}");
            (line, column, message)
        }
        other => panic!("{name}: expected an error at a line, got {other:?}"),
    }
}

#[test]
fn a_lecture_scene_gets_the_defaults_and_a_fit() {
    let scene = scene::load(&data("diffuse_ambient_1.toml")).unwrap();
    assert_eq!(scene.model, ModelSource::Builtin);
    assert_eq!(scene.resolution, [500, 500]);
    assert_eq!(scene.fit, Some(scene::DEFAULT_FIT));
    assert_eq!(scene.uniforms["light_position"], [2.0, 2.0, -2.0, 1.0]);
    assert_eq!(scene.name, "diffuse_ambient_1");
}

#[test]
fn fit_puts_the_whole_model_inside_the_view() {
    let scene = scene::load(&data("diffuse_ambient_1.toml")).unwrap();
    let mesh = scene.load_model().unwrap();
    let uniforms = scene.uniforms_for(&mesh);
    let scale = &uniforms["uscale"];
    let translate = &uniforms["utranslate"];
    let mut largest: f64 = 0.0;
    for position in &mesh.positions {
        // uscale * utranslate * p, with the column-major matrices as glUniformMatrix4fv takes them.
        let translated: Vec<f64> =
            (0..3).map(|axis| f64::from(position[axis]) + translate[12 + axis]).collect();
        for axis in 0..3 {
            let clip = scale[axis * 5] * translated[axis];
            largest = largest.max(clip.abs());
        }
    }
    assert!((largest - scene::DEFAULT_FIT).abs() < 1e-6, "largest coordinate {largest}");
}

#[test]
fn explicit_matrices_turn_fit_off_and_models_resolve_beside_the_file() {
    let scene = scene::load(&data("explicit_transform.toml")).unwrap();
    assert_eq!(scene.fit, None);
    assert_eq!(scene.resolution, [256, 128]);
    assert!(matches!(&scene.model, ModelSource::File(path) if path.ends_with("course_good.obj")));
    // The file's header says 4 vertices and 4 triangles: the tetrahedron of tests/data/model.
    let mesh = scene.load_model().unwrap_or_else(|error| panic!("the model beside it: {error}"));
    assert_eq!((mesh.positions.len(), mesh.triangles.len()), (4, 4));
    assert_eq!(mesh.positions[1], [1.0, 0.0, 0.0]);
}

#[test]
fn errors_name_the_line_and_column() {
    let cases = [
        ("err_unknown_key.toml", 2, "unknown field `light_position`"),
        ("err_length.toml", 3, "has 5 numbers"),
        ("err_nan.toml", 2, "value 2 is not a finite number"),
        ("err_model.toml", 1, "model `missing.obj` not found"),
        ("err_fit_and_transform.toml", 1, "either fit or those uniforms"),
        ("err_resolution.toml", 1, "resolution must be two whole numbers"),
        ("err_syntax.toml", 1, ""),
    ];
    for (name, expected_line, expected_message) in cases {
        let (line, column, message) = error_of(name);
        assert_eq!(line, expected_line, "{name}: {message}");
        assert!(column >= 1);
        assert!(message.contains(expected_message), "{name}: {message}");
    }
}

#[test]
fn the_builtin_rubric_has_the_lectures_scenes_and_the_extra_ones() {
    let rubric = shadegrade::scene::rubric::Rubric::builtin();
    assert_eq!(rubric.name, "hw22");
    for name in [
        "ambient_1",
        "ambient_2",
        "ambient_3",
        "ambient_colored",
        "diffuse",
        "diffuse_ambient_1",
        "diffuse_ambient_2",
        "diffuse_ambient_3",
        "colored",
        "quadratic",
        "off_center",
        "nonuniform_scale",
    ] {
        assert!(rubric.scene(name).is_some(), "scene {name}");
    }
    let lecture = rubric.scene("diffuse_ambient_3").unwrap();
    assert_eq!(lecture.uniforms["light_position"], [1.0, 1.0, -1.0, 1.0]);
    assert_eq!(lecture.uniforms["light_att"], [1.0, 1.0, 0.0, 1.0]);
    // Explicit matrices where the placement matters; fit everywhere else.
    assert_eq!(rubric.scene("off_center").unwrap().fit, None);
    assert_eq!(rubric.scene("diffuse").unwrap().fit, Some(shadegrade::scene::DEFAULT_FIT));
    let ids: Vec<&str> = rubric.checks.iter().map(|check| check.id.as_str()).collect();
    assert_eq!(ids, ["compile", "visibility", "ambient", "diffuse", "attenuation", "naturalness"]);
    assert_eq!(rubric.max_score(), 20.0);
}

#[test]
fn rubric_errors_name_the_line_of_the_scene() {
    let text = "name = \"x\"\n[[scene]]\nname = \"a\"\n[[scene]]\nname = \"a\"\n[scene.uniforms]\nk = [1, 2, 3, 4, 5]\n";
    let error = shadegrade::scene::rubric::parse(Path::new("r.toml"), text).unwrap_err();
    let SceneError::Invalid { line, message, .. } = error else { panic!("{error:?}") };
    assert_eq!(line, 7, "{message}");
    let text = "name = \"x\"\n[[scene]]\nname = \"a\"\n[[scene]]\nname = \"a\"\n";
    let SceneError::Invalid { line, message, .. } =
        shadegrade::scene::rubric::parse(Path::new("r.toml"), text).unwrap_err()
    else {
        panic!()
    };
    assert_eq!((line, message.contains("two scenes")), (5, true), "{message}");
}

#[test]
fn an_undefined_scene_is_an_error_not_a_nan_image() {
    let scene = scene::load(&data("undefined_attenuation.toml")).unwrap();
    let mesh = scene.load_model().unwrap();
    let error = scene.check_defined(&mesh).unwrap_err();
    assert!(
        error.to_string().contains("light_att") || error.to_string().contains("attenuation"),
        "{error}"
    );
    // Every rubric scene is defined on the built-in teapot.
    for scene in &shadegrade::scene::rubric::Rubric::builtin().scenes {
        scene.check_defined(&mesh).unwrap_or_else(|error| panic!("{}: {error}", scene.name));
    }
}

/// A check's Gradescope `visibility`: read from the rubric, `visible` when absent, a wrong
/// word refused at its line, and part of the rubric's hash only when set.
#[test]
fn a_rubric_check_can_be_hidden_until_after_the_due_date() {
    use shadegrade::result::{CheckId, Visibility};
    use shadegrade::scene::rubric::{HW22, Rubric, parse};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("rubric/hw22.toml");
    let builtin = Rubric::builtin();
    assert!(builtin.checks.iter().all(|check| check.visibility == Visibility::Visible));
    let marker = "id = \"attenuation\"\n";
    assert!(HW22.contains(marker));
    let hidden = HW22.replacen(marker, &format!("{marker}visibility = \"after_due_date\"\n"), 1);
    let rubric = parse(&path, &hidden).unwrap();
    assert_eq!(rubric.check(CheckId::Attenuation).unwrap().visibility, Visibility::AfterDueDate);
    assert_eq!(rubric.check(CheckId::Ambient).unwrap().visibility, Visibility::Visible);
    assert_ne!(
        shadegrade::batch::rubric_hash(&rubric),
        shadegrade::batch::rubric_hash(&builtin),
        "a hidden check is another rubric"
    );
    let wrong = HW22.replacen(marker, &format!("{marker}visibility = \"later\"\n"), 1);
    let error = parse(&path, &wrong).unwrap_err();
    let line = HW22[..HW22.find(marker).unwrap()].lines().count() + 2;
    let text = error.to_string();
    assert!(
        text.contains(&format!(":{line}:")) || text.contains(&format!("line {line}")),
        "{text}"
    );
    assert!(text.contains("after_due_date"), "names the words it takes: {text}");
}
