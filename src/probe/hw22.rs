//! HW#22's probe set: points and settings chosen so that each term of the lecture's formula is
//! seen alone and below saturation, inside the inputs the course uses (the light 1 to 8 units
//! away with w = 1, attenuation coefficients 0 to 1, the lecture's scales).
//!
//! - `ambient.*`: the diffuse light off; k_a and L_a with distinct channels; `*.attenuated`
//!   the same with attenuation, as a ratio (the lecture's ambient does not change with it).
//! - `diffuse.*`: l·n from 1 to -1 with some ambient on, so that negative light shows; measured
//!   as the change from `diffuse.base` (the same setting with the diffuse light off).
//! - `attenuation.*`: l·n = 1, no ambient, d = 1, 2, 4, 8 and (a, b, c) each alone, all three,
//!   and mixed; measured as the ratio to (1, 0, 0) at the same d, which leaves the law alone.
//! - `normal.*`: normals of length 0.5 and 2 in the model, as a ratio to the unit normal.
//! - `space.*`: a uniform and a non-uniform scale with a translation, so the normal matrix and
//!   the space of l and d show; `space.*.distance` as a ratio to the same point unattenuated.

use glam::{DMat4, DVec3};

use super::{Measure, Probe};
use crate::phong::Lighting;
use crate::result::CheckId;

/// f32 as the C program hands a value to GL, widened back.
fn f32s<const N: usize>(values: [f64; N]) -> [f64; N] {
    values.map(|value| f64::from(value as f32))
}

struct Setting {
    ambient_light: [f64; 3],
    ambient_material: [f64; 3],
    diffuse_light: [f64; 3],
    diffuse_material: [f64; 3],
    attenuation: [f64; 3],
    uscale: DMat4,
    utranslate: DMat4,
    /// Model-space point and unit normal.
    position: DVec3,
    normal: DVec3,
    /// The normal's length as fed (the direction stays `normal`'s).
    normal_length: f64,
    /// l·n and d in the lecture's space.
    cosine: f64,
    distance: f64,
}

const POINT: DVec3 = DVec3::new(0.1, -0.2, 0.3);

impl Setting {
    fn base() -> Setting {
        Setting {
            ambient_light: [0.0; 3],
            ambient_material: [0.0; 3],
            diffuse_light: [0.0; 3],
            diffuse_material: [0.0; 3],
            attenuation: [1.0, 0.0, 0.0],
            uscale: DMat4::IDENTITY,
            utranslate: DMat4::IDENTITY,
            position: POINT,
            normal: DVec3::new(0.0, 0.6, 0.8),
            normal_length: 1.0,
            cosine: 1.0,
            distance: 3.0,
        }
    }

    fn probe(&self, id: &str, check: CheckId, measure: Measure) -> Probe {
        let model = self.uscale * self.utranslate;
        let world = (model * self.position.extend(1.0)).truncate();
        let world_normal =
            (model.inverse().transpose() * self.normal.extend(0.0)).truncate().normalize();
        // A unit vector across the normal, so the light can sit at any angle to it.
        let across = world_normal.cross(DVec3::new(1.0, 0.0, 0.0)).normalize();
        let sine = (1.0 - self.cosine * self.cosine).max(0.0).sqrt();
        let direction = world_normal * self.cosine + across * sine;
        let light = world + direction * self.distance;
        let rgb1 = |v: [f64; 3]| f32s([v[0], v[1], v[2], 1.0]);
        let normal = self.normal * self.normal_length;
        Probe {
            id: id.to_owned(),
            check,
            measure,
            lighting: Lighting {
                light_position: f32s([light.x, light.y, light.z, 1.0]),
                light_ambient: rgb1(self.ambient_light),
                light_diffuse: rgb1(self.diffuse_light),
                light_att: f32s([
                    self.attenuation[0],
                    self.attenuation[1],
                    self.attenuation[2],
                    0.0,
                ]),
                material_ambient: rgb1(self.ambient_material),
                material_diffuse: rgb1(self.diffuse_material),
            },
            uscale: f32s(self.uscale.to_cols_array()),
            utranslate: f32s(self.utranslate.to_cols_array()),
            position: [self.position.x as f32, self.position.y as f32, self.position.z as f32],
            normal: [normal.x as f32, normal.y as f32, normal.z as f32],
            n_dot_l: self.cosine,
            distance: self.distance,
        }
    }
}

