//! `vdyn fmu export`: a model on a vehicle as an FMI 2.0 Functional Mock-up Unit.

use crate::args::read_vehicle;
use crate::outfile::write_text;
use anyhow::{Result, anyhow, bail};
use clap::{Args, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};
use vdyn_fmu::description::Interfaces;
use vdyn_fmu::layout::{Config, CsMethod};

/// The environment variable naming the FMU library when it is not beside the executable.
pub const LIBRARY_ENV: &str = "VDYN_FMU_LIBRARY";

/// The long help of `vdyn fmu`.
pub const LONG_ABOUT: &str = "Export a vehicle model as a Functional Mock-up Unit (FMI 2.0), for \
Simulink, Dymola, OpenModelica, fmpy and other FMI importers.

  vdyn fmu export --model st --vehicle bmw-320i -o st.fmu

The FMU is a ZIP archive: modelDescription.xml, the shared library binaries/linux64/vdyn_fmu.so \
(64-bit Linux), resources/vdyn-fmu.toml (model and solver), resources/vehicle.toml (the \
vehicle, SI) with the .tir files its [tires] name in resources/tires/, and \
documentation/index.html. Its variables, all Real and SI with FMI unit \
definitions: the model's states (outputs), their derivatives der(<state>), the model's inputs \
(inputs, held by Co-Simulation over each communication step), the standard outputs (cg_x, cg_y, \
heading, speed, yaw_rate_out, long_accel, lat_accel, steer_angle, slip_angle_cg), the initial \
core state init.x, init.y, init.steer, init.v, init.yaw, init.yaw_rate, init.slip, and the \
vehicle's parameters by key path (mass, multibody.sprung_mass, tire.p_dy1, ...), which a host may \
set before initialisation. Axes are the models' (CommonRoad's earth axes: x east, y north, yaw \
counter-clockwise, steering positive left).

Co-Simulation integrates with vdyn's own integrator (--integrator: rk4 or euler with one step per \
communication step, or equal steps of at most --max-step; dopri5 with error control). Model \
Exchange gives the states and derivatives to the host's solver, and the models' switches \
(steering stops, speed limits, the power-limit switching speed, the low-speed band) as event \
indicators. Only FMI 2.0 is built: --fmi 3 is an error.

The shared library is built by the workspace: `cargo build --release -p vdyn-cli -p vdyn-fmu` \
puts libvdyn_fmu.so beside target/release/vdyn. This command takes the library named by \
--library, else by the environment variable VDYN_FMU_LIBRARY, else the libvdyn_fmu.so beside \
the vdyn executable; `cargo install` installs only the binary, so copy libvdyn_fmu.so beside it \
or name it. A library built from other sources than this vdyn is refused.";

/// Arguments of `vdyn fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    #[command(subcommand)]
    action: FmuAction,
}

#[derive(Debug, Subcommand)]
enum FmuAction {
    /// Write a model on a vehicle as an .fmu archive.
    #[command(long_about = LONG_ABOUT)]
    Export(Box<ExportArgs>),
}

/// The FMI interfaces to offer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Interface {
    /// Co-Simulation only.
    Cs,
    /// Model Exchange only.
    Me,
    /// Both.
    Both,
}

/// The Co-Simulation integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Integrator {
    /// Explicit Euler, fixed step.
    Euler,
    /// Classical Runge-Kutta 4, fixed step.
    Rk4,
    /// Dormand-Prince 5(4), error-controlled (--rtol, --atol).
    Dopri5,
}

#[derive(Debug, Args)]
struct ExportArgs {
    /// Model name (see `vdyn models`).
    #[arg(long)]
    model: String,
    /// Vehicle preset name or vehicle TOML file.
    #[arg(long, default_value = "bmw-320i")]
    vehicle: String,
    /// The .fmu file to write.
    #[arg(short, long)]
    output: String,
    /// FMI version: 2 (only FMI 2.0 is built; 3 is an error saying so).
    #[arg(long, default_value = "2")]
    fmi: String,
    /// The interfaces the FMU offers.
    #[arg(long, value_enum, default_value = "both")]
    interface: Interface,
    /// Co-Simulation integrator.
    #[arg(long, value_enum, default_value = "rk4")]
    integrator: Integrator,
    /// Largest internal step of euler and rk4 [s] (a unit is accepted: `0.5ms`); 0, the
    /// default: one step per communication step.
    #[arg(long, default_value = "0")]
    max_step: String,
    /// Relative tolerance of dopri5.
    #[arg(long, default_value = "1e-6")]
    rtol: f64,
    /// Absolute tolerance of dopri5 (in each state's own unit).
    #[arg(long, default_value = "1e-8")]
    atol: f64,
    /// Standstill and low speed: physical or commonroad (see `vdyn simulate --help`).
    #[arg(long, default_value = "physical")]
    low_speed: String,
    /// Arithmetic of st and mb: fast or parity.
    #[arg(long, default_value = "fast")]
    arithmetic: String,
    /// The FMU shared library (libvdyn_fmu.so) to package; default: the file VDYN_FMU_LIBRARY
    /// names, else the one beside the vdyn executable.
    #[arg(long)]
    library: Option<PathBuf>,
}

/// Runs `vdyn fmu`.
pub fn run(a: &FmuArgs) -> Result<()> {
    match &a.action {
        FmuAction::Export(e) => export(e),
    }
}

