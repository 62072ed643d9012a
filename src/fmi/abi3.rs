//! The FMI 3.0 C ABI, the twin of [`super::abi`]: `export_fmu3!(Model)` in an FMU's cdylib
//! (built with its `fmi3` feature) expands to every FMI 3.0 function, each forwarding to a
//! generic shim here, over the same [`Instance`] in an [`Instance3`] (see [`super::fmi3`]).
//!
//! The conventions are `abi.rs`'s: a handle is a registry token (an FMI 2.0 handle is not an FMI
//! 3.0 one: another type in the registry), every shim checks its pointers before making slices,
//! runs the safe method inside `catch_unwind` (no panic crosses the ABI: it is logged, the
//! instance enters the error state and fmi3Error returns), and every refusal is logged through
//! the host's `logMessage` with its reason. Each `unsafe` operation has its own block with a
//! `// SAFETY:` comment; each `pub unsafe fn` states the FMI 3.0 contract it relies on in
//! `# Safety`. An export is `unsafe extern "C"` exactly when it reads or writes through a pointer
//! argument.
//!
//! Scheduled Execution, for an FMU that declares a clock (`declare::Clock`, the controller):
//! fmi3InstantiateScheduledExecution makes an instance under the table's Scheduled Execution
//! column; fmi3ActivateModelPartition runs one sample (a doStep's computation);
//! fmi3GetIntervalDecimal and fmi3GetShiftDecimal answer the constant interval and the zero shift.
//!
//! Not provided (refused with the capability that says so): clocks in Co-Simulation and Model
//! Exchange (Event Mode's Get/SetClock), the fraction forms of intervals and shifts, setting an
//! interval or shift (the one clock is constant), Configuration Mode, fmi3EvaluateDiscreteStates,
//! Event Mode in Co-Simulation, intermediate updates, output derivatives, the variable-dependency
//! queries, and the value types no variable has (Float32, the other integers, String, Binary).

// The pointer helpers and the panic text are FMI 2.0's (the same C types and contracts).
use super::abi::{panic_text, slice, slice_mut, string, OK};
use super::fmi3::{fmi3_message, Fmu3, Instance3};
use super::instance::{EventInfo, Failure, Instance, Interface, Kind, Status};
use super::logging::Logger;
use super::registry::{self, Freed, Refusal};
use super::state_machine::Call3;
use fmi_sys::fmi3::*;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

pub const VERSION3: &CStr = c"3.0";

/// The call's status; a failure is logged (out of line: the per-call path is `Ok`).
#[inline]
fn status(result: Result<Status, Failure>, log: &Logger) -> fmi3Status {
    match result {
        Ok(Status::Ok) => fmi3Status_fmi3OK,
        Ok(Status::Warning) => fmi3Status_fmi3Warning,
        Err(failure) => failed(failure, log),
    }
}

#[cold]
#[inline(never)]
fn failed(failure: Failure, log: &Logger) -> fmi3Status {
    let message = fmi3_message(&failure.message);
    match failure.kind {
        Kind::Error => {
            log.error(&message);
            fmi3Status_fmi3Error
        }
        Kind::Discard => {
            log.discard(&message);
            fmi3Status_fmi3Discard
        }
    }
}

/// A refusal of the FMI 2.0 methods under Scheduled Execution's names: its Clock Activation Mode
/// is the instance's Step Mode.
fn scheduled_message(text: &str) -> String {
    fmi3_message(text)
        .replace(
            "in StepMode after a discarded step",
            "in ClockActivationMode after a discarded activation",
        )
        .replace("in StepMode", "in ClockActivationMode")
}

/// The registry token an `fmi3Instance` carries: never dereferenced.
fn token(c: fmi3Instance) -> u64 {
    c as usize as u64
}

fn refuse(c: fmi3Instance, function: &str, why: Refusal) -> fmi3Status {
    if let Refusal::Busy { .. } = why {
        registry::report(token(c), |log| log.error(&why.describe(function)));
    }
    fmi3Status_fmi3Error
}

/// Runs `f` on the FMI 3.0 instance behind `c` (see `abi::with_instance`).
pub fn with_instance3<M: Fmu3>(
    c: fmi3Instance,
    function: &str,
    f: impl FnOnce(&mut Instance3<M>) -> Result<Status, Failure>,
) -> fmi3Status {
    let call = |inst: &mut Instance3<M>| {
        inst.inner.log.call(|| function.to_string());
        inst.inner.log.take_warned();
        match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
            // A call that raised a warning and succeeded returns fmi3Warning (its caveat is logged).
            Ok(Ok(Status::Ok)) if inst.inner.log.take_warned() => fmi3Status_fmi3Warning,
            Ok(Err(failure)) if inst.is_scheduled() => {
                let message = scheduled_message(&failure.message);
                status(Err(Failure { message, ..failure }), &inst.inner.log)
            }
            Ok(result) => status(result, &inst.inner.log),
            Err(payload) => {
                inst.inner.log.error(&format!(
                    "{function}: internal error ({}); the instance is now in the error state",
                    panic_text(payload.as_ref())
                ));
                inst.inner.poison();
                fmi3Status_fmi3Error
            }
        }
    };
    registry::with::<Instance3<M>, _>(token(c), call, |why| refuse(c, function, why))
}

/// Writes `value` to a single out-pointer of the caller, refused when NULL.
///
/// # Safety
/// `out` must be NULL or point to room for an aligned `T` (written, never read).
unsafe fn put<T>(out: *mut T, value: T, what: &str) -> Result<(), Failure> {
    if out.is_null() {
        return Err(format!("{what} is NULL").into());
    }
    // SAFETY: `out` is non-NULL (checked above) and points to room for an aligned `T` (this
    // function's contract); `write` reads and drops nothing there.
    unsafe { out.write(value) };
    Ok(())
}

