//! The lecture's HW#22 formula at one point, in f64, and the same formula with one mistake of
//! DESIGN.md's catalogue in it: what a student who made exactly that mistake would show at a
//! probe. A mistake is named when its formula, and only its, gives the student's colour at
//! every probe.

use glam::{DMat3, DMat4, DVec3, DVec4};

use super::Probe;
use crate::result::MistakeId;

/// What `max(dot(L, N), 0.0)` became.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Response {
    /// `max(c, 0)`, the lecture's.
    Clamped,
    /// `c`: the back side lit negatively.
    Unclamped,
    /// `abs(c)`: lit from both sides.
    Abs,
    /// `c * 0.5 + 0.5` (Valve's half-Lambert).
    HalfLambert,
}

/// Where the light vector and distance are measured from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightFrom {
    /// `light_position.xyz - vPosition.xyz`, the lecture's.
    World,
    /// `light_position.xyz - aPosition.xyz`: the untransformed position.
    Model,
    /// `(uscale * utranslate * light_position).xyz - vPosition.xyz`: the light moved by the
    /// model's matrix.
    Transformed,
    /// `-vPosition.xyz`: from the eye at the origin, not from the light.
    Eye,
}

/// Which of the lecture's lights or materials a term uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pick {
    Ambient,
    Diffuse,
    /// None: the factor left out.
    One,
}

/// How the normal reaches the lighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalMatrix {
    /// `transpose(inverse(uscale * utranslate))`, the lecture's.
    InverseTranspose,
    /// `uscale * utranslate` itself.
    Model,
    /// Not transformed at all.
    None,
}

/// One way of computing the colour at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Formula {
    pub response: Response,
    /// `L` points from the light to the surface.
    pub reversed: bool,
    pub normalize_l: bool,
    pub normalize_n: bool,
    pub normal_matrix: NormalMatrix,
    pub light_from: LightFrom,
    /// `d` from the untransformed position (the light vector from the transformed one).
    pub distance_in_model_space: bool,
    /// Attenuation: `None` is the lecture's `a + b d + c d^2`; `Some(p)` is
    /// `a d^p0 + b d^p1 + c d^p2`.
    pub powers: Option<[f64; 3]>,
    pub attenuation: bool,
    /// The colour multiplied by the denominator instead of divided.
    pub multiplied: bool,
    pub attenuation_on_ambient: bool,
    pub ambient: bool,
    pub diffuse: bool,
    /// The light and the material of the ambient term, and of the diffuse term.
    pub ambient_terms: (Pick, Pick),
    pub diffuse_terms: (Pick, Pick),
    /// `utranslate * uscale` instead of `uscale * utranslate` for the position.
    pub swapped_transform: bool,
    /// The colour is `material_diffuse`.
    pub constant: bool,
    /// The colour's channels read in the order b, g, r.
    pub reversed_channels: bool,
    /// `pow(color, 1/2.2)`.
    pub gamma: bool,
}

impl Formula {
    /// The lecture's program.
    pub const LECTURE: Formula = Formula {
        response: Response::Clamped,
        reversed: false,
        normalize_l: true,
        normalize_n: true,
        normal_matrix: NormalMatrix::InverseTranspose,
        light_from: LightFrom::World,
        distance_in_model_space: false,
        powers: None,
        attenuation: true,
        multiplied: false,
        attenuation_on_ambient: false,
        ambient: true,
        diffuse: true,
        ambient_terms: (Pick::Ambient, Pick::Ambient),
        diffuse_terms: (Pick::Diffuse, Pick::Diffuse),
        swapped_transform: false,
        constant: false,
        reversed_channels: false,
        gamma: false,
    };

    /// `gl_Position`, in clip space.
    pub fn clip(&self, probe: &Probe) -> DVec4 {
        let (uscale, utranslate) = probe.matrices();
        let model = if self.swapped_transform { utranslate * uscale } else { uscale * utranslate };
        model * probe.position().extend(1.0)
    }

