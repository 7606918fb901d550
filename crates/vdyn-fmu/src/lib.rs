//! vdyn's vehicle models as FMI 2.0 Functional Mock-up Units (Model Exchange and
//! Co-Simulation).
//!
//! One shared library serves every model and vehicle: the FMU carries its choice in
//! `resources/` ([`layout::CONFIG_FILE`]: the model, the low-speed formulation, the arithmetic
//! and the Co-Simulation integrator; [`layout::VEHICLE_FILE`]: the vehicle), and exposes the
//! vehicle's numbers as parameters that a host may set before initialisation
//! ([`params`]). The layers:
//!
//! - [`instance`]: the safe core, an FMU instance (model, parameters, state, inputs, time,
//!   integrator) with the operations of FMI 2.0;
//! - `ffi`: the `fmi2*` C entry points, the workspace's only `unsafe` code, a thin shell that
//!   catches every panic;
//! - [`description`]: modelDescription.xml; [`archive`]: the ZIP container; [`build`]: the
//!   whole `.fmu`, as `vdyn fmu export` writes it.
//!
//! Conventions are the models' (see [`vdyn::models`]): SI units, CommonRoad's earth axes for
//! the CommonRoad family (x east, y north, yaw counter-clockwise, steering positive left).
//!
//! # Why FMI 2.0, written by hand
//!
//! FMI 2.0 is the version ASAM OSI's OSMP packaging and most importers (Simulink, Dymola,
//! OpenModelica, CarMaker) accept, and fmpy validates and runs it in both interfaces; its C
//! ABI is some forty functions of plain types, written here against the standard's signatures
//! with no binding generator (the `fmi-export` crate for FMI 3.0 runs bindgen and needs
//! libclang at build time). FMI 3.0 is not built: `vdyn fmu export --fmi 3` says so.

pub mod archive;
pub mod description;
pub mod ffi;
pub mod instance;
pub mod layout;
pub mod params;
pub mod units;

use description::{Header, Interfaces};
use layout::{Config, Layout, MODEL_IDENTIFIER};

/// FNV-1a (64 bits) of `bytes`, in a const context.
const fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
        i += 1;
    }
    h
}

/// A digest of this crate's sources and version: the shared library and the `vdyn` binary
/// that packages it agree on the variables only when they were built from the same sources.
const BUILD_DIGEST: u64 = {
    let mut h = 0xcbf2_9ce4_8422_2325;
    h = fnv(h, env!("CARGO_PKG_VERSION").as_bytes());
    h = fnv(h, include_bytes!("lib.rs"));
    h = fnv(h, include_bytes!("layout.rs"));
    h = fnv(h, include_bytes!("instance.rs"));
    h = fnv(h, include_bytes!("params.rs"));
    h = fnv(h, include_bytes!("units.rs"));
    h = fnv(h, include_bytes!("description.rs"));
    h = fnv(h, include_bytes!("ffi.rs"));
    h
};

const MARK: &[u8; 16] = b"vdyn-fmu-build:\0";

/// The bytes that mark a shared library built from these sources: `vdyn-fmu-build:`, a NUL
/// and the 8 bytes of the digest (little-endian). [`build`] refuses a library without them.
pub const BUILD_MARK: [u8; 24] = {
    let mut out = [0u8; 24];
    let d = BUILD_DIGEST.to_le_bytes();
    let mut i = 0;
    while i < 16 {
        out[i] = MARK[i];
        i += 1;
    }
    while i < 24 {
        out[i] = d[i - 16];
        i += 1;
    }
    out
};

/// The platform folder of FMI 2.0's 64-bit Linux binaries.
pub const PLATFORM: &str = "linux64";

/// The shared library's file name as cargo builds it on this platform (`libvdyn_fmu.so`).
pub const LIBRARY_FILE: &str = "libvdyn_fmu.so";

/// Everything an FMU is made of, before it is zipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Fmu {
    /// modelDescription.xml.
    pub model_description: String,
    /// The files of the archive, modelDescription.xml first.
    pub entries: Vec<archive::Entry>,
}

