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

use crate::fmi::{Failure, FmuModel, Logger};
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
    /// The input u and the held outputs.
    io: plant_vars::Io,
}

impl FmuModel for PassThroughPlant {
    crate::generated_metadata!(plant_vars, io);

    fn new() -> Self {
        PassThroughPlant {
            payload: 0.0,
            io: plant_vars::Io::default(),
        }
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        use plant_vars::Real;
        Some(match Real::from_value_reference(vr)? {
            Real::Payload => self.payload,
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        use plant_vars::Real;
        match Real::from_value_reference(vr) {
            Some(Real::Payload) => self.payload = value,
            None => {}
        }
    }

    fn get_boolean(&self, vr: u32) -> Option<bool> {
        // The limit and clamp flags of the real plant: a pass-through never raises them.
        plant_vars::Boolean::from_value_reference(vr).map(|_| false)
    }

    fn initialize(&mut self, _start_time: f64, _log: &Logger) -> Result<(), String> {
        self.publish([0.0; 3]);
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64, _log: &Logger) -> Result<(), Failure> {
        self.publish(self.io.u());
        Ok(())
    }
}

impl PassThroughPlant {
    /// Every Real output of joint i becomes `y[i]`.
    fn publish(&mut self, y: [f64; 3]) {
        self.io.publish(&plant_vars::Outputs {
            theta_m: y,
            omega_m: y,
            alpha_m: y,
            theta: y,
            omega: y,
            p_l: y,
            tau: y,
        });
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassThroughController {
    law: i32,
    u_max: f64,
    /// Inputs theta_m, omega_m, alpha_m, theta_ref, omega_ref, alpha_ref, jerk_ref; held outputs
    /// u, sigma, theta_d, e.
    io: controller_vars::Io,
}

impl FmuModel for PassThroughController {
    crate::generated_metadata!(controller_vars, io);

    fn new() -> Self {
        PassThroughController {
            law: 1,
            u_max: 10.0,
            io: controller_vars::Io::default(),
        }
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        use controller_vars::Real;
        Some(match Real::from_value_reference(vr)? {
            Real::UMax => self.u_max,
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        use controller_vars::Real;
        match Real::from_value_reference(vr) {
            Some(Real::UMax) => self.u_max = value,
            None => {}
        }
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
        self.publish([[0.0; 3]; 4]);
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64, _log: &Logger) -> Result<(), Failure> {
        let io = &self.io;
        self.publish([io.theta_m(), io.omega_m(), io.alpha_m(), io.theta_m()]);
        Ok(())
    }
}

impl PassThroughController {
    /// The held outputs u, sigma, theta_d, e.
    fn publish(&mut self, [u, sigma, theta_d, e]: [[f64; 3]; 4]) {
        self.io.publish(&controller_vars::Outputs {
            u,
            sigma,
            theta_d,
            e,
        });
    }
}
