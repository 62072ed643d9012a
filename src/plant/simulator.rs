//! [`Plant`]: the state, the held input and one co-simulation step.

use core::fmt;

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::actuator::{pressure_margin, pressure_saturated, spool_displacement};
use super::arm::PoseTrig;
use super::dynamics::{equilibrium, Dynamics, Valves};
use super::integrator::{
    integrate_controlled, integrate_from, ControlFailure, ErrorControl, Slope, SlopeAtEnd,
};
use super::load::{ExternalLoad, Reach};
use super::params::{JointLimits, PlantParams};
use super::state::PlantState;
use super::stiffness::{StiffTerm, RK4_ACCURATE, RK4_STABLE};

/// The per-call work bound: at most this many RK4 sub-step attempts (four right-hand-side
/// evaluations each, accepted or rejected) per second of communication step h ...
pub const SUBSTEPS_PER_SECOND: f64 = 1e8;
/// ... but never fewer than this (a short step may need a few fine sub-steps) ...
pub const MIN_SUBSTEP_BUDGET: usize = 1_000;
/// ... and never more than this in one call, whatever h.
pub const MAX_SUBSTEP_BUDGET: usize = 1_000_000;

/// The sub-step attempts one step of length `h` may take:
/// clamp(ceil(h · [`SUBSTEPS_PER_SECOND`]), [`MIN_SUBSTEP_BUDGET`], [`MAX_SUBSTEP_BUDGET`]).
/// Sub-steps are then on average no shorter than 1e-8 s (for h ≥ 1e-5 s), and one call blocks
/// for a bounded time.
pub fn substep_budget(h: f64) -> usize {
    // ceil(n) by truncation and a compare, not libm's `ceil` (a call on the x86-64 baseline,
    // which LLVM hoists into every step): the same integer for every n.
    let n = h * SUBSTEPS_PER_SECOND;
    if n.is_nan() || n <= MIN_SUBSTEP_BUDGET as f64 {
        MIN_SUBSTEP_BUDGET
    } else if n >= MAX_SUBSTEP_BUDGET as f64 {
        MAX_SUBSTEP_BUDGET
    } else {
        // Within (1e3, 1e6): exact through u32, whose conversion is cheaper than usize's; its
        // ceiling is at most 1e6.
        let floor = n as u32;
        (floor + u32::from(f64::from(floor) != n)) as usize
    }
}

/// How a step is integrated: sub-steps no longer than `max_step`, each checked by the embedded
/// error estimate against `tolerance` (relative, with the nominal scales of
/// [`StepControl::nominal`] as the absolute floor), refined where it fails.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepControl {
    /// Longest sub-step, s.
    pub max_step: f64,
    /// Relative tolerance (fmi2SetupExperiment's, or [`StepControl::DEFAULT_TOLERANCE`]).
    pub tolerance: f64,
}

impl StepControl {
    /// The tolerance when the master gives none: the accuracy the plant promises by default.
    pub const DEFAULT_TOLERANCE: f64 = 1e-6;
    /// The tolerance holds per this much simulated time, s ([`ErrorControl::per_time_inverse`]): at the
    /// default 1e-4 s sub-step the estimate may reach 1/30 of the tolerance. Chosen, by
    /// measurement, as the strictest value at which the §5 plant under the sign law's ±10 V
    /// chatter still passes every default sub-step (the numpy cross-check stays at rounding).
    pub const PER_TIME: f64 = 0.003;
    /// The share of the tolerance one kink crossing may take ([`ErrorControl::kink_fraction`]).
    pub const KINK_FRACTION: f64 = 0.01;

    /// `max_step` with `tolerance`, or the default tolerance for `None`.
    pub fn new(max_step: f64, tolerance: Option<f64>) -> Self {
        Self {
            max_step,
            tolerance: tolerance.unwrap_or(Self::DEFAULT_TOLERANCE),
        }
    }

    /// The nominal scale of each state for `params`, the floor of the relative tolerance:
    /// 1/ng for θm and ωm (1 rad and 1 rad/s at the link), Ps for PL. A scale that is not
    /// finite (absurd parameters) is taken as the largest finite number.
    pub fn nominal(params: &PlantParams) -> [f64; 3] {
        let sane = |v: f64| {
            if v.is_finite() && v > 0.0 {
                v
            } else {
                f64::MAX
            }
        };
        let link = sane(1.0 / params.actuator.ng);
        [link, link, sane(params.actuator.ps)]
    }

