//! A pass/fail pair beside each calibrated threshold of the checks (`src/checks/`) and of
//! diagnosis, each as close to the line as the measured margins allow. The pairs are programs a
//! student could hand in (`tests/data/thresholds/`, each saying what it does), graded as
//! `check` grades them; where no program lands within a pixel of a line, the checks judge the
//! reference's own images with a few pixels changed. Each test's comment gives the values
//! measured (lavapipe, Mesa 22.3.6) and the margin: how far each side of the pair is from its
//! line. The lines are written here as numbers, not read from the constants, so that a moved
//! constant fails a test (`scripts/mutation-check` moves each one).

use std::path::{Path, PathBuf};

use shadegrade::checks::{self, Agreement, CheckOutcome, Evidence, Finding, Remark, SceneEvidence};
use shadegrade::grade::{CheckId, Graded, Grader, MistakeId, Status, SubmissionResult};
use shadegrade::phong::mistakes::CATALOGUE;
use shadegrade::render::{Bounds, Frame};
use shadegrade::scene::rubric::Rubric;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/thresholds").join(name)
}

/// Grades one program of `tests/data/thresholds/` by the pictures alone (these are the image
/// checks' thresholds; the probes' are at the end of this file).
fn grade(name: &str) -> (SubmissionResult, Graded) {
    let (result, graded) = crate::grade::grade_pictures_with_frames(name, &data(name));
    assert_eq!(result.status, Status::Graded, "{name}: {:?}", result.checks);
    (result, graded)
}

/// Runs `f` with the pictures-only grader (not while grading: that takes the same lock).
fn with_grader<T>(f: impl FnOnce(&mut Grader) -> T) -> T {
    let mut grader =
        crate::grade::pictures_grader().lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    f(&mut grader)
}

fn scene_index(grader: &Grader, name: &str) -> usize {
    grader.scenes().iter().position(|prepared| prepared.scene.name == name).expect("a rubric scene")
}

fn outcome(checks: &[CheckOutcome], id: CheckId) -> &CheckOutcome {
    checks.iter().find(|check| check.id == id).expect("the rubric has the check")
}

/// The scenes of a check's findings that name one, in order.
fn failed_scenes(outcome: &CheckOutcome) -> Vec<&str> {
    outcome
        .findings
        .iter()
        .filter_map(|finding| match finding {
            Finding::Colours { scene, .. }
            | Finding::Misplaced { scene, .. }
            | Finding::Faceted { scene, .. }
            | Finding::LitSideAway { scene, .. }
            | Finding::NonFinite { scene, .. } => Some(scene.as_str()),
            _ => None,
        })
        .collect()
}

/// The student's agreement with the closer reference form in one scene, as the checks see it.
fn agreement(frames: &[Frame], scene: &str) -> Agreement {
    with_grader(|grader| {
        let index = scene_index(grader, scene);
        let evidence = SceneEvidence::new(
            &grader.scenes()[index].scene,
            &frames[index],
            &grader.reference_frames()[index],
            &grader.reference_per_fragment_frames()[index],
        );
        checks::best_agreement(&evidence)
    })
}

fn luminance(frame: &Frame, index: usize) -> f64 {
    let pixel = &frame.rgba8[index * 4..index * 4 + 3];
    (0.2126 * f64::from(pixel[0]) + 0.7152 * f64::from(pixel[1]) + 0.0722 * f64::from(pixel[2]))
        / 255.0
}

fn channel_sum(frame: &Frame, index: usize) -> f64 {
    frame.rgba8[index * 4..index * 4 + 3].iter().map(|&c| f64::from(c)).sum()
}

/// attenuation's law test, restated to measure the side that passes: the student's brightness
/// change from diffuse_ambient_1 (b = 0) to diffuse_ambient_2 (b = 1) over the reference's,
/// over the pixels all four images cover where the reference is not saturated. The failing
/// side's finding carries the check's own number, and the tests compare the two.
fn law_ratio(frames: &[Frame]) -> f64 {
    let (first, second, reference) = with_grader(|grader| {
        let first = scene_index(grader, "diffuse_ambient_1");
        let second = scene_index(grader, "diffuse_ambient_2");
        let reference = grader.reference_frames();
        (first, second, [reference[first].clone(), reference[second].clone()])
    });
    let all = [&frames[first], &frames[second], &reference[0], &reference[1]];
    let (mut student, mut lecture) = (0.0, 0.0);
    for index in 0..frames[first].coverage.len() {
        if !all.iter().all(|frame| frame.coverage[index]) || channel_sum(all[2], index) >= 750.0 {
            continue;
        }
        student += channel_sum(all[0], index) - channel_sum(all[1], index);
        lecture += channel_sum(all[2], index) - channel_sum(all[3], index);
    }
    student / lecture
}

