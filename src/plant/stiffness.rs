//! A bound on the fastest rate of the linearised plant, against RK4's stability limit.
//!
//! Per joint, linearised at a state with the reflected inertia bounded below by Jm, the plant is
//! x' = A x for x = (θm, ωm, PL) with
//!
//! ```text
//!     [   0        1       0    ]
//! A = [ −K/Jm   −Bm/Jm   Dm/Jm  ]      K = G + 3 Gn θm² + ng² g0 (|a| + 2|b|)
//!     [   0    −4βeDm/Vt  −λp   ]      λp = (4βe/Vt) (Kt + |∂QL/∂PL|)
//! ```
//!
//! Scaling θm by √(K/Jm) and PL by the hydraulic frequency ωh = √(4βe Dm² / (Vt Jm)) makes the
//! off-diagonal pairs equal, so every eigenvalue satisfies |λ| ≤ ωs + ωh + Bm/Jm + λp (the
//! scaled matrix's largest row sum), ωs = √(K/Jm). RK4 is stable for |h λ| ≤ 2.61 anywhere in the
//! left half-plane (its stability region reaches 2.78 on the real axis, 2.83 on the imaginary one
//! and is narrowest, 2.6157, near 122°); sub-steps with h · bound ≤ [`RK4_STABLE`] keep a mode
//! that is not yet excited from growing out of rounding unseen by the error estimate.
//!
//! The valve's square root makes |∂QL/∂PL| = Cd w |xv| / (2 √(ρ ΔP)) unbounded as the pressure
//! margin ΔP = Ps − sgn(xv) PL goes to zero; the bound takes ΔP no smaller than
//! [`MARGIN_FLOOR`] Ps and leaves the rest to the error estimate (an a-priori bound there would
//! ask for arbitrarily short sub-steps at a kink the estimate handles).
//! Coriolis and centrifugal terms (speed-dependent) are left to the estimate as well.

use core::fmt;

use nalgebra::Vector3;

use super::actuator::{open_side, pressure_margin, spool_displacement};
use super::arm::ArmCoefficients;
use super::dynamics::Dynamics;
use super::params::ActuatorParams;
use super::state::PlantState;

/// |h λ| below RK4's stability radius over the left half-plane (2.6157), with a margin.
pub const RK4_STABLE: f64 = 2.5;

/// Largest dt · (ωh + ωs) for accuracy: an undamped oscillation keeps RK4's phase error of about
/// (dt ω)⁵ / 120 per sub-step, which the error estimate sees only as one small local error
/// after another. At 0.05 that is 2.6e-9 of the mode's amplitude per sub-step. The §5 defaults
/// give dt · (ωh + ωs) = 0.040 (0 kg) to 0.042 (10 kg) at the default 1e-4 s sub-step, inside it.
pub const RK4_ACCURATE: f64 = 0.05;

/// Smallest pressure margin, as a fraction of Ps, at which the valve term is evaluated.
pub const MARGIN_FLOOR: f64 = 0.01;

/// The term of the bound that dominates it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StiffTerm {
    /// The valve's pressure pole (4βe/Vt) |∂QL/∂PL| at joint `joint` (1-based), with the
    /// pressure margin Ps − sgn(xv) PL there, Pa (negative: past the clamp).
    Valve { joint: usize, margin: f64 },
    /// The leakage pole 4βe Kt / Vt.
    Leakage,
    /// The hydraulic natural frequency √(4βe Dm² / (Vt Jm)).
    Hydraulic,
    /// The viscous pole Bm / Jm.
    Damping,
    /// The spring and gravity frequency √(K / Jm).
    Spring,
}

impl fmt::Display for StiffTerm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StiffTerm::Valve { joint, margin } => write!(
                f,
                "the valve's pressure pole of joint {joint} (load pressure {margin:.3e} Pa from the supply pressure)"
            ),
            StiffTerm::Leakage => write!(f, "the leakage pole 4 beta_e Kt / Vt"),
            StiffTerm::Hydraulic => write!(
                f,
                "the hydraulic natural frequency sqrt(4 beta_e Dm^2 / (Vt Jm))"
            ),
            StiffTerm::Damping => write!(f, "the viscous pole Bm / Jm"),
            StiffTerm::Spring => write!(f, "the spring and gravity frequency sqrt(K / Jm)"),
        }
    }
}

/// The bound's terms at one state and command, 1/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stiffness {
    pub valve: f64,
    pub leakage: f64,
    pub hydraulic: f64,
    pub damping: f64,
    pub spring: f64,
    /// The joint with the smallest pressure margin (0-based) and that margin, Pa.
    valve_joint: usize,
    margin: f64,
}

impl Stiffness {
    /// The bound on |λ|: the sum of the terms.
    pub fn rate(&self) -> f64 {
        self.valve + self.leakage + self.hydraulic + self.damping + self.spring
    }

    /// The oscillatory part of the bound, ωh + ωs (held to [`RK4_ACCURATE`]).
    pub fn oscillation(&self) -> f64 {
        self.hydraulic + self.spring
    }

    /// The largest term.
    pub fn dominant(&self) -> StiffTerm {
        let terms = [
            (
                self.valve,
                StiffTerm::Valve {
                    joint: self.valve_joint + 1,
                    margin: self.margin,
                },
            ),
            (self.leakage, StiffTerm::Leakage),
            (self.hydraulic, StiffTerm::Hydraulic),
            (self.damping, StiffTerm::Damping),
            (self.spring, StiffTerm::Spring),
        ];
        terms
            .iter()
            .fold((f64::NEG_INFINITY, terms[0].1), |best, &(v, t)| {
                // NaN counts as the largest: it is the term to name.
                if v > best.0 || v.is_nan() {
                    (if v.is_nan() { f64::INFINITY } else { v }, t)
                } else {
                    best
                }
            })
            .1
    }
}

