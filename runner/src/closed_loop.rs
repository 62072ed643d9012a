//! The one closed-loop master of the Rust code: the native runner, the Rust tests and the benches
//! drive their FMU instances through it, with the call pattern of `hydro_pismc.cosim.run` (exact
//! grid t_k = k·h; Gauss–Seidel controller first, or Jacobi). Here too: the logged signals of
//! `cosim.run`, the metrics of `cosim.metrics` and the CSV of `cosim.write_csv`.

use std::io::Write;

/// An FMU instance (Co-Simulation, initialized) as the master drives it: reals in and out by
/// value reference, and steps. The runner's importer implements it, the tests and benches an
/// adapter of the in-process FMI layer.
pub trait Slave {
    type Error;
    /// fmi2GetReal: one value per reference.
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Self::Error>;
    /// fmi2SetReal: one value per reference.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Self::Error>;
    /// fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true).
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Self::Error>;
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Master {
    /// At t_k: the controller's inputs from the plant's outputs, the controller steps, its
    /// command goes to the plant, the plant steps.
    GaussSeidel,
    /// Both step on the outputs of t_k, then the command goes to the plant (one sample more
    /// delay: the plant steps on u_{k-1}).
    Jacobi,
}

/// The master of one coupling at step size h: every step reads NY plant outputs, of which the
/// first NX go to the controller's NX inputs, and NC controller outputs, of which the first NU go
/// to the plant's NU inputs. The counts are constants, so the exchange compiles to fixed-size
/// copies; the [`Master`] is an argument of each call, so a caller that names one (the benches)
/// or a whole run ([`ClosedLoop::run`]) compiles to that ordering alone, without a branch.
#[derive(Clone, Debug)]
pub struct ClosedLoop<const NY: usize, const NX: usize, const NC: usize, const NU: usize> {
    pub h: f64,
    pub plant_out: [u32; NY],
    pub ctrl_in: [u32; NX],
    pub ctrl_out: [u32; NC],
    pub plant_in: [u32; NU],
}

/// Value references of `names`, looked up by `vr`.
pub fn vrs<const N: usize>(
    names: [&str; N],
    vr: impl Fn(&str) -> Result<u32, String>,
) -> Result<[u32; N], String> {
    let mut out = [0; N];
    for (o, n) in out.iter_mut().zip(names) {
        *o = vr(n)?;
    }
    Ok(out)
}

impl<const NY: usize, const NX: usize, const NC: usize, const NU: usize>
    ClosedLoop<NY, NX, NC, NU>
{
    /// Communication step k, from t_k = k·h to t_k + h: the plant's outputs at t_k are left in
    /// `plant_row`, the controller's of sample k in `ctrl_row`. Always inlined: [`run`]'s loop
    /// then keeps the step's state in registers and branches on each call's status directly,
    /// instead of a call per step and its `Result` returned through memory.
    ///
    /// [`run`]: ClosedLoop::run
    #[inline(always)]
    pub fn step<P, C>(
        &self,
        master: Master,
        plant: &mut P,
        ctrl: &mut C,
        k: usize,
        plant_row: &mut [f64; NY],
        ctrl_row: &mut [f64; NC],
    ) -> Result<(), P::Error>
    where
        P: Slave,
        C: Slave<Error = P::Error>,
    {
        const { assert!(NX <= NY && NU <= NC) };
        let h = self.h;
        let t = k as f64 * h;
        plant.get_reals(&self.plant_out, plant_row)?;
        ctrl.set_reals(&self.ctrl_in, &plant_row[..NX])?;
        ctrl.do_step(t, h)?;
        match master {
            Master::GaussSeidel => {
                ctrl.get_reals(&self.ctrl_out, ctrl_row)?;
                plant.set_reals(&self.plant_in, &ctrl_row[..NU])?;
                plant.do_step(t, h)
            }
            Master::Jacobi => {
                // The plant still holds u_{k-1}.
                plant.do_step(t, h)?;
                ctrl.get_reals(&self.ctrl_out, ctrl_row)?;
                plant.set_reals(&self.plant_in, &ctrl_row[..NU])
            }
        }
    }

    /// Steps 0, 1, … (one per row pair), each step's outputs left in its rows.
    pub fn run<P, C>(
        &self,
        master: Master,
        plant: &mut P,
        ctrl: &mut C,
        plant_log: &mut [[f64; NY]],
        ctrl_log: &mut [[f64; NC]],
    ) -> Result<(), P::Error>
    where
        P: Slave,
        C: Slave<Error = P::Error>,
    {
        assert_eq!(plant_log.len(), ctrl_log.len(), "one row of each per step");
        let rows = plant_log.iter_mut().zip(ctrl_log).enumerate();
        // One loop per ordering: the step inlined with its master a constant.
        match master {
            Master::GaussSeidel => {
                for (k, (py, cy)) in rows {
                    self.step(Master::GaussSeidel, plant, ctrl, k, py, cy)?;
                }
            }
            Master::Jacobi => {
                for (k, (py, cy)) in rows {
                    self.step(Master::Jacobi, plant, ctrl, k, py, cy)?;
                }
            }
        }
        Ok(())
    }
}

/// The plant's state outputs, which are the controller's inputs.
pub const STATE: [&str; 9] = [
    "theta_m[1]",
    "theta_m[2]",
    "theta_m[3]",
    "omega_m[1]",
    "omega_m[2]",
    "omega_m[3]",
    "alpha_m[1]",
    "alpha_m[2]",
    "alpha_m[3]",
];
/// The command: the controller's first outputs, the plant's inputs.
pub const U: [&str; 3] = ["u[1]", "u[2]", "u[3]"];
/// The plant's outputs `cosim.run` logs: the state, θ, p_L.
pub const PLANT_LOGGED: [&str; 15] = [
    "theta_m[1]",
    "theta_m[2]",
    "theta_m[3]",
    "omega_m[1]",
    "omega_m[2]",
    "omega_m[3]",
    "alpha_m[1]",
    "alpha_m[2]",
    "alpha_m[3]",
    "theta[1]",
    "theta[2]",
    "theta[3]",
    "p_L[1]",
    "p_L[2]",
    "p_L[3]",
];
/// The controller's outputs `cosim.run` logs: u, σ, θd, e.
pub const CTRL_LOGGED: [&str; 12] = [
    "u[1]",
    "u[2]",
    "u[3]",
    "sigma[1]",
    "sigma[2]",
    "sigma[3]",
    "theta_d[1]",
    "theta_d[2]",
    "theta_d[3]",
    "e[1]",
    "e[2]",
    "e[3]",
];

/// The coupling of `cosim.run`: the logged outputs read, the state and the command exchanged.
pub type Cosim = ClosedLoop<15, 9, 12, 3>;

impl Cosim {
    /// `plant_vr` and `ctrl_vr` give each side's value reference of a Real variable by name.
    pub fn cosim(
        h: f64,
        plant_vr: impl Fn(&str) -> Result<u32, String>,
        ctrl_vr: impl Fn(&str) -> Result<u32, String>,
    ) -> Result<Self, String> {
        Ok(ClosedLoop {
            h,
            plant_out: vrs(PLANT_LOGGED, &plant_vr)?,
            ctrl_in: vrs(STATE, &ctrl_vr)?,
            ctrl_out: vrs(CTRL_LOGGED, &ctrl_vr)?,
            plant_in: vrs(U, &plant_vr)?,
        })
    }

