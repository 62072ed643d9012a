//! One FMI 2.0 Co-Simulation FMU loaded through its C ABI: the archive unzipped (or a directory
//! used as it is), the binary opened with libloading (fmi-sys's `Fmi2Binding`), instances made and
//! driven through the raw fmi2* functions.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use fmi_sys::fmi2::{self as c, Fmi2Binding};

use crate::closed_loop::Slave;
use crate::model_description::{ModelDescription, ValueType};

/// A directory holding an extracted FMU; removed on drop when the runner made it.
struct Extracted {
    dir: PathBuf,
    owned: bool,
}

impl Drop for Extracted {
    fn drop(&mut self) {
        if self.owned {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// A loaded FMU binary (many instances may share it).
pub struct Fmu {
    pub md: ModelDescription,
    binding: Fmi2Binding,
    resource_uri: CString,
    // Declared last: the library is unloaded (binding dropped) before the files go.
    _dir: Extracted,
}

/// The FMI 2.0 platform directory of the binaries this build of the runner loads.
#[cfg(windows)]
const FMI_PLATFORM: &str = "win64";
#[cfg(target_os = "macos")]
const FMI_PLATFORM: &str = "darwin64";
#[cfg(not(any(windows, target_os = "macos")))]
const FMI_PLATFORM: &str = "linux64";

static EXTRACTIONS: AtomicUsize = AtomicUsize::new(0);

fn extract(archive: &Path) -> Result<PathBuf, String> {
    let n = EXTRACTIONS.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("hydro-pismc-run-{}-{n}", std::process::id()));
    let file = std::fs::File::open(archive).map_err(|e| format!("{}: {e}", archive.display()))?;
    let mut zip =
        zip::ZipArchive::new(file).map_err(|e| format!("{}: not a zip: {e}", archive.display()))?;
    zip.extract(&dir)
        .map_err(|e| format!("{}: cannot extract: {e}", archive.display()))?;
    Ok(dir)
}

impl Fmu {
    /// `path` is an .fmu archive (unzipped into a temporary directory, removed on drop) or an
    /// already extracted directory (used in place).
    pub fn load(path: &Path) -> Result<Arc<Fmu>, String> {
        let dir = if path.is_dir() {
            Extracted {
                dir: path.to_path_buf(),
                owned: false,
            }
        } else {
            Extracted {
                dir: extract(path)?,
                owned: true,
            }
        };
        let xml = dir.dir.join("modelDescription.xml");
        let text = std::fs::read_to_string(&xml).map_err(|e| format!("{}: {e}", xml.display()))?;
        let md = ModelDescription::parse(&text)?;
        let so = dir.dir.join("binaries").join(FMI_PLATFORM).join(format!(
            "{}.{}",
            md.model_identifier,
            std::env::consts::DLL_EXTENSION
        ));
        // SAFETY: loading a library runs its initialisers and trusts its symbols' signatures: an
        // FMU binary is loaded to be trusted so, which is what an importer does (the ones used
        // are checked present below; a missing one would panic, not be called).
        let binding = unsafe { Fmi2Binding::new(&so) }
            .map_err(|e| format!("{}: cannot load: {e}", so.display()))?;
        for (name, missing) in [
            ("fmi2Instantiate", binding.fmi2Instantiate.is_err()),
            ("fmi2DoStep", binding.fmi2DoStep.is_err()),
            ("fmi2GetReal", binding.fmi2GetReal.is_err()),
            ("fmi2SetReal", binding.fmi2SetReal.is_err()),
        ] {
            if missing {
                return Err(format!("{}: does not export {name}", so.display()));
            }
        }
        let abs = std::fs::canonicalize(dir.dir.join("resources"))
            .unwrap_or_else(|_| dir.dir.join("resources"));
        let resource_uri = CString::new(format!("file://{}", abs.display()))
            .map_err(|_| "resource path contains NUL".to_string())?;
        Ok(Arc::new(Fmu {
            md,
            binding,
            resource_uri,
            _dir: dir,
        }))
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

/// One instance of an FMU.
pub struct Instance {
    fmu: Arc<Fmu>,
    comp: c::fmi2Component,
    name: String,
    // fmi2Instantiate keeps a pointer to the callbacks: they live as long as the instance.
    _callbacks: Box<c::fmi2CallbackFunctions>,
}

fn check(status: c::fmi2Status, what: &str, name: &str) -> Result<(), String> {
    if status == c::fmi2Status_fmi2OK || status == c::fmi2Status_fmi2Warning {
        Ok(())
    } else {
        Err(format!("{name}: {what} returned status {status}"))
    }
}

impl Instance {
    pub fn new(fmu: &Arc<Fmu>, name: &str) -> Result<Instance, String> {
        let callbacks = Box::new(c::fmi2CallbackFunctions {
            logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        let cname = CString::new(name).map_err(|_| "instance name contains NUL")?;
        let guid = CString::new(fmu.md.guid.as_str()).map_err(|_| "GUID contains NUL")?;
        // SAFETY: the three strings are live `CString`s, `callbacks` a boxed
        // `fmi2CallbackFunctions` kept in the instance (it outlives it, as fmi2Instantiate asks),
        // its logger fmi-sys's handler, which needs no environment.
        let comp = unsafe {
            fmu.binding.fmi2Instantiate(
                cname.as_ptr(),
                c::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                fmu.resource_uri.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        if comp.is_null() {
            return Err(format!(
                "{name}: fmi2Instantiate of {} returned NULL",
                fmu.md.model_identifier
            ));
        }
        Ok(Instance {
            fmu: Arc::clone(fmu),
            comp,
            name: name.to_string(),
            _callbacks: callbacks,
        })
    }

    /// The value reference of the named variable, which must be a Real.
    pub fn real_vr(&self, name: &str) -> Result<u32, String> {
        let v = self.fmu.md.variable(name)?;
        if v.value_type != ValueType::Real {
            return Err(format!("{name} is not a Real"));
        }
        Ok(v.value_reference)
    }

    /// Sets a variable by name from its text (Real, Integer/Enumeration or Boolean).
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<(), String> {
        let v = self.fmu.md.variable(name)?.clone();
        if !matches!(v.causality.as_str(), "parameter" | "input") {
            return Err(format!(
                "{}: {name} is a {} variable, not a parameter or an input",
                self.fmu.md.model_identifier, v.causality
            ));
        }
        let bad = |e: &dyn std::fmt::Display| format!("{name} = {value:?}: {e}");
        let vr = [v.value_reference];
        let b = &self.fmu.binding;
        // Each call below: `self.comp` is a live instance of this binding's library (made in
        // `new`, freed only on drop), `vr` one value reference and `x` one value.
        let status = match v.value_type {
            ValueType::Real => {
                let x: f64 = value.parse().map_err(|e| bad(&e))?;
                // SAFETY: a live instance, one reference and one Real (above).
                unsafe { b.fmi2SetReal(self.comp, vr.as_ptr(), 1, &x) }
            }
            ValueType::Integer => {
                let x: i32 = value.parse().map_err(|e| bad(&e))?;
                // SAFETY: a live instance, one reference and one Integer (above).
                unsafe { b.fmi2SetInteger(self.comp, vr.as_ptr(), 1, &x) }
            }
            ValueType::Boolean => {
                let x: c::fmi2Boolean = match value {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad(&"not a Boolean (true/false/1/0)")),
                };
                // SAFETY: a live instance, one reference and one Boolean (above).
                unsafe { b.fmi2SetBoolean(self.comp, vr.as_ptr(), 1, &x) }
            }
            ValueType::String => {
                let s = CString::new(value).map_err(|e| bad(&e))?;
                let p = s.as_ptr();
                // SAFETY: a live instance, one reference and one String, `s` alive for the call.
                unsafe { b.fmi2SetString(self.comp, vr.as_ptr(), 1, &p) }
            }
        };
        check(status, &format!("fmi2Set {name} = {value}"), &self.name)
    }

    pub fn get_real_by_name(&self, name: &str) -> Result<f64, String> {
        let vr = [self.real_vr(name)?];
        let mut x = [0.0];
        self.get_reals(&vr, &mut x)?;
        Ok(x[0])
    }

    /// setupExperiment(start, no tolerance, no stop), enter and exit initialization mode.
    pub fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        let b = &self.fmu.binding;
        // SAFETY: `self.comp` is a live instance of this binding's library (made in `new`, freed
        // only on drop); the other arguments are scalars.
        let s = unsafe { b.fmi2SetupExperiment(self.comp, 0, 0.0, start_time, 0, 0.0) };
        check(s, "fmi2SetupExperiment", &self.name)?;
        // SAFETY: a live instance (as above).
        let s = unsafe { b.fmi2EnterInitializationMode(self.comp) };
        check(s, "fmi2EnterInitializationMode", &self.name)?;
        // SAFETY: a live instance (as above).
        let s = unsafe { b.fmi2ExitInitializationMode(self.comp) };
        check(s, "fmi2ExitInitializationMode", &self.name)
    }

    #[inline]
    pub fn get_reals(&self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        // Checked in release builds too: the FMU writes `vrs.len()` values into `values`.
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2GetReal: one value per reference"
        );
        // SAFETY: a live instance (made in `new`, freed only on drop); both slices have
        // `vrs.len()` elements (asserted above).
        let s = unsafe {
            self.fmu
                .binding
                .fmi2GetReal(self.comp, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        check(s, "fmi2GetReal", &self.name)
    }

    #[inline]
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        // Checked in release builds too: the FMU reads `vrs.len()` values from `values`.
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2SetReal: one value per reference"
        );
        // SAFETY: a live instance (made in `new`, freed only on drop); both slices have
        // `vrs.len()` elements (asserted above).
        let s = unsafe {
            self.fmu
                .binding
                .fmi2SetReal(self.comp, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        check(s, "fmi2SetReal", &self.name)
    }

    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        // SAFETY: a live instance (made in `new`, freed only on drop); scalars otherwise.
        let s = unsafe { self.fmu.binding.fmi2DoStep(self.comp, t, h, 1) };
        if s == c::fmi2Status_fmi2OK {
            return Ok(()); // the hot path: no message is formatted
        }
        check(s, &format!("fmi2DoStep(t = {t}, h = {h})"), &self.name)
    }
}

impl Slave for Instance {
    type Error = String;
    #[inline]
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        Instance::get_reals(self, vrs, values)
    }
    #[inline]
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        Instance::set_reals(self, vrs, values)
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        Instance::do_step(self, t, h)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // fmi2FreeInstance is allowed in every state (an instance in the error state refuses
        // fmi2Terminate).
        // SAFETY: `self.comp` is live (made in `new`) and freed here once, by the only owner;
        // nothing uses it afterwards.
        unsafe { self.fmu.binding.fmi2FreeInstance(self.comp) }
    }
}
