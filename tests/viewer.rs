//! The viewer without its window: the view transform (zoom, pan, linked panes), flip mode,
//! sliders to uniforms, the pixel probe, the submission list, live reload, the workbench that
//! grades and re-renders (on a wgpu adapter: lavapipe does), and kittest snapshots of the
//! check list, probe and slider panels (`tests/snapshots/viewer_*.png`; rendered with wgpu).
//!
//! Update the snapshots with `UPDATE_SNAPSHOTS=1 cargo test viewer`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use eframe::egui::{self, Pos2, Rect, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec4;
use shadegrade::diag::Severity;
use shadegrade::grade::{CheckResult, MistakeResult, Status, SubmissionResult};
use shadegrade::phong::{ProbeSample, ReferenceImage};
use shadegrade::render::Frame;
use shadegrade::result::DiagnosticResult;
use shadegrade::scene::rubric::Rubric;
use shadegrade::viewer::entries::{self, Entry};
use shadegrade::viewer::state::{
    Flip, SceneFrames, Shown, SliderValues, ViewState, ViewTransform, probe,
};
use shadegrade::viewer::watch::FileWatch;
use shadegrade::viewer::workbench::{self, Workbench};
use shadegrade::viewer::{checks_panel, list_panel, probe_panel, sliders_panel};

fn scratch(name: &str) -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer").join(name);
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    folder
}

fn submissions() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions")
}

// ---------------------------------------------------------------------------------------------
// The view transform.

const PANE: Rect = Rect { min: Pos2::new(100.0, 50.0), max: Pos2::new(350.0, 300.0) };
const IMAGE: [u32; 2] = [500, 500];

fn close(a: Pos2, b: Pos2) -> bool {
    (a - b).length() < 1e-3
}

#[test]
fn fitted_view_maps_the_pane_onto_the_whole_image() {
    let view = ViewTransform::default();
    assert_eq!(view.scale(PANE, IMAGE), 0.5);
    assert_eq!(view.image_rect(PANE, IMAGE), PANE);
    assert_eq!(view.pixel_at(PANE, IMAGE, PANE.min), Some([0, 0]));
    assert_eq!(view.pixel_at(PANE, IMAGE, PANE.center()), Some([250, 250]));
    assert_eq!(view.pixel_at(PANE, IMAGE, PANE.max - Vec2::splat(0.01)), Some([499, 499]));
    assert_eq!(view.pixel_at(PANE, IMAGE, PANE.max), None);
    assert_eq!(view.pixel_at(PANE, IMAGE, PANE.min - Vec2::splat(0.01)), None);
    // Row 0 at the top: moving down the screen moves down the rows.
    assert_eq!(view.pixel_at(PANE, IMAGE, PANE.min + Vec2::new(1.0, 10.0)), Some([2, 20]));
}

#[test]
fn a_wide_image_is_letterboxed_and_centred() {
    let view = ViewTransform::default();
    let image = [1000, 500];
    let rect = view.image_rect(PANE, image);
    assert_eq!(rect.width(), 250.0);
    assert_eq!(rect.height(), 125.0);
    assert!(close(rect.center(), PANE.center()));
    assert_eq!(view.pixel_at(PANE, image, PANE.min), None, "above the letterboxed image");
}

#[test]
fn screen_and_image_coordinates_round_trip_at_any_zoom_and_pan() {
    let mut view = ViewTransform::default();
    view.zoom_about(PANE, IMAGE, Pos2::new(140.0, 220.0), 3.7);
    view.pan(PANE, IMAGE, Vec2::new(-31.0, 12.5));
    for point in [Pos2::new(0.0, 0.0), Pos2::new(123.4, 400.2), Pos2::new(500.0, 1.0)] {
        let screen = view.image_to_screen(PANE, IMAGE, point);
        assert!(close(view.screen_to_image(PANE, IMAGE, screen), point), "{point:?}");
    }
}

#[test]
fn zoom_keeps_the_point_under_the_cursor() {
    let mut view = ViewTransform::default();
    let anchor = Pos2::new(130.0, 270.0);
    let before = view.screen_to_image(PANE, IMAGE, anchor);
    view.zoom_about(PANE, IMAGE, anchor, 4.0);
    assert_eq!(view.zoom, 4.0);
    assert_eq!(view.scale(PANE, IMAGE), 2.0);
    assert!(close(view.screen_to_image(PANE, IMAGE, anchor), before));
    // Zooming back out about the same point restores the fitted view.
    view.zoom_about(PANE, IMAGE, anchor, 0.25);
    assert!((view.zoom - 1.0).abs() < 1e-6);
    assert!(view.offset.length() < 1e-3, "{:?}", view.offset);
}

#[test]
fn zoom_is_clamped_and_ignores_nonsense() {
    let mut view = ViewTransform::default();
    view.zoom_about(PANE, IMAGE, PANE.center(), 1e6);
    assert_eq!(view.zoom, 64.0);
    view.zoom_about(PANE, IMAGE, PANE.center(), 1e-9);
    assert_eq!(view.zoom, 0.25);
    let before = view;
    view.zoom_about(PANE, IMAGE, PANE.center(), f32::NAN);
    view.zoom_about(PANE, IMAGE, PANE.center(), 0.0);
    assert_eq!(view, before);
}

#[test]
fn a_drag_moves_the_image_with_the_cursor() {
    let mut view = ViewTransform { zoom: 2.0, offset: Vec2::ZERO };
    let grabbed = Pos2::new(200.0, 100.0);
    let point = view.screen_to_image(PANE, IMAGE, grabbed);
    view.pan(PANE, IMAGE, Vec2::new(30.0, -20.0));
    assert!(close(view.image_to_screen(PANE, IMAGE, point), grabbed + Vec2::new(30.0, -20.0)));
}

