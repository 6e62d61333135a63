//! The viewer (`shadegrade view`): an egui window with the reference, the student's image and
//! their difference side by side, for one submission and one rubric scene at a time.
//!
//! - A list of submissions ([`entries`]: files, class folders, graded output folders with
//!   their stored scores, files dropped onto the window); choosing one grades it with the
//!   viewer's own [`Grader`](crate::grade::Grader) ([`workbench`], on a thread of its own).
//! - For the chosen scene, three panes (reference, student, FLIP difference with its legend)
//!   that zoom and pan together, or one pane that Space flips between student and reference
//!   ([`images_panel`]); a pixel probe with both colours and the reference's own quantities
//!   ([`probe_panel`]); sliders for the light, material and attenuation values that re-render
//!   both sides live ([`sliders_panel`]); the checks, the mistake named and the diagnostics
//!   ([`checks_panel`]); a click on a pixel traces the student's shaders there, line by line,
//!   beside the lecture's formula ([`debug_panel`]).
//! - Live reload: the chosen submission's files are polled and regraded when they change
//!   ([`watch`]).
//!
//! The viewer has no grading logic: it calls the library. Everything that can be tested
//! without a window is in [`state`] (pure functions on a [`ViewState`]), [`entries`], [`watch`]
//! and [`workbench`]; the panels take plain data, so tests render them with fixed data.
//!
//! It runs with eframe's wgpu renderer, on software rendering too (lavapipe under Xvfb).
//!
//! ```no_run
//! shadegrade::viewer::run(shadegrade::viewer::ViewOptions {
//!     paths: vec!["submissions".into()],
//!     rubric: None,
//!     backend: shadegrade::render::BackendChoice::Gpu,
//! })
//! .unwrap();
//! ```
//!
//! Tests: `tests/viewer.rs` (state, entries, watch, the workbench on a wgpu adapter, and
//! kittest snapshots of the check list, probe and slider panels under `tests/snapshots/`).

pub mod app;
pub mod checks_panel;
pub mod curves_panel;
pub mod debug_panel;
pub mod entries;
pub mod images_panel;
pub mod list_panel;
pub mod probe_panel;
pub mod sliders_panel;
pub mod state;
pub mod watch;
pub mod workbench;

use std::path::PathBuf;

use eframe::egui;

pub use app::ViewerApp;
pub use entries::{EntriesError, Entry};
pub use state::{
    Flip, PixelColor, ProbeReadout, SceneFrames, Shown, SliderValues, ViewState, ViewTransform,
    probe,
};
pub use workbench::{Workbench, Worker};

use crate::grade::{GradeError, Quality};
use crate::scene::SceneError;
use crate::scene::rubric::{self, Rubric};

/// What `shadegrade view` opens.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ViewOptions {
    /// Submissions: files, class folders, graded output folders (`grade --out DIR`). May be
    /// empty: files can be dropped onto the window.
    pub paths: Vec<PathBuf>,
    /// The rubric file; `None` is the built-in HW#22 rubric.
    pub rubric: Option<PathBuf>,
    /// Which renderer draws and grades (`view --backend`; the GPU by default, DESIGN.md's
    /// Backends).
    pub backend: crate::render::BackendChoice,
}

/// Why the viewer cannot open (the tool cannot run; a broken submission is shown, not an
/// error).
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// The rubric file cannot be read or is invalid.
    #[error(transparent)]
    Rubric(#[from] SceneError),
    /// A path given cannot be read, or a `results.json` in it is not a results document.
    #[error(transparent)]
    Entries(#[from] EntriesError),
    /// No GPU adapter, or the rubric's reference does not render.
    #[error(transparent)]
    Grade(#[from] GradeError),
    /// The window cannot be opened (no display, no adapter for the window's surface).
    #[error("cannot open the viewer's window: {message}")]
    Window { message: String },
}

/// The window's size in points when it opens.
pub const WINDOW_SIZE: [f32; 2] = [1400.0, 900.0];

/// Opens the viewer and returns when its window is closed.
pub fn run(options: ViewOptions) -> Result<(), ViewerError> {
    let rubric = match &options.rubric {
        Some(path) => rubric::load(path)?,
        None => Rubric::builtin(),
    };
    let entries = entries::entries_of_all(&options.paths)?;
    let workbench = Workbench::with_backend(rubric, Quality::Standard, options.backend)?;
    let native_options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("shadegrade viewer")
            .with_inner_size(WINDOW_SIZE)
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "shadegrade viewer",
        native_options,
        Box::new(move |creation| {
            Ok(Box::new(ViewerApp::new(&creation.egui_ctx, workbench, entries)))
        }),
    )
    .map_err(|error| ViewerError::Window { message: error.to_string() })
}
