//! The per-step FMU calls timed in batches (`cargo bench --bench batches`): for each, the fastest
//! and the median of 7 batches of 400,000 calls, in ns per call. On a shared machine the fastest
//! batch is the figure least disturbed by other tenants; criterion (`--bench fmu`) gives medians
//! with a setup per sample, which this machine's caches feel.
//!
//! It calls the ABI shims directly (`abi::get_real`, `abi::get_fmu_state`, `abi::free_fmu_state`):
//! the one bench with `unsafe` (README, "Where `unsafe` lives").

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![deny(clippy::multiple_unsafe_ops_per_block)]

mod common;

use std::hint::black_box;
use std::time::Instant;

use common::{copy, initialized, vrs};
use hydro_pismc::fmi::{abi, registry, Logger};
use hydro_pismc::fmi_sys::fmi2::{fmi2Component, fmi2FMUstate};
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

    let mut plant = initialized::<Plant>(&[("payload", 10.0)]);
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

    let mut controller = initialized::<Controller>(&[]);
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

    // The ABI's own cost per call: the same fmi2GetReal through the handle registry (lookup,
    // lock, panic guard, release); the difference to the line above is what a call pays for
    // sound handles and the busy check.
    let handle =
        registry::insert(copy(&controller), Logger::silent()).unwrap() as usize as fmi2Component;
    report(
        "PismcController fmi2GetReal (12 outputs) via the ABI",
        |_| {
            // SAFETY: `abi::get_real`'s contract: `outputs` holds 12 value references and `y`
            // room for 12 Reals, two distinct arrays.
            let s = unsafe {
                abi::get_real::<Controller>(handle, outputs.as_ptr(), 12, y.as_mut_ptr())
            };
            black_box(s);
        },
    );
    abi::free_instance::<Controller>(handle);

    // fmi2GetReal in initialization mode answers from the cached preview of the initial values
    // (issue 12, item 12): the first call computes it (the design and its certificate), the
    // rest read it.
    let mut init = hydro_pismc::fmi::Instance::<Controller>::new(Logger::silent());
    init.setup_experiment(None, 0.0, None).unwrap();
    init.enter_initialization_mode().unwrap();
    let started = Instant::now();
    init.get_reals(&outputs, &mut y).unwrap();
    let first = started.elapsed().as_secs_f64() * 1e9;
    report("PismcController fmi2GetReal in initialization mode", |_| {
        init.get_reals(black_box(&outputs), &mut y).unwrap();
        black_box(&y);
    });
    println!(
        "{:<52} {first:9.0} ns (the design, once)",
        "  its first call"
    );

    fmu_states();
}

/// fmi2SetFMUstate + fmi2FreeFMUstate per state with 10^5 states outstanding (issue 12, item 10):
/// the state registry's lookups must not grow with the number of states.
fn fmu_states() {
    const STATES: usize = 100_000;
    let plant = initialized::<Plant>(&[("payload", 10.0)]);
    let handle =
        registry::insert(copy(&plant), Logger::silent()).unwrap() as usize as fmi2Component;
    let mut states: Vec<fmi2FMUstate> = (0..STATES)
        .map(|_| {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: `abi::get_fmu_state`'s contract: `&mut s` points to an `fmi2FMUstate`,
            // NULL (a new state is asked for), used by nothing else during the call.
            assert_eq!(unsafe { abi::get_fmu_state::<Plant>(handle, &mut s) }, 0);
            s
        })
        .collect();
    let started = Instant::now();
    for s in states.iter_mut() {
        assert_eq!(abi::set_fmu_state::<Plant>(handle, *s), 0);
        // SAFETY: `abi::free_fmu_state`'s contract: `s` points to an `fmi2FMUstate` (one of this
        // instance's), used by nothing else during the call.
        assert_eq!(unsafe { abi::free_fmu_state::<Plant>(handle, s) }, 0);
    }
    let per_state = started.elapsed().as_secs_f64() * 1e9 / STATES as f64;
    println!(
        "{:<52} {per_state:7.1} ns per state",
        "fmi2SetFMUstate + fmi2FreeFMUstate (1e5 outstanding)"
    );
    abi::free_instance::<Plant>(handle);
}
