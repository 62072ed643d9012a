//! The closed loop of MODEL.md §8 in-process (both models behind the same FMI layer the binaries
//! export, without the C ABI), checked against the reference results there.

use hydro_pismc::fmi::{Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};

fn vr<M: hydro_pismc::fmi::FmuModel>(name: &str) -> u32 {
    M::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

pub struct Run {
    pub max_error_deg: [f64; 3],
    pub final_error_deg: [f64; 3],
    pub total_variation_per_s: [f64; 3],
}

pub fn run(law: i32, payload: f64, h: f64, t_end: f64) -> Run {
    type P = HydraulicManipulator;
    type C = PismcController;
    let mut plant = Instance::<P>::new(Logger::silent());
    let mut ctrl = Instance::<C>::new(Logger::silent());
    plant.set_reals(&[vr::<P>("payload")], &[payload]).unwrap();
    ctrl.set_integers(&[vr::<C>("law")], &[law]).unwrap();
    for inst in [&mut plant as &mut dyn Init, &mut ctrl] {
        inst.init();
    }
    let x_out: Vec<u32> = ["theta_m", "omega_m", "alpha_m"]
        .iter()
        .flat_map(|b| (1..=3).map(move |i| format!("{b}[{i}]")))
        .collect::<Vec<_>>()
        .iter()
        .map(|n| vr::<P>(n))
        .collect();
    let x_in: Vec<u32> = ["theta_m", "omega_m", "alpha_m"]
        .iter()
        .flat_map(|b| (1..=3).map(move |i| format!("{b}[{i}]")))
        .collect::<Vec<_>>()
        .iter()
        .map(|n| vr::<C>(n))
        .collect();
    let u_out: Vec<u32> = (1..=3).map(|i| vr::<C>(&format!("u[{i}]"))).collect();
    let u_in: Vec<u32> = (1..=3).map(|i| vr::<P>(&format!("u[{i}]"))).collect();
    let e_out: Vec<u32> = (1..=3).map(|i| vr::<C>(&format!("e[{i}]"))).collect();
    let steps = (t_end / h).round() as usize;
    let mut x = [0.0; 9];
    let mut u = [0.0; 3];
    let mut u_prev: Option<[f64; 3]> = None;
    let mut e = [0.0; 3];
    let mut r = Run {
        max_error_deg: [0.0; 3],
        final_error_deg: [0.0; 3],
        total_variation_per_s: [0.0; 3],
    };
    for k in 0..steps {
        let t = k as f64 * h;
        plant.get_reals(&x_out, &mut x).unwrap();
        ctrl.set_reals(&x_in, &x).unwrap();
        ctrl.do_step(t, h).unwrap();
        ctrl.get_reals(&u_out, &mut u).unwrap();
        ctrl.get_reals(&e_out, &mut e).unwrap();
        for i in 0..3 {
            r.max_error_deg[i] = r.max_error_deg[i].max(e[i].abs().to_degrees());
            if let Some(p) = u_prev {
                r.total_variation_per_s[i] += (u[i] - p[i]).abs() / t_end;
            }
        }
        u_prev = Some(u);
        plant.set_reals(&u_in, &u).unwrap();
        plant.do_step(t, h).unwrap();
    }
    r.final_error_deg = e.map(|v| v.abs().to_degrees());
    r
}

trait Init {
    fn init(&mut self);
}
impl<M: hydro_pismc::fmi::FmuModel> Init for Instance<M> {
    fn init(&mut self) {
        self.setup_experiment(None, 0.0, None).unwrap();
        self.enter_initialization_mode().unwrap();
        self.exit_initialization_mode().unwrap();
    }
}

#[test]
#[ignore = "prints the §8 table; run with --ignored --nocapture"]
fn print_reference_table() {
    for law in [1, 2, 3] {
        for payload in [0.0, 10.0] {
            let r = run(law, payload, 1e-4, 4.0);
            println!(
                "law {law} payload {payload}: max {:?} final {:?} TV {:?}",
                r.max_error_deg, r.final_error_deg, r.total_variation_per_s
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
            sign10.total_variation_per_s[i] >= 100.0 * cont10.total_variation_per_s[i],
            "chattering joint {}: sign {} vs continuous {}",
            i + 1,
            sign10.total_variation_per_s[i],
            cont10.total_variation_per_s[i]
        );
        assert!(
            sign10.max_error_deg[i] <= 1.0,
            "sign law 10 kg joint {}: {}°",
            i + 1,
            sign10.max_error_deg[i]
        );
    }
}
