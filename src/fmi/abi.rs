//! The C ABI, written once for every FMU. `export_fmu!(Model)` in an FMU's cdylib expands to the
//! full set of FMI 2.0 common and co-simulation functions, each forwarding to a generic shim here.
//!
//! This is the only place that reads or writes memory behind a caller's pointer. Every shim checks
//! its pointers, turns them into slices, and runs the safe [`Instance`] method inside
//! `catch_unwind`, so no panic crosses the ABI: a panic is logged, the instance enters the error
//! state, and fmi2Error returns.
//!
//! # Where `unsafe` is
//!
//! With [`logging`](super::logging) (the call of the host's logger callback and `Logger: Send`),
//! this file holds all of the library's `unsafe` (README, "Where `unsafe` lives";
//! `tests/unsafe_locations.rs` keeps the list true). Each operation sits in its own `unsafe { }`
//! block with a `// SAFETY:` comment (`unsafe_op_in_unsafe_fn`,
//! `clippy::undocumented_unsafe_blocks` and `clippy::multiple_unsafe_ops_per_block` are denied):
//! - the private pointer helpers `slice`, `slice_mut` (output arrays as `MaybeUninit<T>`: the
//!   standard does not ask the caller to initialize them) and `string` make the slices and
//!   strings; the shims' other operations are `ptr::as_ref`/`as_mut` of single in/out pointers
//!   (the callback struct, `*FMUstate`) and `ptr::write` of single out-values (a size, a status);
//! - each `pub unsafe fn` shim states in `# Safety` the FMI 2.0 contract its arguments meet;
//! - an export of [`export_fmu!`](crate::export_fmu) is `unsafe extern "C"` exactly when it
//!   reads or writes through a pointer argument, and its one `unsafe` block passes its own
//!   contract on to the shim. The others take only the handle and FMU state tokens (looked up in
//!   the registries, never dereferenced), scalars and pointers they ignore: they are safe
//!   `extern "C"` functions.

use super::instance::{EventInfo, Failure, Instance, Interface, Kind, Status};
use super::logging::Logger;
use super::model::FmuModel;
use super::registry::{self, Freed, Refusal};
use fmi_sys::fmi2::*;
use std::ffi::CStr;
use std::mem::MaybeUninit;
use std::panic::{catch_unwind, AssertUnwindSafe};

pub const TYPES_PLATFORM: &CStr = c"default";
pub const VERSION: &CStr = c"2.0";

/// A failed call's status, its message logged (out of line: the per-call path is `Ok`).
#[cold]
#[inline(never)]
fn failed(failure: Failure, log: &Logger) -> fmi2Status {
    match failure.kind {
        Kind::Error => {
            log.error(&failure.message);
            fmi2Status_fmi2Error
        }
        Kind::Discard => {
            log.discard(&failure.message);
            fmi2Status_fmi2Discard
        }
    }
}

pub(super) fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The registry token an `fmi2Component` carries (see [`registry`]): never dereferenced.
fn token(c: fmi2Component) -> u64 {
    c as usize as u64
}

/// A refused handle: a busy instance's refusal reaches its host's logger (the registry keeps
/// a copy for that); an unknown handle has no logger to tell, so the status alone reports it.
fn refuse(c: fmi2Component, function: &str, why: Refusal) -> fmi2Status {
    if let Refusal::Busy { .. } = why {
        registry::report(token(c), |log| log.error(&why.describe(function)));
    }
    fmi2Status_fmi2Error
}

/// Runs `f` on the instance behind `c`, catching panics and mapping the result to a status.
/// The instance is locked for the call (see [`registry`]): a nested or concurrent call on it
/// is refused, and a free requested meanwhile happens when this call returns.
pub fn with_instance<M: FmuModel>(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, Failure>,
) -> fmi2Status {
    let call = |inst: &mut Instance<M>| {
        inst.log.call(|| function.to_string());
        inst.log.take_warned();
        match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
            // A call that raised a warning and succeeded returns fmi2Warning (its caveat is
            // logged); the flag is cleared whatever the outcome.
            Ok(result) => match (result, inst.log.take_warned()) {
                (Ok(Status::Ok), false) => fmi2Status_fmi2OK,
                (Ok(_), _) => fmi2Status_fmi2Warning,
                (Err(failure), _) => failed(failure, &inst.log),
            },
            Err(payload) => {
                inst.log.error(&format!(
                    "{function}: internal error ({}); the instance is now in the error state",
                    panic_text(payload.as_ref())
                ));
                inst.poison();
                fmi2Status_fmi2Error
            }
        }
    };
    registry::with::<Instance<M>, _>(token(c), call, |why| refuse(c, function, why))
}

/// The caller's array `ptr[0..n]`; NULL with `n > 0` is refused, and `n == 0` needs no pointer.
///
/// # Safety
/// `ptr` must be NULL or point to `n` initialized, aligned `T` that nothing writes while `'a`
/// lasts (the FMI 2.0 contract for an input array and its count).
pub(super) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(null_array(what, n));
    }
    // SAFETY: `ptr` is non-NULL and `n > 0` (both checked above); the caller guarantees `n`
    // initialized, aligned `T` behind it, unwritten for `'a` (this function's contract).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The refusal of a NULL array with a count (out of line: the names it needs are then loaded