    fn error_control(&self, params: &PlantParams) -> ErrorControl<9> {
        let rtol = self.tolerance;
        let [angle, speed, pressure] = Self::nominal(params);
        let mut atol = nalgebra::SVector::<f64, 9>::zeros();
        for i in 0..3 {
            atol[i] = rtol * angle;
            atol[3 + i] = rtol * speed;
            atol[6 + i] = rtol * pressure;
        }
        ErrorControl {
            rtol,
            atol,
            per_time_inverse: 1.0 / Self::PER_TIME,
            kink_fraction: Self::KINK_FRACTION,
        }
    }
}

/// One parameter set's step constants: the right-hand side ([`Dynamics`]) and the error
/// control of a [`StepControl`], built once and kept while the parameters, the sub-step limit
/// and the tolerance stay (an FMU caches one; each step would otherwise rebuild them).
#[derive(Clone, Copy, Debug)]
pub struct PreparedStep {
    /// The parameters these constants are for (checked in debug builds only: a release build
    /// keeps the struct small, as it is read every step).
    #[cfg(debug_assertions)]
    params: PlantParams,
    dynamics: Dynamics,
    control: StepControl,
    /// max_step and the tolerance are positive and finite (tested once here, not every step).
    control_valid: bool,
    error_control: ErrorControl<9>,
}

impl PreparedStep {
    pub fn new(params: &PlantParams, control: &StepControl) -> Self {
        PreparedStep {
            #[cfg(debug_assertions)]
            params: *params,
            dynamics: Dynamics::new(params),
            control: *control,
            control_valid: control.max_step.is_finite()
                && control.max_step > 0.0
                && control.tolerance.is_finite()
                && control.tolerance > 0.0,
            error_control: control.error_control(params),
        }
    }

    /// The right-hand side of these parameters.
    pub fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }

    /// Whether these constants were prepared for `params` (bit for bit: a NaN parameter, which
    /// a step then refuses, equals itself here).
    #[cfg(debug_assertions)]
    fn is_for(&self, params: &PlantParams) -> bool {
        self.params == *params
            || postcard::to_allocvec(&self.params).ok() == postcard::to_allocvec(params).ok()
    }
}

/// What one [`Plant::step`] observed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepReport {
    /// Per joint, at the end of the step: the valve's square-root clamp is active
    /// (Ps − sgn(xv) PL ≤ 0, the load pressure has reached the supply on the open side).
    pub pressure_saturated: [bool; 3],
    /// Number of accepted RK4 sub-steps.
    pub substeps: usize,
    /// Number of sub-steps the error estimate rejected (and took again, shorter).
    pub rejected: usize,
}

/// Why a step was refused or failed. The plant's state is unchanged in every case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantError {
    /// h is negative or non-finite, max_step or the tolerance is not positive and finite.
    InvalidStep {
        /// The requested communication step.
        h: f64,
        /// The requested maximum sub-step.
        max_step: f64,
    },
    /// ceil(h / max_step) sub-steps exceed the per-call work bound [`substep_budget`].
    TooManySubsteps {
        h: f64,
        max_step: f64,
        budget: usize,
    },
    /// Stability or the tolerance needs sub-steps so short that the step would exceed the
    /// per-call work bound: the sub-step length asked for, and the stiffness bound and its
    /// dominant term at the state where the step stood.
    TooMuchWork {
        h: f64,
        budget: usize,
        dt: f64,
        rate: f64,
        stiffest: StiffTerm,
    },
    /// The integration produced a non-finite state (NaN input, a failed solve, a blow-up).
    NonFinite,
}

