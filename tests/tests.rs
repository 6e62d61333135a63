//! The one integration-test binary; one module per area.

/// Shared by the areas: the corpus of real student files and piglit's tests, required in CI.
mod support;

/// The architecture's rules on the source: one-way data flow, no decision on message text.
mod architecture;

/// The GLSL rewrite, naga compile, reflection and link checks.
mod glsl;

/// Model loading (course format, Wavefront OBJ), vertex normals and the built-in teapot.
mod model;

/// Finding GLSL in submissions: literals, shader files, stages, source maps, student values.
mod intake;

/// Containment: nothing outside a submission (links out, `..` names, special files, the
/// grader's own files, another student's file) reaches any output.
mod containment;

/// The Gradescope autograder package, run in Gradescope's layout.
mod gradescope;

/// Scene files: defaults, fit, and errors at the TOML line.
mod scene;

/// Rendered diagnostics of whole submissions, at the student's own lines.
mod diagnostics;

/// The CPU interpreter of naga IR: operations and their extremes, whole programs, the budget,
/// the trace, the corpus, and agreement with the GPU backend.
mod exec;

/// The wgpu renderer and the GL contract (clip z, depth test, uniforms and attributes by name).
mod render;

/// Binding by role: renamed programs, the C program's evidence, --bind and [bind], review.
mod bind;

/// Probes of a student's pipeline: what it computes at chosen points, the mistake it
/// establishes, the attenuation law, the line of a hidden NaN.
mod probe;

/// The CPU backend against the GPU backend: parity table, verdicts without drivers, budget.
mod backends;

/// An outside oracle: piglit's GLSL execution tests through both backends (examples/piglit.rs).
mod piglit;

/// `shadegrade debug`: a student's lines with their values at one pixel.
mod debug;

/// The binary as a user runs it.
mod cli;

/// `check --format github` and `--junit`: annotations, the job summary and JUnit XML, against
/// their documented shapes.
mod ci;

/// Image comparisons: edge masks within a region, FLIP over the models' bounds.
mod compare;

/// The f64 reference: the lecture's formula, the CPU rasterizer, extremes and undefined scenes.
mod phong;

/// shadegrade against real OpenGL (Mesa over EGL) for the same scenes, in several dialects.
mod fidelity;

/// The two forms of the reference (wgpu f32, CPU f64) agree, on rubric and random scenes.
mod reference;

/// Grading one submission: checks, calibration against the mistake catalogue, statuses.
mod grade;

/// A pass/fail pair beside each calibrated threshold of the checks and of diagnosis.
mod thresholds;

/// The report writers: results.json, grades.csv, Gradescope, feedback, report.html (and Chromium).
mod report;

/// The example class in submissions/ gets its expected verdicts.
mod class;

/// Batch grading in worker processes: order, timeouts, crashes, resume, the CLI.
mod batch;

/// The gradebook: `grade --compare`, `--overrides`, `--roster`, and each result's provenance.
mod gradebook;

/// `bench`: every preset timed and compared with exact, growth tables, the peer, text and SVG.
mod bench;

/// The viewer without its window: view transform, probe, sliders, list, reload, kittest snapshots.
mod viewer;

/// Fuzzing intake, the rewrite and naga with mutated real inputs: no panic, hang or unbounded
/// memory.
mod fuzz;
