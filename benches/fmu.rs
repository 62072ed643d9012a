//! The FMUs' doStep and value exchange through the FMI layer (state machine, checks, held
//! outputs; no C ABI), and the whole 4 s closed loop at h = 1e-4 in-process, Gauss–Seidel as in
//! MODEL.md §8.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hydro_pismc::fmi::{FmuModel, Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};

fn vr<M: FmuModel>(name: &str) -> u32 {
    M::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .expect("variable")
        .value_reference
}

fn names(bases: &[&str]) -> Vec<String> {
    bases
        .iter()
        .flat_map(|b| (1..=3).map(move |i| format!("{b}[{i}]")))
        .collect()
}

fn initialized<M: FmuModel>(start: &[(&str, f64)]) -> Instance<M> {
    let mut i = Instance::<M>::new(Logger::silent());
    for (n, v) in start {
        i.set_reals(&[vr::<M>(n)], &[*v]).unwrap();
    }
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

struct Loop {
    plant: Instance<HydraulicManipulator>,
    ctrl: Instance<PismcController>,
    x_out: Vec<u32>,
    x_in: Vec<u32>,
    u_out: Vec<u32>,
    u_in: Vec<u32>,
}

impl Loop {
    fn new(payload: f64) -> Self {
        type P = HydraulicManipulator;
        type C = PismcController;
        let x = names(&["theta_m", "omega_m", "alpha_m"]);
        let u = names(&["u"]);
        Loop {
            plant: initialized::<P>(&[("payload", payload)]),
            ctrl: initialized::<C>(&[]),
            x_out: x.iter().map(|n| vr::<P>(n)).collect(),
            x_in: x.iter().map(|n| vr::<C>(n)).collect(),
            u_out: u.iter().map(|n| vr::<C>(n)).collect(),
            u_in: u.iter().map(|n| vr::<P>(n)).collect(),
        }
    }

    fn step(&mut self, k: usize, h: f64) {
        let t = k as f64 * h;
        let mut x = [0.0; 9];
        let mut u = [0.0; 3];
        self.plant.get_reals(&self.x_out, &mut x).unwrap();
        self.ctrl.set_reals(&self.x_in, &x).unwrap();
        self.ctrl.do_step(t, h).unwrap();
        self.ctrl.get_reals(&self.u_out, &mut u).unwrap();
        self.plant.set_reals(&self.u_in, &u).unwrap();
        self.plant.do_step(t, h).unwrap();
    }
}

fn bench(c: &mut Criterion) {
    let h = 1e-4;
    // Warm both up into the middle of the move so every term is live.
    let mut warm = Loop::new(10.0);
    for k in 0..10_000 {
        warm.step(k, h);
    }
    let t = 10_000.0 * h;

    let plant = copy(&warm.plant);
    c.bench_function("HydraulicManipulator doStep (h = 1e-4)", |b| {
        b.iter_batched_ref(
            || copy(&plant),
            |p| p.do_step(black_box(t), black_box(h)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    let ctrl = copy(&warm.ctrl);
    c.bench_function("PismcController doStep (continuous law)", |b| {
        b.iter_batched_ref(
            || copy(&ctrl),
            |p| p.do_step(black_box(t), black_box(h)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });

    // The value exchange of one closed-loop step as the runner and cosim.run do it.
    let outputs: Vec<u32> = names(&["theta_m", "omega_m", "alpha_m", "theta", "p_L"])
        .iter()
        .map(|n| vr::<HydraulicManipulator>(n))
        .collect();
    c.bench_function("HydraulicManipulator fmi2GetReal (15 outputs)", |b| {
        let mut out = [0.0; 15];
        b.iter(|| plant.get_reals(black_box(&outputs), &mut out).unwrap())
    });
    let mut ctrl_in = copy(&ctrl);
    let (x_in, x) = (warm.x_in.clone(), [0.01; 9]);
    c.bench_function("PismcController fmi2SetReal (9 inputs)", |b| {
        b.iter(|| ctrl_in.set_reals(black_box(&x_in), black_box(&x)).unwrap())
    });

    let mut group = c.benchmark_group("closed loop");
    group.sample_size(10);
    group.bench_function("4 s at h = 1e-4, in-process, 10 kg", |b| {
        b.iter(|| {
            let mut l = Loop::new(10.0);
            for k in 0..40_000 {
                l.step(k, h);
            }
            l
        })
    });
    group.finish();
}

/// An instance in the same state (through the layer's own FMU-state path).
fn copy<M: FmuModel>(i: &Instance<M>) -> Instance<M> {
    let mut c = Instance::new(Logger::silent());
    c.restore(&i.snapshot("bench").unwrap()).unwrap();
    c
}

criterion_group!(benches, bench);
criterion_main!(benches);
