//! The HydraulicManipulator FMU: the plant of MODEL.md §1–5 behind the FMI layer.
//!
//! Outputs are functions of the state only (no direct feedthrough from `u`), so they are computed
//! once at initialization and after every step and held until the next one.

use crate::fmi::logging::Message;
use crate::fmi::{FmuModel, Logger};
use crate::plant::{equilibrium, JointLimits, Plant, PlantParams, PlantState};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Generated from `modelDescription/HydraulicManipulator.xml` by build.rs.
pub mod vars {
    include!(concat!(
        env!("OUT_DIR"),
        "/HydraulicManipulator_variables.rs"
    ));
}
use vars::{Boolean, Real};

// The model's arrays are per joint; the XML must agree.
const _: () = assert!(vars::U_LEN == 3 && vars::THETAM_LEN == 3 && vars::THETA0_LEN == 3);
const _: () = assert!(vars::LIMITEXCURSION_LEN == 3 && vars::PRESSURESATURATED_LEN == 3);

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HydraulicManipulator {
    params: PlantParams,
    /// θ0: initial link angles (the arm starts at rest in equilibrium there).
    theta0: [f64; 3],
    /// Largest RK4 sub-step, s.
    max_step: f64,
    /// Valve commands u, V, held over each step.
    u: [f64; 3],
    state: PlantState,
    /// Held outputs derived from the state: θ̈m and the link torque T.
    alpha_m: [f64; 3],
    tau: [f64; 3],
    limit_excursion: [bool; 3],
    pressure_saturated: [bool; 3],
}

impl HydraulicManipulator {
    fn plant(&self) -> Plant {
        Plant {
            params: self.params,
            state: self.state,
            u: Vector3::from(self.u),
        }
    }

