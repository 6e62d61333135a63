//! Scores against the size of an error, measured: the lecture's program (submissions/
//! kim_reference.c) with one thing off by a factor k, graded as `check` grades it, with the
//! probes (the scores DESIGN.md's policy gives: points fall with the error's size) and by the
//! pictures alone (each failing scene drops its share whole). Three families: the colour
//! scaled (`vColor = k * (ambient + diffuse)`), the distance scaled (`d = k * length(...)`), and
//! the c coefficient scaled (`k * light_att.z * d * d`).
//!
//! `cargo run --release --example score_family -- [SVG]` prints one table per family and, with
//! SVG, writes the colour family's plot (the README's figure).

use std::path::Path;

use shadegrade::grade::{GradeOptions, Grader};
use shadegrade::scene::rubric::Rubric;

const FAMILIES: [(&str, &str, &str, &[f64]); 3] = [
    (
        "colour scaled by k",
        "vColor = ambient + diffuse;",
        "vColor = K * (ambient + diffuse);",
        &[1.0, 0.995, 0.99, 0.98, 0.97, 0.96, 0.95, 0.93, 0.9, 0.85, 0.8, 0.7, 0.6, 0.5],
    ),
    (
        "distance scaled by k",
        "float d = length(",
        "float d = K * length(",
        &[1.0, 0.99, 0.98, 0.95, 0.9, 0.8, 0.5],
    ),
    (
        "c scaled by k",
        "light_att.z * d * d",
        "K * light_att.z * d * d",
        &[1.0, 1.01, 1.02, 1.05, 1.1, 1.2, 1.5, 2.0],
    ),
];

fn main() -> anyhow::Result<()> {
    let svg = std::env::args().nth(1);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lecture = std::fs::read_to_string(root.join("submissions/kim_reference.c"))?;
    let folder = std::env::temp_dir().join(format!("shadegrade-family-{}", std::process::id()));
    std::fs::create_dir_all(&folder)?;
    let mut probing = Grader::new(GradeOptions::new(Rubric::builtin()))?;
    let mut pictures =
        Grader::new(GradeOptions { probes: false, ..GradeOptions::new(Rubric::builtin()) })?;
    let mut plotted = Vec::new();
    for (index, (name, from, to, factors)) in FAMILIES.iter().enumerate() {
        println!("{name}\n| k | with the probes | by the pictures alone |\n| --- | --- | --- |");
        for &k in *factors {
            assert!(lecture.contains(from), "{from} is not in the lecture's program");
            let program = lecture.replacen(from, &to.replace('K', &format!("{k:?}")), 1);
            let path = folder.join(format!("family_{index}_{k}.c"));
            std::fs::write(&path, program)?;
            let mut images = shadegrade::report::images::ImageWriter::new();
            let id = format!("k{k}");
            let (with, _) =
                shadegrade::batch::grade_one(&mut probing, &mut images, &id, &path, None);
            let (without, _) =
                shadegrade::batch::grade_one(&mut pictures, &mut images, &id, &path, None);
            println!("| {k} | {} | {} |", with.score, without.score);
            if index == 0 {
                plotted.push((k, without.score, Some(with.score)));
            }
        }
        println!();
    }
    std::fs::remove_dir_all(&folder)?;
    if let Some(svg) = svg {
        let curve = shadegrade::result::CurveResult {
            quantity: "points of 20".to_owned(),
            input: "k".to_owned(),
            formula: "the lecture's program with vColor = k * (ambient + diffuse)".to_owned(),
            points: plotted,
        };
        let text = shadegrade::report::curves::svg_labelled(&curve, ["pictures", "probes"]);
        std::fs::write(&svg, text)?;
        println!("wrote {svg}");
    }
    Ok(())
}
