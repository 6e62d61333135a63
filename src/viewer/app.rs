//! The eframe app: lays the panels out, moves data between them, the [`ViewState`] and the
//! GPU [`Worker`], uploads images, polls the chosen submission's files for live reload, and
//! takes files dropped onto the window.
//!
//! Layout: the submission list on the left; the check list, mistake and diagnostics on the
//! right, beside the images; in the middle the scene's panes above the pixel probe and the
//! sliders.
//!
//! Tests: the state it drives is tested in `tests/viewer.rs`; the window itself is looked at
//! under Xvfb (`docs/viewer.png`).

use eframe::egui;
use egui::{RichText, TextureHandle, Ui};

use super::entries::{self, Entry};
use super::images_panel::{self, SceneTextures};
use super::state::{Flip, SceneFrames, SliderValues, ViewState, probe};
use super::watch::{FileWatch, POLL_INTERVAL};
use super::workbench::{Command, DebugTarget, Graded, Reply, SceneInfo, Traced, Workbench, Worker};
use super::{checks_panel, debug_panel, list_panel, probe_panel, sliders_panel};

/// The viewer's window.
pub struct ViewerApp {
    worker: Worker,
    renderer: String,
    scenes: Vec<SceneInfo>,
    entries: Vec<Entry>,
    state: ViewState,
    /// The chosen scene's own slider values.
    scene_sliders: SliderValues,
    /// The entry being graded now.
    grading: Option<usize>,
    /// The chosen submission's last grading in this viewer.
    graded: Option<Graded>,
    frames: Option<SceneFrames>,
    textures: Option<SceneTextures>,
    legend: Option<TextureHandle>,
    watch: Option<FileWatch>,
    /// The newest render asked for and the newest received.
    requested: u64,
    received: u64,
    /// A message for the status line (a dropped path that cannot be read, a reload).
    message: Option<String>,
    /// The selected submission is being graded again because its files changed.
    regrading: bool,
    /// The debugger's newest trace (scene, pixel, trace) and the newest one asked for.
    debug: Option<(DebugTarget, Result<Traced, String>)>,
    debug_requested: u64,
    debug_received: u64,
}

impl ViewerApp {
    /// Starts the worker and chooses the first submission, if any.
    pub fn new(ctx: &egui::Context, workbench: Workbench, entries: Vec<Entry>) -> ViewerApp {
        let renderer = workbench.renderer_description();
        let scenes = workbench.scenes();
        let wake_ctx = ctx.clone();
        let worker = Worker::spawn(workbench, move || wake_ctx.request_repaint());
        let mut app = ViewerApp {
            worker,
            renderer,
            scenes,
            entries,
            state: ViewState::default(),
            scene_sliders: SliderValues::default(),
            grading: None,
            graded: None,
            frames: None,
            textures: None,
            legend: None,
            watch: None,
            requested: 0,
            received: 0,
            message: None,
            regrading: false,
            debug: None,
            debug_requested: 0,
            debug_received: 0,
        };
        app.select_scene(0);
        if !app.entries.is_empty() {
            app.select(0, ctx);
        }
        app
    }

    fn select_scene(&mut self, scene: usize) {
        let Some(info) = self.scenes.get(scene) else { return };
        self.state.select_scene(scene, &info.uniforms);
        self.scene_sliders = self.state.sliders;
        self.frames = None;
        self.textures = None;
        self.request_render();
    }

    /// Chooses a submission and grades it; until its images come, the student's pane says so.
    fn select(&mut self, index: usize, ctx: &egui::Context) {
        self.state.selected = Some(index);
        self.state.probe = None;
        self.graded = None;
        if let Some(frames) = &mut self.frames {
            frames.student = Err("grading…".to_owned());
            frames.flip.clear();
            frames.heat_map.clear();
            self.textures = Some(SceneTextures::new(ctx, frames));
        }
        self.regrade(index);
    }

    /// Grades the entry again (live reload keeps showing the last result until then).
    fn regrade(&mut self, index: usize) {
        let Some(entry) = self.entries.get(index) else { return };
        self.watch = None;
        self.grading = Some(index);
        self.worker.send(Command::Grade { id: entry.id.clone(), path: entry.path.clone() });
    }

    fn request_render(&mut self) {
        self.requested += 1;
        self.worker.send(Command::Render {
            scene: self.state.scene,
            sliders: self.state.sliders,
            generation: self.requested,
        });
        self.request_debug();
    }

