//! `vdyn models`: list the vehicle models with their states and inputs, or show one.

use crate::output::{Table, print, print_json, print_json_warned};
use anyhow::Result;
use clap::{Args, Subcommand};
use serde::Serialize;
use vdyn::models::{Channel, ModelInfo, ModelKind};

/// The long `--help` text (set on the subcommand in `main.rs`).
pub const LONG_ABOUT: &str = "List the vehicle models with their state and input names in order, or show \
one with units, reference point and source.

The CommonRoad models (ks, kst, st, std, mb) keep CommonRoad's state order, inputs and axes \
(earth x east, y north, yaw counter-clockwise, steering and slip positive to the left) so that \
their numbers compare one for one with the commonroad-vehicle-models 3.0.2 Python package. \
rigid6 uses the lecture's SAE axes (x forward, y right, z down).";

/// Arguments of `vdyn models`.
#[derive(Debug, Args)]
pub struct ModelsArgs {
    #[command(subcommand)]
    action: Option<ModelsAction>,
    /// Print JSON instead of a table.
    #[arg(long, global = true)]
    json: bool,
}

#[derive(Debug, Subcommand)]
enum ModelsAction {
    /// Show one model: its states and inputs with units and meaning, reference point and source.
    Show {
        /// Model name (pm, ks, kst, st, stn, std, mb, rigid6).
        name: String,
    },
}

#[derive(Serialize)]
struct SignalJson {
    name: &'static str,
    unit: &'static str,
    description: &'static str,
}

#[derive(Serialize)]
struct ModelJson {
    name: &'static str,
    title: &'static str,
    reference_point: &'static str,
    source: &'static str,
    standstill: &'static str,
    states: Vec<SignalJson>,
    inputs: Vec<SignalJson>,
}

fn signals(s: &[Channel]) -> Vec<SignalJson> {
    s.iter().map(|s| SignalJson { name: s.name, unit: s.unit, description: s.description }).collect()
}

fn to_json(i: &ModelInfo) -> ModelJson {
    ModelJson {
        name: i.name,
        title: i.title,
        reference_point: i.reference_point,
        source: i.source,
        standstill: i.standstill,
        states: signals(i.states),
        inputs: signals(i.inputs),
    }
}

fn names_units(s: &[Channel]) -> String {
    s.iter().map(|s| format!("{} [{}]", s.name, s.unit)).collect::<Vec<_>>().join(", ")
}

/// Runs `vdyn models`.
pub fn run(a: &ModelsArgs) -> Result<()> {
    match &a.action {
        Some(ModelsAction::Show { name }) => {
            let kind = ModelKind::from_name(name)?;
            let i = kind.info();
            if a.json {
                return print_json_warned(&to_json(i), &[]);
            }
            let mut t = Table::new(format!("{} — {}", i.name, i.title));
            t.text("reference point", i.reference_point);
            t.text("source", i.source);
            if !i.standstill.is_empty() {
                t.text("standstill", i.standstill);
            }
            // The units in one column, so that the descriptions line up.
            let unit_w =
                i.states.iter().chain(i.inputs).map(|s| s.unit.chars().count() + 2).max().unwrap_or(0);
            let unit = |s: &vdyn::models::Channel| format!("{:<unit_w$}", format!("[{}]", s.unit));
            t.heading(format!("States ({}, in order)", i.states.len()));
            for (k, s) in i.states.iter().enumerate() {
                t.text(format!("{:>2} {}", k + 1, s.name), format!("{}  {}", unit(s), s.description));
            }
            t.heading(format!("Inputs ({}, in order)", i.inputs.len()));
            for (k, s) in i.inputs.iter().enumerate() {
                t.text(format!("{:>2} {}", k + 1, s.name), format!("{}  {}", unit(s), s.description));
            }
            print(&t.render())
        }
        None => {
            if a.json {
                let all: Vec<ModelJson> = ModelKind::ALL.iter().map(|k| to_json(k.info())).collect();
                return print_json(&serde_json::json!({ "models": all, "warnings": [] }));
            }
            let mut t = Table::new("Vehicle models (`vdyn models show NAME` for units and meaning)");
            for k in ModelKind::ALL {
                let i = k.info();
                t.heading(format!("{} — {} (reference point: {})", i.name, i.title, i.reference_point));
                t.text("states", names_units(i.states));
                t.text("inputs", names_units(i.inputs));
            }
            print(&t.render())
        }
    }
}