/// naturalness' lit-side correlation, restated (see [`law_ratio`]): the correlation of the
/// student's luminance with the reference's in the scene `diffuse`, over the pixels both cover.
fn light_correlation(frames: &[Frame]) -> f64 {
    let (index, reference) = with_grader(|grader| {
        let index = scene_index(grader, "diffuse");
        (index, grader.reference_frames()[index].clone())
    });
    let student = &frames[index];
    let pixels: Vec<usize> = (0..student.coverage.len())
        .filter(|&i| student.coverage[i] && reference.coverage[i])
        .collect();
    let n = pixels.len() as f64;
    let mean = |frame: &Frame| pixels.iter().map(|&i| luminance(frame, i)).sum::<f64>() / n;
    let (mean_student, mean_reference) = (mean(student), mean(&reference));
    let (mut covariance, mut variance_student, mut variance_reference) = (0.0, 0.0, 0.0);
    for &i in &pixels {
        let (a, b) =
            (luminance(student, i) - mean_student, luminance(&reference, i) - mean_reference);
        covariance += a * b;
        variance_student += a * a;
        variance_reference += b * b;
    }
    covariance / (variance_student * variance_reference).sqrt()
}

/// MAX_MEAN_STEP (4 steps): the ambient term weighted by 0.97 and by 0.965. ambient_1 is one
/// uniform grey (128 in the reference), so its mean difference is a whole number of steps:
/// 4.0 (on the line: passes) and 5.0 (one step over: fails); no pixel is off by more than 24,
/// so the mean alone decides. The other ambient scenes stay under the line (at most 3 steps).
/// Margin: 0 and 1 step, as close as whole steps allow.
#[test]
fn the_mean_step_limit_passes_four_steps_darker_and_fails_five() {
    let (result, graded) = grade("ambient_dimmed_970");
    let ambient_1 = agreement(&graded.frames, "ambient_1");
    assert_eq!((ambient_1.mean_step, ambient_1.bad_fraction), (4.0, 0.0), "{ambient_1:?}");
    assert!(outcome(&graded.verdict.checks, CheckId::Ambient).passed);
    assert_eq!(result.score, 20.0);

    let (result, graded) = grade("ambient_dimmed_965");
    let ambient_1 = agreement(&graded.frames, "ambient_1");
    assert_eq!((ambient_1.mean_step, ambient_1.bad_fraction), (5.0, 0.0), "{ambient_1:?}");
    let ambient = outcome(&graded.verdict.checks, CheckId::Ambient);
    assert_eq!(failed_scenes(ambient), ["ambient_1"]);
    assert_eq!((ambient.score, result.score), (3.0, 19.0));
    assert!(result.mistakes.is_empty(), "no catalogue mistake is 3.5% darker ambient light");
}

/// The pixels of a frame that a colour comparison counts: covered, and not within one pixel of
/// the silhouette.
fn interior(frame: &Frame) -> Vec<usize> {
    let edges = shadegrade::compare::edge_mask(&[&frame.coverage], frame.width, frame.height, 1);
    (0..frame.coverage.len()).filter(|&i| frame.coverage[i] && !edges[i]).collect()
}

/// `count` of `pixels`, spread evenly over them.
fn spread(pixels: &[usize], count: usize) -> impl Iterator<Item = usize> + '_ {
    (0..count).map(move |k| pixels[k * pixels.len() / count])
}

/// The reference's own images with ambient_1's image changed by `change`, judged.
fn judge_ambient_1_changed(change: impl Fn(&mut Frame, &[usize])) -> (CheckOutcome, Agreement) {
    let frames = with_grader(|grader| {
        let index = scene_index(grader, "ambient_1");
        let mut frames = grader.reference_frames().to_vec();
        let pixels = interior(&frames[index]);
        change(&mut frames[index], &pixels);
        frames
    });
    let agreement = agreement(&frames, "ambient_1");
    let judged = with_grader(|grader| grader.judge(&frames, None, None));
    (outcome(&judged.checks, CheckId::Ambient).clone(), agreement)
}

