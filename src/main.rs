//! `vdyn`: the vehicle dynamics toolkit's command-line tool.
//!
//! Every subcommand receives its inputs typed and validated by clap's value parsers ([`args`]),
//! calls the physics library (`vdyn`), and renders the result as a table or JSON ([`output`]).

mod args;
mod commands;
mod finite;
mod outfile;
mod output;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// vdyn — vehicle dynamics from the command line.
///
/// Units: every numeric input accepts a unit (`1500kg`, `3300lbf`, `36in`, `10deg`, `6%`, `0.3g`,
/// `100km/h`); bare numbers are SI (radians for angles). Outputs are SI and say their unit.
/// The unit `g` is 9.81 m/s², or the `--gravity` of the subcommands that use gravity.
/// Axes: SAE J670 (x forward, y right, z down) unless a subcommand offers `--convention iso`.
#[derive(Debug, Parser)]
#[command(name = "vdyn", version, about, long_about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The demo: the bmw-320i through the ISO 3888-2 lane change, with animation and plots.
    Demo(commands::demo::DemoArgs),
    /// List the built-in vehicle presets, or show one as TOML.
    Vehicles(commands::vehicles::VehiclesArgs),
    /// Rotate a vector between body and earth axes, or map body rates to Euler angle rates.
    #[command(long_about = commands::transform::LONG_ABOUT)]
    Transform(commands::transform::TransformArgs),
    /// Absolute velocity and acceleration of a point moving in a moving frame.
    #[command(long_about = commands::relative_motion::LONG_ABOUT)]
    RelativeMotion(commands::relative_motion::RelativeMotionArgs),
    /// Dynamic axle loads (grade, acceleration, drag, towing), or static loads on 3+ wheels.
    #[command(long_about = commands::loads::LONG_ABOUT)]
    Loads(commands::loads::LoadsArgs),
    /// Traction-, braking- and tipping-limited acceleration and deceleration for a friction μ.
    #[command(long_about = commands::limits::LONG_ABOUT)]
    Limits(commands::limits::LimitsArgs),
    /// Acceleration performance: tractive effort, top speed, gradeability, 0-100 km/h (Gillespie ch. 2, 4).
    #[command(long_about = commands::performance::LONG_ABOUT)]
    Performance(commands::performance::PerformanceArgs),
    /// Braking performance: proportioning, lock-up, efficiency, stopping distance (Gillespie ch. 3).
    #[command(long_about = commands::braking::LONG_ABOUT)]
    Braking(commands::braking::BrakingArgs),
    /// A wheel or rolling body: rolling without slip or sliding, friction, rolling resistance.
    #[command(long_about = commands::wheel::LONG_ABOUT)]
    Wheel(commands::wheel::WheelArgs),
    /// A block pulled on a rough floor: static, impending or sliding.
    #[command(long_about = commands::friction::LONG_ABOUT)]
    Friction(commands::friction::FrictionArgs),
    /// Every worked example of the lecture, solved and compared with the book's answer.
    #[command(long_about = commands::examples::LONG_ABOUT)]
    Examples(commands::examples::ExamplesArgs),
    /// Velocity at every wheel centre, no-side-slip constraints, trailers on a hitch.
    #[command(long_about = commands::kinematics::LONG_ABOUT)]
    Kinematics(Box<commands::kinematics::KinematicsArgs>),
    /// Ackermann steering geometry, four-wheel steering and trailer off-tracking in a steady turn.
    #[command(long_about = commands::steering::LONG_ABOUT)]
    Steering(commands::steering::SteeringArgs),
    /// List the vehicle models with their states and inputs, or show one.
    #[command(long_about = commands::models::LONG_ABOUT)]
    Models(commands::models::ModelsArgs),
    /// Evaluate a model's right-hand side f(x, u) at one state and input.
    #[command(long_about = commands::derivative::LONG_ABOUT)]
    Derivative(commands::derivative::DerivativeArgs),
    /// Run a vehicle model from a scenario file or flags and record the run (CSV, JSON summary).
    #[command(long_about = commands::simulate::LONG_ABOUT)]
    Simulate(Box<commands::simulate::SimulateArgs>),
    /// Steady-state circular test: understeer gradient, characteristic or critical speed, gains.
    #[command(long_about = commands::understeer::LONG_ABOUT)]
    Understeer(commands::understeer::UndersteerArgs),
    /// Parameter sweeps and Monte Carlo runs on all cores, with sharding and merging.
    #[command(long_about = commands::sweep::LONG_ABOUT)]
    Sweep(Box<commands::sweep::SweepArgs>),
    /// Write a recorded run as a self-contained HTML page that animates it top-down.
    #[command(long_about = commands::animate::LONG_ABOUT)]
    Animate(commands::animate::AnimateArgs),
    /// Plot a recorded run: time histories and the x–y path, as SVG or PNG.
    #[command(long_about = commands::plot::LONG_ABOUT)]
    Plot(commands::plot::PlotArgs),
    /// Serve the interactive explorer (the analyses as panels of sliders) on a loopback port.
    #[command(long_about = commands::explore::LONG_ABOUT)]
    Explore(commands::explore::ExploreArgs),
    /// Export a vehicle model as an FMI 2.0 Functional Mock-up Unit (Co-Simulation, Model Exchange).
    #[command(long_about = commands::fmu::LONG_ABOUT)]
    Fmu(commands::fmu::FmuArgs),
    /// A tire alone: forces and moments, slip sweeps, curves as SVG/PNG; `check` against a vehicle.
    #[command(long_about = commands::tire::LONG_ABOUT)]
    Tire(Box<commands::tire::TireArgs>),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Transform(a) => commands::transform::run(&a),
        Command::RelativeMotion(a) => commands::relative_motion::run(&a),
        Command::Vehicles(a) => commands::vehicles::run(&a),
        Command::Loads(a) => commands::loads::run(&a),
        Command::Limits(a) => commands::limits::run(&a),
        Command::Wheel(a) => commands::wheel::run(&a),
        Command::Friction(a) => commands::friction::run(&a),
        Command::Examples(a) => commands::examples::run(&a),
        Command::Kinematics(a) => commands::kinematics::run(&a),
        Command::Steering(a) => commands::steering::run(&a),
        Command::Performance(a) => commands::performance::run(&a, &a.gravity.edge()),
        Command::Braking(a) => commands::braking::run(&a, &a.gravity.edge()),
        Command::Models(a) => commands::models::run(&a),
        // Not yet on the typed options: they take the transitional `Edge`.
        Command::Animate(a) => commands::animate::run(&a, &a.gravity.edge()),
        Command::Plot(a) => commands::plot::run(&a, &args::Edge { ctx: vdyn::UnitContext::default() }),
        Command::Demo(a) => commands::demo::run(&a, &a.gravity.edge()),
        Command::Simulate(a) => commands::simulate::run(&a, &a.gravity.edge()),
        Command::Sweep(a) => commands::sweep::run(&a, &a.gravity.edge()),
        Command::Understeer(a) => commands::understeer::run(&a, &a.gravity.edge()),
        Command::Derivative(a) => commands::derivative::run(&a, &a.gravity.edge()),
        Command::Tire(a) => commands::tire::run(&a),
        Command::Explore(a) => commands::explore::run(&a),
        Command::Fmu(a) => commands::fmu::run(&a),
    }
}

