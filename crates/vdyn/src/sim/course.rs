//! Reference paths and test courses: polylines, circles, and the ISO 3888 double lane changes
//! with their cones and cone-hit detection.
//!
//! # Conventions
//!
//! Earth axes as the CommonRoad models: x east, y north, headings counter-clockwise from x [rad].
//! Courses start at x = 0 and run towards +x; the ISO 3888 lane change moves to the **left**
//! (+y). Lane boundaries are given as polylines; cones stand on them.
//!
//! # ISO 3888 courses (built from the vehicle width W)
//!
//! | section | ISO 3888-1 (double lane change) | ISO 3888-2 (obstacle avoidance) |
//! |---|---|---|
//! | 1 entry lane | 15 m long, 1.1 W + 0.25 m wide | 12 m long, 1.1 W + 0.25 m wide |
//! | 2 lane change | 30 m | 13.5 m |
//! | 3 side lane | 25 m long, 1.2 W + 0.25 m wide | 11 m long, W + 1 m wide |
//! | 4 lane change | 25 m | 12.5 m |
//! | 5 exit lane | 15 m long, 1.3 W + 0.25 m wide | 12 m long, 1.3 W + 0.25 m wide, at least 3 m |
//! | offset | 3.5 m between the right edges of lanes 1 and 3 | 1 m between the left edge of lane 1 and the right edge of lane 3 |
//!
//! The right edges of the entry and exit lanes are on the same line (y = 0). Cones stand on both
//! edges of the gated lanes 1, 3 and 5, at each end and at most `cone_spacing` apart between.

use serde::{Deserialize, Serialize};

/// A polyline path with cumulative arc length.
///
/// Serialized as `{"points": [[x, y], ...], "closed": bool}`; a closed path's points end with its
/// first point again. Deserializing checks the points as [`Path::new`] does and recomputes the arc
/// lengths.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PathData")]
pub struct Path {
    /// Vertices [m], earth axes.
    pub points: Vec<[f64; 2]>,
    /// Arc length at each vertex [m].
    #[serde(skip)]
    pub s: Vec<f64>,
    /// Whether the last point joins the first (a circle).
    pub closed: bool,
}

/// A path as written in a file: its vertices and whether it is closed.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PathData {
    points: Vec<[f64; 2]>,
    #[serde(default)]
    closed: bool,
}

impl TryFrom<PathData> for Path {
    type Error = String;

    fn try_from(data: PathData) -> Result<Self, String> {
        let mut points = data.points;
        // A serialized closed path repeats its first point at the end; `new` adds it again.
        if data.closed && points.len() > 2 && points.first() == points.last() {
            points.pop();
        }
        Path::new(points, data.closed)
    }
}

/// Where a point lies relative to a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Arc length of the nearest point [m].
    pub s: f64,
    /// Signed lateral distance, positive when the point lies left of the path [m].
    pub lateral: f64,
    /// Path heading at the nearest point [rad].
    pub heading: f64,
}

impl Path {
    /// A path through `points` (at least two, consecutive points distinct).
    pub fn new(points: Vec<[f64; 2]>, closed: bool) -> Result<Self, String> {
        if points.len() < 2 {
            return Err(format!("a path needs at least two points (got {})", points.len()));
        }
        let mut pts = points;
        if closed {
            let first = pts[0];
            pts.push(first);
        }
        let mut s = Vec::with_capacity(pts.len());
        s.push(0.0);
        for w in pts.windows(2) {
            let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            if d == 0.0 || !d.is_finite() {
                return Err(format!("path points {:?} and {:?} coincide or are not finite", w[0], w[1]));
            }
            s.push(s[s.len() - 1] + d);
        }
        Ok(Self { points: pts, s, closed })
    }