/// only when it happens).
#[cold]
#[inline(never)]
fn null_array(what: &str, n: usize) -> Failure {
    format!("{what} is NULL but its count is {n}").into()
}

/// The caller's output array `ptr[0..n]`, as `MaybeUninit<T>`: the standard does not ask the
/// caller to initialize it, so it is only written, never read. NULL with `n > 0` is refused.
///
/// # Safety
/// `ptr` must be NULL or point to `n` aligned, writable `T` that nothing else reads or writes
/// while `'a` lasts (the FMI 2.0 contract for an output array and its count; it overlaps no
/// other argument).
pub(super) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [MaybeUninit<T>], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(null_array(what, n));
    }
    // SAFETY: `ptr` is non-NULL and `n > 0` (both checked above); the caller guarantees room for
    // `n` aligned `T` behind it, used by nothing else for `'a` (this function's contract).
    // `MaybeUninit<T>` has `T`'s layout and needs no initialized contents.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr.cast::<MaybeUninit<T>>(), n) })
}

/// A conversion buffer for `n` values, refused rather than aborting when memory runs out (the
/// standard sets no limit on the count; the caller's arrays already hold `n` values).
fn buffer<T>(n: usize, function: &str) -> Result<Vec<T>, Failure> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        Failure::error(format!(
            "{function}: cannot allocate a buffer for {n} values"
        ))
    })?;
    Ok(v)
}

/// An owned copy of the caller's C string (invalid UTF-8 replaced), or `None` for NULL.
///
/// # Safety
/// `s` must be NULL or point to a NUL-terminated string that nothing writes during the call.
pub(super) unsafe fn string(s: fmi2String) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: `s` is non-NULL (checked above) and, by this function's contract, a NUL-terminated
    // string left unchanged while it is copied here; the borrow ends within this function.
    let borrowed = unsafe { CStr::from_ptr(s) };
    Some(borrowed.to_string_lossy().into_owned())
}

/// # Safety
/// The FMI 2.0 contract of fmi2Instantiate: `functions` NULL or pointing to an
/// `fmi2CallbackFunctions`, whose `logger` (when set) stays callable with its
/// `componentEnvironment` and well-formed arguments until the instance is freed; `instance_name`
/// and `guid` NULL or NUL-terminated strings.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is NULL (then `None`) or points to an `fmi2CallbackFunctions`
        // (this function's contract); its fields are copied, the reference is not kept.
        let Some(callbacks) = (unsafe { functions.as_ref() }) else {
            eprintln!(
                "{}: fmi2Instantiate: functions is NULL",
                M::MODEL_IDENTIFIER
            );
            return std::ptr::null_mut();
        };
        // SAFETY: `instance_name` is NULL or a NUL-terminated string (this function's contract).
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        if callbacks.logger.is_none() {
            eprintln!(
                "{}: fmi2Instantiate({name}): the logger callback is NULL",
                M::MODEL_IDENTIFIER
            );
            return std::ptr::null_mut();
        }
        let log = Logger::new(
            callbacks.logger,
            callbacks.componentEnvironment,
            &name,
            logging_on != 0,
        );
        let refuse = |why: String| {
            log.error(&format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if instance_name.is_null() || name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        let interface = match fmu_type {
            t if t == fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            t if t == fmi2Type_fmi2ModelExchange && M::MODEL_EXCHANGE => Interface::ModelExchange,
            t if t == fmi2Type_fmi2ModelExchange => {
                return refuse(format!(
                    "fmuType fmi2ModelExchange is not supported: {} is a Co-Simulation FMU only",
                    M::MODEL_IDENTIFIER
                ))
            }
            other => {
                return refuse(format!(
                    "fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ))
            }
        };
        // SAFETY: `guid` is NULL or a NUL-terminated string (this function's contract).
        match unsafe { string(guid) } {
            Some(g) if g == M::GUID => {}
            other => {
                return refuse(format!(
                    "GUID {other:?} does not match this binary's {} (modelDescription.xml and binary are from different builds)",
                    M::GUID
                ))
            }
        }
        if name.trim().is_empty() {
            return refuse(format!(
                "instanceName \"{name}\" is white space only (FMI 2.0 §2.1.5 asks for a non-empty name)"
            ));
        }
        let reporter = log.reporter();
        let make = |token| Instance::<M>::of(interface, log.speaking_for(token));
        match registry::insert_with(make, reporter) {
            Ok(token) => token as usize as fmi2Component,
            Err(e) => {
                eprintln!("{}: fmi2Instantiate({name}): {e}", M::MODEL_IDENTIFIER);
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// Frees at once, or, while the instance is inside a call (re-entered from the logger, or on
/// another thread), when that call returns. Any other handle is ignored.
pub fn free_instance<M: FmuModel>(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // The call is logged while the instance is held, like any other call: a logger that
        // calls back in from here meets a busy instance.
        match registry::access::<Instance<M>>(token(c)) {
            Ok(mut access) => access.get().log.call(|| "fmi2FreeInstance".into()),
            Err(Refusal::Unknown) => return,
            Err(Refusal::Busy { .. }) => {}
        }
        match registry::free::<Instance<M>>(token(c)) {
            Ok(Freed::Now(instance)) => drop(instance),
            Ok(Freed::Deferred) => registry::report(token(c), |log| {
                log.call(|| {
                    "fmi2FreeInstance: the instance is inside another call; it is freed when that call returns".into()
                })
            }),
            // Freed meanwhile (a nested fmi2FreeInstance from the logger, carried out above).
            Err(_) => {}
        }
    }));
}

/// # Safety
/// The FMI 2.0 contract of fmi2SetDebugLogging: `categories` NULL or pointing to `n` strings,
/// each NULL or NUL-terminated.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetDebugLogging", |inst| {
        // SAFETY: `categories` is NULL or points to `n` strings (this function's contract).
        let raw = unsafe { slice(categories, n, "fmi2SetDebugLogging: categories") }?;
        let names = raw
            .iter()
            .map(|&p| {
                // SAFETY: each of the `n` categories is NULL or NUL-terminated (the contract).
                unsafe { string(p) }.ok_or_else(|| "fmi2SetDebugLogging: a category is NULL".into())
            })
            .collect::<Result<Vec<_>, Failure>>()?;
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.set_debug_logging(logging_on != 0, &refs)?;
        Ok(Status::Ok)
    })
}

