//! One closed-loop run of the runner: the scenario of `hydro-pismc cosim` (law, payload, h,
//! t_end, master, start values by name) on two loaded FMUs, through the shared master.

use std::sync::Arc;
use std::time::Instant;

use crate::closed_loop::{Cosim, Master, Trace};
use crate::fmu::{Fmu, Instance};
use crate::initialized::{new_controller, InitializedControllers};

/// The most steps one run takes (its trace: [`Trace::ROW_BYTES`] a step).
pub const MAX_STEPS: usize = 50_000_000;

pub const LAWS: [(&str, i32); 3] = [("pismc_continuous", 1), ("pismc_sign", 2), ("ijc", 3)];

#[derive(Clone, Debug)]
pub struct Scenario {
    pub law: String,
    pub payload: f64,
    pub h: f64,
    pub t_end: f64,
    pub master: Master,
    /// Start values by name, as text (typed by the XML).
    pub plant: Vec<(String, String)>,
    pub controller: Vec<(String, String)>,
}

pub struct Timing {
    /// fmi2Instantiate, start values, setup and initialization of both (the controller designs
    /// itself here), or the plant's and the kept controller's restore.
    pub init_s: f64,
    /// The stepping loop alone.
    pub loop_s: f64,
}

/// What a batch of runs keeps from one run to the next: the controllers per setting and the last
/// trace's buffers (8.6 MB at 4 s and h = 1e-4, filled anew by every run).
#[derive(Default)]
pub struct Kept {
    pub controllers: InitializedControllers,
    spare: Option<Trace>,
}

impl Kept {
    /// Hands a finished run's trace back for the next run.
    pub fn recycle(&mut self, trace: Trace) {
        self.spare = Some(trace);
    }
}

/// One run. With `kept` (batch mode), the controller comes from the runs before with the same
/// settings when there is one ([`InitializedControllers`]) and the trace reuses a recycled one;
/// without, both are made afresh.
pub fn run(
    plant_fmu: &Arc<Fmu>,
    ctrl_fmu: &Arc<Fmu>,
    sc: &Scenario,
    mut kept: Option<&mut Kept>,
) -> Result<(Trace, Timing), String> {
    let law = LAWS
        .iter()
        .find(|(n, _)| *n == sc.law)
        .ok_or_else(|| {
            format!(
                "law must be one of pismc_continuous, pismc_sign, ijc, not {:?}",
                sc.law
            )
        })?
        .1;
    if !(sc.h > 0.0 && sc.h.is_finite() && sc.t_end >= 0.0 && sc.t_end.is_finite()) {
        return Err(format!(
            "h = {} and t_end = {} must be positive and finite",
            sc.h, sc.t_end
        ));
    }
    // The trace keeps every step's rows: refuse a run whose rows cannot be held, rather than
    // die allocating them (a tiny h overflows the capacity).
    let steps = Trace::steps(sc.h, sc.t_end);
    if steps > MAX_STEPS as f64 {
        return Err(format!(
            "t_end / h = {steps:e} steps: the runner keeps {} bytes of rows per step and takes at most {MAX_STEPS} steps ({:.1} GB); take a longer h or a shorter t_end",
            Trace::ROW_BYTES,
            (MAX_STEPS * Trace::ROW_BYTES) as f64 / 1e9
        ));
    }
    let started = Instant::now();
    let mut plant = Instance::new(plant_fmu, "plant")?;
    plant.set_by_name("payload", &format!("{:?}", sc.payload))?;
    for (k, v) in &sc.plant {
        plant.set_by_name(k, v)?;
    }
    plant.initialize(0.0)?;
    let mut fresh;
    let spare = kept.as_mut().and_then(|k| k.spare.take());
    let ctrl = match kept {
        Some(kept) => kept.controllers.get(ctrl_fmu, law, &sc.controller)?,
        None => {
            fresh = new_controller(ctrl_fmu, law, &sc.controller)?;
            &mut fresh
        }
    };
    let u_max = ctrl.get_real_by_name("u_max")?;
    let closed_loop = Cosim::cosim(sc.h, |n| plant.real_vr(n), |n| ctrl.real_vr(n))?;
    let mut trace = match spare {
        Some(spare) => spare.reused(sc.h, sc.t_end, u_max),
        None => Trace::new(sc.h, sc.t_end, u_max),
    };
    let init_s = started.elapsed().as_secs_f64();

    let started = Instant::now();
    closed_loop.record(sc.master, &mut plant.cs, &mut ctrl.cs, &mut trace)?;
    let loop_s = started.elapsed().as_secs_f64();
    Ok((trace, Timing { init_s, loop_s }))
}

#[cfg(test)]
mod tests {
    use super::LAWS;

    /// `law` is declared once with its items (src/fmus/pismc_controller/interface.rs); the XML
    /// lists them in the variable's description as `value = name (…)`: the runner's names must
    /// be those.
    #[test]
    fn the_law_names_are_the_declared_items() {
        for xml in [
            include_str!("../../modelDescription/PismcController.xml"),
            include_str!("../../modelDescription/PassThroughController.xml"),
        ] {
            let start = xml.find("name=\"law\"").expect("a law variable");
            let description = &xml[start..];
            let description =
                &description[description.find("description=\"").expect("described")..];
            let description = &description[..description.find("\">").expect("closed")];
            for (name, value) in LAWS {
                assert!(
                    description.contains(&format!("{value} = {name} (")),
                    "{name} = {value} is not among {description}"
                );
            }
            assert_eq!(
                description.matches(" = ").count(),
                LAWS.len(),
                "{description}"
            );
        }
    }
}
