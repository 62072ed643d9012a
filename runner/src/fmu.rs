//! One FMI 2.0 Co-Simulation FMU loaded through the `fmi` crate (crates.io): the archive unzipped
//! into a temporary directory (an extracted directory is copied into one), its
//! modelDescription.xml parsed by the crate's schema, the binary opened through fmi-sys's binding;
//! instances made and driven through the crate's safe API. The runner writes no `unsafe`.

use std::ffi::CString;
use std::fmt::Display;
use std::path::Path;
use std::sync::Arc;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance as CsInstance};
use fmi::fmi2::schema::{Causality, Fmi2ModelDescription, ScalarVariable, ScalarVariableElement};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiInstance};
use fmi::CS;

use crate::closed_loop::Slave;

/// A loaded FMU (many instances may share it).
pub struct Fmu {
    import: Fmi2Import,
    pub model_identifier: String,
}

/// Copies the directory `from` into `to` (which exists), recursively.
fn copy_dir(from: &Path, to: &Path) -> std::io::Result<()> {
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            std::fs::create_dir(&target)?;
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)?;
        }
    }
    Ok(())
}

fn import(path: &Path) -> Result<Fmi2Import, String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    if !path.is_dir() {
        return fmi::import::from_path(path).map_err(|e| at(&e));
    }
    // The crate imports an archive, or a directory of its own that it removes when done.
    let dir = tempfile::Builder::new()
        .prefix("hydro-pismc-run")
        .tempdir()
        .map_err(|e| at(&e))?;
    copy_dir(path, dir.path()).map_err(|e| at(&e))?;
    let xml =
        std::fs::read_to_string(dir.path().join("modelDescription.xml")).map_err(|e| at(&e))?;
    Fmi2Import::new(dir, &xml).map_err(|e| at(&e))
}

impl Fmu {
    /// `path` is an .fmu archive or an already extracted directory (copied, not changed).
    pub fn load(path: &Path) -> Result<Arc<Fmu>, String> {
        let import = import(path)?;
        let model_identifier = import
            .model_description()
            .co_simulation
            .as_ref()
            .ok_or_else(|| format!("{}: not a Co-Simulation FMU", path.display()))?
            .model_identifier
            .clone();
        // Load the binary now, so that a missing or broken one fails here; each instance loads
        // its own handle to the same library.
        let binding = import
            .binding(&model_identifier)
            .map_err(|e| format!("{}: cannot load {model_identifier}: {e}", path.display()))?;
        for (name, missing) in [
            ("fmi2Instantiate", binding.fmi2Instantiate.is_err()),
            ("fmi2DoStep", binding.fmi2DoStep.is_err()),
            ("fmi2GetReal", binding.fmi2GetReal.is_err()),
            ("fmi2SetReal", binding.fmi2SetReal.is_err()),
        ] {
            if missing {
                return Err(format!("{model_identifier}: does not export {name}"));
            }
        }
        Ok(Arc::new(Fmu {
            import,
            model_identifier,
        }))
    }

    /// Whether the FMU declares fmi2GetFMUstate and fmi2SetFMUstate (Co-Simulation).
    pub fn can_get_and_set_fmu_state(&self) -> bool {
        let cs = self.import.model_description().co_simulation.as_ref();
        cs.and_then(|c| c.can_get_and_set_fmu_state) == Some(true)
    }

    fn variable(&self, name: &str) -> Result<&ScalarVariable, String> {
        variable(self.import.model_description(), name)
    }
}

/// The named variable of a model description.
fn variable<'a>(md: &'a Fmi2ModelDescription, name: &str) -> Result<&'a ScalarVariable, String> {
    md.model_variable_by_name(name).map_err(|_| {
        let id = md
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.as_str());
        format!("{}: no variable named {name:?}", id.unwrap_or("?"))
    })
}

