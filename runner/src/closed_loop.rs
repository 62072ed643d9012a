//! The closed loop of `hydro_pismc.cosim.run` with the same call pattern (exact grid t_k = k·h;
//! Gauss–Seidel controller first, or Jacobi), the same logged signals, the same metrics as
//! `cosim.metrics` and the same CSV as `cosim.write_csv`.

use std::io::Write;
use std::sync::Arc;
use std::time::Instant;

use crate::fmu::{Fmu, Instance};

pub const LAWS: [(&str, i32); 3] = [("pismc_continuous", 1), ("pismc_sign", 2), ("ijc", 3)];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Master {
    GaussSeidel,
    Jacobi,
}

#[derive(Clone, Debug)]
pub struct Scenario {
    pub law: String,
    pub payload: f64,
    pub h: f64,
    pub t_end: f64,
    pub master: Master,
    /// Start values by name, as text (typed by the XML).
    pub plant: Vec<(String, String)>,
    pub controller: Vec<(String, String)>,
}

/// Per sample k: the plant's outputs at t_k (θm, ωm, αm, θ, p_L) and the controller's of
/// sample k (u, σ, θd, e): the rows `cosim.run` logs.
pub struct Trace {
    pub h: f64,
    pub t_end: f64,
    pub u_max: f64,
    pub plant: Vec<[f64; 15]>,
    pub ctrl: Vec<[f64; 12]>,
}

pub struct Timing {
    /// fmi2Instantiate, start values, setup and initialization of both (the controller designs
    /// itself here).
    pub init_s: f64,
    /// The stepping loop alone.
    pub loop_s: f64,
}

fn indexed(bases: &[&str]) -> Vec<String> {
    bases
        .iter()
        .flat_map(|b| (1..=3).map(move |i| format!("{b}[{i}]")))
        .collect()
}

pub fn run(
    plant_fmu: &Arc<Fmu>,
    ctrl_fmu: &Arc<Fmu>,
    sc: &Scenario,
) -> Result<(Trace, Timing), String> {
    let law = LAWS
        .iter()
        .find(|(n, _)| *n == sc.law)
        .ok_or_else(|| {
            format!(
                "law must be one of pismc_continuous, pismc_sign, ijc, not {:?}",
                sc.law
            )
        })?
        .1;
    if !(sc.h > 0.0 && sc.h.is_finite() && sc.t_end >= 0.0 && sc.t_end.is_finite()) {
        return Err(format!(
            "h = {} and t_end = {} must be positive and finite",
            sc.h, sc.t_end
        ));
    }
    let n = (sc.t_end / sc.h).round() as usize;
    let started = Instant::now();
    let mut plant = Instance::new(plant_fmu, "plant")?;
    let mut ctrl = Instance::new(ctrl_fmu, "controller")?;
    plant.set_by_name("payload", &format!("{:?}", sc.payload))?;
    for (k, v) in &sc.plant {
        plant.set_by_name(k, v)?;
    }
    ctrl.set_by_name("law", &law.to_string())?;
    for (k, v) in &sc.controller {
        ctrl.set_by_name(k, v)?;
    }
    plant.initialize(0.0)?;
    ctrl.initialize(0.0)?;
    let u_max = ctrl.get_real_by_name("u_max")?;

    let state = indexed(&["theta_m", "omega_m", "alpha_m"]);
    let plant_out = plant.real_vrs(&indexed(&["theta_m", "omega_m", "alpha_m", "theta", "p_L"]))?;
    let ctrl_in = ctrl.real_vrs(&state)?;
    let ctrl_out = ctrl.real_vrs(&indexed(&["u", "sigma", "theta_d", "e"]))?;
    let plant_in = plant.real_vrs(&indexed(&["u"]))?;
    // NaN-filled, which also touches every page now: a zero-filled buffer would come from
    // calloc as untouched pages, and the kernel's first-touch faults (≈ 2,000 for these 8.6 MB)
    // would land inside the timed loop. `cosim.run` fills its logs the same way, so the two
    // loop times compare like with like.
    let mut log_plant = vec![[f64::NAN; 15]; n];
    let mut log_ctrl = vec![[f64::NAN; 12]; n];
    let init_s = started.elapsed().as_secs_f64();

    let started = Instant::now();
    let h = sc.h;
    for k in 0..n {
        let t = k as f64 * h;
        let (py, cy) = (&mut log_plant[k], &mut log_ctrl[k]);
        plant.get_reals(&plant_out, py)?;
        match sc.master {
            Master::GaussSeidel => {
                ctrl.set_reals(&ctrl_in, &py[..9])?;
                ctrl.do_step(t, h)?;
                ctrl.get_reals(&ctrl_out, cy)?;
                plant.set_reals(&plant_in, &cy[..3])?;
                plant.do_step(t, h)?;
            }
            Master::Jacobi => {
                // Both step on the outputs of t_k: the plant still holds u_{k-1}.
                ctrl.set_reals(&ctrl_in, &py[..9])?;
                ctrl.do_step(t, h)?;
                plant.do_step(t, h)?;
                ctrl.get_reals(&ctrl_out, cy)?;
                plant.set_reals(&plant_in, &cy[..3])?;
            }
        }
    }
    let loop_s = started.elapsed().as_secs_f64();
    Ok((
        Trace {
            h,
            t_end: sc.t_end,
            u_max,
            plant: log_plant,
            ctrl: log_ctrl,
        },
        Timing { init_s, loop_s },
    ))
}

