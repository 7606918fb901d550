//! The FMI 2.0 C ABI (the standard's `fmi2Functions.h`, `fmi2FunctionTypes.h` and
//! `fmi2TypesPlatform.h`): every `fmi2*` function an FMU exports, for Model Exchange and
//! Co-Simulation, implemented in Rust against the standard's signatures.
//!
//! The only module of the workspace with `unsafe` code. It translates the importer's raw
//! pointers into references and slices and calls the safe [`Instance`]; nothing else. Each
//! entry point runs its body under [`std::panic::catch_unwind`], so that no panic unwinds into
//! the importer: an error is returned as `fmi2Error` (a panic as `fmi2Fatal`) with its message
//! sent to the importer's logger.
//!
//! # Safety
//!
//! The contract of every function here is the FMI 2.0 standard's (§2.1): `c` is a component
//! returned by `fmi2Instantiate` and not yet passed to `fmi2FreeInstance` (or null, which is
//! reported as an error); every array argument points to as many elements as its count says;
//! strings are NUL-terminated; the callback functions stay valid while the component lives.

#![allow(unsafe_code)]
// The standard's names (`fmi2GetReal`), not Rust's.
#![allow(non_snake_case)]

use crate::instance::{Instance, Interface};
use crate::layout::{CONFIG_FILE, Config, VEHICLE_FILE};
use std::ffi::{CStr, CString, c_char, c_double, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// `fmi2Component`: the instance behind an opaque pointer.
pub type Component = *mut c_void;
/// `fmi2Status`.
pub type Status = c_int;
/// `fmi2OK`.
pub const OK: Status = 0;
/// `fmi2Warning`.
pub const WARNING: Status = 1;
/// `fmi2Discard`.
pub const DISCARD: Status = 2;
/// `fmi2Error`.
pub const ERROR: Status = 3;
/// `fmi2Fatal`.
pub const FATAL: Status = 4;
/// `fmi2ValueReference`.
pub type ValueReference = c_uint;
/// `fmi2Boolean`.
pub type Boolean = c_int;
/// `fmi2FMUstate`.
pub type FmuState = *mut c_void;

/// `fmi2CallbackLogger`: printf-style, the message is a format string.
pub type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    /// `logger`.
    pub logger: Option<Logger>,
    /// `allocateMemory` (not used: the FMU allocates with Rust's allocator).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (not used).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (not used: `fmi2DoStep` is synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    /// `componentEnvironment`, passed back to the logger.
    pub component_environment: *mut c_void,
}

/// `fmi2EventInfo`.
#[repr(C)]
pub struct EventInfo {
    /// `newDiscreteStatesNeeded`.
    pub new_discrete_states_needed: Boolean,
    /// `terminateSimulation`.
    pub terminate_simulation: Boolean,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_changed: Boolean,
    /// `valuesOfContinuousStatesChanged`.
    pub values_changed: Boolean,
    /// `nextEventTimeDefined`.
    pub next_event_time_defined: Boolean,
    /// `nextEventTime`.
    pub next_event_time: c_double,
}

/// What a component pointer points to.
struct Handle {
    instance: Instance,
    name: CString,
    logger: Option<Logger>,
    environment: *mut c_void,
    logging: bool,
}

impl Handle {
    /// Sends `message` to the importer's logger (always for errors, else when logging is on).
    fn log(&self, status: Status, message: &str) {
        if status < ERROR && !self.logging {
            return;
        }
        let Some(logger) = self.logger else { return };
        // The logger reads its message as a printf format: a `%` is written `%%`.
        let text = CString::new(message.replace('%', "%%").replace('\0', " ")).unwrap_or_default();
        let category = if status >= ERROR { c"logStatusError" } else { c"logAll" };
        // SAFETY: the logger is the importer's function of the standard's signature, valid while
        // the component lives; every pointer passed is a NUL-terminated string that outlives the
        // call, and the format has no conversion specifiers, so no variadic argument is read.
        unsafe { logger(self.environment, self.name.as_ptr(), status, category.as_ptr(), text.as_ptr()) };
    }
}