impl PlantError {
    /// The plant declined the step for the work it would take (a shorter step or other
    /// parameters may succeed), as opposed to a caller error or a failed computation.
    pub fn is_declined(&self) -> bool {
        matches!(
            self,
            PlantError::TooManySubsteps { .. } | PlantError::TooMuchWork { .. }
        )
    }
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::InvalidStep { h, max_step } => {
                write!(f, "invalid plant step: h = {h}, max_step = {max_step}")
            }
            PlantError::TooManySubsteps {
                h,
                max_step,
                budget,
            } => write!(
                f,
                "h = {h} s would take {:e} RK4 sub-steps of integrator.max_step = {max_step} s, beyond the per-call work bound of {budget}",
                (h / max_step).ceil()
            ),
            PlantError::TooMuchWork {
                h,
                budget,
                dt,
                rate,
                stiffest,
            } => write!(
                f,
                "the plant is too stiff for h = {h} s: RK4 needs sub-steps of about {dt:.3e} s here (stiffness bound {rate:.3e} /s, dominated by {stiffest}), more than the per-call work bound of {budget} sub-steps; the state is unchanged"
            ),
            PlantError::NonFinite => write!(f, "plant state became non-finite"),
        }
    }
}

impl std::error::Error for PlantError {}

/// The sub-step count for `h` when the stiffness bound may bind (see [`Plant::step_with_outputs`]):
/// at least `grid`, with h / n within [`RK4_STABLE`] and [`RK4_ACCURATE`] of the bound, or the
/// step declined when that exceeds `budget`.
#[cold]
#[inline(never)]
fn stiff_grid(
    dynamics: &Dynamics,
    state: &PlantState,
    u: &Vector3<f64>,
    h: f64,
    grid: f64,
    budget: usize,
) -> Result<usize, PlantError> {
    let stiffness = dynamics.stiffness(state, u);
    let (rate, oscillation) = (stiffness.rate(), stiffness.oscillation());
    let n = (h * rate / RK4_STABLE)
        .max(h * oscillation / RK4_ACCURATE)
        .ceil()
        .max(grid);
    if n.is_nan() || n > budget as f64 {
        return Err(PlantError::TooMuchWork {
            h,
            budget,
            dt: h / n,
            rate,
            stiffest: stiffness.dominant(),
        });
    }
    Ok(n as usize)
}

/// The RK4 stages' right-hand side of one sub-step: the link angles' sines and cosines by angle
/// addition from the sub-step's start (`PoseTrig::near`). The fixed-grid and the controlled step
/// share it, so they agree bit for bit where the error estimate accepts a single sub-step.
struct Stages<'a> {
    dynamics: &'a Dynamics,
    valves: &'a Valves,
    load: Option<&'a ExternalLoad>,
    base: &'a PoseTrig,
}

/// At each new state: the slope, θ̈m, the link torque T and the pose's sines and cosines (what
/// the plant reports there and the next step's base), from one evaluation of the arm.
impl SlopeAtEnd<9> for Stages<'_> {
    type AtEnd = (Vector3<f64>, Vector3<f64>, PoseTrig);
    #[inline(always)]
    fn slope_at_end(&mut self, v: &SVector<f64, 9>) -> (SVector<f64, 9>, Self::AtEnd) {
        let x = PlantState::from_vector(v);
        let (slope, tau, pose) =
            self.dynamics
                .derivatives_link_torque_and_pose(&x, self.valves, self.load);
        (slope.to_vector(), (slope.omega_m, tau, pose))
    }
}

impl Slope<9> for Stages<'_> {
    #[inline(always)]
    fn slope(&mut self, v: &SVector<f64, 9>) -> SVector<f64, 9> {
        self.dynamics
            .derivatives_near(
                &PlantState::from_vector(v),
                self.valves,
                self.load,
                self.base,
            )
            .to_vector()
    }
}

/// The checked result of a step: a finite state and outputs, with the report for it (the clamp
/// flags from sgn(xv) per joint, `side`, and the supply pressure `ps`).
// Inlined into the step (as `surely_within` and `integrate_controlled` are): measured fewer
// instructions per step than a call (`hydro-pismc instructions`).
// It commits `next` into `state` itself: handing the state and the outputs back through
// nested Results cost a chain of copies of them (`hydro-pismc instructions`).
#[inline(always)]
fn finish(
    state: &mut PlantState,
    next: PlantState,
    side: &Vector3<f64>,
    ps: f64,
    substeps: usize,
    rejected: usize,
    (alpha_m, tau, pose): (Vector3<f64>, Vector3<f64>, PoseTrig),
) -> Result<Stepped, PlantError> {
    // No short circuit: the 15 tests vectorise.
    let all_finite = |v: &[f64]| v.iter().fold(true, |ok, x| ok & x.is_finite());
    let finite = all_finite(next.theta_m.as_slice())
        & all_finite(next.omega_m.as_slice())
        & all_finite(next.p_l.as_slice())
        & all_finite(alpha_m.as_slice())
        & all_finite(tau.as_slice());
    if !finite {
        return Err(PlantError::NonFinite);
    }
    // The clamp's own test (actuator::pressure_saturated) with each valve's open side known.
    let saturated = |i: usize| pressure_margin(ps, side[i], next.p_l[i]) <= 0.0;
    let report = StepReport {
        pressure_saturated: [saturated(0), saturated(1), saturated(2)],
        substeps,
        rejected,
    };
    *state = next;
    Ok(Stepped {
        report,
        alpha_m,
        tau,
        pose,
    })
}