/// Radians to degrees as numpy's `degrees` computes it (`x * (180 / π)`, the quotient rounded
/// once), not `f64::to_degrees` (a correctly rounded constant that can differ by one ulp).
fn deg(x: f64) -> f64 {
    x * (180.0 / std::f64::consts::PI)
}

/// `cosim.metrics`: per joint max, RMS and final |θ − θd| (deg), TV(u)/t_f (V/s), time at the
/// valve limit (s).
pub struct Metrics {
    pub max_error_deg: [f64; 3],
    pub rms_error_deg: [f64; 3],
    pub final_error_deg: [f64; 3],
    pub tv_u_per_s: [f64; 3],
    pub time_at_limit_s: [f64; 3],
}

pub fn metrics(tr: &Trace) -> Metrics {
    let n = tr.ctrl.len();
    let mut m = Metrics {
        max_error_deg: [0.0; 3],
        rms_error_deg: [0.0; 3],
        final_error_deg: [f64::NAN; 3],
        tv_u_per_s: [0.0; 3],
        time_at_limit_s: [0.0; 3],
    };
    for i in 0..3 {
        let mut sq = 0.0;
        let mut at_limit = 0usize;
        for (k, row) in tr.ctrl.iter().enumerate() {
            let e = deg(row[9 + i]).abs();
            m.max_error_deg[i] = m.max_error_deg[i].max(e);
            sq += e * e;
            if row[i].abs() >= tr.u_max * (1.0 - 1e-12) {
                at_limit += 1;
            }
            if k > 0 {
                m.tv_u_per_s[i] += (row[i] - tr.ctrl[k - 1][i]).abs();
            }
        }
        m.rms_error_deg[i] = (sq / n as f64).sqrt();
        if let Some(last) = tr.ctrl.last() {
            m.final_error_deg[i] = deg(last[9 + i]).abs();
        }
        m.tv_u_per_s[i] /= tr.t_end;
        m.time_at_limit_s[i] = at_limit as f64 * tr.h;
    }
    m
}

/// A float as Python's `repr` writes it (shortest round trip; exponent form below 1e-4 and from
/// 1e16 on, with a signed two-digit exponent), so the CSV is byte for byte `cosim.write_csv`'s.
pub fn py_repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    if x == 0.0 {
        return if x.is_sign_negative() { "-0.0" } else { "0.0" }.into();
    }
    let sci = format!("{x:e}"); // shortest digits, e.g. "1.2345e-5"
    let (mantissa, exp) = sci.split_once('e').expect("{:e} has an exponent");
    let exp: i32 = exp.parse().expect("integer exponent");
    if (-4..16).contains(&exp) {
        let s = format!("{x}");
        if s.contains('.') {
            s
        } else {
            s + ".0"
        }
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mantissa}e{sign}{:02}", exp.abs())
    }
}

/// `cosim.write_csv`: t, θ, θd, e (deg), u, σ (V), p_L (bar).
pub fn write_csv(tr: &Trace, out: &mut dyn Write) -> std::io::Result<()> {
    let mut header = vec!["t".to_string()];
    for base in [
        "theta_deg",
        "theta_d_deg",
        "e_deg",
        "u_V",
        "sigma_V",
        "p_L_bar",
    ] {
        for i in 1..=3 {
            header.push(format!("{base}[{i}]"));
        }
    }
    // Python's csv module ends rows with \r\n.
    write!(out, "{}\r\n", header.join(","))?;
    let mut line = String::with_capacity(512);
    for (k, (p, c)) in tr.plant.iter().zip(&tr.ctrl).enumerate() {
        line.clear();
        line.push_str(&py_repr(k as f64 * tr.h));
        let cols = (9..12)
            .map(|j| deg(p[j]))
            .chain((6..9).map(|j| deg(c[j])))
            .chain((9..12).map(|j| deg(c[j])))
            .chain((0..6).map(|j| c[j]))
            .chain((12..15).map(|j| p[j] * 1e-5));
        for v in cols {
            line.push(',');
            line.push_str(&py_repr(v));
        }
        line.push_str("\r\n");
        out.write_all(line.as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::py_repr;

    #[test]
    fn floats_print_as_python_repr() {
        for (x, want) in [
            (0.0, "0.0"),
            (1.0, "1.0"),
            (-2.5, "-2.5"),
            (0.1, "0.1"),
            (1e-4, "0.0001"),
            (1.5e-5, "1.5e-05"),
            (-3.2e-11, "-3.2e-11"),
            (1e16, "1e+16"),
            (123456789012345.6, "123456789012345.6"),
            (2.0f64.powi(60), "1.152921504606847e+18"),
            (1e-300, "1e-300"),
            (0.30000000000000004, "0.30000000000000004"),
        ] {
            assert_eq!(py_repr(x), want, "{x:e}");
        }
    }
}