/// An [`Instance`] getter for one value type.
pub type Getter<M, T> = fn(&mut Instance<M>, &[u32], &mut [T]) -> Result<(), Failure>;
/// An [`Instance`] setter for one value type.
pub type Setter<M, T> = fn(&mut Instance<M>, &[u32], &[T]) -> Result<(), Failure>;

/// # Safety
/// The FMI 2.0 contract of fmi2GetXXX: `vr` NULL or pointing to `n` value references, `value`
/// NULL or pointing to room for `n` values (not overlapping `vr`).
pub unsafe fn get_values<M: FmuModel, T: Copy + Default, C: Copy>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut C,
    get: Getter<M, T>,
    convert: fn(T) -> C,
) -> fmi2Status {
    with_instance::<M>(c, function, |inst| {
        // SAFETY: `vr` is NULL or points to `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, &format!("{function}: vr")) }?;
        // SAFETY: `value` is NULL or points to room for `n` values, apart from `vr` (the same).
        let out = unsafe { slice_mut(value, n, &format!("{function}: value")) }?;
        let mut buffer = buffer(n, function)?;
        buffer.resize(n, T::default());
        get(inst, vrs, &mut buffer)?;
        for (o, b) in out.iter_mut().zip(buffer) {
            o.write(convert(b));
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2SetXXX: `vr` and `value` NULL or pointing to `n` value references
/// and `n` values.
pub unsafe fn set_values<M: FmuModel, T: Copy, C: Copy>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const C,
    set: Setter<M, T>,
    convert: fn(C) -> T,
) -> fmi2Status {
    with_instance::<M>(c, function, |inst| {
        // SAFETY: `vr` is NULL or points to `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, &format!("{function}: vr")) }?;
        // SAFETY: `value` is NULL or points to `n` values (the same).
        let values = unsafe { slice(value, n, &format!("{function}: value")) }?;
        let mut converted = buffer(n, function)?;
        converted.extend(values.iter().map(|&v| convert(v)));
        set(inst, vrs, &converted)?;
        Ok(Status::Ok)
    })
}

/// The fast path for fmi2GetReal/fmi2SetReal: no conversion buffer.
///
/// # Safety
/// The FMI 2.0 contract of fmi2GetReal: `vr` NULL or pointing to `n` value references, `value`
/// NULL or pointing to room for `n` Reals (not overlapping `vr`).
pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetReal", |inst| {
        // SAFETY: `vr` is NULL or points to `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "fmi2GetReal: vr") }?;
        // SAFETY: `value` is NULL or points to room for `n` Reals, apart from `vr` (the same).
        let out = unsafe { slice_mut(value, n, "fmi2GetReal: value") }?;
        inst.get_reals(vrs, out)?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2SetReal: `vr` and `value` NULL or pointing to `n` value
/// references and `n` Reals.
pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetReal", |inst| {
        // SAFETY: `vr` is NULL or points to `n` value references (this function's contract).
        let vrs = unsafe { slice(vr, n, "fmi2SetReal: vr") }?;
        // SAFETY: `value` is NULL or points to `n` Reals (the same).
        let values = unsafe { slice(value, n, "fmi2SetReal: value") }?;
        inst.set_reals(vrs, values)?;
        Ok(Status::Ok)
    })
}

