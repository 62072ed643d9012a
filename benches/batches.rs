//! The per-step FMU calls timed in batches (`cargo bench --bench batches`): for each, the fastest
//! and the median of 7 batches of 400,000 calls, in ns per call. On a shared machine the fastest
//! batch is the figure least disturbed by other tenants; criterion (`--bench fmu`) gives medians
//! with a setup per sample, which this machine's caches feel.

mod common;

use std::hint::black_box;
use std::time::Instant;

use common::{copy, initialized, vrs};
use hydro_pismc::fmus::{HydraulicManipulator as Plant, PismcController as Controller};

const BATCHES: usize = 7;
const CALLS: usize = 400_000;
/// A 4 s run at h = 1e-4: the controller's and plant's time restarts every RUN steps.
const RUN: usize = 40_000;

fn report(what: &str, mut call: impl FnMut(usize)) {
    let mut batches: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let started = Instant::now();
            for k in 0..CALLS {
                call(k);
            }
            started.elapsed().as_secs_f64() * 1e9 / CALLS as f64
        })
        .collect();
    batches.sort_by(f64::total_cmp);
    println!(
        "{what:<52} min {:7.1} ns   median {:7.1} ns",
        batches[0],
        batches[BATCHES / 2]
    );
}

fn main() {
    let h = 1e-4;
    let time = |k: usize| (k % RUN) as f64 * h;
    let state = ["theta_m", "omega_m", "alpha_m"];

    let plant = initialized::<Plant>(&[("payload", 10.0)]);
    let mut p = copy(&plant);
    p.set_reals(&vrs::<Plant>(&["u"]), &[0.3, -0.2, 0.1])
        .unwrap();
    let start = copy(&p);
    report("HydraulicManipulator doStep (h = 1e-4)", |k| {
        if k % RUN == 0 {
            p = copy(&start);
        }
        p.do_step(black_box(time(k)), black_box(h)).unwrap();
    });
    let outputs = vrs::<Plant>(&["theta_m", "omega_m", "alpha_m", "theta", "p_L"]);
    let mut y = [0.0; 15];
    report("HydraulicManipulator fmi2GetReal (15 outputs)", |_| {
        plant.get_reals(black_box(&outputs), &mut y).unwrap();
        black_box(&y);
    });
    let inputs = vrs::<Plant>(&["u"]);
    let mut q = copy(&plant);
    report("HydraulicManipulator fmi2SetReal (3 inputs)", |_| {
        q.set_reals(black_box(&inputs), black_box(&[0.3, -0.2, 0.1]))
            .unwrap();
    });

    let controller = initialized::<Controller>(&[]);
    let mut c = copy(&controller);
    let x = vrs::<Controller>(&state);
    c.set_reals(&x, &[0.01; 9]).unwrap();
    let start = copy(&c);
    report("PismcController doStep (continuous law)", |k| {
        if k % RUN == 0 {
            c = copy(&start);
        }
        c.do_step(black_box(time(k)), black_box(h)).unwrap();
    });
    let outputs = vrs::<Controller>(&["u", "sigma", "theta_d", "e"]);
    let mut y = [0.0; 12];
    report("PismcController fmi2GetReal (12 outputs)", |_| {
        controller.get_reals(black_box(&outputs), &mut y).unwrap();
        black_box(&y);
    });
    let mut d = copy(&controller);
    report("PismcController fmi2SetReal (9 inputs)", |_| {
        d.set_reals(black_box(&x), black_box(&[0.01; 9])).unwrap();
    });
}
