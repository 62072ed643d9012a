//! sin and cos of two angles at once, bit for bit what [`libm::sincos`] gives for each.
//!
//! The pose's trigonometry is the sines and cosines of θ2 and θ3 ([`super::PoseTrig`]). For
//! |x| ≤ π/4 libm's sincos is its two kernel polynomials (FreeBSD's `__kernel_sin` and
//! `__kernel_cos`) with no argument reduction; evaluated here for both angles in step, with the
//! same operations in the same order, LLVM packs each pair into one SSE2 instruction. IEEE
//! arithmetic being exact per operation, the results are libm's own. Any other angle (or a pair
//! with one) goes to libm.

// Two f64 lanes, one per angle: an SSE2 register on x86-64 (LLVM's SLP vectorizer does not
// pack these chains by itself), each operation the IEEE one on each lane.
pub use wide::f64x2 as Lanes;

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

/// Whether libm's sincos takes `x` straight to its kernels: 2⁻²⁷·√2 ≤ |x| ≲ π/4, by the high
/// word of `x` as libm tests it (smaller angles return (x, 1); larger ones are reduced first).
#[inline(always)]
fn in_kernel_range(x: f64) -> bool {
    let high = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    (0x3e46_a09e..=0x3fe9_21fb).contains(&high)
}

/// [(sin a, cos a), (sin b, cos b)], each equal to `libm::sincos` of it.
#[inline]
pub fn sincos_pair(a: f64, b: f64) -> [(f64, f64); 2] {
    if !(in_kernel_range(a) & in_kernel_range(b)) {
        return [libm::sincos(a), libm::sincos(b)];
    }
    let x = Lanes::from_array([a, b]);
    let z = x * x;
    let w = z * z;
    // __kernel_sin(x, 0, 0).
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    let sin = x + v * (S1 + z * r);
    // __kernel_cos(x, 0), whose last term z·r − x·y is z·r for y = 0 (z·r is far from zero in
    // this range, so subtracting x·0 = ±0 changes nothing).
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = z * 0.5;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + z * r);
    let ([s_a, s_b], [c_a, c_b]) = (sin.to_array(), cos.to_array());
    [(s_a, c_a), (s_b, c_b)]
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