/// MAX_BAD_FRACTION (2%) and BAD_STEP (24 steps), on ambient_1 as the reference draws it with
/// stray pixels. No program lands within a pixel of these lines, so the pixels are changed in
/// the image. White stray pixels (127 steps off): exactly 2% of the compared pixels passes, one
/// more fails, while the mean stays under 3 steps. Pixels 24 steps off are not bad and 25 are:
/// 3% of the pixels off by 24 in red passes, by 25 fails. Margin: one pixel, one step.
#[test]
fn the_bad_pixel_rule_passes_two_percent_of_stray_pixels_and_fails_one_more() {
    let (untouched, agreement) = judge_ambient_1_changed(|_, _| {});
    assert!(untouched.passed);
    let n = agreement.n_pixels;
    let two_percent = n * 2 / 100;
    assert!(two_percent > 100, "a few hundred stray pixels: {n} compared");
    let white = |count: usize| {
        move |frame: &mut Frame, pixels: &[usize]| {
            assert_eq!(pixels.len(), n, "the pixels the comparison counts");
            for index in spread(pixels, count) {
                frame.rgba8[index * 4..index * 4 + 3].fill(255);
            }
        }
    };
    let (ambient, agreement) = judge_ambient_1_changed(white(two_percent));
    assert!(ambient.passed, "2% stray pixels: {agreement:?}");
    let (ambient, agreement) = judge_ambient_1_changed(white(two_percent + 1));
    assert!(!ambient.passed && agreement.mean_step < 3.0, "one more: {agreement:?}");
    assert_eq!(failed_scenes(&ambient), ["ambient_1"]);
    assert_eq!(agreement.bad_fraction, (two_percent + 1) as f64 / n as f64);

    let redder = |steps: u8| {
        move |frame: &mut Frame, pixels: &[usize]| {
            for index in spread(pixels, pixels.len() * 3 / 100) {
                frame.rgba8[index * 4] += steps;
            }
        }
    };
    let (ambient, agreement) = judge_ambient_1_changed(redder(24));
    assert!(ambient.passed && agreement.bad_fraction == 0.0, "24 steps: {agreement:?}");
    let (ambient, agreement) = judge_ambient_1_changed(redder(25));
    assert!(!ambient.passed && agreement.bad_fraction > 0.029, "25 steps: {agreement:?}");
}

/// MAX_LAW_ERROR (0.1): the linear coefficient b weighted by 0.68 and by 0.66, a law wrong in
/// one coefficient. Measured ratios of the student's darkening from b = 0 to b = 1 to the
/// reference's: 0.9015 (passes by 0.0015) and 0.8931 (fails by 0.0069). Both lose the same
/// attenuation scenes, so the law's part (a fifth of the check) is the difference between them.
#[test]
fn the_law_test_passes_a_linear_term_weighted_by_0_68_and_fails_0_66() {
    let law_part = |outcome: &CheckOutcome| {
        outcome.findings.iter().find_map(|finding| match finding {
            Finding::LawOff { ratio } => Some(*ratio),
            Finding::LawIgnored => Some(0.0),
            _ => None,
        })
    };
    let (_, passing) = grade("law_linear_68");
    let ratio = law_ratio(&passing.frames);
    assert!((0.9..0.905).contains(&ratio), "{ratio}");
    let attenuation_passing = outcome(&passing.verdict.checks, CheckId::Attenuation);
    assert_eq!(law_part(attenuation_passing), None, "{attenuation_passing:?}");

    let (_, failing) = grade("law_linear_66");
    let attenuation_failing = outcome(&failing.verdict.checks, CheckId::Attenuation);
    let ratio = law_part(attenuation_failing).expect("the law test fails");
    assert!((0.89..0.9).contains(&ratio), "{ratio}");
    assert!((ratio - law_ratio(&failing.frames)).abs() < 1e-9, "the restated law is the check's");
    assert_eq!(failed_scenes(attenuation_passing), failed_scenes(attenuation_failing));
    assert_eq!(attenuation_passing.score - attenuation_failing.score, 0.8);
}

/// MIN_OVERLAP (0.97): y squashed by 490/500 and by 488/500 ("the window was not square").
/// Measured intersection over union in the three visibility scenes: 0.9727 to 0.9747 (passes
/// by 0.0027 at least) and 0.9666 to 0.9698 (fails by 0.0002 at least).
#[test]
fn the_overlap_limit_passes_a_silhouette_squashed_by_2_percent_and_fails_2_4() {
    let overlaps = |graded: &Graded| -> Vec<f64> {
        with_grader(|grader| {
            ["diffuse_ambient_1", "off_center", "nonuniform_scale"]
                .map(|scene| {
                    let index = scene_index(grader, scene);
                    checks::visibility::overlap(
                        &graded.frames[index],
                        &grader.reference_frames()[index],
                    )
                })
                .to_vec()
        })
    };
    let (_, passing) = grade("aspect_490");
    let overlap = overlaps(&passing);
    assert!(overlap.iter().all(|&o| (0.97..0.976).contains(&o)), "{overlap:?}");
    assert!(outcome(&passing.verdict.checks, CheckId::Visibility).passed);

    let (_, failing) = grade("aspect_488");
    let overlap = overlaps(&failing);
    assert!(overlap.iter().all(|&o| (0.964..0.97).contains(&o)), "{overlap:?}");
    let visibility = outcome(&failing.verdict.checks, CheckId::Visibility);
    assert_eq!(failed_scenes(visibility), ["diffuse_ambient_1", "off_center", "nonuniform_scale"]);
    assert!(visibility.findings.iter().all(|f| matches!(f, Finding::Misplaced { .. })));
}