/// Logs to a logger without a component (errors in `fmi2Instantiate`).
fn log_without_component(functions: Option<&CallbackFunctions>, name: &CStr, message: &str) {
    let Some(f) = functions else { return };
    let Some(logger) = f.logger else { return };
    let text = CString::new(message.replace('%', "%%").replace('\0', " ")).unwrap_or_default();
    // SAFETY: as in `Handle::log`: the importer's logger with valid NUL-terminated strings and
    // no conversion specifiers in the format.
    unsafe {
        logger(f.component_environment, name.as_ptr(), ERROR, c"logStatusError".as_ptr(), text.as_ptr())
    };
}

/// Runs `body` on the component, catching panics; errors become `fmi2Error` with a log line.
fn with(c: Component, function: &str, body: impl FnOnce(&mut Handle) -> Result<Status, String>) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is the `Box<Handle>` pointer `fmi2Instantiate` returned and
    // `fmi2FreeInstance` has not yet freed (the standard's contract); the importer calls one
    // function of a component at a time, so this is the only reference.
    let handle = unsafe { &mut *(c as *mut Handle) };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *handle))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            handle.log(ERROR, &format!("{function}: {message}"));
            ERROR
        }
        Err(_) => {
            handle.log(FATAL, &format!("{function}: internal error (a panic, caught at the FMI boundary)"));
            FATAL
        }
    }
}

/// The `n` elements at `p` (null is allowed for `n` = 0).
///
/// # Safety
///
/// `p` points to `n` initialised elements that live for `'a` and are not written meanwhile.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("`{what}` is a null pointer for {n} values"));
    }
    // SAFETY: non-null, and the caller guarantees n elements (the standard's contract).
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The `n` writable elements at `p`.
///
/// # Safety
///
/// `p` points to `n` elements that live for `'a` and are not otherwise accessed meanwhile.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("`{what}` is a null pointer for {n} values"));
    }
    // SAFETY: non-null, and the caller guarantees n writable elements (the standard's contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The string at `p`, or `None` for null.
///
/// # Safety
///
/// `p` is null or a NUL-terminated string that lives for `'a`.
unsafe fn string<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-null strings are NUL-terminated (the standard's contract).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// The directory of a `file:` URI (`file:///tmp/x/resources`, `file:/tmp/x`), percent-decoded.
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let path = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))
        .ok_or_else(|| format!("fmuResourceLocation `{uri}` is invalid: expected a file: URI"))?;
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex =
                std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8(out).map(PathBuf::from).map_err(|_| format!("fmuResourceLocation `{uri}` is not UTF-8"))
}

/// Reads the FMU's configuration and vehicle from `resources` and builds the instance.
fn instantiate(resources: &str, interface: Interface, guid: Option<&str>) -> Result<Instance, String> {
    let dir = resource_dir(resources)?;
    let read = |name: &str| {
        let path = dir.join(name);
        std::fs::read_to_string(&path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))
    };
    let checked = Config::from_toml(&read(CONFIG_FILE)?)?;
    let cfg = &checked.config;
    if let Some(g) = guid
        && !cfg.guid.is_empty()
        && g != cfg.guid
    {
        return Err(format!(
            "fmuGUID `{g}` is not this FMU's `{}`: modelDescription.xml and resources/{CONFIG_FILE} come from different exports",
            cfg.guid
        ));
    }
    let offered = match interface {
        Interface::ModelExchange => cfg.model_exchange,
        Interface::CoSimulation => cfg.co_simulation,
    };
    if !offered {
        return Err(format!("this FMU does not offer {interface:?} (see its modelDescription.xml)"));
    }
    // `[tires]` property files are read relative to the resources (`resources/tires/`).
    let vehicle = vdyn::Vehicle::from_toml_at(
        &read(VEHICLE_FILE)?,
        &dir.join(VEHICLE_FILE),
        &vdyn::UnitContext::default(),
    )
    .map_err(|e| e.to_string())?;
    Instance::new(checked, vehicle, interface)
}

/// The build mark ([`crate::BUILD_MARK`]), an exported symbol so that the linker keeps it in
/// the shared library, where `vdyn fmu export` looks for it.
#[used]
#[unsafe(no_mangle)]
pub static VDYN_FMU_BUILD_MARK: [u8; 24] = crate::BUILD_MARK;

