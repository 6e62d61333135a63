//! Vertex normals from faces, as the lecture computes them, and the repair of unusable normals
//! given in a file. The rules are in the module documentation of `model`.
//! Tests: `tests/model.rs`.

use std::collections::HashMap;

use glam::DVec3;

/// A face whose doubled area is below this fraction of its longest edge squared has a normal
/// made of rounding noise (f32 positions carry about 7 digits), so it counts as degenerate.
const DEGENERATE_AREA: f64 = 1e-6;

/// A sum of unit normals shorter than this has cancelled out.
const CANCELLED: f64 = 1e-6;

/// One unit normal per position: the normalized sum of the unit normals of the faces around
/// it (not weighted by area), with the rules of the `model` module documentation for
/// degenerate faces, clockwise meshes and vertices without a usable face. Positions that are
/// exactly equal share one normal. Triangles naming a position that does not exist are skipped.
pub fn vertex_normals(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Vec<[f32; 3]> {
    let faces: Vec<&[u32]> = triangles.iter().map(|triangle| triangle.as_slice()).collect();
    face_vertex_normals(positions, &faces)
}

/// [`vertex_normals`] for faces of any number of corners, as a Wavefront file gives them: each
/// face counts once around each of its vertices, however it is triangulated. The normal of a
/// polygon is Newell's (the sum of the cross products around it), which is robust for concave
/// and slightly non-planar faces.
pub(crate) fn face_vertex_normals(positions: &[[f32; 3]], faces: &[&[u32]]) -> Vec<[f32; 3]> {
    // Vertices at the same position are one vertex of the surface. `+ 0.0` makes -0.0 and 0.0
    // the same key.
    let mut class_of_key: HashMap<[u32; 3], usize> = HashMap::new();
    let class_of: Vec<usize> = positions
        .iter()
        .map(|position| {
            let key = position.map(|coordinate| (coordinate + 0.0).to_bits());
            let next = class_of_key.len();
            *class_of_key.entry(key).or_insert(next)
        })
        .collect();
    let n_classes = class_of_key.len();

    let center = bounds_center(positions);
    let mut unit_sums = vec![DVec3::ZERO; n_classes];
    let mut area_sums = vec![DVec3::ZERO; n_classes];
    let mut signed_volume = 0.0;
    for face in faces {
        if face.len() < 3 || face.iter().any(|&index| index as usize >= positions.len()) {
            continue;
        }
        let corners: Vec<DVec3> =
            face.iter().map(|&index| to_dvec(positions[index as usize])).collect();
        let first = corners[0];
        let mut cross = DVec3::ZERO;
        let mut volume = 0.0;
        let mut longest_squared: f64 = 0.0;
        for (k, &corner) in corners.iter().enumerate() {
            let next = corners[(k + 1) % corners.len()];
            longest_squared = longest_squared.max(corner.distance_squared(next));
            cross += (corner - first).cross(next - first);
            volume += (first - center).dot((corner - center).cross(next - center));
        }
        let doubled_area = cross.length();
        // NaN anywhere makes the face unusable too.
        let usable = doubled_area.is_finite() && doubled_area > DEGENERATE_AREA * longest_squared;
        if !usable {
            continue;
        }
        let unit = cross / doubled_area;
        let mut seen: Vec<usize> = Vec::with_capacity(face.len());
        for &index in face.iter() {
            let class = class_of[index as usize];
            if !seen.contains(&class) {
                seen.push(class);
                unit_sums[class] += unit;
                area_sums[class] += cross;
            }
        }
        signed_volume += volume;
    }

    // A mesh wound clockwise as a whole gets its face normals turned outward.
    let orientation = if signed_volume < 0.0 { -1.0 } else { 1.0 };
    let class_normals: Vec<Option<DVec3>> = unit_sums
        .iter()
        .zip(&area_sums)
        .map(|(unit_sum, area_sum)| {
            let from_units = (unit_sum.length() > CANCELLED).then(|| unit_sum.normalize());
            from_units.or_else(|| area_sum.try_normalize()).map(|normal| normal * orientation)
        })
        .collect();

    positions
        .iter()
        .zip(&class_of)
        .map(|(position, &class)| {
            let normal = class_normals[class].unwrap_or_else(|| {
                (to_dvec(*position) - center).try_normalize().unwrap_or(DVec3::Y)
            });
            normal.as_vec3().to_array()
        })
        .collect()
}

/// Makes the normals given in a file usable: finite, non-zero ones are renormalized, and the
/// others are replaced by [`face_vertex_normals`], flipped where needed to agree with the good ones.
pub(crate) fn repair(
    positions: &[[f32; 3]],
    faces: &[&[u32]],
    normals: &[[f32; 3]],
) -> Vec<[f32; 3]> {
    let checked: Vec<Option<DVec3>> = normals
        .iter()
        .map(|&normal| {
            let normal = to_dvec(normal);
            if normal.is_finite() { normal.try_normalize() } else { None }
        })
        .collect();
    let computed = if checked.iter().any(Option::is_none) {
        let computed = face_vertex_normals(positions, faces);
        let agreement: f64 = checked
            .iter()
            .zip(&computed)
            .filter_map(|(given, computed)| {
                given.map(|given| given.dot(to_dvec(*computed)).signum())
            })
            .sum();
        let orientation = if agreement < 0.0 { -1.0 } else { 1.0 };
        computed.into_iter().map(|normal| normal.map(|c| c * orientation)).collect()
    } else {
        Vec::new()
    };
    checked
        .iter()
        .enumerate()
        .map(|(index, given)| match given {
            Some(normal) => normal.as_vec3().to_array(),
            None => computed[index],
        })
        .collect()
}

fn to_dvec(v: [f32; 3]) -> DVec3 {
    DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
}

/// The centre of the bounds of the finite positions (the origin when there are none).
fn bounds_center(positions: &[[f32; 3]]) -> DVec3 {
    let mut min = DVec3::INFINITY;
    let mut max = DVec3::NEG_INFINITY;
    for &position in positions {
        let position = to_dvec(position);
        if position.is_finite() {
            min = min.min(position);
            max = max.max(position);
        }
    }
    if min.x <= max.x { (min + max) / 2.0 } else { DVec3::ZERO }
}