/// # Safety
/// The FMI 3.0 contract of fmi3InstantiateModelExchange/CoSimulation/ScheduledExecution
/// (`scheduled`: a Co-Simulation instance under Scheduled Execution's state machine):
/// `instance_name` and `token` NULL or NUL-terminated strings; `log_message` NULL or callable
/// with `environment` until the instance is freed.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Fmu3>(
    interface: Interface,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    logging_on: bool,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    refusal: Option<String>,
    scheduled: bool,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `instance_name` is NULL or NUL-terminated (this function's contract).
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        let function = match interface {
            _ if scheduled => "fmi3InstantiateScheduledExecution",
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
        };
        let log = Logger::new3(log_message, environment, &name, logging_on);
        let refuse = |why: String| {
            log.error(&format!("{function}: {why}"));
            if log_message.is_none() {
                eprintln!("{}: {function}({name}): {why}", M::MODEL_IDENTIFIER);
            }
            std::ptr::null_mut()
        };
        if let Some(why) = refusal {
            return refuse(why);
        }
        if name.trim().is_empty() {
            return refuse("instanceName is NULL, empty or white space only".into());
        }
        if interface == Interface::ModelExchange && !M::MODEL_EXCHANGE {
            return refuse(format!(
                "Model Exchange is not supported: {} is a Co-Simulation FMU only",
                M::MODEL_IDENTIFIER
            ));
        }
        // SAFETY: `instantiation_token` is NULL or NUL-terminated (this function's contract).
        match unsafe { string(instantiation_token) } {
            Some(t) if t == M::INSTANTIATION_TOKEN => {}
            other => {
                return refuse(format!(
                    "instantiationToken {other:?} does not match this binary's {} (modelDescription.xml and binary are from different builds)",
                    M::INSTANTIATION_TOKEN
                ))
            }
        }
        if scheduled && M::CLOCK.is_none() {
            return refuse(format!(
                "Scheduled Execution is not supported: {} declares no <ScheduledExecution> (and no clock)",
                M::MODEL_IDENTIFIER
            ));
        }
        let reporter = log.reporter();
        let make = |token| {
            let inner = Instance::<M>::of(interface, log.clone().speaking_for(token));
            if scheduled {
                Instance3::scheduled(inner)
            } else {
                Instance3::new(inner)
            }
        };
        match registry::insert_with(make, reporter) {
            Ok(token) => token as usize as fmi3Instance,
            Err(e) => refuse(e),
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// Frees at once or, while the instance is inside a call, when that call returns.
pub fn free_instance<M: Fmu3>(c: fmi3Instance) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        match registry::access::<Instance3<M>>(token(c)) {
            Ok(mut access) => access.get().inner.log.call(|| "fmi3FreeInstance".into()),
            Err(Refusal::Unknown) => return,
            Err(Refusal::Busy { .. }) => {}
        }
        match registry::free::<Instance3<M>>(token(c)) {
            Ok(Freed::Now(instance)) => drop(instance),
            Ok(Freed::Deferred) => registry::report(token(c), |log| {
                log.call(|| {
                    "fmi3FreeInstance: the instance is inside another call; it is freed when that call returns".into()
                })
            }),
            Err(_) => {}
        }
    }));
}

/// # Safety
/// The FMI 3.0 contract of fmi3SetDebugLogging: `categories` NULL or pointing to `n` strings,
/// each NULL or NUL-terminated.
pub unsafe fn set_debug_logging<M: Fmu3>(
    c: fmi3Instance,
    logging_on: bool,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3SetDebugLogging", |inst| {
        inst.require(Call3::SetDebugLogging, "fmi3SetDebugLogging")?;
        // SAFETY: `categories` is NULL or points to `n` strings (this function's contract).
        let raw = unsafe { slice(categories, n, "fmi3SetDebugLogging: categories") }?;
        let names = raw
            .iter()
            .map(|&p| {
                // SAFETY: each of the `n` categories is NULL or NUL-terminated (the contract).
                unsafe { string(p) }.ok_or_else(|| "fmi3SetDebugLogging: a category is NULL".into())
            })
            .collect::<Result<Vec<_>, Failure>>()?;
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.inner.set_debug_logging(logging_on, &refs)?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3GetFloat64: `vr` NULL or pointing to `nvr` value references,
/// `values` NULL or pointing to room for `n` Float64 (not overlapping `vr`).
pub unsafe fn get_float64<M: Fmu3>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3GetFloat64", |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, "fmi3GetFloat64: valueReferences") }?;
        // SAFETY: `values` is NULL or has room for `n` Float64, apart from `vr` (the same).
        let out = unsafe { slice_mut(values, n, "fmi3GetFloat64: values") }?;
        inst.get_float64(vrs, out)?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3SetFloat64: `vr` NULL or pointing to `nvr` value references,
/// `values` NULL or pointing to `n` Float64.
pub unsafe fn set_float64<M: Fmu3>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3SetFloat64", |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, "fmi3SetFloat64: valueReferences") }?;
        // SAFETY: `values` is NULL or points to `n` Float64 (the same).
        let values = unsafe { slice(values, n, "fmi3SetFloat64: values") }?;
        inst.set_float64(vrs, values)?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3GetInt32: `vr` NULL or pointing to `nvr` value references,
/// `values` NULL or pointing to room for `n` Int32.
pub unsafe fn get_int32<M: Fmu3>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3GetInt32", |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, "fmi3GetInt32: valueReferences") }?;
        // SAFETY: `values` is NULL or has room for `n` Int32, apart from `vr` (the same).
        let out = unsafe { slice_mut(values, n, "fmi3GetInt32: values") }?;
        let mut buffer = vec![0; n];
        inst.get_int32(vrs, &mut buffer)?;
        for (o, b) in out.iter_mut().zip(buffer) {
            o.write(b);
        }
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3SetInt32: `vr` NULL or pointing to `nvr` value references,
/// `values` NULL or pointing to `n` Int32.
pub unsafe fn set_int32<M: Fmu3>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3SetInt32", |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, "fmi3SetInt32: valueReferences") }?;
        // SAFETY: `values` is NULL or points to `n` Int32 (the same).
        let values = unsafe { slice(values, n, "fmi3SetInt32: values") }?;
        inst.set_int32(vrs, values)?;
        Ok(OK)
    })
}

