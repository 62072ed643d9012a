//! [`Plant`]: the state, the held input and one co-simulation step.

use core::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::actuator::{pressure_saturated, spool_displacement};
use super::dynamics::{equilibrium, link_torque, motor_acceleration, Dynamics};
use super::integrator::integrate_from;
use super::params::{JointLimits, PlantParams};
use super::state::PlantState;

/// More sub-steps than this in one call is treated as a caller error rather than a long hang
/// (1e9 RK4 steps would take minutes; a 1e-4 s step at a 1e-4 s max_step needs one).
const MAX_SUBSTEPS: f64 = 1e9;

/// What one [`Plant::step`] observed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepReport {
    /// Per joint, at the end of the step: the valve's square-root clamp is active
    /// (Ps − sgn(xv) PL ≤ 0, the load pressure has reached the supply on the open side).
    pub pressure_saturated: [bool; 3],
    /// Number of RK4 sub-steps taken.
    pub substeps: usize,
}

/// Why a step was refused or failed. The plant's state is unchanged in every case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantError {
    /// h is negative or non-finite, max_step is not positive and finite, or h / max_step is
    /// absurdly large.
    InvalidStep {
        /// The requested communication step.
        h: f64,
        /// The requested maximum sub-step.
        max_step: f64,
    },
    /// The integration produced a non-finite state (NaN input, a failed solve, a blow-up).
    NonFinite,
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::InvalidStep { h, max_step } => {
                write!(f, "invalid plant step: h = {h}, max_step = {max_step}")
            }
            PlantError::NonFinite => write!(f, "plant state became non-finite"),
        }
    }
}

impl std::error::Error for PlantError {}

/// The integrated plant with its input held between steps (zero-order hold).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// Physical parameters.
    pub params: PlantParams,
    /// Current state.
    pub state: PlantState,
    /// Valve commands u, V, held over each step.
    #[serde(with = "super::state::vec3")]
    pub u: Vector3<f64>,
}

impl Plant {
    /// A plant in the given state with zero command.
    pub fn new(params: PlantParams, state: PlantState) -> Self {
        Self {
            params,
            state,
            u: Vector3::zeros(),
        }
    }

    /// A plant at rest at link angles θ0 (§4 initial state), zero command.
    pub fn at_rest(params: PlantParams, theta0: &Vector3<f64>) -> Self {
        Self::new(params, equilibrium(&params, theta0))
    }

    /// Advance by `h` seconds with `self.u` held, in equal RK4 sub-steps no longer than
    /// `max_step` (up to a relative 1e-9). h = 0 is a no-op that still reports.
    ///
    /// On error the state is left as it was, so a caller can retry or stop cleanly.
    pub fn step(&mut self, h: f64, max_step: f64) -> Result<StepReport, PlantError> {
        self.step_knowing(h, max_step, None)
    }

    /// [`Plant::step`] when θ̈m at the current state is already known (an FMU holds it as an
    /// output): the first RK4 slope then needs no arm evaluation. The result is the same bits.
    pub fn step_knowing(
        &mut self,
        h: f64,
        max_step: f64,
        alpha_m: Option<Vector3<f64>>,
    ) -> Result<StepReport, PlantError> {
        let (next, report) = self.advance(&Dynamics::new(&self.params), h, max_step, alpha_m)?;
        self.state = next;
        Ok(report)
    }

    /// [`Plant::step_knowing`], also returning θ̈m and the link torque T at the new state (what
    /// an FMU holds as outputs), from the same prepared [`Dynamics`]. Outputs that are not
    /// finite (a state can stay finite while θ̈m overflows) fail the step like a non-finite
    /// state: the plant is then left as it was.
    pub fn step_with_outputs(
        &mut self,
        h: f64,
        max_step: f64,
        alpha_m: Option<Vector3<f64>>,
    ) -> Result<(StepReport, Vector3<f64>, Vector3<f64>), PlantError> {
        let dynamics = Dynamics::new(&self.params);
        let (next, report) = self.advance(&dynamics, h, max_step, alpha_m)?;
        // Committed before the outputs are computed from `next` and taken back if they fail: the
        // stores then drain while the arm is evaluated, and a caller reading the new state at
        // once (an FMU publishing its outputs) does not wait on them.
        let before = core::mem::replace(&mut self.state, next);
        let (alpha_m, tau) = dynamics.motor_acceleration_and_link_torque(&next);
        if !alpha_m.iter().chain(tau.iter()).all(|v| v.is_finite()) {
            self.state = before;
            return Err(PlantError::NonFinite);
        }
        Ok((report, alpha_m, tau))
    }

    /// The step itself on the prepared right-hand side of `self.params`, without committing it:
    /// the new state and its report.
    fn advance(
        &self,
        dynamics: &Dynamics,
        h: f64,
        max_step: f64,
        alpha_m: Option<Vector3<f64>>,
    ) -> Result<(PlantState, StepReport), PlantError> {
        let valid = h.is_finite()
            && h >= 0.0
            && max_step.is_finite()
            && max_step > 0.0
            && (h <= max_step || h / max_step <= MAX_SUBSTEPS);
        if !valid {
            return Err(PlantError::InvalidStep { h, max_step });
        }
        let (next, substeps) = if h == 0.0 {
            (self.state, 0)
        } else {
            let u = self.u;
            let f = |v: &nalgebra::SVector<f64, 9>| {
                dynamics
                    .derivatives(&PlantState::from_vector(v), &u)
                    .to_vector()
            };
            let first_slope = alpha_m.map(|alpha_m| {
                PlantState {
                    theta_m: self.state.omega_m,
                    omega_m: alpha_m,
                    p_l: dynamics.pressure_rate(&self.state, &u),
                }
                .to_vector()
            });
            let (v, n) = integrate_from(f, &self.state.to_vector(), first_slope, h, max_step);
            (PlantState::from_vector(&v), n)
        };
        if !next.is_finite() {
            return Err(PlantError::NonFinite);
        }
        let report = StepReport {
            pressure_saturated: self.pressure_saturated_at(&next),
            substeps,
        };
        Ok((next, report))
    }

    /// Per joint: the valve's square-root clamp is active at the current state and command.
    pub fn pressure_saturated(&self) -> [bool; 3] {
        self.pressure_saturated_at(&self.state)
    }

    /// [`Plant::pressure_saturated`] at `state` with the held command (a step reports it for
    /// the state it is about to commit).
    fn pressure_saturated_at(&self, state: &PlantState) -> [bool; 3] {
        let a = &self.params.actuator;
        core::array::from_fn(|i| {
            pressure_saturated(a, spool_displacement(a, self.u[i]), state.p_l[i])
        })
    }

    /// θ̈m: motor accelerations (an algebraic function of the state).
    pub fn alpha_m(&self) -> Vector3<f64> {
        motor_acceleration(&self.params, &self.state)
    }

    /// θ = ng θm: link angles, rad.
    pub fn theta(&self) -> Vector3<f64> {
        self.state.link_angles(self.params.actuator.ng)
    }

    /// θ̇ = ng ωm: link speeds, rad/s.
    pub fn omega(&self) -> Vector3<f64> {
        self.state.link_velocities(self.params.actuator.ng)
    }

    /// τ = T = M θ̈ + c + g: link-side joint torques, N m.
    pub fn tau(&self) -> Vector3<f64> {
        link_torque(&self.params, &self.state)
    }

    /// Per joint: link angle or speed outside `limits` (Table 1 by default).
    pub fn excursion(&self, limits: &JointLimits) -> [bool; 3] {
        limits.excursion(&self.theta(), &self.omega())
    }
}