    /// A circle of `radius` [m] centred at `centre`, run counter-clockwise (left turn) when
    /// `left` is true, starting at the point straight `right` (or left) of the centre so that
    /// a vehicle at the origin heading +x enters it tangentially. `segments` chords.
    pub fn circle(radius: f64, left: bool, segments: usize) -> Result<Self, String> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(format!("circle radius {radius} m must be positive"));
        }
        let n = segments.max(16);
        let sign = if left { 1.0 } else { -1.0 };
        let centre = [0.0, sign * radius];
        let pts = (0..n)
            .map(|i| {
                let a = -sign * std::f64::consts::FRAC_PI_2
                    + sign * 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
            })
            .collect();
        Path::new(pts, true)
    }

    /// Total length [m].
    pub fn length(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// The point at arc length `s` (wrapped on closed paths, clamped on open ones; open paths
    /// are extended straight beyond their last point).
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let len = self.length();
        let s = if self.closed { s.rem_euclid(len) } else { s.max(0.0) };
        let n = self.points.len();
        if s >= len {
            let (a, b) = (self.points[n - 2], self.points[n - 1]);
            let d = self.s[n - 1] - self.s[n - 2];
            let k = (s - len) / d;
            return [b[0] + k * (b[0] - a[0]), b[1] + k * (b[1] - a[1])];
        }
        let i = self.s.partition_point(|&si| si <= s).saturating_sub(1).min(n - 2);
        let (a, b) = (self.points[i], self.points[i + 1]);
        let k = (s - self.s[i]) / (self.s[i + 1] - self.s[i]);
        [a[0] + k * (b[0] - a[0]), a[1] + k * (b[1] - a[1])]
    }

    /// The nearest point of the path to `p` (all segments).
    pub fn project(&self, p: [f64; 2]) -> Projection {
        self.project_range(p, 0, self.points.len() - 1).0
    }

    /// The nearest point of the path to `p`, searched within `window` metres of arc length around
    /// segment `hint` first (falling back to the whole path when the local answer is farther than
    /// the window); returns the segment index as the next hint.
    pub fn project_near(&self, p: [f64; 2], hint: usize, window: f64) -> (Projection, usize) {
        let n = self.points.len() - 1;
        let hint = hint.min(n - 1);
        // Segments within the window, assuming roughly even spacing.
        let m = ((window / (self.length() / n as f64)).ceil() as usize).min(n);
        let (mut best, mut best_i) = (None::<Projection>, hint);
        let mut best_d = f64::INFINITY;
        let lo = if self.closed { hint as isize - m as isize } else { hint.saturating_sub(m) as isize };
        let hi = if self.closed { hint as isize + m as isize } else { (hint + m).min(n - 1) as isize };
        for k in lo..=hi {
            let i = k.rem_euclid(n as isize) as usize;
            let (pr, _) = self.project_range(p, i, i + 1);
            if pr.lateral.abs() < best_d {
                best_d = pr.lateral.abs();
                best = Some(pr);
                best_i = i;
            }
        }
        match best {
            Some(pr) if best_d < 0.5 * window => (pr, best_i),
            _ => self.project_range(p, 0, n),
        }
    }

    fn project_range(&self, p: [f64; 2], lo: usize, hi: usize) -> (Projection, usize) {
        let mut best = (f64::INFINITY, 0.0, 0.0, 0.0, lo);
        for i in lo..hi {
            let (a, b) = (self.points[i], self.points[i + 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l2 = dx * dx + dy * dy;
            let k = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0);
            let (qx, qy) = (a[0] + k * dx, a[1] + k * dy);
            let d2 = (p[0] - qx).powi(2) + (p[1] - qy).powi(2);
            if d2 < best.0 {
                let cross = dx * (p[1] - a[1]) - dy * (p[0] - a[0]);
                best = (d2, self.s[i] + k * l2.sqrt(), if cross >= 0.0 { 1.0 } else { -1.0 }, 0.0, i);
            }
        }
        let i = best.4;
        best.2 *= best.0.sqrt();
        let (a, b) = (self.points[i], self.points[i + 1]);
        (Projection { s: best.1, lateral: best.2, heading: (b[1] - a[1]).atan2(b[0] - a[0]) }, i)
    }
}

