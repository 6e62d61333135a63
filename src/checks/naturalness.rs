//! `naturalness`: what "if the shading doesn't look natural" means, as four tests worth a
//! quarter of the points each: no NaN or Inf anywhere (from the float image, before the 8-bit
//! target hides it, or at a probe, before a later `max()` hides it); smooth, not faceted; the lit side faces the light; and the student's own
//! light and material values show the shading clearly (not nearly black, not blown out).

use super::{CheckOutcome, Evidence, Finding};
use crate::render::{Bounds, Frame};
use crate::scene::rubric::Check;

/// A student's step between neighbouring pixels counts as an edge above this many 8-bit steps.
pub const EDGE_STEP: u8 = 2;
/// Faceted: more than this fraction of neighbouring pairs are edges the reference lacks.
/// Measured on the built-in teapot at 500x500 in `diffuse_ambient_1` (pairs where the
/// reference is clipped left out, ramps not counted): the reference forms against each other
/// 0.000; flat shading 0.024; toon shading with 6 levels 0.0053 and with 7 levels 0.0072.
pub const MAX_EXTRA_EDGES: f64 = 0.006;
/// The least correlation between the student's brightness and the reference's, in the scene lit
/// by a point light only. Measured: reference forms 0.99+; light_vector_reversed below 0.
pub const MIN_LIGHT_CORRELATION: f64 = 0.5;
/// Own values: nearly black is every channel under 0.05; blown out is every channel over 0.98.
pub const DARK_LIMIT: u8 = 13;
pub const BRIGHT_LIMIT: u8 = 250;
/// The shading is "not clear" when more than this fraction of the model is nearly black or
/// blown out, or when its brightness spans less than [`MIN_CONTRAST`] (5th to 95th percentile).
/// The lecture's own example values give 0% dark, under 20% blown out and a span of 0.5 or more.
pub const MAX_LOST_FRACTION: f64 = 0.6;
pub const MIN_CONTRAST: f64 = 0.1;

fn finite(evidence: &Evidence) -> Option<Finding> {
    let probed = evidence.probes.and_then(|probes| probes.non_finite.as_ref());
    let probed =
        probed.map(|found| Finding::ComputedNonFinite { evidence: Box::new(found.clone()) });
    let seen = evidence.scenes.iter().find_map(|scene| {
        let frame = scene.student;
        let pixels = frame
            .coverage
            .iter()
            .zip(&frame.non_finite)
            .filter(|&(&covered, &non_finite)| covered && non_finite)
            .count();
        (pixels > 0).then(|| Finding::NonFinite { scene: scene.scene.name.clone(), pixels })
    });
    seen.or(probed)
}

/// The fraction of neighbouring pixel pairs (covered in both images, the reference not clipped
/// at 255 in either) where the student's image steps by more than [`EDGE_STEP`] while the
/// reference's changes by at most one step: edges the student has and the smooth reference
/// does not, as triangle borders under flat shading. Clipped pixels are left out because a
/// correct program that clamps its colour per vertex (as legacy GL clamps `gl_FrontColor`),
/// or a colour a few percent dimmer, shades smoothly where the clipped reference is flat.
pub fn extra_edges(student: &Frame, reference: &Frame) -> f64 {
    let width = student.width as usize;
    let (mut extra, mut pairs) = (0usize, 0usize);
    let step = |frame: &Frame, a: usize, b: usize| -> u8 {
        (0..3).map(|c| frame.rgba8[a * 4 + c].abs_diff(frame.rgba8[b * 4 + c])).max().unwrap_or(0)
    };
    // Which way the colour goes from `a` to `b`: brighter (1), darker (-1) or neither.
    let direction = |frame: &Frame, a: usize, b: usize| -> i32 {
        (0..3)
            .map(|c| i32::from(frame.rgba8[b * 4 + c]) - i32::from(frame.rgba8[a * 4 + c]))
            .sum::<i32>()
            .signum()
    };
    // Both pixels of a pair are covered in both images only inside both frames' bounds.
    let Some(region) = Bounds::intersection(student.bounds, reference.bounds) else { return 0.0 };
    let (x0, x1, y1) = (region.x0 as usize, region.x1 as usize, region.y1 as usize);
    for y in region.y0 as usize..y1 {
        for x in x0..x1 {
            let here = y * width + x;
            let across = (x + 1 < x1).then_some((here + 1, 1, x > x0, x + 2 < x1));
            let down =
                (y + 1 < y1).then_some((here + width, width, y > region.y0 as usize, y + 2 < y1));
            for (there, stride, has_before, has_after) in [across, down].into_iter().flatten() {
                let covered = student.coverage[here]
                    && student.coverage[there]
                    && reference.coverage[here]
                    && reference.coverage[there];
                // Where the reference is clipped at full intensity it is flat whatever the
                // light does, and says nothing about how smooth the shading is there.
                let clipped =
                    |index: usize| reference.rgba8[index * 4..index * 4 + 3].contains(&255);
                if !covered || clipped(here) || clipped(there) {
                    continue;
                }
                pairs += 1;
                // An edge is a jump, not a ramp: a gradient where the reference is flat (as
                // negative light on the dark side) steps the same way by about as much just
                // before or just after (where it ends, as where the window clamps it to
                // black, on one side only); a triangle's border or a thin stripe does not.
                let student_step = step(student, here, there);
                let beside = |has: bool, a: usize, b: usize| {
                    (has && student.coverage[a] && student.coverage[b])
                        .then(|| (step(student, a, b), direction(student, a, b)))
                };
                let way = direction(student, here, there);
                let along = |next: Option<(u8, i32)>| {
                    next.is_some_and(|(size, sign)| {
                        sign == way && size.saturating_add(1) >= student_step
                    })
                };
                let ramp = along(beside(has_before, here.wrapping_sub(stride), here))
                    || along(beside(has_after, there, there + stride));
                if student_step > EDGE_STEP && !ramp && step(reference, here, there) <= 1 {
                    extra += 1;
                }
            }
        }
    }
    extra as f64 / pairs.max(1) as f64
}