/// `fmi2GetTypesPlatform`: `"default"`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: reads `resources/vdyn-fmu.toml` and `resources/vehicle.toml` from
/// `fmuResourceLocation` and builds the model; null on an error (logged).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    // SAFETY: null or the importer's callback structure, valid while the component lives.
    let functions = unsafe { functions.as_ref() };
    // SAFETY: null or NUL-terminated strings (the standard's contract).
    let (name, resources, guid) = unsafe { (string(instance_name), string(resource_location), string(guid)) };
    let name = name.map(CStr::to_owned).unwrap_or_default();
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Handle, String> {
        let interface = match fmu_type {
            0 => Interface::ModelExchange,
            1 => Interface::CoSimulation,
            other => {
                return Err(format!(
                    "fmuType = {other} is invalid: expected 0 (ModelExchange) or 1 (CoSimulation)"
                ));
            }
        };
        let resources = resources
            .ok_or("fmuResourceLocation is null: the FMU needs its resources folder")?
            .to_str()
            .map_err(|_| "fmuResourceLocation is not UTF-8".to_string())?;
        let guid = guid.map(|g| g.to_str().map_err(|_| "fmuGUID is not UTF-8".to_string())).transpose()?;
        let instance = instantiate(resources, interface, guid)?;
        Ok(Handle {
            instance,
            name: name.clone(),
            logger: functions.and_then(|f| f.logger),
            environment: functions.map_or(std::ptr::null_mut(), |f| f.component_environment),
            logging: logging_on != 0,
        })
    }));
    match result {
        Ok(Ok(handle)) => Box::into_raw(Box::new(handle)) as Component,
        Ok(Err(message)) => {
            log_without_component(functions, &name, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        }
        Err(_) => {
            log_without_component(functions, &name, "fmi2Instantiate: internal error (a panic, caught)");
            std::ptr::null_mut()
        }
    }
}

/// `fmi2FreeInstance`.
///
/// # Safety
///
/// See the module docs; `c` is not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: the pointer `fmi2Instantiate` made from a `Box<Handle>`, freed once (the standard
    // forbids any call with `c` after this one).
    let handle = unsafe { Box::from_raw(c as *mut Handle) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(handle)));
}

/// `fmi2SetDebugLogging`: logging on or off (the categories are not distinguished).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    logging_on: Boolean,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Status {
    with(c, "fmi2SetDebugLogging", |h| {
        h.logging = logging_on != 0;
        Ok(OK)
    })
}

/// `fmi2SetupExperiment`: the start time (the tolerance and stop time are not used).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tolerance_defined: Boolean,
    _tolerance: c_double,
    start_time: c_double,
    _stop_time_defined: Boolean,
    _stop_time: c_double,
) -> Status {
    with(c, "fmi2SetupExperiment", |h| h.instance.setup_experiment(start_time).map(|()| OK))
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
    with(c, "fmi2EnterInitializationMode", |h| h.instance.enter_initialization().map(|()| OK))
}

/// `fmi2ExitInitializationMode`: builds the vehicle with the parameters set and the initial state.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
    with(c, "fmi2ExitInitializationMode", |h| h.instance.exit_initialization().map(|()| OK))
}

/// `fmi2Terminate`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
    with(c, "fmi2Terminate", |h| h.instance.terminate().map(|()| OK))
}

/// `fmi2Reset`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> Status {
    with(c, "fmi2Reset", |h| h.instance.reset().map(|()| OK))
}

/// `fmi2GetReal`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut c_double,
) -> Status {
    with(c, "fmi2GetReal", |h| {
        // SAFETY: `vr` and `value` hold `nvr` elements (the standard's contract).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = h.instance.get_real(*r)?;
        }
        Ok(OK)
    })
}

/// `fmi2SetReal`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const c_double,
) -> Status {
    with(c, "fmi2SetReal", |h| {
        // SAFETY: `vr` and `value` hold `nvr` elements (the standard's contract).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        for (r, v) in vr.iter().zip(value) {
            h.instance.set_real(*r, *v)?;
        }
        Ok(OK)
    })
}

/// The FMU has Real variables only: an access to `nvr` > 0 others is an error.
fn no_variables_of(kind: &str, nvr: usize) -> Result<Status, String> {
    if nvr == 0 {
        Ok(OK)
    } else {
        Err(format!("the FMU has no {kind} variables ({nvr} value references given)"))
    }
}

