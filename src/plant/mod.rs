//! The integrated link + electrohydraulic actuator model of MODEL.md §1–5. Plain Rust: no FFI.
//!
//! - [`params`]: §5 parameters and the Table 1 limits.
//! - [`arm`]: §2 rigid-link dynamics M, c, g (and Ĝ, ∂g/∂θ, the Christoffel C).
//! - [`actuator`]: §3 valve, flow gain and the third-order per-joint form.
//! - [`state`], [`dynamics`]: §4 the 9-state integrated plant.
//! - [`jacobian`]: the exact partials of θ̈m, ṖL, T, p_tip, v_tip (state, command, load).
//! - [`integrator`]: classical RK4 with equal sub-steps, and with an embedded error estimate.
//! - [`stiffness`]: a bound on the plant's fastest rate against RK4's stability limit.
//! - [`linalg`]: the small dense solves, on the stack.
//! - [`load`]: the wrist centre's position, velocity and Jacobian; external torques and tip force.
//! - `trig` (private): sin and cos of θ2 and θ3 in one pass, bit for bit libm's.
//! - `simulator` (private; [`Plant`] re-exported): the state, the held input and one step.

pub mod actuator;
pub mod arm;
pub mod dynamics;
pub mod integrator;
pub mod jacobian;
pub mod linalg;
pub mod load;
pub mod params;
pub mod state;
pub mod stiffness;

mod simulator;
mod trig;

pub use actuator::{flow_gain, pressure_saturated, spool_displacement, third_order, ThirdOrder};
pub use arm::{
    christoffel, coriolis, evaluate, gravity, gravity_hat, gravity_jacobian, mass_matrix,
    ArmCoefficients, ArmDynamics, PoseTrig,
};
pub use dynamics::{
    derivatives, equilibrium, link_torque, motor_acceleration, motor_acceleration_and_link_torque,
    pressure_rate, Dynamics, Valves,
};
pub use integrator::{integrate, integrate_controlled, rk4_step, substep_count, ErrorControl};
pub use jacobian::{in_nominal_coordinates, sparsity, PlantJacobian, PlantSparsity};
pub use load::{ExternalLoad, Reach};
pub use params::{ActuatorParams, ArmParams, JointLimits, PlantParams};
pub use simulator::{
    substep_budget, Plant, PlantError, PreparedStep, StepControl, StepReport, Stepped,
    MAX_SUBSTEP_BUDGET, MIN_SUBSTEP_BUDGET, SUBSTEPS_PER_SECOND,
};
pub use state::PlantState;