#[test]
fn linked_panes_show_the_same_pixel_at_the_same_place() {
    let mut view = ViewTransform::default();
    view.zoom_about(PANE, IMAGE, Pos2::new(300.0, 80.0), 6.0);
    view.pan(PANE, IMAGE, Vec2::new(17.0, -9.0));
    let shift = Vec2::new(258.0, 0.0);
    let other = PANE.translate(shift);
    for screen in [Pos2::new(101.0, 51.0), Pos2::new(222.2, 180.7), Pos2::new(349.0, 299.0)] {
        assert_eq!(view.pixel_at(PANE, IMAGE, screen), view.pixel_at(other, IMAGE, screen + shift));
    }
}

#[test]
fn space_enters_flip_mode_then_alternates() {
    let mut state = ViewState::default();
    assert_eq!(state.flip, Flip::SideBySide);
    state.toggle_flip();
    assert_eq!(state.flip, Flip::OnePane(Shown::Student));
    state.toggle_flip();
    assert_eq!(state.flip, Flip::OnePane(Shown::Reference));
    state.toggle_flip();
    assert_eq!(state.flip, Flip::OnePane(Shown::Student));
}

// ---------------------------------------------------------------------------------------------
// Sliders and uniforms.

fn uniforms(pairs: &[(&str, &[f32])]) -> BTreeMap<String, Vec<f32>> {
    pairs.iter().map(|(name, values)| (name.to_string(), values.to_vec())).collect()
}

#[test]
fn sliders_take_the_scenes_values_and_zero_for_unset() {
    let scene = uniforms(&[
        ("light_position", &[2.0, 2.0, -2.0, 1.0]),
        ("light_ambient", &[0.3, 0.3, 0.3, 1.0]),
        ("light_att", &[1.0, 0.5, 0.25, 1.0]),
        ("uscale", &[0.5; 16]),
    ]);
    let sliders = SliderValues::from_uniforms(&scene);
    assert_eq!(sliders.light_position, [2.0, 2.0, -2.0]);
    assert_eq!(sliders.light_ambient, [0.3, 0.3, 0.3]);
    assert_eq!(sliders.light_att, [1.0, 0.5, 0.25]);
    assert_eq!(sliders.light_diffuse, [0.0; 3]);
    assert_eq!(sliders.apply(&scene), scene, "unchanged sliders give the scene back");
}

#[test]
fn sliders_replace_xyz_and_keep_w_and_everything_else() {
    let scene = uniforms(&[
        ("light_position", &[2.0, 2.0, -2.0, 0.5]),
        ("material_diffuse", &[1.0, 1.0, 1.0, 0.25]),
        ("uscale", &[0.5; 16]),
    ]);
    let mut sliders = SliderValues::from_uniforms(&scene);
    sliders.light_position = [-1.0, 3.0, 0.0];
    sliders.material_diffuse[1] = 0.5;
    sliders.light_att = [1.0, 0.0, 0.2];
    let applied = sliders.apply(&scene);
    assert_eq!(applied["light_position"], [-1.0, 3.0, 0.0, 0.5]);
    assert_eq!(applied["material_diffuse"], [1.0, 0.5, 1.0, 0.25]);
    assert_eq!(applied["uscale"], [0.5; 16]);
    assert_eq!(applied["light_att"], [1.0, 0.0, 0.2, 1.0], "a uniform set by a slider gets w = 1");
    assert!(!applied.contains_key("light_ambient"), "an unset uniform left at zero stays unset");
    assert!(!applied.contains_key("material_ambient"));
}

#[test]
fn slider_ranges_include_the_scenes_value() {
    assert_eq!(SliderValues::range("light_ambient", 0.3), 0.0..=1.0);
    assert_eq!(SliderValues::range("light_ambient", 1.5), 0.0..=1.5);
    assert_eq!(SliderValues::range("light_position", -8.0), -8.0..=5.0);
    assert_eq!(SliderValues::range("light_att", 0.8), 0.0..=2.0);
}

#[test]
fn choosing_a_scene_resets_the_sliders_and_the_probe() {
    let mut state = ViewState {
        sliders: SliderValues { light_att: [9.0; 3], ..Default::default() },
        ..Default::default()
    };
    state.probe = probe(&fixed_frames(), [1, 0]);
    assert!(state.probe.is_some());
    state.select_scene(3, &uniforms(&[("light_att", &[1.0, 0.0, 0.0, 1.0])]));
    assert_eq!(state.scene, 3);
    assert_eq!(state.sliders.light_att, [1.0, 0.0, 0.0]);
    assert_eq!(state.probe, None);
}

// ---------------------------------------------------------------------------------------------
// The probe, on fixed 2 x 2 images.

fn frame(rgba8: [[u8; 4]; 4], color: [[f32; 4]; 4], coverage: [bool; 4]) -> Frame {
    Frame {
        width: 2,
        height: 2,
        rgba8: rgba8.concat(),
        color: color.to_vec(),
        coverage: coverage.to_vec(),
        non_finite: vec![false; 4],
        bounds: shadegrade::render::Bounds::of(&coverage, 2),
        unset_uniforms: Vec::new(),
        initialized_uniforms: Vec::new(),
        unused_values: Vec::new(),
    }
}

fn sample() -> ProbeSample {
    ProbeSample {
        n_dot_l: 0.8,
        distance: 3.0,
        attenuation: 0.25,
        ambient: DVec4::new(0.15, 0.15, 0.15, 1.0),
        diffuse: DVec4::new(0.2, 0.1, 0.0, 0.2),
    }
}

