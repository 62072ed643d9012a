//! The closed loop of MODEL.md §8 in-process (both models behind the same FMI layer the binaries
//! export, without the C ABI), driven by the runner's closed-loop master with the call pattern
//! and the metrics of `cosim.run`, checked against the reference results there.

mod common;

use common::layer::Layer;
use common::vr_of;
use hydro_pismc::fmi::{FmuModel, Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
use hydro_pismc_runner::closed_loop::{metrics, Cosim, Master, Metrics, Slave, Trace};

fn initialize<M: FmuModel>(mut i: Instance<M>) -> Layer<M> {
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    Layer(i)
}

/// Gauss–Seidel, controller first, at h for t_end: max, final |e| (deg) and TV(u)/t_f per joint.
pub fn run(law: i32, payload: f64, h: f64, t_end: f64) -> Metrics {
    type P = HydraulicManipulator;
    type C = PismcController;
    let mut plant = Instance::<P>::new(Logger::silent());
    let mut ctrl = Instance::<C>::new(Logger::silent());
    plant
        .set_reals(&[vr_of::<P>("payload")], &[payload])
        .unwrap();
    ctrl.set_integers(&[vr_of::<C>("law")], &[law]).unwrap();
    let (mut plant, mut ctrl) = (initialize(plant), initialize(ctrl));
    let mut u_max = [0.0];
    ctrl.get_reals(&[vr_of::<C>("u_max")], &mut u_max).unwrap();
    let closed_loop = Cosim::cosim(h, |n| Ok(vr_of::<P>(n)), |n| Ok(vr_of::<C>(n))).unwrap();
    let mut trace = Trace::new(h, t_end, u_max[0]);
    closed_loop
        .record(Master::GaussSeidel, &mut plant, &mut ctrl, &mut trace)
        .unwrap();
    metrics(&trace)
}

#[test]
#[ignore = "prints the §8 table; run with --ignored --nocapture"]
fn print_reference_table() {
    for law in [1, 2, 3] {
        for payload in [0.0, 10.0] {
            let r = run(law, payload, 1e-4, 4.0);
            println!(
                "law {law} payload {payload}: max {:?} final {:?} TV {:?}",
                r.max_error_deg, r.final_error_deg, r.tv_u_per_s
            );
        }
    }
}

/// Issue #3's acceptance bounds on the paper's study, in-process (the fmpy tests repeat them
/// through the binaries). Tolerances are the issue's; MODEL.md §8 gives the expected values.
#[test]
fn pismc_tracks_and_beats_ijc_at_both_payloads() {
    let h = 1e-4;
    let cont0 = run(1, 0.0, h, 4.0);
    let cont10 = run(1, 10.0, h, 4.0);
    let sign10 = run(2, 10.0, h, 4.0);
    let ijc0 = run(3, 0.0, h, 4.0);
    let ijc10 = run(3, 10.0, h, 4.0);
    for i in 0..3 {
        for (r, what) in [(&cont0, "0 kg"), (&cont10, "10 kg")] {
            assert!(
                r.max_error_deg[i] <= 0.5,
                "PISMC {what} joint {}: max {}°",
                i + 1,
                r.max_error_deg[i]
            );
            assert!(
                r.final_error_deg[i] <= 0.01,
                "PISMC {what} joint {}: final {}°",
                i + 1,
                r.final_error_deg[i]
            );
        }
        assert!(
            ijc0.max_error_deg[i] >= 5.0 * cont0.max_error_deg[i],
            "IJC 0 kg joint {}",
            i + 1
        );
        assert!(
            ijc10.max_error_deg[i] >= 5.0 * cont10.max_error_deg[i],
            "IJC 10 kg joint {}",
            i + 1
        );
        assert!(
            cont10.max_error_deg[i] <= 1.5 * cont0.max_error_deg[i],
            "payload sensitivity joint {}",
            i + 1
        );
        assert!(
            sign10.tv_u_per_s[i] >= 100.0 * cont10.tv_u_per_s[i],
            "chattering joint {}: sign {} vs continuous {}",
            i + 1,
            sign10.tv_u_per_s[i],
            cont10.tv_u_per_s[i]
        );
        assert!(
            sign10.max_error_deg[i] <= 1.0,
            "sign law 10 kg joint {}: {}°",
            i + 1,
            sign10.max_error_deg[i]
        );
    }
}
