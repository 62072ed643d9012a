//! Rigid-link dynamics of MODEL.md §2: T = M(θ) θ̈ + c(θ, θ̇) + g(θ).
//!
//! Upright zero (§1): θ2 is the upper arm's angle from the vertical, θ3 the forearm's angle
//! relative to the upper arm. M depends on θ2, θ3 only, and M12 = M13 = 0 because the waist
//! axis is perpendicular to the shoulder/elbow axes and the COMs lie on the link lines.
//! Everything here works on stack values: it is evaluated four times per RK4 step.

use nalgebra::{Matrix3, Vector3};

use super::params::ArmParams;

mod partials;
pub use partials::InverseDynamicsPartials;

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

/// The sines and cosines of the link angles θ2 and θ3, the pose's only trigonometry, with the
/// angles they are of: a pose nearby is evaluated from them by angle addition ([`PoseTrig::near`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseTrig {
    theta2: f64,
    theta3: f64,
    s2: f64,
    c2: f64,
    s3: f64,
    c3: f64,
}

/// Largest |δ| that [`PoseTrig::near`] takes by angle addition (its series is then exact to
/// below an ulp); farther poses get their own sin and cos.
const NEAR: f64 = 1.0 / 64.0;

impl PoseTrig {
    /// sin and cos of θ2 and θ3 (link angles).
    pub fn of(theta: &Vector3<f64>) -> Self {
        // The libm crate's sincos (musl's algorithms in Rust, < 1 ulp) rather than the host's
        // libm: the plant's arithmetic then does not depend on the host's libm or on which
        // sincos build it picks for the CPU. Both angles in one pass, bit for bit libm's.
        let [j2, j3] = super::trig::sincos_pair(theta[1], theta[2]);
        Self::at(theta, j2, j3)
    }

    fn at(theta: &Vector3<f64>, (s2, c2): (f64, f64), (s3, c3): (f64, f64)) -> Self {
        Self {
            theta2: theta[1],
            theta3: theta[2],
            s2,
            c2,
            s3,
            c3,
        }
    }

    /// [sin θ2, cos θ2, sin θ3, cos θ3].
    pub fn sin_cos(&self) -> [f64; 4] {
        [self.s2, self.c2, self.s3, self.c3]
    }

    /// Whether these are the sines and cosines of exactly these link angles.
    pub fn is_of(&self, theta: &Vector3<f64>) -> bool {
        self.theta2 == theta[1] && self.theta3 == theta[2]
    }

    /// sin and cos at link angles θ near these: sin(a + δ) = sin a cos δ + cos a sin δ (and cos
    /// likewise) with cos δ and sin δ from their series, for |δ| ≤ 1/64; the RK4 stages of a
    /// sub-step lie a few 1e-4 rad from its start. Within a few ulp of [`PoseTrig::of`], at a
    /// fraction of its cost; an angle farther away gets its own sin and cos.
    #[inline(always)]
    pub fn near(&self, theta: &Vector3<f64>) -> Self {
        let joint2 = shifted(self.s2, self.c2, theta[1] - self.theta2)
            .unwrap_or_else(|| libm::sincos(theta[1]));
        let joint3 = shifted(self.s3, self.c3, theta[2] - self.theta3)
            .unwrap_or_else(|| libm::sincos(theta[2]));
        Self::at(theta, joint2, joint3)
    }
}

/// (sin(a + δ), cos(a + δ)) from (sin a, cos a) for |δ| ≤ [`NEAR`] (None beyond it, or NaN): the
/// series to δ⁶ leave a remainder below δ⁸/8! < 1e-19.
#[inline]
fn shifted(s: f64, c: f64, delta: f64) -> Option<(f64, f64)> {
    // One compare: a NaN δ is not within NEAR either, and gets None.
    if delta.abs() <= NEAR {
        let d2 = delta * delta;
        let cos_d = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)));
        let sin_d = delta * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))));
        Some((s * cos_d + c * sin_d, c * cos_d - s * sin_d))
    } else {
        None
    }
}

