//! The FMI 3.0 twins through a second FMI 3.0 importer: the Rust `fmi` crate (0.8) loads
//! dist/fmi3/*.fmu (modelDescription.xml parsed by its strict FMI 3.0 schema, the .so from
//! binaries/x86_64-linux through libloading) and runs the closed loop Gauss–Seidel, controller
//! first, for 0.5 s; every logged value equals the same loop run in-process on the FMI layer's
//! FMI 2.0 instances, bit for bit. (The crate's FMI 3.0 FMU-state calls are not usable in 0.8:
//! fmi3SetFMUState is compiled out there; tests/python/test_fmi3.py covers the state.)
//!
//! fmi-schema 0.8's strict FMI 3.0 parse has two gaps this description meets: it reads the
//! `<BaseUnit>` exponents of the ampere and the kelvin as `a` and `k` (the standard and its XSD:
//! `A`, `K`), and its `<Float64>` has no `unit` or `displayUnit` attribute, so it refuses any FMU
//! with a volt or a unit on a Float64 ([`the_fmi_crate_misreads_the_description`] keeps both
//! known). [`import`] therefore unpacks the FMU itself and hands the importer the XML with the two
//! exponents in its spelling and the Float64 unit attributes removed: the rest of the description
//! (arrays, ModelStructure, interfaces) goes through the strict schema unchanged, and the binaries
//! are the packaged ones.
//!
//! Needs `.venv/bin/hydro-pismc package --fmi3 --out dist` first (scripts/test.sh packages before
//! `cargo test`); a missing dist/fmi3/ is a failure, not a skip.

mod common;

