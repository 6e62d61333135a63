//! `bench::run` on the small setting over three example submissions with every preset and the
//! peer: the report is complete and consistent, its text and SVG name what they show. No
//! timing is asserted, not even that one is positive or smaller than another (times are
//! measurements, never expectations): a time is only required to be a duration (finite, not
//! negative), and the figures derived from times to be derived as documented.
//!
//! The peer (`tests/gl/glrender.c`) is built with gcc against Debian's `libegl-dev libgl-dev
//! libx11-dev` and runs over EGL and, on an Xvfb of its own, over GLX (`.ci/run` installs
//! them); without them this test fails and says so.

use std::fs;
use std::path::{Path, PathBuf};

use shadegrade::bench::{self, BenchOptions};
use shadegrade::grade::{Quality, Status};

const SUBSET: [&str; 3] =
    ["kim_reference.c", "oh_attenuation_missing.c", "lee_missing_semicolon.c"];

/// A measured time: a number of seconds, whatever its size.
fn assert_durations(what: &str, seconds: &[f64]) {
    for &value in seconds {
        assert!(value.is_finite() && value >= 0.0, "{what}: {value} is not a duration");
    }
}

/// `a == b` up to the rounding of a sum or a quotient.
fn assert_same(what: &str, a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0), "{what}: {a} vs {b}");
}

fn class() -> PathBuf {
    let folder =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bench-{}", std::process::id()));
    let _ = fs::remove_dir_all(&folder);
    fs::create_dir_all(&folder).unwrap();
    for name in SUBSET {
        let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("submissions").join(name);
        fs::copy(&from, folder.join(name)).unwrap_or_else(|e| panic!("{}: {e}", from.display()));
    }
    folder
}

