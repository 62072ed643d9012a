//! A restored FMU state carries no forged derived data (issue 12, item 11): blobs edited at the
//! byte level, with the CRC-32 recomputed so that the format's checks pass, restore to what the
//! model derives from its parameters and state, not to the forged values.

mod common;
use common::{initialized, vr_of};

use hydro_pismc::fmi::{FmuModel, Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};

fn fingerprint<M: FmuModel>(i: &Instance<M>) -> Vec<u8> {
    i.snapshot("test").unwrap().encode().unwrap()
}

/// The blob's payload range (format in src/fmi/fmu_state.rs): magic 8, version 4, GUID length 2
/// + GUID, payload length 8, payload, CRC 4.
fn payload_range(blob: &[u8]) -> core::ops::Range<usize> {
    let guid = u16::from_le_bytes([blob[12], blob[13]]) as usize;
    let at = 14 + guid;
    let len = u64::from_le_bytes(blob[at..at + 8].try_into().unwrap()) as usize;
    at + 8..at + 8 + len
}

/// Recompute the trailing CRC-32 over everything before it, as a forger would.
fn reseal(blob: &mut [u8]) {
    let n = blob.len() - 4;
    let crc = crc32fast::hash(&blob[..n]);
    blob[n..].copy_from_slice(&crc.to_le_bytes());
}

/// Replace the one occurrence of `old`'s bytes in the payload by `new`'s.
fn forge_f64(blob: &mut [u8], old: f64, new: f64) {
    let range = payload_range(blob);
    let pattern = old.to_le_bytes();
    let hits: Vec<usize> = (range.start..range.end - 7)
        .filter(|&k| blob[k..k + 8] == pattern)
        .collect();
    assert_eq!(
        hits.len(),
        1,
        "{old} occurs {} times in the payload",
        hits.len()
    );
    blob[hits[0]..hits[0] + 8].copy_from_slice(&new.to_le_bytes());
    reseal(blob);
}

fn plant_steps(i: &mut Instance<HydraulicManipulator>, n: usize) {
    type P = HydraulicManipulator;
    let u = [vr_of::<P>("u[1]"), vr_of::<P>("u[2]"), vr_of::<P>("u[3]")];
    for _ in 0..n {
        let t = i.time();
        i.set_reals(&u, &[2.0 * (7.0 * t).sin(), -1.5, 1.0])
            .unwrap();
        i.do_step(t, 1e-4).unwrap();
    }
}

#[test]
fn a_forged_plant_output_is_recomputed_from_the_state() {
    type P = HydraulicManipulator;
    let mut a = initialized::<P>();
    plant_steps(&mut a, 200);
    let alpha = vr_of::<P>("alpha_m[1]");
    let mut held = [0.0];
    a.get_reals(&[alpha], &mut held).unwrap();
    let blob = fingerprint(&a);
    let mut forged = blob.clone();
    forge_f64(&mut forged, held[0], 4999.0);
    let mut b = Instance::<P>::new(Logger::silent());
    let restored = b.deserialize(&forged).unwrap();
    b.restore(&restored).unwrap();
    let mut got = [0.0];
    b.get_reals(&[alpha], &mut got).unwrap();
    assert_eq!(got[0].to_bits(), held[0].to_bits(), "published {}", got[0]);
    // The restored instance is the unforged one, and integrates like it.
    assert_eq!(fingerprint(&b), blob);
    plant_steps(&mut a, 100);
    plant_steps(&mut b, 100);
    assert_eq!(fingerprint(&a), fingerprint(&b));
}

#[test]
fn forged_plant_flags_are_recomputed() {
    type P = HydraulicManipulator;
    let a = initialized::<P>();
    let blob = fingerprint(&a);
    // The model is the payload's last field and its two flag arrays ([bool; 3] each) are the
    // model's last fields: set all six.
    let mut forged = blob.clone();
    let end = payload_range(&forged).end;
    forged[end - 6..end].copy_from_slice(&[1; 6]);
    reseal(&mut forged);
    let mut b = Instance::<P>::new(Logger::silent());
    let restored = b.deserialize(&forged).unwrap();
    b.restore(&restored).unwrap();
    let flags: Vec<u32> = ["limit_excursion", "pressure_saturated"]
        .iter()
        .flat_map(|f| (1..=3).map(move |j| vr_of::<P>(&format!("{f}[{j}]"))))
        .collect();
    let mut out = [true; 6];
    b.get_booleans(&flags, &mut out).unwrap();
    assert_eq!(out, [false; 6]);
    assert_eq!(fingerprint(&b), blob);
}