/// The roles the probes set (the lecture's names); a rubric whose roles include them all is
/// probed with this set.
pub const ROLES: [&str; 8] = [
    "uscale",
    "utranslate",
    "light_position",
    "light_ambient",
    "light_diffuse",
    "light_att",
    "material_ambient",
    "material_diffuse",
];

/// Whether `rubric` is HW#22's kind: it has every role the probes set.
pub fn applies(rubric: &crate::scene::rubric::Rubric) -> bool {
    let names = crate::scene::rubric::role_names(&rubric.roles);
    ROLES.iter().all(|role| names.contains(role))
}

/// The probes, in an order where every probe's base comes before it.
pub fn probes() -> Vec<Probe> {
    let mut probes: Vec<Probe> = Vec::new();
    let mut push = |probe: Probe| {
        probes.push(probe);
        probes.len() - 1
    };

    // Ambient alone: the diffuse light off, its material on (a student who mixes the terms
    // shows it). The lecture's ambient does not change with attenuation: the second probe of
    // each pair, attenuated, is measured against the first under the attenuation check.
    for (id, light, material, attenuation, distance) in [
        ("ambient.1", [0.8, 0.5, 0.3], [0.9, 0.6, 0.4], [0.5, 0.25, 0.125], 3.0),
        ("ambient.2", [0.4, 0.7, 0.9], [0.5, 0.3, 0.8], [1.0, 0.5, 0.25], 2.0),
    ] {
        let setting = |attenuation: [f64; 3]| Setting {
            ambient_light: light,
            ambient_material: material,
            diffuse_material: [0.6, 0.7, 0.8],
            attenuation,
            distance,
            cosine: 0.7,
            ..Setting::base()
        };
        let base = push(setting([1.0, 0.0, 0.0]).probe(id, CheckId::Ambient, Measure::Direct));
        let id = format!("{id}.attenuated");
        push(setting(attenuation).probe(&id, CheckId::Attenuation, Measure::Ratio(base)));
    }

    // Diffuse against l·n, over an ambient of 0.2 so that light below zero shows.
    let lit = |cosine: f64, diffuse_light: [f64; 3]| Setting {
        ambient_light: [0.4, 0.4, 0.4],
        ambient_material: [0.5, 0.5, 0.5],
        diffuse_light,
        diffuse_material: [0.7, 0.8, 1.0],
        cosine,
        ..Setting::base()
    };
    let base = push(lit(0.8, [0.0; 3]).probe("diffuse.base", CheckId::Ambient, Measure::Direct));
    for cosine in [1.0, 0.8, 0.5, 0.2, 0.0, -0.2, -0.5, -0.8, -1.0] {
        let id = format!("diffuse.{cosine:+.1}");
        let setting = lit(cosine, [0.6, 0.45, 0.3]);
        push(setting.probe(&id, CheckId::Diffuse, Measure::Difference(base)));
    }

    // A surface facing the eye at the origin, lit from the side: a light vector taken from
    // the eye shows here.
    let facing_eye = Setting { normal: -POINT.normalize(), ..lit(0.5, [0.6, 0.45, 0.3]) };
    push(facing_eye.probe("diffuse.eye", CheckId::Diffuse, Measure::Difference(base)));

    // Attenuation against d and (a, b, c), l·n = 1 and no ambient.
    for distance in [1.0, 2.0, 4.0, 8.0] {
        let at = |attenuation: [f64; 3]| Setting {
            diffuse_light: [0.8, 0.6, 0.4],
            diffuse_material: [0.5, 0.5, 0.5],
            attenuation,
            distance,
            cosine: 1.0,
            ..Setting::base()
        };
        let id = |name: &str| format!("attenuation.d{distance}.{name}");
        let base = push(at([1.0, 0.0, 0.0]).probe(&id("1,0,0"), CheckId::Diffuse, Measure::Direct));
        for (name, attenuation) in [
            ("0,1,0", [0.0, 1.0, 0.0]),
            ("0,0,1", [0.0, 0.0, 1.0]),
            ("1,1,1", [1.0, 1.0, 1.0]),
            ("0.6,0.3,0.1", [0.6, 0.3, 0.1]),
        ] {
            push(at(attenuation).probe(&id(name), CheckId::Attenuation, Measure::Ratio(base)));
        }
    }

    // Normals of other lengths: the lecture normalizes them.
    let normal = |normal_length: f64| Setting {
        diffuse_light: [0.6, 0.5, 0.4],
        diffuse_material: [1.0, 1.0, 1.0],
        cosine: 0.6,
        normal_length,
        ..Setting::base()
    };
    let base = push(normal(1.0).probe("normal.1", CheckId::Diffuse, Measure::Direct));
    push(normal(0.5).probe("normal.0.5", CheckId::Diffuse, Measure::Ratio(base)));
    push(normal(2.0).probe("normal.2", CheckId::Diffuse, Measure::Ratio(base)));

    // Scale and translation: at the lecture's scales (a model 100 units across, scaled by
    // about 0.01), where the model's space and the world's are far apart, and at a scale of
    // one half near the origin, where a light moved by the model's matrix still lights the
    // point: the normal matrix, and the space l and d are computed in.
    for (name, scale, translate, position) in [
        (
            "uniform",
            DVec3::splat(0.02),
            DVec3::new(-15.0, 20.0, 5.0),
            DVec3::new(20.0, -30.0, 10.0),
        ),
        // The rubric's `nonuniform_scale` scene's matrices.
        (
            "nonuniform",
            DVec3::new(0.009, 0.004, 0.007),
            DVec3::new(-7.0, -5.0, 0.0),
            DVec3::new(20.0, -30.0, 10.0),
        ),
        ("half", DVec3::splat(0.5), DVec3::new(0.3, -0.2, 0.1), POINT),
    ] {
        let placed = |attenuation: [f64; 3]| Setting {
            diffuse_light: [0.7, 0.5, 0.3],
            diffuse_material: [1.0, 1.0, 1.0],
            uscale: DMat4::from_scale(scale),
            utranslate: DMat4::from_translation(translate),
            position,
            // Between x and y, whose scales differ most in the non-uniform placement.
            normal: DVec3::new(0.6, 0.6, 0.2).normalize(),
            attenuation,
            cosine: 0.6,
            ..Setting::base()
        };
        let id = format!("space.{name}");
        let base = push(placed([1.0, 0.0, 0.0]).probe(&id, CheckId::Diffuse, Measure::Direct));
        let id = format!("space.{name}.distance");
        push(placed([0.0, 0.5, 0.5]).probe(&id, CheckId::Attenuation, Measure::Ratio(base)));
    }
    probes
}