/// What a step gives besides the new state: its report, θ̈m and the link torque T at the new
/// state (an FMU's held outputs), and the link angles' sines and cosines there (the next step's
/// base for its RK4 stages: hand it back to [`Plant::step_prepared`]).
#[derive(Clone, Copy, Debug)]
pub struct Stepped {
    pub report: StepReport,
    pub alpha_m: Vector3<f64>,
    pub tau: Vector3<f64>,
    pub pose: PoseTrig,
}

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
    /// External torques and tip force, held over each step like u.
    pub load: ExternalLoad,
}

impl Plant {
    /// A plant in the given state with zero command.
    pub fn new(params: PlantParams, state: PlantState) -> Self {
        Self {
            params,
            state,
            u: Vector3::zeros(),
            load: ExternalLoad::NONE,
        }
    }

    /// A plant at rest at link angles θ0 (§4 initial state), zero command.
    pub fn at_rest(params: PlantParams, theta0: &Vector3<f64>) -> Self {
        Self::new(params, equilibrium(&params, theta0))
    }

    /// Advance by `h` seconds with `self.u` held, with the default tolerance and sub-steps no
    /// longer than `max_step` ([`Plant::step_with_outputs`]). h = 0 is a no-op that still reports.
    ///
    /// On error the state is left as it was, so a caller can retry or stop cleanly.
    pub fn step(&mut self, h: f64, max_step: f64) -> Result<StepReport, PlantError> {
        self.step_with_outputs(h, &StepControl::new(max_step, None), None)
            .map(|(report, _, _)| report)
    }

    /// Advance by `h` in n = ceil(h / max_step) equal RK4 sub-steps (up to a relative 1e-9)
    /// with no error control: the bare fixed-grid integrator, for comparisons.
    pub fn step_fixed(&mut self, h: f64, max_step: f64) -> Result<StepReport, PlantError> {
        let valid = h.is_finite()
            && h >= 0.0
            && max_step.is_finite()
            && max_step > 0.0
            && (h <= max_step || h / max_step <= MAX_SUBSTEP_BUDGET as f64);
        if !valid {
            return Err(PlantError::InvalidStep { h, max_step });
        }
        let dynamics = Dynamics::new(&self.params);
        let (u, load) = (self.u, self.load);
        let load = load.active();
        // The same right-hand side as the controlled step's stages (sines and cosines by angle
        // addition from the step's start), so the two agree bit for bit where the error
        // estimate accepts a single sub-step.
        let base = dynamics.pose(&self.state);
        let valves = dynamics.valves(&u);
        let mut stages = Stages {
            dynamics: &dynamics,
            valves: &valves,
            load,
            base: &base,
        };
        let (v, n) = if h == 0.0 {
            (self.state.to_vector(), 0)
        } else {
            let f = |v: &SVector<f64, 9>| stages.slope(v);
            integrate_from(f, &self.state.to_vector(), None, h, max_step)
        };
        let next = PlantState::from_vector(&v);
        if !next.is_finite() {
            return Err(PlantError::NonFinite);
        }
        self.state = next;
        Ok(StepReport {
            pressure_saturated: self.pressure_saturated(),
            substeps: n,
            rejected: 0,
        })
    }