/// Model Exchange's array getters (states, derivatives, event indicators, nominals): the
/// instance fills a buffer on the stack (these arrays are a few values long), copied out.
///
/// # Safety
/// `values` NULL or pointing to room for `n` Reals (written, never read).
pub unsafe fn get_array<M: FmuModel>(
    c: fmi2Component,
    function: &'static str,
    values: *mut fmi2Real,
    n: usize,
    get: fn(&mut Instance<M>, &mut [f64]) -> Result<(), Failure>,
) -> fmi2Status {
    with_instance::<M>(c, function, |inst| {
        // SAFETY: `values` is NULL or points to room for `n` Reals (this function's contract).
        let out = unsafe { slice_mut(values, n, &format!("{function}: array")) }?;
        let mut stack = [0.0; 64];
        let mut heap;
        let buffer: &mut [f64] = if n <= stack.len() {
            &mut stack[..n]
        } else {
            heap = buffer(n, function)?;
            heap.resize(n, 0.0);
            &mut heap
        };
        get(inst, buffer)?;
        for (o, &b) in out.iter_mut().zip(buffer.iter()) {
            o.write(b);
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2SetContinuousStates: `x` NULL or pointing to `n` Reals.
pub unsafe fn set_continuous_states<M: FmuModel>(
    c: fmi2Component,
    x: *const fmi2Real,
    n: usize,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetContinuousStates", |inst| {
        // SAFETY: `x` is NULL or points to `n` Reals (this function's contract).
        let x = unsafe { slice(x, n, "fmi2SetContinuousStates: x") }?;
        inst.set_continuous_states(x)?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2NewDiscreteStates: `info` NULL or pointing to room for an
/// `fmi2EventInfo` (written, never read).
pub unsafe fn new_discrete_states<M: FmuModel>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2NewDiscreteStates", |inst| {
        if info.is_null() {
            return Err("fmi2NewDiscreteStates: eventInfo is NULL".into());
        }
        let EventInfo {
            new_discrete_states_needed,
            terminate_simulation,
            nominals_of_continuous_states_changed,
            values_of_continuous_states_changed,
            next_event_time,
        } = inst.new_discrete_states()?;
        let flag = |b: bool| fmi2Boolean::from(b);
        let written = fmi2EventInfo {
            newDiscreteStatesNeeded: flag(new_discrete_states_needed),
            terminateSimulation: flag(terminate_simulation),
            nominalsOfContinuousStatesChanged: flag(nominals_of_continuous_states_changed),
            valuesOfContinuousStatesChanged: flag(values_of_continuous_states_changed),
            nextEventTimeDefined: flag(next_event_time.is_some()),
            nextEventTime: next_event_time.unwrap_or(0.0),
        };
        // SAFETY: `info` is non-NULL (checked above) and points to room for an
        // `fmi2EventInfo` (this function's contract); `write` does not read the old contents.
        unsafe { info.write(written) };
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2CompletedIntegratorStep: `enter_event_mode` and
/// `terminate_simulation` NULL or pointing to room for an `fmi2Boolean` each (written only).
pub unsafe fn completed_integrator_step<M: FmuModel>(
    c: fmi2Component,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2CompletedIntegratorStep", |inst| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return Err(
                "fmi2CompletedIntegratorStep: enterEventMode or terminateSimulation is NULL".into(),
            );
        }
        let (enter, terminate) = inst.completed_integrator_step()?;
        // SAFETY: non-NULL (checked above), room for an `fmi2Boolean` (this function's
        // contract), and `write` does not read it.
        unsafe { enter_event_mode.write(fmi2Boolean::from(enter)) };
        // SAFETY: the same, for the second out-value.
        unsafe { terminate_simulation.write(fmi2Boolean::from(terminate)) };
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2GetDirectionalDerivative: `unknowns` and `knowns` NULL or
/// pointing to `n_unknown` and `n_known` value references, `seed` NULL or pointing to `n_known`
/// Reals, `out` NULL or pointing to room for `n_unknown` Reals (overlapping none of them).
pub unsafe fn directional_derivative<M: FmuModel>(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknown: usize,
    knowns: *const fmi2ValueReference,
    n_known: usize,
    seed: *const fmi2Real,
    out: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    with_instance::<M>(c, F, |inst| {
        // SAFETY: `unknowns` is NULL or points to `n_unknown` references (this function's
        // contract).
        let unknowns = unsafe {
            slice(
                unknowns,
                n_unknown,
                "fmi2GetDirectionalDerivative: vUnknown_ref",
            )
        }?;
        // SAFETY: `knowns` is NULL or points to `n_known` references (the same).
        let knowns = unsafe { slice(knowns, n_known, "fmi2GetDirectionalDerivative: vKnown_ref") }?;
        // SAFETY: `seed` is NULL or points to `n_known` Reals (the same).
        let seed = unsafe { slice(seed, n_known, "fmi2GetDirectionalDerivative: dvKnown") }?;
        // SAFETY: `out` is NULL or points to room for `n_unknown` Reals, apart from the inputs.
        let out = unsafe { slice_mut(out, n_unknown, "fmi2GetDirectionalDerivative: dvUnknown") }?;
        let mut result = buffer(n_unknown, F)?;
        result.resize(n_unknown, 0.0);
        inst.directional_derivative(unknowns, knowns, seed, &mut result)?;
        for (o, r) in out.iter_mut().zip(result) {
            o.write(r);
        }
        Ok(Status::Ok)
    })
}

/// This model family has no String variables: any reference is unknown (the values are never
/// read or written).
///
/// # Safety
/// The FMI 2.0 contract of fmi2GetString/fmi2SetString for `vr`: NULL or pointing to `n` value
/// references.
pub unsafe fn strings<M: FmuModel>(
    c: fmi2Component,
    function: &'static str,
    call: super::state_machine::Call,
    vr: *const fmi2ValueReference,
    n: usize,
) -> fmi2Status {
    with_instance::<M>(c, function, |inst| {
        inst.require(call, function)?;
        // SAFETY: `vr` is NULL or points to `n` value references (this function's contract).
        match unsafe { slice(vr, n, &format!("{function}: vr")) }?.first() {
            None => Ok(Status::Ok),
            Some(vr) => Err(format!(
                "{function}: unknown value reference {vr} ({} has no String variables)",
                M::MODEL_IDENTIFIER
            )
            .into()),
        }
    })
}

/// An `fmi2FMUstate` is a token of the instance's state registry ([`Instance::states`]), never
/// dereferenced: a state this instance did not hand out, or freed, is refused by lookup.
fn state_token(state: fmi2FMUstate) -> u64 {
    state as usize as u64
}

/// # Safety
/// The FMI 2.0 contract of fmi2GetFMUstate: `state` NULL or pointing to an `fmi2FMUstate` (NULL
/// or a state of this instance's, to overwrite) that nothing else uses during the call.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", |inst| {
        // SAFETY: `state` is NULL (then `None`) or points to an initialized `fmi2FMUstate` that
        // is ours for the call (this function's contract).
        let slot = unsafe { state.as_mut() }.ok_or("fmi2GetFMUstate: FMUstate is NULL")?;
        let snapshot = inst.snapshot("fmi2GetFMUstate")?;
        hand_out(inst, slot, snapshot, "fmi2GetFMUstate")
    })
}

/// Keeps `snapshot` in the state `*slot` names (one of this instance's, overwritten) or, for
/// NULL, a new one, and writes its token to `*slot`.
fn hand_out<M: FmuModel>(
    inst: &mut Instance<M>,
    slot: &mut fmi2FMUstate,
    snapshot: super::fmu_state::Snapshot<M>,
    function: &str,
) -> Result<Status, Failure> {
    let existing = (!slot.is_null()).then(|| state_token(*slot));
    let token = inst.states.store(existing, snapshot, function)?;
    *slot = token as usize as fmi2FMUstate;
    Ok(Status::Ok)
}

pub fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", |inst| {
        let snapshot = inst
            .states
            .get(state_token(state), "fmi2SetFMUstate")?
            .clone();
        inst.restore(&snapshot)?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2FreeFMUstate: `state` NULL or pointing to an `fmi2FMUstate` that
/// nothing else uses during the call.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", |inst| {
        inst.require(super::state_machine::Call::FmuState, "fmi2FreeFMUstate")?;
        // SAFETY: `state` is NULL (then `None`) or points to an initialized `fmi2FMUstate` that
        // is ours for the call (this function's contract).
        let slot = unsafe { state.as_mut() }.ok_or("fmi2FreeFMUstate: FMUstate is NULL")?;
        if slot.is_null() {
            return Ok(Status::Ok); // the standard: a NULL state is ignored
        }
        inst.states.free(state_token(*slot), "fmi2FreeFMUstate")?;
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2SerializedFMUstateSize: `size` NULL or pointing to room for a
/// `size_t` (written, never read).
pub unsafe fn serialized_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
        inst.require(
            super::state_machine::Call::FmuState,
            "fmi2SerializedFMUstateSize",
        )?;
        if size.is_null() {
            return Err("fmi2SerializedFMUstateSize: size is NULL".into());
        }
        let bytes = inst
            .states
            .get(state_token(state), "fmi2SerializedFMUstateSize")?
            .encode()?;
        // SAFETY: `size` is non-NULL (checked above) and points to room for a `size_t`, aligned
        // (this function's contract); `write` reads nothing there.
        unsafe { size.write(bytes.len()) };
        Ok(Status::Ok)
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2SerializeFMUstate: `bytes` NULL or pointing to room for `size`
/// bytes (written, never read).
pub unsafe fn serialize<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", |inst| {
        inst.require(
            super::state_machine::Call::FmuState,
            "fmi2SerializeFMUstate",
        )?;
        let encoded = inst
            .states
            .get(state_token(state), "fmi2SerializeFMUstate")?
            .encode()?;
        if size < encoded.len() {
            return Err(format!(
                "fmi2SerializeFMUstate: size {size} is smaller than the state's {} bytes",
                encoded.len()
            )
            .into());
        }
        // SAFETY: `bytes` is NULL or has room for `size` bytes (this function's contract), and
        // `encoded.len() <= size` (checked above).
        let out = unsafe {
            slice_mut(
                bytes as *mut u8,
                encoded.len(),
                "fmi2SerializeFMUstate: serializedState",
            )
        }?;
        for (o, &b) in out.iter_mut().zip(&encoded) {
            o.write(b);
        }
        Ok(Status::Ok)
    })
}