fn fixed_frames() -> SceneFrames {
    let white = [1.0; 4];
    let reference = frame(
        [[255; 4], [89, 64, 38, 255], [255; 4], [255; 4]],
        [white, [0.35, 0.25, 0.15, 1.2], white, white],
        [false, true, false, false],
    );
    let student = frame(
        [[255; 4], [100, 64, 30, 255], [255; 4], [0, 0, 0, 255]],
        [white, [0.392, 0.25, 0.118, 1.0], white, [0.0, 0.0, 0.0, 1.0]],
        [false, true, false, true],
    );
    let cpu_reference = ReferenceImage {
        width: 2,
        height: 2,
        color: vec![DVec4::ONE; 4],
        coverage: vec![false, true, false, false],
        probe: vec![None, Some(sample()), None, None],
        depth: vec![1.0; 4],
        fragment_count: vec![0, 1, 0, 0],
    };
    SceneFrames {
        scene: 0,
        sliders: SliderValues::default(),
        reference,
        student: Ok(student),
        flip: vec![0.0, 0.125, 0.0, 0.9],
        heat_map: vec![0; 16],
        flip_mean: 0.256,
        cpu_reference: Ok(cpu_reference),
    }
}

#[test]
fn probe_reads_both_colours_their_difference_and_the_references_terms() {
    let readout = probe(&fixed_frames(), [1, 0]).expect("inside the image");
    assert_eq!(readout.pixel, [1, 0]);
    assert_eq!(readout.reference.rgba8, [89, 64, 38, 255]);
    assert_eq!(readout.reference.color, [0.35, 0.25, 0.15, 1.2]);
    assert!(readout.reference.covered);
    let student = readout.student.expect("the student has an image");
    assert_eq!(student.rgba8, [100, 64, 30, 255]);
    assert_eq!(readout.difference8, Some([11, 0, -8, 0]));
    let difference = readout.difference.unwrap();
    assert!((difference[0] - 0.042).abs() < 1e-6 && (difference[3] + 0.2).abs() < 1e-6);
    assert_eq!(readout.flip, Some(0.125));
    assert_eq!(readout.terms, Some(sample()));
    assert_eq!(readout.terms_error, None);
}

#[test]
fn probe_off_the_model_has_colours_but_no_terms() {
    let readout = probe(&fixed_frames(), [1, 1]).unwrap();
    assert!(!readout.reference.covered);
    assert!(readout.student.unwrap().covered, "the student drew where the reference did not");
    assert_eq!(readout.difference8, Some([-255, -255, -255, 0]));
    assert_eq!(readout.flip, Some(0.9));
    assert_eq!(readout.terms, None);
    assert_eq!(readout.terms_error, None);
}

#[test]
fn probe_outside_the_image_is_none() {
    assert_eq!(probe(&fixed_frames(), [2, 0]), None);
    assert_eq!(probe(&fixed_frames(), [0, 2]), None);
}

#[test]
fn probe_without_a_student_image_or_cpu_reference_says_so() {
    let mut frames = fixed_frames();
    frames.student = Err("the shaders did not compile".to_owned());
    frames.flip.clear();
    frames.cpu_reference = Err("the attenuation denominator is zero".to_owned());
    let readout = probe(&frames, [1, 0]).unwrap();
    assert_eq!(readout.student, None);
    assert_eq!(readout.difference8, None);
    assert_eq!(readout.flip, None);
    assert_eq!(readout.terms, None);
    assert_eq!(readout.terms_error.as_deref(), Some("the attenuation denominator is zero"));
}

// ---------------------------------------------------------------------------------------------
// The submission list.

fn result(id: &str, path: &Path, score: f64, status: Status) -> SubmissionResult {
    SubmissionResult {
        id: id.to_owned(),
        path: path.to_owned(),
        status,
        score,
        max_score: 20.0,
        checks: Vec::new(),
        mistakes: Vec::new(),
        diagnostics: Vec::new(),
        bindings: Vec::new(),
        review: Vec::new(),
        images: Vec::new(),
        curves: Vec::new(),
        pair: String::new(),
        seconds: 0.0,
        provenance: None,
        student: None,
        overridden: None,
    }
}

#[test]
fn a_class_folder_lists_each_submission_sorted_and_skips_other_files() {
    let class = scratch("class");
    std::fs::write(class.join("zed.c"), "int main() {}").unwrap();
    std::fs::write(class.join("amy.cpp"), "int main() {}").unwrap();
    std::fs::write(class.join("teapot.obj"), "1 0").unwrap();
    std::fs::write(class.join(".hidden.c"), "").unwrap();
    std::fs::create_dir(class.join("bob")).unwrap();
    let listed = entries::entries_of(&class).unwrap();
    let ids: Vec<&str> = listed.iter().map(|entry| entry.id.as_str()).collect();
    assert_eq!(ids, ["amy.cpp", "bob", "zed.c"]);
    assert_eq!(listed[1].path, class.join("bob"));
    assert!(listed.iter().all(|entry| entry.result().is_none()));
    assert_eq!(listed[0].score_text(), "—");
    assert_eq!(listed[0].status_text(), "not graded");
}

#[test]
fn a_folder_with_shader_files_is_one_submission_and_a_file_is_one() {
    let student = scratch("student");
    std::fs::write(student.join("main.c"), "int main() {}").unwrap();
    std::fs::write(student.join("phong.vert"), "void main() {}").unwrap();
    let listed = entries::entries_of(&student).unwrap();
    assert_eq!(listed, [Entry::new("student", &student)]);
    let file = submissions().join("kim_reference.c");
    assert_eq!(entries::entries_of(&file).unwrap(), [Entry::new("kim_reference.c", &file)]);
}

