//! One fragment's four colour channels side by side, for the CPU backend's pass-through colour
//! (per-vertex shading's fragment stage: `gl_FragColor = vColor;`): blended from the
//! triangle's corners in f64, rounded to f32, stored as 8-bit UNORM. On x86-64 the four channels
//! are one SSE2 register (SSE2 is part of x86-64 itself, so nothing is detected at run time);
//! elsewhere, plain arrays. Both give the bits of the general path, which blends a varying in
//! `cpu::blend_range`, rounds it in `PassThrough::round` and stores it through
//! [`unorm8_channels`] (`tests` below compares them on random values and the extremes).

/// A colour whose channel `k` is blended from the corners' `[a, b, c][k]` where `smooth[k]`,
/// and is `constant[k]` elsewhere.
#[derive(Debug, Clone, Copy)]
pub(super) struct Blend {
    pub corners: [[f64; 4]; 3],
    pub smooth: [bool; 4],
    /// Exactly representable in f32 (the caller checks).
    pub constant: [f32; 4],
}

/// One f32 colour as the GPU's 8-bit UNORM target stores it, channel by channel: clamped to
/// [0, 1], times 255 in f32, rounded to nearest, ties to even, and NaN as 0 (the definition,
/// which every CPU-backend path stores through or is tested against).
#[inline(always)]
pub(super) fn unorm8_channels(colour: [f32; 4]) -> [u8; 4] {
    // Rounded to an integer, ties to even, by adding and taking away 2^23: in [0, 255] the sum
    // is in [2^23, 2^24), where f32's step is 1 (`round_ties_even` without the library call it
    // is on x86-64's baseline). `max` gives 0 for NaN.
    const SHIFT: f32 = 8_388_608.0;
    #[allow(clippy::manual_clamp)] // `clamp` keeps NaN, this gives 0 for it.
    colour.map(|value| ((value.max(0.0).min(1.0) * 255.0 + SHIFT) - SHIFT) as u8)
}

#[cfg(not(target_arch = "x86_64"))]
pub(super) use scalar::Prepared;
#[cfg(target_arch = "x86_64")]
pub(super) use sse2::Prepared;

/// The definition the vector version follows, channel by channel (and the version used off
/// x86-64).
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
mod scalar {
    use super::Blend;

    /// Four f32 channels.
    pub type Quad = [f32; 4];

    /// A [`Blend`] ready to colour fragments.
    pub struct Prepared(Blend);

    impl Prepared {
        pub fn new(blend: &Blend) -> Prepared {
            Prepared(*blend)
        }

        /// The colour at weights `w` of the corners: `((0 + a w0) + b w1) + c w2` in f64,
        /// rounded to f32 (as `blend_range` and `PassThrough::round` compute it).
        #[inline(always)]
        pub fn colour(&self, w: [f64; 3]) -> Quad {
            let Blend { corners: [a, b, c], smooth, constant } = self.0;
            std::array::from_fn(|k| {
                let blended = (((0.0 + a[k] * w[0]) + b[k] * w[1]) + c[k] * w[2]) as f32;
                if smooth[k] { blended } else { constant[k] }
            })
        }
    }

    /// [`super::unorm8_channels`] itself.
    #[inline(always)]
    pub fn unorm8(colour: Quad) -> [u8; 4] {
        super::unorm8_channels(colour)
    }

    /// Whether the red, green or blue channel is NaN or infinite.
    #[inline(always)]
    pub fn rgb_non_finite(colour: Quad) -> bool {
        colour[..3].iter().any(|value| !value.is_finite())
    }

    pub fn to_array(colour: Quad) -> [f32; 4] {
        colour
    }
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use safe_arch::*;

    use super::Blend;

    /// Four f32 channels in one register.
    pub type Quad = m128;

    /// A [`Blend`] in registers: each corner's four channels as two f64 pairs, the smooth
    /// channels as a mask.
    pub struct Prepared {
        corners: [[m128d; 2]; 3],
        smooth: m128,
        constant: m128,
    }

    impl Prepared {
        pub fn new(blend: &Blend) -> Prepared {
            let corners = blend.corners.map(|corner| {
                [
                    m128d::from_array([corner[0], corner[1]]),
                    m128d::from_array([corner[2], corner[3]]),
                ]
            });
            Prepared {
                corners,
                smooth: m128::from_bits(
                    blend.smooth.map(|smooth| if smooth { u32::MAX } else { 0 }),
                ),
                constant: m128::from_array(blend.constant),
            }
        }