    /// Advance by `h` with `self.u` held as `control` says, also returning θ̈m and the link
    /// torque T at the new state (what an FMU holds as outputs). `alpha_m`, when given, is θ̈m at
    /// the current state (an FMU holds it as an output): the first RK4 slope then needs no arm
    /// evaluation, and the result is the same bits.
    ///
    /// The sub-steps start on the grid of ceil(h / max_step) equal ones, refined first where
    /// the stiffness bound ([`super::stiffness`]) puts that grid beyond RK4's stability limit,
    /// then wherever the embedded error estimate fails the tolerance ([`integrate_controlled`]).
    /// A step that cannot meet both within [`substep_budget`]`(h)` sub-step attempts is
    /// declined ([`PlantError::is_declined`]). Outputs that are not finite (a state can stay
    /// finite while T overflows) fail the step like a non-finite state. In every failure the
    /// plant is left as it was.
    pub fn step_with_outputs(
        &mut self,
        h: f64,
        control: &StepControl,
        alpha_m: Option<Vector3<f64>>,
    ) -> Result<(StepReport, Vector3<f64>, Vector3<f64>), PlantError> {
        let prepared = PreparedStep::new(&self.params, control);
        self.step_prepared(h, &prepared, alpha_m, None)
            .map(|s| (s.report, s.alpha_m, s.tau))
    }

    /// [`Plant::step_with_outputs`] with the step's constants prepared for `self.params`
    /// (a caller stepping many times with the same parameters keeps one [`PreparedStep`]) and,
    /// when the caller holds them, the link angles' sines and cosines at the current state
    /// (the last step's [`Stepped::pose`]; used only if they are of the current angles).
    #[inline(always)]
    pub fn step_prepared(
        &mut self,
        h: f64,
        prepared: &PreparedStep,
        alpha_m: Option<Vector3<f64>>,
        pose: Option<PoseTrig>,
    ) -> Result<Stepped, PlantError> {
        #[cfg(debug_assertions)]
        assert!(
            prepared.is_for(&self.params),
            "a PreparedStep of other parameters"
        );
        self.advance(prepared, h, alpha_m, pose)
    }

    /// The step itself on the prepared right-hand side of `self.params`: the state committed
    /// only when the step succeeds (in [`finish`]), and what it gives besides.
    #[inline(always)]
    fn advance(
        &mut self,
        prepared: &PreparedStep,
        h: f64,
        alpha_m: Option<Vector3<f64>>,
        pose: Option<PoseTrig>,
    ) -> Result<Stepped, PlantError> {
        let PreparedStep {
            dynamics,
            control,
            control_valid,
            error_control,
            ..
        } = prepared;
        let max_step = control.max_step;
        if !(h.is_finite() && h >= 0.0 && *control_valid) {
            return Err(PlantError::InvalidStep { h, max_step });
        }
        let (u, load) = (self.u, self.load);
        let load = load.active();
        let a = &self.params.actuator;
        // The valves' openings and open sides, once for the step (the right-hand side's, and
        // the clamp's kink and flags below).
        let valves = dynamics.valves(&u);
        let side = valves.side;
        if h == 0.0 {
            let (slope, tau, pose) =
                dynamics.derivatives_link_torque_and_pose(&self.state, &valves, load);
            let (state, ps) = (self.state, a.ps);
            return finish(
                &mut self.state,
                state,
                &side,
                ps,
                0,
                0,
                (slope.omega_m, tau, pose),
            );
        }
        // The work bound only where it can bind (a ceil and a call): the usual step's one
        // sub-step attempt is far below its floor MIN_SUBSTEP_BUDGET.
        let budget = || substep_budget(h);
        // The grid of max_step: no division when h ≤ max_step (the usual co-simulation step).
        let n_grid = if h <= max_step {
            1
        } else if h / max_step > budget() as f64 {
            return Err(PlantError::TooManySubsteps {
                h,
                max_step,
                budget: budget(),
            });
        } else {
            super::integrator::substep_count(h, max_step)
        };
        // The RK4 stages lie near the step's start: their sines and cosines by angle addition
        // from the start's (module `arm`, `PoseTrig::near`); each new state gets its own.
        let base = match pose {
            Some(p) if p.is_of(&(self.state.theta_m * a.ng)) => p,
            _ => dynamics.pose(&self.state),
        };
        let mut f = Stages {
            dynamics,
            valves: &valves,
            load,
            base: &base,
        };
        // The valve clamp's kink: a joint's pressure margin Ps − sgn(xv) PL changes sign.
        let kink = |y: &SVector<f64, 9>, next: &SVector<f64, 9>| {
            let open =
                |v: &SVector<f64, 9>, i: usize| pressure_margin(a.ps, side[i], v[6 + i]) > 0.0;
            let crossed = |i: usize| u64::from(open(y, i) != open(next, i)) << (6 + i);
            crossed(0) | crossed(1) | crossed(2)
        };
        let first_slope = match alpha_m {
            Some(alpha_m) => PlantState {
                theta_m: self.state.omega_m,
                omega_m: alpha_m,
                p_l: dynamics.pressure_rate_at(&self.state, &valves),
            }
            .to_vector(),
            None => f.slope(&self.state.to_vector()),
        };
        // A right-hand side that cannot be evaluated at the start is a failed computation,
        // whatever the stiffness bound (which is then not finite either) would say.
        // No short circuit: the nine tests vectorise (and are the integrator's own, below).
        if !first_slope.iter().fold(true, |ok, v| ok & v.is_finite()) {
            return Err(PlantError::NonFinite);
        }
        // Refine the grid where it is beyond RK4's stability limit (module doc of `stiffness`).
        // and, for its oscillatory terms, beyond the phase accuracy of RK4_ACCURATE.
        let grid = n_grid as f64;
        // A branch to an out-of-line function, not a select: the sub-step length must not wait
        // for the test on the usual path.
        let n0 = if dynamics.surely_within(&self.state, h, grid) {
            n_grid
        } else {
            stiff_grid(dynamics, &self.state, &u, h, grid, budget())?
        };
        let run = integrate_controlled(
            f,
            kink,
            &self.state.to_vector(),
            first_slope,
            h,
            n0,
            error_control,
            MIN_SUBSTEP_BUDGET,
            budget,
        );
        let ps = a.ps;
        match run {
            Ok(done) => finish(
                &mut self.state,
                PlantState::from_vector(&done.y),
                &side,
                ps,
                done.substeps,
                done.rejected,
                done.at_end,
            ),
            Err(ControlFailure::NonFinite) => Err(PlantError::NonFinite),
            Err(ControlFailure::TooMuchWork { at, dt, .. }) => {
                let there = dynamics.stiffness(&PlantState::from_vector(&at), &u);
                Err(PlantError::TooMuchWork {
                    h,
                    budget: budget(),
                    dt,
                    rate: there.rate(),
                    stiffest: there.dominant(),
                })
            }
        }
    }