/// `fmi2GetInteger`: the FMU has no Integer variables.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *mut c_int,
) -> Status {
    with(c, "fmi2GetInteger", |_| no_variables_of("Integer", nvr))
}

/// `fmi2SetInteger`: the FMU has no Integer variables.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *const c_int,
) -> Status {
    with(c, "fmi2SetInteger", |_| no_variables_of("Integer", nvr))
}

/// `fmi2GetBoolean`: the FMU has no Boolean variables.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *mut Boolean,
) -> Status {
    with(c, "fmi2GetBoolean", |_| no_variables_of("Boolean", nvr))
}

/// `fmi2SetBoolean`: the FMU has no Boolean variables.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *const Boolean,
) -> Status {
    with(c, "fmi2SetBoolean", |_| no_variables_of("Boolean", nvr))
}

/// `fmi2GetString`: the FMU has no String variables.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *mut *const c_char,
) -> Status {
    with(c, "fmi2GetString", |_| no_variables_of("String", nvr))
}

/// `fmi2SetString`: the FMU has no String variables.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *const *const c_char,
) -> Status {
    with(c, "fmi2SetString", |_| no_variables_of("String", nvr))
}

fn unsupported(what: &str) -> Result<Status, String> {
    Err(format!("{what} is not supported by this FMU (see its modelDescription.xml)"))
}

/// `fmi2GetFMUstate`: not supported (`canGetAndSetFMUstate="false"`).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, _state: *mut FmuState) -> Status {
    with(c, "fmi2GetFMUstate", |_| unsupported("getting the FMU state"))
}

/// `fmi2SetFMUstate`: not supported.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, _state: FmuState) -> Status {
    with(c, "fmi2SetFMUstate", |_| unsupported("setting the FMU state"))
}

/// `fmi2FreeFMUstate`: not supported.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, _state: *mut FmuState) -> Status {
    with(c, "fmi2FreeFMUstate", |_| unsupported("freeing an FMU state"))
}

/// `fmi2SerializedFMUstateSize`: not supported.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Component,
    _state: FmuState,
    _size: *mut usize,
) -> Status {
    with(c, "fmi2SerializedFMUstateSize", |_| unsupported("serialising the FMU state"))
}

/// `fmi2SerializeFMUstate`: not supported.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    _state: FmuState,
    _bytes: *mut c_char,
    _size: usize,
) -> Status {
    with(c, "fmi2SerializeFMUstate", |_| unsupported("serialising the FMU state"))
}

/// `fmi2DeSerializeFMUstate`: not supported.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut FmuState,
) -> Status {
    with(c, "fmi2DeSerializeFMUstate", |_| unsupported("deserialising the FMU state"))
}

/// `fmi2GetDirectionalDerivative`: not supported (`providesDirectionalDerivative="false"`).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    _unknown: *const ValueReference,
    _n_unknown: usize,
    _known: *const ValueReference,
    _n_known: usize,
    _dv_known: *const c_double,
    _dv_unknown: *mut c_double,
) -> Status {
    with(c, "fmi2GetDirectionalDerivative", |_| unsupported("directional derivatives"))
}

// ---- Model Exchange ----

/// `fmi2EnterEventMode`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Component) -> Status {
    with(c, "fmi2EnterEventMode", |_| Ok(OK))
}

/// `fmi2NewDiscreteStates`: the models have no discrete states; nothing changes at events.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> Status {
    with(c, "fmi2NewDiscreteStates", |_| {
        // SAFETY: null or the importer's event info structure (the standard's contract).
        let info = unsafe { info.as_mut() }.ok_or("`fmi2EventInfo` is a null pointer")?;
        *info = EventInfo {
            new_discrete_states_needed: 0,
            terminate_simulation: 0,
            nominals_changed: 0,
            values_changed: 0,
            next_event_time_defined: 0,
            next_event_time: 0.0,
        };
        Ok(OK)
    })
}

/// `fmi2EnterContinuousTimeMode`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Component) -> Status {
    with(c, "fmi2EnterContinuousTimeMode", |_| Ok(OK))
}

