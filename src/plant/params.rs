//! Parameter sets of MODEL.md §1 and §5: the arm, the actuator, the payload and the Table 1 limits.
//!
//! The doc comment of each field names the paper's symbol. The defaults of [`ArmParams`] and
//! [`ActuatorParams`] are the §5 values as the FMUs declare them (`src/fmus/plant_parameters.rs`,
//! from which build.rs generates the `Default` impls), so the physics and the model descriptions
//! share one set of numbers.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Rigid-link parameters of the 3-DOF arm (MODEL.md §5, PUMA 560 values).
///
/// Inertias are about the link's centre of mass along its own axes: `a` along the link line,
/// `n` the in-plane normal, `j` the joint axis (§2 needs all three because link 1 spins the
/// other two about the vertical).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmParams {
    /// m2: upper-arm mass, kg.
    pub m2: f64,
    /// m3: forearm mass, kg.
    pub m3: f64,
    /// l2: shoulder → elbow length, m.
    pub l2: f64,
    /// l3: elbow → wrist length (where the payload sits), m.
    pub l3: f64,
    /// lc2: upper-arm COM distance from the shoulder, m.
    pub lc2: f64,
    /// lc3: forearm COM distance from the elbow, m.
    pub lc3: f64,
    /// I1: link 1 inertia about the waist (vertical) axis, kg m².
    pub i1: f64,
    /// Ia2: link 2 COM inertia along the link, kg m².
    pub ia2: f64,
    /// In2: link 2 COM inertia about the in-plane normal, kg m².
    pub in2: f64,
    /// Ij2: link 2 COM inertia about the joint axis, kg m².
    pub ij2: f64,
    /// Ia3: link 3 COM inertia along the link, kg m².
    pub ia3: f64,
    /// In3: link 3 COM inertia about the in-plane normal, kg m².
    pub in3: f64,
    /// Ij3: link 3 COM inertia about the joint axis, kg m².
    pub ij3: f64,
    /// g0: gravitational acceleration, m/s².
    pub g0: f64,
}

/// Electrohydraulic actuator parameters, identical for the three joints (MODEL.md §3, §5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorParams {
    /// βe: effective bulk modulus of the oil, Pa.
    pub beta_e: f64,
    /// Vt: total compressed volume, m³.
    pub vt: f64,
    /// Kt: total leakage coefficient, m³/(s Pa).
    pub kt: f64,
    /// Dm: motor volumetric displacement, m³/rad.
    pub dm: f64,
    /// Jm: motor + gear inertia, motor side, kg m².
    pub jm: f64,
    /// Bm: viscous damping, motor side, N m s/rad.
    pub bm: f64,
    /// G: linear torsional spring, N m/rad (0 for a rigid geared joint; kept in the model).
    pub g_spring: f64,
    /// Gn: cubic torsional spring, N m/rad³.
    pub gn: f64,
    /// ng: inverse gear ratio (θ = ng θm).
    pub ng: f64,
    /// Cd: orifice discharge coefficient.
    pub cd: f64,
    /// w: spool area gradient, m.
    pub w: f64,
    /// ρ: oil density, kg/m³.
    pub rho: f64,
    /// Ps: supply pressure, Pa.
    pub ps: f64,
    /// Kv: spool displacement per volt, m/V.
    pub kv: f64,
    /// u_max: valve command limit, V.
    pub u_max: f64,
}

impl ActuatorParams {
    /// 4βe/Vt, the pressure-rate gain of the continuity equation (Pa per m³ of net inflow).
    pub fn four_beta_over_vt(&self) -> f64 {
        4.0 * self.beta_e / self.vt
    }
}

/// Everything the integrated plant of §4 needs.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantParams {
    /// Rigid-link parameters (§2).
    pub arm: ArmParams,
    /// Actuator parameters (§3), shared by all joints.
    pub actuator: ActuatorParams,
    /// mp: payload point mass at the wrist centre, kg (paper range 0–10; default 0).
    pub payload: f64,
}

/// Table 1 joint limits in the upright-zero convention of §1, in rad and rad/s.
///
/// The plant only reports an excursion; it never clamps motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lower link-angle limits θ_min, rad.
    pub theta_min: [f64; 3],
    /// Upper link-angle limits θ_max, rad.
    pub theta_max: [f64; 3],
    /// Link-speed limits |θ̇| ≤ θ̇_max, rad/s.
    pub omega_max: [f64; 3],
}

impl Default for JointLimits {
    fn default() -> Self {
        Self::TABLE_1
    }
}

impl JointLimits {
    /// Table 1's limits.
    pub const TABLE_1: JointLimits = JointLimits {
        theta_min: [
            (-160f64).to_radians(),
            (-225f64).to_radians(),
            (-46f64).to_radians(),
        ],
        theta_max: [160f64.to_radians(), 45f64.to_radians(), 225f64.to_radians()],
        omega_max: [
            120f64.to_radians(),
            110f64.to_radians(),
            110f64.to_radians(),
        ],
    };

    /// Per joint: true when the link angle θ or speed θ̇ is outside its limit.
    ///
    /// Written as "not inside" so that a NaN state also counts as an excursion; without short
    /// circuit, so that the nine compares need no branch (it runs after every plant step).
    #[inline]
    pub fn excursion(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> [bool; 3] {
        core::array::from_fn(|i| {
            let inside = (theta[i] >= self.theta_min[i])
                & (theta[i] <= self.theta_max[i])
                & (omega[i].abs() <= self.omega_max[i]);
            !inside
        })
    }
}