/// Booleans cross as bytes (C's `bool`): a byte other than 0 is true, never viewed as a Rust
/// `bool` before it is checked.
///
/// # Safety
/// The FMI 3.0 contract of fmi3GetBoolean: `vr` NULL or pointing to `nvr` value references,
/// `values` NULL or pointing to room for `n` Booleans (one byte each).
pub unsafe fn get_boolean<M: Fmu3>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut u8,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3GetBoolean", |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, "fmi3GetBoolean: valueReferences") }?;
        // SAFETY: `values` is NULL or has room for `n` bytes, apart from `vr` (the same).
        let out = unsafe { slice_mut(values, n, "fmi3GetBoolean: values") }?;
        let mut buffer = vec![false; n];
        inst.get_boolean(vrs, &mut buffer)?;
        for (o, b) in out.iter_mut().zip(buffer) {
            o.write(u8::from(b));
        }
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3SetBoolean: `vr` NULL or pointing to `nvr` value references,
/// `values` NULL or pointing to `n` Booleans (one byte each).
pub unsafe fn set_boolean<M: Fmu3>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const u8,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3SetBoolean", |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, "fmi3SetBoolean: valueReferences") }?;
        // SAFETY: `values` is NULL or points to `n` bytes (the same).
        let values = unsafe { slice(values, n, "fmi3SetBoolean: values") }?;
        let values: Vec<bool> = values.iter().map(|&b| b != 0).collect();
        inst.set_boolean(vrs, &values)?;
        Ok(OK)
    })
}

/// A getter or setter of a type no variable of this family has: with any value reference it is
/// refused (the references are not even read: every one is unknown).
pub fn no_variables<M: Fmu3>(
    c: fmi3Instance,
    function: &'static str,
    call: Call3,
    type_name: &'static str,
    nvr: usize,
) -> fmi3Status {
    with_instance3::<M>(c, function, |inst| {
        inst.require(call, function)?;
        if nvr == 0 {
            return Ok(OK);
        }
        Err(Failure::error(format!(
            "{function}: {} has no {type_name} variables, so none of the {nvr} value references is known",
            M::MODEL_IDENTIFIER
        )))
    })
}

/// A function this FMU does not provide, after the call-order check: fmi3Error with the
/// capability that says so.
pub fn not_provided<M: Fmu3>(
    c: fmi3Instance,
    function: &'static str,
    call: Call3,
    why: &'static str,
) -> fmi3Status {
    with_instance3::<M>(c, function, |inst| {
        inst.require(call, function)?;
        Err(Failure::error(format!("{function}: not supported ({why})")))
    })
}

/// fmi3ActivateModelPartition: one sample of the controller at `activation_time`.
pub fn activate_model_partition<M: Fmu3>(
    c: fmi3Instance,
    clock: fmi3ValueReference,
    activation_time: f64,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3ActivateModelPartition", |inst| {
        inst.activate(clock, activation_time)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3GetIntervalDecimal (`qualifiers` non-NULL) and
/// fmi3GetShiftDecimal (`qualifiers` NULL): `vr` NULL or pointing to `nvr` value references,
/// `values` and a non-NULL `qualifiers` NULL or pointing to room for `nvr` values each.
pub unsafe fn get_interval_decimal<M: Fmu3>(
    c: fmi3Instance,
    shift: bool,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let function = if shift {
        "fmi3GetShiftDecimal"
    } else {
        "fmi3GetIntervalDecimal"
    };
    with_instance3::<M>(c, function, |inst| {
        // SAFETY: `vr` is NULL or points to `nvr` value references (this function's contract).
        let vrs = unsafe { slice(vr, nvr, &format!("{function}: valueReferences")) }?;
        let (answer, changed) = inst.interval(vrs, shift)?;
        // SAFETY: `values` is NULL or has room for `nvr` Float64 (the contract).
        let out = unsafe { slice_mut(values, nvr, &format!("{function}: values")) }?;
        let qualifier = if changed {
            fmi3IntervalQualifier_fmi3IntervalChanged
        } else {
            fmi3IntervalQualifier_fmi3IntervalUnchanged
        };
        if !shift {
            // SAFETY: `qualifiers` is NULL or has room for `nvr` qualifiers (the contract).
            let q = unsafe { slice_mut(qualifiers, nvr, "fmi3GetIntervalDecimal: qualifiers") }?;
            for o in q.iter_mut() {
                o.write(qualifier);
            }
        }
        for (o, v) in out.iter_mut().zip(answer) {
            o.write(v);
        }
        Ok(OK)
    })
}

/// A clock function this FMU does not provide: in Scheduled Execution with the reason its one
/// clock gives (`in_scheduled`), otherwise that it has no clock it could be asked of.
pub fn clock_not_provided<M: Fmu3>(
    c: fmi3Instance,
    function: &'static str,
    call: Call3,
    in_scheduled: &'static str,
) -> fmi3Status {
    with_instance3::<M>(c, function, |inst| {
        inst.require(call, function)?;
        let why = match M::CLOCK {
            Some(_) if inst.is_scheduled() => in_scheduled,
            Some(_) => "Co-Simulation without Event Mode: the clock runs the model partition of Scheduled Execution only",
            None => "no clocks",
        };
        Err(Failure::error(format!("{function}: not supported ({why})")))
    })
}

pub fn enter_initialization_mode<M: Fmu3>(
    c: fmi3Instance,
    tolerance_defined: bool,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3EnterInitializationMode", |inst| {
        inst.enter_initialization_mode(
            tolerance_defined.then_some(tolerance),
            start_time,
            stop_time_defined.then_some(stop_time),
        )?;
        Ok(OK)
    })
}