/// How a curve's point is read from its two probes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// The change from the base (the diffuse light off), per unit of the diffuse light.
    Difference,
    /// The ratio to the base (the same point unattenuated).
    Ratio,
}

/// A measured curve's plan: the probes at each point of one input.
#[derive(Debug, Clone)]
pub struct CurvePlan {
    /// `diffuse`, `attenuation`.
    pub quantity: &'static str,
    /// The input along the curve: `l.n`, `d`.
    pub input: &'static str,
    /// The lecture's formula for the curve, in its words.
    pub lecture: &'static str,
    pub reading: Reading,
    /// Each point: the input's value, its probe and the probe it is read against.
    pub points: Vec<(f64, Probe, Probe)>,
}

/// The diffuse light of the diffuse curve: white, so one number per point.
pub const CURVE_DIFFUSE_LIGHT: f64 = 0.6;

/// The attenuation coefficients of the attenuation curve.
pub const CURVE_ATTENUATION: [f64; 3] = [1.0, 0.2, 0.05];

/// The student's measured curves, beside the lecture's: the diffuse term against l·n from -1
/// to 1 (white light over an ambient of 0.2, so light below zero shows) and attenuation against
/// d from 1 to 10 with (a, b, c) = (1, 0.2, 0.05).
pub fn curves() -> Vec<CurvePlan> {
    let lit = |cosine: f64, diffuse: f64| Setting {
        ambient_light: [0.4; 3],
        ambient_material: [0.5; 3],
        diffuse_light: [diffuse; 3],
        diffuse_material: [1.0; 3],
        cosine,
        ..Setting::base()
    };
    let diffuse = (0..=20)
        .map(|step| {
            let cosine = -1.0 + f64::from(step) * 0.1;
            let probe = lit(cosine, CURVE_DIFFUSE_LIGHT).probe(
                &format!("curve.diffuse.{cosine:+.1}"),
                CheckId::Diffuse,
                Measure::Direct,
            );
            let base =
                lit(cosine, 0.0).probe("curve.diffuse.base", CheckId::Ambient, Measure::Direct);
            (cosine, probe, base)
        })
        .collect();
    let at = |distance: f64, attenuation: [f64; 3]| Setting {
        diffuse_light: [0.8; 3],
        diffuse_material: [1.0; 3],
        attenuation,
        distance,
        cosine: 1.0,
        ..Setting::base()
    };
    let attenuation = (0..=18)
        .map(|step| {
            let distance = 1.0 + f64::from(step) * 0.5;
            let id = format!("curve.attenuation.d{distance}");
            let probe =
                at(distance, CURVE_ATTENUATION).probe(&id, CheckId::Attenuation, Measure::Direct);
            let base = at(distance, [1.0, 0.0, 0.0]).probe(&id, CheckId::Diffuse, Measure::Direct);
            (distance, probe, base)
        })
        .collect();
    vec![
        CurvePlan {
            quantity: "diffuse",
            input: "l.n",
            lecture: "max(l.n, 0)",
            reading: Reading::Difference,
            points: diffuse,
        },
        CurvePlan {
            quantity: "attenuation",
            input: "d",
            lecture: "1/(1 + 0.2 d + 0.05 d^2)",
            reading: Reading::Ratio,
            points: attenuation,
        },
    ]
}

