//! The HydraulicManipulator FMU: the plant of MODEL.md §1–5 behind the FMI layer.
//!
//! Outputs are functions of the state only (no direct feedthrough from `u`), so they are computed
//! once at initialization and after every step (one arm evaluation) and held in the generated
//! `Io` block until the next one; fmi2GetReal reads them there.
//!
//! `payload` is tunable (a grasp or a release between steps): the state θm, ωm, PL is kept, so
//! θ, θ̇ and PL stay continuous, and the held θ̈m and T are recomputed at once for the new mass
//! (the same PL now accelerates a different inertia against a different gravity load).

use crate::fmi::instance::EventInfo;
use crate::fmi::logging::Message;
use crate::fmi::{Failure, FmuModel, Logger};
use crate::plant::actuator::{open_side, pressure_margin, spool_displacement};
use crate::plant::{
    equilibrium, substep_budget, Dynamics, ExternalLoad, JointLimits, Plant, PlantError,
    PlantParams, PlantState, PoseTrig, PreparedStep, StepControl,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub mod interface;
mod partials;

// `vars` (the variable table, `Io`, `Outputs`) and `impl FmuVariables`, from `interface.rs`.
include!(concat!(env!("OUT_DIR"), "/HydraulicManipulator.rs"));
// Its FMI 3.0 twin's token, description and arrays (codegen/xml3.rs).
include!(concat!(env!("OUT_DIR"), "/fmi3/HydraulicManipulator.rs"));
use vars::{Io, Outputs};

/// Per joint: θ against its two Table 1 limits, θ̇ against its two, the valve's pressure margin
/// ([`FmuModel::event_indicators`]); the declaration's count.
const EVENT_INDICATORS: usize =
    <HydraulicManipulator as crate::fmi::FmuVariables>::EVENT_INDICATORS;

/// The smallest fmi2SetupExperiment tolerance accepted: below it the embedded error estimate
/// compares differences at the level of the arithmetic's rounding (measured in the README's
/// tolerance table).
pub const MIN_TOLERANCE: f64 = 1e-12;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HydraulicManipulator {
    /// Parameters and state; its valve commands u are the `Io` block's input, copied in for
    /// each step.
    plant: Plant,
    /// The input u and the held outputs (θm, ωm, θ̈m, θ, θ̇, PL and the link torque T).
    io: Io,
    /// θ0: initial link angles (the arm starts at rest in equilibrium there).
    theta0: [f64; 3],
    /// Largest RK4 sub-step, s.
    max_step: f64,
    /// fmi2SetupExperiment's relative tolerance (None: [`StepControl::DEFAULT_TOLERANCE`]).
    tolerance: Option<f64>,
    limit_excursion: [bool; 3],
    pressure_saturated: [bool; 3],
    /// The step's constants for the current parameters, max_step and tolerance; `None` (dirty)
    /// after any of them is set. Derived, so not part of the FMU state.
    #[serde(skip)]
    prepared: Option<PreparedStep>,
    /// The link angles' sines and cosines at the current state, from the last step (the plant
    /// uses them only if they are of the current angles, so nothing need invalidate them).
    #[serde(skip)]
    pose: Option<PoseTrig>,
    /// The external load the held θ̈m and T were computed under (`None`: not computed yet);
    /// the next step may start from the held θ̈m only under the same load.
    #[serde(skip)]
    published_load: Option<ExternalLoad>,
    /// Model Exchange: each event indicator's relation z ≤ 0 at the last event (`None`: from
    /// the state), so that an edge located at z = 0 flips exactly the relation that crossed.
    #[serde(skip)]
    relations: Option<[bool; EVENT_INDICATORS]>,
    /// The last directional derivatives' Jacobian and its point (derived, not part of the state).
    #[serde(skip)]
    jacobian_cache: partials::JacobianCache,
}

/// The step's constants for these parameters, max_step and tolerance.
fn prepare(params: &PlantParams, max_step: f64, tolerance: Option<f64>) -> PreparedStep {
    PreparedStep::new(params, &StepControl::new(max_step, tolerance))
}

impl HydraulicManipulator {
    /// The held outputs of the current state, with its θ̈m and link torque T (under
    /// `self.plant.load`). Inlined: after every step the new state is still in registers.
    #[inline(always)]
    fn publish(&mut self, alpha_m: Vector3<f64>, tau: Vector3<f64>) {
        let x = &self.plant.state;
        let ng = self.plant.params.actuator.ng;
        let (theta, omega) = (x.theta_m * ng, x.omega_m * ng);
        self.io.publish(&Outputs {
            theta_m: x.theta_m.into(),
            omega_m: x.omega_m.into(),
            alpha_m: alpha_m.into(),
            theta: theta.into(),
            omega: omega.into(),
            p_l: x.p_l.into(),
            tau: tau.into(),
        });
        self.published_load = Some(self.plant.load);
    }

    /// p_tip of the current state: computed when read.
    fn tip_position(&self) -> [f64; 3] {
        self.plant.tip_position().into()
    }

    /// v_tip of the current state: computed when read.
    fn tip_velocity(&self) -> [f64; 3] {
        self.plant.tip_velocity().into()
    }

    /// der(p_L): the load pressures' rates at the current state under the held command u,
    /// computed when read.
    fn pressure_rate(&self) -> [f64; 3] {
        let (x, u) = (&self.plant.state, Vector3::from(self.io.u()));
        match &self.prepared {
            Some(prepared) => prepared.dynamics().pressure_rate(x, &u),
            None => Dynamics::new(&self.plant.params).pressure_rate(x, &u),
        }
        .into()
    }

    /// The held load inputs.
    fn load(&self) -> ExternalLoad {
        ExternalLoad {
            tau_ext: Vector3::from(self.io.tau_ext()),
            f_tip: Vector3::from(self.io.f_tip()),
        }
    }

    /// θ̈m and T of the current state under the held load, and publish them.
    fn republish(&mut self) {
        let (alpha_m, tau) = self.plant.alpha_m_and_tau();
        self.publish(alpha_m, tau);
    }

    /// After a parameter (or integrator.max_step) is set: the step's constants are stale.
    fn parameters_changed(&mut self) {
        self.prepared = None;
        self.jacobian_cache.clear();
    }

    /// After the payload is set. Each step rebuilds its dynamics from the parameters; the held
    /// outputs of the current state must follow now, or the next step would start from a θ̈m of
    /// the old mass.
    fn payload_changed(&mut self) {
        self.parameters_changed();
        self.republish();
    }

    /// Updates the limit and clamp flags from the plant after a step and logs where they change
    /// (once per excursion).
    // Inlined, with the logging out of line: the common case (nothing changed) is a few compares
    // next to the step's own θ and θ̇, not a call with the formatting's stack frame.
    #[inline(always)]
    fn report_edges(&mut self, time: f64, saturated: [bool; 3], log: &Logger) {
        let excursion = self.plant.excursion(&JointLimits::TABLE_1);
        self.report_flags(time, excursion, saturated, log);
    }

    /// Takes the new flags and logs where they change (once per excursion).
    #[inline(always)]
    fn report_flags(
        &mut self,
        time: f64,
        excursion: [bool; 3],
        saturated: [bool; 3],
        log: &Logger,
    ) {
        if excursion == self.limit_excursion && saturated == self.pressure_saturated {
            return; // the common case: nothing changed, nothing to log
        }
        self.log_edges(time, excursion, saturated, log);
    }

    /// [`HydraulicManipulator::report_edges`] where a flag changed.
    #[cold]
    #[inline(never)]
    fn log_edges(&mut self, time: f64, excursion: [bool; 3], saturated: [bool; 3], log: &Logger) {
        let plant = &self.plant;
        let theta = plant.theta();
        let omega = plant.omega();
        for i in 0..3 {
            if excursion[i] && !self.limit_excursion[i] {
                log.log(&Message::warning(format!(
                    "t = {time:.6} s: joint {} left its Table 1 range (theta = {:.2} deg, omega = {:.2} deg/s); motion is not clamped",
                    i + 1,
                    theta[i].to_degrees(),
                    omega[i].to_degrees()
                )));
            } else if !excursion[i] && self.limit_excursion[i] {
                log.log(&Message::event(format!(
                    "t = {time:.6} s: joint {} is back inside its Table 1 range",
                    i + 1
                )));
            }
            if saturated[i] && !self.pressure_saturated[i] {
                log.log(&Message::warning(format!(
                    "t = {time:.6} s: joint {}: load pressure {:.1} bar has reached the supply pressure; valve flow is clamped to zero",
                    i + 1,
                    plant.state.p_l[i] * 1e-5
                )));
            } else if !saturated[i] && self.pressure_saturated[i] {
                log.log(&Message::event(format!(
                    "t = {time:.6} s: joint {}: load pressure is below the supply pressure again",
                    i + 1
                )));
            }
        }
        self.limit_excursion = excursion;
        self.pressure_saturated = saturated;
    }
}

/// The failure of a plant step, with where the plant stood (out of line: the step's own path
/// stays free of the message's formatting).
#[cold]
#[inline(never)]
fn step_failure(plant: &Plant, time: f64, e: PlantError) -> Failure {
    let message = format!(
        "{e}: the state stays at t = {time} (theta_m = {:?}); inputs u = {:?} V",
        plant.state.theta_m.as_slice(),
        plant.u.as_slice()
    );
    if e.is_declined() {
        Failure::discard(message)
    } else {
        Failure::error(message)
    }
}

impl FmuModel for HydraulicManipulator {
    fn new() -> Self {
        HydraulicManipulator {
            plant: Plant::at_rest(PlantParams::default(), &Vector3::zeros()),
            io: Io::default(),
            theta0: [0.0; 3],
            max_step: 0.0,
            tolerance: None,
            limit_excursion: [false; 3],
            pressure_saturated: [false; 3],
            prepared: None,
            pose: None,
            published_load: None,
            relations: None,
            jacobian_cache: Default::default(),
        }
    }

    fn inputs_changed(&mut self) {
        // θ̈m and T depend directly on the load inputs: recompute them when it changed (not for
        // a new u, which acts through PL only), and only once there is a state to evaluate.
        // Compared by bits (cheaper; a zero of the other sign only republishes the same values).
        let load = self.load();
        if self
            .published_load
            .is_some_and(|held| !held.same_bits(&load))
        {
            self.plant.load = load;
            self.republish();
        }
    }

    fn initialize(&mut self, start_time: f64, log: &Logger) -> Result<(), String> {
        let theta0 = Vector3::from(self.theta0);
        let params = self.plant.params;
        let state = equilibrium(&params, &theta0);
        if !state.is_finite() {
            return Err("the initial equilibrium is not finite (check the parameters)".into());
        }
        let ps = params.actuator.ps;
        if let Some(i) = (0..3).find(|&i| state.p_l[i].abs() >= ps) {
            return Err(format!(
                "theta0/payload: holding joint {} at rest needs a load pressure of {:.1} bar, beyond Ps = {:.1} bar",
                i + 1,
                state.p_l[i] * 1e-5,
                ps * 1e-5
            ));
        }
        self.plant.state = state;
        self.plant.u = Vector3::from(self.io.u());
        self.plant.load = self.load();
        self.limit_excursion = [false; 3];
        self.pressure_saturated = [false; 3];
        self.republish();
        let saturated = self.plant.pressure_saturated();
        self.report_edges(start_time, saturated, log);
        Ok(())
    }

    fn set_tolerance(&mut self, tolerance: Option<f64>) -> Result<(), String> {
        if let Some(t) = tolerance {
            if t < MIN_TOLERANCE {
                return Err(format!(
                    "tolerance = {t:e} is below {MIN_TOLERANCE:e}, what the plant's RK4 error estimate can verify in double precision"
                ));
            }
        }
        self.tolerance = tolerance;
        self.prepared = None;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), Failure> {
        // No division and no budget when h ≤ max_step (the usual step).
        if h <= self.max_step {
            return Ok(());
        }
        let budget = substep_budget(h);
        if h / self.max_step > budget as f64 {
            return Err(Failure::discard(format!(
                "communicationStepSize = {h} would take {:e} RK4 sub-steps of integrator.max_step = {}, beyond the per-call work bound of {budget} sub-steps for this h; take shorter steps",
                (h / self.max_step).ceil(),
                self.max_step
            )));
        }
        Ok(())
    }

    // Inlined into the layer's doStep (measured: `hydro-pismc instructions`).
    #[inline(always)]
    fn do_step(&mut self, time: f64, h: f64, log: &Logger) -> Result<(), Failure> {
        self.plant.u = Vector3::from(self.io.u());
        self.plant.load = self.load();
        // The held θ̈m is the first RK4 slope only if it is of this load (compared by bits: a
        // zero of the other sign only costs the first slope's evaluation, whose bits are the
        // same).
        let alpha_m = self
            .published_load
            .is_some_and(|held| held.same_bits(&self.plant.load))
            .then(|| Vector3::from(self.io.alpha_m()));
        let (params, max_step, tolerance) = (&self.plant.params, self.max_step, self.tolerance);
        let prepared = self
            .prepared
            .get_or_insert_with(|| prepare(params, max_step, tolerance));
        let stepped = match self.plant.step_prepared(h, prepared, alpha_m, self.pose) {
            Ok(stepped) => stepped,
            Err(e) => return Err(step_failure(&self.plant, time, e)),
        };
        self.pose = Some(stepped.pose);
        self.publish(stepped.alpha_m, stepped.tau);
        self.report_edges(time + h, stepped.report.pressure_saturated, log);
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.plant.state.to_vector().as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        let mut v = nalgebra::SVector::<f64, 9>::zeros();
        v.as_mut_slice().copy_from_slice(x);
        self.plant.state = PlantState::from_vector(&v);
    }

    fn refresh(&mut self) {
        // The held outputs of the state the solver set, under the inputs it set: θ̈m and T
        // from one arm evaluation of the step's cached right-hand side.
        self.plant.u = Vector3::from(self.io.u());
        self.plant.load = self.load();
        let (params, max_step, tolerance) = (&self.plant.params, self.max_step, self.tolerance);
        let prepared = self
            .prepared
            .get_or_insert_with(|| prepare(params, max_step, tolerance));
        let dynamics = prepared.dynamics();
        let (dx, tau, pose) = dynamics.derivatives_link_torque_and_pose(
            &self.plant.state,
            &dynamics.valves(&self.plant.u),
            self.plant.load.active(),
        );
        self.pose = Some(pose);
        self.publish(dx.omega_m, tau);
    }

    fn derivatives(&self, dx: &mut [f64]) {
        let x = &self.plant.state;
        dx[0..3].copy_from_slice(x.omega_m.as_slice());
        dx[3..6].copy_from_slice(&self.io.alpha_m());
        dx[6..9].copy_from_slice(&self.pressure_rate());
    }

    fn nominals(&self, nominals: &mut [f64]) {
        // 1 rad and 1 rad/s at the link for θm and ωm, Ps for PL: p_L ~ 1e7 Pa and θm ~ 10 rad
        // would otherwise share one absolute tolerance.
        let [angle, speed, pressure] = StepControl::nominal(&self.plant.params);
        for (i, n) in nominals.iter_mut().enumerate() {
            *n = [angle, speed, pressure][i / 3];
        }
    }

    fn event_indicators(&self, z: &mut [f64]) {
        // Per joint i, in blocks of three: θ − θ_min, θ_max − θ, θ̇ + θ̇_max, θ̇_max − θ̇ (the
        // Table 1 limits: limit_excursion is true while one is negative), and the valve's
        // pressure margin Ps − sgn(xv) PL (pressure_saturated while it is ≤ 0).
        let limits = &JointLimits::TABLE_1;
        let (theta, omega) = (self.plant.theta(), self.plant.omega());
        let a = &self.plant.params.actuator;
        let u = self.io.u();
        for i in 0..3 {
            z[i] = theta[i] - limits.theta_min[i];
            z[3 + i] = limits.theta_max[i] - theta[i];
            z[6 + i] = omega[i] + limits.omega_max[i];
            z[9 + i] = limits.omega_max[i] - omega[i];
            let side = open_side(spool_displacement(a, u[i]));
            z[12 + i] = pressure_margin(a.ps, side, self.plant.state.p_l[i]);
        }
    }

    fn update_discrete_states(&mut self, time: f64, log: &Logger) -> EventInfo {
        // The flags change here only, where the event indicators located their edges. At a
        // located edge the indicator is zero to rounding and the state may still be a hair on
        // the old side: an indicator within EDGE of zero takes its relation (z ≤ 0) to the new
        // side, the crossing the host found; every other relation follows the state.
        const EDGE: f64 = 1e-10;
        let mut z = [0.0; EVENT_INDICATORS];
        self.event_indicators(&mut z);
        let before = self.relations.unwrap_or_else(|| z.map(|v| v <= 0.0));
        let limits = &JointLimits::TABLE_1;
        let ps = self.plant.params.actuator.ps;
        let scale = |k: usize| match k / 3 {
            0 => limits.theta_min[k % 3].abs().max(1.0),
            1 => limits.theta_max[k % 3].abs().max(1.0),
            2 | 3 => limits.omega_max[k % 3].max(1.0),
            _ => ps,
        };
        let now: [bool; EVENT_INDICATORS] = core::array::from_fn(|k| {
            if z[k].abs() <= EDGE * scale(k) {
                !before[k]
            } else {
                z[k] <= 0.0
            }
        });
        self.relations = Some(now);
        let excursion = core::array::from_fn(|i| (0..4).any(|k| now[3 * k + i]));
        let saturated = core::array::from_fn(|i| now[12 + i]);
        self.report_flags(time, excursion, saturated, log);
        EventInfo::default()
    }

    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        self.directional(unknowns, knowns, seed, out)
    }

    fn rederive(&mut self) -> Result<(), String> {
        // Everything held that follows from the state: the outputs, and the flags (the clamp's
        // with the command of the last step, which the plant holds).
        self.plant.load = self.load();
        let (alpha_m, tau) = self.plant.alpha_m_and_tau();
        if !alpha_m.iter().chain(tau.iter()).all(|v| v.is_finite()) {
            return Err("the state's motor accelerations or link torques are not finite".into());
        }
        self.publish(alpha_m, tau);
        self.prepared = Some(prepare(&self.plant.params, self.max_step, self.tolerance));
        self.limit_excursion = self.plant.excursion(&JointLimits::TABLE_1);
        self.pressure_saturated = self.plant.pressure_saturated();
        Ok(())
    }

    fn validate(&self) -> Result<(), String> {
        // The inputs were range-checked by the layer; the held outputs must be finite too.
        let finite = self.plant.state.is_finite()
            && self.plant.u.iter().all(|v| v.is_finite())
            && self.io.as_slice().iter().all(|v| v.is_finite());
        if !finite {
            return Err("the state is not finite".into());
        }
        if let Some(t) = self.tolerance {
            if !(t.is_finite() && t >= MIN_TOLERANCE) {
                return Err(format!(
                    "the tolerance {t} is not a finite value >= {MIN_TOLERANCE:e}"
                ));
            }
        }
        Ok(())
    }
}