/// A traffic cone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cone {
    /// Earth x [m].
    pub x: f64,
    /// Earth y [m].
    pub y: f64,
    /// Whether the vehicle body touched it during the run.
    #[serde(default)]
    pub hit: bool,
}

/// A course: the reference path for the driver, lane boundaries and cones.
///
/// Its JSON form (what `vdyn simulate --course-out` writes and the run file's `course` key holds)
/// is `{"name": .., "reference": {"points": [[x, y], ..], "closed": ..}, "boundaries": [[[x, y],
/// ..], ..], "cones": [{"x": .., "y": .., "hit": ..}, ..], "cone_radius": ..}` [m]; it reads back
/// into the same course (unknown keys are errors).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Course {
    /// Name (`iso3888-2`, `circle`, `polyline`).
    pub name: String,
    /// Reference path the driver follows.
    pub reference: Path,
    /// Lane boundary polylines (left and right edge of each gated lane) [m].
    #[serde(default)]
    pub boundaries: Vec<Vec<[f64; 2]>>,
    /// Cones.
    #[serde(default)]
    pub cones: Vec<Cone>,
    /// Cone base radius used for hit detection [m].
    #[serde(default)]
    pub cone_radius: f64,
}

/// Which ISO 3888 course.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Iso3888 {
    /// ISO 3888-1: double lane change (track test).
    Part1,
    /// ISO 3888-2: obstacle avoidance (severe lane change).
    Part2,
}

impl Iso3888 {
    /// The name a scenario's `[course] type` gives: `iso3888-1` or `iso3888-2`.
    pub fn name(self) -> &'static str {
        match self {
            Iso3888::Part1 => "iso3888-1",
            Iso3888::Part2 => "iso3888-2",
        }
    }
}

/// A name that is neither `iso3888-1` nor `iso3888-2`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not one of iso3888-1, iso3888-2")]
pub struct UnknownIso3888(pub String);

impl std::str::FromStr for Iso3888 {
    type Err = UnknownIso3888;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [Iso3888::Part1, Iso3888::Part2]
            .into_iter()
            .find(|p| p.name() == s.trim())
            .ok_or_else(|| UnknownIso3888(s.to_string()))
    }
}

impl std::fmt::Display for Iso3888 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How the reference line of an ISO 3888 course cuts the lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RacingLine {
    /// Clearance between the body's side and the lane edge on the side of the next lane [m].
    pub margin: f64,
    /// Where a transition starts before its lane-change section [m].
    pub before: f64,
    /// Where a transition ends inside the next lane [m].
    pub after: f64,
}

/// The default line: 0.25 m clearance, transitions from 1 m before each lane-change section to the
/// start of the next lane. With the pure-pursuit driver at a 0.5 s look-ahead it takes the `st`
/// `bmw-320i` through ISO 3888-2 at 60 km/h at 0.85 g without touching a cone; neighbouring
/// settings (clearance 0.2–0.3 m, start 0–1 m early, end 0–1 m late) do too (tuned by a sweep).
impl Default for RacingLine {
    fn default() -> Self {
        Self { margin: 0.25, before: 1.0, after: 0.0 }
    }
}

/// The CG's lateral position with the body's side `margin` inside a lane edge at `edge`, the
/// lane lying towards `dir` (+1 left of the edge, −1 right of it).
fn lane_side(edge: f64, dir: f64, half_width: f64, margin: f64) -> f64 {
    edge + dir * (half_width + margin)
}

/// A gated lane: x range and y range.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lane {
    x0: f64,
    x1: f64,
    y_right: f64,
    y_left: f64,
}

impl Course {
    /// A course with only a reference path.
    pub fn path_only(name: &str, reference: Path) -> Self {
        Self {
            name: name.to_string(),
            reference,
            boundaries: Vec::new(),
            cones: Vec::new(),
            cone_radius: 0.0,
        }
    }

