//! One FMU instance: the state machine, value dispatch and FMU-state handling, in safe Rust.
//! The ABI shims in [`super::abi`] turn raw pointers into slices and call these methods; every
//! method checks the call order first and refuses bad arguments before it changes anything.

use super::fmu_state::{Snapshot, States};
use super::logging::{Category, Logger};
use super::model::FmuModel;
use super::state_machine::{allowed, Call, FmiState};
use super::variables::{Causality, ValueType, Variable};
use std::cell::OnceCell;
use std::mem::MaybeUninit;

/// How a successful call ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
}

pub use super::error::{Failure, Kind};

/// Where a getter puts one value: a `T` it overwrites, or a `MaybeUninit<T>` it initializes (an
/// output array of the C caller, whose elements the standard does not ask to be initialized, so
/// the ABI never views them as `T` before they are written).
pub trait OutSlot<T> {
    fn put(&mut self, value: T);
}

impl<T> OutSlot<T> for T {
    #[inline]
    fn put(&mut self, value: T) {
        *self = value;
    }
}

impl<T> OutSlot<T> for MaybeUninit<T> {
    #[inline]
    fn put(&mut self, value: T) {
        self.write(value);
    }
}

/// A communication point may differ from the instance's time by this many units in the last
/// place of that time (a master that sums its steps and one that multiplies them agree to a few
/// ulps), or by this fraction of the last step, whichever is larger; never by a fraction of |t|,
/// which at a Unix-epoch start time (1.7e9 s) would admit whole seconds.
const TIME_ULPS: f64 = 64.0;
const TIME_STEP_FRACTION: f64 = 1e-6;

/// fmi2SetReal keeps the `Io` slots of this many values from its check pass (a longer call looks
/// the rest up again).
const KEPT: usize = 16;

/// Which FMI 2.0 interface an instance was instantiated for (fmi2Instantiate's fmuType).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

/// What fmi2NewDiscreteStates reports (fmi2EventInfo).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

pub struct Instance<M: FmuModel> {
    pub log: Logger,
    interface: Interface,
    state: FmiState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    model: M,
    /// The FMU states this instance handed out and has not freed.
    pub states: States<M>,
    /// The last step size, for the communication-point tolerance.
    last_step: f64,
    /// What exitInitializationMode would compute from the values set so far: built by the first
    /// fmi2GetXXX in initialization mode, dropped by anything that changes the model.
    preview: OnceCell<Result<M, String>>,
    /// Model Exchange: the time, a continuous state or an input changed since the model last
    /// brought its derived values up to date ([`FmuModel::refresh`], at the next read).
    stale: bool,
    /// What the last fmi2SetReal call found about its references (see [`SetMemo`]).
    set_memo: SetMemo,
    /// The last fmi2GetReal call's references and their slots, when all are in the `Io` block.
    get_memo: GetMemo,
    /// Driven by the FMI 3.0 layer, whose own table ([`super::state_machine::allowed3`]) decides
    /// which interface's calls are admitted (FMI 3.0 lets a Co-Simulation instance read its
    /// continuous states and event indicators); FMI 2.0's interface check is then skipped.
    fmi3: bool,
}

/// The references of the last fmi2GetReal call whose variables all live in the `Io` block, as
/// runs of consecutive slots (an array's elements are one run; a master's logged outputs are
/// usually a few arrays): a call that repeats them copies the runs. The variable table is a
/// constant, so what one call found holds for every later one.
#[derive(Clone, Copy)]
struct GetMemo {
    /// 0: nothing memorised.
    len: usize,
    vrs: [u32; KEPT],
    /// (first slot, length) of each run, in the call's order.
    runs: [(u16, u16); KEPT],
    n_runs: usize,
}

impl GetMemo {
    const EMPTY: GetMemo = GetMemo {
        len: 0,
        vrs: [0; KEPT],
        runs: [(0, 0); KEPT],
        n_runs: 0,
    };

    /// The memorised references, exactly? (No early exit.)
    #[inline]
    fn admits(&self, vrs: &[u32]) -> bool {
        if vrs.len() != self.len || self.len == 0 || vrs.len() > KEPT {
            return false;
        }
        let n = vrs.len();
        if n < 4 {
            return vrs.iter().zip(&self.vrs).all(|(a, b)| a == b);
        }
        // Four at a time, the last four overlapping the others when `n` is not a multiple of
        // four: no scalar remainder loop.
        let four = |i: usize| vrs[i..i + 4] == self.vrs[i..i + 4];
        let mut same = four(n - 4);
        for i in (0..n - 4).step_by(4) {
            same &= four(i);
        }
        same
    }

    /// The memorised runs of `io` into `out` (whose length is the memorised one); false, having
    /// written part of `out` at most, if a run is not in `io` (never, for the same model type).
    #[inline]
    fn copy<S: OutSlot<f64>>(&self, io: &[f64], out: &mut [S]) -> bool {
        if self.n_runs == 1 {
            // One run (the usual case: one array), without the loop over runs.
            let base = usize::from(self.runs[0].0);
            let Some(src) = io.get(base..base + out.len()) else {
                return false;
            };
            for (o, &v) in out.iter_mut().zip(src) {
                o.put(v);
            }
            return true;
        }
        let mut at = 0;
        for &(base, len) in &self.runs[..self.n_runs.min(KEPT)] {
            let (base, len) = (usize::from(base), usize::from(len));
            let (Some(src), Some(dst)) = (io.get(base..base + len), out.get_mut(at..at + len))
            else {
                return false;
            };
            for (o, &v) in dst.iter_mut().zip(src) {
                o.put(v);
            }
            at += len;
        }
        true
    }

