//! sin and cos of two angles at once, bit for bit what [`libm::sincos`] gives for each.
//!
//! The pose's trigonometry is the sines and cosines of θ2 and θ3 ([`super::PoseTrig`]). For
//! |x| ≲ 3π/4 libm's sincos is at most one step of its argument reduction (x ∓ π/2 as a head and
//! a tail) and its two kernel polynomials (FreeBSD's `__kernel_sin` and `__kernel_cos`), then a
//! swap of the two for the quadrant. Here both angles go through that in step, in two lanes, with
//! the same operations in the same order; IEEE arithmetic being exact per operation, each lane's
//! results are libm's own. Any other angle goes to libm, alone.

// Two f64 lanes, one per angle: an SSE2 register on x86-64 (LLVM's SLP vectorizer does not
// pack these chains by itself), each operation the IEEE one on each lane.
use wide::f64x2 as Lanes;

// The kernels' coefficients, as libm's k_sin.rs and k_cos.rs give their bits.
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549); // -1.66666666666666324348e-1
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6); // 8.33333333332248946124e-3
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5); // -1.98412698298579493134e-4
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d); // 2.75573137070700676789e-6
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb); // -2.50507602534068634195e-8
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c); // 1.58969099521155010221e-10
const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c); // 4.16666666666666019037e-2
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177); // -1.38888888888741095749e-3
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590); // 2.48015872894767294178e-5
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad); // -2.75573143513906633035e-7
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4); // 2.08757232129817482790e-9
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4); // -1.13596475577881948265e-11

// rem_pio2's first band: π/2 as a head of 33 bits and its tail (libm's PIO2_1 and PIO2_1T).
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000); // 1.57079632673412561417
const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331); // 6.07710050650619224932e-11

/// The bands of |x| libm's sincos treats alike, as thresholds on |x| (libm tests the high word
/// of |x|, and for positive doubles the order of the high words is the order of the values):
/// - kernel, 2⁻²⁷·√2 ≤ |x| ≲ π/4: straight to the kernels (n = 0, y = 0);
/// - reduced, π/4 ≲ |x| ≲ 3π/4 except high word 0x3ff921fb (|x| ≈ π/2, where rem_pio2 takes
///   its cancellation-safe path): x ∓ π/2 to the kernels, n = ±1 with the sign of x;
/// - anything else (tiny, ≈ ±π/2, beyond 3π/4, ±∞, NaN, which fails every compare): libm.
const KERNEL_FROM: f64 = f64::from_bits(0x3e46_a09e_0000_0000);
const REDUCED_FROM: f64 = f64::from_bits(0x3fe9_21fc_0000_0000);
const NEAR_HALF_PI_FROM: f64 = f64::from_bits(0x3ff9_21fb_0000_0000);
const NEAR_HALF_PI_TO: f64 = f64::from_bits(0x3ff9_21fc_0000_0000);
const REDUCED_TO: f64 = f64::from_bits(0x4002_d97d_0000_0000);

/// The lane mask (all bits set where true) of the kernel band, for `m` = |x|.
#[inline(always)]
fn kernel_band(m: Lanes) -> Lanes {
    m.simd_ge(Lanes::splat(KERNEL_FROM)) & m.simd_lt(Lanes::splat(REDUCED_FROM))
}

/// Lane masks of the kernel band and of the reduced band.
#[inline(always)]
fn bands(x: Lanes) -> (Lanes, Lanes) {
    let m = x.abs();
    let kernel = kernel_band(m);
    let near_half_pi =
        m.simd_ge(Lanes::splat(NEAR_HALF_PI_FROM)) & m.simd_lt(Lanes::splat(NEAR_HALF_PI_TO));
    let reduced = m.simd_ge(Lanes::splat(REDUCED_FROM)) & m.simd_lt(Lanes::splat(REDUCED_TO));
    (kernel, reduced & !near_half_pi)
}