#[test]
fn the_example_class_lists_all_its_students() {
    let listed = entries::entries_of(&submissions()).unwrap();
    let mut files: Vec<String> = std::fs::read_dir(submissions())
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files.len(), 16, "the example class");
    let ids: Vec<&str> = listed.iter().map(|entry| entry.id.as_str()).collect();
    assert_eq!(ids, files);
}

#[test]
fn a_graded_output_folder_shows_the_stored_scores() {
    let out = scratch("graded");
    let batch = shadegrade::grade::BatchResult {
        tool: "shadegrade".to_owned(),
        version: "0".to_owned(),
        rubric: "hw22".to_owned(),
        max_score: 20.0,
        renderer: "test".to_owned(),
        rubric_hash: String::new(),
        backend: "gpu".to_owned(),
        roster: None,
        shard: None,
        submissions: vec![
            result("kim", &submissions().join("kim_reference.c"), 20.0, Status::Graded),
            result("lee", Path::new("nowhere/lee.c"), 0.0, Status::CompileError),
        ],
    };
    std::fs::write(out.join("results.json"), serde_json::to_string(&batch).unwrap()).unwrap();
    let listed = entries::entries_of(&out).unwrap();
    assert_eq!(listed.len(), 2);
    assert_eq!(listed[0].id, "kim");
    assert_eq!(listed[0].score_text(), "20/20");
    assert_eq!(listed[0].status_text(), "graded");
    assert_eq!(listed[1].score_text(), "0/20");
    assert_eq!(listed[1].status_text(), "compile_error");
    assert_eq!(listed[1].path, Path::new("nowhere/lee.c"), "a missing path is kept as stored");

    std::fs::write(out.join("results.json"), "{\"tool\": 3}").unwrap();
    let error = entries::entries_of(&out).unwrap_err().to_string();
    assert!(error.contains("is not a shadegrade results.json"), "{error}");
}

#[test]
fn a_path_that_does_not_exist_is_an_error() {
    let error = entries::entries_of_all(&[PathBuf::from("/no/such/submission.c")]).unwrap_err();
    assert!(error.to_string().starts_with("cannot read /no/such/submission.c"), "{error}");
}

#[test]
fn dropped_paths_join_the_list_once_and_repeated_ids_get_a_suffix() {
    let mut listed = vec![Entry::new("a.c", "one/a.c"), Entry::new("b.c", "one/b.c")];
    assert_eq!(entries::add_unique(&mut listed, vec![Entry::new("a.c", "one/a.c")]), Some(0));
    assert_eq!(listed.len(), 2);
    let added = entries::add_unique(
        &mut listed,
        vec![Entry::new("a.c", "two/a.c"), Entry::new("a.c", "three/a.c")],
    );
    assert_eq!(added, Some(2));
    let ids: Vec<&str> = listed.iter().map(|entry| entry.id.as_str()).collect();
    assert_eq!(ids, ["a.c", "b.c", "a.c-2", "a.c-3"]);
}

// ---------------------------------------------------------------------------------------------
// Live reload.

#[test]
fn the_watch_sees_a_changed_added_or_removed_file_once() {
    let folder = scratch("watch");
    let shader = folder.join("phong.vert");
    std::fs::write(&shader, "void main() {}").unwrap();
    let later = folder.join("later.frag");
    let mut watch = FileWatch::new([folder.join("phong.vert"), later.clone(), shader.clone()]);
    assert_eq!(watch.files().count(), 2, "a file named twice is watched once");
    assert!(!watch.changed_now());

    let file = std::fs::File::options().write(true).open(&shader).unwrap();
    file.set_modified(SystemTime::now() + Duration::from_secs(5)).unwrap();
    assert!(watch.changed_now(), "a new modification time");
    assert!(!watch.changed_now(), "reported once");

    std::fs::write(&later, "void main() {}").unwrap();
    assert!(watch.changed_now(), "a file that appears");
    std::fs::remove_file(&shader).unwrap();
    assert!(watch.changed_now(), "a file that disappears");

    // poll() looks at most once per interval, and a change it does not look at yet is not
    // lost: the next look reports it. Whether this poll came within the interval is measured,
    // not assumed (a loaded machine may take longer between two statements).
    let looked_at = std::time::Instant::now();
    assert!(!watch.changed_now());
    std::fs::write(&shader, "void main() {}").unwrap();
    let polled = watch.poll();
    if looked_at.elapsed() < shadegrade::viewer::watch::POLL_INTERVAL {
        assert!(!polled, "poll looked again within the interval");
    }
    assert_eq!(watch.changed_now(), !polled, "the change is reported once, by poll or after");
    // Once the interval has passed, poll looks.
    std::fs::remove_file(&later).unwrap();
    std::thread::sleep(shadegrade::viewer::watch::POLL_INTERVAL);
    assert!(watch.poll(), "poll looks once the interval has passed");
    assert!(!watch.poll() && !watch.changed_now(), "and reports the change once");
}

// ---------------------------------------------------------------------------------------------
// The workbench (a wgpu adapter: lavapipe on a machine without a GPU).

fn workbench() -> Workbench {
    Workbench::new(Rubric::builtin()).unwrap_or_else(|error| {
        panic!("the viewer's workbench needs a wgpu adapter (lavapipe will do): {error}")
    })
}