/// The parameter-only parts of [`Dynamics::surely_within`], computed with the right-hand side
/// (the test is asked every step; its constants change only with the parameters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Screen {
    /// 1.1 (4βe/Vt) Dm² + 11 (G + ng² g0 (|a| + 2|b|)): Jm (1.1 ωh² + 11 ωs²) at θm = 0.
    oscillation: f64,
    /// 33 Gn: the θm² term of 11 K.
    oscillation_per_theta_sq: f64,
    /// RK4_ACCURATE² Jm.
    oscillation_limit: f64,
    /// Jm (4βe Kt / Vt + Bm / Jm).
    poles: f64,
    /// 1.2 Jm.
    poles_limit: f64,
    /// (4βe/Vt) Cd w/√ρ · Kv u_max: the valve pole at a unit pressure margin, times 2 √1.
    valve: f64,
    /// Ps and the smallest margin the valve term is evaluated at, MARGIN_FLOOR Ps.
    ps: f64,
    margin_floor: f64,
}

impl Screen {
    pub(crate) fn new(
        a: &ActuatorParams,
        four_beta_over_vt: f64,
        orifice: f64,
        arm: &ArmCoefficients,
    ) -> Self {
        let spring = a.g_spring + a.ng * a.ng * arm.gravity_stiffness_bound();
        Screen {
            oscillation: 1.1 * four_beta_over_vt * a.dm * a.dm + 11.0 * spring,
            oscillation_per_theta_sq: 33.0 * a.gn,
            oscillation_limit: RK4_ACCURATE * RK4_ACCURATE * a.jm,
            poles: four_beta_over_vt * a.kt * a.jm + a.bm,
            poles_limit: 1.2 * a.jm,
            valve: four_beta_over_vt * orifice * a.kv * a.u_max,
            ps: a.ps,
            margin_floor: MARGIN_FLOOR * a.ps,
        }
    }
}

impl Dynamics {
    /// Whether `n` sub-steps over `h` are certainly within [`RK4_STABLE`] and [`RK4_ACCURATE`]
    /// at `x`, without square roots or divisions (it is asked every step): a sufficient test on
    /// the same terms, with (ωh + ωs)² ≤ 1.1 ωh² + 11 ωs², the largest opening Kv u_max and the
    /// smaller pressure margin of the two valve sides. When it says no, [`Dynamics::stiffness`]
    /// decides.
    #[inline(always)]
    pub fn surely_within(&self, x: &PlantState, h: f64, n: f64) -> bool {
        let s = self.screen();
        let t = &x.theta_m;
        let theta_sq = (t[0] * t[0]).max(t[1] * t[1]).max(t[2] * t[2]);
        // (h (ωh + ωs))² ≤ h² (1.1 ωh² + 11 ωs²) ≤ (RK4_ACCURATE n)², from 2 ωh ωs ≤ 0.1 ωh² + 10 ωs²
        // (tight when the spring is the slower, as at the §5 values).
        let oscillation = h * h * (s.oscillation + s.oscillation_per_theta_sq * theta_sq)
            <= s.oscillation_limit * n * n;
        // h (4βe Kt / Vt + Bm / Jm) ≤ 1.2 n
        let poles = h * s.poles <= s.poles_limit * n;
        // h λp,valve ≤ 1.2 n, λp,valve = (4βe/Vt) Cd w/√ρ · Kv u_max / (2 √margin)
        let p = &x.p_l;
        let margin = (s.ps - p[0].abs().max(p[1].abs()).max(p[2].abs())).max(s.margin_floor);
        let valve = h * s.valve;
        let valve = valve * valve <= 5.76 * n * n * margin;
        // 0.05 + 1.2 + 1.2 ≤ RK4_STABLE
        oscillation && poles && valve
    }

    /// The bound of the module doc at state `x` with the command `u` held.
    pub fn stiffness(&self, x: &PlantState, u: &Vector3<f64>) -> Stiffness {
        let a = self.actuator();
        let inv_jm = 1.0 / a.jm;
        let four_beta_over_vt = self.four_beta_over_vt();
        // The smallest pressure margin and the largest opening over the joints.
        let (mut joint, mut margin, mut opening) = (0, f64::INFINITY, 0.0f64);
        let mut theta_sq = 0.0f64;
        for i in 0..3 {
            let xv = spool_displacement(a, u[i]);
            let m = pressure_margin(a.ps, open_side(xv), x.p_l[i]);
            if m < margin {
                (joint, margin) = (i, m);
            }
            opening = opening.max(xv.abs());
            theta_sq = theta_sq.max(x.theta_m[i] * x.theta_m[i]);
        }
        let floored = margin.max(MARGIN_FLOOR * a.ps);
        let valve = four_beta_over_vt * self.orifice() * opening / (2.0 * floored.sqrt());
        let spring_rate = a.g_spring
            + 3.0 * a.gn * theta_sq
            + a.ng * a.ng * self.arm_coefficients().gravity_stiffness_bound();
        Stiffness {
            valve,
            leakage: four_beta_over_vt * a.kt,
            hydraulic: (four_beta_over_vt * a.dm * a.dm * inv_jm).sqrt(),
            damping: a.bm * inv_jm,
            spring: (spring_rate * inv_jm).sqrt(),
            valve_joint: joint,
            margin,
        }
    }
}