/// `fmi2CompletedIntegratorStep`: no step event, no termination.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Component,
    _no_set_prior: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    with(c, "fmi2CompletedIntegratorStep", |_| {
        // SAFETY: null or the importer's Boolean outputs (the standard's contract).
        unsafe {
            if let Some(e) = enter_event_mode.as_mut() {
                *e = 0;
            }
            if let Some(t) = terminate_simulation.as_mut() {
                *t = 0;
            }
        }
        Ok(OK)
    })
}

/// `fmi2SetTime`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: Component, time: c_double) -> Status {
    with(c, "fmi2SetTime", |h| h.instance.set_time(time).map(|()| OK))
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: Component, x: *const c_double, nx: usize) -> Status {
    with(c, "fmi2SetContinuousStates", |h| {
        // SAFETY: `x` holds `nx` elements (the standard's contract).
        let x = unsafe { slice(x, nx, "x")? };
        h.instance.set_states(x).map(|()| OK)
    })
}

/// `fmi2GetContinuousStates`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: Component, x: *mut c_double, nx: usize) -> Status {
    with(c, "fmi2GetContinuousStates", |h| {
        // SAFETY: `x` holds `nx` writable elements (the standard's contract).
        let out = unsafe { slice_mut(x, nx, "x")? };
        let states = h.instance.states();
        if out.len() != states.len() {
            return Err(format!("nx = {nx} is invalid: expected the model's {} states", states.len()));
        }
        out.copy_from_slice(states);
        Ok(OK)
    })
}

/// `fmi2GetDerivatives`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: Component, dx: *mut c_double, nx: usize) -> Status {
    with(c, "fmi2GetDerivatives", |h| {
        // SAFETY: `dx` holds `nx` writable elements (the standard's contract).
        let out = unsafe { slice_mut(dx, nx, "derivatives")? };
        h.instance.derivatives(out).map(|()| OK)
    })
}

/// `fmi2GetEventIndicators`.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: Component, z: *mut c_double, ni: usize) -> Status {
    with(c, "fmi2GetEventIndicators", |h| {
        // SAFETY: `z` holds `ni` writable elements (the standard's contract).
        let out = unsafe { slice_mut(z, ni, "eventIndicators")? };
        h.instance.event_indicators(out).map(|()| OK)
    })
}

/// `fmi2GetNominalsOfContinuousStates`: 1 for every state.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: Component,
    x_nominal: *mut c_double,
    nx: usize,
) -> Status {
    with(c, "fmi2GetNominalsOfContinuousStates", |_| {
        // SAFETY: `x_nominal` holds `nx` writable elements (the standard's contract).
        let out = unsafe { slice_mut(x_nominal, nx, "x_nominal")? };
        out.iter_mut().for_each(|v| *v = 1.0);
        Ok(OK)
    })
}

// ---- Co-Simulation ----

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *const c_double,
) -> Status {
    with(c, "fmi2SetRealInputDerivatives", |_| unsupported("input derivatives"))
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut c_double,
) -> Status {
    with(c, "fmi2GetRealOutputDerivatives", |_| unsupported("output derivatives"))
}

/// `fmi2DoStep`: integrates from the communication point over the step with the inputs held.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Component,
    t: c_double,
    h: c_double,
    _no_set_prior: Boolean,
) -> Status {
    with(c, "fmi2DoStep", |handle| handle.instance.do_step(t, h).map(|()| OK))
}

/// `fmi2CancelStep`: `fmi2DoStep` never returns `fmi2Pending`, so there is nothing to cancel.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Status {
    with(c, "fmi2CancelStep", |_| unsupported("cancelling a step (steps are synchronous)"))
}

/// `fmi2GetStatus`: not supported (steps are synchronous).
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, _value: *mut Status) -> Status {
    with(c, "fmi2GetStatus", |_| Ok(DISCARD))
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (kind 2) is the FMU's time; others discard.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut c_double) -> Status {
    with(c, "fmi2GetRealStatus", |h| {
        if kind != 2 {
            return Ok(DISCARD);
        }
        // SAFETY: null or the importer's output (the standard's contract).
        let out = unsafe { value.as_mut() }.ok_or("`value` is a null pointer")?;
        *out = h.instance.time();
        Ok(OK)
    })
}

