//! The FMI layer's rules, checked on the plant FMU in-process: the standard's call sequence,
//! which variables may be set when, refusals that change nothing, and the FMU-state format.

mod common;
use common::vr_of;

use hydro_pismc::fmi::fmu_state::{Snapshot, FORMAT_VERSION};
use hydro_pismc::fmi::state_machine::FmiState;
use hydro_pismc::fmi::variables::ValueType;
use hydro_pismc::fmi::{FmuModel, FmuVariables, Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};

type P = HydraulicManipulator;

fn vr(name: &str) -> u32 {
    vr_of::<P>(name)
}

fn initialized() -> Instance<P> {
    common::initialized::<P>()
}

/// The instance's complete content, as bytes, to prove a refused call changed nothing.
fn fingerprint(i: &Instance<P>) -> Vec<u8> {
    i.snapshot("test").unwrap().encode().unwrap()
}

fn run_steps(i: &mut Instance<P>, n: usize, h: f64) {
    for _ in 0..n {
        let t = i.time();
        let u = [2.0 * (7.0 * t).sin(), -1.5 * (5.0 * t).cos(), 1.0];
        i.set_reals(&[vr("u[1]"), vr("u[2]"), vr("u[3]")], &u)
            .unwrap();
        i.do_step(t, h).unwrap();
    }
}

#[test]
fn calls_out_of_sequence_are_refused() {
    let mut i = Instance::<P>::new(Logger::silent());
    let mut out = [0.0];
    // Instantiated: no doStep, no get, no exitInitializationMode, no terminate.
    assert!(i.do_step(0.0, 1e-4).is_err());
    assert!(i.get_reals(&[vr("theta[1]")], &mut out).is_err());
    assert!(i.exit_initialization_mode().is_err());
    assert!(i.terminate().is_err());
    i.enter_initialization_mode().unwrap();
    // Initialization mode: setupExperiment and a second enter are refused; doStep too.
    assert!(i.setup_experiment(None, 0.0, None).is_err());
    assert!(i.enter_initialization_mode().is_err());
    assert!(i.do_step(0.0, 1e-4).is_err());
    i.exit_initialization_mode().unwrap();
    assert_eq!(i.state(), FmiState::StepComplete);
    assert!(i.exit_initialization_mode().is_err());
    i.terminate().unwrap();
    assert!(i.do_step(0.0, 1e-4).is_err());
    assert!(i.set_reals(&[vr("u[1]")], &[1.0]).is_err());
    // Terminated still allows reading results, and reset returns to the start values.
    i.get_reals(&[vr("theta[1]")], &mut out).unwrap();
    i.reset().unwrap();
    assert_eq!(i.state(), FmiState::Instantiated);
}