    /// The colour the window shows (RGB, clamped to [0, 1]).
    pub fn color(&self, probe: &Probe) -> [f64; 3] {
        let lighting = &probe.lighting;
        let (uscale, utranslate) = probe.matrices();
        let model = uscale * utranslate;
        let model_point = probe.position();
        let world = self.clip(probe).truncate();
        let normal = probe.normal();
        let transformed = match self.normal_matrix {
            NormalMatrix::InverseTranspose => {
                (model.inverse().transpose() * normal.extend(0.0)).truncate()
            }
            NormalMatrix::Model => DMat3::from_mat4(model) * normal,
            NormalMatrix::None => normal,
        };
        let n = if self.normalize_n { transformed.normalize() } else { transformed };
        let light = DVec4::from_array(lighting.light_position);
        let (light_point, from) = match self.light_from {
            LightFrom::World => (light.truncate(), world),
            LightFrom::Model => (light.truncate(), model_point),
            LightFrom::Transformed => ((model * light).truncate(), world),
            LightFrom::Eye => (DVec3::ZERO, world),
        };
        let to_light = light_point - from;
        let l = if self.normalize_l { to_light.normalize() } else { to_light };
        let l = if self.reversed { -l } else { l };
        // d from the same light as L (the eye's student still measures d to the light).
        let (distance_to, distance_from) = match self.light_from {
            LightFrom::Eye => (light.truncate(), world),
            _ => (light_point, from),
        };
        let distance_from = if self.distance_in_model_space { model_point } else { distance_from };
        let d = (distance_to - distance_from).length();
        let cosine = l.dot(n);
        let response = match self.response {
            Response::Clamped => cosine.max(0.0),
            Response::Unclamped => cosine,
            Response::Abs => cosine.abs(),
            Response::HalfLambert => cosine * 0.5 + 0.5,
        };
        let [a, b, c, _] = lighting.light_att;
        let denominator = match (self.attenuation, self.powers) {
            (false, _) => 1.0,
            (true, None) => a + b * d + c * d * d,
            (true, Some([p, q, r])) => a * d.powf(p) + b * d.powf(q) + c * d.powf(r),
        };
        let denominator = if self.multiplied { 1.0 / denominator } else { denominator };
        let v = DVec4::from_array;
        let light = |pick: Pick| match pick {
            Pick::Ambient => v(lighting.light_ambient),
            Pick::Diffuse => v(lighting.light_diffuse),
            Pick::One => DVec4::ONE,
        };
        let material = |pick: Pick| match pick {
            Pick::Ambient => v(lighting.material_ambient),
            Pick::Diffuse => v(lighting.material_diffuse),
            Pick::One => DVec4::ONE,
        };
        let term = |(l, m): (Pick, Pick)| light(l) * material(m);
        let mut ambient = term(self.ambient_terms);
        if self.attenuation_on_ambient {
            ambient /= denominator;
        }
        let diffuse = response * term(self.diffuse_terms) / denominator;
        let mut color = match (self.ambient, self.diffuse) {
            (true, true) => ambient + diffuse,
            (true, false) => ambient,
            (false, true) => diffuse,
            (false, false) => DVec4::ZERO,
        };
        if self.constant {
            color = v(lighting.material_diffuse);
        }
        let mut rgb = [color.x, color.y, color.z].map(|value| value.clamp(0.0, 1.0));
        if self.reversed_channels {
            rgb.reverse();
        }
        if self.gamma {
            rgb = rgb.map(|value| value.powf(1.0 / 2.2));
        }
        rgb
    }
}

/// The catalogue's mistakes that a formula can state, each the lecture's formula with that one
/// mistake (`transform_missing`, `nothing_drawn`, `flat_shading` and `nan_output` are seen
/// otherwise; `attenuation_wrong_formula` is found by fitting the law, `law`).
pub fn candidates() -> Vec<(MistakeId, Formula)> {
    use Pick::{Ambient as A, Diffuse as D, One};
    let lecture = Formula::LECTURE;
    let mut list = vec![
        (MistakeId::NoDiffuseClamp, Formula { response: Response::Unclamped, ..lecture }),
        (MistakeId::DiffuseTwoSided, Formula { response: Response::Abs, ..lecture }),
        (MistakeId::HalfLambert, Formula { response: Response::HalfLambert, ..lecture }),
        (MistakeId::AttenuationOnAmbient, Formula { attenuation_on_ambient: true, ..lecture }),
        (MistakeId::AttenuationMissing, Formula { attenuation: false, ..lecture }),
        (MistakeId::AttenuationWrongFormula, Formula { multiplied: true, ..lecture }),
        (MistakeId::DistanceInModelSpace, Formula { distance_in_model_space: true, ..lecture }),
        (MistakeId::LightInModelSpace, Formula { light_from: LightFrom::Model, ..lecture }),
        (MistakeId::LightTransformed, Formula { light_from: LightFrom::Transformed, ..lecture }),
        (MistakeId::Headlight, Formula { light_from: LightFrom::Eye, ..lecture }),
        (MistakeId::LightVectorReversed, Formula { reversed: true, ..lecture }),
        (MistakeId::LightVectorNotNormalized, Formula { normalize_l: false, ..lecture }),
        (MistakeId::NormalNotNormalized, Formula { normalize_n: false, ..lecture }),
        (MistakeId::WrongNormalMatrix, Formula { normal_matrix: NormalMatrix::Model, ..lecture }),
        (MistakeId::WrongNormalMatrix, Formula { normal_matrix: NormalMatrix::None, ..lecture }),
        (MistakeId::TransformOrder, Formula { swapped_transform: true, ..lecture }),
        (MistakeId::MissingAmbient, Formula { ambient: false, ..lecture }),
        (MistakeId::MissingDiffuse, Formula { diffuse: false, ..lecture }),
        (MistakeId::ChannelMixup, Formula { reversed_channels: true, ..lecture }),
        (MistakeId::GammaApplied, Formula { gamma: true, ..lecture }),
        (MistakeId::ConstantColor, Formula { constant: true, ..lecture }),
    ];
    // A light or a material taken from the other term, or left out.
    for (ambient_terms, diffuse_terms) in [
        ((A, D), (D, D)),
        ((D, A), (D, D)),
        ((D, D), (D, D)),
        ((A, A), (D, A)),
        ((A, A), (A, D)),
        ((A, A), (A, A)),
        ((D, D), (A, A)),
        ((D, A), (A, D)),
        ((A, D), (D, A)),
    ] {
        let formula = Formula { ambient_terms, diffuse_terms, ..lecture };
        list.push((MistakeId::WrongLightTerm, formula));
    }
    for (ambient_terms, diffuse_terms) in
        [((A, One), (D, D)), ((A, A), (D, One)), ((A, One), (D, One))]
    {
        let formula = Formula { ambient_terms, diffuse_terms, ..lecture };
        list.push((MistakeId::MissingMaterialTerm, formula));
    }
    list
}

/// The model matrix's pieces as the lecture's uniforms give them.
pub(super) fn matrices(uscale: &[f64; 16], utranslate: &[f64; 16]) -> (DMat4, DMat4) {
    (DMat4::from_cols_array(uscale), DMat4::from_cols_array(utranslate))
}
