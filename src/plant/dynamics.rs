//! The integrated plant of MODEL.md §4 (link dynamics + actuators, 9 states).
//!
//! (Jm I + ng² M(θ)) θ̈m = Dm PL − Bm ωm − G θm − Gn θm³ − ng (c(θ, θ̇) + g(θ))
//! ṖL = (4βe/Vt) (Kq xv − Dm ωm − Kt PL)
//!
//! The first line is the motor torque balance with the link torque T = M θ̈ + c + g, θ̈ = ng θ̈m,
//! substituted: it needs no derivative of M and makes θ̈m an algebraic function of the state.

use nalgebra::{Matrix3, Vector3};

use super::actuator::{open_side, orifice_coefficient, pressure_margin, spool_displacement};
use super::arm::{gravity, ArmCoefficients, ArmDynamics, PoseTrig};
use super::linalg::{solve_waist_decoupled, times_waist_decoupled};
use super::load::{ExternalLoad, Reach};
use super::params::{ActuatorParams, PlantParams};
use super::state::PlantState;
use super::stiffness::Screen;

/// The three valves' spool displacements xv and open sides sgn(xv) ([`open_side`]) for a held
/// command: what the pressure rate needs of u, computed once per step rather than per stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Valves {
    pub xv: Vector3<f64>,
    pub side: Vector3<f64>,
}

/// The right-hand side of one parameter set, with what does not depend on the state (the arm's
/// coefficients, 4βe/Vt, Cd w / √ρ) computed once: build it once per step, evaluate it per RK4 stage.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics {
    arm: ArmCoefficients,
    actuator: ActuatorParams,
    /// 4βe/Vt: the hydraulic stiffness of the trapped oil per unit flow, Pa/m³.
    four_beta_over_vt: f64,
    /// Cd w / √ρ: the valve's flow gain per square root of pressure drop.
    orifice: f64,
    /// The stiffness screen's constants ([`Dynamics::surely_within`]).
    screen: Screen,
    /// l2, l3: where an external force at the wrist acts.
    reach: Reach,
}

impl Dynamics {
    pub fn new(p: &PlantParams) -> Self {
        let arm = ArmCoefficients::new(&p.arm, p.payload);
        let four_beta_over_vt = p.actuator.four_beta_over_vt();
        let orifice = orifice_coefficient(&p.actuator);
        Self {
            arm,
            actuator: p.actuator,
            four_beta_over_vt,
            orifice,
            screen: Screen::new(&p.actuator, four_beta_over_vt, orifice, &arm),
            reach: Reach::of(&p.arm),
        }
    }

    /// The stiffness screen's constants.
    pub(crate) fn screen(&self) -> &Screen {
        &self.screen
    }

    /// The actuator parameters of this right-hand side.
    pub(crate) fn actuator(&self) -> &ActuatorParams {
        &self.actuator
    }

    /// 4βe/Vt.
    pub(crate) fn four_beta_over_vt(&self) -> f64 {
        self.four_beta_over_vt
    }

    /// Cd w / √ρ.
    pub(crate) fn orifice(&self) -> f64 {
        self.orifice
    }

    /// The arm's pose-independent coefficients.
    pub(crate) fn arm_coefficients(&self) -> &ArmCoefficients {
        &self.arm
    }

    /// θ̈m together with the arm terms it was computed from.
    fn acceleration_and_arm(&self, x: &PlantState) -> (Vector3<f64>, ArmDynamics) {
        self.acceleration_and_arm_at(x, &self.pose(x), None)
    }

    /// The link angles' sines and cosines at `x` (for [`Dynamics::derivatives_near`]).
    pub fn pose(&self, x: &PlantState) -> PoseTrig {
        PoseTrig::of(&(x.theta_m * self.actuator.ng))
    }

    /// θ̈m and M, c, g at `x` with the pose's sines and cosines given, under `load` (`None`: no
    /// load, decided once per step so a stage pays one test).
    #[inline(always)]
    fn acceleration_and_arm_at(
        &self,
        x: &PlantState,
        pose: &PoseTrig,
        load: Option<&ExternalLoad>,
    ) -> (Vector3<f64>, ArmDynamics) {
        let a = &self.actuator;
        let ng = a.ng;
        let arm = self.arm.evaluate_at(pose, &(x.omega_m * ng));
        let lhs = reflected_inertia(&arm.m, ng, a.jm);
        let cube = x.theta_m.map(|t| t * t * t);
        let mut rhs = x.p_l * a.dm
            - x.omega_m * a.bm
            - x.theta_m * a.g_spring
            - cube * a.gn
            - (arm.c + arm.g) * ng;
        // Without a load, the unloaded plant's bits (nothing is added).
        if let Some(load) = load {
            rhs += self.external_torque(load, x, pose) * ng;
        }
        (solve_waist_decoupled(&lhs, &rhs), arm)
    }