    /// Appends `slot` to the last run, or starts a run with it.
    #[inline]
    fn push(&mut self, i: usize, vr: u32, slot: u16) {
        self.vrs[i] = vr;
        match self.n_runs.checked_sub(1).map(|r| &mut self.runs[r]) {
            Some((base, len)) if usize::from(*base) + usize::from(*len) == usize::from(slot) => {
                *len += 1
            }
            _ => {
                self.runs[self.n_runs] = (slot, 1);
                self.n_runs += 1;
            }
        }
    }
}

/// The references of the last fmi2SetReal call whose variables all live in the `Io` block and
/// have no rule beyond [min, max], as its check pass resolved them, in the state it ran in: a
/// master passes the same references every step. A call with the same references in the same
/// state is known, settable and slotted as that one was, since the variable table is a
/// constant; only each value's range is tested (against the memo's finite bounds, the same
/// test as [`Variable::in_range`]). Any other call takes the full check pass.
#[derive(Clone, Copy)]
struct SetMemo {
    /// `None` before the first memorised call.
    state: Option<FmiState>,
    len: usize,
    vrs: [u32; KEPT],
    slots: [u16; KEPT],
    lo: [f64; KEPT],
    hi: [f64; KEPT],
    /// One of them feeds an output directly (`Variable::feeds_output`).
    feeds: bool,
    /// The first slot when the slots are one run of at least 4 (slot, slot + 1, …: an array's
    /// elements), so that the values are written as block copies ([`copy_short`]).
    run: Option<u16>,
}

impl SetMemo {
    const EMPTY: SetMemo = SetMemo {
        state: None,
        len: 0,
        vrs: [0; KEPT],
        slots: [Variable::NO_SLOT; KEPT],
        lo: [0.0; KEPT],
        hi: [0.0; KEPT],
        feeds: false,
        run: None,
    };

    /// Does this call repeat the memorised references in the memorised state, with every value
    /// finite and in its range? (No early exit: a few compares per value.)
    #[inline]
    fn admits(&self, state: FmiState, vrs: &[u32], values: &[f64]) -> bool {
        if self.state != Some(state) || vrs.len() != self.len || vrs.len() > KEPT {
            return false;
        }
        let mut ok = true;
        for i in 0..vrs.len().min(KEPT) {
            let v = values[i];
            ok &= (vrs[i] == self.vrs[i]) & (v >= self.lo[i]) & (v <= self.hi[i]);
        }
        ok
    }
}

/// `dst.copy_from_slice(src)` for the few values of one call (at most [`KEPT`]) as blocks of 8,
/// 8, 4, 2 and 1 values, each a fixed-size copy inlined: no call into the C library's memcpy,
/// whose vector stores the model's next reads would have to wait for.
#[inline(always)]
fn copy_short(dst: &mut [f64], src: &[f64]) {
    // The blocks add up to 23: every length up to 16 is a sum of them.
    const { assert!(KEPT <= 16) };
    let mut at = 0;
    copy_block::<8>(dst, src, &mut at);
    copy_block::<8>(dst, src, &mut at);
    copy_block::<4>(dst, src, &mut at);
    copy_block::<2>(dst, src, &mut at);
    copy_block::<1>(dst, src, &mut at);
}

/// `K` values from `at` on, if both slices have them; `at` moves past them.
#[inline(always)]
fn copy_block<const K: usize>(dst: &mut [f64], src: &[f64], at: &mut usize) {
    let d = dst
        .get_mut(*at..*at + K)
        .and_then(|d| <&mut [f64; K]>::try_from(d).ok());
    let s = src
        .get(*at..*at + K)
        .and_then(|s| <&[f64; K]>::try_from(s).ok());
    if let (Some(d), Some(s)) = (d, s) {
        *d = *s;
        *at += K;
    }
}

/// The spacing of doubles at `t` (an ulp).
fn ulp(t: f64) -> f64 {
    let t = t.abs();
    if t < f64::MIN_POSITIVE {
        return f64::from_bits(1);
    }
    f64::from_bits(t.to_bits() + 1) - t
}

/// The refusal of a value reference no variable of that type has (off the per-value path).
#[cold]
#[inline(never)]
fn unknown_reference<M: FmuModel>(function: &str, value_type: ValueType, vr: u32) -> Failure {
    Failure::error(format!(
        "{function}: unknown value reference {vr} (no {value_type:?} variable of {} has it)",
        M::MODEL_IDENTIFIER
    ))
}

#[cold]
#[inline(never)]
fn illegal_call(function: &str, state: FmiState) -> Failure {
    Failure::error(format!(
        "{function}: illegal call sequence: not allowed in state {state:?}"
    ))
}

#[cold]
#[inline(never)]
fn wrong_interface(function: &str, interface: Interface) -> Failure {
    Failure::error(format!(
        "{function}: illegal call sequence: not a function of {interface:?} (this instance's fmuType)"
    ))
}

#[cold]
#[inline(never)]
fn not_settable(function: &str, var: &Variable, state: FmiState) -> Failure {
    Failure::error(format!(
        "{function}: {} ({:?}, {:?}) cannot be set in state {state:?}",
        var.name, var.causality, var.variability
    ))
}