#[test]
fn fixed_parameters_are_settable_only_before_initialization_ends() {
    let mut i = Instance::<P>::new(Logger::silent());
    i.set_reals(&[vr("theta0[1]")], &[0.1]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_reals(&[vr("theta0[1]")], &[0.2]).unwrap();
    i.exit_initialization_mode().unwrap();
    let before = fingerprint(&i);
    assert!(i.set_reals(&[vr("theta0[1]")], &[0.3]).is_err());
    // Outputs are never settable.
    assert!(i.set_reals(&[vr("theta[1]")], &[1.0]).is_err());
    assert_eq!(before, fingerprint(&i));
    // Inputs are, and so is the tunable payload (a grasp mid-run, FMI 2.0 §4.2.4).
    i.set_reals(&[vr("u[2]")], &[1.0]).unwrap();
    i.set_reals(&[vr("payload")], &[6.0]).unwrap();
}

#[test]
fn refused_values_change_nothing_even_in_a_batch() {
    let mut i = initialized();
    run_steps(&mut i, 10, 1e-4);
    let before = fingerprint(&i);
    let u = [vr("u[1]"), vr("u[2]")];
    assert!(i.set_reals(&u, &[1.0, f64::NAN]).is_err());
    assert!(i.set_reals(&u, &[1.0, f64::INFINITY]).is_err());
    assert!(i.set_reals(&[vr("u[1]"), 9999], &[1.0, 1.0]).is_err());
    // A Real reference through the Boolean API is unknown there.
    assert!(i.set_booleans(&[vr("u[1]")], &[true]).is_err());
    assert!(i.do_step(i.time() + 1.0, 1e-4).is_err());
    assert!(i.do_step(i.time(), 0.0).is_err());
    assert!(i.do_step(i.time(), -1e-4).is_err());
    assert!(i.do_step(i.time(), f64::NAN).is_err());
    assert_eq!(before, fingerprint(&i));
    assert_eq!(
        i.state(),
        FmiState::StepComplete,
        "refusals do not poison the instance"
    );
}

/// fmi2SetReal memorises the references of a call it checked in full (`SetMemo`): a call that
/// repeats them is still refused for a bad value, by name, and one that changes a reference
/// takes the full check again. fmi2GetReal's memorised run (`GetMemo`) likewise.
#[test]
fn a_repeated_call_is_checked_as_fully_as_the_first() {
    let mut i = initialized();
    run_steps(&mut i, 3, 1e-4);
    let u = [vr("u[1]"), vr("u[2]"), vr("u[3]")];
    let before = fingerprint(&i);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = i.set_reals(&u, &[1.0, bad, 0.0]).unwrap_err();
        assert!(e.message.contains("u[2]"), "{}", e.message);
    }
    let e = i.set_reals(&[u[0], u[1], 9999], &[0.0; 3]).unwrap_err();
    assert!(e.message.contains("9999"), "{}", e.message);
    let e = i
        .set_reals(&[u[0], u[1], vr("theta[1]")], &[0.0; 3])
        .unwrap_err();
    assert!(e.message.contains("theta[1]"), "{}", e.message);
    assert_eq!(before, fingerprint(&i));
    // fmi2GetReal memorises runs of the Io block the same way: a repeated read sees new values,
    // and a changed reference is looked up again.
    let mut out = [0.0; 3];
    for x in [0.5, -0.25] {
        i.set_reals(&u, &[x, -x, 2.0 * x]).unwrap();
        i.get_reals(&u, &mut out).unwrap();
        assert_eq!(out, [x, -x, 2.0 * x]);
    }
    let e = i.get_reals(&[u[0], u[1], 9999], &mut out).unwrap_err();
    assert!(e.message.contains("9999"), "{}", e.message);
    i.get_reals(&[u[2], u[1], u[0]], &mut out).unwrap();
    assert_eq!(out, [-0.5, 0.25, -0.25]);
    i.terminate().unwrap();
    assert!(i.set_reals(&u, &[0.0; 3]).is_err());
}

/// A repeated write lands in each reference's own variable whether its slots are one run (an
/// array in order, written as one copy when it is 4 or more long), a run from the middle, or out
/// of order: the controller's nine state inputs, read back one by one.
#[test]
fn a_repeated_write_lands_in_each_references_own_variable() {
    type C = PismcController;
    let mut i = common::initialized::<C>();
    let names = ["theta_m", "omega_m", "alpha_m"]
        .iter()
        .flat_map(|base| (1..=3).map(move |k| format!("{base}[{k}]")));
    let all: Vec<u32> = names.map(|n| vr_of::<C>(&n)).collect();
    let reversed: Vec<u32> = all.iter().rev().copied().collect();
    for refs in [
        all.clone(),
        all[2..7].to_vec(),
        reversed,
        vec![all[4], all[1], all[8], all[0]],
        all[3..5].to_vec(),
        vec![all[6]],
    ] {
        for round in 0..3 {
            let values: Vec<f64> = (0..refs.len())
                .map(|k| 0.01 * (k + 1) as f64 - 0.03 * round as f64)
                .collect();
            i.set_reals(&all, &[0.09; 9]).unwrap();
            i.set_reals(&refs, &values).unwrap();
            i.set_reals(&refs, &values).unwrap();
            for &r in &all {
                let mut one = [f64::NAN];
                i.get_reals(&[r], &mut one).unwrap();
                let want = refs
                    .iter()
                    .position(|&x| x == r)
                    .map_or(0.09, |k| values[k]);
                assert_eq!(
                    one[0], want,
                    "references {refs:?}, round {round}, reference {r}"
                );
            }
        }
    }
}

