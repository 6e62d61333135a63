//! The attenuation law a student computes, fitted from the `attenuation.*` probes: at each d,
//! the student's colour with (0, 1, 0), (0, 0, 1) and (1, 1, 1) against (1, 0, 0) gives the
//! denominator's b and c terms relative to its a term. Each term is fitted as `k d^p`; the law
//! is simple when both fit at d = 1, 2, 4, 8 and the terms add up as (1, 1, 1) and
//! (0.6, 0.3, 0.1) show. The lecture's is `a + b d + c d^2` (k = 1, p = 1 and 2).

use super::Run;

/// How closely the fitted terms must reproduce every probe (relative).
const FIT: f64 = 0.03;

/// One term of the denominator, `factor * coefficient * d^power`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Term {
    pub factor: f64,
    pub power: f64,
}

impl Term {
    fn is(&self, power: f64) -> bool {
        (self.factor - 1.0).abs() <= FIT && (self.power - power).abs() <= FIT
    }
}

/// `a + b_term + c_term`, relative to the a term.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Law {
    pub b: Term,
    pub c: Term,
}

impl Law {
    /// The lecture's `a + b d + c d^2`.
    pub fn is_lecture(&self) -> bool {
        self.b.is(1.0) && self.c.is(2.0)
    }
}

/// The student's denominator relative to its value with (1, 0, 0), at `distance`, for the
/// probe named `name`, from every channel the base lights.
fn relative(run: &Run, distance: f64, name: &str) -> Option<f64> {
    let id = format!("attenuation.d{distance}.{name}");
    let index = run.probes.iter().position(|probe| probe.id == id)?;
    let super::Measure::Ratio(base) = run.probes[index].measure else { return None };
    let (got, base_got) = (run.samples[index].got?, run.samples[base].got?);
    let ratios: Vec<f64> = (0..3)
        .filter(|&c| base_got[c] > 1e-4 && got[c] > 1e-7 && base_got[c] < 0.999)
        .map(|c| base_got[c] / got[c])
        .collect();
    (!ratios.is_empty()).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64)
}

const DISTANCES: [f64; 4] = [1.0, 2.0, 4.0, 8.0];

fn term(run: &Run, name: &str) -> Option<Term> {
    let values: Vec<f64> =
        DISTANCES.iter().map(|&d| relative(run, d, name)).collect::<Option<_>>()?;
    if values.iter().any(|value| !value.is_finite() || *value <= 0.0) {
        return None;
    }
    let factor = values[0];
    let power = (values[3] / values[0]).ln() / 8f64.ln();
    let fits = DISTANCES
        .iter()
        .zip(&values)
        .all(|(d, value)| (factor * d.powf(power) - value).abs() <= FIT * value);
    fits.then_some(Term { factor, power })
}

/// The law, when the probes show a simple one.
pub fn fit(run: &Run) -> Option<Law> {
    let law = Law { b: term(run, "0,1,0")?, c: term(run, "0,0,1")? };
    let denominator = |[a, b, c]: [f64; 3], d: f64| {
        a + b * law.b.factor * d.powf(law.b.power) + c * law.c.factor * d.powf(law.c.power)
    };
    for d in DISTANCES {
        for (name, coefficients) in [("1,1,1", [1.0, 1.0, 1.0]), ("0.6,0.3,0.1", [0.6, 0.3, 0.1])] {
            let got = relative(run, d, name)?;
            let predicted = denominator(coefficients, d);
            if (got - predicted).abs() > FIT * predicted {
                return None;
            }
        }
    }
    Some(law)
}