#[cold]
#[inline(never)]
fn refused(function: &str, reason: String) -> Failure {
    Failure::error(format!("{function}: {reason}; the value is unchanged"))
}

impl<M: FmuModel> Instance<M> {
    /// A new Co-Simulation instance with every variable at its XML start value.
    pub fn new(log: Logger) -> Self {
        Self::of(Interface::CoSimulation, log)
    }

    /// A new instance of `interface` (Model Exchange only for a model that declares it: the ABI
    /// refuses the others at fmi2Instantiate).
    pub fn of(interface: Interface, log: Logger) -> Self {
        Instance {
            log,
            interface,
            state: FmiState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            model: with_start_values(M::new()),
            states: States::default(),
            last_step: 0.0,
            preview: OnceCell::new(),
            stale: false,
            set_memo: SetMemo::EMPTY,
            get_memo: GetMemo::EMPTY,
            fmi3: false,
        }
    }

    /// This instance answers FMI 3.0 calls (see the `fmi3` field).
    pub fn for_fmi3(mut self) -> Self {
        self.fmi3 = true;
        self
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    pub fn state(&self) -> FmiState {
        self.state
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// After a panic inside a call nothing about the model can be trusted any more.
    pub fn poison(&mut self) {
        self.state = FmiState::Error;
    }

    /// The one place the state machine is enforced: the call's interface, then the table.
    #[inline]
    pub fn require(&self, call: Call, function: &str) -> Result<(), Failure> {
        let me = self.interface == Interface::ModelExchange;
        if !self.fmi3 && call.model_exchange().is_some_and(|of_me| of_me != me) {
            return Err(wrong_interface(function, self.interface));
        }
        if allowed(call, self.state) {
            Ok(())
        } else {
            Err(illegal_call(function, self.state))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), Failure> {
        self.require(Call::SetDebugLogging, "fmi2SetDebugLogging")?;
        let parsed = categories
            .iter()
            .map(|name| {
                Category::from_name(name)
                    .ok_or_else(|| format!("fmi2SetDebugLogging: unknown log category \"{name}\""))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if parsed.is_empty() {
            self.log.set_all(on);
        }
        for c in parsed {
            self.log.set(c, on);
        }
        Ok(())
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), Failure> {
        self.require(Call::SetupExperiment, "fmi2SetupExperiment")?;
        if !start_time.is_finite() {
            return Err(
                format!("fmi2SetupExperiment: startTime = {start_time} is not finite").into(),
            );
        }
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return Err(format!(
                    "fmi2SetupExperiment: stopTime = {stop} is before startTime = {start_time}"
                )
                .into());
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(format!(
                    "fmi2SetupExperiment: tolerance = {tol} must be positive and finite"
                )
                .into());
            }
        }
        self.model
            .set_tolerance(tolerance)
            .map_err(|e| format!("fmi2SetupExperiment: {e}"))?;
        self.preview.take();
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Failure> {
        self.require(Call::EnterInitializationMode, "fmi2EnterInitializationMode")?;
        self.preview.take();
        self.state = FmiState::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Failure> {
        self.require(Call::ExitInitializationMode, "fmi2ExitInitializationMode")?;
        // Not the cached preview: it was computed with a silent logger, and the initialization's
        // events and warnings are the host's to see.
        let model = self
            .initialized(&self.log)
            .map_err(|e| format!("fmi2ExitInitializationMode: {e}"))?;
        self.preview.take();
        self.model = model;
        self.time = self.start_time;
        self.state = match self.interface {
            Interface::CoSimulation => FmiState::StepComplete,
            Interface::ModelExchange => FmiState::EventMode,
        };
        Ok(())
    }

    /// The model initialized from the values set so far, on a copy. A parameter set whose
    /// computed values (outputs, calculated parameters) are not all finite is refused: an
    /// initialization that succeeds never hands out NaN or Inf.
    fn initialized(&self, log: &Logger) -> Result<M, String> {
        let mut model = self.model.clone();
        model.initialize(self.start_time, log)?;
        let computed = M::VARIABLES.iter().filter(|v| {
            v.value_type == ValueType::Real
                && matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                )
        });
        for v in computed {
            let value = value_of(&model, v)?;
            if !value.is_finite() {
                return Err(format!(
                    "{} would be {value} at the start (check the parameters)",
                    v.name
                ));
            }
        }
        Ok(model)
    }

    pub fn terminate(&mut self) -> Result<(), Failure> {
        self.require(Call::Terminate, "fmi2Terminate")?;
        self.state = FmiState::Terminated;
        Ok(())
    }

    pub fn reset(&mut self) -> Result<(), Failure> {
        self.require(Call::Reset, "fmi2Reset")?;
        self.preview.take();
        self.last_step = 0.0;
        self.model = with_start_values(M::new());
        self.state = FmiState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        Ok(())
    }

    fn lookup(
        &self,
        value_type: ValueType,
        vr: u32,
        function: &str,
    ) -> Result<&'static Variable, Failure> {
        M::lookup(value_type, vr).ok_or_else(|| unknown_reference::<M>(function, value_type, vr))
    }

    /// The model a getter reads: the instance's, or in initialization mode what
    /// exitInitializationMode would compute from the values set so far (FMI 2.0 §3.2.3),
    /// computed on a copy, once until the next change. Unknown references are refused first, so
    /// that the refusal names them rather than the preview.
    #[inline]
    fn readable(
        &mut self,
        value_type: ValueType,
        function: &str,
        vrs: &[u32],
    ) -> Result<&M, Failure> {
        self.refresh();
        if self.state != FmiState::InitializationMode {
            return Ok(&self.model);
        }
        self.preview_for(value_type, function, vrs)
    }

    /// [`Instance::readable`] in initialization mode (out of line: not the per-step path).
    #[cold]
    #[inline(never)]
    fn preview_for(
        &self,
        value_type: ValueType,
        function: &str,
        vrs: &[u32],
    ) -> Result<&M, Failure> {
        for &vr in vrs {
            self.lookup(value_type, vr, function)?;
        }
        Ok(self
            .preview
            .get_or_init(|| self.initialized(&Logger::silent()))
            .as_ref()
            .map_err(|e| format!("{function}: the initial values cannot be computed yet: {e}"))?)
    }

    /// Refuses the call at the first unknown reference (the outputs are then undefined, as the
    /// standard has it for fmi2Error).
    fn get_values<T, S: OutSlot<T>>(
        &mut self,
        value_type: ValueType,
        function: &str,
        vrs: &[u32],
        out: &mut [S],
        get: impl Fn(&M, u32) -> Option<T>,
    ) -> Result<(), Failure> {
        self.require(Call::Get, function)?;
        let model = self.readable(value_type, function, vrs)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            o.put(get(model, vr).ok_or_else(|| unknown_reference::<M>(function, value_type, vr))?);
        }
        Ok(())
    }

    /// Into `f64`s, or into the C caller's output array seen as `MaybeUninit<f64>` (the ABI's
    /// fmi2GetReal: the standard does not ask the caller to initialize it). An input or output
    /// is one table load and a copy from the `Io` block; any other Real goes through the
    /// model's getter, out of line.
    pub fn get_reals<S: OutSlot<f64>>(
        &mut self,
        vrs: &[u32],
        out: &mut [S],
    ) -> Result<(), Failure> {
        const F: &str = "fmi2GetReal";
        self.require(Call::Get, F)?;
        self.refresh();
        let model = if self.state == FmiState::InitializationMode {
            self.preview_for(ValueType::Real, F, vrs)?
        } else {
            &self.model
        };
        let io = model.io();
        let n = vrs.len().min(out.len());
        if self.get_memo.admits(&vrs[..n]) && self.get_memo.copy(io, &mut out[..n]) {
            return Ok(());
        }
        // One value at a time, noting whether every reference has an `Io` slot.
        let mut memo = GetMemo {
            len: n,
            ..GetMemo::EMPTY
        };
        let mut memorable = n <= KEPT;
        for (i, (o, &vr)) in out.iter_mut().zip(vrs).enumerate() {
            let slot = M::io_slot(vr);
            o.put(match slot.and_then(|slot| io.get(slot)) {
                Some(&v) => v,
                None => match held_real(model, vr) {
                    Some(v) => v,
                    None => return Err(unknown_reference::<M>(F, ValueType::Real, vr)),
                },
            });
            if memorable {
                match slot.and_then(|s| u16::try_from(s).ok()) {
                    Some(s) if usize::from(s) < io.len() => memo.push(i, vr, s),
                    _ => memorable = false,
                }
            }
        }
        if memorable && n > 0 {
            self.get_memo = memo;
        }
        Ok(())
    }

    pub fn get_integers(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Failure> {
        self.get_values(
            ValueType::Integer,
            "fmi2GetInteger",
            vrs,
            out,
            M::get_integer,
        )
    }

    pub fn get_booleans(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Failure> {
        self.get_values(
            ValueType::Boolean,
            "fmi2GetBoolean",
            vrs,
            out,
            M::get_boolean,
        )
    }

    /// Checks every (reference, value) pair — known, settable now, finite, in range, and the
    /// model's own rule — and only then writes them all, so a refused call changes nothing.
    fn set_values<T: Copy + Into<Number>>(
        &mut self,
        value_type: ValueType,
        function: &str,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&M, u32, T) -> Result<(), String>,
        set: impl Fn(&mut M, u32, T),
    ) -> Result<(), Failure> {
        let call = match value_type {
            ValueType::Real => Call::Set,
            _ => Call::SetDiscrete,
        };
        self.require(call, function)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let var = self.lookup(value_type, vr, function)?;
            if !var.settable_in(self.state) {
                return Err(not_settable(function, var, self.state));
            }
            let number = value.into().0;
            if !var.in_range(number) {
                return Err(refused(function, var.range_error(number)));
            }
            // Inputs are checked against [min, max] only (see `FmuModel::check_real`).
            if var.causality != Causality::Input {
                if let Err(e) = check(&self.model, vr, value) {
                    return Err(refused(function, e));
                }
            }
        }
        if !vrs.is_empty() {
            self.values_changed();
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            set(&mut self.model, vr, value);
        }
        Ok(())
    }

    /// fmi2SetReal: `Instance::set_values`'s checks and all-or-nothing write, specialised for
    /// the per-step path. The check pass keeps the `Io` slot of each of the first `KEPT`
    /// values from the variable it has loaded, so the write pass does not look them up again.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Failure> {
        const F: &str = "fmi2SetReal";
        self.require(Call::Set, F)?;
        let n = vrs.len().min(values.len());
        if n == 0 {
            return Ok(());
        }
        let (vrs, values) = (&vrs[..n], &values[..n]);
        let feeds = if self.set_memo.admits(self.state, vrs, values) {
            self.values_changed();
            // The memo holds only slots inside the `Io` block (`set_reals_checked`).
            let io = self.model.io_mut();
            let run = self.set_memo.run.map(usize::from);
            if let Some(dst) = run.and_then(|base| io.get_mut(base..base + values.len())) {
                copy_short(dst, values);
            } else {
                for (&value, &slot) in values.iter().zip(&self.set_memo.slots) {
                    if let Some(v) = io.get_mut(usize::from(slot)) {
                        *v = value;
                    }
                }
            }
            self.set_memo.feeds
        } else {
            self.set_reals_checked(vrs, values)?
        };
        // Outputs that depend directly on a written input follow it now (a constant branch: no
        // cost for a model without direct feedthrough); in Model Exchange at the next read.
        if M::DIRECT_FEEDTHROUGH && feeds && !self.in_model_exchange_mode() {
            self.model.inputs_changed();
        }
        Ok(())
    }

    /// fmi2SetReal's full check pass, then the write; the references are memorised for the next
    /// call when they qualify ([`SetMemo`]). Whether a written input feeds an output directly.
    #[inline(never)]
    fn set_reals_checked(&mut self, vrs: &[u32], values: &[f64]) -> Result<bool, Failure> {
        const F: &str = "fmi2SetReal";
        let n = vrs.len();
        let split = n.min(KEPT);
        let ((head_vrs, tail_vrs), (head_values, tail_values)) =
            (vrs.split_at(split), values.split_at(split));
        let mut memo = SetMemo {
            state: Some(self.state),
            len: n,
            ..SetMemo::EMPTY
        };
        let mut memorable = n <= KEPT;
        for (i, (&vr, &value)) in head_vrs.iter().zip(head_values).enumerate() {
            let var = self.check_real_value(F, vr, value)?;
            memorable &= usize::from(var.io_slot) < self.model.io().len() && !var.checked;
            memo.feeds |= var.feeds_output;
            memo.vrs[i] = vr;
            memo.slots[i] = var.io_slot;
            memo.lo[i] = var.lo;
            memo.hi[i] = var.hi;
        }
        for (&vr, &value) in tail_vrs.iter().zip(tail_values) {
            memo.feeds |= self.check_real_value(F, vr, value)?.feeds_output;
        }
        self.values_changed();
        for ((&vr, &value), &slot) in head_vrs.iter().zip(head_values).zip(&memo.slots) {
            write_real(&mut self.model, slot, vr, value);
        }
        for (&vr, &value) in tail_vrs.iter().zip(tail_values) {
            let slot = M::lookup(ValueType::Real, vr).map_or(Variable::NO_SLOT, |v| v.io_slot);
            write_real(&mut self.model, slot, vr, value);
        }
        if memorable {
            let first = memo.slots[0];
            let consecutive =
                (0..split).all(|i| usize::from(memo.slots[i]) == usize::from(first) + i);
            // A shorter run is written as quickly slot by slot.
            memo.run = (consecutive && split >= 4).then_some(first);
            self.set_memo = memo;
        }
        Ok(memo.feeds)
    }

    /// One (reference, value) pair of fmi2SetReal: known, settable now, finite and in range, and
    /// the model's own rule (not for inputs: see `FmuModel::check_real`).
    #[inline(always)]
    fn check_real_value(
        &self,
        function: &str,
        vr: u32,
        value: f64,
    ) -> Result<&'static Variable, Failure> {
        let var = self.lookup(ValueType::Real, vr, function)?;
        if !var.settable_in(self.state) {
            return Err(not_settable(function, var, self.state));
        }
        if !var.in_range(value) {
            return Err(refused(function, var.range_error(value)));
        }
        if var.checked && var.causality != Causality::Input {
            if let Err(e) = self.model.check_real(vr, value) {
                return Err(refused(function, e));
            }
        }
        Ok(var)
    }