fn smooth(evidence: &Evidence, scene_name: Option<&String>) -> Option<Finding> {
    let scene = scene_name.and_then(|name| evidence.scene(name))?;
    let extra = extra_edges(scene.student, scene.reference)
        .min(extra_edges(scene.student, scene.reference_per_fragment));
    (extra > MAX_EXTRA_EDGES)
        .then(|| Finding::Faceted { scene: scene.scene.name.clone(), fraction: extra })
}

fn luminance(frame: &Frame, index: usize) -> f64 {
    let pixel = &frame.rgba8[index * 4..index * 4 + 3];
    (0.2126 * f64::from(pixel[0]) + 0.7152 * f64::from(pixel[1]) + 0.0722 * f64::from(pixel[2]))
        / 255.0
}

fn correlation(a: &Frame, b: &Frame) -> Option<f64> {
    let region = Bounds::intersection(a.bounds, b.bounds)?;
    let indices: Vec<usize> =
        region.rows(a.width).flatten().filter(|&i| a.coverage[i] && b.coverage[i]).collect();
    if indices.len() < 100 {
        return None;
    }
    let n = indices.len() as f64;
    let (mean_a, mean_b) = (
        indices.iter().map(|&i| luminance(a, i)).sum::<f64>() / n,
        indices.iter().map(|&i| luminance(b, i)).sum::<f64>() / n,
    );
    let (mut covariance, mut variance_a, mut variance_b) = (0.0, 0.0, 0.0);
    for &i in &indices {
        let (da, db) = (luminance(a, i) - mean_a, luminance(b, i) - mean_b);
        covariance += da * db;
        variance_a += da * da;
        variance_b += db * db;
    }
    if variance_a < 1e-12 || variance_b < 1e-12 {
        return Some(0.0);
    }
    Some(covariance / (variance_a * variance_b).sqrt())
}

fn lit_side(evidence: &Evidence, scene_name: Option<&String>) -> Option<Finding> {
    let scene = scene_name.and_then(|name| evidence.scene(name))?;
    match correlation(scene.student, scene.reference) {
        Some(correlation) if correlation < MIN_LIGHT_CORRELATION => {
            Some(Finding::LitSideAway { scene: scene.scene.name.clone(), correlation })
        }
        _ => None,
    }
}

fn own_values(frame: Option<&Frame>) -> Option<Finding> {
    let frame = frame?;
    let covered: Vec<usize> = frame
        .bounds
        .into_iter()
        .flat_map(|bounds| bounds.rows(frame.width).flatten())
        .filter(|&i| frame.coverage[i])
        .collect();
    if covered.is_empty() {
        return Some(Finding::OwnNothingDrawn);
    }
    let n = covered.len() as f64;
    let pixel = |i: usize| &frame.rgba8[i * 4..i * 4 + 3];
    let dark =
        covered.iter().filter(|&&i| pixel(i).iter().all(|&c| c < DARK_LIMIT)).count() as f64 / n;
    let bright =
        covered.iter().filter(|&&i| pixel(i).iter().all(|&c| c > BRIGHT_LIMIT)).count() as f64 / n;
    let mut levels: Vec<f64> = covered.iter().map(|&i| luminance(frame, i)).collect();
    let mut percentile = |p: f64| {
        let rank = ((levels.len() - 1) as f64 * p) as usize;
        *levels.select_nth_unstable_by(rank, f64::total_cmp).1
    };
    let contrast = percentile(0.95) - percentile(0.05);
    if dark > MAX_LOST_FRACTION {
        Some(Finding::OwnDark { fraction: dark })
    } else if bright > MAX_LOST_FRACTION {
        Some(Finding::OwnBlownOut { fraction: bright })
    } else if contrast < MIN_CONTRAST {
        Some(Finding::OwnFlat { contrast })
    } else {
        None
    }
}

pub fn check(check: &Check, evidence: &Evidence) -> CheckOutcome {
    let parts = vec![
        finite(evidence),
        smooth(evidence, check.scenes.first()),
        lit_side(evidence, check.scenes.get(1)),
        own_values(evidence.own_values),
    ];
    let mut outcome = CheckOutcome::from_parts(check, parts);
    outcome.own_values_checked = evidence.own_values.is_some();
    outcome
}