#[test]
fn the_workbench_grades_and_re_renders_with_the_sliders() {
    let mut bench = workbench();
    let scenes = bench.scenes();
    let scene = scenes.iter().position(|scene| scene.name == "diffuse_ambient_1").unwrap();
    assert_eq!(scenes[scene].resolution, [500, 500]);

    let before =
        bench.render(scene, &SliderValues::from_uniforms(&scenes[scene].uniforms)).unwrap();
    assert_eq!(before.student.as_ref().unwrap_err(), "no submission is graded yet");
    assert!(before.reference.n_covered() > 10_000);

    let path = submissions().join("kim_reference.c");
    let graded = bench.grade("kim", &path);
    assert_eq!(graded.result.status, Status::Graded);
    assert_eq!(graded.result.score, graded.result.max_score, "{:?}", graded.result.checks);
    assert!(graded.files.contains(&path), "{:?}", graded.files);

    let sliders = SliderValues::from_uniforms(&scenes[scene].uniforms);
    let frames = bench.render(scene, &sliders).unwrap();
    assert_eq!(frames.size(), [500, 500]);
    let student = frames.student.as_ref().expect("the reference student renders");
    // The same program draws the same image: no FLIP error at all.
    assert_eq!(frames.flip_mean, 0.0, "the reference student matches");
    assert_eq!(frames.flip.len(), 500 * 500);
    assert_eq!(frames.heat_map.len(), 500 * 500 * 4);
    assert_eq!(student.rgba8, before.reference.rgba8, "a correct program draws the reference");
    let cpu = frames.cpu_reference.as_ref().expect("the scene is defined");
    assert_eq!(cpu.width, 500);

    // The centre pixel is on the teapot; the probe reads the CPU reference's terms there.
    let readout = probe(&frames, [250, 250]).unwrap();
    let terms = readout.terms.expect("the teapot covers the centre");
    assert!(terms.distance > 0.0 && terms.attenuation == 1.0, "{terms:?}");
    let expected = (terms.ambient + terms.diffuse).x;
    // The f32 render of the f64 terms: measured 2.2e-6 apart, f32 rounding of a colour near 1.
    assert!((f64::from(readout.reference.color[0]) - expected).abs() < 1e-5, "{readout:?}");

    // Moving the light's ambient to zero darkens both images alike.
    let mut dark = sliders;
    dark.light_ambient = [0.0; 3];
    let darker = bench.render(scene, &dark).unwrap();
    let sum = |frame: &Frame| frame.rgba8.iter().map(|&byte| u64::from(byte)).sum::<u64>();
    assert!(sum(&darker.reference) < sum(&frames.reference));
    assert_eq!(darker.student.as_ref().unwrap().rgba8, darker.reference.rgba8);
    assert_eq!(darker.sliders, dark);

    // An undefined value (a zero attenuation denominator) is said, not drawn as NaN.
    let mut undefined = sliders;
    undefined.light_att = [0.0; 3];
    let frames = bench.render(scene, &undefined).unwrap();
    let error = frames.cpu_reference.unwrap_err();
    assert!(error.contains("attenuation") || error.contains("denominator"), "{error}");

    // A mistake is named, and its images differ from the reference's.
    let graded = bench.grade("shin", &submissions().join("shin_attenuation_on_ambient.c"));
    let mistakes: Vec<&str> = graded.result.mistakes.iter().map(|m| m.id.as_str()).collect();
    assert_eq!(mistakes, ["attenuation_on_ambient"]);
    let quadratic = scenes.iter().position(|scene| scene.name == "quadratic").unwrap();
    let frames =
        bench.render(quadratic, &SliderValues::from_uniforms(&scenes[quadratic].uniforms)).unwrap();
    assert!(frames.flip_mean > 0.01, "{}", frames.flip_mean);

    // A submission that does not compile shows the reference and says why there is no image.
    let graded = bench.grade("lee", &submissions().join("lee_missing_semicolon.c"));
    assert_eq!(graded.result.status, Status::CompileError);
    let frames = bench.render(scene, &sliders).unwrap();
    let error = frames.student.unwrap_err();
    assert!(error.contains("compile"), "{error}");
    assert!(frames.flip.is_empty() && frames.heat_map.is_empty());
    assert!(bench.render(scenes.len(), &sliders).is_none(), "no such scene");
}

#[test]
fn the_workbench_compiles_each_submission_once_per_grade_at_the_graders_quality() {
    // Built and driven on this thread, so the compiles counted are the workbench's own.
    let compiled = shadegrade::glsl::programs_compiled_on_this_thread;
    let start = compiled();
    let mut bench = Workbench::with_quality(Rubric::builtin(), shadegrade::grade::Quality::Fast)
        .unwrap_or_else(|error| panic!("the workbench needs a wgpu adapter: {error}"));
    assert_eq!(compiled() - start, 2, "the reference, per vertex and per fragment, once each");
    let scenes = bench.scenes();
    assert_eq!(scenes[0].resolution, [250, 250], "the fast preset's half resolution");
    let before = compiled();
    bench.grade("kim", &submissions().join("kim_reference.c"));
    assert_eq!(compiled() - before, 1, "the submission, once");
    let sliders = SliderValues::from_uniforms(&scenes[0].uniforms);
    for scene in 0..scenes.len() {
        let frames = bench.render(scene, &sliders).unwrap();
        assert_eq!(frames.size(), [250, 250]);
        let student = frames.student.as_ref().unwrap_or_else(|error| panic!("{error}"));
        assert!(student.n_covered() > 0, "scene {scene}: the teapot is drawn");
        assert_eq!(student.rgba8, frames.reference.rgba8, "kim's program draws the reference");
    }
    assert_eq!(compiled() - before, 1, "renders compile nothing: neither side, nor the reference");
}