fn faceted(graded: &Graded) -> Option<f64> {
    outcome(&graded.verdict.checks, CheckId::Naturalness).findings.iter().find_map(|finding| {
        match finding {
            Finding::Faceted { fraction, .. } => Some(*fraction),
            _ => None,
        }
    })
}

/// MAX_EXTRA_EDGES (0.6% of neighbouring pixel pairs): toon shading with 6 and with 7 levels a
/// channel. Measured extra edges in diffuse_ambient_1 (pairs where the reference is clipped at
/// 255 left out, even ramps not counted): 0.0053 (passes by 0.0007) and 0.0072 (fails by
/// 0.0012); flat shading 0.024. (Before the clipped pairs were left out: 0.0039 and 0.0053
/// against a line at 0.005. The bands do not grow steadily with the levels, so whole levels
/// are as close as programs get.)
#[test]
fn the_facet_limit_passes_six_toon_levels_and_fails_seven() {
    let (_, passing) = grade("toon_6_levels");
    assert_eq!(faceted(&passing), None);
    let extra = with_grader(|grader| {
        let index = scene_index(grader, "diffuse_ambient_1");
        let student = &passing.frames[index];
        checks::naturalness::extra_edges(student, &grader.reference_frames()[index]).min(
            checks::naturalness::extra_edges(
                student,
                &grader.reference_per_fragment_frames()[index],
            ),
        )
    });
    assert!((0.005..0.006).contains(&extra), "{extra}");
    let (_, failing) = grade("toon_7_levels");
    let extra = faceted(&failing).expect("seven levels look faceted");
    assert!((0.006..0.008).contains(&extra), "{extra}");
}

/// A covered 64 x 64 frame of one grey, with `change` applied to its pixels (RGBA).
fn grey_frame(change: impl Fn(usize, usize, &mut [u8])) -> Frame {
    let side = 64usize;
    let mut rgba8 = vec![100u8; side * side * 4];
    for (index, pixel) in rgba8.chunks_exact_mut(4).enumerate() {
        pixel[3] = 255;
        change(index % side, index / side, pixel);
    }
    Frame {
        width: side as u32,
        height: side as u32,
        rgba8,
        color: Vec::new(),
        coverage: vec![true; side * side],
        non_finite: vec![false; side * side],
        bounds: Some(Bounds { x0: 0, y0: 0, x1: side as u32, y1: side as u32 }),
        unset_uniforms: Vec::new(),
        initialized_uniforms: Vec::new(),
        unused_values: Vec::new(),
    }
}

/// EDGE_STEP (2 steps): a neighbouring step counts as an edge above 2 steps. On a flat grey
/// reference, a student image with every eighth column brighter by 2 steps has no extra edges;
/// by 3 steps, its 960 stripe borders (of 8064 neighbouring pairs) are all edges and the facet
/// test fails. Margin: one step.
#[test]
fn a_step_of_two_is_smooth_and_a_step_of_three_is_an_edge() {
    let rubric = Rubric::builtin();
    let scene = rubric.scenes.iter().find(|scene| scene.name == "diffuse_ambient_1").unwrap();
    let reference = grey_frame(|_, _, _| {});
    let facets = |steps: u8| {
        let student = grey_frame(|x, _, pixel| {
            if x % 8 == 0 {
                pixel[..3].iter_mut().for_each(|c| *c += steps);
            }
        });
        let evidence = Evidence {
            scenes: vec![SceneEvidence::new(scene, &student, &reference, &reference)],
            own_values: None,
            probes: None,
        };
        let outcomes = checks::run(&rubric.checks, &evidence);
        let naturalness = outcome(&outcomes, CheckId::Naturalness);
        naturalness.findings.iter().find_map(|finding| match finding {
            Finding::Faceted { fraction, .. } => Some(*fraction),
            _ => None,
        })
    };
    assert_eq!(facets(2), None);
    assert_eq!(facets(3), Some(960.0 / 8064.0));

    // A ramp of three steps a pixel where the reference is flat (negative light on the dark
    // side, a colour the reference clips) steps evenly: not an edge.
    let ramp = grey_frame(|x, _, pixel| pixel[..3].iter_mut().for_each(|c| *c = 40 + 3 * x as u8));
    let evidence = Evidence {
        scenes: vec![SceneEvidence::new(scene, &ramp, &reference, &reference)],
        own_values: None,
        probes: None,
    };
    let outcomes = checks::run(&rubric.checks, &evidence);
    assert!(
        !outcome(&outcomes, CheckId::Naturalness)
            .findings
            .iter()
            .any(|finding| matches!(finding, Finding::Faceted { .. })),
        "{outcomes:?}"
    );
}