    /// The ISO 3888 course for a vehicle of width `width` [m] (see the module table), with a
    /// reference path through the lanes and `run_out` metres of straight road after the exit.
    pub fn iso3888(part: Iso3888, width: f64, run_out: f64) -> Result<Self, String> {
        Self::iso3888_with(part, width, run_out, RacingLine::default())
    }

    /// As [`Course::iso3888`] with a chosen reference line.
    pub fn iso3888_with(part: Iso3888, width: f64, run_out: f64, line: RacingLine) -> Result<Self, String> {
        if !(width > 0.0 && width.is_finite()) {
            return Err(format!("vehicle width {width} m must be positive"));
        }
        let w = width;
        let (l1, l2, l3, l4, l5) = match part {
            Iso3888::Part1 => (15.0, 30.0, 25.0, 25.0, 15.0),
            Iso3888::Part2 => (12.0, 13.5, 11.0, 12.5, 12.0),
        };
        let w1 = 1.1 * w + 0.25;
        let (w3, y3_right) = match part {
            Iso3888::Part1 => (1.2 * w + 0.25, 3.5),
            Iso3888::Part2 => (w + 1.0, w1 + 1.0),
        };
        let w5 = match part {
            Iso3888::Part1 => 1.3 * w + 0.25,
            Iso3888::Part2 => (1.3 * w + 0.25).max(3.0),
        };
        let x2 = l1;
        let x3 = x2 + l2;
        let x4 = x3 + l3;
        let x5 = x4 + l4;
        let x6 = x5 + l5;
        let lanes = [
            Lane { x0: 0.0, x1: x2, y_right: 0.0, y_left: w1 },
            Lane { x0: x3, x1: x4, y_right: y3_right, y_left: y3_right + w3 },
            Lane { x0: x5, x1: x6, y_right: 0.0, y_left: w5 },
        ];
        let spacing = 3.0;
        let mut cones = Vec::new();
        let mut boundaries = Vec::new();
        for lane in &lanes {
            for y in [lane.y_right, lane.y_left] {
                boundaries.push(vec![[lane.x0, y], [lane.x1, y]]);
                let n = ((lane.x1 - lane.x0) / spacing).ceil() as usize;
                for i in 0..=n {
                    let x = lane.x0 + (lane.x1 - lane.x0) * i as f64 / n as f64;
                    cones.push(Cone { x, y, hit: false });
                }
            }
        }
        // Reference line: straight in each gated lane, on the side nearest the next lane
        // (`line.margin` from the body's edge to the lane edge), joined by half-cosine transitions
        // that start `line.before` metres before a lane-change section and end `line.after` metres
        // into the next lane, as a driver cuts the gates.
        let half = 0.5 * w;
        let y1 = (lane_side(lanes[0].y_left, -1.0, half, line.margin)).max(0.5 * w1);
        let y3 = (lane_side(lanes[1].y_right, 1.0, half, line.margin)).min(lanes[1].y_right + 0.5 * w3);
        let y5 = (lane_side(lanes[2].y_left, -1.0, half, line.margin)).max(0.5 * w5);
        let y_of = |x: f64| -> f64 {
            let blend = |x: f64, xa: f64, xb: f64, ya: f64, yb: f64| {
                let u = ((x - xa) / (xb - xa)).clamp(0.0, 1.0);
                ya + (yb - ya) * 0.5 * (1.0 - (std::f64::consts::PI * u).cos())
            };
            if x < 0.5 * (x3 + x4) {
                blend(x, x2 - line.before, x3 + line.after, y1, y3)
            } else {
                blend(x, x4 - line.before, x5 + line.after, y3, y5)
            }
        };
        let end = x6 + run_out.max(0.0);
        let n = (end / 0.25).ceil() as usize;
        let mut pts = vec![[-20.0, y1]];
        pts.extend((0..=n).map(|i| {
            let x = end * i as f64 / n as f64;
            [x, y_of(x)]
        }));
        let name = match part {
            Iso3888::Part1 => "iso3888-1",
            Iso3888::Part2 => "iso3888-2",
        };
        Ok(Self {
            name: name.to_string(),
            reference: Path::new(pts, false)?,
            boundaries,
            cones,
            cone_radius: 0.0,
        })
    }

