//! Rigid-link dynamics of MODEL.md §2: T = M(θ) θ̈ + c(θ, θ̇) + g(θ).
//!
//! Upright zero (§1): θ2 is the upper arm's angle from the vertical, θ3 the forearm's angle
//! relative to the upper arm. M depends on θ2, θ3 only, and M12 = M13 = 0 because the waist
//! axis is perpendicular to the shoulder/elbow axes and the COMs lie on the link lines.
//! Everything here works on stack values: it is evaluated four times per RK4 step.

use nalgebra::{Matrix3, Vector3};

use super::params::ArmParams;

/// M(θ), c(θ, θ̇) and g(θ) evaluated together (one set of trig calls).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmDynamics {
    /// M: link-side inertia matrix, kg m².
    pub m: Matrix3<f64>,
    /// c: Coriolis and centrifugal torque, N m.
    pub c: Vector3<f64>,
    /// g: gravity torque, N m (the torque the actuators must supply to hold the arm).
    pub g: Vector3<f64>,
}

/// The sines and cosines §2 uses (s2, c2, s23, c23, s3, c3), computed once.
#[derive(Clone, Copy, Debug)]
struct Trig {
    s2: f64,
    c2: f64,
    s23: f64,
    c23: f64,
    s3: f64,
    c3: f64,
}

impl Trig {
    fn new(theta: &Vector3<f64>) -> Self {
        let (s2, c2) = theta[1].sin_cos();
        let (s3, c3) = theta[2].sin_cos();
        // Angle addition instead of a third sin_cos: same accuracy (a few ulp), ~15% faster
        // derivatives.
        let s23 = s2 * c3 + c2 * s3;
        let c23 = c2 * c3 - s2 * s3;
        Self {
            s2,
            c2,
            s23,
            c23,
            s3,
            c3,
        }
    }
}

/// Pose-independent lumped constants of §2: A2, A3, a, b.
#[derive(Clone, Copy, Debug)]
struct Lumped {
    /// A2 = In2 − Ia2 + m2 lc2².
    a2: f64,
    /// A3 = In3 − Ia3.
    a3: f64,
    /// a = m2 lc2 + (m3 + mp) l2: mass moment about the shoulder of link 2 plus the forearm
    /// and payload masses taken at the elbow (the part of gravity that depends on θ2 alone).
    a: f64,
    /// b = m3 lc3 + mp l3: mass moment of the forearm and payload about the elbow.
    b: f64,
}

impl Lumped {
    fn new(p: &ArmParams, mp: f64) -> Self {
        Self {
            a2: p.in2 - p.ia2 + p.m2 * p.lc2 * p.lc2,
            a3: p.in3 - p.ia3,
            a: p.m2 * p.lc2 + (p.m3 + mp) * p.l2,
            b: p.m3 * p.lc3 + mp * p.l3,
        }
    }
}

/// M(θ) and the three independent partials of M that c and C need:
/// d2 = ∂M11/∂θ2, d3 = ∂M11/∂θ3 and hh = l2 b sin θ3 (∂M22/∂θ3 = −2 hh, ∂M23/∂θ3 = −hh).
fn mass_and_partials(
    p: &ArmParams,
    mp: f64,
    t: &Trig,
    k: &Lumped,
) -> (Matrix3<f64>, f64, f64, f64) {
    // Horizontal distances of the forearm COM (r3) and payload (rp) from the waist axis.
    let r3 = p.l2 * t.s2 + p.lc3 * t.s23;
    let rp = p.l2 * t.s2 + p.l3 * t.s23;

    // Waist inertia: every body's inertia about the vertical, which swings with the pose.
    let m11 = p.i1
        + p.ia2 * t.c2 * t.c2
        + (p.in2 + p.m2 * p.lc2 * p.lc2) * t.s2 * t.s2
        + p.ia3 * t.c23 * t.c23
        + p.in3 * t.s23 * t.s23
        + p.m3 * r3 * r3
        + mp * rp * rp;
    let m22 = p.ij2
        + p.ij3
        + p.m2 * p.lc2 * p.lc2
        + p.m3 * (p.l2 * p.l2 + p.lc3 * p.lc3 + 2.0 * p.l2 * p.lc3 * t.c3)
        + mp * (p.l2 * p.l2 + p.l3 * p.l3 + 2.0 * p.l2 * p.l3 * t.c3);
    let m23 = p.ij3
        + p.m3 * (p.lc3 * p.lc3 + p.l2 * p.lc3 * t.c3)
        + mp * (p.l3 * p.l3 + p.l2 * p.l3 * t.c3);
    let m33 = p.ij3 + p.m3 * p.lc3 * p.lc3 + mp * p.l3 * p.l3;

    let m = Matrix3::new(m11, 0.0, 0.0, 0.0, m22, m23, 0.0, m23, m33);

    let d2 = 2.0 * k.a2 * t.s2 * t.c2
        + 2.0 * k.a3 * t.s23 * t.c23
        + 2.0 * p.m3 * r3 * (p.l2 * t.c2 + p.lc3 * t.c23)
        + 2.0 * mp * rp * (p.l2 * t.c2 + p.l3 * t.c23);
    let d3 =
        2.0 * k.a3 * t.s23 * t.c23 + 2.0 * p.m3 * r3 * p.lc3 * t.c23 + 2.0 * mp * rp * p.l3 * t.c23;
    let hh = p.l2 * k.b * t.s3;
    (m, d2, d3, hh)
}