/// A correct program that clamps its colour per vertex (as legacy GL clamps `gl_FrontColor`)
/// shades smoothly where the reference, clamped per pixel, is flat at 255: those pairs say
/// nothing of smoothness and are left out (it lost naturalness' facet quarter before).
#[test]
fn a_colour_clamped_per_vertex_is_not_faceted() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mistakes/control_clamp_vec3.c");
    let (result, graded) = crate::grade::grade_pictures_with_frames("control_clamp_vec3", &path);
    assert_eq!(faceted(&graded), None, "{:?}", result.checks);
}

fn lit_side_away(graded: &Graded) -> Option<f64> {
    outcome(&graded.verdict.checks, CheckId::Naturalness).findings.iter().find_map(|finding| {
        match finding {
            Finding::LitSideAway { correlation, .. } => Some(*correlation),
            _ => None,
        }
    })
}

/// MIN_LIGHT_CORRELATION (0.5): the light vector from a light hard-coded at (-0.4, 2, -2) and at
/// (-0.45, 2, -2) instead of (2, 2, -2). Measured correlation with the reference's brightness in
/// the scene `diffuse`: 0.507 (passes by 0.007) and 0.486 (fails by 0.014).
#[test]
fn the_lit_side_test_passes_a_light_at_minus_0_4_and_fails_minus_0_45() {
    let (_, passing) = grade("light_fixed_m040");
    assert_eq!(lit_side_away(&passing), None);
    let correlation = light_correlation(&passing.frames);
    assert!((0.5..0.51).contains(&correlation), "{correlation}");
    let (_, failing) = grade("light_fixed_m045");
    let correlation = lit_side_away(&failing).expect("the lit side faces away");
    assert!((0.48..0.5).contains(&correlation), "{correlation}");
    assert!((correlation - light_correlation(&failing.frames)).abs() < 1e-9);
}

fn own_finding(graded: &Graded) -> Option<Finding> {
    outcome(&graded.verdict.checks, CheckId::Naturalness)
        .findings
        .iter()
        .find(|finding| finding.is_about_own_values())
        .cloned()
}

/// The darkest channel value of the covered pixels of a frame.
fn darkest(frame: &Frame) -> u8 {
    (0..frame.coverage.len())
        .filter(|&i| frame.coverage[i])
        .flat_map(|i| frame.rgba8[i * 4..i * 4 + 3].iter().copied())
        .min()
        .expect("something is drawn")
}

/// DARK_LIMIT (13/255): the student's own light from the side and behind (3, 0, 1), with ambient
/// light 0.047 and 0.051: the unlit side, most of the teapot as seen, is 12/255 (nearly black:
/// fails) and 13/255 (passes). Measured: the dark part is 0.68 of the teapot, over
/// MAX_LOST_FRACTION (0.6) by 0.08; the contrast of both is 0.32. Margin: one step each side.
#[test]
fn the_own_values_dark_limit_fails_12_of_255_and_passes_13() {
    let (result, failing) = grade("own_dark_12.c");
    assert_eq!(darkest(failing.own_values.as_ref().expect("own values")), 12);
    match own_finding(&failing) {
        Some(Finding::OwnDark { fraction }) => {
            assert!((0.65..0.72).contains(&fraction), "{fraction}")
        }
        other => panic!("nearly black: {other:?}"),
    }
    assert_eq!(result.score, 19.5);
    let (result, passing) = grade("own_dark_13.c");
    assert_eq!(darkest(passing.own_values.as_ref().expect("own values")), 13);
    assert_eq!(own_finding(&passing), None);
    assert_eq!(result.score, 20.0);
}

/// MIN_CONTRAST (0.1 from the 5th to the 95th brightness percentile): the lecture's ambient 0.3
/// with the student's own faint diffuse light 0.1 and 0.11. Measured contrast: 0.0941 (fails by
/// 0.006) and 0.1059 (passes by 0.006).
#[test]
fn the_own_values_contrast_limit_fails_a_diffuse_light_of_0_1_and_passes_0_11() {
    let (_, failing) = grade("own_faint_010.c");
    match own_finding(&failing) {
        Some(Finding::OwnFlat { contrast }) => {
            assert!((0.09..0.1).contains(&contrast), "{contrast}")
        }
        other => panic!("too flat: {other:?}"),
    }
    let (_, passing) = grade("own_faint_011.c");
    assert_eq!(own_finding(&passing), None);
}

/// The reference's image of diffuse_ambient_1 as the student's own-values image, with its
/// saturated pixels dimmed to 240 and then `count` covered pixels set to `value` in every
/// channel; judged with the reference's images of every rubric scene.
fn judge_own_values(count: usize, value: u8) -> (Option<Finding>, usize) {
    with_grader(|grader| {
        let frames = grader.reference_frames().to_vec();
        let mut own = frames[scene_index(grader, "diffuse_ambient_1")].clone();
        let covered: Vec<usize> = (0..own.coverage.len()).filter(|&i| own.coverage[i]).collect();
        for &index in &covered {
            for channel in &mut own.rgba8[index * 4..index * 4 + 3] {
                *channel = (*channel).min(240);
            }
        }
        for &index in &covered[..count] {
            own.rgba8[index * 4..index * 4 + 3].fill(value);
        }
        let judged = grader.judge(&frames, Some(&own), None);
        let naturalness = outcome(&judged.checks, CheckId::Naturalness);
        let finding = naturalness.findings.iter().find(|f| f.is_about_own_values()).cloned();
        (finding, covered.len())
    })
}