    /// Recomputes the held outputs and reports the edges of limit excursions and pressure clamps.
    fn update_outputs(&mut self, time: f64, log: &Logger) {
        let plant = self.plant();
        self.alpha_m = plant.alpha_m().into();
        self.tau = plant.tau().into();
        let excursion = plant.excursion(&JointLimits::default());
        let saturated = plant.pressure_saturated();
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
                    self.state.p_l[i] * 1e-5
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

impl FmuModel for HydraulicManipulator {
    const MODEL_IDENTIFIER: &'static str = vars::MODEL_IDENTIFIER;
    const GUID: &'static str = vars::GUID;
    const VARIABLES: &'static [crate::fmi::variables::Variable] = vars::VARIABLES;

    fn new() -> Self {
        let params = PlantParams::default();
        HydraulicManipulator {
            params,
            theta0: [0.0; 3],
            max_step: 1e-4,
            u: [0.0; 3],
            state: equilibrium(&params, &Vector3::zeros()),
            alpha_m: [0.0; 3],
            tau: [0.0; 3],
            limit_excursion: [false; 3],
            pressure_saturated: [false; 3],
        }
    }

    fn get_real(&self, vr: u32) -> f64 {
        let a = &self.params.arm;
        let act = &self.params.actuator;
        let x = &self.state;
        let Some(var) = Real::from_value_reference(vr) else {
            return f64::NAN;
        };
        match var {
            Real::U(i) => self.u[i],
            Real::ThetaM(i) => x.theta_m[i],
            Real::OmegaM(i) => x.omega_m[i],
            Real::AlphaM(i) => self.alpha_m[i],
            Real::Theta(i) => act.ng * x.theta_m[i],
            Real::Omega(i) => act.ng * x.omega_m[i],
            Real::PL(i) => x.p_l[i],
            Real::Tau(i) => self.tau[i],
            Real::Payload => self.params.payload,
            Real::Theta0(i) => self.theta0[i],
            Real::M2 => a.m2,
            Real::M3 => a.m3,
            Real::L2 => a.l2,
            Real::L3 => a.l3,
            Real::Lc2 => a.lc2,
            Real::Lc3 => a.lc3,
            Real::I1 => a.i1,
            Real::Ia2 => a.ia2,
            Real::In2 => a.in2,
            Real::Ij2 => a.ij2,
            Real::Ia3 => a.ia3,
            Real::In3 => a.in3,
            Real::Ij3 => a.ij3,
            Real::G0 => a.g0,
            Real::BetaE => act.beta_e,
            Real::Vt => act.vt,
            Real::Kt => act.kt,
            Real::Dm => act.dm,
            Real::Jm => act.jm,
            Real::Bm => act.bm,
            Real::G => act.g_spring,
            Real::Gn => act.gn,
            Real::Ng => act.ng,
            Real::Cd => act.cd,
            Real::W => act.w,
            Real::Rho => act.rho,
            Real::Ps => act.ps,
            Real::Kv => act.kv,
            Real::UMax => act.u_max,
            Real::IntegratorMaxStep => self.max_step,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        let a = &mut self.params.arm;
        let act = &mut self.params.actuator;
        let Some(var) = Real::from_value_reference(vr) else {
            return;
        };
        let slot = match var {
            Real::U(i) => &mut self.u[i],
            Real::Payload => &mut self.params.payload,
            Real::Theta0(i) => &mut self.theta0[i],
            Real::M2 => &mut a.m2,
            Real::M3 => &mut a.m3,
            Real::L2 => &mut a.l2,
            Real::L3 => &mut a.l3,
            Real::Lc2 => &mut a.lc2,
            Real::Lc3 => &mut a.lc3,
            Real::I1 => &mut a.i1,
            Real::Ia2 => &mut a.ia2,
            Real::In2 => &mut a.in2,
            Real::Ij2 => &mut a.ij2,
            Real::Ia3 => &mut a.ia3,
            Real::In3 => &mut a.in3,
            Real::Ij3 => &mut a.ij3,
            Real::G0 => &mut a.g0,
            Real::BetaE => &mut act.beta_e,
            Real::Vt => &mut act.vt,
            Real::Kt => &mut act.kt,
            Real::Dm => &mut act.dm,
            Real::Jm => &mut act.jm,
            Real::Bm => &mut act.bm,
            Real::G => &mut act.g_spring,
            Real::Gn => &mut act.gn,
            Real::Ng => &mut act.ng,
            Real::Cd => &mut act.cd,
            Real::W => &mut act.w,
            Real::Rho => &mut act.rho,
            Real::Ps => &mut act.ps,
            Real::Kv => &mut act.kv,
            Real::UMax => &mut act.u_max,
            Real::IntegratorMaxStep => &mut self.max_step,
            // Outputs are never settable; the layer refuses them before we get here.
            Real::ThetaM(_)
            | Real::OmegaM(_)
            | Real::AlphaM(_)
            | Real::Theta(_)
            | Real::Omega(_)
            | Real::PL(_)
            | Real::Tau(_) => return,
        };
        *slot = value;
    }

    fn get_boolean(&self, vr: u32) -> bool {
        match Boolean::from_value_reference(vr) {
            Some(Boolean::LimitExcursion(i)) => self.limit_excursion[i],
            Some(Boolean::PressureSaturated(i)) => self.pressure_saturated[i],
            None => false,
        }
    }

    fn check_real(&self, vr: u32, value: f64) -> Result<(), String> {
        let strictly_positive = matches!(
            Real::from_value_reference(vr),
            Some(
                Real::BetaE
                    | Real::Vt
                    | Real::Dm
                    | Real::Jm
                    | Real::Ng
                    | Real::Cd
                    | Real::W
                    | Real::Rho
                    | Real::Ps
                    | Real::Kv
                    | Real::UMax
                    | Real::IntegratorMaxStep
            )
        );
        if strictly_positive && value <= 0.0 {
            let name = crate::fmi::variables::find(
                Self::VARIABLES,
                crate::fmi::variables::ValueType::Real,
                vr,
            )
            .map_or("?", |v| v.name);
            return Err(format!("{name} = {value} must be > 0"));
        }
        Ok(())
    }

    fn initialize(&mut self, start_time: f64, log: &Logger) -> Result<(), String> {
        let theta0 = Vector3::from(self.theta0);
        self.state = equilibrium(&self.params, &theta0);
        if !self.state.is_finite() {
            return Err("the initial equilibrium is not finite (check the parameters)".into());
        }
        let ps = self.params.actuator.ps;
        if let Some(i) = (0..3).find(|&i| self.state.p_l[i].abs() >= ps) {
            return Err(format!(
                "theta0/payload: holding joint {} at rest needs a load pressure of {:.1} bar, beyond Ps = {:.1} bar",
                i + 1,
                self.state.p_l[i] * 1e-5,
                ps * 1e-5
            ));
        }
        self.limit_excursion = [false; 3];
        self.pressure_saturated = [false; 3];
        self.update_outputs(start_time, log);
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        let substeps = (h / self.max_step).ceil();
        if substeps > 1e8 {
            return Err(format!(
                "communicationStepSize = {h} would take {substeps:e} RK4 sub-steps of integrator.max_step = {}; refusing rather than hanging",
                self.max_step
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, h: f64, log: &Logger) -> Result<(), String> {
        let mut plant = self.plant();
        plant.step(h, self.max_step).map_err(|e| {
            format!(
                "{e}: the state stays at t = {time}; inputs u = {:?} V",
                self.u
            )
        })?;
        self.state = plant.state;
        self.update_outputs(time + h, log);
        Ok(())
    }

    fn validate(&self) -> Result<(), String> {
        let finite =
            self.state.is_finite() && self.alpha_m.iter().chain(&self.tau).all(|v| v.is_finite());
        if !finite {
            return Err("the state is not finite".into());
        }
        Ok(())
    }
}