/// The FMU of the configured model on `vehicle` with `library` (the bytes of
/// [`LIBRARY_FILE`]) as `binaries/linux64/vdyn_fmu.so`.
///
/// # Errors
///
/// An invalid configuration, a model that cannot be built on the vehicle (the missing
/// parameter named), a tire property file that cannot be read, a vehicle that does not survive
/// the trip through `resources/vehicle.toml`, or a parameter without a unit.
///
/// The `.tir` files a vehicle's `[tires]` names (relative to `vehicle_dir`, the vehicle file's
/// directory, unless absolute) travel as `resources/tires/front.tir` and `rear.tir`.
pub fn build(
    config: &Config,
    vehicle: &vdyn::Vehicle,
    vehicle_dir: Option<&std::path::Path>,
    interfaces: Interfaces,
    library: Vec<u8>,
) -> Result<Fmu, String> {
    let checked = config.check()?;
    if !library.windows(BUILD_MARK.len()).any(|w| w == BUILD_MARK) {
        return Err(
            "the FMU library is not the one built with this vdyn (another version, or older sources): rebuild both with `cargo build -p vdyn-cli -p vdyn-fmu` (with --release for target/release)"
                .to_string(),
        );
    }
    // The tire property files, copied into the FMU and named relative to its resources.
    let mut packed = vehicle.clone();
    let mut tire_files = Vec::new();
    if let Some(specs) = &mut packed.tires {
        for (axle, spec) in [("front", Some(&mut specs.front)), ("rear", specs.rear.as_mut())] {
            if let Some(vdyn::tire::spec::TireSpec::File(path)) = spec {
                let given = std::path::Path::new(path.as_str());
                let full = match vehicle_dir {
                    Some(dir) if given.is_relative() => dir.join(given),
                    _ => given.to_path_buf(),
                };
                let data = std::fs::read(&full)
                    .map_err(|e| format!("`tires.{axle}`: cannot read `{}`: {e}", full.display()))?;
                let name = format!("tires/{axle}.tir");
                tire_files.push(archive::Entry { path: format!("resources/{name}"), data });
                *path = name;
            }
        }
    }
    let text = packed.to_toml();
    let mut back = vdyn::Vehicle::from_toml(&text, layout::VEHICLE_FILE, &vdyn::UnitContext::default())
        .map_err(|e| format!("vehicle `{}` cannot be written into the FMU: {e}", vehicle.name))?;
    // The library reads the copied files with the same parser (`Vehicle::from_toml_at`); the
    // rest of the vehicle must survive its text.
    back.tire_models = packed.tire_models.clone();
    if back != packed {
        return Err(format!(
            "vehicle `{}` cannot be written into the FMU: it does not read back as written",
            vehicle.name
        ));
    }
    // The instance the FMU will build, built here once, so that an FMU that cannot instantiate
    // is never written.
    let instance = instance::Instance::new(checked.clone(), back, instance::Interface::CoSimulation)?;
    let layout: &Layout = instance.layout();
    let info = checked.kind.info();
    let header = Header {
        model_name: format!("vdyn {} on {}", info.name, vehicle.name),
        description: format!(
            "{} ({}), vehicle {}: {}",
            info.title, info.source, vehicle.name, vehicle.description
        ),
        interfaces,
        event_indicators: instance::Instance::event_indicator_count(checked.kind),
        step_size: 0.001,
        stop_time: 10.0,
    };
    let model_description = description::model_description(layout, &header)?;
    let guid = model_description
        .split_once("guid=\"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .map(|(g, _)| g.to_string())
        .ok_or("modelDescription.xml without a guid")?;
    // What the shared library checks at instantiation: the description's guid and interfaces.
    let config = &Config {
        guid,
        model_exchange: interfaces.model_exchange,
        co_simulation: interfaces.co_simulation,
        ..config.clone()
    };
    let doc = documentation(config, vehicle, layout, interfaces);
    let entries: Vec<archive::Entry> = [
        archive::Entry { path: "modelDescription.xml".into(), data: model_description.clone().into_bytes() },
        archive::Entry { path: format!("binaries/{PLATFORM}/{MODEL_IDENTIFIER}.so"), data: library },
        archive::Entry {
            path: format!("resources/{}", layout::CONFIG_FILE),
            data: config.to_toml().into_bytes(),
        },
        archive::Entry { path: format!("resources/{}", layout::VEHICLE_FILE), data: text.into_bytes() },
        archive::Entry { path: "documentation/index.html".into(), data: doc.into_bytes() },
    ]
    .into_iter()
    .chain(tire_files)
    .collect();
    Ok(Fmu { model_description, entries })
}

/// documentation/index.html: what the FMU is, its solver, and its variables.
fn documentation(
    config: &Config,
    vehicle: &vdyn::Vehicle,
    layout: &Layout,
    interfaces: Interfaces,
) -> String {
    use description::escape;
    let mut rows = String::new();
    for v in &layout.variables {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.vr,
            escape(&v.name),
            escape(v.unit),
            escape(&v.description)
        ));
    }
    let offered = match (interfaces.model_exchange, interfaces.co_simulation) {
        (true, true) => "Model Exchange and Co-Simulation",
        (true, false) => "Model Exchange",
        _ => "Co-Simulation",
    };
    let step = if config.max_step > 0.0 {
        format!("equal steps of at most {} s within each communication step", config.max_step)
    } else {
        "one step per communication step".to_string()
    };
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vdyn {model} on {name}</title></head><body>\n\
<h1>vdyn model <code>{model}</code> on vehicle <code>{name}</code></h1>\n\
<p>FMI 2.0 {offered}. Co-Simulation integrates with vdyn's <code>{method}</code> ({step}; dopri5: rtol {rtol}, atol {atol}) \
with the inputs held over each communication step. Low-speed formulation <code>{low}</code>, arithmetic <code>{arith}</code>.</p>\n\
<p>Axes: CommonRoad's earth axes (x east, y north, yaw counter-clockwise, steering positive left); SI units. \
The initial state is CommonRoad's core state, the parameters <code>init.*</code>; the vehicle's parameters may be set before initialisation.</p>\n\
<table border=\"1\"><tr><th>value reference</th><th>name</th><th>unit</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        model = escape(&config.model),
        name = escape(&vehicle.name),
        method = config.method.name(),
        rtol = config.rtol,
        atol = config.atol,
        low = escape(&config.low_speed),
        arith = escape(&config.arithmetic),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn library() -> Vec<u8> {
        let mut bytes = b"\x7fELF stand-in".to_vec();
        bytes.extend_from_slice(&BUILD_MARK);
        bytes
    }

    #[test]
    fn an_fmu_has_the_standard_layout_and_its_resources_rebuild_the_instance() {
        let both = Interfaces { model_exchange: true, co_simulation: true };
        let vehicle = vdyn::Vehicle::preset("bmw-320i").unwrap();
        let fmu = build(&Config::new("mb"), &vehicle, None, both, library()).unwrap();
        let paths: Vec<_> = fmu.entries.iter().map(|e| e.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "modelDescription.xml",
                "binaries/linux64/vdyn_fmu.so",
                "resources/vdyn-fmu.toml",
                "resources/vehicle.toml",
                "documentation/index.html"
            ]
        );
        // What the shared library reads back is the configuration and vehicle given.
        let text = |p: &str| {
            String::from_utf8(fmu.entries.iter().find(|e| e.path == p).unwrap().data.clone()).unwrap()
        };
        let written = Config::from_toml(&text("resources/vdyn-fmu.toml")).unwrap().config;
        assert!(
            fmu.model_description.contains(&format!("guid=\"{}\"", written.guid)) && written.guid.len() == 38
        );
        assert_eq!(written, Config { guid: written.guid.clone(), ..Config::new("mb") });
        let back =
            vdyn::Vehicle::from_toml(&text("resources/vehicle.toml"), "v", &vdyn::UnitContext::default())
                .unwrap();
        assert_eq!(back, vehicle);
        assert!(fmu.model_description.contains("numberOfEventIndicators=\"7\""));
    }

    #[test]
    fn what_cannot_become_an_fmu_is_refused_with_the_reason() {
        let cs = Interfaces { model_exchange: false, co_simulation: true };
        let bmw = vdyn::Vehicle::preset("bmw-320i").unwrap();
        let e = build(&Config::new("st"), &bmw, None, cs, b"\x7fELF old".to_vec()).unwrap_err();
        assert!(e.contains("not the one built with this vdyn"), "{e}");
        let truck = vdyn::Vehicle::preset("semi-trailer-truck").unwrap();
        let e = build(&Config::new("mb"), &truck, None, cs, library()).unwrap_err();
        assert!(e.contains("semi-trailer-truck") && e.contains("`multibody`"), "{e}");
        let e = build(&Config::new("bicycle"), &bmw, None, cs, library()).unwrap_err();
        assert!(e.starts_with("`model`: unknown model `bicycle`"), "{e}");
        // A tire property file that is not there.
        let text = format!("{}\n[tires]\nfront = \"no-such.tir\"\n", bmw.to_toml());
        let tired = vdyn::Vehicle::from_toml(&text, "t.toml", &vdyn::UnitContext::default()).unwrap();
        let dir = std::env::temp_dir();
        let e = build(&Config::new("stn"), &tired, Some(&dir), cs, library()).unwrap_err();
        assert!(e.starts_with("`tires.front`: cannot read") && e.contains("no-such.tir"), "{e}");
    }
}
