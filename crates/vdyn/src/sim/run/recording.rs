//! Recording: the recorded columns (see the module docs of [`super`]), one row per output
//! time, and the recorded run.

use super::Summary;
use crate::models::{StandardOutputs, StateVector};
use crate::sim::course::Course;
use crate::sim::loads::WheelLoads;

/// A recorded run: a table of rows plus the summary and the course after the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    /// Column names (see the module docs).
    pub columns: Vec<String>,
    /// Column units.
    pub units: Vec<&'static str>,
    /// Rows, each `columns.len()` values.
    pub rows: Vec<Vec<f64>>,
    /// The summary.
    pub summary: Summary,
    /// The course with hit flags (driver runs).
    pub course: Option<Course>,
}

impl Recorded {
    /// The column index of `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The CSV text: header, then one line per row (shortest round-trip float formatting).
    pub fn to_csv(&self) -> String {
        let mut out = self.columns.join(",");
        out.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        out
    }
}

/// Where the derived channels sit in a recorded row, fixed by the model when the run starts (the
/// summary does not read rows: it is tallied from the typed outputs as they are recorded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Layout {
    /// The first derived column, `cg_x`; `cg_y`, `heading`, `speed`, `yaw_rate_out`,
    /// `long_accel`, `lat_accel`, `steer_angle` and `slip_angle_cg` follow it.
    derived: usize,
    /// `hitch_angle_out`, for models with a trailer.
    pub(super) hitch: Option<usize>,
    /// `fz_fl`, the first of the four normal loads, for models that have them.
    pub(super) wheel_loads: Option<usize>,
    /// `euler_yaw`, the first of the three Euler angles (`rigid6`).
    attitude: Option<usize>,
    /// Values per row.
    pub(super) len: usize,
}

impl Layout {
    /// The layout of `model`'s rows.
    pub(super) fn of<M: WheelLoads>(model: &M) -> Layout {
        let derived = 1 + M::State::LEN + M::Input::LEN;
        let mut next = derived + 9;
        let mut take = |present: bool, n: usize| {
            present.then(|| {
                next += n;
                next - n
            })
        };
        let hitch = take(model.outputs(&M::State::zeros(), &M::Input::zeros()).hitch_angle.is_some(), 1);
        let wheel_loads = take(model.wheel_loads(&M::State::zeros()).is_some(), 4);
        let attitude = take(M::HAS_ATTITUDE, 3);
        Layout { derived, hitch, wheel_loads, attitude, len: next }
    }
}

/// Column names and units for a model (see the module docs).
pub fn columns<M: WheelLoads>(model: &M) -> (Vec<String>, Vec<&'static str>) {
    let info = model.info();
    let mut names = vec!["t".to_string()];
    let mut units = vec!["s"];
    for s in info.states {
        names.push(s.name.to_string());
        units.push(s.unit);
    }
    for s in info.inputs {
        names.push(format!("u_{}", s.name));
        units.push(s.unit);
    }
    let derived: [(&str, &'static str); 9] = [
        ("cg_x", "m"),
        ("cg_y", "m"),
        ("heading", "rad"),
        ("speed", "m/s"),
        ("yaw_rate_out", "rad/s"),
        ("long_accel", "m/s^2"),
        ("lat_accel", "m/s^2"),
        ("steer_angle", "rad"),
        ("slip_angle_cg", "rad"),
    ];
    for (n, u) in derived {
        names.push(n.to_string());
        units.push(u);
    }
    let has_hitch = model.outputs(&M::State::zeros(), &M::Input::zeros()).hitch_angle.is_some();
    if has_hitch {
        names.push("hitch_angle_out".to_string());
        units.push("rad");
    }
    if model.wheel_loads(&M::State::zeros()).is_some() {
        for n in ["fz_fl", "fz_fr", "fz_rl", "fz_rr"] {
            names.push(n.to_string());
            units.push("N");
        }
    }
    if M::HAS_ATTITUDE {
        for n in ["euler_yaw", "euler_pitch", "euler_roll"] {
            names.push(n.to_string());
            units.push("rad");
        }
    }
    debug_assert_eq!(names.len(), Layout::of(model).len);
    (names, units)
}

/// Which of its recorded rows a run keeps. The summary is tallied over every recorded row either
/// way, so it is the same, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rows {
    /// Every recorded row (the default).
    #[default]
    All,
    /// The last row only, the one [`Rows::All`] ends with: of a run that stops on a numerical
    /// fault, the last row before the first one with a non-finite value. For runs whose table
    /// nobody reads (a sweep's members): no row is built or stored while the run goes.
    Last,
}

