//! `vdyn vehicles`: list the presets, or show one as TOML.

use crate::output::{Table, print, print_json};
use anyhow::Result;
use clap::{Args, Subcommand};
use serde::Serialize;
use vdyn::vehicle::{PRESETS, Vehicle, find_preset};

/// Arguments of `vdyn vehicles`.
#[derive(Debug, Args)]
pub struct VehiclesArgs {
    #[command(subcommand)]
    action: Option<VehiclesAction>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Subcommand)]
enum VehiclesAction {
    /// Print a preset's TOML (with its source citation), or a vehicle file normalised to SI.
    Show {
        /// Preset name or path to a vehicle TOML file.
        name: String,
        /// Print the vehicle's parameters as JSON (SI) instead of TOML.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Serialize)]
struct PresetRow {
    name: String,
    description: String,
    mass_kg: Option<f64>,
    wheelbase_m: f64,
    has_multibody: bool,
    has_trailer: bool,
}

/// Runs `vdyn vehicles`.
pub fn run(a: &VehiclesArgs) -> Result<()> {
    match &a.action {
        Some(VehiclesAction::Show { name, json }) => {
            if *json || a.json {
                let v = Vehicle::load(name, &vdyn::UnitContext::default())?;
                return print_json(&serde_json::json!({ "vehicle": v, "warnings": [] }));
            }
            if let Some(p) = find_preset(name) {
                let v = Vehicle::preset(p.name)?;
                return print(&format!("{}{}", p.toml, tire_comment(&v)));
            }
            let v = Vehicle::load(name, &vdyn::UnitContext::default())?;
            print(&format!("{}{}", v.to_toml(), tire_comment(&v)))
        }
        None => {
            let mut rows = Vec::new();
            for p in PRESETS {
                let v = Vehicle::preset(p.name)?;
                rows.push(PresetRow {
                    name: v.name.clone(),
                    description: v.description.clone(),
                    mass_kg: v.mass,
                    wheelbase_m: v.wheelbase(),
                    has_multibody: v.multibody.is_some(),
                    has_trailer: v.trailer.is_some(),
                });
            }
            if a.json {
                return print_json(&serde_json::json!({ "presets": rows, "warnings": [] }));
            }
            let mut t = Table::new("Vehicle presets (`vdyn vehicles show NAME` prints one)");
            for r in &rows {
                let mass = r.mass_kg.map_or("mass not given".to_string(), |m| format!("{m:.1} kg"));
                t.text(&r.name, format!("{} — {mass}, wheelbase {:.3} m", r.description, r.wheelbase_m));
            }
            print(&t.render())
        }
    }
}

/// The tires the models `std`, `mb` and `stn` use, as TOML comments (the output stays a valid
/// vehicle file).
fn tire_comment(v: &Vehicle) -> String {
    use vdyn::tire::{AnyTire, TireModel};
    let mut out =
        String::from("\n# Tires of std, mb and stn (forces in ISO-W axes: x forward, y left, z up):\n");
    let describe = |t: &AnyTire, per_axle: f64| {
        let mut line = match t {
            AnyTire::MagicFormula(mf) => format!(
                "{} from `{}` (FNOMIN {} N, R0 {} m)",
                t.name(),
                mf.origin,
                mf.fnomin,
                mf.unloaded_radius
            ),
            AnyTire::CommonRoad(_) => {
                "pac2002-commonroad: CommonRoad's PAC2002 with the [tire] coefficients".to_string()
            }
            other => format!(
                "{}, cornering stiffness {:.0} N/rad",
                other.name(),
                other.cornering_stiffness(4000.0)
            ),
        };
        line.push_str(if per_axle == 1.0 {
            "; one per axle in std and stn (at the axle load)"
        } else {
            "; two per axle in std and stn (each at half the axle load)"
        });
        if let AnyTire::MagicFormula(mf) = t {
            for w in &mf.warnings {
                line.push_str(&format!("\n#     warning: {w}"));
            }
        }
        line
    };
    match (v.axle_tires(), &v.tire) {
        (Ok(Some(t)), _) => {
            let [nf, nr] = t.tires_per_axle();
            out.push_str(&format!("#   front: {}\n", describe(&t.front, nf)));
            out.push_str(&format!("#   rear: {}\n", describe(&t.rear, nr)));
        }
        (Ok(None), Some(_)) => out.push_str(
            "#   front and rear: pac2002-commonroad, CommonRoad's PAC2002 with the [tire] coefficients (no [tires] section); one per axle in std and stn\n",
        ),
        (Ok(None), None) => out.push_str("#   none: the vehicle has neither [tires] nor [tire], which std, mb and stn need\n"),
        (Err(e), _) => out.push_str(&format!("#   not read: {e}\n")),
    }
    out
}
