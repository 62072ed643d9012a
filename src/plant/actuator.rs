//! Electrohydraulic actuator of MODEL.md §3 (per joint; the three are identical).
//!
//! Critical-centre valve with matched symmetric orifices and zero return pressure, valve
//! dynamics neglected, so the spool follows the command instantly.

use super::params::ActuatorParams;

/// xv = Kv · sat(u, ±u_max): spool displacement, m.
///
/// The limit is the standard ±10 V command range; a NaN command stays NaN so that the
/// plant's non-finite check catches it instead of silently driving the valve to a limit.
pub fn spool_displacement(a: &ActuatorParams, u: f64) -> f64 {
    let sat = if u > a.u_max {
        a.u_max
    } else if u < -a.u_max {
        -a.u_max
    } else {
        u
    };
    a.kv * sat
}

/// sgn(xv) with sgn(0) = +1 (§3): the side of the valve that is open.
pub fn open_side(xv: f64) -> f64 {
    if xv >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Ps − sgn(xv) PL for a valve open to `side` ([`open_side`]): the pressure drop across the open
/// orifice, the square root's argument in [`flow_gain`]; at or below zero the clamp is active.
pub fn pressure_margin(ps: f64, side: f64, p_l: f64) -> f64 {
    ps - side * p_l
}

/// Kq = Cd w sqrt(max(Ps − sgn(xv) PL, 0) / ρ): flow gain, m²/s (QL = Kq xv).
///
/// The clamp stops the square root going imaginary when the load pressure reaches the supply on
/// the open side: the valve then passes no flow instead of reversing it.
pub fn flow_gain(a: &ActuatorParams, xv: f64, p_l: f64) -> f64 {
    flow_gain_from(orifice_coefficient(a), a.ps, xv, p_l)
}

/// Cd w / √ρ: the orifice's flow gain per square root of pressure drop, m²/(s √Pa).
pub fn orifice_coefficient(a: &ActuatorParams) -> f64 {
    a.cd * a.w / a.rho.sqrt()
}

/// [`flow_gain`] with the orifice coefficient Cd w / √ρ and the supply pressure given, for a
/// caller that evaluates many states of one valve.
pub fn flow_gain_from(orifice: f64, ps: f64, xv: f64, p_l: f64) -> f64 {
    orifice * pressure_margin(ps, open_side(xv), p_l).max(0.0).sqrt()
}

/// True when the square-root clamp of [`flow_gain`] is active: Ps − sgn(xv) PL ≤ 0.
pub fn pressure_saturated(a: &ActuatorParams, xv: f64, p_l: f64) -> bool {
    pressure_margin(a.ps, open_side(xv), p_l) <= 0.0
}

/// The per-joint third-order form of §3 (the paper's A_i third row, N_i, B_i, F_i, W_i):
///
/// θ⃛m = a·[θm, θ̇m, θ̈m] + n θm³ + n_mixed θm² θ̇m + b u + f T + w Ṫ.
///
/// It comes from differentiating the torque balance and substituting continuity for ṖL; Kq is
/// taken as given at the current instant (QL appears undifferentiated, so no ∂Kq/∂PL appears).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThirdOrder {
    /// Third row of A_i: coefficients of θm, θ̇m, θ̈m.
    pub a: [f64; 3],
    /// N_i: coefficient of θm³ (cubic spring through leakage).
    pub n: f64,
    /// Coefficient of θm² θ̇m (the derivative of the cubic spring).
    pub n_mixed: f64,
    /// B_i: coefficient of u, including Kq Kv.
    pub b: f64,
    /// F_i: coefficient of the link torque T (T enters the motor as ng T).
    pub f: f64,
    /// W_i: coefficient of Ṫ.
    pub w: f64,
}

/// Coefficients of [`ThirdOrder`] for flow gain `kq` and motor-side inertia `jm`.
///
/// `jm` is explicit because the IJC baseline (§7.4) replaces Jm by Jm + ng² M_ii.
pub fn third_order(a: &ActuatorParams, kq: f64, jm: f64) -> ThirdOrder {
    let h = a.four_beta_over_vt(); // 4βe/Vt
    let hk = h * a.kt; // 4βe Kt / Vt: the leakage's pressure-decay rate
    ThirdOrder {
        a: [
            -hk * a.g_spring / jm,
            -(hk * a.bm / jm + a.g_spring / jm + h * a.dm * a.dm / jm),
            -(hk + a.bm / jm),
        ],
        n: -hk * a.gn / jm,
        n_mixed: -3.0 * a.gn / jm,
        b: h * a.dm * kq * a.kv / jm,
        f: -hk * a.ng / jm,
        w: -a.ng / jm,
    }
}