/// c from the partials (§2 formula, the Christoffel sum written out).
fn coriolis_from(d2: f64, d3: f64, hh: f64, w: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        d2 * w[0] * w[1] + d3 * w[0] * w[2],
        -0.5 * d2 * w[0] * w[0] - hh * (2.0 * w[1] * w[2] + w[2] * w[2]),
        -0.5 * d3 * w[0] * w[0] + hh * w[1] * w[1],
    )
}

/// g = −g0 [0, a s2 + b s23, b s23] = ∂V/∂θ with V = g0 Σ m z: the torque that holds the pose
/// (leaning to θ2 < 0 needs g2 > 0).
fn gravity_from(p: &ArmParams, t: &Trig, k: &Lumped) -> Vector3<f64> {
    Vector3::new(0.0, -p.g0 * (k.a * t.s2 + k.b * t.s23), -p.g0 * k.b * t.s23)
}

/// M(θ), c(θ, θ̇), g(θ) in one pass: the hot path of the plant (no allocation, one trig set).
pub fn evaluate(
    p: &ArmParams,
    payload: f64,
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> ArmDynamics {
    let t = Trig::new(theta);
    let k = Lumped::new(p, payload);
    let (m, d2, d3, hh) = mass_and_partials(p, payload, &t, &k);
    ArmDynamics {
        m,
        c: coriolis_from(d2, d3, hh, omega),
        g: gravity_from(p, &t, &k),
    }
}

/// M(θ): the link-side inertia matrix, symmetric positive definite.
pub fn mass_matrix(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Matrix3<f64> {
    let t = Trig::new(theta);
    mass_and_partials(p, payload, &t, &Lumped::new(p, payload)).0
}

/// c(θ, θ̇): Coriolis and centrifugal torque.
pub fn coriolis(
    p: &ArmParams,
    payload: f64,
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> Vector3<f64> {
    let t = Trig::new(theta);
    let (_, d2, d3, hh) = mass_and_partials(p, payload, &t, &Lumped::new(p, payload));
    coriolis_from(d2, d3, hh, omega)
}

/// g(θ): gravity torque (zero at the upright zero θ = 0).
pub fn gravity(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Vector3<f64> {
    gravity_from(p, &Trig::new(theta), &Lumped::new(p, payload))
}

/// sinc x = sin x / x with sinc 0 = 1.
///
/// Below |x| = 1e-4 the Taylor series 1 − x²/6 + x⁴/120 is exact to double precision
/// (next term x⁶/5040 < 1e-27), and it avoids the 0/0 at x = 0.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 + x2 * x2 / 120.0
    } else {
        x.sin() / x
    }
}

/// Ĝ(θ) with g(θ) = Ĝ(θ) θ: the paper's factored gravity, used by the controller's nominal model.
pub fn gravity_hat(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Matrix3<f64> {
    let k = Lumped::new(p, payload);
    let s2 = sinc(theta[1]);
    let s23 = sinc(theta[1] + theta[2]);
    let g22 = -p.g0 * (k.a * s2 + k.b * s23);
    let g23 = -p.g0 * k.b * s23;
    Matrix3::new(0.0, 0.0, 0.0, 0.0, g22, g23, 0.0, g23, g23)
}

/// ∂g/∂θ: the gravity stiffness (symmetric, since g is the gradient of the potential).
pub fn gravity_jacobian(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Matrix3<f64> {
    let t = Trig::new(theta);
    let k = Lumped::new(p, payload);
    let j22 = -p.g0 * (k.a * t.c2 + k.b * t.c23);
    let j23 = -p.g0 * k.b * t.c23;
    Matrix3::new(0.0, 0.0, 0.0, 0.0, j22, j23, 0.0, j23, j23)
}

/// The Christoffel-symbol matrix C(θ, θ̇), C_kj = Σ_i Γ_kij θ̇_i with
/// Γ_kij = ½ (∂M_kj/∂θ_i + ∂M_ki/∂θ_j − ∂M_ij/∂θ_k).
///
/// This choice (among the many C with C θ̇ = c) is the one that makes Ṁ − 2C skew-symmetric,
/// which passivity-based arguments and the skew test rely on.
pub fn christoffel(
    p: &ArmParams,
    payload: f64,
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> Matrix3<f64> {
    let t = Trig::new(theta);
    let (_, d2, d3, hh) = mass_and_partials(p, payload, &t, &Lumped::new(p, payload));
    let (w1, w2, w3) = (omega[0], omega[1], omega[2]);
    // Non-zero symbols: Γ112 = Γ121 = d2/2, Γ113 = Γ131 = d3/2, Γ211 = −d2/2,
    // Γ223 = Γ232 = Γ233 = −hh, Γ311 = −d3/2, Γ322 = hh.
    Matrix3::new(
        0.5 * (d2 * w2 + d3 * w3),
        0.5 * d2 * w1,
        0.5 * d3 * w1,
        -0.5 * d2 * w1,
        -hh * w3,
        -hh * (w2 + w3),
        -0.5 * d3 * w1,
        hh * w2,
        0.0,
    )
}
