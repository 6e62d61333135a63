//! The reference: the lecture's lighting model (LEC23, HW#22) evaluated in f64 on the CPU, and
//! a CPU rasterizer that draws it as the course's OpenGL program would.
//!
//! The lecture's vertex shader, which this module follows line by line, is
//!
//! ```glsl
//! vec4 vPosition = uscale * utranslate * aPosition;
//! vec4 ambient = light_ambient * material_ambient;
//! mat4 mNormal = transpose(inverse(uscale*utranslate));
//! vec4 vNormal = mNormal * aNormal;
//! vec3 N = normalize(vNormal.xyz);
//! vec3 L = normalize(light_position.xyz - vPosition.xyz);
//! float d = length(light_position.xyz - vPosition.xyz);
//! float denom = light_att.x + light_att.y * d + light_att.z * d * d;
//! vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;
//! vColor = ambient + diffuse;
//! gl_Position = vPosition;
//! ```
//!
//! with `aPosition = vec4(x, y, z, 1)` and `aNormal = vec4(x, y, z, 0)`. Everything is a `vec4`,
//! so the alpha channel is `La.a * ka.a + Ld.a * kd.a * max(l.n, 0) / denom` too, as the lecture
//! computes it; the 8-bit target clamps it later. The light's `w` is not used (the lecture
//! takes `.xyz`), and the attenuation is applied to the diffuse term only.
//!
//! - [`Lighting`] and [`Transform`] are the scene's uniforms; [`shade_vertex`] is the vertex
//!   shader, returning every quantity a viewer's pixel probe shows ([`VertexShade`]).
//! - [`normal_matrix`] is `transpose(inverse(M))` computed as the cofactor matrix (see there).
//! - [`check_defined`] says, before anything is drawn, whether the math is defined at every
//!   point that will be shaded; where it is not, the answer is an [`UndefinedScene`] naming
//!   the vertex (or pixel) and the value, never a NaN in an image.
//! - [`render_reference`] shades a mesh and draws it with [`raster`], per vertex as the lecture
//!   does ([`Interpolation::PerVertex`], Gouraud) or per fragment ([`Interpolation::PerFragment`],
//!   the same formula evaluated at every pixel).
//!
//! Tests: `tests/phong.rs` (hand-computed lecture values, the attenuation law, rasterizer rules,
//! extreme scales and distances, and a pseudo-random sweep over valid scenes).

mod check;
pub mod mistakes;
pub mod raster;

use glam::{DMat3, DMat4, DVec3, DVec4};

pub use check::{Site, UndefinedScene, check_defined};
pub use raster::{
    Corners, FragmentSite, Interpolated, ProbeSample, RasterVertex, ReferenceImage, raster,
    rasterize, rasterize_with,
};

/// The lecture's light and material uniforms, as `setLightAndMaterial` hands them to
/// `glUniform4fv` (promoted from `GLfloat` to f64).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    /// `light_position`; only `xyz` is used, as in the lecture.
    pub light_position: [f64; 4],
    /// `light_ambient`, L_a per channel (RGBA).
    pub light_ambient: [f64; 4],
    /// `light_diffuse`, L_d per channel (RGBA).
    pub light_diffuse: [f64; 4],
    /// `light_att`: the attenuation coefficients a = x, b = y, c = z of `1/(a + b d + c d^2)`;
    /// `w` is not used.
    pub light_att: [f64; 4],
    /// `material_ambient`, k_a per channel (RGBA).
    pub material_ambient: [f64; 4],
    /// `material_diffuse`, k_d per channel (RGBA).
    pub material_diffuse: [f64; 4],
}