    /// Per joint, whether the valve's square-root clamp is active at the current state with the
    /// held command (Ps − sgn(xv) PL ≤ 0).
    pub fn pressure_saturated(&self) -> [bool; 3] {
        let a = &self.params.actuator;
        core::array::from_fn(|i| {
            pressure_saturated(a, spool_displacement(a, self.u[i]), self.state.p_l[i])
        })
    }

    /// θ̈m: motor accelerations (an algebraic function of the state and the held load).
    pub fn alpha_m(&self) -> Vector3<f64> {
        self.alpha_m_and_tau().0
    }

    /// θ = ng θm: link angles, rad.
    pub fn theta(&self) -> Vector3<f64> {
        self.state.link_angles(self.params.actuator.ng)
    }

    /// θ̇ = ng ωm: link speeds, rad/s.
    pub fn omega(&self) -> Vector3<f64> {
        self.state.link_velocities(self.params.actuator.ng)
    }

    /// τ = T = M θ̈ + c + g − T_ext: the link-side joint torques the actuators deliver, N m.
    pub fn tau(&self) -> Vector3<f64> {
        self.alpha_m_and_tau().1
    }

    /// θ̈m and T from one evaluation, under the held load.
    pub fn alpha_m_and_tau(&self) -> (Vector3<f64>, Vector3<f64>) {
        Dynamics::new(&self.params)
            .motor_acceleration_and_link_torque_under(&self.state, &self.load)
    }

    /// p_tip: the wrist centre in the base frame ([`super::load`]), m.
    pub fn tip_position(&self) -> Vector3<f64> {
        Reach::of(&self.params.arm).position(&self.theta())
    }

    /// v_tip = J(θ) θ̇, m/s.
    pub fn tip_velocity(&self) -> Vector3<f64> {
        Reach::of(&self.params.arm).velocity(&self.theta(), &self.omega())
    }

    /// Per joint: link angle or speed outside `limits` (Table 1 by default).
    #[inline]
    pub fn excursion(&self, limits: &JointLimits) -> [bool; 3] {
        limits.excursion(&self.theta(), &self.omega())
    }
}