/// A read of several arrays (the runner's logged outputs: runs of the `Io` block with gaps), or
/// with a variable outside the `Io` block, returns on every repeat what one-by-one reads return.
#[test]
fn a_repeated_read_of_several_arrays_matches_reads_one_by_one() {
    let mut i = initialized();
    let names = [
        "theta_m[1]",
        "theta_m[2]",
        "theta_m[3]",
        "omega_m[1]",
        "alpha_m[3]",
        "theta[1]",
        "theta[2]",
        "p_L[1]",
        "p_L[2]",
        "p_L[3]",
        "u[2]",
    ];
    let several: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut outside = several.clone();
    outside.insert(4, vr("p_tip[1]"));
    for refs in [&several, &outside] {
        for _ in 0..3 {
            run_steps(&mut i, 1, 1e-4);
            let mut out = vec![f64::NAN; refs.len()];
            i.get_reals(refs, &mut out).unwrap();
            i.get_reals(refs, &mut out).unwrap();
            for (&r, &got) in refs.iter().zip(&out) {
                let mut one = [f64::NAN];
                i.get_reals(&[r], &mut one).unwrap();
                assert_eq!(got.to_bits(), one[0].to_bits(), "reference {r}");
            }
        }
    }
}

#[test]
fn out_of_range_parameters_are_refused_by_name() {
    let mut i = Instance::<P>::new(Logger::silent());
    for (name, bad) in [
        ("payload", -1.0),
        ("payload", 10.5),
        ("beta_e", 0.0),
        ("Vt", -1e-5),
        ("Jm", 0.0),
        ("Dm", 0.0),
        ("Ps", -1.0),
        ("integrator.max_step", 0.0),
    ] {
        let err = i.set_reals(&[vr(name)], &[bad]).unwrap_err();
        assert!(
            err.message.contains(name),
            "message should name {name}: {err}"
        );
    }
    let mut out = [0.0];
    i.enter_initialization_mode().unwrap();
    i.get_reals(&[vr("payload")], &mut out).unwrap();
    assert_eq!(out[0], 0.0, "payload kept its start value");
}

/// In initialization mode with a pose it cannot hold: Ps = 10 bar cannot hold the horizontal
/// arm (it needs ~75 bar at 10 kg).
fn initializing_an_unholdable_pose() -> Instance<P> {
    let mut i = Instance::<P>::new(Logger::silent());
    i.set_reals(
        &[vr("payload"), vr("theta0[2]"), vr("Ps")],
        &[10.0, -std::f64::consts::FRAC_PI_2, 10e5],
    )
    .unwrap();
    i.enter_initialization_mode().unwrap();
    i
}

#[test]
fn a_pose_the_actuators_cannot_hold_is_refused_at_initialization() {
    let mut i = initializing_an_unholdable_pose();
    let err = i.exit_initialization_mode().unwrap_err();
    assert!(err.message.contains("theta0"), "{err}");
    assert_eq!(i.state(), FmiState::InitializationMode);
}

#[test]
fn an_unknown_reference_is_named_even_when_the_initial_values_cannot_be_computed() {
    let mut i = initializing_an_unholdable_pose();
    let mut out = [0.0; 2];
    // The preview of the outputs fails (see above); a known reference reports that ...
    let err = i
        .get_reals(&[vr("theta[1]"), vr("p_L[1]")], &mut out)
        .unwrap_err();
    assert!(err.message.contains("cannot be computed"), "{err}");
    // ... and an unknown one is named instead.
    let err = i.get_reals(&[vr("theta[1]"), 9_999], &mut out).unwrap_err();
    assert!(
        err.message.contains("unknown value reference 9999"),
        "{err}"
    );
}

#[test]
fn stop_time_is_enforced() {
    let mut i = Instance::<P>::new(Logger::silent());
    i.setup_experiment(None, 0.0, Some(2e-4)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 1e-4).unwrap();
    i.do_step(1e-4, 1e-4).unwrap();
    assert!(i.do_step(2e-4, 1e-4).is_err());
}

