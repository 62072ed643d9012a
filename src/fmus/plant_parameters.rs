//! The plant's physical parameters (MODEL.md §5), declared once: the HydraulicManipulator carries
//! them as its own, the PismcController as its model of the plant. Each FMU places them at its
//! own value references and field ([`crate::fmi::declare::Shared`]); the defaults of
//! [`crate::plant::ArmParams`] and [`crate::plant::ActuatorParams`] are generated from the starts
//! here, so the physics and both XMLs cannot disagree.

use crate::fmi::declare::{real, Var};

/// In the order of the XML; a member's `vr` is its offset from the FMU's first value reference.
/// Paths are relative to a [`crate::plant::PlantParams`].
#[rustfmt::skip]
pub const PHYSICAL: &[Var] = &[
    real("m2", 0).parameter("arm.m2").unit("kg").min(0.0).start(17.4).about("Upper-arm mass m2 (>= 0)"),
    real("m3", 1).parameter("arm.m3").unit("kg").min(0.0).start(4.8).about("Forearm mass m3 (>= 0)"),
    real("l2", 2).parameter("arm.l2").unit("m").min(0.0).start(0.4318).about("Shoulder-to-elbow length l2 (>= 0)"),
    real("l3", 3).parameter("arm.l3").unit("m").min(0.0).start(0.4331).about("Elbow-to-wrist length l3 (>= 0)"),
    real("lc2", 4).parameter("arm.lc2").unit("m").min(0.0).start(0.068).about("Upper-arm COM distance from the shoulder lc2 (>= 0)"),
    real("lc3", 5).parameter("arm.lc3").unit("m").min(0.0).start(0.07).about("Forearm COM distance from the elbow lc3 (>= 0)"),
    real("I1", 6).parameter("arm.i1").unit("kg.m2").min(0.0).start(0.35).about("Link 1 inertia about the waist axis I1 (>= 0)"),
    real("Ia2", 7).parameter("arm.ia2").unit("kg.m2").min(0.0).start(0.13).about("Link 2 COM inertia along the link Ia2 (>= 0)"),
    real("In2", 8).parameter("arm.in2").unit("kg.m2").min(0.0).start(0.524).about("Link 2 COM inertia, in-plane normal In2 (>= 0)"),
    real("Ij2", 9).parameter("arm.ij2").unit("kg.m2").min(0.0).start(0.539).about("Link 2 COM inertia about the joint axis Ij2 (>= 0)"),
    real("Ia3", 10).parameter("arm.ia3").unit("kg.m2").min(0.0).start(0.0125).about("Link 3 COM inertia along the link Ia3 (>= 0)"),
    real("In3", 11).parameter("arm.in3").unit("kg.m2").min(0.0).start(0.066).about("Link 3 COM inertia, in-plane normal In3 (>= 0)"),
    real("Ij3", 12).parameter("arm.ij3").unit("kg.m2").min(0.0).start(0.066).about("Link 3 COM inertia about the joint axis Ij3 (>= 0)"),
    real("g0", 13).parameter("arm.g0").unit("m/s2").min(0.0).start(9.81).about("Gravitational acceleration g0 (>= 0)"),
    real("beta_e", 14).parameter("actuator.beta_e").unit("Pa").positive().start(6.9e8).about("Effective bulk modulus of the oil beta_e (> 0)"),
    real("Vt", 15).parameter("actuator.vt").unit("m3").positive().start(5e-5).about("Total compressed volume Vt (> 0)"),
    real("Kt", 16).parameter("actuator.kt").unit("m3/(s.Pa)").min(0.0).start(1e-12).about("Total leakage coefficient Kt (>= 0)"),
    real("Dm", 17).parameter("actuator.dm").unit("m3/rad").positive().start(1.6e-6).about("Motor displacement Dm (> 0)"),
    real("Jm", 18).parameter("actuator.jm").unit("kg.m2").positive().start(1e-3).about("Motor + gear inertia, motor side Jm (> 0)"),
    real("Bm", 19).parameter("actuator.bm").unit("N.m.s/rad").min(0.0).start(3e-3).about("Viscous damping, motor side Bm (>= 0)"),
    real("G", 20).parameter("actuator.g_spring").unit("N.m/rad").min(0.0).start(0.0).about("Torsional spring G (>= 0)"),
    real("Gn", 21).parameter("actuator.gn").unit("N.m/rad3").min(0.0).start(0.0).about("Cubic torsional spring Gn (>= 0)"),
    real("ng", 22).parameter("actuator.ng").unit("1").positive().start(0.1).about("Inverse gear ratio ng (theta = ng theta_m) (> 0)"),
    real("Cd", 23).parameter("actuator.cd").unit("1").positive().start(0.61).about("Valve discharge coefficient Cd (> 0)"),
    real("w", 24).parameter("actuator.w").unit("m").positive().start(2.4e-3).about("Valve area gradient w (> 0)"),
    real("rho", 25).parameter("actuator.rho").unit("kg/m3").positive().start(870.0).about("Oil density rho (> 0)"),
    real("Ps", 26).parameter("actuator.ps").unit("Pa").positive().start(21e6).about("Supply pressure Ps (> 0)"),
    real("Kv", 27).parameter("actuator.kv").unit("m/V").positive().start(5e-5).about("Spool displacement per volt Kv (> 0)"),
    real("u_max", 28).parameter("actuator.u_max").unit("V").positive().start(10.0).about("Valve command limit u_max (> 0)"),
];

/// The structs whose `Default` build.rs generates from [`PHYSICAL`]'s starts, by the first
/// segment of the members' paths.
pub const DEFAULTS_OF: &[(&str, &str)] = &[
    ("arm", "crate::plant::ArmParams"),
    ("actuator", "crate::plant::ActuatorParams"),
];