fn controller_steps(i: &mut Instance<PismcController>, n: usize) -> Vec<f64> {
    type C = PismcController;
    let x: Vec<u32> = ["theta_m", "omega_m", "alpha_m"]
        .iter()
        .flat_map(|b| (1..=3).map(move |j| vr_of::<C>(&format!("{b}[{j}]"))))
        .collect();
    let u = [vr_of::<C>("u[1]"), vr_of::<C>("u[2]"), vr_of::<C>("u[3]")];
    let mut out = Vec::new();
    for k in 0..n {
        let t = i.time();
        let s = 1e-3 * k as f64;
        i.set_reals(&x, &[s, 0.1, 0.0, -s, 0.0, 0.2, 0.5 * s, -0.1, 0.0])
            .unwrap();
        i.do_step(t, 1e-4).unwrap();
        let mut y = [0.0; 3];
        i.get_reals(&u, &mut y).unwrap();
        out.extend(y);
    }
    out
}

#[test]
fn a_forged_controller_design_is_re_derived_from_its_parameters() {
    type C = PismcController;
    let mut a = initialized::<C>();
    controller_steps(&mut a, 20);
    let blob = fingerprint(&a);
    let read = |i: &mut Instance<C>, name: &str| {
        let mut v = [0.0];
        i.get_reals(&[vr_of::<C>(name)], &mut v).unwrap();
        v[0]
    };
    let (alpha, gamma1) = (read(&mut a, "alpha"), read(&mut a, "gamma_effective[1]"));
    // The certificate's α (part of the design) and the switching gain in use, forged.
    let mut forged = blob.clone();
    forge_f64(&mut forged, alpha, 0.5);
    forge_f64(&mut forged, gamma1, 1e-3);
    let mut b = Instance::<C>::new(Logger::silent());
    let restored = b.deserialize(&forged).unwrap();
    b.restore(&restored).unwrap();
    assert_eq!(read(&mut b, "alpha").to_bits(), alpha.to_bits());
    assert_eq!(
        read(&mut b, "gamma_effective[1]").to_bits(),
        gamma1.to_bits()
    );
    // Outputs after restore are what the instance had, and it goes on like the original.
    assert_eq!(fingerprint(&b), blob);
    assert_eq!(controller_steps(&mut a, 50), controller_steps(&mut b, 50));
}

#[test]
fn a_forged_controller_gain_is_re_derived() {
    // 1/ng, held in the design so the sample need not divide: forged, the sample would scale
    // the desired state wrongly. It is the first 10.0 after the certificate's α in the payload.
    type C = PismcController;
    let mut a = initialized::<C>();
    controller_steps(&mut a, 5);
    let blob = fingerprint(&a);
    let mut v = [0.0];
    a.get_reals(&[vr_of::<C>("alpha")], &mut v).unwrap();
    let range = payload_range(&blob);
    let at = (range.start..range.end - 7)
        .find(|&k| blob[k..k + 8] == v[0].to_le_bytes())
        .unwrap();
    let inv_ng = (at..range.end - 7)
        .find(|&k| blob[k..k + 8] == 10.0f64.to_le_bytes())
        .expect("1/ng after the certificate");
    let mut forged = blob.clone();
    forged[inv_ng..inv_ng + 8].copy_from_slice(&20.0f64.to_le_bytes());
    reseal(&mut forged);
    let mut b = Instance::<C>::new(Logger::silent());
    let restored = b.deserialize(&forged).unwrap();
    b.restore(&restored).unwrap();
    assert_eq!(fingerprint(&b), blob);
    assert_eq!(controller_steps(&mut a, 50), controller_steps(&mut b, 50));
}