impl Lighting {
    /// The lighting a scene's uniform values give, by GLSL name; a value the scene leaves out
    /// is zero, as an unset uniform is in GL.
    pub fn from_uniforms(uniforms: &std::collections::BTreeMap<String, Vec<f64>>) -> Lighting {
        let value = |name: &str| -> [f64; 4] {
            let mut value = [0.0; 4];
            for (slot, number) in value.iter_mut().zip(uniforms.get(name).into_iter().flatten()) {
                *slot = *number;
            }
            value
        };
        Lighting {
            light_position: value("light_position"),
            light_ambient: value("light_ambient"),
            light_diffuse: value("light_diffuse"),
            light_att: value("light_att"),
            material_ambient: value("material_ambient"),
            material_diffuse: value("material_diffuse"),
        }
    }

    /// The uniforms by their GLSL names, in declaration order (for messages and validation).
    pub fn named_values(&self) -> [(&'static str, [f64; 4]); 6] {
        [
            ("light_position", self.light_position),
            ("light_ambient", self.light_ambient),
            ("light_diffuse", self.light_diffuse),
            ("light_att", self.light_att),
            ("material_ambient", self.material_ambient),
            ("material_diffuse", self.material_diffuse),
        ]
    }

    /// The light's position, `light_position.xyz`.
    pub fn light_point(&self) -> DVec3 {
        DVec4::from_array(self.light_position).truncate()
    }

    /// The attenuation denominator `a + b d + c d^2` at distance `distance`.
    pub fn attenuation_denominator(&self, distance: f64) -> f64 {
        let [a, b, c, _] = self.light_att;
        a + b * distance + c * distance * distance
    }

    /// The ambient term `light_ambient * material_ambient`, the same at every point.
    pub fn ambient(&self) -> DVec4 {
        DVec4::from_array(self.light_ambient) * DVec4::from_array(self.material_ambient)
    }
}

/// The lecture's two matrix uniforms; the model matrix is `uscale * utranslate`, in that order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// `uscale`.
    pub uscale: DMat4,
    /// `utranslate`.
    pub utranslate: DMat4,
}

impl Transform {
    /// Both matrices the identity: model coordinates are clip coordinates.
    pub const IDENTITY: Transform =
        Transform { uscale: DMat4::IDENTITY, utranslate: DMat4::IDENTITY };

    /// Builds the transform from two column-major arrays, as `glUniformMatrix4fv` takes them.
    /// The transform a scene's `uscale` and `utranslate` give (identity where one is missing).
    pub fn from_uniforms(uniforms: &std::collections::BTreeMap<String, Vec<f64>>) -> Transform {
        let matrix = |name: &str| {
            uniforms
                .get(name)
                .and_then(|numbers| <[f64; 16]>::try_from(numbers.as_slice()).ok())
                .map_or(DMat4::IDENTITY, |numbers| DMat4::from_cols_array(&numbers))
        };
        Transform { uscale: matrix("uscale"), utranslate: matrix("utranslate") }
    }

    pub fn from_cols_arrays(uscale: &[f64; 16], utranslate: &[f64; 16]) -> Transform {
        Transform {
            uscale: DMat4::from_cols_array(uscale),
            utranslate: DMat4::from_cols_array(utranslate),
        }
    }

    /// The model matrix `uscale * utranslate`, which also takes positions to clip space (the
    /// lecture has no view or projection matrix).
    pub fn model(&self) -> DMat4 {
        self.uscale * self.utranslate
    }
}

/// How colors vary across a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Shade at the vertices and interpolate the colors (Gouraud), as the lecture's program
    /// does: this is the reference for HW#22.
    #[default]
    PerVertex,
    /// Interpolate the position `vPosition.xyz` and the unit normal `N` and evaluate the same
    /// formula at every fragment, renormalizing the interpolated normal (Phong shading).
    PerFragment,
}

/// Everything the lecture's vertex shader computes for one vertex: what a viewer's pixel probe
/// shows, and what the rasterizer interpolates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VertexShade {
    /// `gl_Position = vPosition`, in clip space.
    pub clip: DVec4,
    /// `vPosition.xyz`, the point that `L` and `d` are measured from.
    pub position: DVec3,
    /// `N`, the transformed normal, normalized.
    pub normal: DVec3,
    /// `vColor = ambient + diffuse`, unclamped.
    pub color: DVec4,
    /// `dot(L, N)` before it is clamped at zero (negative on the side away from the light).
    pub n_dot_l: f64,
    /// `d`, the distance from the point to the light.
    pub distance: f64,
    /// The attenuation factor `1/(a + b d + c d^2)` that multiplies the diffuse term.
    pub attenuation: f64,
    /// `light_ambient * material_ambient`.
    pub ambient: DVec4,
    /// `max(dot(L, N), 0) * light_diffuse * material_diffuse / denom`.
    pub diffuse: DVec4,
}

