//! M, c, g of MODEL.md §2 against an independent Lagrangian of the arm, built here from first
//! principles in 3-D: rotation matrices for the links, rigid-body velocities v = ω × r, and
//! rotational energies ½ ωᵀ R I_body Rᵀ ω with the body inertias along (a), normal (n) and
//! about (j) each link's axes. Nothing from the crate's arm formulas is used.
//!
//! Frames: z up; joint 1 turns about z; the arm plane is Rz(θ1)'s x–z plane; a link at angle φ
//! from the vertical has R = Rz(θ1) Ry(φ) with its line along body z (upright zero), its joint
//! axis along body y and its in-plane normal along body x.

mod common;

use common::rng::Rng;
use common::rotations::{ry, rz};
use hydro_pismc::plant::{evaluate, ArmParams};
use nalgebra::{Matrix3, Vector3};

/// Kinetic energy T(θ, θ̇) and potential V(θ) of the arm with payload `mp`.
fn energies(p: &ArmParams, mp: f64, th: &Vector3<f64>, w: &Vector3<f64>) -> (f64, f64) {
    let z = Vector3::z();
    let r1 = rz(th[0]);
    let r2 = r1 * ry(th[1]);
    let r3 = r1 * ry(th[1] + th[2]);
    // Angular velocities: the waist spin plus rotation about the (common) horizontal joint axis.
    let axis = r1 * Vector3::y();
    let w1 = z * w[0];
    let w2 = z * w[0] + axis * w[1];
    let w3 = z * w[0] + axis * (w[1] + w[2]);

    // Positions (shoulder at the origin; the elbow rides on link 2).
    let u2 = r2 * z;
    let u3 = r3 * z;
    let elbow = u2 * p.l2;
    let com2 = u2 * p.lc2;
    let com3 = elbow + u3 * p.lc3;
    let wrist = elbow + u3 * p.l3;
    // Velocities from rigid-body kinematics.
    let v_elbow = w2.cross(&elbow);
    let v2 = w2.cross(&com2);
    let v3 = v_elbow + w3.cross(&(u3 * p.lc3));
    let vp = v_elbow + w3.cross(&(u3 * p.l3));

    let rot = |r: &Matrix3<f64>, ia: f64, inn: f64, ij: f64, om: &Vector3<f64>| {
        let body = Matrix3::from_diagonal(&Vector3::new(inn, ij, ia));
        0.5 * om.dot(&(r * body * r.transpose() * om))
    };
    let kinetic = 0.5 * p.i1 * w1.norm_squared()
        + rot(&r2, p.ia2, p.in2, p.ij2, &w2)
        + rot(&r3, p.ia3, p.in3, p.ij3, &w3)
        + 0.5 * p.m2 * v2.norm_squared()
        + 0.5 * p.m3 * v3.norm_squared()
        + 0.5 * mp * vp.norm_squared();
    let potential = p.g0 * (p.m2 * com2.z + p.m3 * com3.z + mp * wrist.z);
    (kinetic, potential)
}

fn e(i: usize) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    v[i] = 1.0;
    v
}

/// M_ij = ∂²T/∂θ̇i∂θ̇j. T is exactly quadratic in θ̇, so a wide central stencil has no
/// truncation error and little rounding error.
fn mass_fd(p: &ArmParams, mp: f64, th: &Vector3<f64>, w: &Vector3<f64>) -> Matrix3<f64> {
    let h = 0.5;
    let t = |v: Vector3<f64>| energies(p, mp, th, &v).0;
    Matrix3::from_fn(|i, j| {
        let (a, b) = (e(i) * h, e(j) * h);
        (t(w + a + b) - t(w + a - b) - t(w - a + b) + t(w - a - b)) / (4.0 * h * h)
    })
}

