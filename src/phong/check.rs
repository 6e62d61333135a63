//! Whether the lecture's formula is defined for a scene, and shading a mesh with it: every way a
//! scene can make `normalize`, the attenuation or the normal matrix undefined is an
//! [`UndefinedScene`] naming the vertex (or pixel) and the value, found before anything is drawn.
//!
//! Tests: `tests/phong.rs` (the extremes and the undefined cases).

use std::fmt;

use glam::{DVec3, DVec4};

use super::raster::{ProbeSample, RasterVertex};
use super::{
    Interpolation, Lighting, Reflection, Transform, normal_matrix, normalize_without_underflow,
    reflect,
};
use crate::model::Mesh;

/// How close, relative to the size of the coordinates, the light may come to a shaded point
/// before `L = normalize(q - p)` counts as undefined: below this, `q - p` is rounding noise even
/// in f64, and an f32 GPU has lost the direction long before.
const LIGHT_COINCIDENCE: f64 = 1e-12;

/// Where in a scene the formula is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Site {
    /// A mesh vertex, by its 0-based index.
    Vertex(u32),
    /// A fragment of [`super::Interpolation::PerFragment`] shading: the pixel's column and its
    /// row counted from the top of the image.
    Fragment { x: u32, y: u32 },
}

impl fmt::Display for Site {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Site::Vertex(index) => write!(f, "vertex {index}"),
            Site::Fragment { x, y } => write!(f, "the fragment at pixel ({x}, {y})"),
        }
    }
}

/// Why the reference cannot shade a scene: a place where the lecture's formula has no value
/// (a GPU would draw NaN, infinity or a sign the model does not mean there).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UndefinedScene {
    /// The mesh has a different number of normals than positions, so some vertex has none.
    #[error("the mesh has {positions} positions but {normals} normals")]
    NormalCount { positions: usize, normals: usize },
    /// A triangle names a vertex past the end of the mesh.
    #[error("triangle {triangle} names vertex {index}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange { triangle: usize, index: u32, vertex_count: usize },
    /// A uniform component is NaN or infinite; `name` is its GLSL name with the component
    /// (`light_att.y`, `uscale[3][0]` as column then row).
    #[error("{name} is {value}, which is not a finite number")]
    NonFiniteValue { name: String, value: f64 },
    /// A vertex's position or normal has a NaN or infinite coordinate in the model.
    #[error("{at}: its {attribute} has a coordinate that is NaN or infinite")]
    NonFiniteVertex { at: Site, attribute: &'static str },
    /// `uscale * utranslate` is singular (its determinant is zero, or too large to be finite), so
    /// `transpose(inverse(uscale*utranslate))` divides by zero.
    #[error(
        "uscale * utranslate has determinant {determinant}, so its inverse (the normal matrix) is undefined"
    )]
    SingularTransform { determinant: f64 },
    /// The normal is zero after the normal matrix (zero in the model, or an interpolated normal
    /// that cancels out), so `normalize(vNormal.xyz)` is undefined.
    #[error("{at}: the normal is zero after the transform, so normalizing it is undefined")]
    ZeroNormal { at: Site },
    /// The light is at the shaded point (closer than 1e-12 of the coordinates' size), so the
    /// light vector `L = normalize(light_position.xyz - vPosition.xyz)` is undefined.
    #[error("{at}: the light is at the point (d = {distance:e}), so the light vector is undefined")]
    LightAtPoint { at: Site, distance: f64 },
    /// The attenuation denominator `a + b d + c d^2` is zero, negative or not finite at a
    /// shaded point: the diffuse term divides by zero, or turns into darkness, or overflows.
    /// All three of a, b and c zero is this error at the first vertex.
    #[error(
        "{at}: the attenuation denominator a + b d + c d^2 is {denominator} at d = {distance}, \
         but it must be positive"
    )]
    AttenuationNotPositive { at: Site, distance: f64, denominator: f64 },
    /// In [`super::Interpolation::PerFragment`] shading, the attenuation denominator is zero,
    /// negative or not finite somewhere inside a triangle, at a distance between the nearest and
    /// farthest points of the triangle from the light (possible with a negative `b` or `c`, or a
    /// = 0 with the light on the triangle), although it is positive at the vertices.
    #[error(
        "triangle {triangle}: the attenuation denominator a + b d + c d^2 is {denominator} at \
         d = {distance} inside the triangle, but it must be positive"
    )]
    AttenuationNotPositiveInside { triangle: usize, distance: f64, denominator: f64 },
    /// A computed quantity overflowed f64 although every input is finite (coordinates or
    /// coefficients beyond about 1e150).
    #[error("{at}: {quantity} is not finite (the scene's values overflow)")]
    Overflow { at: Site, quantity: &'static str },
}