/// BRIGHT_LIMIT (250/255) and MAX_LOST_FRACTION (60% of the teapot), on an own-values image made
/// from the reference's (no own values the lecture's program takes land on a line within a
/// pixel): 70% of the teapot at 250 in every channel passes and at 251 is blown out; exactly 60%
/// of the teapot blown out to 255 passes, one pixel more fails. The rest keeps the reference's
/// shading, so the contrast never decides. Margin: one step, one pixel.
#[test]
fn the_own_values_blown_out_test_passes_250_and_60_percent_and_fails_one_more() {
    let (_, covered) = judge_own_values(0, 0);
    let seventy = covered * 7 / 10;
    assert_eq!(judge_own_values(seventy, 250).0, None);
    assert!(matches!(judge_own_values(seventy, 251).0, Some(Finding::OwnBlownOut { .. })));
    let sixty = covered * 3 / 5;
    assert_eq!(judge_own_values(sixty, 255).0, None);
    match judge_own_values(sixty + 1, 255).0 {
        Some(Finding::OwnBlownOut { fraction }) => {
            assert_eq!(fraction, (sixty + 1) as f64 / covered as f64);
        }
        other => panic!("blown out: {other:?}"),
    }
}

/// The NaN path: the constant term a left out of the attenuation, so that the lecture's b = c = 0
/// scenes divide by zero (NaN on the unlit side, where max(l.n, 0) = 0, and +Inf on the lit
/// side), is named `nan_output` however its picture looks; the same law kept away from zero
/// computes no NaN and is not.
#[test]
fn a_division_by_zero_is_named_nan_output_and_its_guarded_twin_is_not() {
    let (result, graded) = grade("nan_no_constant_term");
    assert_eq!(result.mistakes.len(), 1, "{:?}", result.mistakes);
    assert_eq!(result.mistakes[0].id, MistakeId::NanOutput);
    let naturalness = outcome(&graded.verdict.checks, CheckId::Naturalness);
    let pixels: Vec<usize> = naturalness
        .findings
        .iter()
        .filter_map(|finding| match finding {
            Finding::NonFinite { pixels, .. } => Some(*pixels),
            _ => None,
        })
        .collect();
    assert_eq!(pixels.len(), 1, "one finding for the first scene with NaN: {naturalness:?}");
    let counted = graded.frames[0]
        .coverage
        .iter()
        .zip(&graded.frames[0].non_finite)
        .filter(|(covered, non_finite)| **covered && **non_finite)
        .count();
    assert_eq!(pixels[0], counted, "ambient_1, the first scene, is NaN wherever drawn");
    assert_eq!(counted, graded.frames[0].n_covered());

    let (result, graded) = grade("nan_guarded");
    assert!(graded.frames.iter().all(|frame| !frame.non_finite.contains(&true)));
    let naturalness = outcome(&graded.verdict.checks, CheckId::Naturalness);
    assert!(!naturalness.findings.iter().any(|f| matches!(f, Finding::NonFinite { .. })));
    assert!(result.mistakes.iter().all(|mistake| mistake.id != MistakeId::NanOutput));
}

/// diagnose's distance, restated: the mean channel difference over the pixels either frame
/// covers, summed over the scenes.
fn distance(student: &[Frame], other: &[Frame]) -> f64 {
    student
        .iter()
        .zip(other)
        .map(|(a, b)| {
            let (mut sum, mut n) = (0u64, 0u64);
            for i in 0..a.coverage.len() {
                if a.coverage[i] || b.coverage[i] {
                    n += 1;
                    sum += (0..3)
                        .map(|c| u64::from(a.rgba8[i * 4 + c].abs_diff(b.rgba8[i * 4 + c])))
                        .sum::<u64>();
                }
            }
            sum as f64 / (3 * n.max(1)) as f64
        })
        .sum()
}

/// The images of the catalogue's variant for `mistake`.
fn variant_frames(mistake: MistakeId) -> Vec<Frame> {
    let variant = CATALOGUE.iter().find(|m| m.id == mistake).expect("in the catalogue");
    let (vertex, fragment) = variant.shaders();
    crate::grade::grade_shaders_with_frames(mistake.as_str(), &vertex, &fragment).1.frames
}

fn remark(result: &Graded) -> Option<&Remark> {
    result.verdict.checks.iter().find(|check| !check.passed).and_then(|check| check.remark.as_ref())
}