#[test]
fn fmu_state_round_trip_continues_bit_identically() {
    let mut a = initialized();
    run_steps(&mut a, 500, 1e-4);
    let blob = a.snapshot("test").unwrap().encode().unwrap();
    let mut b = Instance::<P>::new(Logger::silent());
    let restored = b.deserialize(&blob).unwrap();
    b.restore(&restored).unwrap();
    run_steps(&mut a, 500, 1e-4);
    run_steps(&mut b, 500, 1e-4);
    assert_eq!(fingerprint(&a), fingerprint(&b));
}

#[test]
fn every_corruption_of_a_state_is_rejected() {
    let mut a = initialized();
    run_steps(&mut a, 10, 1e-4);
    let blob = a.snapshot("test").unwrap().encode().unwrap();
    let i = Instance::<P>::new(Logger::silent());
    for byte in 0..blob.len() {
        for bit in 0..8 {
            let mut bad = blob.clone();
            bad[byte] ^= 1 << bit;
            assert!(
                i.deserialize(&bad).is_err(),
                "bit {bit} of byte {byte} flipped was accepted"
            );
        }
    }
    for len in 0..blob.len() {
        assert!(
            i.deserialize(&blob[..len]).is_err(),
            "truncation to {len} accepted"
        );
    }
    let mut longer = blob.clone();
    longer.push(0);
    assert!(i.deserialize(&longer).is_err());
    // An older format version.
    let mut old = blob.clone();
    old[8..12].copy_from_slice(&(FORMAT_VERSION - 1).to_le_bytes());
    let err = i.deserialize(&old).unwrap_err();
    assert!(err.message.contains("version"), "{err}");
    // The other FMU's state.
    let mut c = Instance::<PismcController>::new(Logger::silent());
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let foreign = c.snapshot("test").unwrap().encode().unwrap();
    let err = i.deserialize(&foreign).unwrap_err();
    assert!(err.message.contains("another model"), "{err}");
}

#[test]
fn a_well_formed_state_with_bad_values_is_rejected() {
    let a = initialized();
    let mut s: Snapshot<P> = a.snapshot("test").unwrap();
    let mut bad = Instance::<P>::new(Logger::silent());
    bad.set_reals(&[vr("payload")], &[3.0]).unwrap();
    // Smuggle an out-of-range payload past the setters by editing a snapshot's model.
    let mut model = s.model.clone();
    model.set_real(vr("payload"), -5.0);
    s.model = model;
    let blob = s.encode().unwrap();
    let err = bad.deserialize(&blob).unwrap_err();
    assert!(err.message.contains("payload"), "{err}");
}

#[test]
fn results_do_not_depend_on_how_the_run_is_cut() {
    // The same piecewise-constant input (changing every 4e-4 s) in 1e-4 and 4e-4 steps.
    let drive = |i: &mut Instance<P>, h: f64, n: usize| {
        for _ in 0..n {
            let t = i.time();
            let k = (t / 4e-4 + 1e-6).floor() * 4e-4;
            i.set_reals(
                &[vr("u[1]"), vr("u[2]")],
                &[(3.0 * k).sin(), 0.5 * (2.0 * k).cos()],
            )
            .unwrap();
            i.do_step(t, h).unwrap();
        }
    };
    let mut fine = initialized();
    let mut coarse = initialized();
    drive(&mut fine, 1e-4, 4000);
    drive(&mut coarse, 4e-4, 1000);
    let names = [
        "theta_m[1]",
        "theta_m[2]",
        "omega_m[1]",
        "omega_m[2]",
        "p_L[1]",
        "p_L[2]",
    ];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let (mut a, mut b) = ([0.0; 6], [0.0; 6]);
    fine.get_reals(&vrs, &mut a).unwrap();
    coarse.get_reals(&vrs, &mut b).unwrap();
    for k in 0..6 {
        let rel = (a[k] - b[k]).abs() / a[k].abs().max(1e-3);
        // integrator.max_step = 1e-4 in both: the sub-steps are the same, so only rounding differs.
        assert!(rel < 1e-9, "{}: {} vs {} ({rel:e})", names[k], a[k], b[k]);
    }
}