#[test]
fn a_cpu_workbench_shows_what_the_gpu_workbench_shows() {
    use shadegrade::render::BackendChoice;
    let fast = shadegrade::grade::Quality::Fast;
    let mut cpu = Workbench::with_backend(Rubric::builtin(), fast, BackendChoice::Cpu)
        .unwrap_or_else(|error| panic!("the CPU backend needs no driver: {error}"));
    let mut gpu = Workbench::with_quality(Rubric::builtin(), fast)
        .unwrap_or_else(|error| panic!("the workbench needs a wgpu adapter: {error}"));
    assert!(cpu.renderer_description().contains("CPU"), "{}", cpu.renderer_description());
    let path = submissions().join("seo_light_reversed.c");
    let (cpu_graded, gpu_graded) = (cpu.grade("seo", &path), gpu.grade("seo", &path));
    let (cpu_result, gpu_result) = (&cpu_graded.result, &gpu_graded.result);
    assert_eq!(cpu_result.score, gpu_result.score, "the same score");
    let ids = |result: &shadegrade::result::SubmissionResult| -> Vec<_> {
        result.mistakes.iter().map(|mistake| mistake.id).collect()
    };
    assert_eq!(ids(cpu_result), ids(gpu_result), "the same mistakes");
    assert!(cpu_result.score < 20.0, "seo's reversed light loses points");
    let scenes = cpu.scenes();
    let sliders = SliderValues::from_uniforms(&scenes[0].uniforms);
    let (on_cpu, on_gpu) = (cpu.render(0, &sliders).unwrap(), gpu.render(0, &sliders).unwrap());
    let (student_cpu, student_gpu) = (
        on_cpu.student.as_ref().unwrap_or_else(|error| panic!("{error}")),
        on_gpu.student.as_ref().unwrap_or_else(|error| panic!("{error}")),
    );
    assert!(student_cpu.n_covered() > 0, "the CPU backend draws the teapot live");
    assert_eq!(student_cpu.coverage, student_gpu.coverage, "the same teapot on both");
    let off_by_more_than_one = student_cpu
        .rgba8
        .iter()
        .zip(&student_gpu.rgba8)
        .filter(|(a, b)| a.abs_diff(**b) > 1)
        .count();
    assert_eq!(off_by_more_than_one, 0, "the backends' images agree within one step");
}

#[test]
fn the_legend_runs_from_black_to_yellow() {
    let colours = workbench::legend_colours(16);
    assert_eq!(colours.len(), 16);
    let brightness = |[r, g, b]: [u8; 3]| u32::from(r) + u32::from(g) + u32::from(b);
    assert!(brightness(colours[0]) < 30, "{:?}", colours[0]);
    assert!(brightness(colours[15]) > 500, "{:?}", colours[15]);
    assert!(colours.windows(2).all(|pair| brightness(pair[0]) <= brightness(pair[1]) + 3));
}

// ---------------------------------------------------------------------------------------------
// The panels: interactions without a renderer, snapshots with wgpu.

/// A harness that renders its snapshots with wgpu, after making sure there is an adapter, so
/// that a machine without one fails here and says what to install.
fn snapshot_harness<'a, State>(
    size: Vec2,
    app: impl FnMut(&mut egui::Ui, &mut State) + 'a,
    state: State,
) -> Harness<'a, State> {
    if let Err(error) = shadegrade::render::Renderer::new() {
        panic!("kittest snapshots render with wgpu: {error}");
    }
    Harness::builder().with_size(size).wgpu().build_ui_state(app, state)
}

fn fixed_result() -> SubmissionResult {
    let check = |id: &str, score: f64, max: f64, message: &str| CheckResult {
        id: shadegrade::result::CheckId::from_name(id).unwrap(),
        score,
        max_score: max,
        passed: score >= max,
        message: message.to_owned(),
        failed_scenes: Vec::new(),
        evidence: None,
        visibility: Default::default(),
    };
    SubmissionResult {
        checks: vec![
            check("compile", 4.0, 4.0, "both shaders were found, compile and link"),
            check("visibility", 2.0, 2.0, "the whole teapot is in the window"),
            check("ambient", 1.0, 4.0, "the ambient term is dimmer than k_a L_a where the light is far"),
            check("diffuse", 4.0, 4.0, "the diffuse term matches"),
            check("attenuation", 0.0, 4.0, "the ambient term is attenuated too"),
            check("naturalness", 2.0, 2.0, "smooth, lit from the light's side"),
        ],
        mistakes: vec![MistakeResult {
            id: shadegrade::result::MistakeId::AttenuationOnAmbient,
            message: "the attenuation 1/(a + b d + c d^2) multiplies the ambient term too; the lecture applies it to the diffuse term only".to_owned(),
            evidence: None,
        }],
        diagnostics: vec![DiagnosticResult {
            severity: Severity::Warning,
            file: "shin.c".to_owned(),
            line: 14,
            column: 9,
            message: "`inverse` needs GLSL 1.40".to_owned(),
            rendered: "warning: `inverse` needs GLSL 1.40\n   ┌─ shin.c:14:9\n   │\n14 │ \"  mat4 m = inverse(uscale);\\n\"\n   │           ^^^^^^^ not in #version 130\n".to_owned(),
        }],
        pair: "vertex shader vsSource and fragment shader fsSource".to_owned(),
        curves: fixed_curves(),
        ..result("shin_attenuation_on_ambient.c", Path::new("shin.c"), 13.0, Status::Graded)
    }
}