/// The normal matrix of `model`: the upper 3x3 of `transpose(inverse(model))`, up to a positive
/// factor, or `None` where `model` is singular (determinant zero or not finite), where GL's
/// `inverse` divides by zero.
///
/// It is computed as `sign(det) * C`, where `C` is the upper 3x3 of the cofactor matrix of the
/// 4x4 `model`: since `inverse(M) = adj(M) / det(M)` and `adj(M) = transpose(C)`,
/// `transpose(inverse(M)) = C / det(M)`. Three reasons to prefer it to an explicit inverse:
/// - `N` is normalized afterwards, so the factor `1/|det|` changes nothing, and leaving it out
///   never divides by a determinant that is tiny (uniform scale 1e-6 gives det 1e-18) or huge.
///   Each cofactor is a 3x3 determinant of the matrix's own entries, with no division at all:
///   for the lecture's scale-times-translate matrices it is a product of two scale factors,
///   correct to an ulp for any scales from 1e-6 to 1e6, uniform or not. Only the sign of the
///   4x4 determinant is used.
/// - Keeping `sign(det)` keeps GL's orientation: for a mirroring matrix (det < 0) `C` alone would
///   flip every normal, while `transpose(inverse(M))` does not.
/// - It is the full 4x4 cofactor, not the 3x3 one of the upper block, so it equals GL's
///   `(transpose(inverse(M)) * vec4(n, 0)).xyz` even for a matrix with a projective bottom row;
///   for an affine matrix the two agree.
pub fn normal_matrix(model: DMat4) -> Option<DMat3> {
    let determinant = model.determinant();
    if determinant == 0.0 || !determinant.is_finite() {
        return None;
    }
    let rows = [model.row(0), model.row(1), model.row(2), model.row(3)].map(|row| row.to_array());
    let sign = determinant.signum();
    let cofactor = |row: usize, col: usize| {
        let mut minor = [[0.0; 3]; 3];
        for (minor_row, source_row) in (0..4).filter(|&r| r != row).enumerate() {
            for (minor_col, source_col) in (0..4).filter(|&c| c != col).enumerate() {
                minor[minor_row][minor_col] = rows[source_row][source_col];
            }
        }
        let minor_determinant = DMat3::from_cols_array_2d(&minor).determinant();
        if (row + col).is_multiple_of(2) { minor_determinant } else { -minor_determinant }
    };
    // DMat3 is column-major: column j holds the cofactors C_0j, C_1j, C_2j.
    let column =
        |col: usize| DVec3::new(cofactor(0, col), cofactor(1, col), cofactor(2, col)) * sign;
    Some(DMat3::from_cols(column(0), column(1), column(2)))
}

/// The lecture's vertex shader for one vertex, in f64: `position` is `aPosition.xyz` (w = 1) and
/// `normal` is `aNormal.xyz` (w = 0), in model coordinates.
///
/// This is the bare formula, as a GPU runs it: where the math is undefined (a singular matrix,
/// a zero normal, the light on the vertex, a denominator of zero) the result holds NaN or
/// infinity. [`check_defined`] and [`render_reference`] say which case it is instead.
pub fn shade_vertex(
    lighting: &Lighting,
    transform: &Transform,
    position: DVec3,
    normal: DVec3,
) -> VertexShade {
    let model = transform.model();
    let normal_matrix = normal_matrix(model).unwrap_or(DMat3::NAN);
    let clip = model * position.extend(1.0);
    let normal = normalize_without_underflow(normal_matrix * normal);
    let reflection = reflect(lighting, clip.truncate(), normal);
    reflection.shade(clip, normal)
}