/// The sines and cosines §2 uses (s2, c2, s23, c23, s3, c3), computed once per evaluation.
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
        Self::from_pose(&PoseTrig::of(theta))
    }

    fn from_pose(p: &PoseTrig) -> Self {
        let (s2, c2, s3, c3) = (p.s2, p.c2, p.s3, p.c3);
        // Angle addition instead of a third sin_cos: same accuracy (a few ulp), and cheaper.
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

/// The pose-independent constants of §2 for one parameter set and payload: M, c and g are
/// these times products of the pose's sines and cosines.
///
/// With r3 = l2 s2 + lc3 s23 and rp = l2 s2 + l3 s23 (the horizontal distances of the forearm
/// COM and the payload from the waist axis), m3 r3² + mp rp² expands into K2 s2² + K23 s23² +
/// 2 l2 b s2 s23 with the constants below. Computing them once per step rather than per
/// right-hand-side evaluation takes most of the arithmetic off the plant's hot path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmCoefficients {
    /// I1: the waist inertia that does not swing with the pose.
    i1: f64,
    /// Ia2: link 2's inertia along its line (its waist share goes as c2²).
    ia2: f64,
    /// Ia3: link 3's inertia along its line (its waist share goes as c23²).
    ia3: f64,
    /// K2 = In2 + m2 lc2² + (m3 + mp) l2²: the waist inertia that goes as s2².
    k2: f64,
    /// K23 = In3 + m3 lc3² + mp l3²: the waist inertia that goes as s23².
    k23: f64,
    /// l2 b with b = m3 lc3 + mp l3 (forearm and payload mass moment about the elbow): the
    /// shoulder–elbow coupling, 2 l2 b s2 s23 in M11 and l2 b c3 in M22 and M23.
    l2b: f64,
    /// M22 at c3 = 0: Ij2 + Ij3 + m2 lc2² + (m3 + mp) l2² + m3 lc3² + mp l3².
    m22_0: f64,
    /// M33 = Ij3 + m3 lc3² + mp l3² (pose-independent; also M23 at c3 = 0).
    m33: f64,
    /// g0 a with a = m2 lc2 + (m3 + mp) l2: the gravity moment that depends on θ2 alone.
    g0a: f64,
    /// g0 b: the gravity moment of the forearm and payload about the elbow.
    g0b: f64,
}

impl ArmCoefficients {
    /// g0 (|a| + 2 |b|): a bound on the row sums of ∂g/∂θ (§2), the gravity torque per radian.
    pub fn gravity_stiffness_bound(&self) -> f64 {
        self.g0a.abs() + 2.0 * self.g0b.abs()
    }

    /// The constants for `p` carrying `payload` (kg) at the wrist.
    pub fn new(p: &ArmParams, payload: f64) -> Self {
        let mp = payload;
        let b = p.m3 * p.lc3 + mp * p.l3;
        let m33 = p.ij3 + p.m3 * p.lc3 * p.lc3 + mp * p.l3 * p.l3;
        // m2 lc2² + (m3 + mp) l2²: shared by the waist (K2) and the shoulder (M22).
        let shoulder = p.m2 * p.lc2 * p.lc2 + (p.m3 + mp) * p.l2 * p.l2;
        Self {
            i1: p.i1,
            ia2: p.ia2,
            ia3: p.ia3,
            k2: p.in2 + shoulder,
            k23: p.in3 + p.m3 * p.lc3 * p.lc3 + mp * p.l3 * p.l3,
            l2b: p.l2 * b,
            m22_0: p.ij2 + shoulder + m33,
            m33,
            g0a: p.g0 * (p.m2 * p.lc2 + (p.m3 + mp) * p.l2),
            g0b: p.g0 * b,
        }
    }

    /// M(θ) and the three independent partials of M that c and C need:
    /// d2 = ∂M11/∂θ2, d3 = ∂M11/∂θ3 and hh = l2 b sin θ3 (∂M22/∂θ3 = −2 hh, ∂M23/∂θ3 = −hh).
    fn mass_and_partials(&self, t: &Trig) -> (Matrix3<f64>, f64, f64, f64) {
        let k = self;
        // Waist inertia: every body's inertia about the vertical, which swings with the pose.
        let m11 = k.i1
            + k.ia2 * t.c2 * t.c2
            + k.k2 * t.s2 * t.s2
            + k.ia3 * t.c23 * t.c23
            + k.k23 * t.s23 * t.s23
            + 2.0 * k.l2b * t.s2 * t.s23;
        let m23 = k.m33 + k.l2b * t.c3;
        let m22 = k.m22_0 + 2.0 * k.l2b * t.c3;
        let m = Matrix3::new(m11, 0.0, 0.0, 0.0, m22, m23, 0.0, m23, k.m33);

        // ∂/∂θ of s² is 2 s c and of c² is −2 s c; ∂(s2 s23)/∂θ2 = c2 s23 + s2 c23.
        // The forearm's swing term depends on θ2 + θ3, so it is in both partials.
        let forearm = 2.0 * (k.k23 - k.ia3) * t.s23 * t.c23;
        let d3 = forearm + 2.0 * k.l2b * t.s2 * t.c23;
        let d2 = 2.0 * (k.k2 - k.ia2) * t.s2 * t.c2
            + forearm
            + 2.0 * k.l2b * (t.c2 * t.s23 + t.s2 * t.c23);
        (m, d2, d3, k.l2b * t.s3)
    }