/// A diffuse curve without the clamp (negative light down to what the window shows) and an
/// attenuation curve of c d in place of c d^2, beside the lecture's.
fn fixed_curves() -> Vec<shadegrade::result::CurveResult> {
    let diffuse = (0..=20)
        .map(|step| {
            let x = -1.0 + f64::from(step) * 0.1;
            (x, f64::max(x, 0.0), Some(f64::max(x, -1.0 / 3.0)))
        })
        .collect();
    let attenuation = (0..=18)
        .map(|step| {
            let d = 1.0 + f64::from(step) * 0.5;
            (d, 1.0 / (1.0 + 0.2 * d + 0.05 * d * d), Some(1.0 / (1.0 + 0.25 * d)))
        })
        .collect();
    vec![
        shadegrade::result::CurveResult {
            quantity: "diffuse".to_owned(),
            input: "l.n".to_owned(),
            formula: "max(l.n, 0)".to_owned(),
            points: diffuse,
        },
        shadegrade::result::CurveResult {
            quantity: "attenuation".to_owned(),
            input: "d".to_owned(),
            formula: "1/(1 + 0.2 d + 0.05 d^2)".to_owned(),
            points: attenuation,
        },
    ]
}

#[test]
fn snapshot_of_the_check_list_panel() {
    let mut harness = snapshot_harness(
        Vec2::new(480.0, 760.0),
        |ui, result: &mut SubmissionResult| {
            checks_panel::show(ui, Some(result));
        },
        fixed_result(),
    );
    harness.run();
    harness.snapshot("viewer_checks_panel");
}

#[test]
fn snapshot_of_the_probe_panel() {
    let mut harness = snapshot_harness(
        Vec2::new(800.0, 400.0),
        |ui, frames: &mut SceneFrames| probe_panel::show(ui, probe(frames, [1, 0]).as_ref()),
        fixed_frames(),
    );
    harness.fit_contents();
    harness.snapshot("viewer_probe_panel");
}

fn scene_sliders() -> SliderValues {
    SliderValues {
        light_position: [2.0, 2.0, -2.0],
        light_ambient: [0.3, 0.3, 0.3],
        light_diffuse: [1.0, 1.0, 1.0],
        material_ambient: [1.0, 0.5, 0.2],
        material_diffuse: [1.0, 0.5, 0.2],
        light_att: [1.0, 0.0, 0.0],
    }
}

#[test]
fn snapshot_of_the_slider_panel() {
    let mut moved = scene_sliders();
    moved.light_att[1] = 0.5;
    let mut harness = snapshot_harness(
        Vec2::new(800.0, 400.0),
        |ui, sliders: &mut SliderValues| {
            sliders_panel::show(ui, sliders, &scene_sliders());
        },
        moved,
    );
    harness.fit_contents();
    harness.snapshot("viewer_slider_panel");
}

#[test]
fn reset_puts_the_scenes_values_back_and_reports_a_change() {
    let mut moved = scene_sliders();
    moved.light_position = [0.0, 4.0, 1.0];
    let mut harness = Harness::new_ui_state(
        |ui, (sliders, changed): &mut (SliderValues, bool)| {
            *changed |= sliders_panel::show(ui, sliders, &scene_sliders());
        },
        (moved, false),
    );
    harness.run();
    assert!(!harness.state().1, "nothing changed before a click");
    harness.get_by_label("Reset to the scene").click();
    harness.run();
    assert_eq!(harness.state().0, scene_sliders());
    assert!(harness.state().1);
}

#[test]
fn clicking_a_submission_chooses_it() {
    let mut listed = vec![Entry::new("kim_reference.c", "kim.c"), Entry::new("lee.c", "lee.c")];
    listed[1].graded = Some(result("lee.c", Path::new("lee.c"), 0.0, Status::CompileError));
    let mut harness = Harness::new_ui_state(
        |ui, (listed, clicked): &mut (Vec<Entry>, Option<usize>)| {
            if let Some(index) = list_panel::show(ui, listed, Some(0), None) {
                *clicked = Some(index);
            }
        },
        (listed, None),
    );
    harness.run();
    harness.get_by_label("lee.c").click();
    harness.run();
    assert_eq!(harness.state().1, Some(1));
}

#[test]
fn the_viewers_error_can_travel_through_anyhow() {
    fn sendable<E: std::error::Error + Send + Sync + 'static>() {}
    sendable::<shadegrade::viewer::ViewerError>();
    let error = shadegrade::viewer::run(shadegrade::viewer::ViewOptions {
        paths: vec![PathBuf::from("/no/such/class")],
        rubric: None,
        backend: shadegrade::render::BackendChoice::Gpu,
    })
    .unwrap_err();
    assert!(error.to_string().starts_with("cannot read /no/such/class"), "{error}");
}

// ---------------------------------------------------------------------------------------------
// The debugger in the viewer.

/// The largest-channel difference summed over a frame pair, as the workbench ranks scenes.
fn difference(student: &Frame, reference: &Frame) -> u64 {
    student
        .rgba8
        .chunks_exact(4)
        .zip(reference.rgba8.chunks_exact(4))
        .map(|(a, b)| (0..3).map(|c| u64::from(a[c].abs_diff(b[c]))).max().unwrap())
        .sum()
}