    /// The start pose on the reference path: position and heading at arc length `s0`.
    pub fn start_pose(&self, x0: f64) -> ([f64; 2], f64) {
        let proj = self.reference.project([x0, self.reference.points[0][1]]);
        (self.reference.point_at(proj.s), proj.heading)
    }

    /// Marks the cones inside the vehicle's footprint: a rectangle `length` × `width` [m] whose
    /// centre lies `centre_ahead` metres ahead of the CG `(x, y)` along the heading `yaw`.
    /// Returns how many cones were newly hit.
    pub fn mark_hits(&mut self, x: f64, y: f64, yaw: f64, fp: Footprint) -> usize {
        let (c, s) = (yaw.cos(), yaw.sin());
        let mut new = 0;
        for cone in self.cones.iter_mut().filter(|c| !c.hit) {
            let (dx, dy) = (cone.x - x, cone.y - y);
            let along = c * dx + s * dy - fp.centre_ahead;
            let across = -s * dx + c * dy;
            if along.abs() <= 0.5 * fp.length + self.cone_radius
                && across.abs() <= 0.5 * fp.width + self.cone_radius
            {
                cone.hit = true;
                new += 1;
            }
        }
        new
    }

    /// Number of cones hit.
    pub fn cones_hit(&self) -> usize {
        self.cones.iter().filter(|c| c.hit).count()
    }
}

/// The vehicle's body rectangle for cone hits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Body length [m].
    pub length: f64,
    /// Body width [m].
    pub width: f64,
    /// Distance of the rectangle's centre ahead of the CG [m].
    pub centre_ahead: f64,
}

