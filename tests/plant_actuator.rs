//! §3 valve and flow gain, the third-order coefficients against their printed formulas,
//! Table 1 limits, and the state vector layout.

use hydro_pismc::plant::{
    flow_gain, pressure_saturated, spool_displacement, third_order, ActuatorParams, JointLimits,
    PlantState,
};
use nalgebra::{SVector, Vector3};

#[test]
fn spool_saturates_at_the_command_limit() {
    let a = ActuatorParams::default();
    assert_eq!(spool_displacement(&a, 0.0), 0.0);
    assert!((spool_displacement(&a, 2.0) - 1.0e-4).abs() < 1e-18);
    // ±10 V → ±0.5 mm (§5), and nothing beyond.
    assert!((spool_displacement(&a, 25.0) - 5.0e-4).abs() < 1e-18);
    assert!((spool_displacement(&a, -25.0) + 5.0e-4).abs() < 1e-18);
    assert!(spool_displacement(&a, f64::NAN).is_nan());
}

#[test]
fn flow_gain_sqrt_law_and_clamp() {
    let a = ActuatorParams::default();
    let kq0 = 0.61 * 2.4e-3 * (21e6_f64 / 870.0).sqrt();
    // sgn(0) = +1: at xv = 0 the drop is Ps − PL.
    assert!((flow_gain(&a, 0.0, 0.0) - kq0).abs() < 1e-15);
    let pl = 0.4 * 21e6;
    let open_pos = 0.61 * 2.4e-3 * ((21e6 - pl) / 870.0_f64).sqrt();
    let open_neg = 0.61 * 2.4e-3 * ((21e6 + pl) / 870.0_f64).sqrt();
    assert!((flow_gain(&a, 1e-4, pl) - open_pos).abs() < 1e-15);
    assert!((flow_gain(&a, 0.0, pl) - open_pos).abs() < 1e-15);
    assert!((flow_gain(&a, -1e-4, pl) - open_neg).abs() < 1e-15);
    // Clamp: load pressure at or above supply on the open side → no flow, flagged.
    assert_eq!(flow_gain(&a, 1e-4, 21e6), 0.0);
    assert_eq!(flow_gain(&a, 1e-4, 30e6), 0.0);
    assert_eq!(flow_gain(&a, -1e-4, -30e6), 0.0);
    assert!(pressure_saturated(&a, 1e-4, 21e6));
    assert!(pressure_saturated(&a, 0.0, 30e6));
    assert!(pressure_saturated(&a, -1e-4, -21e6));
    assert!(!pressure_saturated(&a, 1e-4, 20.9e6));
    assert!(!pressure_saturated(&a, -1e-4, 30e6));
    assert!(!pressure_saturated(&a, 1e-4, -30e6));
}

#[test]
fn third_order_coefficients_match_section3() {
    // Non-zero springs so every term is exercised; values typed from §3's printed form.
    let a = ActuatorParams {
        g_spring: 2.0,
        gn: 0.05,
        ..ActuatorParams::default()
    };
    let (be, vt, kt, dm, bm, g, gn, ng, kv) = (
        6.9e8, 5.0e-5, 1.0e-12, 1.6e-6, 3.0e-3, 2.0, 0.05, 0.1, 5.0e-5,
    );
    let kq = 0.2;
    let jm = 0.07;
    let t = third_order(&a, kq, jm);
    let want = [
        -(4.0 * be * kt * g / (vt * jm)),
        -(4.0 * be * kt * bm / (vt * jm) + g / jm + 4.0 * be * dm * dm / (vt * jm)),
        -(4.0 * be * kt / vt + bm / jm),
        -(4.0 * be * kt * gn / (vt * jm)),
        -(3.0 * gn / jm),
        4.0 * be * dm * kq * kv / (vt * jm),
        -(4.0 * be * kt * ng / (vt * jm)),
        -(ng / jm),
    ];
    let got = [t.a[0], t.a[1], t.a[2], t.n, t.n_mixed, t.b, t.f, t.w];
    for (k, (g, w)) in got.iter().zip(want.iter()).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * w.abs(),
            "coefficient {k}: {g} vs {w}"
        );
    }
}

#[test]
fn table1_limits() {
    let l = JointLimits::default();
    let d = f64::to_radians;
    let z = Vector3::zeros();
    assert_eq!(l.excursion(&z, &z), [false; 3]);
    // Just inside every angle limit.
    let lo = Vector3::new(d(-159.9), d(-224.9), d(-45.9));
    let hi = Vector3::new(d(159.9), d(44.9), d(224.9));
    assert_eq!(l.excursion(&lo, &z), [false; 3]);
    assert_eq!(l.excursion(&hi, &z), [false; 3]);
    assert_eq!(
        l.excursion(&Vector3::new(d(-160.1), d(-225.1), d(-46.1)), &z),
        [true; 3]
    );
    assert_eq!(
        l.excursion(&Vector3::new(d(160.1), d(45.1), d(225.1)), &z),
        [true; 3]
    );
    assert_eq!(
        l.excursion(&Vector3::new(0.0, d(46.0), 0.0), &z),
        [false, true, false]
    );
    // Speeds: 120 °/s waist, 110 °/s the others, either sign.
    let w_ok = Vector3::new(d(119.9), -d(109.9), d(109.9));
    assert_eq!(l.excursion(&z, &w_ok), [false; 3]);
    let w_bad = Vector3::new(-d(120.1), d(110.1), -d(110.1));
    assert_eq!(l.excursion(&z, &w_bad), [true; 3]);
    assert_eq!(
        l.excursion(&z, &Vector3::new(d(115.0), d(115.0), 0.0)),
        [false, true, false]
    );
    assert_eq!(
        l.excursion(&Vector3::new(f64::NAN, 0.0, 0.0), &z),
        [true, false, false]
    );
}

#[test]
fn state_vector_layout_roundtrips() {
    let v = SVector::<f64, 9>::from_fn(|i, _| i as f64 + 1.0);
    let s = PlantState::from_vector(&v);
    assert_eq!(s.theta_m, Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(s.omega_m, Vector3::new(4.0, 5.0, 6.0));
    assert_eq!(s.p_l, Vector3::new(7.0, 8.0, 9.0));
    assert_eq!(s.to_vector(), v);
    assert_eq!(
        s.link_angles(0.1),
        Vector3::new(0.1, 0.2, 0.30000000000000004)
    );
    assert_eq!(s.link_velocities(0.5), Vector3::new(2.0, 2.5, 3.0));
    assert!(s.is_finite());
    let mut bad = s;
    bad.p_l[2] = f64::INFINITY;
    assert!(!bad.is_finite());
}
