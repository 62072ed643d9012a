//! `PassThroughController`: u, sigma, theta_d, e of joint i are the inputs theta_m, omega_m,
//! alpha_m, theta_m of joint i.

use crate::fmi::{Failure, FmuModel, Logger};
use serde::{Deserialize, Serialize};

// `vars` and `impl FmuVariables`, from `interface.rs` (`CONTROLLER`).
include!(concat!(env!("OUT_DIR"), "/PassThroughController.rs"));
// Its FMI 3.0 twin's token, description and arrays (codegen/xml3.rs).
include!(concat!(env!("OUT_DIR"), "/fmi3/PassThroughController.rs"));

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassThroughController {
    /// The `law` parameter, accepted and ignored (kept as its number).
    law: i32,
    u_max: f64,
    /// Inputs theta_m, omega_m, alpha_m, theta_ref, omega_ref, alpha_ref, jerk_ref; held outputs
    /// u, sigma, theta_d, e.
    io: vars::Io,
}

impl FmuModel for PassThroughController {
    fn new() -> Self {
        PassThroughController {
            law: 0,
            u_max: 0.0,
            io: vars::Io::default(),
        }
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
        self.io.publish(&vars::Outputs {
            u,
            sigma,
            theta_d,
            e,
        });
    }
}