/// The extremes of HW#22's inputs, beyond the course's own (DESIGN.md's stability notes): d
/// from 1e-6 to 1e6 under each coefficient alone, coefficients up to 1e12, and scales from
/// 1e-6 to 1e6. Read directly (the colour as the window shows it, against the lecture's own
/// program), not as a quantity.
pub fn extremes() -> Vec<Probe> {
    let mut probes = Vec::new();
    let lit = Setting {
        ambient_light: [0.4, 0.3, 0.2],
        ambient_material: [0.5, 0.6, 0.7],
        diffuse_light: [0.8, 0.6, 0.4],
        diffuse_material: [0.7, 0.8, 0.9],
        cosine: 0.6,
        ..Setting::base()
    };
    for distance in [1e-6, 1e-3, 1e3, 1e6] {
        for (name, attenuation) in
            [("1,0,0", [1.0, 0.0, 0.0]), ("0,1,0", [0.0, 1.0, 0.0]), ("0,0,1", [0.0, 0.0, 1.0])]
        {
            let setting = Setting { distance, attenuation, ..lit };
            let id = format!("extreme.d{distance:e}.{name}");
            probes.push(setting.probe(&id, CheckId::Attenuation, Measure::Direct));
        }
    }
    for (name, attenuation) in [
        ("1e12,0,0", [1e12, 0.0, 0.0]),
        ("0,1e12,0", [0.0, 1e12, 0.0]),
        ("0,0,1e12", [0.0, 0.0, 1e12]),
        ("1e12,1e12,1e12", [1e12, 1e12, 1e12]),
    ] {
        let setting = Setting { distance: 2.0, attenuation, ..lit };
        probes.push(setting.probe(
            &format!("extreme.abc{name}"),
            CheckId::Attenuation,
            Measure::Direct,
        ));
    }
    for (name, scale) in [
        ("1e-6", DVec3::splat(1e-6)),
        ("1e6", DVec3::splat(1e6)),
        ("1e-6,1,1e6", DVec3::new(1e-6, 1.0, 1e6)),
    ] {
        let setting = Setting { uscale: DMat4::from_scale(scale), distance: 2.0, ..lit };
        probes.push(setting.probe(
            &format!("extreme.scale{name}"),
            CheckId::Diffuse,
            Measure::Direct,
        ));
    }
    probes
}
