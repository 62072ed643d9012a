//! The controller design of MODEL.md §7 against the figures printed there and against
//! closed forms (pole placement, the feedforward identity).

use hydro_pismc::control::*;
use hydro_pismc::plant::{mass_matrix, PlantParams};
use nalgebra::{Complex, SMatrix, Vector3};

fn nominal_design(p: &PlantParams, mv: &SepticMove) -> PismcDesign {
    let pose = Vector3::from(mv.goal);
    let kq = flow_gain_at(p, 0.4);
    let model = JerkModel::at(p, 10.0, &pose, kq).expect("invertible");
    let m = mass_matrix(&p.arm, 10.0, &pose);
    let act = &p.actuator;
    let b_hat = Vector3::from_fn(|i, _| {
        act.four_beta_over_vt() * act.dm * kq * act.kv / (act.jm + act.ng * act.ng * m[(i, i)])
    });
    PismcDesign::new(model, &[-10.0, -15.0, -20.0], &b_hat).expect("design")
}

#[test]
fn b3_matches_the_printed_nominal_value() {
    let p = PlantParams::default();
    let d = nominal_design(&p, &SepticMove::default());
    let printed = [
        [10166.6, 0.0, 0.0],
        [0.0, 28510.6, -46801.5],
        [0.0, -46801.5, 114498.7],
    ];
    for (i, row) in printed.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            let got = d.nominal.b3[(i, j)];
            assert!(
                (got - v).abs() <= 1e-5 * v.abs().max(1.0) + 0.1,
                "B3[{i}][{j}] = {got}, MODEL.md says {v}"
            );
        }
    }
    let c_printed = [9.836e-5, 1.0660e-4, 2.6545e-5];
    for (i, want) in c_printed.iter().enumerate() {
        assert!((d.c[i] - want).abs() / want < 5e-4, "c[{i}] = {}", d.c[i]);
    }
}

#[test]
fn certificate_matches_the_printed_values_to_one_percent() {
    let p = PlantParams::default();
    let mv = SepticMove::default();
    let d = nominal_design(&p, &mv);
    let cert = certify(&p, &d, &mv).expect("certificate");
    println!("{cert:?}");
    let close = |got: f64, want: f64| (got - want).abs() / want < 0.01;
    assert!(close(cert.alpha, 3.216), "alpha = {}", cert.alpha);
    assert!(close(cert.beta_s, 0.4577), "beta_s = {}", cert.beta_s);
    for (got, want) in cert.gamma_min.iter().zip([41.90, 39.64, 5.642]) {
        assert!(close(*got, want), "gamma bound {got} vs {want}");
    }
}

#[test]
fn closed_loop_poles_are_the_requested_ones() {
    let p = PlantParams::default();
    let d = nominal_design(&p, &SepticMove::default());
    let (a, b) = d.nominal.full();
    let closed: SMatrix<f64, 9, 9> = a + b * d.k;
    let eig = closed.complex_eigenvalues();
    let mut want = [
        -10.0, -10.0, -10.0, -15.0, -15.0, -15.0, -20.0, -20.0, -20.0,
    ];
    let mut got: Vec<Complex<f64>> = eig.iter().copied().collect();
    got.sort_by(|x, y| x.re.partial_cmp(&y.re).unwrap());
    want.sort_by(|x, y| x.partial_cmp(y).unwrap());
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.re - w).abs() <= 1e-8 * w.abs() && g.im.abs() <= 1e-8 * w.abs(),
            "eigenvalue {g} vs {w}"
        );
    }
}

#[test]
fn feedforward_reproduces_the_desired_trajectory_derivative() {
    let p = PlantParams::default();
    let mv = SepticMove::default();
    let d = nominal_design(&p, &mv);
    let ng = p.actuator.ng;
    let (a, b) = d.nominal.full();
    for k in 0..=80 {
        let r = mv.at(k as f64 * 0.05);
        let x_d = desired_state(&r.theta, &r.omega, &r.alpha, ng);
        let jerk = r.jerk / ng;
        let omega = d.feedforward(&x_d, &jerk);
        let lhs = a * x_d + b * omega;
        let xd_dot = desired_state(&r.omega, &r.alpha, &r.jerk, ng);
        let err = (lhs - xd_dot).norm();
        assert!(
            err <= 1e-9 * xd_dot.norm().max(1.0),
            "t = {}: |Ā X_d + B̄ Ω − Ẋ_d| = {err}",
            k as f64 * 0.05
        );
    }
}

/// The design's matrices have exact zeros between the waist and the other joints (M12 = M13 =
/// 0), so the sample's products skip them: the same values as the dense products.
#[test]
fn waist_decoupled_products_equal_the_dense_ones() {
    let p = PlantParams::default();
    for goal in [[0.3, -0.4, 0.8], [1.0, 0.2, -1.1], [-0.5, 1.2, 0.3]] {
        let mv = SepticMove {
            goal,
            ..SepticMove::default()
        };
        let d = nominal_design(&p, &mv);
        assert!(d.waist_decoupled, "goal {goal:?}");
        for k in 0..20 {
            let v = |i: usize| ((k * 9 + i) as f64 * 0.7351).sin() * 10f64.powi(i as i32 % 4 - 1);
            let z = State9::from_fn(|i, _| v(i));
            let jerk = Vector3::new(v(3), v(5), v(7));
            assert_eq!(d.integral_rate_times(&z), d.integral_rate * z);
            assert_eq!(
                d.feedforward(&z, &jerk),
                d.b3_inv * (jerk - d.nominal.a3 * z)
            );
        }
    }
}