        /// As `scalar::Prepared::colour`: the same operations in the same order, two channels
        /// to an instruction (`cvtpd2ps` rounds to nearest, as `as f32` does).
        #[inline(always)]
        pub fn colour(&self, w: [f64; 3]) -> Quad {
            let [w0, w1, w2] =
                [set_splat_m128d(w[0]), set_splat_m128d(w[1]), set_splat_m128d(w[2])];
            let [a, b, c] = &self.corners;
            let half = |i: usize| {
                let sum = add_m128d(zeroed_m128d(), mul_m128d(a[i], w0));
                let sum = add_m128d(sum, mul_m128d(b[i], w1));
                convert_to_m128_from_m128d(add_m128d(sum, mul_m128d(c[i], w2)))
            };
            let blended = move_low_high_m128(half(0), half(1));
            bitor_m128(
                bitand_m128(self.smooth, blended),
                bitandnot_m128(self.smooth, self.constant),
            )
        }
    }

    /// As [`super::unorm8_channels`]: `maxps(v, 0)` gives 0 for NaN as `max` does, and after
    /// the clamp the rounded value is an integer in [0, 255], which `cvttps2dq` converts
    /// exactly.
    #[inline(always)]
    pub fn unorm8(colour: Quad) -> [u8; 4] {
        const SHIFT: f32 = 8_388_608.0;
        let clamped = min_m128(max_m128(colour, zeroed_m128()), set_splat_m128(1.0));
        let scaled = add_m128(mul_m128(clamped, set_splat_m128(255.0)), set_splat_m128(SHIFT));
        let integers = truncate_m128_to_m128i(sub_m128(scaled, set_splat_m128(SHIFT)));
        let words = pack_i32_to_i16_m128i(integers, integers);
        (get_i32_from_m128i_s(pack_i16_to_u8_m128i(words, words)) as u32).to_le_bytes()
    }

    /// Whether the red, green or blue channel is NaN or infinite (its exponent all ones).
    #[inline(always)]
    pub fn rgb_non_finite(colour: Quad) -> bool {
        let exponent = set_splat_i32_m128i(0x7f80_0000);
        let bits = bitand_m128i(cast_to_m128i_from_m128(colour), exponent);
        move_mask_m128(cast_to_m128_from_m128i(cmp_eq_mask_i32_m128i(bits, exponent))) & 0b111 != 0
    }

    pub fn to_array(colour: Quad) -> [f32; 4] {
        colour.to_array()
    }
}

#[cfg(not(target_arch = "x86_64"))]
pub(super) use scalar::{rgb_non_finite, to_array, unorm8};
#[cfg(target_arch = "x86_64")]
pub(super) use sse2::{rgb_non_finite, to_array, unorm8};

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::{Blend, scalar, sse2};

    /// The SSE2 version against the definition, bit for bit, on random corners and weights
    /// with the extremes mixed in: NaN, infinities, zeros of both signs, subnormals, values
    /// past f32's range, and exact halves of the 8-bit steps.
    #[test]
    fn sse2_gives_the_definitions_bits() {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let specials = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            1e-310,
            -1e-40,
            1e39,
            -1e39,
            f64::MAX,
            0.5 / 255.0,
            76.5 / 255.0,
            1.0,
            1.0 + f64::EPSILON,
        ];
        let value = |next: &mut dyn FnMut() -> u64| -> f64 {
            let bits = next();
            match bits % 4 {
                0 => specials[(bits >> 8) as usize % specials.len()],
                1 => f64::from_bits(bits),
                _ => (bits >> 11) as f64 / (1u64 << 53) as f64 * 1.5 - 0.25,
            }
        };
        for case in 0..200_000 {
            let corners = std::array::from_fn(|_| std::array::from_fn(|_| value(&mut next)));
            let smooth = std::array::from_fn(|k| (case >> k) & 1 == 1);
            let constant = std::array::from_fn(|_| value(&mut next) as f32);
            let blend = Blend { corners, smooth, constant };
            let w = std::array::from_fn(|_| value(&mut next));
            let (expected, got) =
                (scalar::Prepared::new(&blend).colour(w), sse2::Prepared::new(&blend).colour(w));
            let bits = |colour: [f32; 4]| colour.map(f32::to_bits);
            let got_array = sse2::to_array(got);
            // NaN's payload is not part of the contract: any NaN is a NaN.
            for k in 0..4 {
                assert!(
                    bits(expected)[k] == bits(got_array)[k]
                        || (expected[k].is_nan() && got_array[k].is_nan()),
                    "{blend:?} at {w:?}: {expected:?} against {got_array:?}"
                );
            }
            assert_eq!(scalar::unorm8(expected), sse2::unorm8(got), "{expected:?}");
            assert_eq!(scalar::rgb_non_finite(expected), sse2::rgb_non_finite(got), "{expected:?}");
        }
    }
}