/// Passes the values of one row to `take`, a slice at a time, in column order: the one place
/// that says what a row holds, for [`row`] and [`row_is_finite`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn row_values<M: WheelLoads>(
    model: &M,
    t: f64,
    x: &M::State,
    u: &M::Input,
    o: &StandardOutputs,
    loads: Option<[f64; 4]>,
    layout: Layout,
    mut take: impl FnMut(&[f64]),
) {
    take(&[t]);
    take(x.as_ref());
    take(u.as_ref());
    take(&[o.cg_x, o.cg_y, o.yaw, o.speed, o.yaw_rate, o.long_accel, o.lat_accel, o.steer, o.slip_angle]);
    if layout.hitch.is_some() {
        take(&[o.hitch_angle.unwrap_or(f64::NAN)]);
    }
    if layout.wheel_loads.is_some() {
        take(&loads.unwrap_or([f64::NAN; 4]));
    }
    if layout.attitude.is_some() {
        let e = model.attitude(x);
        take(&e.map_or([f64::NAN; 3], |e| [e.yaw, e.pitch, e.roll]));
    }
}

/// The recorded row of (t, x, u) with the outputs `o` and the normal loads `loads`.
pub(super) fn row<M: WheelLoads>(
    model: &M,
    t: f64,
    x: &M::State,
    u: &M::Input,
    o: &StandardOutputs,
    loads: Option<[f64; 4]>,
    layout: Layout,
) -> Vec<f64> {
    let mut r = Vec::with_capacity(layout.len);
    row_values(model, t, x, u, o, loads, layout, |v| r.extend_from_slice(v));
    debug_assert_eq!(r.len(), layout.len);
    r
}

/// Whether every value of the row [`row`] would record is finite, without building it.
pub(super) fn row_is_finite<M: WheelLoads>(
    model: &M,
    t: f64,
    x: &M::State,
    u: &M::Input,
    o: &StandardOutputs,
    loads: Option<[f64; 4]>,
    layout: Layout,
) -> bool {
    let mut finite = true;
    row_values(model, t, x, u, o, loads, layout, |v| finite &= v.iter().all(|v| v.is_finite()));
    finite
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vehicle;
    use crate::models::ModelKind;

    #[test]
    fn the_layout_points_at_the_columns_it_names() {
        let mut seen = (false, false, false);
        for vehicle in ["bmw-320i", "semi-trailer-truck"] {
            let vehicle = Vehicle::preset(vehicle).unwrap();
            for kind in ModelKind::ALL {
                let Ok(checked) = crate::with_model!(kind, &vehicle, |model| {
                    let (names, _) = columns(&model);
                    let l = Layout::of(&model);
                    assert_eq!(names.len(), l.len, "{kind:?}");
                    let derived = [
                        "cg_x",
                        "cg_y",
                        "heading",
                        "speed",
                        "yaw_rate_out",
                        "long_accel",
                        "lat_accel",
                        "steer_angle",
                        "slip_angle_cg",
                    ];
                    assert_eq!(names[l.derived..l.derived + 9], derived, "{kind:?}");
                    let at = |i: Option<usize>| i.map(|i| names[i].as_str());
                    assert_eq!(at(l.hitch), l.hitch.map(|_| "hitch_angle_out"), "{kind:?}");
                    assert_eq!(at(l.wheel_loads), l.wheel_loads.map(|_| "fz_fl"), "{kind:?}");
                    assert_eq!(at(l.attitude), l.attitude.map(|_| "euler_yaw"), "{kind:?}");
                    (l.hitch.is_some(), l.wheel_loads.is_some(), l.attitude.is_some())
                }) else {
                    continue;
                };
                seen = (seen.0 | checked.0, seen.1 | checked.1, seen.2 | checked.2);
            }
        }
        assert_eq!(seen, (true, true, true), "every optional channel was checked on some model");
    }
}
