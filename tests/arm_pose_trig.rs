//! `PoseTrig::near` (src/plant/arm.rs): the RK4 stages' sines and cosines by angle addition from
//! their step's start, against the libm values `PoseTrig::of` gives directly.

use hydro_pismc::plant::{ArmCoefficients, ArmParams, PoseTrig};
use nalgebra::Vector3;

/// A deterministic spread of numbers in [0, 1) (no dependency on a random crate).
fn uniform(k: u64) -> f64 {
    let mut z = k.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) as f64 / u64::MAX as f64
}

fn angles(theta2: f64, theta3: f64) -> Vector3<f64> {
    Vector3::new(0.3, theta2, theta3)
}

/// The arm's M, c and g through `near` and through `of`: the physics the shortcut feeds.
fn arm_of(pose: &PoseTrig) -> Vec<f64> {
    let arm = ArmCoefficients::new(&ArmParams::default(), 10.0);
    let d = arm.evaluate_at(pose, &Vector3::new(0.5, -1.0, 2.0));
    d.m.iter()
        .chain(d.c.iter())
        .chain(d.g.iter())
        .copied()
        .collect()
}

#[test]
fn near_agrees_with_libm_to_a_few_ulp() {
    let (mut worst_trig, mut worst_arm) = (0.0f64, 0.0f64);
    for k in 0..20_000u64 {
        let a = angles(
            (uniform(4 * k) - 0.5) * 7.0,
            (uniform(4 * k + 1) - 0.5) * 7.0,
        );
        // Offsets from 1e-12 rad to the 1/64 rad limit, of either sign.
        let magnitude = |j: u64| 10f64.powf(-12.0 + 10.2 * uniform(j)).min(1.0 / 64.0);
        let sign = |j: u64| if uniform(j) < 0.5 { -1.0 } else { 1.0 };
        let d2 = sign(8 * k + 5) * magnitude(4 * k + 2);
        let d3 = sign(8 * k + 6) * magnitude(4 * k + 3);
        let b = angles(a[1] + d2, a[2] + d3);
        let near = PoseTrig::of(&a).near(&b);
        let direct = PoseTrig::of(&b);
        assert!(near.is_of(&b));
        for (x, y) in near.sin_cos().iter().zip(direct.sin_cos()) {
            worst_trig = worst_trig.max((x - y).abs());
        }
        // M, c and g, relative to the largest entry (their sums may cancel to near zero).
        let (x, y) = (arm_of(&near), arm_of(&direct));
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in x.iter().zip(&y) {
            worst_arm = worst_arm.max((x - y).abs() / scale);
        }
    }
    eprintln!("worst: sin/cos {worst_trig:e}, M c g {worst_arm:e}");
    // Sines and cosines (at most 1) within a few ulp of 1, 2.2e-16 each; the arm's
    // coefficients likewise.
    assert!(
        worst_trig <= 1e-15,
        "worst sin/cos difference {worst_trig:e}"
    );
    assert!(worst_arm <= 2e-15, "worst M, c, g difference {worst_arm:e}");
}

#[test]
fn beyond_the_limit_or_at_nan_it_is_libm_itself() {
    let a = angles(0.4, -1.1);
    for d in [1.0 / 64.0 * 1.0001, 0.1, -2.0, f64::NAN] {
        let b = angles(0.4 + d, -1.1 - d);
        let near = PoseTrig::of(&a).near(&b);
        let direct = PoseTrig::of(&b);
        let bits = |p: &PoseTrig| arm_of(p).iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&near), bits(&direct), "delta {d}");
    }
}

#[test]
fn a_pose_knows_which_angles_it_is_of() {
    let p = PoseTrig::of(&angles(0.25, 0.5));
    assert!(p.is_of(&angles(0.25, 0.5)));
    // The waist angle does not enter M, c or g.
    assert!(p.is_of(&Vector3::new(-3.0, 0.25, 0.5)));
    assert!(!p.is_of(&angles(0.25, 0.5 + f64::EPSILON)));
    assert!(!PoseTrig::of(&angles(f64::NAN, 0.0)).is_of(&angles(f64::NAN, 0.0)));
}

#[test]
fn each_angle_takes_its_own_path() {
    // One angle beyond the limit (or NaN), the other within it: the first gets libm's value bit
    // for bit, the second the same angle addition as when both are within.
    let (a2, a3, small) = (0.4, -1.1, 3e-4);
    let start = PoseTrig::of(&angles(a2, a3));
    let both_within = start.near(&angles(a2 + small, a3 + small)).sin_cos();
    for far in [0.1, -2.0, f64::NAN] {
        // [sin θ2, cos θ2] are entries 0 and 1 of sin_cos, [sin θ3, cos θ3] entries 2 and 3.
        for (b, far_entries, near_entries) in [
            (angles(a2 + far, a3 + small), [0, 1], [2, 3]),
            (angles(a2 + small, a3 + far), [2, 3], [0, 1]),
        ] {
            let near = start.near(&b);
            assert!(near.is_of(&b) || far.is_nan());
            let (near, direct) = (near.sin_cos(), PoseTrig::of(&b).sin_cos());
            for i in far_entries {
                assert_eq!(
                    near[i].to_bits(),
                    direct[i].to_bits(),
                    "far {far}, entry {i}"
                );
            }
            for i in near_entries {
                assert_eq!(
                    near[i].to_bits(),
                    both_within[i].to_bits(),
                    "far {far}, entry {i}"
                );
            }
        }
    }
}