/// A click's pixel is traced as `shadegrade debug --reference` traces it, with the sliders'
/// values; a pixel off the model names the nearest one; a graded submission opens on the scene
/// it gets most wrong.
#[test]
fn the_workbench_traces_a_clicked_pixel_and_names_the_worst_scene() {
    let mut bench = workbench();
    let scenes = bench.scenes();
    let scene = scenes.iter().position(|scene| scene.name == "diffuse_ambient_1").unwrap();
    let sliders = SliderValues::from_uniforms(&scenes[scene].uniforms);
    assert_eq!(
        bench.debug(scene, &sliders, [250, 250]).unwrap_err(),
        "no submission is graded yet"
    );

    let graded = bench.grade("seo", &submissions().join("seo_light_reversed.c"));
    let worst = graded.worst_scene.expect("a program that draws has a worst scene");
    let differences: Vec<u64> = (0..scenes.len())
        .map(|index| {
            let sliders = SliderValues::from_uniforms(&scenes[index].uniforms);
            let frames = bench.render(index, &sliders).unwrap();
            difference(frames.student.as_ref().unwrap(), &frames.reference)
        })
        .collect();
    assert_eq!(differences[worst], *differences.iter().max().unwrap(), "{differences:?}");
    assert!(differences[worst] > 0);

    let debug = bench.debug(scene, &sliders, [250, 250]).unwrap();
    assert!(debug.covered, "the teapot covers the centre");
    assert_eq!(debug.pixel, [250, 250]);
    let vertex = debug.vertex.as_ref().expect("per-vertex shading traces the vertex stage");
    assert!(
        vertex.lines.iter().any(|line| line.file.ends_with("seo_light_reversed.c")),
        "{vertex:?}"
    );
    let reference = debug.reference.as_ref().expect("the lecture's formula at the pixel");
    let text = shadegrade::report::debug::to_text(&debug, "seo_light_reversed.c");
    assert!(text.contains("the lecture's formula here"), "{text}");

    // The sliders reach the trace: without diffuse light the lecture's diffuse term is 0.
    let mut dark = sliders;
    dark.light_diffuse = [0.0; 3];
    let darker = bench.debug(scene, &dark, [250, 250]).unwrap();
    assert_eq!(darker.reference.as_ref().unwrap().diffuse[..3], [0.0; 3]);
    assert_ne!(reference.diffuse[..3], [0.0; 3]);

    let off = bench.debug(scene, &sliders, [0, 0]).unwrap();
    assert!(!off.covered && off.nearest.is_some(), "{off:?}");
}

/// The debugger panel with `example`'s trace at the centre of diffuse_ambient_1, as snapshot
/// `name`.
fn debugger_panel_snapshot(example: &'static str, name: &str) {
    use shadegrade::viewer::debug_panel::{self, Shown};
    let mut bench = workbench();
    let scenes = bench.scenes();
    let scene = scenes.iter().position(|scene| scene.name == "diffuse_ambient_1").unwrap();
    let sliders = SliderValues::from_uniforms(&scenes[scene].uniforms);
    bench.grade(example, &submissions().join(example));
    let debug = bench
        .debug(scene, &sliders, [250, 250])
        .map(|debug| workbench::Traced::Pixel(Box::new(debug)));
    assert!(debug.is_ok(), "{debug:?}");
    let mut harness = snapshot_harness(
        Vec2::new(900.0, 420.0),
        |ui, debug: &mut Result<_, String>| {
            debug_panel::show(ui, Shown::Traced { path: example, debug })
        },
        debug,
    );
    harness.run();
    harness.snapshot(name);
}

#[test]
fn snapshot_of_the_debugger_panel_for_a_correct_program() {
    debugger_panel_snapshot("kim_reference.c", "viewer_debug_panel_correct");
}

#[test]
fn snapshot_of_the_debugger_panel_for_a_wrong_program() {
    debugger_panel_snapshot("seo_light_reversed.c", "viewer_debug_panel_wrong");
}

/// Before a click the panel says what to do.
#[test]
fn the_debugger_panel_asks_for_a_click_first() {
    use shadegrade::viewer::debug_panel::{self, Shown};
    let mut harness = Harness::builder()
        .with_size(Vec2::new(600.0, 60.0))
        .build_ui(|ui| debug_panel::show(ui, Shown::Nothing));
    harness.run();
    let _ = harness.get_by_label_contains("click a pixel");
}

/// A check's evidence is clickable: the check list's link returns its probe, and the
/// workbench traces that probe (`debug --probe`) with the probe's own values.
#[test]
fn a_checks_evidence_opens_the_debugger_at_its_probe() {
    use shadegrade::viewer::workbench::{DebugTarget, Traced};
    let mut result = fixed_result();
    let attenuation =
        result.checks.iter_mut().find(|check| check.id.as_str() == "attenuation").unwrap();
    attenuation.evidence = Some(shadegrade::result::EvidenceResult {
        probe: "attenuation.d8.1,1,1".to_owned(),
        inputs: BTreeMap::new(),
        expected: vec![0.0; 3],
        got: Some(vec![0.4, 0.3, 0.2]),
        file: None,
        line: None,
        expression: None,
    });
    let mut harness = Harness::builder().with_size(Vec2::new(370.0, 700.0)).build_ui_state(
        |ui, clicked: &mut Option<String>| {
            if let Some(probe) = checks_panel::show(ui, Some(&result)) {
                *clicked = Some(probe);
            }
        },
        None,
    );
    harness.run();
    harness.get_by_label("trace it line by line").click();
    harness.run();
    assert_eq!(harness.state().as_deref(), Some("attenuation.d8.1,1,1"));

    let mut bench = workbench();
    bench.grade("oh", &submissions().join("oh_attenuation_missing.c"));
    let target = DebugTarget::Probe("attenuation.d8.1,1,1".to_owned());
    let Ok(Traced::Probe(traced)) = bench.trace(&target, &SliderValues::default()) else {
        panic!("the probe traces");
    };
    assert_eq!(traced.probe, "attenuation.d8.1,1,1");
    let color = traced.color.unwrap();
    assert!((color[0] - 0.4).abs() < 1e-6, "the program skips the attenuation: {color:?}");
    assert!(traced.expected[0] < 0.01, "the lecture's colour at d = 8: {:?}", traced.expected);
    let unknown = bench.trace(&DebugTarget::Probe("nope".to_owned()), &SliderValues::default());
    assert!(unknown.is_err_and(|error| error.contains("no probe `nope`")));
}