    /// T_ext at `x`: out of line, so the unloaded right-hand side stays as small as it was.
    #[cold]
    #[inline(never)]
    fn external_torque(
        &self,
        load: &ExternalLoad,
        x: &PlantState,
        pose: &PoseTrig,
    ) -> Vector3<f64> {
        load.joint_torque(&self.reach, x.theta_m[0] * self.actuator.ng, pose)
    }

    /// θ̈m: motor accelerations. No dependence on u: the valve changes ṖL, not θ̈m.
    pub fn motor_acceleration(&self, x: &PlantState) -> Vector3<f64> {
        self.acceleration_and_arm(x).0
    }

    /// θ̈m and the link torque T = M θ̈ + c + g (θ̈ = ng θ̈m) from one evaluation of the arm.
    pub fn motor_acceleration_and_link_torque(
        &self,
        x: &PlantState,
    ) -> (Vector3<f64>, Vector3<f64>) {
        self.acceleration_and_link_torque_at(x, &self.pose(x), None)
    }

    /// θ̈m and the link torque the actuators deliver, T = M θ̈ + c + g − T_ext, under `load`.
    pub fn motor_acceleration_and_link_torque_under(
        &self,
        x: &PlantState,
        load: &ExternalLoad,
    ) -> (Vector3<f64>, Vector3<f64>) {
        self.acceleration_and_link_torque_at(x, &self.pose(x), load.active())
    }

    /// θ̈m and T at `x` with the pose's sines and cosines given.
    #[inline(always)]
    fn acceleration_and_link_torque_at(
        &self,
        x: &PlantState,
        pose: &PoseTrig,
        load: Option<&ExternalLoad>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let ng = self.actuator.ng;
        let (alpha_m, arm) = self.acceleration_and_arm_at(x, pose, load);
        // M is waist-decoupled (M12 = M13 = 0, module `arm`).
        let tau = times_waist_decoupled(&arm.m, &(alpha_m * ng)) + arm.c + arm.g;
        match load {
            None => (alpha_m, tau),
            Some(load) => (alpha_m, tau - self.external_torque(load, x, pose)),
        }
    }

    /// ṖL = (4βe/Vt)(Kq xv − Dm ωm − Kt PL) for the command `u` (V).
    pub fn pressure_rate(&self, x: &PlantState, u: &Vector3<f64>) -> Vector3<f64> {
        self.pressure_rate_at(x, &self.valves(u))
    }

    /// The valves' openings for the command `u`: constant over a step (zero-order hold).
    pub fn valves(&self, u: &Vector3<f64>) -> Valves {
        let a = &self.actuator;
        let xv = u.map(|u| spool_displacement(a, u));
        Valves {
            xv,
            side: xv.map(open_side),
        }
    }

    /// [`Dynamics::pressure_rate`] with the valves' openings computed once for the step (the
    /// same arithmetic: Kq = Cd w / √ρ · √max(Ps − sgn(xv) PL, 0), QL = Kq xv).
    #[inline]
    pub fn pressure_rate_at(&self, x: &PlantState, v: &Valves) -> Vector3<f64> {
        let a = &self.actuator;
        Vector3::from_fn(|i, _| {
            let kq = self.orifice * pressure_margin(a.ps, v.side[i], x.p_l[i]).max(0.0).sqrt();
            let ql = kq * v.xv[i];
            self.four_beta_over_vt * (ql - a.dm * x.omega_m[i] - a.kt * x.p_l[i])
        })
    }

    /// Time derivative of the state: (θ̇m, θ̈m, ṖL) in a [`PlantState`].
    ///
    /// If the inertia solve fails the θ̈m entries are non-finite; callers detect that with
    /// `is_finite`.
    pub fn derivatives(&self, x: &PlantState, u: &Vector3<f64>) -> PlantState {
        PlantState {
            theta_m: x.omega_m,
            omega_m: self.motor_acceleration(x),
            p_l: self.pressure_rate(x, u),
        }
    }