/// A non-NULL `*FMUstate` on entry names a state of this instance to overwrite, as in
/// fmi2GetFMUstate (the Reference FMUs read it so too); one this instance does not own is refused
/// and left as it was. NULL asks for a new state.
///
/// # Safety
/// The FMI 2.0 contract of fmi2DeSerializeFMUstate: `bytes` NULL or pointing to `size` bytes;
/// `state` NULL or pointing to an `fmi2FMUstate` (NULL or a state of this instance's) that
/// nothing else uses during the call.
pub unsafe fn deserialize<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
        // SAFETY: `state` is NULL (then `None`) or points to an initialized `fmi2FMUstate` that
        // is ours for the call (this function's contract).
        let slot = unsafe { state.as_mut() }.ok_or("fmi2DeSerializeFMUstate: FMUstate is NULL")?;
        if size == 0 {
            return Err("fmi2DeSerializeFMUstate: size is 0".into());
        }
        // SAFETY: `bytes` is NULL or points to `size` bytes (this function's contract).
        let raw = unsafe {
            slice(
                bytes as *const u8,
                size,
                "fmi2DeSerializeFMUstate: serializedState",
            )
        }?;
        // An unknown target is named before the blob is decoded (and its own errors reported).
        if !slot.is_null() {
            inst.states
                .get(state_token(*slot), "fmi2DeSerializeFMUstate")?;
        }
        let snapshot = inst.deserialize(raw)?;
        hand_out(inst, slot, snapshot, "fmi2DeSerializeFMUstate")
    })
}