/// One row of the state machine and one method of the instance: the calls without pointers.
pub fn simple<M: Fmu3>(
    c: fmi3Instance,
    function: &'static str,
    call: Call3,
    f: impl FnOnce(&mut Instance<M>) -> Result<(), Failure>,
) -> fmi3Status {
    with_instance3::<M>(c, function, |inst| {
        inst.require(call, function)?;
        f(&mut inst.inner)?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3DoStep: the four out-pointers NULL or pointing to room for their
/// values (written, never read).
pub unsafe fn do_step<M: Fmu3>(
    c: fmi3Instance,
    t: f64,
    h: f64,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> fmi3Status {
    with_instance3::<M>(c, "fmi3DoStep", |inst| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return Err("fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL".into());
        }
        let result = inst.do_step(t, h);
        let reached = inst.inner.time();
        // SAFETY: each pointer is non-NULL (checked above) with room for its value (this
        // function's contract).
        unsafe { put(event_handling_needed, false, "eventHandlingNeeded") }?;
        // SAFETY: the same, for the second out-value.
        unsafe { put(terminate_simulation, false, "terminateSimulation") }?;
        // SAFETY: the same, for the third.
        unsafe { put(early_return, false, "earlyReturn") }?;
        // SAFETY: the same, for the fourth.
        unsafe { put(last_successful_time, reached, "lastSuccessfulTime") }?;
        result
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3UpdateDiscreteStates: the six out-pointers NULL or pointing to
/// room for their values.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Fmu3>(
    c: fmi3Instance,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_changed: *mut bool,
    values_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::UpdateDiscreteStates, F)?;
        if discrete_states_need_update.is_null()
            || terminate_simulation.is_null()
            || nominals_changed.is_null()
            || values_changed.is_null()
            || next_event_time_defined.is_null()
            || next_event_time.is_null()
        {
            return Err(format!("{F}: an out-argument is NULL").into());
        }
        let EventInfo {
            new_discrete_states_needed,
            terminate_simulation: terminate,
            nominals_of_continuous_states_changed,
            values_of_continuous_states_changed,
            next_event_time: next,
        } = inst.inner.new_discrete_states()?;
        // SAFETY: non-NULL (checked above), room for a bool (this function's contract).
        unsafe { put(discrete_states_need_update, new_discrete_states_needed, F) }?;
        // SAFETY: the same, for the second out-value.
        unsafe { put(terminate_simulation, terminate, F) }?;
        // SAFETY: the same, for the third.
        unsafe { put(nominals_changed, nominals_of_continuous_states_changed, F) }?;
        // SAFETY: the same, for the fourth.
        unsafe { put(values_changed, values_of_continuous_states_changed, F) }?;
        // SAFETY: the same, for the fifth.
        unsafe { put(next_event_time_defined, next.is_some(), F) }?;
        // SAFETY: the same, for the sixth (an f64).
        unsafe { put(next_event_time, next.unwrap_or(0.0), F) }?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3CompletedIntegratorStep: `enter_event_mode` and
/// `terminate_simulation` NULL or pointing to room for a bool each.
pub unsafe fn completed_integrator_step<M: Fmu3>(
    c: fmi3Instance,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> fmi3Status {
    const F: &str = "fmi3CompletedIntegratorStep";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::CompletedIntegratorStep, F)?;
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return Err(format!("{F}: enterEventMode or terminateSimulation is NULL").into());
        }
        let (enter, terminate) = inst.inner.completed_integrator_step()?;
        // SAFETY: non-NULL (checked above), room for a bool (this function's contract).
        unsafe { put(enter_event_mode, enter, F) }?;
        // SAFETY: the same, for the second out-value.
        unsafe { put(terminate_simulation, terminate, F) }?;
        Ok(OK)
    })
}

/// Model Exchange's array getters (states, derivatives, event indicators, nominals).
///
/// # Safety
/// `values` NULL or pointing to room for `n` Float64 (written, never read).
pub unsafe fn get_array<M: Fmu3>(
    c: fmi3Instance,
    function: &'static str,
    call: Call3,
    values: *mut f64,
    n: usize,
    get: fn(&mut Instance3<M>, &mut [f64]) -> Result<(), Failure>,
) -> fmi3Status {
    with_instance3::<M>(c, function, |inst| {
        inst.require(call, function)?;
        // SAFETY: `values` is NULL or points to room for `n` Float64 (this function's contract).
        let out = unsafe { slice_mut(values, n, &format!("{function}: array")) }?;
        let mut buffer = vec![0.0; n];
        get(inst, &mut buffer)?;
        for (o, b) in out.iter_mut().zip(buffer) {
            o.write(b);
        }
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3SetContinuousStates: `x` NULL or pointing to `n` Float64.
pub unsafe fn set_continuous_states<M: Fmu3>(
    c: fmi3Instance,
    x: *const f64,
    n: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetContinuousStates";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::SetContinuousStates, F)?;
        // SAFETY: `x` is NULL or points to `n` Float64 (this function's contract).
        let x = unsafe { slice(x, n, "fmi3SetContinuousStates: continuousStates") }?;
        inst.inner.set_continuous_states(x)?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3GetNumberOfXXX: `out` NULL or pointing to room for a `size_t`.
pub unsafe fn get_number_of<M: Fmu3>(
    c: fmi3Instance,
    function: &'static str,
    out: *mut usize,
    n: usize,
) -> fmi3Status {
    with_instance3::<M>(c, function, |inst| {
        inst.require(Call3::GetNumberOf, function)?;
        // SAFETY: `out` is NULL or has room for a `size_t` (this function's contract).
        unsafe { put(out, n, function) }?;
        Ok(OK)
    })
}

/// fmi3GetDirectionalDerivative or fmi3GetAdjointDerivative (`adjoint`).
///
/// # Safety
/// The FMI 3.0 contract: `unknowns`, `knowns` NULL or pointing to `nu`, `nk` value references,
/// `seed` NULL or pointing to `ns` Float64, `sensitivity` NULL or pointing to room for `nsens`
/// Float64 (overlapping none of the others).
#[allow(clippy::too_many_arguments)]
pub unsafe fn derivative<M: Fmu3>(
    c: fmi3Instance,
    adjoint: bool,
    unknowns: *const fmi3ValueReference,
    nu: usize,
    knowns: *const fmi3ValueReference,
    nk: usize,
    seed: *const f64,
    ns: usize,
    sensitivity: *mut f64,
    nsens: usize,
) -> fmi3Status {
    let function = if adjoint {
        "fmi3GetAdjointDerivative"
    } else {
        "fmi3GetDirectionalDerivative"
    };
    with_instance3::<M>(c, function, |inst| {
        if !M::DIRECTIONAL_DERIVATIVES {
            inst.require(Call3::GetDerivatives, function)?;
            return Err(format!(
                "{function}: not supported ({} declares providesDirectionalDerivatives=\"false\")",
                M::MODEL_IDENTIFIER
            )
            .into());
        }
        // SAFETY: `unknowns` is NULL or points to `nu` references (this function's contract).
        let unknowns = unsafe { slice(unknowns, nu, &format!("{function}: unknowns")) }?;
        // SAFETY: `knowns` is NULL or points to `nk` references (the same).
        let knowns = unsafe { slice(knowns, nk, &format!("{function}: knowns")) }?;
        // SAFETY: `seed` is NULL or points to `ns` Float64 (the same).
        let seed = unsafe { slice(seed, ns, &format!("{function}: seed")) }?;
        // SAFETY: `sensitivity` is NULL or has room for `nsens` Float64, apart from the inputs.
        let out = unsafe { slice_mut(sensitivity, nsens, &format!("{function}: sensitivity")) }?;
        let mut result = vec![0.0; nsens];
        if adjoint {
            inst.adjoint_derivative(unknowns, knowns, seed, &mut result)?;
        } else {
            inst.directional_derivative(unknowns, knowns, seed, &mut result)?;
        }
        for (o, r) in out.iter_mut().zip(result) {
            o.write(r);
        }
        Ok(OK)
    })
}

/// An `fmi3FMUState` is a token of the instance's state registry, never dereferenced.
fn state_token(state: fmi3FMUState) -> u64 {
    state as usize as u64
}

/// Keeps `snapshot` in the state `*slot` names (one of this instance's) or a new one.
fn hand_out<M: Fmu3>(
    inst: &mut Instance3<M>,
    slot: &mut fmi3FMUState,
    snapshot: super::fmu_state::Snapshot<M>,
    function: &str,
) -> Result<Status, Failure> {
    let existing = (!slot.is_null()).then(|| state_token(*slot));
    let token = inst.inner.states.store(existing, snapshot, function)?;
    *slot = token as usize as fmi3FMUState;
    Ok(OK)
}

/// # Safety
/// The FMI 3.0 contract of fmi3GetFMUState: `state` NULL or pointing to an `fmi3FMUState` (NULL
/// or one of this instance's) that nothing else uses during the call.
pub unsafe fn get_fmu_state<M: Fmu3>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3GetFMUState";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::FmuState, F)?;
        // SAFETY: `state` is NULL (then `None`) or points to an initialized `fmi3FMUState` that
        // is ours for the call (this function's contract).
        let slot = unsafe { state.as_mut() }.ok_or("fmi3GetFMUState: FMUState is NULL")?;
        let snapshot = inst.inner.snapshot(F)?;
        hand_out(inst, slot, snapshot, F)
    })
}

pub fn set_fmu_state<M: Fmu3>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3SetFMUState";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::FmuState, F)?;
        let snapshot = inst.inner.states.get(state_token(state), F)?.clone();
        inst.inner.restore(&snapshot)?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3FreeFMUState: `state` NULL or pointing to an `fmi3FMUState`.
pub unsafe fn free_fmu_state<M: Fmu3>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::FmuState, F)?;
        // SAFETY: `state` is NULL (then `None`) or points to an initialized `fmi3FMUState` that
        // is ours for the call (this function's contract).
        let slot = unsafe { state.as_mut() }.ok_or("fmi3FreeFMUState: FMUState is NULL")?;
        if slot.is_null() {
            return Ok(OK);
        }
        inst.inner.states.free(state_token(*slot), F)?;
        *slot = std::ptr::null_mut();
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3SerializedFMUStateSize: `size` NULL or room for a `size_t`.
pub unsafe fn serialized_size<M: Fmu3>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::FmuState, F)?;
        let bytes = inst.encode(state_token(state), F)?;
        // SAFETY: `size` is NULL or has room for a `size_t` (this function's contract).
        unsafe { put(size, bytes.len(), "fmi3SerializedFMUStateSize: size") }?;
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3SerializeFMUState: `bytes` NULL or room for `size` bytes.
pub unsafe fn serialize<M: Fmu3>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::FmuState, F)?;
        let encoded = inst.encode(state_token(state), F)?;
        if size < encoded.len() {
            return Err(format!(
                "{F}: size {size} is smaller than the state's {} bytes",
                encoded.len()
            )
            .into());
        }
        // SAFETY: `bytes` is NULL or has room for `size >= encoded.len()` bytes (the contract).
        let out = unsafe {
            slice_mut(
                bytes,
                encoded.len(),
                "fmi3SerializeFMUState: serializedState",
            )
        }?;
        for (o, &b) in out.iter_mut().zip(&encoded) {
            o.write(b);
        }
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3.0 contract of fmi3DeserializeFMUState: `bytes` NULL or pointing to `size` bytes;
/// `state` NULL or pointing to an `fmi3FMUState` (NULL or one of this instance's).
pub unsafe fn deserialize<M: Fmu3>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    with_instance3::<M>(c, F, |inst| {
        inst.require(Call3::FmuState, F)?;
        // SAFETY: `state` is NULL (then `None`) or points to an initialized `fmi3FMUState` that
        // is ours for the call (this function's contract).
        let slot = unsafe { state.as_mut() }.ok_or("fmi3DeserializeFMUState: FMUState is NULL")?;
        if size == 0 {
            return Err(format!("{F}: size is 0").into());
        }
        // SAFETY: `bytes` is NULL or points to `size` bytes (this function's contract).
        let raw = unsafe { slice(bytes, size, "fmi3DeserializeFMUState: serializedState") }?;
        if !slot.is_null() {
            inst.inner.states.get(state_token(*slot), F)?;
        }
        let snapshot = inst.decode(raw)?;
        hand_out(inst, slot, snapshot, F)
    })
}