/// The value reference of `v`, which must be a Real.
fn real_vr(v: &ScalarVariable) -> Result<u32, String> {
    match v.elem {
        ScalarVariableElement::Real(_) => Ok(v.value_reference),
        _ => Err(format!("{} is not a Real", v.name)),
    }
}

/// Messages from the FMU arrive through fmi-sys's C shim (it formats the printf message) into the
/// `log` crate; this prints warnings and errors to stderr.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            eprintln!("[{}] {}: {}", r.target(), r.level(), r.args());
        }
    }
    fn flush(&self) {}
}

static LOGGER: StderrLog = StderrLog;

pub fn install_logger() {
    if log::set_logger(&LOGGER).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}

/// What a failed call says: the instance, the call and the status. Cold and out of line, so the
/// wrappers below keep only the call and a status test, small enough to inline into the step.
#[cold]
#[inline(never)]
fn failed(instance: &CsInstance<CS>, what: &dyn Display, e: Fmi2Error) -> String {
    format!("{}: {what} returned fmi2{e}", instance.name())
}

/// A status other than OK and Warning, numbered as fmi2Status numbers it, and as wide (with a
/// narrower representation the compiler keeps the jump table, see [`refused`]).
#[derive(Clone, Copy)]
#[repr(u32)]
enum Refusal {
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// A call's result, its error as a [`Refusal`]. The crate maps each status to an `Fmi2Error`;
/// mapped back to the status's own number, the compiler folds the two maps into two compares of
/// the status after each call, where the `Fmi2Error` itself, carried to the message, costs a jump
/// table over the five statuses. The error marked as the cold path also lets the step's loop keep
/// its invariants in registers rather than spill them on every step (82 instead of 101
/// instructions per step of the run's loop, callgrind, rustc 1.95).
#[inline(always)]
fn refused(result: Result<Fmi2Res, Fmi2Error>) -> Result<(), Refusal> {
    if result.is_err() {
        std::hint::cold_path();
    }
    match result {
        Ok(_) => Ok(()),
        Err(Fmi2Error::Discard) => Err(Refusal::Discard),
        Err(Fmi2Error::Error) => Err(Refusal::Error),
        Err(Fmi2Error::Fatal) => Err(Refusal::Fatal),
        // Made when loading, never from a call's status.
        Err(Fmi2Error::TypesPlatformMismatch(_)) => Err(Refusal::Error),
    }
}

/// [`failed`] for a [`Refusal`], with the crate's name of the status.
#[cold]
#[inline(never)]
fn refusal(instance: &CsInstance<CS>, what: &dyn Display, r: Refusal) -> String {
    let e = match r {
        Refusal::Discard => Fmi2Error::Discard,
        Refusal::Error => Fmi2Error::Error,
        Refusal::Fatal => Fmi2Error::Fatal,
    };
    failed(instance, what, e)
}

/// [`refusal`] of fmi2DoStep: t and h go by value and are formatted only here (a message built in
/// the wrapper would keep them in memory on every step).
#[cold]
#[inline(never)]
fn step_refused(instance: &CsInstance<CS>, t: f64, h: f64, r: Refusal) -> String {
    refusal(instance, &format_args!("fmi2DoStep(t = {t}, h = {h})"), r)
}

/// The master drives the `fmi` crate's instances directly (the runner, and the main crate's
/// test of that importer).
impl Slave for CsInstance<CS> {
    type Error = String;
    #[inline]
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        refused(self.get_real(vrs, values)).map_err(|r| refusal(self, &"fmi2GetReal", r))
    }
    #[inline]
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        refused(self.set_real(vrs, values)).map_err(|r| refusal(self, &"fmi2SetReal", r))
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        refused(CoSimulation::do_step(self, t, h, true)).map_err(|r| step_refused(self, t, h, r))
    }
}

/// One instance of an FMU, with its variables by name.
pub struct Instance {
    fmu: Arc<Fmu>,
    /// The instance the master drives.
    pub cs: CsInstance<CS>,
}