/// A function or a status kind this FMU does not provide, after the call-order check: fmi2Error
/// for a function it does not support (its capability flags say so), fmi2Discard for a status
/// kind it cannot answer (§2.1.3).
pub fn not_provided<M: FmuModel>(
    c: fmi2Component,
    function: &'static str,
    call: super::state_machine::Call,
    kind: Kind,
    why: &'static str,
) -> fmi2Status {
    with_instance::<M>(c, function, |inst| {
        inst.require(call, function)?;
        Err(Failure {
            kind,
            message: match kind {
                Kind::Error => format!("{function}: not supported ({why})"),
                Kind::Discard => format!("{function}: this status kind cannot be answered ({why})"),
            },
        })
    })
}

/// # Safety
/// The FMI 2.0 contract of fmi2GetXXXStatus: `out` NULL or pointing to room for a `T` (written,
/// never read). `c` may be anything: it is a registry token, never dereferenced.
pub unsafe fn status_query<M: FmuModel, T>(
    c: fmi2Component,
    function: &'static str,
    out: *mut T,
    query: impl FnOnce(&Instance<M>) -> Result<T, Failure>,
) -> fmi2Status {
    with_instance::<M>(c, function, |inst| {
        // The call order first: a kind it cannot answer is a discard only where it may be asked.
        inst.require(super::state_machine::Call::GetStatus, function)?;
        if out.is_null() {
            return Err(format!("{function}: value is NULL").into());
        }
        let value = query(inst)?;
        // SAFETY: `out` is non-NULL (checked above) and points to room for an aligned `T` (this
        // function's contract); `write` reads and drops nothing there.
        unsafe { out.write(value) };
        Ok(Status::Ok)
    })
}