/// Checks that the lecture's formula is defined at every point of `mesh` that `interpolation`
/// shades, with the scene's `lighting` and `transform`:
///
/// - every uniform component and every vertex position and normal is finite;
/// - `uscale * utranslate` is invertible, and no normal is zero after the normal matrix;
/// - the light is not on a vertex;
/// - `a + b d + c d^2` is positive (and finite) at every vertex; in per-fragment shading also at
///   every point inside every triangle: for a triangle whose points lie between distances
///   `d_min` (the distance from the light to the triangle) and `d_max` (to its farthest
///   vertex), the minimum of the quadratic on `[d_min, d_max]`, which is at an end or, for
///   `c > 0`, at `-b / 2c` if that lies between them.
///
/// Only vertices that a triangle uses are checked: the others never reach the screen. Negative
/// coefficients are allowed wherever the denominator stays positive. Per-fragment shading can
/// still fail while drawing, where an interpolated normal cancels out or a pixel sample falls
/// exactly on the light; [`super::render_reference`] reports those with their pixel.
pub fn check_defined(
    lighting: &Lighting,
    transform: &Transform,
    mesh: &Mesh,
    interpolation: Interpolation,
) -> Result<(), UndefinedScene> {
    shade_mesh(&mesh.positions, &mesh.normals, &mesh.triangles, lighting, transform, interpolation)
        .map(drop)
}

/// Checks the scene as [`check_defined`] says and shades every vertex a triangle uses. The other
/// vertices get zeros, which the rasterizer never reads.
pub(crate) fn shade_mesh(
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
    triangles: &[[u32; 3]],
    lighting: &Lighting,
    transform: &Transform,
    interpolation: Interpolation,
) -> Result<Vec<RasterVertex>, UndefinedScene> {
    if normals.len() != positions.len() {
        return Err(UndefinedScene::NormalCount {
            positions: positions.len(),
            normals: normals.len(),
        });
    }
    let mut used = vec![false; positions.len()];
    for (triangle, corners) in triangles.iter().enumerate() {
        for &index in corners {
            let slot = used.get_mut(index as usize);
            let slot = slot.ok_or(UndefinedScene::IndexOutOfRange {
                triangle,
                index,
                vertex_count: positions.len(),
            })?;
            *slot = true;
        }
    }
    check_uniforms(lighting, transform)?;
    let model = transform.model();
    let normal_matrix = normal_matrix(model)
        .ok_or(UndefinedScene::SingularTransform { determinant: model.determinant() })?;

    let unused = RasterVertex {
        clip: DVec4::ZERO,
        color: DVec4::ZERO,
        probe: ProbeSample::default(),
        position: DVec3::ZERO,
        normal: DVec3::ZERO,
    };
    let mut vertices = vec![unused; positions.len()];
    for (index, vertex) in vertices.iter_mut().enumerate() {
        if !used[index] {
            continue;
        }
        // The mesh is indexed by u32, so every used index fits.
        let at = Site::Vertex(index as u32);
        let position = DVec3::from_array(positions[index].map(f64::from));
        let normal = DVec3::from_array(normals[index].map(f64::from));
        if !position.is_finite() {
            return Err(UndefinedScene::NonFiniteVertex { at, attribute: "position" });
        }
        if !normal.is_finite() {
            return Err(UndefinedScene::NonFiniteVertex { at, attribute: "normal" });
        }
        let clip = model * position.extend(1.0);
        if !clip.is_finite() {
            return Err(UndefinedScene::Overflow { at, quantity: "gl_Position" });
        }
        let normal = unit_normal(normal_matrix * normal, at)?;
        let reflection = light_checked(lighting, clip.truncate(), normal, at)?;
        *vertex = RasterVertex {
            clip,
            color: reflection.color(),
            probe: reflection.probe(),
            position: reflection.position,
            normal,
        };
    }

    if interpolation == Interpolation::PerFragment {
        for (triangle, corners) in triangles.iter().enumerate() {
            let points = corners.map(|index| vertices[index as usize].position);
            check_triangle_attenuation(lighting, points, triangle)?;
        }
    }
    Ok(vertices)
}

/// The formula at one fragment of per-fragment shading: `normal` is the interpolated (not yet
/// renormalized) normal.
pub(crate) fn shade_fragment(
    lighting: &Lighting,
    position: DVec3,
    normal: DVec3,
    at: Site,
) -> Result<Reflection, UndefinedScene> {
    let normal = unit_normal(normal, at)?;
    light_checked(lighting, position, normal, at)
}