/// `normalize(v)`, computed after dividing `v` by its largest component, so that the cofactors
/// of a tiny scale (components around 1e-200, whose squares underflow) still normalize, and an
/// axis-aligned vector comes out exactly unit. A zero vector gives NaN, as `normalize` does.
pub(crate) fn normalize_without_underflow(v: DVec3) -> DVec3 {
    (v / v.abs().max_element()).normalize()
}

/// The part of the formula after the transform: the light seen from `position` with unit
/// normal `normal` (both in the space the lecture lights in, that of `vPosition`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Reflection {
    pub(crate) position: DVec3,
    pub(crate) n_dot_l: f64,
    pub(crate) distance: f64,
    pub(crate) denominator: f64,
    pub(crate) ambient: DVec4,
    pub(crate) diffuse: DVec4,
}

impl Reflection {
    pub(crate) fn color(&self) -> DVec4 {
        self.ambient + self.diffuse
    }

    pub(crate) fn probe(&self) -> ProbeSample {
        ProbeSample {
            n_dot_l: self.n_dot_l,
            distance: self.distance,
            attenuation: 1.0 / self.denominator,
            ambient: self.ambient,
            diffuse: self.diffuse,
        }
    }

    fn shade(&self, clip: DVec4, normal: DVec3) -> VertexShade {
        VertexShade {
            clip,
            position: self.position,
            normal,
            color: self.color(),
            n_dot_l: self.n_dot_l,
            distance: self.distance,
            attenuation: 1.0 / self.denominator,
            ambient: self.ambient,
            diffuse: self.diffuse,
        }
    }
}

pub(crate) fn reflect(lighting: &Lighting, position: DVec3, normal: DVec3) -> Reflection {
    let to_light = lighting.light_point() - position;
    let distance = to_light.length();
    let n_dot_l = (to_light / distance).dot(normal);
    let denominator = lighting.attenuation_denominator(distance);
    let diffuse = n_dot_l.max(0.0)
        * DVec4::from_array(lighting.light_diffuse)
        * DVec4::from_array(lighting.material_diffuse)
        / denominator;
    Reflection { position, n_dot_l, distance, denominator, ambient: lighting.ambient(), diffuse }
}

/// Shades `positions`/`normals` (the model's f32 data, promoted to f64) with the lecture's
/// formula and draws `triangles` into a `resolution = [width, height]` image cleared to
/// `background`, as the course's OpenGL program would (see [`raster`] for GL's rules as kept).
///
/// The scene is checked first, exactly as [`check_defined`] checks it; in
/// [`Interpolation::PerFragment`] a fragment where the formula is undefined (an interpolated
/// normal that cancels out, the light exactly on the surface) is an error too, naming its pixel.
#[expect(
    clippy::too_many_arguments,
    reason = "the reference's inputs are the scene's separate parts"
)]
pub fn render_reference(
    mesh_positions: &[[f32; 3]],
    mesh_normals: &[[f32; 3]],
    triangles: &[[u32; 3]],
    lighting: &Lighting,
    transform: &Transform,
    resolution: [u32; 2],
    background: [f64; 4],
    interpolation: Interpolation,
) -> Result<ReferenceImage, UndefinedScene> {
    let vertices = check::shade_mesh(
        mesh_positions,
        mesh_normals,
        triangles,
        lighting,
        transform,
        interpolation,
    )?;
    let background = DVec4::from_array(background);
    match interpolation {
        Interpolation::PerVertex => Ok(rasterize(&vertices, triangles, resolution, background)),
        Interpolation::PerFragment => {
            rasterize_with(&vertices, triangles, resolution, background, |fragment, [x, y]| {
                let reflection = check::shade_fragment(
                    lighting,
                    fragment.position,
                    fragment.normal,
                    Site::Fragment { x, y },
                )?;
                Ok((reflection.color(), reflection.probe()))
            })
        }
    }
}