    /// The whole run into `trace` (its rows set the number of steps).
    pub fn record<P, C>(
        &self,
        master: Master,
        plant: &mut P,
        ctrl: &mut C,
        trace: &mut Trace,
    ) -> Result<(), P::Error>
    where
        P: Slave,
        C: Slave<Error = P::Error>,
    {
        self.run(master, plant, ctrl, &mut trace.plant, &mut trace.ctrl)
    }
}

/// Per sample k: the plant's outputs at t_k ([`PLANT_LOGGED`]) and the controller's of sample k
/// ([`CTRL_LOGGED`]): the rows `cosim.run` logs.
pub struct Trace {
    pub h: f64,
    pub t_end: f64,
    pub u_max: f64,
    pub plant: Vec<[f64; 15]>,
    pub ctrl: Vec<[f64; 12]>,
}

/// A page as the kernel maps it on first touch (at least: larger pages are touched more often).
const PAGE: usize = 4096;

/// `n` rows of zeros with every page already touched. A zeroed buffer comes from calloc as
/// untouched pages, and the kernel's first-touch faults (≈ 2,000 for the 8.6 MB of a trace at 4 s
/// and h = 1e-4) would land inside the timed loop; `cosim.run` fills its logs beforehand, so the
/// two loop times compare like with like. One store per page does that without filling every row
/// (the loop writes each row anyway); its value is hidden from the compiler, which could
/// otherwise drop a store of zero into calloc's zeros.
fn touched_rows<const N: usize>(n: usize) -> Vec<[f64; N]> {
    let mut rows = vec![[0.0; N]; n];
    let per_page = (PAGE / std::mem::size_of::<[f64; N]>()).max(1);
    for row in rows.iter_mut().step_by(per_page) {
        row[0] = std::hint::black_box(0.0);
    }
    rows
}

impl Trace {
    /// Bytes of one step's rows (the plant's and the controller's).
    pub const ROW_BYTES: usize =
        std::mem::size_of::<[f64; 15]>() + std::mem::size_of::<[f64; 12]>();

    /// The steps, and rows, of a run of `t_end` in steps of `h`: round(t_end / h).
    pub fn steps(h: f64, t_end: f64) -> f64 {
        (t_end / h).round()
    }

    /// [`Trace::steps`] rows of zeros, their pages touched now ([`touched_rows`]).
    pub fn new(h: f64, t_end: f64, u_max: f64) -> Trace {
        let n = Self::steps(h, t_end) as usize;
        Trace {
            h,
            t_end,
            u_max,
            plant: touched_rows(n),
            ctrl: touched_rows(n),
        }
    }