impl Instance {
    pub fn new(fmu: &Arc<Fmu>, name: &str) -> Result<Instance, String> {
        let cs = fmu
            .import
            .instantiate_cs(name, false, false)
            .map_err(|e| format!("{name}: fmi2Instantiate of {}: {e}", fmu.model_identifier))?;
        Ok(Instance {
            fmu: Arc::clone(fmu),
            cs,
        })
    }

    /// The value reference of the named variable, which must be a Real.
    pub fn real_vr(&self, name: &str) -> Result<u32, String> {
        real_vr(self.fmu.variable(name)?)
    }

    /// Sets a variable by name from its text (Real, Integer/Enumeration or Boolean).
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<(), String> {
        let v = self.fmu.variable(name)?;
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(format!(
                "{}: {name} is a {} variable, not a parameter or an input",
                self.fmu.model_identifier, v.causality
            ));
        }
        let bad = |e: &dyn std::fmt::Display| format!("{name} = {value:?}: {e}");
        let vr = [v.value_reference];
        let cs = &mut self.cs;
        let status = match v.elem {
            ScalarVariableElement::Real(_) => {
                let x: f64 = value.parse().map_err(|e| bad(&e))?;
                cs.set_real(&vr, &[x]).map(|_| ())
            }
            ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => {
                let x: i32 = value.parse().map_err(|e| bad(&e))?;
                cs.set_integer(&vr, &[x]).map(|_| ())
            }
            ScalarVariableElement::Boolean(_) => {
                let x = match value {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad(&"not a Boolean (true/false/1/0)")),
                };
                cs.set_boolean(&vr, &[x]).map(|_| ())
            }
            ScalarVariableElement::String => {
                let s = CString::new(value).map_err(|e| bad(&e))?;
                cs.set_string(&vr, &[s])
            }
        };
        status.map_err(|e| failed(&self.cs, &format!("fmi2Set {name} = {value}"), e))
    }

    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64, String> {
        let vr = [self.real_vr(name)?];
        let mut x = [0.0];
        self.cs.get_reals(&vr, &mut x)?;
        Ok(x[0])
    }

    /// setupExperiment(start, no tolerance, no stop), enter and exit initialization mode.
    pub fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        let cs = &mut self.cs;
        Common::setup_experiment(cs, None, start_time, None)
            .map_err(|e| failed(cs, &"fmi2SetupExperiment", e))?;
        Common::enter_initialization_mode(cs)
            .map_err(|e| failed(cs, &"fmi2EnterInitializationMode", e))?;
        Common::exit_initialization_mode(cs)
            .map_err(|e| failed(cs, &"fmi2ExitInitializationMode", e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::str::FromStr;

    fn parse(text: &str) -> Fmi2ModelDescription {
        Fmi2ModelDescription::from_str(text).unwrap()
    }

    #[test]
    fn reads_the_plant_xml() {
        let md = parse(include_str!(
            "../../modelDescription/HydraulicManipulator.xml"
        ));
        let cs = md.co_simulation.as_ref().unwrap();
        assert_eq!(cs.model_identifier, "HydraulicManipulator");
        assert!(md.guid.starts_with('{'));
        let u = variable(&md, "u[2]").unwrap();
        assert_eq!(real_vr(u), Ok(2));
        assert_eq!(u.causality, Causality::Input);
        let b = variable(&md, "limit_excursion[1]").unwrap();
        assert!(matches!(b.elem, ScalarVariableElement::Boolean(_)));
        assert!(real_vr(b).is_err());
        assert!(variable(&md, "nope").is_err());
    }

    #[test]
    fn reads_the_controller_law_as_integer() {
        let md = parse(include_str!("../../modelDescription/PismcController.xml"));
        let law = variable(&md, "law").unwrap();
        assert_eq!(law.value_reference, 301);
        assert!(matches!(law.elem, ScalarVariableElement::Integer(_)));
        assert_eq!(variable(&md, "u[1]").unwrap().causality, Causality::Output);
    }
}