    /// [`Dynamics::derivatives`] at a state `x` near the pose `base` (an RK4 stage near its
    /// sub-step's start): the link angles' sines and cosines by angle addition from `base`
    /// ([`PoseTrig::near`]), equal to a direct evaluation to a few ulp.
    #[inline(always)]
    pub fn derivatives_near(
        &self,
        x: &PlantState,
        valves: &Valves,
        load: Option<&ExternalLoad>,
        base: &PoseTrig,
    ) -> PlantState {
        let pose = base.near(&(x.theta_m * self.actuator.ng));
        PlantState {
            theta_m: x.omega_m,
            omega_m: self.acceleration_and_arm_at(x, &pose, load).0,
            p_l: self.pressure_rate_at(x, valves),
        }
    }

    /// The time derivative, the link torque T and the link angles' sines and cosines at `x`,
    /// from one evaluation of the arm: what the integrator gets at each new state, what the
    /// plant reports there, and the next step's base for [`Dynamics::derivatives_near`].
    #[inline(always)]
    pub fn derivatives_link_torque_and_pose(
        &self,
        x: &PlantState,
        valves: &Valves,
        load: Option<&ExternalLoad>,
    ) -> (PlantState, Vector3<f64>, PoseTrig) {
        let pose = self.pose(x);
        let (alpha_m, tau) = self.acceleration_and_link_torque_at(x, &pose, load);
        (
            PlantState {
                theta_m: x.omega_m,
                omega_m: alpha_m,
                p_l: self.pressure_rate_at(x, valves),
            },
            tau,
            pose,
        )
    }
}

/// Jm I + ng² M: the motor sees the link inertia divided by the gear ratio squared.
///
/// Built entry by entry so that M's structural zeros (M12 = M13 = 0) stay exact zeros for any
/// parameter values: scaling the whole matrix would turn them into 0 · ∞ = NaN when ng² overflows,
/// and the waist-decoupled solve relies on them. The other entries are the same bits as
/// `M * ng² + Jm I`.
fn reflected_inertia(m: &Matrix3<f64>, ng: f64, jm: f64) -> Matrix3<f64> {
    let ng2 = ng * ng;
    let (m11, m22, m23, m33) = (m[(0, 0)], m[(1, 1)], m[(1, 2)], m[(2, 2)]);
    Matrix3::new(
        m11 * ng2 + jm,
        0.0,
        0.0,
        0.0,
        m22 * ng2 + jm,
        m23 * ng2,
        0.0,
        m23 * ng2,
        m33 * ng2 + jm,
    )
}

/// θ̈m: motor accelerations (see [`Dynamics`] to evaluate many states of one parameter set).
pub fn motor_acceleration(p: &PlantParams, x: &PlantState) -> Vector3<f64> {
    Dynamics::new(p).motor_acceleration(x)
}

/// T = M θ̈ + c + g with θ̈ = ng θ̈m: the link-side joint torques the actuators deliver, N m.
pub fn link_torque(p: &PlantParams, x: &PlantState) -> Vector3<f64> {
    motor_acceleration_and_link_torque(p, x).1
}

/// θ̈m and T from one evaluation of the arm (what an FMU reports after every step).
pub fn motor_acceleration_and_link_torque(
    p: &PlantParams,
    x: &PlantState,
) -> (Vector3<f64>, Vector3<f64>) {
    Dynamics::new(p).motor_acceleration_and_link_torque(x)
}

/// ṖL = (4βe/Vt)(Kq xv − Dm ωm − Kt PL) for the command `u` (V).
pub fn pressure_rate(p: &PlantParams, x: &PlantState, u: &Vector3<f64>) -> Vector3<f64> {
    Dynamics::new(p).pressure_rate(x, u)
}

/// Time derivative of the state: (θ̇m, θ̈m, ṖL) in a [`PlantState`].
pub fn derivatives(p: &PlantParams, x: &PlantState, u: &Vector3<f64>) -> PlantState {
    Dynamics::new(p).derivatives(x, u)
}

/// §4 initial state: at rest at link angles θ0 with PL holding the arm,
/// PL = (G θm + Gn θm³ + ng g(θ0)) / Dm.
///
/// With u = 0 (closed valve) this is an equilibrium apart from the leakage Kt PL.
pub fn equilibrium(p: &PlantParams, theta0: &Vector3<f64>) -> PlantState {
    let a = &p.actuator;
    let theta_m = theta0 / a.ng;
    let g = gravity(&p.arm, p.payload, theta0);
    let p_l = Vector3::from_fn(|i, _| {
        let t = theta_m[i];
        (a.g_spring * t + a.gn * t * t * t + a.ng * g[i]) / a.dm
    });
    PlantState {
        theta_m,
        omega_m: Vector3::zeros(),
        p_l,
    }
}