/// Where the library is: `--library`, else `VDYN_FMU_LIBRARY`, else beside the executable.
fn find_library(given: Option<&Path>) -> Result<PathBuf> {
    if let Some(p) = given {
        if !p.is_file() {
            bail!(
                "--library: `{}` is not a file (expected the FMU library {})",
                p.display(),
                vdyn_fmu::LIBRARY_FILE
            );
        }
        return Ok(p.to_path_buf());
    }
    if let Some(p) = std::env::var_os(LIBRARY_ENV) {
        let p = PathBuf::from(p);
        if !p.is_file() {
            bail!(
                "{LIBRARY_ENV}: `{}` is not a file (expected the FMU library {})",
                p.display(),
                vdyn_fmu::LIBRARY_FILE
            );
        }
        return Ok(p);
    }
    let beside =
        std::env::current_exe().ok().and_then(|exe| exe.parent().map(|d| d.join(vdyn_fmu::LIBRARY_FILE)));
    if let Some(p) = &beside
        && p.is_file()
    {
        return Ok(p.clone());
    }
    bail!(
        "cannot find the FMU library {}: not beside the vdyn executable ({}) and {LIBRARY_ENV} is not set; build it with `cargo build --release -p vdyn-cli -p vdyn-fmu` (it lands beside target/release/vdyn), or name it with --library",
        vdyn_fmu::LIBRARY_FILE,
        beside.map_or_else(|| "unknown".to_string(), |p| p.display().to_string())
    )
}

fn export(a: &ExportArgs) -> Result<()> {
    match a.fmi.trim() {
        "2" | "2.0" => {}
        "3" | "3.0" => bail!("--fmi: `{}`: FMI 3.0 is not built; vdyn exports FMI 2.0 only (--fmi 2)", a.fmi),
        other => bail!("--fmi: `{other}` is invalid: expected 2 (FMI 2.0; FMI 3.0 is not built)"),
    }
    let max_step =
        vdyn::units::parse_quantity(&a.max_step, vdyn::units::Dimension::Time, &vdyn::UnitContext::default())
            .map_err(|e| anyhow!("--max-step: {e}"))?;
    if !(max_step >= 0.0 && max_step.is_finite()) {
        bail!(
            "--max-step: `{}` is invalid: expected 0 (one step per communication step) or a positive time",
            a.max_step
        );
    }
    for (flag, v) in [("--rtol", a.rtol), ("--atol", a.atol)] {
        if !(v > 0.0 && v.is_finite()) {
            bail!("{flag}: `{v}` is invalid: expected a positive number");
        }
    }
    let method = match a.integrator {
        Integrator::Euler => CsMethod::Euler,
        Integrator::Rk4 => CsMethod::Rk4,
        Integrator::Dopri5 => CsMethod::Dopri5,
    };
    let config = Config {
        method,
        max_step,
        rtol: a.rtol,
        atol: a.atol,
        low_speed: a.low_speed.clone(),
        arithmetic: a.arithmetic.clone(),
        ..Config::new(&a.model)
    };
    // The flags' names in front of the configuration's keys.
    config.check().map_err(|e| {
        anyhow!(
            "{}",
            e.replace("`model`: ", "--model: ")
                .replace("`low_speed`: ", "--low-speed: ")
                .replace("`arithmetic`: ", "--arithmetic: ")
        )
    })?;
    crate::outfile::check_target("--output", &a.output)?;
    let vehicle = read_vehicle(&a.vehicle, &vdyn::UnitContext::default())?;
    let interfaces = Interfaces {
        model_exchange: a.interface != Interface::Cs,
        co_simulation: a.interface != Interface::Me,
    };
    let path = find_library(a.library.as_deref())?;
    let library =
        std::fs::read(&path).map_err(|e| anyhow!("cannot read the FMU library `{}`: {e}", path.display()))?;
    if !library.starts_with(b"\x7fELF") {
        bail!("the FMU library `{}` is not a shared library (no ELF header)", path.display());
    }
    // The directory `[tires]` paths are relative to: the vehicle file's (none for a preset).
    let vehicle_dir = vdyn::vehicle::find_preset(&a.vehicle)
        .is_none()
        .then(|| Path::new(&a.vehicle).parent().map(Path::to_path_buf).unwrap_or_default());
    let fmu = vdyn_fmu::build(&config, &vehicle, vehicle_dir.as_deref(), interfaces, library)
        .map_err(|e| anyhow!("{e}"))?;
    let bytes = vdyn_fmu::archive::zip(&fmu.entries).map_err(|e| anyhow!("{e}"))?;
    write_text("--output", &a.output, &bytes)?;
    let info = vdyn::models::ModelKind::from_name(&a.model).map_err(|e| anyhow!("--model: {e}"))?.info();
    let offered = match a.interface {
        Interface::Cs => "Co-Simulation",
        Interface::Me => "Model Exchange",
        Interface::Both => "Co-Simulation and Model Exchange",
    };
    if !crate::outfile::is_stdout(&a.output) {
        eprintln!(
            "wrote {}: FMI 2.0 {offered}, model {} on {}, {} states, {} inputs, Co-Simulation with {}",
            a.output,
            info.name,
            vehicle.name,
            info.states.len(),
            info.inputs.len(),
            method.name()
        );
    }
    Ok(())
}
