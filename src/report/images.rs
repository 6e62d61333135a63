//! The images of a graded submission, as files: each scene's student, reference and
//! difference PNG (FLIP or plain difference, as the quality preset says), the student's own
//! values' image, and the float image as a Portable Float Map for `render --float-out`.
//!
//! Tests: `tests/report.rs` and `tests/grade.rs`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::compare::FlipReference;
use crate::grade::{FlipImages, Graded, Grader};
use crate::render::{Bounds, Frame};
use crate::result::{DifferenceMetric, SceneImages};

use super::files::{link_atomic, write_unsynced};

/// The image of the student's own values (their program's light and material), beside the
/// scenes' images.
pub const OWN_VALUES_IMAGE: &str = "own_values-student.png";

/// Writes images for the submissions one process grades, encoding the reference's images once
/// (every student's folder gets the same bytes) and filtering each reference scene for FLIP
/// once, the first time a student's scene needs its FLIP map (about half of each map's work).
#[derive(Debug, Default)]
pub struct ImageWriter {
    reference_pngs: Vec<Vec<u8>>,
    reference_flip: Vec<OnceLock<Option<FlipReference>>>,
    /// Where each reference PNG was first written: later students' copies are links to it.
    reference_files: Vec<OnceLock<PathBuf>>,
}

impl ImageWriter {
    pub fn new() -> ImageWriter {
        ImageWriter::default()
    }

    /// Writes each scene's student, reference and difference images, and the own values'
    /// image, into `out` (created when missing). Returns the images written and a note for
    /// each that could not be.
    pub fn write(
        &mut self,
        out: &Path,
        grader: &Grader,
        graded: &Graded,
    ) -> (Vec<SceneImages>, Vec<String>) {
        let mut images = Vec::new();
        let mut notes = Vec::new();
        if let Err(error) = std::fs::create_dir_all(out) {
            notes
                .push(format!("images were not written: cannot create {}: {error}", out.display()));
            return (images, notes);
        }
        let reference_frames = grader.reference_frames();
        let cores = crate::parallel::cores();
        if self.reference_pngs.len() != reference_frames.len() {
            self.reference_pngs = crate::parallel::map(reference_frames.len(), cores, |index| {
                let frame = &reference_frames[index];
                png(&frame.rgba8, frame.width, frame.height)
            });
            self.reference_flip = reference_frames.iter().map(|_| OnceLock::new()).collect();
            self.reference_files = reference_frames.iter().map(|_| OnceLock::new()).collect();
        }
        let reference_files = &self.reference_files;
        let reference_flip = &self.reference_flip;
        let reference_pngs = &self.reference_pngs;
        let cannot = |path: &Path, error| format!("cannot write {}: {error}", path.display());
        let save = |name: &str, bytes: &[u8]| -> Result<(), String> {
            let path = out.join(name);
            write_unsynced(&path, bytes).map_err(|error| cannot(&path, error))
        };
        let flip_images = grader.options().quality.flip_images();
        let scenes = grader.scenes();
        // Each scene's difference map (FLIP is most of the time `--out` adds), PNGs and files
        // are made on the machine's cores side by side (a file's write waits on the disk, as
        // long as an encoding takes), and reported in scene order.
        let written = crate::parallel::map(scenes.len().min(graded.frames.len()), cores, |index| {
            let (reference, student) = (&reference_frames[index], &graded.frames[index]);
            let region = Bounds::union(reference.bounds, student.bounds);
            let flip = match flip_images {
                FlipImages::None => false,
                FlipImages::Mismatched => !graded.scenes_match.get(index).copied().unwrap_or(false),
                FlipImages::All => true,
            };
            let (heat_map, difference_mean) = if flip {
                let filtered = reference_flip[index].get_or_init(|| {
                    let bounds = reference.bounds?;
                    Some(FlipReference::new(
                        &reference.rgba8,
                        reference.width,
                        reference.height,
                        bounds,
                    ))
                });
                crate::compare::flip_heat_map_within(
                    &reference.rgba8,
                    &student.rgba8,
                    student.width,
                    student.height,
                    region,
                    filtered.as_ref(),
                )
            } else {
                crate::compare::difference_heat_map_within(
                    &reference.rgba8,
                    &student.rgba8,
                    student.width,
                    region,
                )
            };
            let name = &scenes[index].scene.name;
            let [student_file, reference_file, difference_file] =
                ["student", "reference", "difference"].map(|kind| format!("{name}-{kind}.png"));
            let mut errors = Vec::new();
            errors.extend(
                save(&student_file, &png(&student.rgba8, student.width, student.height)).err(),
            );
            // Every student's reference image of a scene is the same file: a link to the
            // first one written (written again where that is gone or links cannot be made).
            let (path, bytes) = (out.join(&reference_file), &reference_pngs[index]);
            let reference_written = match reference_files[index].get() {
                Some(first) => link_atomic(first, &path, bytes),
                None => write_unsynced(&path, bytes),
            };
            match reference_written {
                Ok(()) => _ = reference_files[index].set(path),
                Err(error) => errors.push(cannot(&path, error)),
            }
            errors.extend(
                save(&difference_file, &png(&heat_map, student.width, student.height)).err(),
            );
            let images = errors.is_empty().then(|| SceneImages {
                scene: name.clone(),
                student: student_file,
                reference: reference_file,
                difference: difference_file,
                difference_metric: if flip {
                    DifferenceMetric::Flip
                } else {
                    DifferenceMetric::Absolute
                },
                difference_mean,
            });
            (images, errors)
        });
        for (scene, errors) in written {
            images.extend(scene);
            notes.extend(errors);
        }
        if let Some(frame) = &graded.own_values
            && let Err(message) =
                save(OWN_VALUES_IMAGE, &png(&frame.rgba8, frame.width, frame.height))
        {
            notes.push(message);
        }
        (images, notes)
    }
}

/// An image as the PNG a person opens: RGB, since a GL window without blending never shows
/// alpha, with the fastest compression (a tenth of the default's time, files about a third
/// larger).
pub fn png(rgba: &[u8], width: u32, height: u32) -> Vec<u8> {
    use image::ImageEncoder;
    let mut rgb = vec![0u8; rgba.len() / 4 * 3];
    for (rgb, rgba) in rgb.chunks_exact_mut(3).zip(rgba.chunks_exact(4)) {
        rgb.copy_from_slice(&rgba[..3]);
    }
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new_with_quality(
        &mut bytes,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Adaptive,
    )
    .write_image(&rgb, width, height, image::ExtendedColorType::Rgb8)
    .expect("an image of its own size encodes into memory");
    bytes
}

/// The float image as a Portable Float Map (RGB, little-endian, rows bottom to top as the
/// format says), which keeps NaN and Inf and opens in most HDR tools.
pub fn pfm(frame: &Frame) -> Vec<u8> {
    let mut bytes = format!("PF\n{} {}\n-1.0\n", frame.width, frame.height).into_bytes();
    for row in (0..frame.height).rev() {
        for column in 0..frame.width {
            for channel in &frame.color_at(column, row)[..3] {
                bytes.extend_from_slice(&channel.to_le_bytes());
            }
        }
    }
    bytes
}
