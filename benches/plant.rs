//! Plant hot paths: one right-hand-side evaluation (with and without its per-step constants
//! prepared), one 1e-4 s co-simulation step (one RK4 step = four evaluations) and the exact
//! Jacobian of the right-hand side and outputs under a load.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hydro_pismc::plant::{derivatives, Dynamics, ExternalLoad, Plant, PlantJacobian, PlantParams};
use nalgebra::Vector3;

fn bench_plant(c: &mut Criterion) {
    let params = PlantParams {
        payload: 10.0,
        ..PlantParams::default()
    };
    let mut plant = Plant::at_rest(params, &Vector3::new(0.5, -1.2, 0.8));
    plant.u = Vector3::new(0.3, -0.2, 0.1);
    // Move off the exact equilibrium so every term is non-zero.
    plant.step(1e-2, 1e-4).unwrap();
    let state = plant.state;
    let u = plant.u;

    c.bench_function("derivatives", |b| {
        b.iter(|| derivatives(black_box(&params), black_box(&state), black_box(&u)))
    });
    let dynamics = Dynamics::new(&params);
    c.bench_function("Dynamics::derivatives (constants prepared)", |b| {
        b.iter(|| black_box(&dynamics).derivatives(black_box(&state), black_box(&u)))
    });
    c.bench_function("Plant::step(1e-4, 1e-4)", |b| {
        b.iter(|| {
            let mut p = black_box(plant);
            p.step(1e-4, 1e-4).unwrap();
            p.state
        })
    });
    // Every term of the Jacobian non-zero: a tip force and external torques too.
    let load = ExternalLoad {
        tau_ext: Vector3::new(5.0, -10.0, 3.0),
        f_tip: Vector3::new(20.0, -15.0, -40.0),
    };
    c.bench_function("PlantJacobian::at (loaded)", |b| {
        b.iter(|| {
            PlantJacobian::at(
                black_box(&params),
                black_box(&state),
                black_box(&u),
                black_box(&load),
            )
        })
    });
}

criterion_group!(benches, bench_plant);
criterion_main!(benches);
