//! The vehicle's parameters as FMU parameters: every number of the vehicle file's groups that
//! the vehicle models read, by its key path (`mass`, `multibody.sprung_mass`, `tire.p_dy1`),
//! with its SI unit and a description.
//!
//! An FMU exposes them as `causality="parameter"`, `variability="fixed"` variables: a host sets
//! them after instantiating and before leaving initialisation mode, and the FMU then rebuilds
//! its vehicle with [`vdyn::Vehicle::with_parameter`] (which validates the result).

use vdyn::Vehicle;

/// The groups of the vehicle file whose numbers become FMU parameters; the others
/// (`powertrain`, `road_load`, `brakes`, `[tires]`) serve analyses that the models do not run.
const GROUPS: &[&str] = &["body", "steering", "longitudinal", "multibody", "tire", "trailer"];

/// (key path, unit as vdyn spells it, description) of every parameter that may appear.
const TABLE: &[(&str, &str, &str)] = &[
    ("mass", "kg", "Total mass (CommonRoad m)"),
    ("cg_height", "m", "Height of the CG above ground (CommonRoad h_cg)"),
    ("cg_to_front_axle", "m", "Distance from the CG forward to the front axle (CommonRoad a)"),
    ("cg_to_rear_axle", "m", "Distance from the CG back to the rear axle (CommonRoad b)"),
    ("track_front", "m", "Track width, front (CommonRoad T_f)"),
    ("track_rear", "m", "Track width, rear (CommonRoad T_r)"),
    ("wheel_radius", "m", "Effective rolling radius of the wheels (CommonRoad R_w)"),
    ("yaw_inertia", "kg m^2", "Yaw moment of inertia about the CG (CommonRoad I_z)"),
    ("body.length", "m", "Overall body length (CommonRoad l)"),
    ("body.width", "m", "Overall body width (CommonRoad w)"),
    ("body.cg_to_front", "m", "Distance from the CG forward to the front of the body"),
    ("steering.min_angle", "rad", "Minimum road-wheel steering angle, positive left"),
    ("steering.max_angle", "rad", "Maximum road-wheel steering angle, positive left"),
    ("steering.min_rate", "rad/s", "Minimum steering rate"),
    ("steering.max_rate", "rad/s", "Maximum steering rate"),
    ("steering.max_curvature_rate", "1/(m s)", "Maximum curvature rate (CommonRoad kappa_dot_max)"),
    (
        "steering.max_curvature_rate_rate",
        "1/(m s^2)",
        "Maximum rate of the curvature rate (CommonRoad kappa_dot_dot_max)",
    ),
    ("steering.steering_ratio", "1", "Steering-wheel angle over road-wheel angle"),
    ("longitudinal.max_accel", "m/s^2", "Maximum absolute acceleration (CommonRoad a_max)"),
    ("longitudinal.max_speed", "m/s", "Maximum speed (CommonRoad v_max)"),
    ("longitudinal.min_speed", "m/s", "Minimum speed, negative when reversing (CommonRoad v_min)"),
    (
        "longitudinal.switch_speed",
        "m/s",
        "Speed above which the acceleration is power-limited (CommonRoad v_switch)",
    ),
    ("longitudinal.max_jerk", "m/s^3", "Maximum longitudinal jerk (CommonRoad j_max)"),
    ("longitudinal.max_jerk_rate", "m/s^4", "Maximum rate of the jerk (CommonRoad j_dot_max)"),
    ("multibody.sprung_mass", "kg", "Sprung mass (CommonRoad m_s)"),
    ("multibody.unsprung_mass_front", "kg", "Unsprung mass, front axle (CommonRoad m_uf)"),
    ("multibody.unsprung_mass_rear", "kg", "Unsprung mass, rear axle (CommonRoad m_ur)"),
    (
        "multibody.sprung_roll_inertia",
        "kg m^2",
        "Roll moment of inertia of the sprung mass (CommonRoad I_Phi_s)",
    ),
    (
        "multibody.sprung_pitch_inertia",
        "kg m^2",
        "Pitch moment of inertia of the sprung mass (CommonRoad I_y_s)",
    ),
    ("multibody.sprung_xz_inertia", "kg m^2", "Product of inertia xz of the sprung mass (CommonRoad I_xz_s)"),
    ("multibody.suspension_spring_front", "N/m", "Suspension spring rate, front (CommonRoad K_sf)"),
    ("multibody.suspension_damping_front", "N s/m", "Suspension damping rate, front (CommonRoad K_sdf)"),
    ("multibody.suspension_spring_rear", "N/m", "Suspension spring rate, rear (CommonRoad K_sr)"),
    ("multibody.suspension_damping_rear", "N s/m", "Suspension damping rate, rear (CommonRoad K_sdr)"),
    (
        "multibody.roll_pin_lateral_stiffness",
        "N/m",
        "Lateral spring rate of the compliant pin joint (CommonRoad K_ras)",
    ),
    (
        "multibody.roll_pin_lateral_damping",
        "N s/m",
        "Damping rate of the compliant pin joint (CommonRoad K_rad)",
    ),
    (
        "multibody.aux_roll_stiffness_front",
        "N m/rad",
        "Auxiliary torsion roll stiffness, front (CommonRoad K_tsf)",
    ),
    (
        "multibody.aux_roll_stiffness_rear",
        "N m/rad",
        "Auxiliary torsion roll stiffness, rear (CommonRoad K_tsr)",
    ),
    ("multibody.tire_vertical_stiffness", "N/m", "Vertical spring rate of a tire (CommonRoad K_zt)"),
    (
        "multibody.roll_axis_height_front",
        "m",
        "Height of the roll axis above ground, front (CommonRoad h_raf)",
    ),
    ("multibody.roll_axis_height_rear", "m", "Height of the roll axis above ground, rear (CommonRoad h_rar)"),
    ("multibody.sprung_cg_height", "m", "Height of the sprung-mass CG above ground (CommonRoad h_s)"),
    (
        "multibody.unsprung_roll_inertia_front",
        "kg m^2",
        "Roll inertia of the front unsprung mass (CommonRoad I_uf)",
    ),
    (
        "multibody.unsprung_roll_inertia_rear",
        "kg m^2",
        "Roll inertia of the rear unsprung mass (CommonRoad I_ur)",
    ),
    ("multibody.wheel_spin_inertia", "kg m^2", "Spin moment of inertia of one wheel (CommonRoad I_y_w)"),
    (
        "multibody.tire_lateral_compliance",
        "m/N",
        "Lateral compliance of tire, wheel and suspension (CommonRoad K_lt)",
    ),
    ("multibody.brake_split_front", "1", "Share of the brake torque on the front axle (CommonRoad T_sb)"),
    ("multibody.drive_split_front", "1", "Share of the engine torque on the front axle (CommonRoad T_se)"),
    ("multibody.roll_steer_front", "rad/m", "Roll-steer coefficient, front (CommonRoad D_f)"),
    ("multibody.roll_steer_rear", "rad/m", "Roll-steer coefficient, rear (CommonRoad D_r)"),
    (
        "multibody.roll_steer_quadratic_front",
        "1",
        "Second-order roll-steer coefficient, front (CommonRoad E_f)",
    ),
    (
        "multibody.roll_steer_quadratic_rear",
        "1",
        "Second-order roll-steer coefficient, rear (CommonRoad E_r)",
    ),
    ("trailer.length", "m", "Trailer body length (CommonRoad trailer.l)"),
    ("trailer.width", "m", "Trailer body width (CommonRoad trailer.w)"),
    ("trailer.hitch_length", "m", "Hitch length (CommonRoad trailer.l_hitch)"),
    ("trailer.total_length", "m", "Total length of tractor and trailer (CommonRoad trailer.l_total)"),
    ("trailer.wheelbase", "m", "Trailer wheelbase, hitch to trailer axle (CommonRoad trailer.l_wb)"),
];