fn check_uniforms(lighting: &Lighting, transform: &Transform) -> Result<(), UndefinedScene> {
    const COMPONENTS: [&str; 4] = ["x", "y", "z", "w"];
    for (name, value) in lighting.named_values() {
        for (component, &value) in COMPONENTS.iter().zip(&value) {
            if !value.is_finite() {
                return Err(UndefinedScene::NonFiniteValue {
                    name: format!("{name}.{component}"),
                    value,
                });
            }
        }
    }
    for (name, matrix) in [("uscale", transform.uscale), ("utranslate", transform.utranslate)] {
        for (column, values) in matrix.to_cols_array_2d().iter().enumerate() {
            for (row, &value) in values.iter().enumerate() {
                if !value.is_finite() {
                    return Err(UndefinedScene::NonFiniteValue {
                        name: format!("{name}[{column}][{row}]"),
                        value,
                    });
                }
            }
        }
    }
    Ok(())
}

/// `normalize(normal)`, where only an exactly zero normal is an error (see
/// [`normalize_without_underflow`]).
fn unit_normal(normal: DVec3, at: Site) -> Result<DVec3, UndefinedScene> {
    if !normal.is_finite() {
        return Err(UndefinedScene::Overflow { at, quantity: "the transformed normal" });
    }
    let largest = normal.abs().max_element();
    if largest == 0.0 {
        return Err(UndefinedScene::ZeroNormal { at });
    }
    Ok(normalize_without_underflow(normal))
}

/// The light at `position` with unit normal `normal`, where each step of the formula is defined.
fn light_checked(
    lighting: &Lighting,
    position: DVec3,
    normal: DVec3,
    at: Site,
) -> Result<Reflection, UndefinedScene> {
    let reflection = reflect(lighting, position, normal);
    let distance = reflection.distance;
    if !distance.is_finite() {
        return Err(UndefinedScene::Overflow { at, quantity: "the distance to the light" });
    }
    let size = lighting.light_point().length().max(position.length());
    if distance <= LIGHT_COINCIDENCE * size {
        return Err(UndefinedScene::LightAtPoint { at, distance });
    }
    let denominator = reflection.denominator;
    if !(denominator > 0.0 && denominator.is_finite()) {
        return Err(UndefinedScene::AttenuationNotPositive { at, distance, denominator });
    }
    if !reflection.color().is_finite() {
        return Err(UndefinedScene::Overflow { at, quantity: "vColor" });
    }
    Ok(reflection)
}

/// The per-fragment attenuation check of one triangle (see [`check_defined`]).
fn check_triangle_attenuation(
    lighting: &Lighting,
    points: [DVec3; 3],
    triangle: usize,
) -> Result<(), UndefinedScene> {
    let light = lighting.light_point();
    let nearest = distance_to_triangle(light, points);
    let farthest = points.iter().map(|point| point.distance(light)).fold(0.0, f64::max);
    let [_, b, c, _] = lighting.light_att;
    let mut candidates = vec![nearest, farthest];
    if c > 0.0 {
        let apex = -b / (2.0 * c);
        if nearest < apex && apex < farthest {
            candidates.push(apex);
        }
    }
    for distance in candidates {
        let denominator = lighting.attenuation_denominator(distance);
        if !(denominator > 0.0 && denominator.is_finite()) {
            return Err(UndefinedScene::AttenuationNotPositiveInside {
                triangle,
                distance,
                denominator,
            });
        }
    }
    Ok(())
}

/// The distance from `point` to the closest point of the (filled) triangle: to its plane where
/// the point projects inside it, else to the nearest edge. A degenerate triangle (no plane) is
/// its edges.
fn distance_to_triangle(point: DVec3, [a, b, c]: [DVec3; 3]) -> f64 {
    let edges = [(a, b), (b, c), (c, a)];
    let to_edges = edges
        .iter()
        .map(|&(start, end)| distance_to_segment(point, start, end))
        .fold(f64::INFINITY, f64::min);
    let normal = (b - a).cross(c - a);
    let normal_squared = normal.length_squared();
    if normal_squared == 0.0 || !normal_squared.is_finite() {
        return to_edges;
    }
    let height = (point - a).dot(normal) / normal_squared;
    let projected = point - normal * height;
    let inside =
        edges.iter().all(|&(start, end)| (end - start).cross(projected - start).dot(normal) >= 0.0);
    if inside { to_edges.min(point.distance(projected)) } else { to_edges }
}

fn distance_to_segment(point: DVec3, start: DVec3, end: DVec3) -> f64 {
    let along = end - start;
    let length_squared = along.length_squared();
    let t = if length_squared > 0.0 {
        ((point - start).dot(along) / length_squared).clamp(0.0, 1.0)
    } else {
        0.0
    };
    point.distance(start + along * t)
}