use common::vr_of;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use hydro_pismc::fmi::{Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
use std::path::PathBuf;

const H: f64 = 1e-4;
const STEPS: usize = 5000; // 0.5 s
const STATE: [&str; 3] = ["theta_m", "omega_m", "alpha_m"];
const CTRL_OUT: [&str; 4] = ["u", "sigma", "theta_d", "e"];

fn packaged(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("dist")
        .join("fmi3")
        .join(name);
    assert!(
        path.is_file(),
        "{} is missing: run `.venv/bin/hydro-pismc package --fmi3 --out dist` (bash scripts/test.sh does) before cargo test",
        path.display()
    );
    path
}

/// The FMU unpacked into a temporary directory, imported with fmi-schema's spelling of the
/// BaseUnit exponents `A` and `K` (module docs).
fn import(name: &str) -> Fmi3Import {
    let file = std::fs::File::open(packaged(name)).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let dir = tempfile::Builder::new()
        .prefix("fmi3-twin")
        .tempdir()
        .unwrap();
    archive.extract(dir.path()).unwrap();
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    Fmi3Import::new(dir, &in_fmi_schema_spelling(&xml))
        .unwrap_or_else(|e| panic!("the fmi crate cannot import {name}: {e}"))
}

/// The description as fmi-schema 0.8 parses it (module docs): BaseUnit `A`, `K` as `a`, `k`; no
/// `unit`/`displayUnit` on Float64.
fn in_fmi_schema_spelling(xml: &str) -> String {
    let rewrite = |xml: &str, tag: &str, f: &dyn Fn(&str) -> String| -> String {
        let mut out = String::new();
        for (k, part) in xml.split(tag).enumerate() {
            if k > 0 {
                out.push_str(tag);
            }
            if k == 0 {
                out.push_str(part);
                continue;
            }
            let end = part.find('>').unwrap_or(part.len());
            let (attrs, rest) = part.split_at(end);
            out.push_str(&f(attrs));
            out.push_str(rest);
        }
        out
    };
    let drop_attr = |attrs: &str, name: &str| -> String {
        match attrs.find(&format!(" {name}=\"")) {
            Some(at) => {
                let value = at + name.len() + 3;
                let close = attrs[value..]
                    .find('"')
                    .map_or(attrs.len(), |c| value + c + 1);
                format!("{}{}", &attrs[..at], &attrs[close..])
            }
            None => attrs.to_string(),
        }
    };
    let units = rewrite(xml, "<BaseUnit", &|a| {
        a.replace(" A=\"", " a=\"").replace(" K=\"", " k=\"")
    });
    rewrite(&units, "<Float64 ", &|a| {
        drop_attr(&drop_attr(a, "displayUnit"), "unit")
    })
}

#[test]
fn the_fmi_crate_misreads_the_description() {
    // When these fail, fmi-schema reads the standard's spelling: drop the rewrite in `import`.
    let Err(err) = fmi::import::from_path::<Fmi3Import>(packaged("HydraulicManipulator.fmu"))
    else {
        panic!("fmi-schema 0.8 refuses BaseUnit A=")
    };
    assert!(
        err.to_string()
            .contains("unknown field \"A\" in element \"BaseUnit\""),
        "{err}"
    );
    let file = std::fs::File::open(packaged("HydraulicManipulator.fmu")).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let mut xml = String::new();
    std::io::Read::read_to_string(
        &mut archive.by_name("modelDescription.xml").unwrap(),
        &mut xml,
    )
    .unwrap();
    let units_only = xml.replace(" A=\"", " a=\"");
    let Err(err) = fmi::schema::deserialize::<fmi::schema::fmi3::Fmi3ModelDescription>(&units_only)
    else {
        panic!("fmi-schema 0.8 refuses Float64 unit=")
    };
    assert!(err.to_string().contains("unknown field \"unit\""), "{err}");
    // With both rewritten, the strict parse takes the rest as it is.
    let md = fmi::schema::deserialize::<fmi::schema::fmi3::Fmi3ModelDescription>(
        &in_fmi_schema_spelling(&xml),
    )
    .unwrap();
    assert_eq!(md.model_variables.len(), 49);
}

/// Value references by name from the importer's own parse, each an array's (or scalar's).
fn vrs(import: &Fmi3Import, names: &[&str]) -> Vec<u32> {
    let md = import.model_description();
    names
        .iter()
        .map(|n| {
            md.model_variables
                .iter_abstract()
                .find(|v| v.name() == *n)
                .unwrap_or_else(|| panic!("no variable {n}"))
                .value_reference()
        })
        .collect()
}

fn step(i: &mut InstanceCS, t: f64) {
    let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
    i.do_step(t, H, true, &mut ev, &mut term, &mut early, &mut last)
        .unwrap();
    assert!(!ev && !term && !early && last == t + H);
}

/// (plant outputs theta_m, omega_m, alpha_m, theta, p_L; controller outputs) per step.
type Log = Vec<(Vec<f64>, Vec<f64>)>;

fn through_the_fmi_crate(payload: f64, law: i32) -> Log {
    let (pi, ci) = (
        import("HydraulicManipulator.fmu"),
        import("PismcController.fmu"),
    );
    let mut plant = pi
        .instantiate_cs("plant", false, false, false, false, &[])
        .unwrap();
    let mut ctrl = ci
        .instantiate_cs("controller", false, false, false, false, &[])
        .unwrap();
    plant
        .set_float64(&vrs(&pi, &["payload"]), &[payload])
        .unwrap();
    ctrl.set_int32(&vrs(&ci, &["law"]), &[law]).unwrap();
    for i in [&mut plant, &mut ctrl] {
        i.enter_initialization_mode(None, 0.0, None).unwrap();
        i.exit_initialization_mode().unwrap();
    }
    let p_out = vrs(&pi, &["theta_m", "omega_m", "alpha_m", "theta", "p_L"]);
    let c_in = vrs(&ci, &STATE);
    let c_out = vrs(&ci, &CTRL_OUT);
    let p_in = vrs(&pi, &["u"]);
    let mut log = Vec::with_capacity(STEPS);
    let (mut po, mut co) = (vec![0.0; 15], vec![0.0; 12]);
    for k in 0..STEPS {
        let t = k as f64 * H;
        plant.get_float64(&p_out, &mut po).unwrap();
        ctrl.set_float64(&c_in, &po[..9]).unwrap();
        step(&mut ctrl, t);
        ctrl.get_float64(&c_out, &mut co).unwrap();
        plant.set_float64(&p_in, &co[..3]).unwrap();
        step(&mut plant, t);
        log.push((po.clone(), co.clone()));
    }
    log
}

fn in_process(payload: f64, law: i32) -> Log {
    type P = HydraulicManipulator;
    type C = PismcController;
    let elements = |names: &[&str], vr: fn(&str) -> u32| -> Vec<u32> {
        names
            .iter()
            .flat_map(|b| (1..=3).map(move |i| vr(&format!("{b}[{i}]"))))
            .collect()
    };
    let mut plant = Instance::<P>::new(Logger::silent());
    let mut ctrl = Instance::<C>::new(Logger::silent());
    plant
        .set_reals(&[vr_of::<P>("payload")], &[payload])
        .unwrap();
    ctrl.set_integers(&[vr_of::<C>("law")], &[law]).unwrap();
    plant.enter_initialization_mode().unwrap();
    plant.exit_initialization_mode().unwrap();
    ctrl.enter_initialization_mode().unwrap();
    ctrl.exit_initialization_mode().unwrap();
    let p_out = elements(
        &["theta_m", "omega_m", "alpha_m", "theta", "p_L"],
        vr_of::<P>,
    );
    let c_in = elements(&STATE, vr_of::<C>);
    let c_out = elements(&CTRL_OUT, vr_of::<C>);
    let p_in = elements(&["u"], vr_of::<P>);
    let mut log = Vec::with_capacity(STEPS);
    let (mut po, mut co) = (vec![0.0; 15], vec![0.0; 12]);
    for k in 0..STEPS {
        let t = k as f64 * H;
        plant.get_reals(&p_out, &mut po).unwrap();
        ctrl.set_reals(&c_in, &po[..9]).unwrap();
        ctrl.do_step(t, H).unwrap();
        ctrl.get_reals(&c_out, &mut co).unwrap();
        plant.set_reals(&p_in, &co[..3]).unwrap();
        plant.do_step(t, H).unwrap();
        log.push((po.clone(), co.clone()));
    }
    log
}

fn bits(log: &Log) -> Vec<u64> {
    log.iter()
        .flat_map(|(p, c)| p.iter().chain(c).map(|v| v.to_bits()))
        .collect()
}

#[test]
fn the_fmi_crate_runs_the_fmi3_closed_loop_as_the_layer_does() {
    for (payload, law) in [(10.0, 1), (0.0, 3)] {
        let a = through_the_fmi_crate(payload, law);
        let b = in_process(payload, law);
        assert_eq!(bits(&a), bits(&b), "payload {payload}, law {law}");
        assert!(a.last().unwrap().1[9..].iter().all(|e| e.abs() < 0.05));
    }
}