/// Diagnosis' per-scene limit (a variant within 6 steps a scene, 72 over the 12 scenes): two
/// mistakes at once, no attenuation and the ambient term weighted by 0.88 or by 0.89. Measured
/// distance to the attenuation_missing variant: 75.2 (unexplained, over the line by 3.2) and
/// 69.5 (named, under it by 2.5); to the reference about 295, so the ratio limit (half of it)
/// does not decide.
#[test]
fn two_mistakes_at_once_stay_unexplained_unless_one_is_small() {
    let missing = variant_frames(MistakeId::AttenuationMissing);
    let reference = with_grader(|grader| grader.reference_frames().to_vec());
    let (result, unexplained) = grade("two_mistakes_88");
    assert!(result.mistakes.is_empty(), "{:?}", result.mistakes);
    assert_eq!(remark(&unexplained), Some(&Remark::Unexplained));
    let first_failing = result.checks.iter().find(|check| !check.passed).unwrap();
    assert!(first_failing.message.contains("no single common mistake explains"));
    let to_variant = distance(&unexplained.frames, &missing);
    assert!((72.0..78.0).contains(&to_variant), "{to_variant}");
    assert!(distance(&unexplained.frames, &reference) > 2.0 * 78.0);

    let (result, named) = grade("two_mistakes_89");
    let mistakes: Vec<MistakeId> = result.mistakes.iter().map(|m| m.id).collect();
    assert_eq!(mistakes, [MistakeId::AttenuationMissing]);
    assert_eq!(remark(&named), None);
    let to_variant = distance(&named.frames, &missing);
    assert!((66.0..72.0).contains(&to_variant), "{to_variant}");
}

/// Diagnosis' ratio limit (a variant at most half as far as the reference): the quadratic term
/// with d^1.5 and d^1.45, between the lecture's d^2 and attenuation_wrong_formula's d. Measured
/// distance to that variant over distance to the reference: 0.593 (unexplained, over the line
/// by 0.093) and 0.475 (named, under it by 0.025); both are under 30 of the per-scene limit's 72,
/// so that limit does not decide.
#[test]
fn a_law_between_two_is_named_only_when_much_closer_to_the_mistake() {
    let wrong_formula = variant_frames(MistakeId::AttenuationWrongFormula);
    let reference = with_grader(|grader| grader.reference_frames().to_vec());
    let ratio = |graded: &Graded| {
        let to_variant = distance(&graded.frames, &wrong_formula);
        assert!(to_variant < 30.0, "{to_variant}");
        to_variant / distance(&graded.frames, &reference)
    };
    let (result, unexplained) = grade("law_power_150");
    assert!(result.mistakes.is_empty(), "{:?}", result.mistakes);
    assert_eq!(remark(&unexplained), Some(&Remark::Unexplained));
    let measured = ratio(&unexplained);
    assert!((0.5..0.6).contains(&measured), "{measured}");

    let (result, named) = grade("law_power_145");
    let mistakes: Vec<MistakeId> = result.mistakes.iter().map(|m| m.id).collect();
    assert_eq!(mistakes, [MistakeId::AttenuationWrongFormula]);
    let measured = ratio(&named);
    assert!((0.4..0.5).contains(&measured), "{measured}");
}

/// A program that declares none of the course's names (Angel's textbook shaders): graded, no
/// mistake named, and the first failing check names scene values the shaders never see. (Today
/// it names those of the first scene, ambient_1, only: light_ambient, light_att,
/// material_ambient and the transform; which of them is not pinned here.)
#[test]
fn a_program_without_the_course_names_is_told_what_it_does_not_declare() {
    let (result, graded) = grade("angel_names");
    assert!(result.mistakes.is_empty(), "{:?}", result.mistakes);
    let course_names = [
        "light_ambient",
        "light_att",
        "light_diffuse",
        "light_position",
        "material_ambient",
        "material_diffuse",
        "uscale",
        "utranslate",
    ];
    match remark(&graded) {
        Some(Remark::Undeclared(names)) => {
            assert!(names.iter().any(|name| name == "light_ambient"), "{names:?}");
            assert!(names.iter().all(|name| course_names.contains(&name.as_str())), "{names:?}");
        }
        other => panic!("the remark: {other:?}"),
    }
    let first_failing = result.checks.iter().find(|check| !check.passed).unwrap();
    assert!(
        first_failing.message.contains("your shaders do not declare `light_ambient`"),
        "{}",
        first_failing.message
    );
}

