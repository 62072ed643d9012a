//! The FMUs' doStep and value exchange through the FMI layer (state machine, checks, held
//! outputs; no C ABI), and the whole 4 s closed loop at h = 1e-4 in-process, Gauss–Seidel as in
//! MODEL.md §8.

use std::hint::black_box;

mod common;

use common::{copy, vrs, Loop};
use criterion::{criterion_group, criterion_main, Criterion};
use hydro_pismc::fmi::FmuVariables;
use hydro_pismc::fmus::HydraulicManipulator;

fn bench(c: &mut Criterion) {
    let h = common::H;
    // Warm both up into the middle of the move so every term is live.
    let mut warm = Loop::new(10.0);
    for k in 0..10_000 {
        warm.step(k);
    }
    let t = 10_000.0 * h;

    let mut plant = copy(&warm.plant.0);
    c.bench_function("HydraulicManipulator doStep (h = 1e-4)", |b| {
        b.iter_batched_ref(
            || copy(&plant),
            |p| p.do_step(black_box(t), black_box(h)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    // The same step in a running simulation: one instance stepped on and on (its data stay in
    // cache, as in a co-simulation), the input a ±0.5 V square wave reversing every 0.2 s, so
    // the arm keeps moving; a fresh copy per batch of at most 4e4 steps (4 s) keeps the state in
    // the usual range. The bench above times the first step of a freshly copied instance.
    let u_in = vrs::<HydraulicManipulator>(&["u"]);
    c.bench_function("HydraulicManipulator doStep, running (h = 1e-4)", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            let mut done = 0;
            while done < iters {
                let n = (iters - done).min(40_000);
                let mut p = copy(&plant);
                let start = std::time::Instant::now();
                for k in 0..n {
                    let s = if (k / 2000) % 2 == 0 { 0.5 } else { -0.5 };
                    p.set_reals(&u_in, &[s, -s, s]).unwrap();
                    p.do_step(black_box(t + k as f64 * h), black_box(h))
                        .unwrap();
                }
                total += start.elapsed();
                done += n;
            }
            total
        })
    });
    let ctrl = copy(&warm.ctrl.0);
    c.bench_function("PismcController doStep (continuous law)", |b| {
        b.iter_batched_ref(
            || copy(&ctrl),
            |p| p.do_step(black_box(t), black_box(h)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });

    // The value exchange of one closed-loop step as the runner and cosim.run do it.
    let outputs = vrs::<HydraulicManipulator>(&["theta_m", "omega_m", "alpha_m", "theta", "p_L"]);
    c.bench_function("HydraulicManipulator fmi2GetReal (15 outputs)", |b| {
        let mut out = [0.0; 15];
        b.iter(|| plant.get_reals(black_box(&outputs), &mut out).unwrap())
    });
    // fmi2GetDirectionalDerivative of one seed direction (∂α/∂PL of the shoulder) and of the
    // whole state matrix's nine columns at once (what an implicit solver's Jacobian needs).
    let (alpha, p_l) = (
        vrs::<HydraulicManipulator>(&["alpha_m"]),
        vrs::<HydraulicManipulator>(&["p_L"]),
    );
    c.bench_function(
        "HydraulicManipulator fmi2GetDirectionalDerivative (1 seed)",
        |b| {
            let mut out = [0.0; 1];
            b.iter(|| {
                plant
                    .directional_derivative(black_box(&alpha[1..2]), &p_l[1..2], &[1.0], &mut out)
                    .unwrap()
            })
        },
    );
    let (derivatives, states) = (
        HydraulicManipulator::DERIVATIVE_REFERENCES,
        HydraulicManipulator::STATE_REFERENCES,
    );
    c.bench_function(
        "HydraulicManipulator fmi2GetDirectionalDerivative (9 x 1, per seed)",
        |b| {
            let mut out = [0.0; 9];
            b.iter(|| {
                plant
                    .directional_derivative(black_box(derivatives), &states[..1], &[1.0], &mut out)
                    .unwrap()
            })
        },
    );
    let mut ctrl_in = copy(&ctrl);
    let (x_in, x) = (warm.coupling.ctrl_in, [0.01; 9]);
    c.bench_function("PismcController fmi2SetReal (9 inputs)", |b| {
        b.iter(|| ctrl_in.set_reals(black_box(&x_in), black_box(&x)).unwrap())
    });

    let mut group = c.benchmark_group("closed loop");
    group.sample_size(10);
    group.bench_function("4 s at h = 1e-4, in-process, 10 kg", |b| {
        b.iter(|| {
            let mut l = Loop::new(10.0);
            for k in 0..40_000 {
                l.step(k);
            }
            l
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