/// [(sin a, cos a), (sin b, cos b)], each equal to `libm::sincos` of it.
#[inline]
pub fn sincos_pair(a: f64, b: f64) -> [(f64, f64); 2] {
    let x = Lanes::from_array([a, b]);
    if kernel_band(x.abs()).to_bitmask() == 0b11 {
        // The usual pose (θ2 and θ3 within π/4): no reduction, no quadrant, no tail.
        let zero = Lanes::splat(0.0);
        return lanes_to_pairs(kernels(x, zero, zero));
    }
    reduced_pair(a, b)
}

/// [`sincos_pair`] with one angle or both beyond π/4: the lanes within 3π/4 (apart from ±π/2's
/// cancellation case) take rem_pio2's first step, the kernels and the quadrant in two lanes;
/// any other lane takes libm. Out of line: rarer, and longer.
#[inline(never)]
fn reduced_pair(a: f64, b: f64) -> [(f64, f64); 2] {
    let x = Lanes::from_array([a, b]);
    let (kernel, reduced) = bands(x);
    let other = !(kernel | reduced);
    match other.to_bitmask() {
        0b00 => two_bands(x, reduced),
        // The other lane as a kernel angle (0.5), replaced by libm's value.
        0b01 => {
            let x = other.select(Lanes::splat(0.5), x);
            let [_, second] = two_bands(x, reduced);
            [libm::sincos(a), second]
        }
        0b10 => {
            let x = other.select(Lanes::splat(0.5), x);
            let [first, _] = two_bands(x, reduced);
            [first, libm::sincos(b)]
        }
        _ => [libm::sincos(a), libm::sincos(b)],
    }
}

/// Both lanes in the kernel band or the reduced band (`reduced`, a lane mask).
#[inline(always)]
fn two_bands(x: Lanes, reduced: Lanes) -> [(f64, f64); 2] {
    // rem_pio2 for |x| ≲ 3π/4: (y0, y1) with y0 + y1 = x − nπ/2 to 85 bits, the head and tail
    // of π/2 taken with the sign of x; where not reduced they are +0, and (y0, y1) = (x, 0).
    let sign = x & Lanes::splat(-0.0);
    let head = (Lanes::splat(PIO2_1) | sign) & reduced;
    let tail = (Lanes::splat(PIO2_1T) | sign) & reduced;
    let z = x - head;
    let y0 = z - tail;
    let y1 = (z - y0) - tail;
    let (sin, cos) = kernels(y0, y1, reduced);
    // sincos's quadrant: n = 0 keeps (sin, cos); n = 1 gives (cos, −sin), n = −1 (−cos, sin):
    // the sign bit flipped where the angle is reduced and negative (the sine) or positive (the
    // cosine).
    let sin_flip = sign & reduced;
    let cos_flip = (sign ^ Lanes::splat(-0.0)) & reduced;
    lanes_to_pairs((
        reduced.select(cos, sin) ^ sin_flip,
        reduced.select(sin, cos) ^ cos_flip,
    ))
}

/// (sines, cosines) in lanes as [(sin a, cos a), (sin b, cos b)].
#[inline(always)]
fn lanes_to_pairs((sin, cos): (Lanes, Lanes)) -> [(f64, f64); 2] {
    let ([s_a, s_b], [c_a, c_b]) = (sin.to_array(), cos.to_array());
    [(s_a, c_a), (s_b, c_b)]
}

