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

pub mod interface;

pub mod controller;
pub mod plant;

pub use controller::PassThroughController;
pub use plant::PassThroughPlant;
