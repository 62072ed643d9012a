//! `PassThroughPlant`: every Real output of joint i (component i of p_tip, v_tip) is the input
//! `u[i]`; the load inputs are accepted and ignored.

use crate::fmi::{Failure, FmuModel, Logger};
use serde::{Deserialize, Serialize};

// `vars` and `impl FmuVariables`, from `interface.rs` (`PLANT`).
include!(concat!(env!("OUT_DIR"), "/PassThroughPlant.rs"));
// Its FMI 3.0 twin's token, description and arrays (codegen/xml3.rs).
include!(concat!(env!("OUT_DIR"), "/fmi3/PassThroughPlant.rs"));

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassThroughPlant {
    payload: f64,
    /// The input u and the held outputs.
    io: vars::Io,
    /// The real plant's limit and clamp flags: a pass-through never raises them.
    limit_excursion: [bool; 3],
    pressure_saturated: [bool; 3],
    /// p_tip and v_tip (computed on read in the real plant): the held u, like the other outputs.
    tip: [f64; 3],
}

impl FmuModel for PassThroughPlant {
    fn new() -> Self {
        PassThroughPlant {
            payload: 0.0,
            io: vars::Io::default(),
            limit_excursion: [false; 3],
            pressure_saturated: [false; 3],
            tip: [0.0; 3],
        }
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
    fn tip_position(&self) -> [f64; 3] {
        self.tip
    }

    fn tip_velocity(&self) -> [f64; 3] {
        self.tip
    }

    /// Every Real output of joint i becomes `y[i]`.
    fn publish(&mut self, y: [f64; 3]) {
        self.io.publish(&vars::Outputs {
            theta_m: y,
            omega_m: y,
            alpha_m: y,
            theta: y,
            omega: y,
            p_l: y,
            tau: y,
        });
        self.tip = y;
    }
}
