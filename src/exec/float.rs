//! The two precisions the interpreter runs in ([`Float`]: `f32` as the GPU computes, `f64` with
//! every float widened) and the scalar semantics of every floating-point built-in, written once
//! for both. Transcendental functions go through the pure-Rust `libm` crate, never the
//! platform's libm, so a result is the same bit pattern on Linux, macOS and Windows.
//!
//! Where GLSL leaves a result undefined, these functions give what llvmpipe (Mesa 22.3, the
//! GPU backend's software driver) gives; the module docs of [`super`] list each case. The `f32`
//! path also flushes subnormal results to zero (sign kept), because llvmpipe runs shaders with
//! x86's flush-to-zero and denormals-are-zero modes on.
//!
//! Tests: `tests/exec.rs` (one table of extremes per built-in, and the GPU comparison).

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A precision the interpreter can run in: `f32` (as the GPU computes: NaN and Inf propagate,
/// subnormals flush to zero) or `f64` (every float of the shader widened, for stability
/// analysis: literals and uniforms are the same f32 values, widened exactly).
///
/// Values live in the interpreter's registers as 64-bit words; `to_word`/`from_word` are the
/// only way in and out, so the interpreter itself is written once for both precisions.
pub trait Float:
    Copy
    + PartialOrd
    + PartialEq
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + sealed::Sealed
    + Send
    + Sync
    + 'static
{
    /// `"f32"` or `"f64"`, for messages.
    const NAME: &'static str;
    const ZERO: Self;
    const ONE: Self;
    /// The smallest and largest values a conversion to `int` clamps to before truncating, as
    /// naga's SPIR-V backend does (`FClamp` with the extremes representable in this type).
    const INT_RANGE: (Self, Self);
    /// The same for a conversion to `uint`.
    const UINT_RANGE: (Self, Self);
    const PI: Self;

    fn from_word(word: u64) -> Self;
    fn to_word(self) -> u64;
    /// An f32 value (a literal, a uniform, a bit cast) exactly, subnormals included: only
    /// arithmetic flushes them.
    fn from_f32(value: f32) -> Self;
    /// Rounds to this precision (f32: to nearest, as a GPU stores an input).
    fn from_f64(value: f64) -> Self;
    fn to_f64(self) -> f64;
    /// Rounds to f32 (for bit casts, which see the f32 bits a GPU would hold).
    fn to_f32(self) -> f32;
    fn from_i32(value: i32) -> Self;
    fn from_u32(value: u32) -> Self;
    /// Truncation toward zero of a value already clamped into the target range.
    fn truncate_to_i32(self) -> i32;
    fn truncate_to_u32(self) -> u32;
    /// A subnormal becomes zero of the same sign in f32 (llvmpipe's FTZ and DAZ: every
    /// arithmetic operand and result is flushed, while copies, selects, negation and `abs`,
    /// which are bit operations, keep a subnormal as it is); f64 keeps them.
    fn flush(self) -> Self;

    fn is_nan(self) -> bool;
    fn is_infinite(self) -> bool;
    fn is_finite(self) -> bool;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    fn floor(self) -> Self;
    fn ceil(self) -> Self;
    fn trunc(self) -> Self;
    fn round_ties_even(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    fn asin(self) -> Self;
    fn acos(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn sinh(self) -> Self;
    fn cosh(self) -> Self;
    fn tanh(self) -> Self;
    fn asinh(self) -> Self;
    fn acosh(self) -> Self;
    fn atanh(self) -> Self;
    fn exp(self) -> Self;
    fn exp2(self) -> Self;
    fn ln(self) -> Self;
    fn log2(self) -> Self;
    fn powf(self, y: Self) -> Self;
    fn mul_add(self, b: Self, c: Self) -> Self;
    fn ldexp(self, exponent: i32) -> Self;
    /// Mantissa in [0.5, 1) and exponent, as C's `frexp`.
    fn frexp(self) -> (Self, i32);
    fn is_sign_negative(self) -> bool;
    fn copysign(self, sign: Self) -> Self;
    /// Rounds to f16 and back (`QuantizeToF16`).
    fn quantize_to_f16(self) -> Self;
}

impl Float for f32 {
    const NAME: &'static str = "f32";
    const ZERO: f32 = 0.0;
    const ONE: f32 = 1.0;
    // The largest f32 not above i32::MAX is 2^31 - 128; for u32, 2^32 - 256.
    const INT_RANGE: (f32, f32) = (-2147483648.0, 2147483520.0);
    const UINT_RANGE: (f32, f32) = (0.0, 4294967040.0);
    const PI: f32 = std::f32::consts::PI;

    fn from_word(word: u64) -> f32 {
        f32::from_bits(word as u32)
    }
    fn to_word(self) -> u64 {
        u64::from(self.to_bits())
    }
    fn from_f32(value: f32) -> f32 {
        value
    }
    fn from_f64(value: f64) -> f32 {
        value as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn to_f32(self) -> f32 {
        self
    }
    fn from_i32(value: i32) -> f32 {
        value as f32
    }
    fn from_u32(value: u32) -> f32 {
        value as f32
    }
    fn truncate_to_i32(self) -> i32 {
        self as i32
    }
    fn truncate_to_u32(self) -> u32 {
        self as u32
    }
    #[inline(always)]
    fn flush(self) -> f32 {
        // A zero exponent field is zero or subnormal: keep only the sign, by clearing the
        // mantissa (the exponent is already zero). In integer operations without a branch,
        // which the lane loops turn into vector instructions.
        let bits = self.to_bits();
        let mantissa = u32::from(bits & 0x7f80_0000 == 0) * 0x007f_ffff;
        f32::from_bits(bits & !mantissa)
    }
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
    fn is_infinite(self) -> bool {
        f32::is_infinite(self)
    }
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    fn abs(self) -> f32 {
        f32::abs(self)
    }
    fn sqrt(self) -> f32 {
        libm::sqrtf(self)
    }
    fn floor(self) -> f32 {
        libm::floorf(self)
    }
    fn ceil(self) -> f32 {
        libm::ceilf(self)
    }
    fn trunc(self) -> f32 {
        libm::truncf(self)
    }
    fn round_ties_even(self) -> f32 {
        libm::roundevenf(self)
    }
    fn sin(self) -> f32 {
        libm::sinf(self)
    }
    fn cos(self) -> f32 {
        libm::cosf(self)
    }
    fn tan(self) -> f32 {
        libm::tanf(self)
    }
    fn asin(self) -> f32 {
        libm::asinf(self)
    }
    fn acos(self) -> f32 {
        libm::acosf(self)
    }
    fn atan(self) -> f32 {
        libm::atanf(self)
    }
    fn atan2(self, x: f32) -> f32 {
        libm::atan2f(self, x)
    }
    fn sinh(self) -> f32 {
        libm::sinhf(self)
    }
    fn cosh(self) -> f32 {
        libm::coshf(self)
    }
    fn tanh(self) -> f32 {
        libm::tanhf(self)
    }
    fn asinh(self) -> f32 {
        libm::asinhf(self)
    }
    fn acosh(self) -> f32 {
        libm::acoshf(self)
    }
    fn atanh(self) -> f32 {
        libm::atanhf(self)
    }
    fn exp(self) -> f32 {
        libm::expf(self)
    }
    fn exp2(self) -> f32 {
        libm::exp2f(self)
    }
    fn ln(self) -> f32 {
        libm::logf(self)
    }
    fn log2(self) -> f32 {
        libm::log2f(self)
    }
    fn powf(self, y: f32) -> f32 {
        libm::powf(self, y)
    }
    fn mul_add(self, b: f32, c: f32) -> f32 {
        libm::fmaf(self, b, c)
    }
    fn ldexp(self, exponent: i32) -> f32 {
        libm::ldexpf(self, exponent)
    }
    fn frexp(self) -> (f32, i32) {
        libm::frexpf(self)
    }
    fn is_sign_negative(self) -> bool {
        f32::is_sign_negative(self)
    }
    fn copysign(self, sign: f32) -> f32 {
        f32::copysign(self, sign)
    }
    fn quantize_to_f16(self) -> f32 {
        quantize_f16(f64::from(self)) as f32
    }
}

impl Float for f64 {
    const NAME: &'static str = "f64";
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    const INT_RANGE: (f64, f64) = (-2147483648.0, 2147483647.0);
    const UINT_RANGE: (f64, f64) = (0.0, 4294967295.0);
    const PI: f64 = std::f64::consts::PI;

    fn from_word(word: u64) -> f64 {
        f64::from_bits(word)
    }
    fn to_word(self) -> u64 {
        self.to_bits()
    }
    fn from_f32(value: f32) -> f64 {
        f64::from(value)
    }
    fn from_f64(value: f64) -> f64 {
        value
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn to_f32(self) -> f32 {
        self as f32
    }
    fn from_i32(value: i32) -> f64 {
        f64::from(value)
    }
    fn from_u32(value: u32) -> f64 {
        f64::from(value)
    }
    fn truncate_to_i32(self) -> i32 {
        self as i32
    }
    fn truncate_to_u32(self) -> u32 {
        self as u32
    }
    fn flush(self) -> f64 {
        self
    }
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    fn is_infinite(self) -> bool {
        f64::is_infinite(self)
    }
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    fn sqrt(self) -> f64 {
        libm::sqrt(self)
    }
    fn floor(self) -> f64 {
        libm::floor(self)
    }
    fn ceil(self) -> f64 {
        libm::ceil(self)
    }
    fn trunc(self) -> f64 {
        libm::trunc(self)
    }
    fn round_ties_even(self) -> f64 {
        libm::roundeven(self)
    }
    fn sin(self) -> f64 {
        libm::sin(self)
    }
    fn cos(self) -> f64 {
        libm::cos(self)
    }
    fn tan(self) -> f64 {
        libm::tan(self)
    }
    fn asin(self) -> f64 {
        libm::asin(self)
    }
    fn acos(self) -> f64 {
        libm::acos(self)
    }
    fn atan(self) -> f64 {
        libm::atan(self)
    }
    fn atan2(self, x: f64) -> f64 {
        libm::atan2(self, x)
    }
    fn sinh(self) -> f64 {
        libm::sinh(self)
    }
    fn cosh(self) -> f64 {
        libm::cosh(self)
    }
    fn tanh(self) -> f64 {
        libm::tanh(self)
    }
    fn asinh(self) -> f64 {
        libm::asinh(self)
    }
    fn acosh(self) -> f64 {
        libm::acosh(self)
    }
    fn atanh(self) -> f64 {
        libm::atanh(self)
    }
    fn exp(self) -> f64 {
        libm::exp(self)
    }
    fn exp2(self) -> f64 {
        libm::exp2(self)
    }
    fn ln(self) -> f64 {
        libm::log(self)
    }
    fn log2(self) -> f64 {
        libm::log2(self)
    }
    fn powf(self, y: f64) -> f64 {
        libm::pow(self, y)
    }
    fn mul_add(self, b: f64, c: f64) -> f64 {
        libm::fma(self, b, c)
    }
    fn ldexp(self, exponent: i32) -> f64 {
        libm::ldexp(self, exponent)
    }
    fn frexp(self) -> (f64, i32) {
        libm::frexp(self)
    }
    fn is_sign_negative(self) -> bool {
        f64::is_sign_negative(self)
    }
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    fn quantize_to_f16(self) -> f64 {
        quantize_f16(self)
    }
}

/// Rounds to the nearest f16 (ties to even), overflowing to infinity, and back.
fn quantize_f16(value: f64) -> f64 {
    if !value.is_finite() || value == 0.0 {
        return value;
    }
    let magnitude = value.abs();
    // f16: 10 fraction bits, exponents -14..15, subnormals below 2^-14 in steps of 2^-24.
    let exponent = libm::floor(libm::log2(magnitude)).clamp(-14.0, 15.0);
    let step = libm::exp2(exponent - 10.0);
    let rounded = libm::roundeven(magnitude / step) * step;
    let rounded = if rounded >= 65520.0 { f64::INFINITY } else { rounded.min(65504.0) };
    rounded.copysign(value)
}

// The built-ins, one function each, for both precisions. Each says what it gives where GLSL
// leaves the result undefined; the GPU comparison in tests/exec.rs holds them to llvmpipe.

/// `min(x, y)`: IEEE minNum, so a NaN argument gives the other one (as llvmpipe).
pub fn min<F: Float>(x: F, y: F) -> F {
    if x.is_nan() {
        y
    } else if y.is_nan() || x <= y {
        x
    } else {
        y
    }
}

/// `max(x, y)`: IEEE maxNum, so a NaN argument gives the other one (as llvmpipe).
pub fn max<F: Float>(x: F, y: F) -> F {
    if x.is_nan() {
        y
    } else if y.is_nan() || x >= y {
        x
    } else {
        y
    }
}

/// `clamp(x, lo, hi)` = `min(max(x, lo), hi)`: a NaN `x` gives `lo`; `lo > hi` gives `hi`.
pub fn clamp<F: Float>(x: F, lo: F, hi: F) -> F {
    min(max(x, lo), hi)
}

/// `sign(x)`: -1, 0 or 1; `sign(NaN)` is 0 and `sign(-0.0)` is +0 (llvmpipe computes
/// `(x > 0) - (x < 0)`).
pub fn sign<F: Float>(x: F) -> F {
    if x > F::ZERO {
        F::ONE
    } else if x < F::ZERO {
        -F::ONE
    } else {
        F::ZERO
    }
}

/// `step(edge, x)`: 0 when `x < edge`, else 1, so a NaN on either side gives 1.
pub fn step<F: Float>(edge: F, x: F) -> F {
    if x < edge { F::ZERO } else { F::ONE }
}

/// `smoothstep(e0, e1, x)` = `t * (t * (3 - 2 t))` with `t = clamp((x - e0) / (e1 - e0), 0, 1)`,
/// associated as NIR builds it; `e0 == e1` divides by zero: an infinite `t` clamps to 0 or 1,
/// `0 / 0` (x == e0) to 0.
pub fn smoothstep<F: Float>(edge0: F, edge1: F, x: F) -> F {
    let t = clamp(((x - edge0).flush() / (edge1 - edge0).flush()).flush(), F::ZERO, F::ONE);
    let three = F::from_f32(3.0);
    let two = F::from_f32(2.0);
    (t * (t * (three - (two * t).flush()).flush()).flush()).flush()
}

/// `mix(x, y, a)` = `x * (1 - a) + y * a`, each step rounded, as GLSL defines it and llvmpipe
/// computes it.
pub fn mix<F: Float>(x: F, y: F, a: F) -> F {
    ((x * (F::ONE - a).flush()).flush() + (y * a).flush()).flush()
}

/// `fract(x)` = `x - floor(x)`: `fract(±Inf)` is NaN.
pub fn fract<F: Float>(x: F) -> F {
    (x - x.floor()).flush()
}

/// `inversesqrt(x)` = `1 / sqrt(x)`: `inversesqrt(0)` is +Inf, of a negative number NaN.
pub fn inverse_sqrt<F: Float>(x: F) -> F {
    (F::ONE / x.sqrt()).flush()
}

/// `pow(x, y)`, as llvmpipe computes it (`exp2(y * log2(x))` with a test for zero that is
/// also true for NaN): `pow(±0, y)` and `pow(NaN, y)` are 0 for every `y` (even `y <= 0`,
/// which GLSL leaves undefined), a negative base gives NaN (even with an integral `y`), and
/// where `y * log2(x)` is NaN (`pow(+Inf, 0)`, `pow(1, ±Inf)`, `pow(x, NaN)`) the result is NaN.
/// Every other case is libm's `pow`.
pub fn pow<F: Float>(x: F, y: F) -> F {
    if x == F::ZERO || x.is_nan() {
        return F::ZERO;
    }
    if x < F::ZERO || (x.log2() * y).is_nan() {
        return nan();
    }
    x.powf(y).flush()
}

/// `atan(x)`: libm's, except that `atan(NaN)` is 0, as llvmpipe's polynomial gives it (NIR's
/// range reduction takes `min(|x|, 1) / max(|x|, 1)`, which drops the NaN).
pub fn atan<F: Float>(x: F) -> F {
    if x.is_nan() { F::ZERO } else { x.atan().flush() }
}

/// `atan(y, x)` built as NIR builds it for llvmpipe (`nir_atan2`), with libm's `atan` inside,
/// so that the undefined and special cases come out as on the GPU: `atan(±0, ±0)` is ±3π/4
/// (NIR takes 0/0 as 1 and the sign from `min(y, 1 / x')`), `atan(±Inf, ±Inf)` is ±π/4 or
/// ±3π/4, and a NaN gives 0 or π/2 rather than NaN (`atan(NaN, x)` is 0 for `x > 0`, π/2 for
/// `x <= 0`; `atan(y, NaN)` is 0).
pub fn atan2<F: Float>(y: F, x: F) -> F {
    // On the left half-plane the coordinates turn a quarter, so that the division never
    // divides by zero on the vertical line.
    let flip = F::ZERO >= x;
    let (s, t) = if flip { (x.abs(), y) } else { (y, x.abs()) };
    // A huge denominator is scaled down so that its reciprocal does not flush to zero.
    let scale = if t.abs() >= F::from_f32(1e18) { F::from_f32(0.25) } else { F::ONE };
    let reciprocal = (F::ONE / (t * scale).flush()).flush();
    let quotient = ((s * scale).flush() * reciprocal).flush();
    let tangent = if x.abs() == y.abs() { F::ONE } else { quotient.abs() };
    let quarter = if flip { F::from_f32(std::f32::consts::FRAC_PI_2) } else { F::ZERO };
    let arc = (atan(tangent) + quarter).flush();
    if min(y, reciprocal) < F::ZERO { -arc } else { arc }
}

/// `radians(x)` = `x * (π / 180)`.
pub fn radians<F: Float>(x: F) -> F {
    (x * F::from_f64(std::f64::consts::PI / 180.0)).flush()
}

/// `degrees(x)` = `x * (180 / π)`.
pub fn degrees<F: Float>(x: F) -> F {
    (x * F::from_f64(180.0 / std::f64::consts::PI)).flush()
}

/// The NaN the GPU produces (llvmpipe on x86 gives the negative quiet NaN `0xffc00000`; only
/// NaN-ness is compared, never the payload).
pub fn nan<F: Float>() -> F {
    F::from_f32(f32::from_bits(0xffc0_0000))
}

/// Float to `int`: clamped to [`Float::INT_RANGE`] by min/max (so NaN gives `i32::MIN`, as
/// naga's `FClamp` and llvmpipe do), then truncated toward zero.
pub fn to_i32<F: Float>(x: F) -> i32 {
    let (lo, hi) = F::INT_RANGE;
    clamp(x, lo, hi).truncate_to_i32()
}

/// Float to `uint`: clamped to [`Float::UINT_RANGE`] (NaN and negatives give 0), truncated.
pub fn to_u32<F: Float>(x: F) -> u32 {
    let (lo, hi) = F::UINT_RANGE;
    clamp(x, lo, hi).truncate_to_u32()
}

#[cfg(test)]
mod tests {
    use super::Float;

    /// `f32::flush` against its definition (zero or subnormal: the sign alone; anything else,
    /// NaN's payload included, as it is), on every pattern whose exponent field is zero or one,
    /// and on a stride through all the others.
    #[test]
    fn flush_keeps_the_sign_of_zero_and_subnormals_only() {
        let definition =
            |bits: u32| if bits & 0x7f80_0000 == 0 { bits & 0x8000_0000 } else { bits };
        let low_exponents = (0..1u32 << 24).flat_map(|m| [m, m | 0x8000_0000]);
        for bits in low_exponents.chain((0..u32::MAX).step_by(4099)).chain([u32::MAX]) {
            assert_eq!(f32::from_bits(bits).flush().to_bits(), definition(bits), "{bits:#010x}");
        }
    }
}