#[test]
fn the_small_bench_reports_every_preset_growth_and_the_peer() {
    let folder = class();
    let options = BenchOptions {
        submissions: folder.clone(),
        presets: vec![Quality::Fast, Quality::Standard, Quality::Exact],
        small: true,
        peer: true,
        worker_program: Some(PathBuf::from(env!("CARGO_BIN_EXE_shadegrade"))),
        backend: shadegrade::render::BackendChoice::Gpu,
    };
    let report = bench::run(&options).unwrap_or_else(|error| panic!("bench failed: {error}"));
    let _ = fs::remove_dir_all(&folder);

    let ids = ["kim_reference.c", "lee_missing_semicolon.c", "oh_attenuation_missing.c"];
    assert_eq!(report.submissions, ids);
    assert_eq!(report.repetitions, 1);
    assert!(!report.machine.cpu.is_empty() && report.machine.cores >= 1);
    assert!(!report.machine.adapter.is_empty());

    // Every preset timed, over every submission; exact agrees with itself.
    let presets: Vec<Quality> = report.presets.iter().map(|preset| preset.preset).collect();
    assert_eq!(presets, [Quality::Fast, Quality::Standard, Quality::Exact]);
    for preset in &report.presets {
        let name = bench::preset_name(preset.preset);
        // One timing per submission, with the verdict it timed.
        let timed: Vec<(&str, Status, f64)> =
            preset.submissions.iter().map(|t| (t.id.as_str(), t.status, t.score)).collect();
        assert_eq!(
            timed,
            [
                ("kim_reference.c", Status::Graded, 20.0),
                ("lee_missing_semicolon.c", Status::CompileError, 0.0),
                ("oh_attenuation_missing.c", Status::Graded, 16.0),
            ],
            "{name}"
        );
        let seconds: Vec<f64> = preset.submissions.iter().map(|timing| timing.seconds).collect();
        assert_durations(name, &seconds);
        assert_durations(
            name,
            &[
                preset.startup_seconds,
                preset.first_pass_seconds,
                preset.class_seconds,
                preset.median_seconds,
                preset.median_verdict_seconds,
                preset.outside_stages_seconds,
            ],
        );
        // The preset's stages are its submissions' (each timing's median pass) added up, and
        // its mean is theirs.
        let stages: f64 =
            preset.submissions.iter().map(|timing| bench::stage_total(&timing.stages)).sum();
        assert_same(name, bench::stage_total(&preset.stages), stages);
        assert_same(name, preset.mean_seconds, seconds.iter().sum::<f64>() / 3.0);
        for fraction in [preset.verdicts_differ, preset.scores_differ, preset.mistakes_differ] {
            assert!((0.0..=1.0).contains(&fraction), "{name}: {fraction}");
        }
        // The fractions count the listed disagreements (6 checks per submission).
        let checks = preset.disagreements.iter().filter(|d| d.what.starts_with("check:")).count();
        assert!((preset.verdicts_differ * 18.0 - checks as f64).abs() < 1e-9, "{name}");
        let scores = preset.disagreements.iter().filter(|d| d.what == "score").count();
        assert!((preset.scores_differ * 3.0 - scores as f64).abs() < 1e-9, "{name}");
        assert!(preset.unstable.is_empty(), "{name}: {:?}", preset.unstable);
        // The borderline set: 3 submissions in the small setting, 6 checks each.
        let ids: Vec<&str> = preset.borderline_scores.iter().map(|(id, _)| id.as_str()).collect();
        assert_eq!(ids, ["brightness_0.960", "brightness_0.970", "distance_0.950"], "{name}");
        let checks =
            preset.borderline_disagreements.iter().filter(|d| d.what.starts_with("check:")).count();
        assert!((preset.borderline_verdicts_differ * 18.0 - checks as f64).abs() < 1e-9, "{name}");
    }
    // It is borderline: under exact, the 4% darker teapot fails more scenes than the 3%
    // darker one, which fails some (the mean limit of 4 steps lies among their scenes).
    let exact_scores: Vec<f64> =
        report.presets[2].borderline_scores.iter().map(|(_, score)| *score).collect();
    assert!(
        0.0 < exact_scores[0] && exact_scores[0] < exact_scores[1] && exact_scores[1] < 20.0,
        "{exact_scores:?}"
    );
    let exact = &report.presets[2];
    assert_eq!(
        (exact.verdicts_differ, exact.scores_differ, exact.mistakes_differ),
        (0.0, 0.0, 0.0)
    );
    assert!(exact.disagreements.is_empty());
    assert_eq!(exact.samples, 4);
    assert_eq!(report.presets[0].resolution, [250, 250]);

    // Growth tables have their sizes.
    let sides: Vec<u32> = report.resolution_growth.iter().map(|point| point.side).collect();
    assert_eq!(sides, [256, 512]);
    let triangles: Vec<usize> = report.mesh_growth.iter().map(|point| point.triangles).collect();
    assert_eq!(triangles.len(), 2);
    assert!((500..2_000).contains(&triangles[0]), "about 1k triangles: {triangles:?}");
    assert!((5_000..20_000).contains(&triangles[1]), "about 10k triangles: {triangles:?}");
    assert_eq!(report.class_growth.skipped, None);
    let jobs: Vec<(usize, usize)> =
        report.class_growth.points.iter().map(|point| (point.jobs, point.submissions)).collect();
    assert_eq!(jobs, [(1, 3), (2, 3)]);

    // The peer drew the same 12 images as shadegrade.
    let peer = &report.peer;
    assert!(
        peer.available,
        "the peer is not available: {} (CI installs gcc libegl-dev libgl-dev libegl-mesa0 \
         libgl1-mesa-dri)",
        peer.reason.as_deref().unwrap_or("no reason given")
    );
    assert_eq!(peer.submission, "kim_reference.c");
    assert_eq!(peer.images, 12);
    assert_durations(
        "peer",
        &[
            peer.peer_seconds,
            peer.shadegrade_seconds,
            peer.shadegrade_verdict_seconds,
            peer.class_median_seconds,
            peer.class_median_verdict_seconds,
            peer.shadegrade_startup_seconds,
        ],
    );
    // The ratios are the times they say, over the peer's; the class median is the standard
    // preset's.
    assert_same("per image", peer.peer_per_image_seconds, peer.peer_seconds / 12.0);
    assert_same("ratio", peer.ratio, peer.shadegrade_seconds / peer.peer_seconds);
    let verdict = peer.shadegrade_verdict_seconds / peer.peer_seconds;
    assert_same("ratio_verdict", peer.ratio_verdict, verdict);
    let median = peer.class_median_seconds / peer.peer_seconds;
    assert_same("ratio_class_median", peer.ratio_class_median, median);
    let median_verdict = peer.class_median_verdict_seconds / peer.peer_seconds;
    assert_same("ratio_class_median_verdict", peer.ratio_class_median_verdict, median_verdict);
    assert_same("class median", peer.class_median_seconds, report.presets[1].median_seconds);
    // Both drew the same images: the goal of the fidelity tests (tests/fidelity.rs), under
    // 0.5/255 on average in every scene.
    assert!(peer.max_mean_channel_difference < 0.5, "{}", peer.max_mean_channel_difference);

    // The same script over GLX on an Xvfb of its own drew the same images too, and the class's
    // time per submission is set against it.
    let glx = &peer.glx;
    assert!(
        glx.available,
        "the GLX peer is not available: {} (CI installs libx11-dev xvfb)",
        glx.reason.as_deref().unwrap_or("no reason given")
    );
    assert_durations("GLX peer", &[glx.seconds]);
    assert_same("GLX per image", glx.per_image_seconds, glx.seconds / 12.0);
    let one_worker = report.class_growth.points.iter().find(|point| point.jobs == 1);
    let class = one_worker.expect("the class with one worker").per_submission_seconds;
    assert_eq!(glx.class_per_submission_seconds, Some(class));
    let ratio = glx.ratio_class_per_submission.expect("a ratio");
    assert_same("GLX ratio", ratio, class / glx.seconds);
    assert!(glx.max_mean_channel_difference < 0.5, "{}", glx.max_mean_channel_difference);

    // The text and the picture name what they show.
    let text = bench::to_text(&report);
    for needle in
        ["fast", "standard", "exact", "stages", "resolution", "mesh size", "jobs", "ratio", "GLX"]
    {
        assert!(text.contains(needle), "the text lacks `{needle}`:\n{text}");
    }
    let svg = bench::plot_svg(&report);
    // Shown with `--nocapture`; the picture stays under the target folder to look at.
    println!("{text}");
    let _ = fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench.svg"), &svg);
    assert!(svg.starts_with("<svg"), "{svg}");
    assert!(svg.trim_end().ends_with("</svg>"));
    for label in ["fast", "standard", "exact"] {
        assert!(svg.contains(&format!(">{label}</text>")), "the SVG lacks the label {label}");
    }
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "a coordinate is not finite");
    serde_json::to_string(&report).expect("the report serializes");
}