    /// After a set call wrote values: the initialization's preview is out of date, and in Model
    /// Exchange the derived values are (until the next read).
    #[inline]
    fn values_changed(&mut self) {
        if self.preview.get().is_some() {
            self.preview.take();
        }
        if self.in_model_exchange_mode() {
            self.stale = true;
        }
    }

    pub fn set_integers(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Failure> {
        self.set_values(
            ValueType::Integer,
            "fmi2SetInteger",
            vrs,
            values,
            |_, _, _| Ok(()),
            M::set_integer,
        )
    }

    pub fn set_booleans(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Failure> {
        self.set_values(
            ValueType::Boolean,
            "fmi2SetBoolean",
            vrs,
            values,
            |_, _, _| Ok(()),
            M::set_boolean,
        )
    }

    /// A communication point other than the instance's time, accepted within the tolerance
    /// (rounding of the master's own time sum) or refused.
    #[cold]
    fn near_communication_point(&self, current_point: f64) -> Result<(), Failure> {
        // The larger of the two tolerances by a compare (both are finite: `f64::max`'s NaN
        // handling is not needed).
        let (of_time, of_step) = (
            TIME_ULPS * ulp(self.time),
            TIME_STEP_FRACTION * self.last_step,
        );
        let tolerance = if of_time > of_step { of_time } else { of_step };
        if !current_point.is_finite() || (current_point - self.time).abs() > tolerance {
            return Err(format!(
                "fmi2DoStep: currentCommunicationPoint = {current_point} is not the instance's time {}",
                self.time
            )
            .into());
        }
        Ok(())
    }

    pub fn do_step(&mut self, current_point: f64, h: f64) -> Result<Status, Failure> {
        self.require(Call::DoStep, "fmi2DoStep")?;
        // The usual master passes back the time this instance reached, bit for bit.
        if !(current_point == self.time && current_point.is_finite()) {
            self.near_communication_point(current_point)?;
        }
        // Positive and finite in two compares (NaN fails the first).
        if !(h > 0.0 && h <= f64::MAX) {
            return Err(format!(
                "fmi2DoStep: communicationStepSize = {h} must be positive and finite"
            )
            .into());
        }
        if let Some(stop) = self.stop_time {
            let tolerance = (TIME_ULPS * ulp(stop)).max(TIME_STEP_FRACTION * h);
            if current_point + h > stop + tolerance {
                return Err(format!(
                    "fmi2DoStep: the step to {} passes the stop time {stop}",
                    current_point + h
                )
                .into());
            }
        }
        if let Err(failure) = self.model.check_step(h) {
            return Err(self.step_failed(failure.context("fmi2DoStep")));
        }
        if let Err(failure) = self.model.do_step(current_point, h, &self.log) {
            return Err(self
                .step_failed(failure.context(format_args!("fmi2DoStep at t = {current_point}"))));
        }
        self.time = current_point + h;
        self.last_step = h;
        Ok(Status::Ok)
    }

    /// FMI 3.0 Scheduled Execution's fmi3ActivateModelPartition of a periodic clock of interval
    /// `h`: one sample at `activation_time`, the very computation of a doStep from there over
    /// `h` (the same bits). The activation time may not lie before the end of the last sample's
    /// interval (less the communication-point tolerance); a refusal changes nothing. The state
    /// machine is the FMI 3.0 layer's (it calls this in its Clock Activation Mode, the
    /// instance's StepComplete).
    pub fn activate(&mut self, activation_time: f64, h: f64) -> Result<Status, Failure> {
        const F: &str = "fmi3ActivateModelPartition";
        let tolerance = (TIME_ULPS * ulp(self.time)).max(TIME_STEP_FRACTION * self.last_step);
        if !activation_time.is_finite() {
            return Err(
                format!("{F}: activationTime = {activation_time} is not a finite time").into(),
            );
        }
        if activation_time < self.time - tolerance {
            return Err(format!(
                "{F}: activationTime = {activation_time} lies before the instance's time {} (the end of the last sample's interval)",
                self.time
            )
            .into());
        }
        let before = self.time;
        self.time = activation_time;
        let result = self.do_step(activation_time, h);
        if result.is_err() && self.time == activation_time {
            self.time = before;
        }
        result.map_err(|f| Failure {
            message: f.message.replace("fmi2DoStep", F),
            ..f
        })
    }

    /// The state a declined or failed step leaves: a discard (the model declined, unchanged)
    /// stepFailed, from which the master may restore an FMU state or terminate; an error (the
    /// run cannot go on) the error state, where only inspection, reset, restoring an FMU state
    /// or freeing remain allowed.
    fn step_failed(&mut self, failure: Failure) -> Failure {
        self.state = match failure.kind {
            Kind::Discard => FmiState::StepFailed,
            Kind::Error => FmiState::Error,
        };
        failure
    }

    // ---- Model Exchange (§3.2) ----

    /// In EventMode or ContinuousTimeMode, where the host drives time and states.
    #[inline]
    fn in_model_exchange_mode(&self) -> bool {
        matches!(
            self.state,
            FmiState::EventMode | FmiState::ContinuousTimeMode
        )
    }

    /// Brings the model's derived values up to date after a change in Model Exchange (once per
    /// change, however many reads follow).
    #[inline]
    fn refresh(&mut self) {
        if self.stale {
            self.refresh_now();
        }
    }

    /// Out of line: a Co-Simulation instance never gets here, and inlined it would weigh on every
    /// getter's registers and stack frame.
    #[inline(never)]
    fn refresh_now(&mut self) {
        self.model.refresh();
        self.stale = false;
    }

    /// A count the caller passes against the model's: refused unless equal.
    fn expect_count(function: &str, what: &str, n: usize, expected: usize) -> Result<(), Failure> {
        if n == expected {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "{function}: {what} = {n}, but {} has {expected}",
                M::MODEL_IDENTIFIER
            )))
        }
    }

    pub fn set_time(&mut self, time: f64) -> Result<(), Failure> {
        self.require(Call::SetTime, "fmi2SetTime")?;
        if !time.is_finite() {
            return Err(format!("fmi2SetTime: time = {time} is not finite").into());
        }
        self.time = time;
        self.stale = true;
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), Failure> {
        const F: &str = "fmi2SetContinuousStates";
        self.require(Call::SetContinuousStates, F)?;
        Self::expect_count(F, "nx", x.len(), M::STATE_REFERENCES.len())?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Failure::error(format!(
                "{F}: x[{i}] = {} is not finite; the states are unchanged",
                x[i]
            )));
        }
        self.model.set_continuous_states(x);
        self.stale = true;
        Ok(())
    }

    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), Failure> {
        const F: &str = "fmi2GetContinuousStates";
        self.require(Call::GetContinuousStates, F)?;
        Self::expect_count(F, "nx", x.len(), M::STATE_REFERENCES.len())?;
        self.with_current(F, |m| m.continuous_states(x))
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), Failure> {
        const F: &str = "fmi2GetDerivatives";
        self.require(Call::GetDerivatives, F)?;
        Self::expect_count(F, "nx", dx.len(), M::STATE_REFERENCES.len())?;
        self.with_current(F, |m| m.derivatives(dx))?;
        match dx.iter().position(|v| !v.is_finite()) {
            // The host's solver may retry from a smaller step: not the instance's fault.
            Some(i) => Err(Failure::discard(format!(
                "{F}: the derivative {i} is {} at t = {} (the states the solver set are outside what the model can evaluate)",
                dx[i], self.time
            ))),
            None => Ok(()),
        }
    }

    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), Failure> {
        const F: &str = "fmi2GetEventIndicators";
        self.require(Call::GetEventIndicators, F)?;
        Self::expect_count(F, "ni", z.len(), M::EVENT_INDICATORS)?;
        self.with_current(F, |m| m.event_indicators(z))
    }

    pub fn get_nominals(&mut self, nominals: &mut [f64]) -> Result<(), Failure> {
        const F: &str = "fmi2GetNominalsOfContinuousStates";
        self.require(Call::GetNominalsOfContinuousStates, F)?;
        Self::expect_count(F, "nx", nominals.len(), M::STATE_REFERENCES.len())?;
        self.model.nominals(nominals);
        Ok(())
    }

    /// Runs `read` on the model as it is now: refreshed in Model Exchange, the preview of the
    /// initialization in initialization mode.
    fn with_current(&mut self, function: &str, read: impl FnOnce(&M)) -> Result<(), Failure> {
        self.refresh();
        let model = if self.state == FmiState::InitializationMode {
            self.preview
                .get_or_init(|| self.initialized(&Logger::silent()))
                .as_ref()
                .map_err(|e| {
                    format!("{function}: the initial values cannot be computed yet: {e}")
                })?
        } else {
            &self.model
        };
        read(model);
        Ok(())
    }

    pub fn enter_event_mode(&mut self) -> Result<(), Failure> {
        self.require(Call::EnterEventMode, "fmi2EnterEventMode")?;
        self.state = FmiState::EventMode;
        Ok(())
    }

    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Failure> {
        self.require(Call::NewDiscreteStates, "fmi2NewDiscreteStates")?;
        self.refresh();
        Ok(self.model.update_discrete_states(self.time, &self.log))
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<(), Failure> {
        self.require(Call::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode")?;
        self.state = FmiState::ContinuousTimeMode;
        Ok(())
    }

    /// Returns (enterEventMode, terminateSimulation): this layer's models have no step events.
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool), Failure> {
        self.require(Call::CompletedIntegratorStep, "fmi2CompletedIntegratorStep")?;
        Ok((false, false))
    }

    /// fmi2GetDirectionalDerivative: `d unknowns = J d knowns` at the current point (the
    /// initialization's preview in initialization mode). Unknowns are outputs and state
    /// derivatives, knowns inputs and continuous states, all Reals.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), Failure> {
        const F: &str = "fmi2GetDirectionalDerivative";
        self.require(Call::GetDirectionalDerivative, F)?;
        if !M::DIRECTIONAL_DERIVATIVES {
            return Err(format!(
                "{F}: not supported: {} declares providesDirectionalDerivative=\"false\"",
                M::MODEL_IDENTIFIER
            )
            .into());
        }
        for &vr in unknowns {
            let var = self.lookup(ValueType::Real, vr, F)?;
            if !(var.causality == Causality::Output || M::DERIVATIVE_REFERENCES.contains(&vr)) {
                return Err(format!(
                    "{F}: {} (vUnknown_ref {vr}) is neither an output nor a state derivative",
                    var.name
                )
                .into());
            }
        }
        for (&vr, &dv) in knowns.iter().zip(seed) {
            let var = self.lookup(ValueType::Real, vr, F)?;
            if !(var.causality == Causality::Input || M::STATE_REFERENCES.contains(&vr)) {
                return Err(format!(
                    "{F}: {} (vKnown_ref {vr}) is neither an input nor a continuous state",
                    var.name
                )
                .into());
            }
            if !dv.is_finite() {
                return Err(format!("{F}: the seed of {} is {dv}, not finite", var.name).into());
            }
        }
        let mut result = Ok(());
        self.with_current(F, |m| {
            result = m.directional_derivative(unknowns, knowns, seed, out);
        })?;
        result.map_err(|e| Failure::error(format!("{F}: {e}")))
    }

    pub fn snapshot(&self, function: &str) -> Result<Snapshot<M>, Failure> {
        self.require(Call::FmuState, function)?;
        Ok(Snapshot {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            model: self.model.clone(),
        })
    }

    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<(), Failure> {
        self.require(Call::FmuState, "fmi2SetFMUstate")?;
        self.check_interface_of(snapshot, "fmi2SetFMUstate")?;
        self.stale = self.interface == Interface::ModelExchange;
        self.preview.take();
        self.last_step = 0.0;
        self.state = snapshot.state;
        self.time = snapshot.time;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.model = snapshot.model.clone();
        Ok(())
    }

    /// Decodes a serialized state and checks every variable of it against the XML's rules.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, Failure> {
        self.require(Call::FmuState, "fmi2DeSerializeFMUstate")?;
        let mut snapshot =
            Snapshot::<M>::decode(bytes).map_err(|e| format!("fmi2DeSerializeFMUstate: {e}"))?;
        self.check_interface_of(&snapshot, "fmi2DeSerializeFMUstate")?;
        validate_snapshot(&snapshot).map_err(|e| format!("fmi2DeSerializeFMUstate: {e}"))?;
        snapshot
            .model
            .rederive()
            .map_err(|e| format!("fmi2DeSerializeFMUstate: {e}"))?;
        Ok(snapshot)
    }

    /// A state saved by an instance of the other interface (in StepComplete, or in EventMode) is
    /// refused: this instance's state machine has no such state.
    fn check_interface_of(&self, snapshot: &Snapshot<M>, function: &str) -> Result<(), Failure> {
        let me = self.interface == Interface::ModelExchange;
        match snapshot.state.model_exchange() {
            Some(of_me) if of_me != me => Err(Failure::error(format!(
                "{function}: the state was saved in {:?}, a state of {}; this instance is {:?}",
                snapshot.state,
                if of_me {
                    "Model Exchange"
                } else {
                    "Co-Simulation"
                },
                self.interface
            ))),
            _ => Ok(()),
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, Failure> {
        self.require(Call::GetStatus, "fmi2GetRealStatus")?;
        Ok(self.time)
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): this FMU never asks the master to stop.
    pub fn terminated_status(&self) -> Result<bool, Failure> {
        self.require(Call::GetStatus, "fmi2GetBooleanStatus")?;
        Ok(false)
    }
}

/// A set value seen as a number, for the range check every type shares.
pub struct Number(f64);

impl From<f64> for Number {
    fn from(v: f64) -> Self {
        Number(v)
    }
}

impl From<i32> for Number {
    fn from(v: i32) -> Self {
        Number(f64::from(v))
    }
}

impl From<bool> for Number {
    fn from(v: bool) -> Self {
        Number(f64::from(u8::from(v)))
    }
}

/// A Real's value: from the `Io` block for an input or output, else from the model's getter.
#[inline]
fn real_of<M: FmuModel>(model: &M, vr: u32) -> Option<f64> {
    match M::io_slot(vr).and_then(|slot| model.io().get(slot)) {
        Some(&v) => Some(v),
        None => model.get_real(vr),
    }
}

/// Writes a checked Real: into its `Io` slot, or through the model's setter.
#[inline(always)]
fn write_real<M: FmuModel>(model: &mut M, slot: u16, vr: u32, value: f64) {
    match model.io_mut().get_mut(usize::from(slot)) {
        Some(v) => *v = value,
        None => model.set_real(vr, value),
    }
}

/// fmi2GetReal of a Real outside the `Io` block (parameters, locals), through the model's getter.
/// Out of line, so that the copy loop keeps its pointers in registers.
#[inline(never)]
fn held_real<M: FmuModel>(model: &M, vr: u32) -> Option<f64> {
    model.get_real(vr)
}

/// Writes a Real that the layer has checked: into the `Io` block, or through the model's setter.
#[inline]
fn set_real_of<M: FmuModel>(model: &mut M, vr: u32, value: f64) {
    match M::io_slot(vr) {
        Some(slot) => {
            if let Some(v) = model.io_mut().get_mut(slot) {
                *v = value;
            }
        }
        None => model.set_real(vr, value),
    }
}

fn with_start_values<M: FmuModel>(mut model: M) -> M {
    for v in M::VARIABLES {
        let Some(start) = v.start else { continue };
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        match v.value_type {
            ValueType::Real => set_real_of(&mut model, v.value_reference, start),
            ValueType::Integer => model.set_integer(v.value_reference, start as i32),
            ValueType::Boolean => model.set_boolean(v.value_reference, start != 0.0),
        }
    }
    model
}

/// The value of one of the model's own variables, as a number (Booleans 0/1). A getter that does
/// not know a reference its table lists is a bug in the model, reported rather than hidden.
fn value_of<M: FmuModel>(model: &M, v: &Variable) -> Result<f64, String> {
    let vr = v.value_reference;
    match v.value_type {
        ValueType::Real => real_of(model, vr),
        ValueType::Integer => model.get_integer(vr).map(f64::from),
        ValueType::Boolean => model.get_boolean(vr).map(|b| f64::from(u8::from(b))),
    }
    .ok_or_else(|| format!("{}: the model does not know its own reference {vr}", v.name))
}

/// A decoded state must satisfy what `fmi2SetXXX` would have enforced, plus the model's rules.
fn validate_snapshot<M: FmuModel>(s: &Snapshot<M>) -> Result<(), String> {
    if !s.time.is_finite() || !s.start_time.is_finite() {
        return Err("time is not finite".into());
    }
    for v in M::VARIABLES {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let value = value_of(&s.model, v)?;
        v.check_range(value)?;
        if v.value_type == ValueType::Real {
            s.model.check_real(v.value_reference, value)?;
        }
    }
    s.model.validate()
}

#[cfg(test)]
mod tests {
    use super::copy_short;

    #[test]
    fn copy_short_copies_every_length_up_to_kept() {
        for n in 0..=super::KEPT {
            let src: Vec<f64> = (0..n).map(|k| k as f64 + 0.5).collect();
            let mut dst = vec![f64::NAN; n];
            copy_short(&mut dst, &src);
            assert_eq!(dst, src, "length {n}");
        }
        // Unequal lengths: the shorter one's worth, nothing beyond it.
        let mut dst = [0.0; 5];
        copy_short(&mut dst, &[1.0, 2.0, 3.0]);
        assert_eq!(dst, [1.0, 2.0, 3.0, 0.0, 0.0]);
    }
}