/// ∂T/∂θ̇ (exact for a quadratic, as above).
fn momentum(p: &ArmParams, mp: f64, th: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    let h = 0.5;
    Vector3::from_fn(|i, _| {
        (energies(p, mp, th, &(w + e(i) * h)).0 - energies(p, mp, th, &(w - e(i) * h)).0)
            / (2.0 * h)
    })
}

/// ∂T/∂θ and ∂V/∂θ by central differences.
fn position_gradients(
    p: &ArmParams,
    mp: f64,
    th: &Vector3<f64>,
    w: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let h = 1e-5;
    let mut dt = Vector3::zeros();
    let mut dv = Vector3::zeros();
    for i in 0..3 {
        let (tp, vp) = energies(p, mp, &(th + e(i) * h), w);
        let (tm, vm) = energies(p, mp, &(th - e(i) * h), w);
        dt[i] = (tp - tm) / (2.0 * h);
        dv[i] = (vp - vm) / (2.0 * h);
    }
    (dt, dv)
}

const PI: f64 = std::f64::consts::PI;

#[test]
fn mass_matrix_equals_hessian_of_kinetic_energy() {
    let p = ArmParams::default();
    let mut rng = Rng(0x2718_2818_2845_9045);
    for _ in 0..200 {
        let mp = rng.uniform(0.0, 10.0);
        let th = rng.vec3(-PI, PI);
        let w = rng.vec3(-2.0, 2.0);
        let m_fd = mass_fd(&p, mp, &th, &w);
        let m = evaluate(&p, mp, &th, &w).m;
        let err = (m - m_fd).abs().max();
        assert!(
            err <= 1e-9 * m.norm(),
            "θ = {th:?}, mp = {mp}:\nM = {m}\n∂²T/∂θ̇² = {m_fd}"
        );
    }
}

#[test]
fn gravity_equals_gradient_of_potential() {
    let p = ArmParams::default();
    let mut rng = Rng(0x3141_5926_5358_9793);
    for _ in 0..200 {
        let mp = rng.uniform(0.0, 10.0);
        let th = rng.vec3(-PI, PI);
        let (_, dv) = position_gradients(&p, mp, &th, &Vector3::zeros());
        let g = evaluate(&p, mp, &th, &Vector3::zeros()).g;
        assert!(
            (g - dv).norm() <= 1e-6 * dv.norm().max(1.0),
            "g = {g:?} vs ∂V/∂θ = {dv:?}"
        );
    }
}

#[test]
fn coriolis_equals_euler_lagrange_residual() {
    // c = d/dt(∂L/∂θ̇) − ∂L/∂θ − M θ̈ − g, with d/dt taken along θ(t) = θ + θ̇ t + ½ θ̈ t².
    let p = ArmParams::default();
    let mut rng = Rng(0x1414_2135_6237_3095);
    let dt = 1e-5;
    for _ in 0..200 {
        let mp = rng.uniform(0.0, 10.0);
        let th = rng.vec3(-PI, PI);
        let w = rng.vec3(-2.0, 2.0);
        let acc = rng.vec3(-5.0, 5.0);
        let at = |t: f64| (th + w * t + acc * (0.5 * t * t), w + acc * t);
        let (thp, wp) = at(dt);
        let (thm, wm) = at(-dt);
        let dp_dt = (momentum(&p, mp, &thp, &wp) - momentum(&p, mp, &thm, &wm)) / (2.0 * dt);
        let (dt_dth, dv_dth) = position_gradients(&p, mp, &th, &w);
        let tau = dp_dt - dt_dth + dv_dth;

        let arm = evaluate(&p, mp, &th, &w);
        let c_lagrange = tau - arm.m * acc - arm.g;
        let scale = (arm.m * acc).norm() + arm.g.norm() + 1.0;
        assert!(
            (arm.c - c_lagrange).norm() <= 1e-6 * scale,
            "θ = {th:?}, θ̇ = {w:?}, mp = {mp}: c = {:?} vs Lagrangian {c_lagrange:?}",
            arm.c
        );
    }
}
