//! fmi_drive: one FMU driven through the `fmi` crate (crates.io), a third-party importer, with
//! inputs and outputs as exact bits, so a run on one platform can be compared bit for bit with a
//! run on another (tests/python/test_platforms.py runs it natively and, cross-compiled for
//! x86_64-pc-windows-gnu, under Wine on the win64 binaries).
//!
//! ```text
//! fmi_drive FMU --h HEX --steps N [--stop HEX] [--set NAME=HEX]... --inputs A,B,.. --outputs X,Y,..
//! ```
//!
//! Every number is the 16-digit hex of an f64's bits. Standard input holds N + 1 lines of input
//! values (one per communication point k = 0..=N); for each k the driver sets them, writes one
//! line of output values, and, for k < N, calls fmi2DoStep(k·h, h). The call pattern of
//! `hydro_pismc.apps.reference.plant_open_loop`.

use std::io::{BufRead, Write};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

fn hex(s: &str) -> f64 {
    f64::from_bits(
        u64::from_str_radix(s, 16).unwrap_or_else(|e| panic!("{s:?}: not hex bits: {e}")),
    )
}

fn vrs(import: &Fmi2Import, names: &str) -> Vec<u32> {
    let vars = &import.model_description().model_variables.variables;
    names
        .split(',')
        .map(|n| {
            vars.iter()
                .find(|v| v.name == n)
                .unwrap_or_else(|| panic!("no variable {n:?}"))
                .value_reference
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let fmu = args
        .first()
        .expect("usage: fmi_drive FMU --h HEX --steps N ...");
    let (mut h, mut steps, mut stop) = (None, None, None);
    let (mut sets, mut inputs, mut outputs) = (Vec::new(), String::new(), String::new());
    let mut it = args[1..].iter();
    while let Some(flag) = it.next() {
        let v = it.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        match flag.as_str() {
            "--h" => h = Some(hex(v)),
            "--steps" => steps = Some(v.parse::<usize>().expect("--steps: a count")),
            "--stop" => stop = Some(hex(v)),
            "--set" => sets.push(v.split_once('=').expect("--set NAME=HEX")),
            "--inputs" => inputs = v.clone(),
            "--outputs" => outputs = v.clone(),
            _ => panic!("unknown option {flag:?}"),
        }
    }
    let (h, steps) = (h.expect("--h"), steps.expect("--steps"));
    let import: Fmi2Import = fmi::import::from_path(fmu).unwrap_or_else(|e| panic!("{fmu}: {e}"));
    let mut inst = import.instantiate_cs("fmi_drive", false, false).unwrap();
    inst.setup_experiment(None, 0.0, stop).unwrap();
    for (name, value) in &sets {
        inst.set_real(&vrs(&import, name), &[hex(value)]).unwrap();
    }
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let (u_vr, y_vr) = (vrs(&import, &inputs), vrs(&import, &outputs));
    let (mut u, mut y) = (vec![0.0f64; u_vr.len()], vec![0.0f64; y_vr.len()]);
    let stdin = std::io::stdin().lock();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut lines = stdin.lines();
    for k in 0..=steps {
        let line = lines
            .next()
            .unwrap_or_else(|| panic!("input line {k} missing"))
            .unwrap();
        for (x, s) in u.iter_mut().zip(line.split_whitespace()) {
            *x = hex(s);
        }
        inst.set_real(&u_vr, &u).unwrap();
        inst.get_real(&y_vr, &mut y).unwrap();
        let row: Vec<String> = y.iter().map(|x| format!("{:016x}", x.to_bits())).collect();
        writeln!(out, "{}", row.join(" ")).unwrap();
        if k < steps {
            inst.do_step(k as f64 * h, h, true).unwrap();
        }
    }
    out.flush().unwrap();
    inst.terminate().unwrap();
}
