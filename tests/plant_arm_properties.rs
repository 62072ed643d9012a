//! Structural properties of the §2 arm model at ~200 random states:
//! M symmetric positive definite, Ṁ − 2C skew-symmetric, C θ̇ = c, `evaluate` equal to the
//! single-purpose functions, Ĝ θ = g, ∂g/∂θ against finite differences, sinc near 0.

mod common;

use common::rng::Rng;
use hydro_pismc::plant::{
    christoffel, coriolis, evaluate, gravity, gravity_hat, gravity_jacobian, mass_matrix, ArmParams,
};
use nalgebra::{Matrix3, Vector3};

const N: usize = 200;
const PI: f64 = std::f64::consts::PI;

fn sample(rng: &mut Rng) -> (f64, Vector3<f64>, Vector3<f64>) {
    let mp = rng.uniform(0.0, 10.0);
    let theta = rng.vec3(-PI, PI);
    let omega = rng.vec3(-3.0, 3.0);
    (mp, theta, omega)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let p = ArmParams::default();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..N {
        let (mp, th, _) = sample(&mut rng);
        let m = mass_matrix(&p, mp, &th);
        assert_eq!(m, m.transpose(), "M not symmetric at θ = {th:?}");
        let eig = m.symmetric_eigenvalues();
        // The smallest physical inertia is M33 ≥ Ij3 + m3 lc3² ≈ 0.09, and any pose keeps
        // the waist inertia ≥ I1; a tiny positive floor is all the test needs.
        assert!(
            eig.min() > 1e-3,
            "M not PD at θ = {th:?}, mp = {mp}: eig = {eig:?}"
        );
    }
}

#[test]
fn mdot_minus_2c_is_skew_symmetric() {
    let p = ArmParams::default();
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let eps = 1e-6;
    for _ in 0..N {
        let (mp, th, w) = sample(&mut rng);
        // Ṁ = dM/dt along θ̇ by central differences (error O(ε²) ≈ 1e-12 relative).
        let mdot = (mass_matrix(&p, mp, &(th + w * eps)) - mass_matrix(&p, mp, &(th - w * eps)))
            / (2.0 * eps);
        let s = mdot - christoffel(&p, mp, &th, &w) * 2.0;
        let scale = mdot.norm().max(1.0);
        let asym = (s + s.transpose()).norm();
        assert!(
            asym <= 1e-7 * scale,
            "Ṁ − 2C not skew at θ = {th:?}, θ̇ = {w:?}: |S + Sᵀ| = {asym:e}"
        );
    }
}

#[test]
fn christoffel_times_omega_is_c_and_evaluate_agrees() {
    let p = ArmParams::default();
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    for _ in 0..N {
        let (mp, th, w) = sample(&mut rng);
        let c = coriolis(&p, mp, &th, &w);
        let cw = christoffel(&p, mp, &th, &w) * w;
        assert!(
            (c - cw).norm() <= 1e-12 * c.norm().max(1.0),
            "C θ̇ ≠ c: {cw:?} vs {c:?}"
        );
        let all = evaluate(&p, mp, &th, &w);
        assert_eq!(all.m, mass_matrix(&p, mp, &th));
        assert_eq!(all.c, c);
        assert_eq!(all.g, gravity(&p, mp, &th));
    }
}

#[test]
fn coriolis_is_quadratic_in_velocity() {
    // c(θ, k θ̇) = k² c(θ, θ̇): a velocity-linear or constant term would break this.
    let p = ArmParams::default();
    let mut rng = Rng(0xABCD_EF01_2345_6789);
    for _ in 0..N {
        let (mp, th, w) = sample(&mut rng);
        let c1 = coriolis(&p, mp, &th, &w);
        let c3 = coriolis(&p, mp, &th, &(w * 3.0));
        assert!((c3 - c1 * 9.0).norm() <= 1e-12 * c3.norm().max(1.0));
    }
}

#[test]
fn gravity_hat_factors_gravity() {
    let p = ArmParams::default();
    let mut rng = Rng(0x0F0F_F0F0_1234_4321);
    let mut poses: Vec<Vector3<f64>> = (0..N).map(|_| rng.vec3(-PI, PI)).collect();
    // Around the sinc's switch-over (|x| = 1e-4) and exactly at 0, where sin x / x is 0/0.
    for x in [0.0, 1e-12, 5e-5, 9.99e-5, 1e-4, 1.01e-4, 1e-3] {
        poses.push(Vector3::new(0.3, x, 0.0));
        poses.push(Vector3::new(0.3, x, -x));
        poses.push(Vector3::new(0.3, 0.7 + x, -0.7));
    }
    for th in poses {
        for mp in [0.0, 10.0] {
            let g = gravity(&p, mp, &th);
            let gh = gravity_hat(&p, mp, &th) * th;
            assert!(
                (g - gh).norm() <= 1e-12 * g.norm().max(1.0),
                "Ĝθ = {gh:?} vs g = {g:?} at θ = {th:?}"
            );
            assert!(gravity_hat(&p, mp, &th).iter().all(|x| x.is_finite()));
        }
    }
    // At θ = 0, Ĝ is the gravity stiffness (sinc 0 = 1): Ĝ(0) = ∂g/∂θ(0).
    let z = Vector3::zeros();
    assert!((gravity_hat(&p, 5.0, &z) - gravity_jacobian(&p, 5.0, &z)).norm() < 1e-12);
}

#[test]
fn gravity_jacobian_matches_finite_differences() {
    let p = ArmParams::default();
    let mut rng = Rng(0x5555_AAAA_3333_CCCC);
    let h = 1e-6;
    for _ in 0..N {
        let (mp, th, _) = sample(&mut rng);
        let mut fd = Matrix3::zeros();
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            let col = (gravity(&p, mp, &(th + e)) - gravity(&p, mp, &(th - e))) / (2.0 * h);
            fd.set_column(j, &col);
        }
        let jac = gravity_jacobian(&p, mp, &th);
        assert!(
            (jac - fd).norm() <= 1e-6 * jac.norm().max(1.0),
            "∂g/∂θ = {jac} vs FD {fd}"
        );
    }
}