/// One vehicle parameter of an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The key path in the vehicle file, also the FMU variable's name (`multibody.sprung_mass`).
    pub path: String,
    /// The unit as vdyn spells it (see [`crate::units::lookup`]).
    pub unit: &'static str,
    /// What it is.
    pub description: String,
    /// The vehicle's value (SI).
    pub value: f64,
}

/// The unit and description of a key path: from the table, or for the PAC2002 coefficients of
/// `[tire]` (dimensionless in the Magic Formula) their standard name.
fn describe(path: &str) -> Option<(&'static str, String)> {
    if let Some((_, unit, text)) = TABLE.iter().find(|(p, _, _)| *p == path) {
        return Some((unit, (*text).to_string()));
    }
    path.strip_prefix("tire.")
        .map(|c| ("1", format!("PAC2002 Magic Formula coefficient {c} (dimensionless)")))
}

/// The vehicle's parameters in file order: the top-level numbers, then the groups the models
/// read. A number this module does not know (a new field of the vehicle file) is an error
/// naming it, so that no parameter reaches an FMU without its unit.
///
/// # Errors
///
/// A message naming the key path without a unit.
pub fn parameters(vehicle: &Vehicle) -> Result<Vec<Parameter>, String> {
    let root = toml::Value::try_from(vehicle).map_err(|e| format!("vehicle `{}`: {e}", vehicle.name))?;
    let table = root.as_table().ok_or_else(|| format!("vehicle `{}` is not a table", vehicle.name))?;
    let mut out = Vec::new();
    let mut add = |path: String, value: &toml::Value| -> Result<(), String> {
        let v = match value {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            _ => return Ok(()),
        };
        let (unit, description) = describe(&path)
            .ok_or_else(|| format!("vehicle parameter `{path}` has no FMU unit (vdyn-fmu params.rs)"))?;
        out.push(Parameter { path, unit, description, value: v });
        Ok(())
    };
    for (key, value) in table {
        if !value.is_table() {
            add(key.clone(), value)?;
        }
    }
    for group in GROUPS {
        if let Some(t) = table.get(*group).and_then(|v| v.as_table()) {
            for (key, value) in t {
                add(format!("{group}.{key}"), value)?;
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_number_the_models_read_has_a_unit_and_reads_back() {
        for p in vdyn::vehicle::PRESETS {
            let v = Vehicle::preset(p.name).unwrap();
            let params = parameters(&v).unwrap();
            assert!(params.len() >= 14, "{}: {}", p.name, params.len());
            for par in &params {
                assert!(crate::units::lookup(par.unit).is_some(), "{}", par.path);
                // The path is a key `with_parameter` takes, and writing the value back is the
                // same vehicle.
                assert_eq!(v.with_parameter(&par.path, par.value).unwrap(), v, "{}", par.path);
            }
        }
        let bmw = parameters(&Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let mass = bmw.iter().find(|p| p.path == "mass").unwrap();
        assert_eq!((mass.unit, mass.value), ("kg", 1093.2952334674046));
        let ks = bmw.iter().find(|p| p.path == "multibody.suspension_spring_front").unwrap();
        assert_eq!(ks.unit, "N/m");
        assert!(bmw.iter().any(|p| p.path == "tire.p_dy1"));
        assert!(!bmw.iter().any(|p| p.path == "name" || p.path.starts_with("powertrain")));
    }
}