/// Expands to every FMI 2.0 function (common, Co-Simulation and Model Exchange) for the model
/// type `$model`. A Co-Simulation-only model exports the Model Exchange functions too (one export
/// list for every FMU): fmi2Instantiate refuses fmi2ModelExchange for it, so its instances never
/// reach the states those functions need, and each refuses by the one state table.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case)]
            use super::*;
            use $crate::fmi::abi;
            use $crate::fmi::state_machine::Call;
            use $crate::fmi::Instance;
            use $crate::fmi_sys::fmi2::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                abi::TYPES_PLATFORM.as_ptr()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                abi::VERSION.as_ptr()
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SetDebugLogging: `cats` NULL or pointing to `n` strings,
            /// each NULL or NUL-terminated.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `set_debug_logging`'s (the same FMI 2.0 one).
                unsafe { abi::set_debug_logging::<M>(c, on, n, cats) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2Instantiate: `functions` NULL or pointing to an
            /// `fmi2CallbackFunctions` whose logger stays callable until the instance is freed;
            /// `name` and `guid` NULL or NUL-terminated (`_resources` is not read).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2Type,
                guid: fmi2String,
                _resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                _visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: this function's contract is `instantiate`'s (the same FMI 2.0 one).
                unsafe { abi::instantiate::<M>(name, kind, guid, functions, logging_on) }
            }
            #[no_mangle]
            pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                abi::free_instance::<M>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2SetupExperiment", |i| {
                    i.setup_experiment(
                        (tol_defined != 0).then_some(tol),
                        start,
                        (stop_defined != 0).then_some(stop),
                    )
                    .map(|()| abi::OK)
                })
            }
            #[no_mangle]
            pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2EnterInitializationMode", |i| {
                    i.enter_initialization_mode().map(|()| abi::OK)
                })
            }
            #[no_mangle]
            pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2ExitInitializationMode", |i| {
                    i.exit_initialization_mode().map(|()| abi::OK)
                })
            }
            #[no_mangle]
            pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2Terminate", |i| i.terminate().map(|()| abi::OK))
            }
            #[no_mangle]
            pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2Reset", |i| i.reset().map(|()| abi::OK))
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetReal: `vr` NULL or pointing to `n` value references,
            /// `v` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_real`'s (the same FMI 2.0 one).
                unsafe { abi::get_real::<M>(c, vr, n, v) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetInteger: `vr` NULL or pointing to `n` value
            /// references, `v` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_values`'s (the same FMI 2.0 one).
                unsafe {
                    abi::get_values::<M, i32, fmi2Integer>(
                        c,
                        "fmi2GetInteger",
                        vr,
                        n,
                        v,
                        Instance::<M>::get_integers,
                        |x| x,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetBoolean: `vr` NULL or pointing to `n` value
            /// references, `v` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_values`'s (the same FMI 2.0 one).
                unsafe {
                    abi::get_values::<M, bool, fmi2Boolean>(
                        c,
                        "fmi2GetBoolean",
                        vr,
                        n,
                        v,
                        Instance::<M>::get_booleans,
                        |x| x as fmi2Boolean,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetString: `vr` NULL or pointing to `n` value references
            /// (`_v` is not used).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                _v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `strings`'s (the same FMI 2.0 one).
                unsafe { abi::strings::<M>(c, "fmi2GetString", Call::Get, vr, n) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SetReal: `vr` and `v` NULL or pointing to `n` value
            /// references and `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `set_real`'s (the same FMI 2.0 one).
                unsafe { abi::set_real::<M>(c, vr, n, v) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SetInteger: `vr` and `v` NULL or pointing to `n` value
            /// references and `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `set_values`'s (the same FMI 2.0 one).
                unsafe {
                    abi::set_values::<M, i32, fmi2Integer>(
                        c,
                        "fmi2SetInteger",
                        vr,
                        n,
                        v,
                        Instance::<M>::set_integers,
                        |x| x,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SetBoolean: `vr` and `v` NULL or pointing to `n` value
            /// references and `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `set_values`'s (the same FMI 2.0 one).
                unsafe {
                    abi::set_values::<M, bool, fmi2Boolean>(
                        c,
                        "fmi2SetBoolean",
                        vr,
                        n,
                        v,
                        Instance::<M>::set_booleans,
                        |x| x != 0,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SetString: `vr` NULL or pointing to `n` value references
            /// (`_v` is not used).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                _v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `strings`'s (the same FMI 2.0 one).
                unsafe { abi::strings::<M>(c, "fmi2SetString", Call::SetDiscrete, vr, n) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetFMUstate: `s` NULL or pointing to an `fmi2FMUstate`
            /// (NULL or one of this instance's).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_fmu_state`'s (the same FMI 2.0 one).
                unsafe { abi::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                abi::set_fmu_state::<M>(c, s)
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2FreeFMUstate: `s` NULL or pointing to an `fmi2FMUstate`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `free_fmu_state`'s (the same FMI 2.0 one).
                unsafe { abi::free_fmu_state::<M>(c, s) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SerializedFMUstateSize: `size` NULL or pointing to room
            /// for a `size_t`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `serialized_size`'s (the same FMI 2.0 one).
                unsafe { abi::serialized_size::<M>(c, s, size) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SerializeFMUstate: `bytes` NULL or pointing to room for
            /// `size` bytes.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `serialize`'s (the same FMI 2.0 one).
                unsafe { abi::serialize::<M>(c, s, bytes, size) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2DeSerializeFMUstate: `bytes` NULL or pointing to `size`
            /// bytes; `s` NULL or pointing to an `fmi2FMUstate` (NULL or one of this instance's).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `deserialize`'s (the same FMI 2.0 one).
                unsafe { abi::deserialize::<M>(c, bytes, size, s) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetDirectionalDerivative: `u`, `k` NULL or pointing
            /// to `nu`, `nk` references, `dk` to `nk` Reals, `du` to room for `nu` Reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                u: *const fmi2ValueReference,
                nu: usize,
                k: *const fmi2ValueReference,
                nk: usize,
                dk: *const fmi2Real,
                du: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `directional_derivative`'s (FMI 2.0's).
                unsafe { abi::directional_derivative::<M>(c, u, nu, k, nk, dk, du) }
            }
            #[no_mangle]
            pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2EnterEventMode", |i| {
                    i.enter_event_mode().map(|()| abi::OK)
                })
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2NewDiscreteStates: `info` NULL or room for an
            /// `fmi2EventInfo`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                info: *mut fmi2EventInfo,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `new_discrete_states`'s (FMI 2.0's).
                unsafe { abi::new_discrete_states::<M>(c, info) }
            }
            #[no_mangle]
            pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2EnterContinuousTimeMode", |i| {
                    i.enter_continuous_time_mode().map(|()| abi::OK)
                })
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2CompletedIntegratorStep: `enter` and `terminate`
            /// NULL or room for an `fmi2Boolean` each.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                _no_prior: fmi2Boolean,
                enter: *mut fmi2Boolean,
                terminate: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `completed_integrator_step`'s (FMI 2.0's).
                unsafe { abi::completed_integrator_step::<M>(c, enter, terminate) }
            }
            #[no_mangle]
            pub extern "C" fn fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2SetTime", |i| i.set_time(t).map(|()| abi::OK))
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2SetContinuousStates: `x` NULL or pointing to `n`
            /// Reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                x: *const fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `set_continuous_states`'s (FMI 2.0's).
                unsafe { abi::set_continuous_states::<M>(c, x, n) }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetDerivatives: `dx` NULL or room for `n` Reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                dx: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 2.0's).
                unsafe {
                    abi::get_array::<M>(
                        c,
                        "fmi2GetDerivatives",
                        dx,
                        n,
                        Instance::<M>::get_derivatives,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetEventIndicators: `z` NULL or room for `n` Reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                z: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 2.0's).
                unsafe {
                    abi::get_array::<M>(
                        c,
                        "fmi2GetEventIndicators",
                        z,
                        n,
                        Instance::<M>::get_event_indicators,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetContinuousStates: `x` NULL or room for `n` Reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 2.0's).
                unsafe {
                    abi::get_array::<M>(
                        c,
                        "fmi2GetContinuousStates",
                        x,
                        n,
                        Instance::<M>::get_continuous_states,
                    )
                }
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetNominalsOfContinuousStates: `x` NULL or room for
            /// `n` Reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 2.0's).
                unsafe {
                    abi::get_array::<M>(
                        c,
                        "fmi2GetNominalsOfContinuousStates",
                        x,
                        n,
                        Instance::<M>::get_nominals,
                    )
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                abi::not_provided::<M>(
                    c,
                    "fmi2SetRealInputDerivatives",
                    Call::SetRealInputDerivatives,
                    $crate::fmi::Kind::Error,
                    "canInterpolateInputs=\"false\"",
                )
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                abi::not_provided::<M>(
                    c,
                    "fmi2GetRealOutputDerivatives",
                    Call::GetRealOutputDerivatives,
                    $crate::fmi::Kind::Error,
                    "maxOutputDerivativeOrder=\"0\"",
                )
            }
            #[no_mangle]
            pub extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                _no_prior: fmi2Boolean,
            ) -> fmi2Status {
                abi::with_instance::<M>(c, "fmi2DoStep", |i| i.do_step(t, h))
            }
            #[no_mangle]
            pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                abi::not_provided::<M>(
                    c,
                    "fmi2CancelStep",
                    Call::CancelStep,
                    $crate::fmi::Kind::Error,
                    "doStep is synchronous",
                )
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                _k: fmi2StatusKind,
                _v: *mut fmi2Status,
            ) -> fmi2Status {
                abi::not_provided::<M>(
                    c,
                    "fmi2GetStatus",
                    Call::GetStatus,
                    $crate::fmi::Kind::Discard,
                    "no asynchronous step is ever pending",
                )
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetRealStatus: `v` NULL or pointing to room for an
            /// `fmi2Real`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `status_query`'s (the same FMI 2.0 one).
                unsafe {
                    abi::status_query::<M, fmi2Real>(c, "fmi2GetRealStatus", v, |i| {
                        if k == fmi2StatusKind_fmi2LastSuccessfulTime {
                            i.last_successful_time()
                        } else {
                            Err($crate::fmi::Failure::discard(format!(
                                "fmi2GetRealStatus: status kind {k} has no Real value"
                            )))
                        }
                    })
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                _k: fmi2StatusKind,
                _v: *mut fmi2Integer,
            ) -> fmi2Status {
                abi::not_provided::<M>(
                    c,
                    "fmi2GetIntegerStatus",
                    Call::GetStatus,
                    $crate::fmi::Kind::Discard,
                    "FMI 2.0 defines no Integer status",
                )
            }
            /// # Safety
            /// The FMI 2.0 contract of fmi2GetBooleanStatus: `v` NULL or pointing to room for an
            /// `fmi2Boolean`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: this function's contract is `status_query`'s (the same FMI 2.0 one).
                unsafe {
                    abi::status_query::<M, fmi2Boolean>(c, "fmi2GetBooleanStatus", v, |i| {
                        if k == fmi2StatusKind_fmi2Terminated {
                            i.terminated_status().map(fmi2Boolean::from)
                        } else {
                            Err($crate::fmi::Failure::discard(format!(
                                "fmi2GetBooleanStatus: status kind {k} has no Boolean value"
                            )))
                        }
                    })
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                _k: fmi2StatusKind,
                _v: *mut fmi2String,
            ) -> fmi2Status {
                abi::not_provided::<M>(
                    c,
                    "fmi2GetStringStatus",
                    Call::GetStatus,
                    $crate::fmi::Kind::Discard,
                    "no asynchronous step is ever pending",
                )
            }
        }
    };
}

/// `Ok(Status::Ok)` for the macro's one-liners.
pub const OK: Status = Status::Ok;

/// [`export_fmu!`](crate::export_fmu) expanded in this crate's own unit tests, so that its
/// `unsafe` blocks are checked by the lints of `src/lib.rs`: rustc and clippy do not lint an
/// external macro's code, so in an FMU crate they would not be.
#[cfg(test)]
mod export_fmu_linted {
    use crate::fmus::pass_through::PassThroughPlant;

    crate::export_fmu!(PassThroughPlant);
}