/// libm's __kernel_sin(x, y, iy) and __kernel_cos(x, y) in each lane, iy = 1 where `reduced`
/// is set (an argument with a tail y) and 0 elsewhere (y = 0 there).
#[inline(always)]
fn kernels(x: Lanes, y: Lanes, reduced: Lanes) -> (Lanes, Lanes) {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    let sin_without_tail = x + v * (S1 + z * r);
    let sin_with_tail = x - ((z * (y * 0.5 - v * r) - y) - v * S1);
    let sin = reduced.select(sin_with_tail, sin_without_tail);
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = z * 0.5;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + (z * r - x * y));
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn same(a: f64, b: f64) {
        let got = sincos_pair(a, b);
        for (x, (s, c)) in [a, b].into_iter().zip(got) {
            let (ls, lc) = libm::sincos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (ls.to_bits(), lc.to_bits()),
                "sincos_pair({a:e}, {b:e}) at {x:e}: ({s:e}, {c:e}) against libm ({ls:e}, {lc:e})"
            );
        }
    }

    /// A deterministic stream of uniform numbers in [0, 1) (SplitMix64).
    fn uniforms(mut seed: u64) -> impl Iterator<Item = f64> {
        std::iter::from_fn(move || {
            seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            Some((z ^ (z >> 31)) as f64 / 2f64.powi(64))
        })
    }

    #[test]
    fn equals_libm_bit_for_bit_in_the_kernel_range() {
        let mut u = uniforms(7);
        for _ in 0..200_000 {
            let a = (u.next().unwrap() * 2.0 - 1.0) * std::f64::consts::FRAC_PI_4;
            let b = (u.next().unwrap() * 2.0 - 1.0) * std::f64::consts::FRAC_PI_4;
            same(a, b);
        }
    }

    #[test]
    fn equals_libm_over_every_binade_of_the_range() {
        // Log-uniform magnitudes from 1e-9 (below the kernel's lower end) to 1: both ends of
        // the range and the small angles where the kernels' terms are smallest.
        let mut u = uniforms(11);
        for _ in 0..100_000 {
            let mag = |u: f64| 10f64.powf(-9.0 + 9.0 * u);
            let a = mag(u.next().unwrap()) * if u.next().unwrap() < 0.5 { -1.0 } else { 1.0 };
            let b = mag(u.next().unwrap());
            same(a, b);
        }
    }

    #[test]
    fn equals_libm_bit_for_bit_in_the_first_reduction_band() {
        // |x| to 3π/4 and a little beyond, each lane in any band: the reduced lanes, the
        // kernel lanes and mixed pairs.
        let mut u = uniforms(13);
        let reach = 2.5;
        for _ in 0..200_000 {
            let a = (u.next().unwrap() * 2.0 - 1.0) * reach;
            let b = (u.next().unwrap() * 2.0 - 1.0) * reach;
            same(a, b);
        }
    }

    #[test]
    fn equals_libm_at_the_band_edges() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        let bits = |high: u64, low: u64| f64::from_bits(high << 32 | low);
        let mut edges = vec![FRAC_PI_2, 3.0 * FRAC_PI_4, 2.0 * FRAC_PI_4 + 1e-9, 1.0, 2.0];
        for high in [
            0x3fe9_21fb,
            0x3fe9_21fc,
            0x3ff9_21fa,
            0x3ff9_21fb,
            0x3ff9_21fc,
            0x4002_d97c,
            0x4002_d97d,
        ] {
            edges.extend([
                bits(high, 0),
                bits(high, 0xffff_ffff),
                bits(high, 0x5444_2d18),
            ]);
        }
        for &x in &edges.clone() {
            edges.extend([
                f64::from_bits(x.to_bits() + 1),
                f64::from_bits(x.to_bits() - 1),
            ]);
        }
        for &x in &edges {
            for &y in &edges {
                for (a, b) in [(x, y), (-x, y), (x, -y), (-x, -y), (x, 0.3), (-0.3, -x)] {
                    same(a, b);
                }
            }
        }
    }

    #[test]
    fn equals_libm_at_the_range_edges_and_outside() {
        let quarter = std::f64::consts::FRAC_PI_4;
        let tiny = f64::from_bits(0x3e46_a09e_0000_0000);
        let edges = [
            0.0,
            -0.0,
            tiny,
            f64::from_bits(tiny.to_bits() - 1),
            -tiny,
            quarter,
            f64::from_bits(quarter.to_bits() + 1),
            f64::from_bits(0x3fe9_21fb_ffff_ffff),
            f64::from_bits(0x3fe9_21fc_0000_0000),
            -quarter,
            1.0,
            -2.5,
            3.0e5,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for &a in &edges {
            for &b in &edges {
                same(a, b);
            }
            same(a, 0.3);
            same(-0.7, a);
        }
        let nan = sincos_pair(f64::NAN, 0.5);
        assert!(nan[0].0.is_nan() && nan[0].1.is_nan());
        assert_eq!(nan[1], libm::sincos(0.5));
    }
}