    /// Traces the debugger's pixel again (after a click, or when what it shows changed).
    fn request_debug(&mut self) {
        let Some(target) = self.debug_target() else { return };
        self.debug_requested += 1;
        self.worker.send(Command::Debug {
            target,
            sliders: self.state.sliders,
            generation: self.debug_requested,
        });
    }

    /// What the debugger should show: the probe clicked, else the pixel clicked.
    fn debug_target(&self) -> Option<DebugTarget> {
        if let Some(id) = &self.state.debug_probe {
            return Some(DebugTarget::Probe(id.clone()));
        }
        self.state.debug_pixel.map(|pixel| DebugTarget::Pixel { scene: self.state.scene, pixel })
    }

    fn receive(&mut self, ctx: &egui::Context) {
        for reply in self.worker.replies() {
            match reply {
                Reply::Graded(graded) => {
                    let index = self.entries.iter().position(|entry| entry.path == graded.path);
                    if let Some(index) = index {
                        self.entries[index].graded = Some(graded.result.clone());
                    }
                    if index.is_some() && index == self.state.selected {
                        if self.grading.is_some() && self.regrading {
                            self.message = Some(format!("{} changed: regraded", graded.id));
                        }
                        self.grading = None;
                        self.watch = Some(FileWatch::new(graded.files.iter().cloned()));
                        let opened = !std::mem::take(&mut self.regrading);
                        let worst = graded.worst_scene;
                        self.graded = Some(*graded);
                        // A submission opens on the scene it gets most wrong; a reload keeps
                        // the scene being looked at.
                        match worst {
                            Some(scene) if opened && scene != self.state.scene => {
                                self.select_scene(scene)
                            }
                            _ => self.request_render(),
                        }
                    }
                }
                Reply::Rendered { generation, frames } => {
                    if frames.scene != self.state.scene {
                        continue;
                    }
                    self.received = self.received.max(generation);
                    self.textures = Some(SceneTextures::new(ctx, &frames));
                    if let Some(readout) = &self.state.probe {
                        self.state.probe = probe(&frames, readout.pixel);
                    }
                    self.frames = Some(*frames);
                }
                Reply::Debugged { generation, target, debug } => {
                    if generation >= self.debug_received {
                        self.debug_received = generation;
                        self.debug = Some((target, *debug));
                    }
                }
            }
        }
    }

    fn poll_files(&mut self) {
        let changed = self.watch.as_mut().is_some_and(FileWatch::poll);
        if changed && let Some(index) = self.state.selected {
            self.message = Some(format!("{} changed: regrading", self.entries[index].id));
            self.regrading = true;
            self.regrade(index);
        }
    }

    fn take_dropped_files(&mut self, ui: &Ui) {
        let dropped: Vec<std::path::PathBuf> = ui.input(|input| {
            input.raw.dropped_files.iter().map(|file| file.path().to_owned()).collect()
        });
        let mut first = None;
        for path in dropped {
            match entries::entries_of(&path) {
                Ok(new) => {
                    let index = entries::add_unique(&mut self.entries, new);
                    first = first.or(index);
                }
                Err(error) => self.message = Some(error.to_string()),
            }
        }
        if let Some(index) = first {
            self.select(index, ui.ctx());
        }
    }