/// Expands to every FMI 3.0 function (common, Model Exchange, Co-Simulation, Scheduled
/// Execution) for the model type `$model`, which implements [`Fmu3`]. A Co-Simulation-only
/// model exports the Model Exchange functions too (one export list for every FMU):
/// fmi3InstantiateModelExchange refuses it, so its instances never reach the states those
/// functions need.
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case)]
            use super::*;
            use $crate::fmi::abi3;
            use $crate::fmi::fmi3::Instance3;
            use $crate::fmi::instance::Interface;
            use $crate::fmi::state_machine::Call3;
            use $crate::fmi_sys::fmi3::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
                abi3::VERSION3.as_ptr()
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SetDebugLogging: `cats` NULL or pointing to `n`
            /// strings, each NULL or NUL-terminated.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                on: fmi3Boolean,
                n: usize,
                cats: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `set_debug_logging`'s (FMI 3.0's).
                unsafe { abi3::set_debug_logging::<M>(c, on, n, cats) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3InstantiateModelExchange: `name` and `token` NULL or
            /// NUL-terminated; `log` NULL or callable with `env` until the instance is freed.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: fmi3String,
                token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                // SAFETY: this function's contract is `instantiate`'s (FMI 3.0's).
                unsafe {
                    abi3::instantiate::<M>(
                        Interface::ModelExchange,
                        name,
                        token,
                        logging_on,
                        env,
                        log,
                        None,
                        false,
                    )
                }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3InstantiateCoSimulation: `name` and `token` NULL or
            /// NUL-terminated; `log` NULL or callable with `env` until the instance is freed
            /// (the required intermediate variables are not read: none may be asked for).
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String,
                token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                _early_return_allowed: fmi3Boolean,
                _required: *const fmi3ValueReference,
                n_required: usize,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _intermediate_update: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                let refusal = if event_mode_used {
                    Some("eventModeUsed = true, but the FMU declares hasEventMode=\"false\"".to_string())
                } else if n_required > 0 {
                    Some(format!("{n_required} required intermediate variables, but the FMU declares providesIntermediateUpdate=\"false\""))
                } else {
                    None
                };
                // SAFETY: this function's contract is `instantiate`'s (FMI 3.0's).
                unsafe {
                    abi3::instantiate::<M>(
                        Interface::CoSimulation,
                        name,
                        token,
                        logging_on,
                        env,
                        log,
                        refusal,
                        false,
                    )
                }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3InstantiateScheduledExecution: `name` and `token`
            /// NULL or NUL-terminated; `log` NULL or callable with `env` until the instance is
            /// freed (the clock-update and preemption callbacks are never called: the one
            /// clock is an input clock and there is one model partition).
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: fmi3String,
                token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _clock_update: fmi3ClockUpdateCallback,
                _lock: fmi3LockPreemptionCallback,
                _unlock: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                // SAFETY: this function's contract is `instantiate`'s (FMI 3.0's).
                unsafe {
                    abi3::instantiate::<M>(
                        Interface::CoSimulation,
                        name,
                        token,
                        logging_on,
                        env,
                        log,
                        None,
                        true,
                    )
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                abi3::free_instance::<M>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                tol_defined: fmi3Boolean,
                tol: fmi3Float64,
                start: fmi3Float64,
                stop_defined: fmi3Boolean,
                stop: fmi3Float64,
            ) -> fmi3Status {
                abi3::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[no_mangle]
            pub extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                abi3::simple::<M>(c, "fmi3ExitInitializationMode", Call3::ExitInitializationMode, |i| {
                    i.exit_initialization_mode()
                })
            }
            #[no_mangle]
            pub extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                abi3::simple::<M>(c, "fmi3EnterEventMode", Call3::EnterEventMode, |i| {
                    i.enter_event_mode()
                })
            }
            #[no_mangle]
            pub extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                abi3::simple::<M>(c, "fmi3Terminate", Call3::Terminate, |i| i.terminate())
            }
            #[no_mangle]
            pub extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                abi3::simple::<M>(c, "fmi3Reset", Call3::Reset, |i| i.reset())
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetFloat64: `vr` NULL or pointing to `nvr`
            /// references, `v` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                v: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_float64`'s (FMI 3.0's).
                unsafe { abi3::get_float64::<M>(c, vr, nvr, v, n) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SetFloat64: `vr` NULL or pointing to `nvr`
            /// references, `v` NULL or pointing to `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                v: *const fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `set_float64`'s (FMI 3.0's).
                unsafe { abi3::set_float64::<M>(c, vr, nvr, v, n) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetInt32: `vr` NULL or pointing to `nvr`
            /// references, `v` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                v: *mut fmi3Int32,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_int32`'s (FMI 3.0's).
                unsafe { abi3::get_int32::<M>(c, vr, nvr, v, n) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SetInt32: `vr` NULL or pointing to `nvr`
            /// references, `v` NULL or pointing to `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                v: *const fmi3Int32,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `set_int32`'s (FMI 3.0's).
                unsafe { abi3::set_int32::<M>(c, vr, nvr, v, n) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetBoolean: `vr` NULL or pointing to `nvr`
            /// references, `v` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                v: *mut fmi3Boolean,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_boolean`'s (FMI 3.0's; a C bool is
                // one byte).
                unsafe { abi3::get_boolean::<M>(c, vr, nvr, v.cast::<u8>(), n) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SetBoolean: `vr` NULL or pointing to `nvr`
            /// references, `v` NULL or pointing to `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                v: *const fmi3Boolean,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `set_boolean`'s (FMI 3.0's; a C bool is
                // one byte, read as a byte).
                unsafe { abi3::set_boolean::<M>(c, vr, nvr, v.cast::<u8>(), n) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetFloat32(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3Float32,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetFloat32", Call3::Get, "Float32", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetFloat32(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3Float32,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetFloat32", Call3::SetDiscrete, "Float32", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetInt8(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3Int8,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetInt8", Call3::Get, "Int8", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetInt8(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3Int8,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetInt8", Call3::SetDiscrete, "Int8", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetUInt8(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3UInt8,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetUInt8", Call3::Get, "UInt8", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetUInt8(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3UInt8,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetUInt8", Call3::SetDiscrete, "UInt8", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetInt16(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3Int16,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetInt16", Call3::Get, "Int16", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetInt16(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3Int16,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetInt16", Call3::SetDiscrete, "Int16", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetUInt16(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3UInt16,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetUInt16", Call3::Get, "UInt16", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetUInt16(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3UInt16,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetUInt16", Call3::SetDiscrete, "UInt16", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetUInt32(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3UInt32,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetUInt32", Call3::Get, "UInt32", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetUInt32(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3UInt32,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetUInt32", Call3::SetDiscrete, "UInt32", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetInt64(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3Int64,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetInt64", Call3::Get, "Int64", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetInt64(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3Int64,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetInt64", Call3::SetDiscrete, "Int64", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetUInt64(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3UInt64,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetUInt64", Call3::Get, "UInt64", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetUInt64(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3UInt64,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetUInt64", Call3::SetDiscrete, "UInt64", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetString(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *mut fmi3String,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetString", Call3::Get, "String", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetString(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _v: *const fmi3String,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetString", Call3::SetDiscrete, "String", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetBinary(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _sizes: *mut usize,
                _v: *mut fmi3Binary,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3GetBinary", Call3::Get, "Binary", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetBinary(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                nvr: usize,
                _sizes: *const usize,
                _v: *const fmi3Binary,
                _n: usize,
            ) -> fmi3Status {
                abi3::no_variables::<M>(c, "fmi3SetBinary", Call3::SetDiscrete, "Binary", nvr)
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetClock(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _v: *mut fmi3Clock,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3GetClock", Call3::Clocks, "the clock is an input clock, activated by fmi3ActivateModelPartition; Get/SetClock belong to Event Mode")
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetClock(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _v: *const fmi3Clock,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3SetClock", Call3::Clocks, "Scheduled Execution activates the clock with fmi3ActivateModelPartition; Get/SetClock belong to Event Mode")
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance,
                _vr: fmi3ValueReference,
                _n: *mut usize,
            ) -> fmi3Status {
                abi3::not_provided::<M>(
                    c,
                    "fmi3GetNumberOfVariableDependencies",
                    Call3::GetVariableDependencies,
                    "providesPerElementDependencies=\"false\": the model description's ModelStructure lists them",
                )
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                _dependent: fmi3ValueReference,
                _element_of_dependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _element_of_independents: *mut usize,
                _kinds: *mut fmi3DependencyKind,
                _n: usize,
            ) -> fmi3Status {
                abi3::not_provided::<M>(
                    c,
                    "fmi3GetVariableDependencies",
                    Call3::GetVariableDependencies,
                    "providesPerElementDependencies=\"false\": the model description's ModelStructure lists them",
                )
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetFMUState: `s` NULL or pointing to an
            /// `fmi3FMUState` (NULL or one of this instance's).
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: this function's contract is `get_fmu_state`'s (FMI 3.0's).
                unsafe { abi3::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                abi3::set_fmu_state::<M>(c, s)
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3FreeFMUState: `s` NULL or pointing to an
            /// `fmi3FMUState`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: this function's contract is `free_fmu_state`'s (FMI 3.0's).
                unsafe { abi3::free_fmu_state::<M>(c, s) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SerializedFMUStateSize: `size` NULL or room for a
            /// `size_t`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance,
                s: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `serialized_size`'s (FMI 3.0's).
                unsafe { abi3::serialized_size::<M>(c, s, size) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SerializeFMUState: `bytes` NULL or room for `size`
            /// bytes.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance,
                s: fmi3FMUState,
                bytes: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `serialize`'s (FMI 3.0's).
                unsafe { abi3::serialize::<M>(c, s, bytes, size) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3DeserializeFMUState: `bytes` NULL or pointing to
            /// `size` bytes; `s` NULL or pointing to an `fmi3FMUState`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance,
                bytes: *const fmi3Byte,
                size: usize,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `deserialize`'s (FMI 3.0's).
                unsafe { abi3::deserialize::<M>(c, bytes, size, s) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetDirectionalDerivative: `u`, `k` NULL or pointing
            /// to `nu`, `nk` references, `seed` to `ns` values, `out` to room for `nout`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                u: *const fmi3ValueReference,
                nu: usize,
                k: *const fmi3ValueReference,
                nk: usize,
                seed: *const fmi3Float64,
                ns: usize,
                out: *mut fmi3Float64,
                nout: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `derivative`'s (FMI 3.0's).
                unsafe { abi3::derivative::<M>(c, false, u, nu, k, nk, seed, ns, out, nout) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetAdjointDerivative: `u`, `k` NULL or pointing to
            /// `nu`, `nk` references, `seed` to `ns` values, `out` to room for `nout`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                u: *const fmi3ValueReference,
                nu: usize,
                k: *const fmi3ValueReference,
                nk: usize,
                seed: *const fmi3Float64,
                ns: usize,
                out: *mut fmi3Float64,
                nout: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `derivative`'s (FMI 3.0's).
                unsafe { abi3::derivative::<M>(c, true, u, nu, k, nk, seed, ns, out, nout) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                abi3::not_provided::<M>(c, "fmi3EnterConfigurationMode", Call3::EnterConfigurationMode, "no structural parameters")
            }
            #[no_mangle]
            pub extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                abi3::not_provided::<M>(c, "fmi3ExitConfigurationMode", Call3::ExitConfigurationMode, "no structural parameters")
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetIntervalDecimal: `vr` NULL or pointing to `nvr`
            /// references, `intervals` and `qualifiers` NULL or room for `nvr` values each.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                intervals: *mut fmi3Float64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_interval_decimal`'s (FMI 3.0's).
                unsafe { abi3::get_interval_decimal::<M>(c, false, vr, nvr, intervals, qualifiers) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetIntervalFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3GetIntervalFraction", Call3::GetInterval, "supportsFraction=\"false\": read the interval with fmi3GetIntervalDecimal")
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetShiftDecimal: `vr` NULL or pointing to `nvr`
            /// references, `shifts` NULL or room for `nvr` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                shifts: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_interval_decimal`'s with no qualifiers.
                unsafe { abi3::get_interval_decimal::<M>(c, true, vr, nvr, shifts, ::std::ptr::null_mut()) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetShiftFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3GetShiftFraction", Call3::GetInterval, "supportsFraction=\"false\": read the shift with fmi3GetShiftDecimal")
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetIntervalDecimal(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _intervals: *const fmi3Float64,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3SetIntervalDecimal", Call3::Clocks, "intervalVariability=\"constant\": the interval is the description's")
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetIntervalFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3SetIntervalFraction", Call3::Clocks, "intervalVariability=\"constant\": the interval is the description's")
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetShiftDecimal(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _shifts: *const fmi3Float64,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3SetShiftDecimal", Call3::Clocks, "intervalVariability=\"constant\": the shift is 0")
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetShiftFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                abi3::clock_not_provided::<M>(c, "fmi3SetShiftFraction", Call3::Clocks, "intervalVariability=\"constant\": the shift is 0")
            }
            #[no_mangle]
            pub extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                abi3::not_provided::<M>(c, "fmi3EvaluateDiscreteStates", Call3::EvaluateDiscreteStates, "providesEvaluateDiscreteStates=\"false\"")
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3UpdateDiscreteStates: the six out-pointers NULL or
            /// room for their values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                need_update: *mut fmi3Boolean,
                terminate: *mut fmi3Boolean,
                nominals_changed: *mut fmi3Boolean,
                values_changed: *mut fmi3Boolean,
                next_defined: *mut fmi3Boolean,
                next: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `update_discrete_states`'s (FMI 3.0's).
                unsafe {
                    abi3::update_discrete_states::<M>(
                        c,
                        need_update,
                        terminate,
                        nominals_changed,
                        values_changed,
                        next_defined,
                        next,
                    )
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                abi3::simple::<M>(c, "fmi3EnterContinuousTimeMode", Call3::EnterContinuousTimeMode, |i| {
                    i.enter_continuous_time_mode()
                })
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3CompletedIntegratorStep: `enter` and `terminate`
            /// NULL or room for a bool each.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: fmi3Instance,
                _no_prior: fmi3Boolean,
                enter: *mut fmi3Boolean,
                terminate: *mut fmi3Boolean,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `completed_integrator_step`'s.
                unsafe { abi3::completed_integrator_step::<M>(c, enter, terminate) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3SetTime(c: fmi3Instance, t: fmi3Float64) -> fmi3Status {
                abi3::simple::<M>(c, "fmi3SetTime", Call3::SetTime, |i| i.set_time(t))
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3SetContinuousStates: `x` NULL or pointing to `n`
            /// values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: fmi3Instance,
                x: *const fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `set_continuous_states`'s.
                unsafe { abi3::set_continuous_states::<M>(c, x, n) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetContinuousStateDerivatives: `x` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: fmi3Instance,
                x: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 3.0's).
                unsafe {
                    abi3::get_array::<M>(c, "fmi3GetContinuousStateDerivatives", Call3::GetContinuousStateDerivatives, x, n, |i, x| i.inner.get_derivatives(x))
                }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetEventIndicators: `x` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: fmi3Instance,
                x: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 3.0's).
                unsafe {
                    abi3::get_array::<M>(c, "fmi3GetEventIndicators", Call3::GetEventIndicators, x, n, |i, x| i.inner.get_event_indicators(x))
                }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetContinuousStates: `x` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: fmi3Instance,
                x: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 3.0's).
                unsafe {
                    abi3::get_array::<M>(c, "fmi3GetContinuousStates", Call3::GetContinuousStates, x, n, |i, x| i.inner.get_continuous_states(x))
                }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetNominalsOfContinuousStates: `x` NULL or room for `n` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: fmi3Instance,
                x: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `get_array`'s (FMI 3.0's).
                unsafe {
                    abi3::get_array::<M>(c, "fmi3GetNominalsOfContinuousStates", Call3::GetNominalsOfContinuousStates, x, n, |i, x| i.nominals(x))
                }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetNumberOfEventIndicators: `n` NULL or room for a
            /// `size_t`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: fmi3Instance,
                n: *mut usize,
            ) -> fmi3Status {
                let count = <M as $crate::fmi::FmuVariables>::EVENT_INDICATORS;
                // SAFETY: this function's contract is `get_number_of`'s (FMI 3.0's).
                unsafe { abi3::get_number_of::<M>(c, "fmi3GetNumberOfEventIndicators", n, count) }
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3GetNumberOfContinuousStates: `n` NULL or room for a
            /// `size_t`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: fmi3Instance,
                n: *mut usize,
            ) -> fmi3Status {
                let count = <M as $crate::fmi::FmuVariables>::STATE_REFERENCES.len();
                // SAFETY: this function's contract is `get_number_of`'s (FMI 3.0's).
                unsafe { abi3::get_number_of::<M>(c, "fmi3GetNumberOfContinuousStates", n, count) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                abi3::not_provided::<M>(
                    c,
                    "fmi3EnterStepMode",
                    Call3::EnterStepMode,
                    "hasEventMode=\"false\": fmi3ExitInitializationMode enters Step Mode itself",
                )
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _orders: *const fmi3Int32,
                _v: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                abi3::not_provided::<M>(c, "fmi3GetOutputDerivatives", Call3::GetOutputDerivatives, "maxOutputDerivativeOrder=\"0\"")
            }
            /// # Safety
            /// The FMI 3.0 contract of fmi3DoStep: the four out-pointers NULL or room for their
            /// values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                t: fmi3Float64,
                h: fmi3Float64,
                _no_prior: fmi3Boolean,
                event_handling_needed: *mut fmi3Boolean,
                terminate: *mut fmi3Boolean,
                early_return: *mut fmi3Boolean,
                last_successful_time: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: this function's contract is `do_step`'s (FMI 3.0's).
                unsafe {
                    abi3::do_step::<M>(
                        c,
                        t,
                        h,
                        event_handling_needed,
                        terminate,
                        early_return,
                        last_successful_time,
                    )
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi3ActivateModelPartition(
                c: fmi3Instance,
                clock: fmi3ValueReference,
                t: fmi3Float64,
            ) -> fmi3Status {
                abi3::activate_model_partition::<M>(c, clock, t)
            }
            #[allow(dead_code)]
            fn _uses(_: &Instance3<M>) {}
        }
    };
}

/// [`export_fmu3!`](crate::export_fmu3) expanded in this crate's own unit tests, so that its
/// `unsafe` blocks are checked by the lints of `src/lib.rs` (as `abi.rs` does for `export_fmu!`).
#[cfg(test)]
mod export_fmu3_linted {
    use crate::fmus::pass_through::PassThroughPlant;

    crate::export_fmu3!(PassThroughPlant);
}
