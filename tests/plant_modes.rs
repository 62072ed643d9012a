//! Open-loop modes, linearised numerically: Jacobian of `derivatives()` by central differences
//! at the u = 0 equilibrium, eigenvalues by nalgebra.
//!
//! Independent expectation: with the valve closed each joint is an oil spring
//! k = 4βe Dm²/Vt (motor side) on the reflected inertia Jm I + ng² M, so the oscillatory modes
//! are ω² = k / λ(Jm I + ng² M) (the generalised eigenproblem), shifted slightly by gravity
//! stiffness (ng² ∂g/∂θ ≤ 1% of k) and damping. The bare motor (M = 0) gives the upper bound
//! sqrt(k/Jm) ≈ 376 rad/s; a decoupled shoulder at 10 kg gives sqrt(k/(Jm + ng² M22)) ≈ 39.
//! The damping of those modes is mostly the leakage's: Re λ ≈ −½ (4βeKt/Vt + Bm/J).
//!
//! The three remaining real modes are the leakage sag (quasi-static: Dm PL = ng g(θ) and
//! Dm ωm ≈ −Kt PL), s = eig(−Kt ng² ∂g/∂θ / Dm²): where gravity is destabilising (arm above
//! horizontal) the closed-valve arm creeps away exponentially, slowly (≲ 0.3 /s); the waist has s = 0.

use hydro_pismc::plant::gravity_jacobian;
use hydro_pismc::plant::{derivatives, equilibrium, mass_matrix, PlantParams, PlantState};
use nalgebra::{Complex, Matrix3, SMatrix, SVector, Vector3};

/// Pressure unit for the Jacobian: balances its entries for the unbalanced QR eigen-solver.
const P0: f64 = 1e5;

fn jacobian(params: &PlantParams, x0: &PlantState) -> SMatrix<f64, 9, 9> {
    let scale = SVector::<f64, 9>::from_fn(|i, _| if i < 6 { 1.0 } else { P0 });
    let f = |z: &SVector<f64, 9>| {
        let x = PlantState::from_vector(&z.component_mul(&scale));
        derivatives(params, &x, &Vector3::zeros())
            .to_vector()
            .component_div(&scale)
    };
    let z0 = x0.to_vector().component_div(&scale);
    let h = 1e-6;
    let mut j = SMatrix::<f64, 9, 9>::zeros();
    for c in 0..9 {
        let mut e = SVector::<f64, 9>::zeros();
        e[c] = h;
        j.set_column(c, &((f(&(z0 + e)) - f(&(z0 - e))) / (2.0 * h)));
    }
    j
}

fn eigenvalues(params: &PlantParams, theta0: &Vector3<f64>) -> Vec<Complex<f64>> {
    let j = jacobian(params, &equilibrium(params, theta0));
    let mut ev: Vec<Complex<f64>> = j.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    ev
}

/// |λ| of the oscillatory modes (one per conjugate pair), descending.
fn oscillatory(ev: &[Complex<f64>]) -> Vec<f64> {
    let mut w: Vec<f64> = ev
        .iter()
        .filter(|l| l.im > 1e-6)
        .map(|l| l.norm())
        .collect();
    w.sort_by(|a, b| b.total_cmp(a));
    w
}

/// Expected ω from the oil spring on the reflected inertia, descending.
fn expected(params: &PlantParams, theta0: &Vector3<f64>) -> Vec<f64> {
    let a = params.actuator;
    let k = a.four_beta_over_vt() * a.dm * a.dm;
    let j = Matrix3::identity() * a.jm
        + mass_matrix(&params.arm, params.payload, theta0) * (a.ng * a.ng);
    let mut w: Vec<f64> = j
        .symmetric_eigenvalues()
        .iter()
        .map(|l| (k / l).sqrt())
        .collect();
    w.sort_by(|a, b| b.total_cmp(a));
    w
}

fn params(mp: f64) -> PlantParams {
    PlantParams {
        payload: mp,
        ..PlantParams::default()
    }
}

fn deg(a: [f64; 3]) -> Vector3<f64> {
    Vector3::from(a.map(f64::to_radians))
}