    fn top_bar(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.heading("shadegrade viewer");
            ui.separator();
            let current = self.scenes.get(self.state.scene).map_or("", |scene| scene.name.as_str());
            let mut chosen = self.state.scene;
            egui::ComboBox::from_label("scene").selected_text(current).width(180.0).show_ui(
                ui,
                |ui| {
                    for (index, scene) in self.scenes.iter().enumerate() {
                        ui.selectable_value(&mut chosen, index, &scene.name)
                            .on_hover_text(&scene.description);
                    }
                },
            );
            if chosen != self.state.scene {
                self.select_scene(chosen);
            }
            let mut one_pane = self.state.flip != Flip::SideBySide;
            if ui.checkbox(&mut one_pane, "flip in one pane (Space)").changed() {
                self.state.flip =
                    if one_pane { Flip::SideBySide.toggled() } else { Flip::SideBySide };
            }
            if ui.button("fit view").clicked() {
                self.state.view = Default::default();
            }
            if self.grading.is_some() || self.received < self.requested {
                ui.spinner();
                ui.label(if self.grading.is_some() { "grading…" } else { "rendering…" });
            }
            if let Some(message) = &self.message {
                ui.label(RichText::new(message).weak());
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.label(RichText::new(&self.renderer).small().weak());
            });
        });
    }

    fn central(&mut self, ui: &mut Ui) {
        if let Some(scene) = self.scenes.get(self.state.scene) {
            ui.label(RichText::new(&scene.description).weak());
        }
        let legend =
            self.legend.get_or_insert_with(|| images_panel::legend_texture(ui.ctx())).clone();
        let mut clicked = false;
        // The panes take what the probe and the sliders below them need, but never less than
        // half the height (the debugger open below takes room too): the probe and the sliders
        // scroll then.
        let size = self.scenes.get(self.state.scene).map_or([500, 500], |scene| scene.resolution);
        let available = ui.available_height();
        let images_height = images_panel::height_for(ui.available_width(), size, self.state.flip)
            .min((available - BELOW_IMAGES).max(available * 0.5))
            .max(160.0);
        ui.allocate_ui(egui::vec2(ui.available_width(), images_height), |ui| {
            match (&self.frames, &self.textures) {
                (Some(frames), Some(textures)) => {
                    let before = (self.state.debug_pixel, self.state.debug_probe.clone());
                    images_panel::show(ui, &mut self.state, frames, textures, &legend);
                    if (self.state.debug_pixel, self.state.debug_probe.clone()) != before {
                        clicked = true;
                    }
                }
                _ => {
                    ui.centered_and_justified(|ui| ui.spinner());
                }
            }
        });
        if clicked {
            self.request_debug();
        }
        ui.separator();
        let mut moved = false;
        egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
            probe_panel::show(ui, self.state.probe.as_ref());
            ui.separator();
            moved = sliders_panel::show(ui, &mut self.state.sliders, &self.scene_sliders);
        });
        if moved {
            self.request_render();
        }
    }
}

/// The height the probe and the slider panels need under the images.
const BELOW_IMAGES: f32 = 400.0;

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.receive(&ctx);
        self.poll_files();
        self.take_dropped_files(ui);
        if self.watch.is_some() {
            ctx.request_repaint_after(POLL_INTERVAL);
        }

        egui::Panel::top("top bar").show(ui, |ui| self.top_bar(ui));
        egui::Panel::left("submissions").resizable(true).default_size(180.0).show(ui, |ui| {
            if let Some(clicked) =
                list_panel::show(ui, &self.entries, self.state.selected, self.grading)
            {
                self.message = None;
                self.select(clicked, &ctx);
            }
        });
        let mut clicked_probe = None;
        egui::Panel::right("checks").resizable(true).default_size(340.0).show(ui, |ui| {
            egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
                let result = match (&self.graded, self.state.selected) {
                    (Some(graded), _) => Some(&graded.result),
                    (None, Some(index)) => self.entries[index].stored.as_ref(),
                    (None, None) => None,
                };
                clicked_probe = checks_panel::show(ui, result);
            });
        });
        if let Some(probe) = clicked_probe {
            self.state.debug_probe = Some(probe);
            self.request_debug();
        }
        // A thin line until a pixel is clicked; then room for the trace (drag to resize).
        let room = if self.debug_target().is_some() { 220.0 } else { 0.0 };
        let debugger = egui::Panel::bottom("debugger").resizable(true).min_size(room);
        debugger.show(ui, |ui| {
            let path = self.graded.as_ref().map(|graded| graded.path.display().to_string());
            let wanted = self.debug_target();
            let shown = match (&self.debug, &wanted) {
                (_, None) => debug_panel::Shown::Nothing,
                // The last trace of this target stays while a newer one (sliders moving) is on
                // its way.
                (Some((target, debug)), Some(wanted)) if target == wanted => {
                    debug_panel::Shown::Traced { path: path.as_deref().unwrap_or(""), debug }
                }
                (_, Some(DebugTarget::Pixel { pixel: [x, y], .. })) => {
                    debug_panel::Shown::Tracing(format!("pixel ({x}, {y})"))
                }
                (_, Some(DebugTarget::Probe(id))) => {
                    debug_panel::Shown::Tracing(format!("probe {id}"))
                }
            };
            debug_panel::show(ui, shown);
        });
        egui::CentralPanel::default().show(ui, |ui| self.central(ui));
    }
}