/// The probes' tolerance (four 8-bit steps at every probe) and the loss curve: the lecture's
/// ambient dimmed by 3 % is within it at every probe (its largest error, 0.72 * 0.03 = 0.022,
/// is over four steps, so it is found, and costs about 3 % of the check), by 0.5 % it is not found at
/// all; a missing term costs the whole check.
#[test]
fn the_probes_find_an_error_over_four_steps_and_its_cost_grows_with_it() {
    use shadegrade::checks::{FULL_LOSS_ERROR, loss};
    assert_eq!(loss(shadegrade::probe::TOLERANCE), 0.0);
    assert_eq!(loss(FULL_LOSS_ERROR), 1.0);
    assert!((loss(0.1) - (0.1 - 4.0 / 255.0) / (0.2 - 4.0 / 255.0)).abs() < 1e-12);
    let dimmed = |factor: &str| {
        let text = shadegrade::reference::VERTEX_SHADER.replace(
            "vec4 ambient = light_ambient * material_ambient;",
            &format!("vec4 ambient = {factor} * light_ambient * material_ambient;"),
        );
        assert_ne!(text, shadegrade::reference::VERTEX_SHADER);
        crate::grade::grade_shaders(
            &format!("probe_dimmed_{factor}"),
            &text,
            shadegrade::reference::FRAGMENT_SHADER,
        )
    };
    let ambient = |result: &SubmissionResult| {
        result.checks.iter().find(|check| check.id == CheckId::Ambient).unwrap().clone()
    };
    let slightly = ambient(&dimmed("0.995"));
    assert!(slightly.passed && slightly.score == 4.0, "{slightly:?}");
    let dim = ambient(&dimmed("0.97"));
    assert!(!dim.passed, "{dim:?}");
    assert!(dim.evidence.is_some());
    assert!((3.5..4.0).contains(&dim.score), "{dim:?}");
    let gone = ambient(&dimmed("0.0"));
    assert_eq!(gone.score, 0.0);
}

/// Points fall with the size of the error, not off a cliff (DESIGN.md, Scores): the lecture's
/// colour scaled by k loses nothing at 0.98, a little at 0.97 and 0.96 (where, by the pictures
/// alone, each failing scene dropped its share whole: 20, then 12.8), and keeps falling evenly
/// to 0.9. Measured (`cargo run --release --example score_family`): 20, 19.87, 19.7, 19.44,
/// 18.21 at 0.98, 0.97, 0.96, 0.95, 0.9.
#[test]
fn a_colour_a_few_percent_off_costs_a_few_points_not_a_cliff() {
    let scaled = |k: &str| {
        let text = shadegrade::reference::VERTEX_SHADER.replace(
            "vColor = ambient + diffuse;",
            &format!("vColor = {k} * (ambient + diffuse);"),
        );
        assert_ne!(text, shadegrade::reference::VERTEX_SHADER);
        let result = crate::grade::grade_shaders(
            &format!("colour_scaled_{k}"),
            &text,
            shadegrade::reference::FRAGMENT_SHADER,
        );
        assert_eq!(result.status, Status::Graded, "{k}: {:?}", result.checks);
        result.score
    };
    let factors = [0.98, 0.97, 0.96, 0.95, 0.9];
    let scores: Vec<f64> = factors.iter().map(|k| scaled(&k.to_string())).collect();
    assert_eq!(scores[0], 20.0, "{scores:?}");
    for index in 1..factors.len() {
        // Falling, and by at most a point for each percent of colour.
        let percent = (factors[index - 1] - factors[index]) * 100.0;
        let cost = scores[index - 1] - scores[index];
        assert!(cost > 0.0 && cost <= percent + 1e-9, "{factors:?}: {scores:?}");
    }
    assert!(scores[1] > 19.5 && scores[2] > 19.0, "a small error costs little: {scores:?}");
    assert!(scores[4] > 17.0 && scores[4] < 19.0, "ten percent costs some: {scores:?}");
}

/// "One wrong quantity costs one check" gives back a check whose quantity is right at every
/// probe while another is wrong, but not one its probes could not measure: without the diffuse
/// term there is no attenuation to see, so attenuation is not given back (11 of 20, as before).
#[test]
fn a_quantity_the_probes_cannot_see_is_not_given_back() {
    let text = shadegrade::reference::VERTEX_SHADER
        .replace("vColor = ambient + diffuse;", "vColor = ambient;");
    assert_ne!(text, shadegrade::reference::VERTEX_SHADER);
    let result =
        crate::grade::grade_shaders("ambient_only", &text, shadegrade::reference::FRAGMENT_SHADER);
    let check = |id: CheckId| result.checks.iter().find(|check| check.id == id).unwrap().clone();
    assert_eq!(check(CheckId::Diffuse).score, 0.0, "{:?}", result.checks);
    let attenuation = check(CheckId::Attenuation);
    assert!(!attenuation.passed && attenuation.score == 0.0, "{attenuation:?}");
    assert_eq!(
        result.mistakes.iter().map(|m| m.id).collect::<Vec<_>>(),
        [MistakeId::MissingDiffuse]
    );
}