/// True when the error chain holds a closed-pipe write error (`vdyn ... | head`).
fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Folds clap's multi-line usage error into one line: the error, its hints, no usage block.
fn one_line_usage_error(text: &str) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut in_usage = false;
    for line in text.lines().map(str::trim) {
        if line.is_empty() || line.starts_with("For more information") {
            in_usage = false;
            continue;
        }
        if line.starts_with("Usage:") {
            in_usage = true;
            continue;
        }
        if !in_usage {
            parts.push(line.to_string());
        }
    }
    parts.join(" ")
}

/// Parses the command line; quantity options take a leading minus as part of their value.
fn parse_cli() -> Result<Cli, clap::Error> {
    use clap::{CommandFactory, FromArgMatches};
    let matches = args::accept_negative_values(Cli::command()).try_get_matches()?;
    Cli::from_arg_matches(&matches)
}

fn main() -> ExitCode {
    let cli = match parse_cli() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion)
                || e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            {
                // Help and version go to stdout as clap renders them.
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            eprintln!("{}", one_line_usage_error(&e.to_string()));
            // A bad value (`--mass -5kg`) is an input error like any other (status 1); a usage
            // error (unknown option, missing argument) is status 2.
            return if e.kind() == ErrorKind::ValueValidation {
                ExitCode::FAILURE
            } else {
                ExitCode::from(2)
            };
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the context chain joined, no backtrace.
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            // A sweep that finished with some failed runs has its own status (see `vdyn sweep --help`).
            if e.downcast_ref::<commands::sweep::SomeRunsFailed>().is_some() {
                return ExitCode::from(3);
            }
            ExitCode::FAILURE
        }
    }
}
