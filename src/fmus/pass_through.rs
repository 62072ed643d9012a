//! Two trivial pass-through FMUs, the benchmark floor of issue 5: `PassThroughPlant` has the
//! HydraulicManipulator's inputs and outputs (same names, value references, types) and its
//! `payload` parameter, `PassThroughController` the PismcController's inputs and outputs and its
//! `law` and `u_max` parameters. Both sit on the same FMI layer as the real FMUs, so a master that
//! drives them with the real loop's call pattern measures the importer's and the layer's own cost
//! per call, without physics or control.
//!
//! doStep copies the held inputs into the outputs: the plant sets every Real output of joint i to
//! `u[i]`; the controller sets `u[i]`, `sigma[i]`, `theta_d[i]`, `e[i]` to `theta_m[i]`,
//! `omega_m[i]`, `alpha_m[i]`, `theta_m[i]`.

use crate::fmi::{FmuModel, Logger};
use serde::{Deserialize, Serialize};

/// Generated from `modelDescription/PassThroughPlant.xml` by build.rs.
#[allow(clippy::all)]
pub mod plant_vars {
    include!(concat!(env!("OUT_DIR"), "/PassThroughPlant_variables.rs"));
}

/// Generated from `modelDescription/PassThroughController.xml` by build.rs.
#[allow(clippy::all)]
pub mod controller_vars {
    include!(concat!(
        env!("OUT_DIR"),
        "/PassThroughController_variables.rs"
    ));
}

const _: () = assert!(plant_vars::U_LEN == 3 && plant_vars::THETAM_LEN == 3);
const _: () = assert!(controller_vars::U_LEN == 3 && controller_vars::THETAM_LEN == 3);

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassThroughPlant {
    payload: f64,
    u: [f64; 3],
    /// The held outputs: every Real output of joint i is `y[i]`.
    y: [f64; 3],
}

impl FmuModel for PassThroughPlant {
    crate::generated_metadata!(plant_vars);

    fn new() -> Self {
        PassThroughPlant {
            payload: 0.0,
            u: [0.0; 3],
            y: [0.0; 3],
        }
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        use plant_vars::Real;
        Some(match Real::from_value_reference(vr)? {
            Real::U(i) => self.u[i],
            Real::Payload => self.payload,
            Real::ThetaM(i)
            | Real::OmegaM(i)
            | Real::AlphaM(i)
            | Real::Theta(i)
            | Real::Omega(i)
            | Real::PL(i)
            | Real::Tau(i) => self.y[i],
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        use plant_vars::Real;
        match Real::from_value_reference(vr) {
            Some(Real::U(i)) => self.u[i] = value,
            Some(Real::Payload) => self.payload = value,
            // Outputs: the layer refuses them before we get here.
            _ => {}
        }
    }

    fn get_boolean(&self, vr: u32) -> Option<bool> {
        // The limit and clamp flags of the real plant: a pass-through never raises them.
        plant_vars::Boolean::from_value_reference(vr).map(|_| false)
    }

    fn initialize(&mut self, _start_time: f64, _log: &Logger) -> Result<(), String> {
        self.y = [0.0; 3];
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64, _log: &Logger) -> Result<(), String> {
        self.y = self.u;
        Ok(())
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassThroughController {
    law: i32,
    u_max: f64,
    /// Inputs: theta_m, omega_m, alpha_m, then theta_ref, omega_ref, alpha_ref, jerk_ref.
    inputs: [[f64; 3]; 7],
    /// Held outputs: u, sigma, theta_d, e.
    outputs: [[f64; 3]; 4],
}

impl FmuModel for PassThroughController {
    crate::generated_metadata!(controller_vars);

    fn new() -> Self {
        PassThroughController {
            law: 1,
            u_max: 10.0,
            inputs: [[0.0; 3]; 7],
            outputs: [[0.0; 3]; 4],
        }
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        use controller_vars::Real;
        Some(match Real::from_value_reference(vr)? {
            Real::ThetaM(i) => self.inputs[0][i],
            Real::OmegaM(i) => self.inputs[1][i],
            Real::AlphaM(i) => self.inputs[2][i],
            Real::ThetaRef(i) => self.inputs[3][i],
            Real::OmegaRef(i) => self.inputs[4][i],
            Real::AlphaRef(i) => self.inputs[5][i],
            Real::JerkRef(i) => self.inputs[6][i],
            Real::U(i) => self.outputs[0][i],
            Real::Sigma(i) => self.outputs[1][i],
            Real::ThetaD(i) => self.outputs[2][i],
            Real::E(i) => self.outputs[3][i],
            Real::UMax => self.u_max,
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        use controller_vars::Real;
        let Some(var) = Real::from_value_reference(vr) else {
            return;
        };
        let slot = match var {
            Real::ThetaM(i) => &mut self.inputs[0][i],
            Real::OmegaM(i) => &mut self.inputs[1][i],
            Real::AlphaM(i) => &mut self.inputs[2][i],
            Real::ThetaRef(i) => &mut self.inputs[3][i],
            Real::OmegaRef(i) => &mut self.inputs[4][i],
            Real::AlphaRef(i) => &mut self.inputs[5][i],
            Real::JerkRef(i) => &mut self.inputs[6][i],
            Real::UMax => &mut self.u_max,
            // Outputs: the layer refuses them before we get here.
            Real::U(_) | Real::Sigma(_) | Real::ThetaD(_) | Real::E(_) => return,
        };
        *slot = value;
    }

    fn get_integer(&self, vr: u32) -> Option<i32> {
        match controller_vars::Integer::from_value_reference(vr)? {
            controller_vars::Integer::Law => Some(self.law),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) {
        if let Some(controller_vars::Integer::Law) =
            controller_vars::Integer::from_value_reference(vr)
        {
            self.law = value;
        }
    }

    fn get_boolean(&self, vr: u32) -> Option<bool> {
        // The pass-through controller has no Boolean variables; the table says so.
        controller_vars::Boolean::from_value_reference(vr).map(|b| match b {})
    }

    fn check_real(&self, vr: u32, value: f64) -> Result<(), String> {
        if let Some(controller_vars::Real::UMax) = controller_vars::Real::from_value_reference(vr) {
            if value <= 0.0 {
                return Err(format!("u_max = {value} must be > 0"));
            }
        }
        Ok(())
    }

    fn initialize(&mut self, _start_time: f64, _log: &Logger) -> Result<(), String> {
        self.outputs = [[0.0; 3]; 4];
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64, _log: &Logger) -> Result<(), String> {
        self.outputs = [
            self.inputs[0],
            self.inputs[1],
            self.inputs[2],
            self.inputs[0],
        ];
        Ok(())
    }
}