/// `fmi2GetIntegerStatus`: no integer status.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Component, _kind: c_int, _value: *mut c_int) -> Status {
    with(c, "fmi2GetIntegerStatus", |_| Ok(DISCARD))
}

/// `fmi2GetBooleanStatus`: no boolean status.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Component, _kind: c_int, _value: *mut Boolean) -> Status {
    with(c, "fmi2GetBooleanStatus", |_| Ok(DISCARD))
}

/// `fmi2GetStringStatus`: no string status.
///
/// # Safety
///
/// See the module docs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Component,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Status {
    with(c, "fmi2GetStringStatus", |_| Ok(DISCARD))
}

#[cfg(test)]
mod tests {
    use super::*;
    fn export(dir: &std::path::Path, model: &str) {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join(CONFIG_FILE), Config::new(model).to_toml()).unwrap();
        std::fs::write(dir.join(VEHICLE_FILE), vdyn::Vehicle::preset("bmw-320i").unwrap().to_toml()).unwrap();
    }

    #[test]
    fn the_c_entry_points_step_the_model_and_return_errors_without_unwinding() {
        let dir = std::env::temp_dir().join(format!("vdyn-fmu-ffi-{}", std::process::id()));
        export(&dir.join("res dir"), "st");
        let uri = CString::new(format!("file://{}", dir.join("res%20dir").display())).unwrap();
        let functions = CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        // SAFETY: valid strings and callbacks that outlive the component; the component is
        // used only here and freed once.
        unsafe {
            let c = fmi2Instantiate(c"st".as_ptr(), 1, c"".as_ptr(), uri.as_ptr(), &functions, 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            let (vr, v) = ([4004u32, 2002], [15.0, 1.0]);
            assert_eq!(fmi2SetReal(c, vr.as_ptr(), 2, v.as_ptr()), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            for k in 0..10 {
                assert_eq!(fmi2DoStep(c, k as f64 * 0.01, 0.01, 1), OK);
            }
            let mut speed = [0.0];
            assert_eq!(fmi2GetReal(c, [4u32].as_ptr(), 1, speed.as_mut_ptr()), OK);
            // v' = 1 m/s² for 0.1 s from 15 m/s, straight on.
            assert!((speed[0] - 15.1).abs() < 1e-12, "{}", speed[0]);
            // An unknown value reference, a null array, a null component: fmi2Error, no unwinding
            // (the messages are the instance's, checked in its tests; the logger is fmpy's in
            // the Python tests).
            assert_eq!(fmi2GetReal(c, [77u32].as_ptr(), 1, speed.as_mut_ptr()), ERROR);
            assert_eq!(fmi2GetReal(c, std::ptr::null(), 1, speed.as_mut_ptr()), ERROR);
            assert_eq!(fmi2GetReal(std::ptr::null_mut(), [4u32].as_ptr(), 1, speed.as_mut_ptr()), ERROR);
            fmi2FreeInstance(c);
            // A missing resource folder: null.
            let bad = CString::new(format!("file://{}/nowhere", dir.display())).unwrap();
            let c = fmi2Instantiate(c"st".as_ptr(), 1, c"".as_ptr(), bad.as_ptr(), &functions, 0, 0);
            assert!(c.is_null());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_model_exchange_entry_points_hand_over_states_derivatives_and_event_indicators() {
        let dir = std::env::temp_dir().join(format!("vdyn-fmu-ffi-me-{}", std::process::id()));
        export(&dir, "st");
        let uri = CString::new(format!("file://{}", dir.display())).unwrap();
        // SAFETY: valid strings, no callbacks; arrays of the lengths passed; the component is
        // used only here and freed once.
        unsafe {
            let c = fmi2Instantiate(c"me".as_ptr(), 0, c"".as_ptr(), uri.as_ptr(), std::ptr::null(), 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2SetReal(c, [4004u32, 2002].as_ptr(), 2, [15.0, 1.0].as_ptr()), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            let mut info = EventInfo {
                new_discrete_states_needed: 1,
                terminate_simulation: 1,
                nominals_changed: 1,
                values_changed: 1,
                next_event_time_defined: 1,
                next_event_time: 1.0,
            };
            assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
            assert_eq!(
                (info.new_discrete_states_needed, info.terminate_simulation, info.next_event_time_defined),
                (0, 0, 0)
            );
            assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
            let mut x = [0.0; 7];
            assert_eq!(fmi2GetContinuousStates(c, x.as_mut_ptr(), 7), OK);
            assert_eq!(x[3], 15.0);
            // x' = v cos(ψ + β), v' = the demand, at the initial state straight on.
            let mut dx = [0.0; 7];
            assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 7), OK);
            assert_eq!((dx[0], dx[3]), (15.0, 1.0));
            x[3] = 0.75;
            assert_eq!(fmi2SetTime(c, 0.5), OK);
            assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 7), OK);
            let mut z = [0.0; 7];
            assert_eq!(fmi2GetEventIndicators(c, z.as_mut_ptr(), 7), OK);
            assert_eq!((z[5], z[6]), (0.25, -0.25));
            let (mut enter, mut stop) = (1, 1);
            assert_eq!(fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut stop), OK);
            assert_eq!((enter, stop), (0, 0));
            let mut nominal = [0.0; 7];
            assert_eq!(fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), 7), OK);
            assert_eq!(nominal, [1.0; 7]);
            // Wrong counts and the absent types are errors; none for zero values.
            assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 3), ERROR);
            assert_eq!(fmi2GetEventIndicators(c, z.as_mut_ptr(), 2), ERROR);
            let mut i = [0];
            assert_eq!(fmi2GetInteger(c, [1u32].as_ptr(), 0, i.as_mut_ptr()), OK);
            assert_eq!(fmi2GetInteger(c, [1u32].as_ptr(), 1, i.as_mut_ptr()), ERROR);
            assert_eq!(fmi2GetFMUstate(c, &mut std::ptr::null_mut()), ERROR);
            assert_eq!(fmi2DoStep(c, 0.5, 0.01, 1), ERROR, "no doStep in Model Exchange");
            assert_eq!(fmi2Terminate(c), OK);
            fmi2FreeInstance(c);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_foreign_guid_and_an_interface_not_offered_are_refused() {
        let dir = std::env::temp_dir().join(format!("vdyn-fmu-ffi-guid-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let config = Config { guid: "{1}".into(), model_exchange: false, ..Config::new("st") };
        std::fs::write(dir.join(CONFIG_FILE), config.to_toml()).unwrap();
        std::fs::write(dir.join(VEHICLE_FILE), vdyn::Vehicle::preset("bmw-320i").unwrap().to_toml()).unwrap();
        let uri = dir.display().to_string();
        assert!(instantiate(&format!("file://{uri}"), Interface::CoSimulation, Some("{1}")).is_ok());
        let e = instantiate(&format!("file://{uri}"), Interface::CoSimulation, Some("{2}")).unwrap_err();
        assert!(e.starts_with("fmuGUID `{2}` is not this FMU's `{1}`"), "{e}");
        let e = instantiate(&format!("file://{uri}"), Interface::ModelExchange, Some("{1}")).unwrap_err();
        assert!(e.contains("does not offer ModelExchange"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_panic_inside_an_entry_point_is_caught_and_returned_as_fatal() {
        let dir = std::env::temp_dir().join(format!("vdyn-fmu-ffi-panic-{}", std::process::id()));
        export(&dir, "st");
        let uri = CString::new(format!("file://{}", dir.display())).unwrap();
        // SAFETY: valid strings, no callbacks; the component is used only here and freed once.
        unsafe {
            let c = fmi2Instantiate(c"p".as_ptr(), 1, c"".as_ptr(), uri.as_ptr(), std::ptr::null(), 0, 0);
            assert!(!c.is_null());
            // The wrapper every entry point runs its body in.
            assert_eq!(with(c, "test", |_| panic!("a bug")), FATAL);
            assert_eq!(with(c, "test", |_| Err("an error".into())), ERROR);
            // The component is still usable after the caught panic.
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            fmi2FreeInstance(c);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn resource_uris_are_decoded() {
        assert_eq!(resource_dir("file:///tmp/a%20b/resources").unwrap(), PathBuf::from("/tmp/a b/resources"));
        assert_eq!(resource_dir("file:/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_dir("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert!(resource_dir("http://x").unwrap_err().contains("expected a file: URI"));
    }
}