    /// This trace's buffers for another run: its pages are touched already, so only rows it
    /// lacks are filled (with zeros). The rows it keeps hold the last run's values until
    /// overwritten, and a successful run overwrites every row (a failed run's trace is not read).
    pub fn reused(mut self, h: f64, t_end: f64, u_max: f64) -> Trace {
        let n = Self::steps(h, t_end) as usize;
        self.plant.resize(n, [0.0; 15]);
        self.ctrl.resize(n, [0.0; 12]);
        Trace {
            h,
            t_end,
            u_max,
            ..self
        }
    }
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
    // One pass over the rows, the three joints side by side, each joint's sums in row order as
    // `cosim.metrics` adds them; the sums in locals (registers), written to the result once.
    let limit = tr.u_max * (1.0 - 1e-12);
    let mut max = [0.0f64; 3];
    let mut sq = [0.0f64; 3];
    let mut tv = [0.0f64; 3];
    let mut at_limit = [0usize; 3];
    let mut final_error = [f64::NAN; 3];
    let mut add = |row: &[f64; 12]| {
        for i in 0..3 {
            let e = deg(row[9 + i]).abs();
            // f64::max(max, e) for a running maximum that is never NaN (it starts at 0): e
            // when larger, the maximum when not (NaN e included); one maxsd.
            max[i] = if e > max[i] { e } else { max[i] };
            sq[i] += e * e;
            at_limit[i] += usize::from(row[i].abs() >= limit);
        }
    };
    if let Some((first, rest)) = tr.ctrl.split_first() {
        add(first);
        let mut before = first;
        for row in rest {
            add(row);
            for i in 0..3 {
                tv[i] += (row[i] - before[i]).abs();
            }
            before = row;
        }
        for i in 0..3 {
            final_error[i] = deg(before[9 + i]).abs();
        }
    }
    let n = tr.ctrl.len() as f64;
    Metrics {
        max_error_deg: max,
        rms_error_deg: sq.map(|s| (s / n).sqrt()),
        final_error_deg: final_error,
        tv_u_per_s: tv.map(|v| v / tr.t_end),
        time_at_limit_s: at_limit.map(|c| c as f64 * tr.h),
    }
}

/// The CSV's columns, as `cosim.write_csv` names them: t, θ, θd, e (deg), u, σ (V), p_L (bar).
pub fn csv_header() -> Vec<String> {
    let mut header = vec!["t".to_string()];
    for base in [
        "theta_deg",
        "theta_d_deg",
        "e_deg",
        "u_V",
        "sigma_V",
        "p_L_bar",
    ] {
        header.extend((1..=3).map(|i| format!("{base}[{i}]")));
    }
    header
}

/// `cosim.write_csv`'s table: one row per sample ([`csv_header`]), each float in Rust's shortest
/// round-trip form (`{:?}`), so the file holds exactly the values `cosim.write_csv` writes for
/// the same run (its digits are Python's `repr`, which can differ in form: `1e-05` for `1e-5`).
pub fn write_csv<W: Write>(tr: &Trace, out: W) -> csv::Result<()> {
    // Python's csv module ends rows with \r\n.
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_writer(out);
    w.write_record(csv_header())?;
    let mut field = Vec::with_capacity(32);
    for (k, (p, c)) in tr.plant.iter().zip(&tr.ctrl).enumerate() {
        let cols = std::iter::once(k as f64 * tr.h)
            .chain((9..12).map(|j| deg(p[j])))
            .chain((6..9).map(|j| deg(c[j])))
            .chain((9..12).map(|j| deg(c[j])))
            .chain((0..6).map(|j| c[j]))
            .chain((12..15).map(|j| p[j] * 1e-5));
        for v in cols {
            field.clear();
            write!(field, "{v:?}")?;
            w.write_field(&field)?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every float comes back with its bits, the header and the row count as written.
    #[test]
    fn the_csv_holds_the_exact_values() {
        let awkward = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1e-4,
            1.5e-5,
            -3.2e-11,
            1e16,
            123456789012345.6,
            2.0f64.powi(60),
            1e-300,
            0.30000000000000004,
            f64::MIN_POSITIVE,
            f64::MAX,
        ];
        let (h, n) = (1e-4, awkward.len());
        let mut tr = Trace::new(h, n as f64 * h, 1.0);
        assert_eq!(tr.ctrl.len(), n);
        for (k, &x) in awkward.iter().enumerate() {
            tr.plant[k] = [x; 15];
            tr.ctrl[k] = [-x; 12];
        }
        let mut bytes = Vec::new();
        write_csv(&tr, &mut bytes).unwrap();
        assert!(bytes.ends_with(b"\r\n"));
        let mut r = csv::Reader::from_reader(&bytes[..]);
        assert_eq!(r.headers().unwrap(), csv_header());
        let rows: Vec<Vec<f64>> = r
            .records()
            .map(|rec| rec.unwrap().iter().map(|f| f.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), n);
        for (k, (row, &x)) in rows.iter().zip(&awkward).enumerate() {
            let want = [
                vec![k as f64 * h],
                vec![deg(x); 3],
                vec![deg(-x); 6],
                vec![-x; 6],
                vec![x * 1e-5; 3],
            ]
            .concat();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(row), bits(&want), "row {k}");
        }
    }
}