#[test]
fn instances_on_threads_match_sequential_runs() {
    let run = |payload: f64| {
        let mut i = Instance::<P>::new(Logger::silent());
        i.set_reals(&[vr("payload"), vr("theta0[2]")], &[payload, -0.5])
            .unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        run_steps(&mut i, 2000, 1e-4);
        fingerprint(&i)
    };
    let sequential: Vec<Vec<u8>> = (0..8).map(|k| run(k as f64)).collect();
    let threaded: Vec<Vec<u8>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8).map(|k| s.spawn(move || run(k as f64))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
}

#[test]
fn controller_instances_on_threads_match_sequential_runs() {
    type C = PismcController;
    let cvr = vr_of::<C>;
    let inputs: Vec<u32> = ["theta_m[1]", "theta_m[2]", "theta_m[3]", "omega_m[1]"]
        .iter()
        .map(|n| cvr(n))
        .collect();
    let run = |k: usize| {
        let mut i = Instance::<C>::new(Logger::silent());
        i.set_reals(&[cvr("nominal_payload")], &[k as f64]).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        for n in 0..3000 {
            let t = i.time();
            let x = (n as f64 * 1e-3 + k as f64).sin();
            i.set_reals(&inputs, &[x, -x, 0.5 * x, 3.0 * x]).unwrap();
            i.do_step(t, 1e-4).unwrap();
        }
        i.snapshot("test").unwrap().encode().unwrap()
    };
    let sequential: Vec<Vec<u8>> = (0..8).map(run).collect();
    let threaded: Vec<Vec<u8>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8).map(|k| s.spawn(move || run(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential.len(), 8);
    assert_eq!(sequential, threaded);
}

#[test]
fn an_initialization_whose_outputs_are_not_finite_is_refused() {
    // Found by the conformance suite (tests/conformance/misuse.py): theta0 = 1e200 rad keeps the
    // equilibrium state finite, but the held accelerations and torques are NaN. Initialization
    // used to succeed and hand out NaN; it is refused (and previewing it too) and the instance
    // stays in initialization mode, where the parameter can be corrected.
    let mut i = Instance::<P>::new(Logger::silent());
    i.set_reals(&[vr("theta0[1]")], &[1e200]).unwrap();
    i.enter_initialization_mode().unwrap();
    let mut out = [0.0];
    let err = i.get_reals(&[vr("tau[1]")], &mut out).unwrap_err();
    assert!(err.message.contains("cannot be computed"), "{err}");
    let err = i.exit_initialization_mode().unwrap_err();
    assert!(err.message.contains("at the start"), "{err}");
    assert_eq!(i.state(), FmiState::InitializationMode);
    i.set_reals(&[vr("theta0[1]")], &[0.5]).unwrap();
    i.exit_initialization_mode().unwrap();
    i.get_reals(&[vr("tau[1]")], &mut out).unwrap();
    assert!(out[0].is_finite());
}

/// fmi2GetXXX resolves each reference once: a Real input or a held Real output through the
/// generated `Io` slot table, every other variable (a Real output computed on read included)
/// through the model's getter. So `io_slot` must answer for every Real input, and for a Real
/// output exactly when its getter does not (each its own slot, covering the block), and every
/// getter exactly for the rest of its type.
fn getters_know_exactly_the_described_references<M: FmuModel>() {
    use hydro_pismc::fmi::variables::Causality;
    let model = M::new();
    let last = M::VARIABLES
        .iter()
        .map(|v| v.value_reference)
        .max()
        .unwrap();
    let mut slots = Vec::new();
    for vr in (0..=last + 3).chain([u32::MAX]) {
        let described = |t| M::lookup(t, vr).is_some();
        let causality = M::lookup(ValueType::Real, vr).map(|v| v.causality);
        let slot = M::io_slot(vr);
        let io = slot.is_some();
        let expected = match causality {
            Some(Causality::Input) => true,
            Some(Causality::Output) => model.get_real(vr).is_none(),
            _ => false,
        };
        assert_eq!(io, expected, "{}: Io slot of {vr}", M::MODEL_IDENTIFIER);
        slots.extend(slot);
        let (real, int, boolean) = (
            model.get_real(vr).is_some(),
            model.get_integer(vr).is_some(),
            model.get_boolean(vr).is_some(),
        );
        assert_eq!(
            real,
            described(ValueType::Real) && !io,
            "{}: Real {vr}",
            M::MODEL_IDENTIFIER
        );
        assert_eq!(
            int,
            described(ValueType::Integer),
            "{}: Integer {vr}",
            M::MODEL_IDENTIFIER
        );
        assert_eq!(
            boolean,
            described(ValueType::Boolean),
            "{}: Boolean {vr}",
            M::MODEL_IDENTIFIER
        );
    }
    slots.sort();
    assert_eq!(
        slots,
        (0..model.io().len()).collect::<Vec<_>>(),
        "{}: the Io slots are not one per input and output",
        M::MODEL_IDENTIFIER
    );
}

#[test]
fn every_getter_knows_exactly_the_references_its_model_description_has() {
    use hydro_pismc::fmus::pass_through::{PassThroughController, PassThroughPlant};
    getters_know_exactly_the_described_references::<HydraulicManipulator>();
    getters_know_exactly_the_described_references::<PismcController>();
    getters_know_exactly_the_described_references::<PassThroughPlant>();
    getters_know_exactly_the_described_references::<PassThroughController>();
}

/// The controller's outputs after exitInitializationMode are its sample at the start time (FMI 2.0:
/// outputs are defined once initialization is done), the same values its first doStep from the
/// same inputs computes and holds; only ξ differs, and it is not an output.
#[test]
fn the_controller_outputs_after_initialization_are_its_sample_at_the_start() {
    type C = PismcController;
    let cvr = vr_of::<C>;
    let names = |bases: &[&str]| -> Vec<u32> {
        bases
            .iter()
            .flat_map(|b| (1..=3).map(move |i| cvr(&format!("{b}[{i}]"))))
            .collect()
    };
    let inputs = names(&["theta_m", "omega_m", "alpha_m"]);
    let outputs = names(&["u", "sigma", "theta_d", "e"]);
    let x = [0.02, -0.01, 0.03, 0.1, 0.0, -0.2, 1.0, 2.0, -1.0];
    let mut c = Instance::<C>::new(Logger::silent());
    c.set_reals(&inputs, &x).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let mut at_init = [0.0; 12];
    c.get_reals(&outputs, &mut at_init).unwrap();
    c.do_step(0.0, 1e-3).unwrap();
    let mut after_step = [0.0; 12];
    c.get_reals(&outputs, &mut after_step).unwrap();
    assert_eq!(at_init, after_step);
    assert!(at_init[..3].iter().all(|u| *u != 0.0), "{at_init:?}");
}

/// Model Exchange through the memorised set and get paths: an input set in event mode and again
/// in continuous-time mode (another state: the full check runs) marks the derived values stale,
/// and the derivatives follow it; setting the same value again gives the same bits.
#[test]
fn model_exchange_inputs_follow_through_the_memorised_paths() {
    use hydro_pismc::fmi::instance::Interface;
    let mut i = Instance::<P>::of(Interface::ModelExchange, Logger::silent());
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    assert_eq!(i.state(), FmiState::EventMode);
    let u = [vr("u[1]"), vr("u[2]"), vr("u[3]")];
    let nx = <P as FmuVariables>::STATE_REFERENCES.len();
    let derivatives = |i: &mut Instance<P>, values: [f64; 3]| {
        i.set_reals(&u, &values).unwrap();
        let mut dx = vec![0.0; nx];
        i.get_derivatives(&mut dx).unwrap();
        let mut back = [0.0; 3];
        i.get_reals(&u, &mut back).unwrap();
        assert_eq!(back, values);
        dx.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    let a = derivatives(&mut i, [1.0, -2.0, 0.5]);
    assert_eq!(a, derivatives(&mut i, [1.0, -2.0, 0.5]));
    i.enter_continuous_time_mode().unwrap();
    let b = derivatives(&mut i, [-1.0, 2.0, 0.0]);
    assert_ne!(a, b);
    assert_eq!(a, derivatives(&mut i, [1.0, -2.0, 0.5]));
    assert!(i.set_reals(&u, &[f64::NAN, 0.0, 0.0]).is_err());
}
