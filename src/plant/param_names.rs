//! The §5 parameters by their FMI variable names, written once for every FMU that carries a
//! copy of them (the plant, and the controller's model of the plant).

use super::params::PlantParams;

impl PlantParams {
    /// The parameter called `name` in the model descriptions (`payload`, `m2`, `beta_e`, ...).
    pub fn slot_mut(&mut self, name: &str) -> Option<&mut f64> {
        let a = &mut self.arm;
        let act = &mut self.actuator;
        Some(match name {
            "payload" => &mut self.payload,
            "m2" => &mut a.m2,
            "m3" => &mut a.m3,
            "l2" => &mut a.l2,
            "l3" => &mut a.l3,
            "lc2" => &mut a.lc2,
            "lc3" => &mut a.lc3,
            "I1" => &mut a.i1,
            "Ia2" => &mut a.ia2,
            "In2" => &mut a.in2,
            "Ij2" => &mut a.ij2,
            "Ia3" => &mut a.ia3,
            "In3" => &mut a.in3,
            "Ij3" => &mut a.ij3,
            "g0" => &mut a.g0,
            "beta_e" => &mut act.beta_e,
            "Vt" => &mut act.vt,
            "Kt" => &mut act.kt,
            "Dm" => &mut act.dm,
            "Jm" => &mut act.jm,
            "Bm" => &mut act.bm,
            "G" => &mut act.g_spring,
            "Gn" => &mut act.gn,
            "ng" => &mut act.ng,
            "Cd" => &mut act.cd,
            "w" => &mut act.w,
            "rho" => &mut act.rho,
            "Ps" => &mut act.ps,
            "Kv" => &mut act.kv,
            "u_max" => &mut act.u_max,
            _ => return None,
        })
    }

    /// The value of the parameter called `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.slot_mut(name).map(|v| *v)
    }

    /// Parameters that must be strictly positive for the model to make sense (a zero volume,
    /// bulk modulus, inertia or gear ratio divides by zero).
    pub fn must_be_positive(name: &str) -> bool {
        matches!(
            name,
            "beta_e" | "Vt" | "Dm" | "Jm" | "ng" | "Cd" | "w" | "rho" | "Ps" | "Kv" | "u_max"
        )
    }
}