impl Footprint {
    /// From a vehicle's body: its centre lies half a length behind the front, which is
    /// `body.cg_to_front` ahead of the CG (or, when absent, the body is centred on the wheelbase).
    pub fn of(v: &crate::Vehicle) -> Self {
        let centre_ahead = match v.body.cg_to_front {
            Some(f) => f - 0.5 * v.body.length,
            None => 0.5 * (v.cg_to_front_axle - v.cg_to_rear_axle),
        };
        Self { length: v.body.length, width: v.body.width, centre_ahead }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso3888_parts_read_back_the_names_scenarios_give_them() {
        for (part, name) in [(Iso3888::Part1, "iso3888-1"), (Iso3888::Part2, "iso3888-2")] {
            assert_eq!((part.to_string(), name.parse()), (name.to_string(), Ok(part)));
        }
        assert_eq!("iso3888-3".parse::<Iso3888>(), Err(UnknownIso3888("iso3888-3".into())));
    }

    #[test]
    fn iso3888_2_dimensions_follow_the_standard_for_a_1_61_m_car() {
        let c = Course::iso3888(Iso3888::Part2, 1.61, 0.0).unwrap();
        // Entry lane 1.1 W + 0.25 = 2.021 m wide, side lane W + 1 = 2.61 m, exit 3 m (minimum).
        let widths: Vec<f64> = c.boundaries.chunks(2).map(|p| p[1][0][1] - p[0][0][1]).collect();
        assert!((widths[0] - 2.021).abs() < 1e-12);
        assert!((widths[1] - 2.61).abs() < 1e-12);
        assert!((widths[2] - 3.0).abs() < 1e-12);
        // Sections end at 12, 25.5, 36.5, 49, 61 m.
        let ends: Vec<f64> = c.boundaries.iter().step_by(2).map(|b| b[1][0]).collect();
        assert_eq!(ends, vec![12.0, 36.5, 61.0]);
        let starts: Vec<f64> = c.boundaries.iter().step_by(2).map(|b| b[0][0]).collect();
        assert_eq!(starts, vec![0.0, 25.5, 49.0]);
        // 1 m gap between the entry lane's left edge and the side lane's right edge.
        assert!((c.boundaries[2][0][1] - c.boundaries[1][0][1] - 1.0).abs() < 1e-12);
        // The reference line stays inside each gated lane with room for half the car.
        for b in c.boundaries.chunks(2) {
            let (x0, x1, yr, yl) = (b[0][0][0], b[0][1][0], b[0][0][1], b[1][0][1]);
            for p in c.reference.points.iter().filter(|p| p[0] >= x0 && p[0] <= x1) {
                assert!(p[1] - yr >= 0.5 && yl - p[1] >= 0.5, "{p:?} in lane {yr}..{yl}");
            }
        }
    }

    #[test]
    fn iso3888_1_offset_is_3_5_m() {
        let c = Course::iso3888(Iso3888::Part1, 1.8, 0.0).unwrap();
        assert!((c.boundaries[2][0][1] - 3.5).abs() < 1e-12);
        assert_eq!(c.boundaries[5][1][0], 110.0);
    }

    #[test]
    fn projection_gives_signed_lateral_distance() {
        let p = Path::new(vec![[0.0, 0.0], [10.0, 0.0]], false).unwrap();
        let left = p.project([3.0, 2.0]);
        assert!((left.s - 3.0).abs() < 1e-12 && (left.lateral - 2.0).abs() < 1e-12);
        assert!((p.project([3.0, -1.5]).lateral + 1.5).abs() < 1e-12);
        assert_eq!(p.point_at(12.0), [12.0, 0.0]);
    }

    #[test]
    fn circle_has_its_radius_and_wraps() {
        let c = Path::circle(40.0, true, 720).unwrap();
        for i in 0..100 {
            let q = c.point_at(i as f64 * 7.3);
            let r = (q[0].powi(2) + (q[1] - 40.0).powi(2)).sqrt();
            assert!((r - 40.0).abs() < 0.01);
        }
        assert!((c.length() - 2.0 * std::f64::consts::PI * 40.0).abs() < 0.05);
        // Starts at the origin heading +x.
        assert!(c.points[0][0].abs() < 1e-9 && c.points[0][1].abs() < 1e-9);
        assert!(c.project([0.0, 0.0]).heading.abs() < 0.01);
    }

    #[test]
    fn json_reads_back_into_the_same_course() {
        // An open course with a cone hit, and a closed circle: the repeated closing point is not
        // doubled, and the arc lengths are recomputed.
        let mut lane_change = Course::iso3888(Iso3888::Part2, 1.61, 10.0).unwrap();
        lane_change.cones[3].hit = true;
        let circle = Course::path_only("circle", Path::circle(40.0, true, 64).unwrap());
        for course in [lane_change, circle] {
            let text = serde_json::to_string(&course).unwrap();
            let back: Course = serde_json::from_str(&text).unwrap();
            assert_eq!(back, course, "{}", course.name);
        }
        let e = serde_json::from_str::<Course>(r#"{"name": "x", "reference": {"points": [[0, 0]]}}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least two points"), "{e}");
        let e = serde_json::from_str::<Course>(
            r#"{"name": "x", "reference": {"points": [[0, 0], [1, 0]]}, "cones": [], "colour": 1}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("colour"), "{e}");
    }

    #[test]
    fn cone_hits_use_the_rotated_footprint() {
        let mut c = Course::iso3888(Iso3888::Part2, 1.61, 0.0).unwrap();
        let fp = Footprint { length: 4.5, width: 1.6, centre_ahead: 0.0 };
        // On the entry centreline nothing is touched; shifted onto the right edge, cones are.
        assert_eq!(c.mark_hits(6.0, 1.0105, 0.0, fp), 0);
        assert!(c.mark_hits(6.0, 0.3, 0.0, fp) > 0);
        // Rotated 90°, the car's length spans the lane: it touches both edges.
        let mut c = Course::iso3888(Iso3888::Part2, 1.61, 0.0).unwrap();
        assert!(c.mark_hits(6.0, 1.0, std::f64::consts::FRAC_PI_2, fp) >= 2);
    }
}