    /// g = −[0, g0 (a s2 + b s23), g0 b s23] = ∂V/∂θ with V = g0 Σ m z: the torque that holds
    /// the pose (leaning to θ2 < 0 needs g2 > 0).
    fn gravity_from(&self, t: &Trig) -> Vector3<f64> {
        Vector3::new(
            0.0,
            -(self.g0a * t.s2 + self.g0b * t.s23),
            -self.g0b * t.s23,
        )
    }

    /// M(θ), c(θ, θ̇), g(θ) in one pass: the hot path of the plant (no allocation, one trig set).
    pub fn evaluate(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> ArmDynamics {
        self.evaluate_at(&PoseTrig::of(theta), omega)
    }

    /// [`ArmCoefficients::evaluate`] with the pose's sines and cosines given.
    pub fn evaluate_at(&self, pose: &PoseTrig, omega: &Vector3<f64>) -> ArmDynamics {
        let t = Trig::from_pose(pose);
        let (m, d2, d3, hh) = self.mass_and_partials(&t);
        ArmDynamics {
            m,
            c: coriolis_from(d2, d3, hh, omega),
            g: self.gravity_from(&t),
        }
    }

    /// g(θ) alone.
    pub fn gravity(&self, theta: &Vector3<f64>) -> Vector3<f64> {
        self.gravity_from(&Trig::new(theta))
    }
}

/// c from the partials (§2 formula, the Christoffel sum written out).
fn coriolis_from(d2: f64, d3: f64, hh: f64, w: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        d2 * w[0] * w[1] + d3 * w[0] * w[2],
        -0.5 * d2 * w[0] * w[0] - hh * (2.0 * w[1] * w[2] + w[2] * w[2]),
        -0.5 * d3 * w[0] * w[0] + hh * w[1] * w[1],
    )
}

/// M(θ), c(θ, θ̇), g(θ) in one pass (see [`ArmCoefficients::evaluate`] to reuse the constants).
pub fn evaluate(
    p: &ArmParams,
    payload: f64,
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> ArmDynamics {
    ArmCoefficients::new(p, payload).evaluate(theta, omega)
}

/// M(θ): the link-side inertia matrix, symmetric positive definite.
pub fn mass_matrix(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Matrix3<f64> {
    ArmCoefficients::new(p, payload)
        .mass_and_partials(&Trig::new(theta))
        .0
}

/// c(θ, θ̇): Coriolis and centrifugal torque.
pub fn coriolis(
    p: &ArmParams,
    payload: f64,
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> Vector3<f64> {
    let (_, d2, d3, hh) = ArmCoefficients::new(p, payload).mass_and_partials(&Trig::new(theta));
    coriolis_from(d2, d3, hh, omega)
}

/// g(θ): gravity torque (zero at the upright zero θ = 0).
pub fn gravity(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Vector3<f64> {
    ArmCoefficients::new(p, payload).gravity(theta)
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
    let k = ArmCoefficients::new(p, payload);
    let s2 = sinc(theta[1]);
    let s23 = sinc(theta[1] + theta[2]);
    let g22 = -(k.g0a * s2 + k.g0b * s23);
    let g23 = -k.g0b * s23;
    Matrix3::new(0.0, 0.0, 0.0, 0.0, g22, g23, 0.0, g23, g23)
}

/// ∂g/∂θ: the gravity stiffness (symmetric, since g is the gradient of the potential).
pub fn gravity_jacobian(p: &ArmParams, payload: f64, theta: &Vector3<f64>) -> Matrix3<f64> {
    ArmCoefficients::new(p, payload).gravity_jacobian_from(&Trig::new(theta))
}

impl ArmCoefficients {
    /// ∂g/∂θ from the pose's sines and cosines.
    fn gravity_jacobian_from(&self, t: &Trig) -> Matrix3<f64> {
        let j22 = -(self.g0a * t.c2 + self.g0b * t.c23);
        let j23 = -self.g0b * t.c23;
        Matrix3::new(0.0, 0.0, 0.0, 0.0, j22, j23, 0.0, j23, j23)
    }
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
    let (_, d2, d3, hh) = ArmCoefficients::new(p, payload).mass_and_partials(&Trig::new(theta));
    christoffel_from(d2, d3, hh, omega)
}

/// C(θ, θ̇) from the partials of M (d2, d3, hh as [`ArmCoefficients::mass_and_partials`] gives).
fn christoffel_from(d2: f64, d3: f64, hh: f64, omega: &Vector3<f64>) -> Matrix3<f64> {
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