#[test]
fn oscillatory_modes_are_the_oil_spring_on_the_reflected_inertia() {
    for mp in [0.0, 5.0, 10.0] {
        for pose in [
            [0.0, 0.0, 0.0],
            [0.0, -90.0, 0.0],
            [0.0, -90.0, 45.0],
            [90.0, -90.0, 45.0],
            [30.0, -150.0, 120.0],
        ] {
            let p = params(mp);
            let th = deg(pose);
            let ev = eigenvalues(&p, &th);
            let got = oscillatory(&ev);
            let want = expected(&p, &th);
            assert_eq!(got.len(), 3, "pose {pose:?} mp {mp}: eigenvalues {ev:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= 0.02 * w,
                    "pose {pose:?} mp {mp}: |λ| = {g} vs oil-spring ω = {w}"
                );
            }
            // Damping of the oscillatory modes: leakage plus viscous friction.
            let a = p.actuator;
            let hk = a.four_beta_over_vt() * a.kt;
            for l in ev.iter().filter(|l| l.im > 1e-6) {
                let (lo, hi) = (-0.5 * (hk + a.bm / a.jm) - 1.0, -0.5 * hk + 1.0);
                assert!(
                    l.re >= lo && l.re <= hi,
                    "pose {pose:?} mp {mp}: Re λ = {} outside [{lo}, {hi}]",
                    l.re
                );
            }
            // The real modes are the sag law.
            let mut real: Vec<f64> = ev
                .iter()
                .filter(|l| l.im.abs() <= 1e-6)
                .map(|l| l.re)
                .collect();
            real.sort_by(f64::total_cmp);
            let kg = gravity_jacobian(&p.arm, mp, &th);
            let mut sag: Vec<f64> = (kg * (-a.kt * a.ng * a.ng / (a.dm * a.dm)))
                .symmetric_eigenvalues()
                .iter()
                .copied()
                .collect();
            sag.sort_by(f64::total_cmp);
            assert_eq!(real.len(), 3, "pose {pose:?} mp {mp}: {ev:?}");
            for (r, s) in real.iter().zip(&sag) {
                assert!(
                    (r - s).abs() <= 0.02 * s.abs() + 1e-4,
                    "pose {pose:?} mp {mp}: real modes {real:?} vs sag law {sag:?}"
                );
            }
            eprintln!("pose {pose:?} mp {mp}: |λ| = {got:.1?}, oil-spring ω = {want:.1?}, real {real:.4?}");
        }
    }
}

#[test]
fn quoted_figures() {
    let a = params(0.0).actuator;
    let bare = (a.four_beta_over_vt() * a.dm * a.dm / a.jm).sqrt();
    assert!((bare - 376.0).abs() < 1.0, "bare-motor ω = {bare}");

    // Fastest mode of the arm over a grid of poses (θ1 does not matter) and payloads.
    let mut fastest: (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    for mp in [0.0, 10.0] {
        for i in 0..=18 {
            for j in 0..=18 {
                let t2 = -225.0 + 15.0 * i as f64;
                let t3 = -46.0 + 15.0 * j as f64;
                let w = oscillatory(&eigenvalues(&params(mp), &deg([0.0, t2, t3])))[0];
                if w > fastest.0 {
                    fastest = (w, mp, t2, t3);
                }
            }
        }
    }
    eprintln!("bare motor sqrt(4βeDm²/(VtJm)) = {bare:.1} rad/s");
    eprintln!(
        "fastest arm mode {:.1} rad/s at mp = {}, θ2 = {}°, θ3 = {}°",
        fastest.0, fastest.1, fastest.2, fastest.3
    );
    // The links add inertia to every mode, so the arm is slower than the bare motor.
    assert!(fastest.0 < bare && fastest.0 > 0.7 * bare);

    // Shoulder at 10 kg.
    let p = params(10.0);
    let m = mass_matrix(&p.arm, 10.0, &deg([0.0, -90.0, 0.0]));
    let decoupled = (a.four_beta_over_vt() * a.dm * a.dm / (a.jm + a.ng * a.ng * m[(1, 1)])).sqrt();
    assert!(
        (decoupled - 39.0).abs() < 1.0,
        "decoupled shoulder ω = {decoupled}"
    );
    for pose in [
        [0.0, -90.0, 0.0],
        [0.0, -90.0, 45.0],
        [90.0, -90.0, 45.0],
        [0.0, 0.0, 0.0],
    ] {
        // The waist is decoupled (M12 = M13 = 0); the shoulder mode is the slower of the
        // shoulder–elbow pair: ω² = k / λ_max of that 2×2 block of Jm I + ng² M.
        let th = deg(pose);
        let m = mass_matrix(&p.arm, 10.0, &th);
        let block = Matrix3::identity() * a.jm + m * (a.ng * a.ng);
        let lam = block
            .fixed_view::<2, 2>(1, 1)
            .into_owned()
            .symmetric_eigenvalues()
            .max();
        let want = (a.four_beta_over_vt() * a.dm * a.dm / lam).sqrt();
        let w = oscillatory(&eigenvalues(&p, &th));
        let got = *w
            .iter()
            .min_by(|x, y| (*x - want).abs().total_cmp(&(*y - want).abs()))
            .unwrap();
        eprintln!("10 kg, pose {pose:?}: shoulder mode {got:.1} rad/s (2×2 oil spring {want:.1}); all {w:.1?}");
        assert!(
            (got - want).abs() <= 0.02 * want,
            "pose {pose:?}: shoulder mode {got} vs {want}"
        );
        assert!(
            (30.0..45.0).contains(&got),
            "pose {pose:?}: shoulder mode {got}"
        );
    }
    let ev = eigenvalues(&p, &deg([90.0, -90.0, 45.0]));
    eprintln!("all eigenvalues at [90, -90, 45]°, 10 kg: {ev:.2?}");
}
