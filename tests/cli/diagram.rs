//! `--diagram`: the figures to scale of `wheel`, `friction`, `kinematics`, `steering`, `loads`
//! and `limits`.
//!
//! Each test writes a diagram as SVG, reads its own geometry back (arrow shafts, dimension lines,
//! markers, the scale bars and the labels) and checks it against closed forms computed here:
//! arrow length ÷ force scale = the force, dimension line ÷ length scale = the dimension, the
//! instant centre where −v_y/r, v_x/r puts it, the turn centre R from the centreline.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::util::{fails_with, scratch, text};
use std::path::Path;

/// One part of a diagram: its class, symbol, first line (x1, y1, x2, y2), circles' centres and
/// the text of its labels.
#[derive(Debug, Clone)]
struct Part {
    class: String,
    symbol: String,
    /// The panel of a figure of several (`data-panel`), empty for the figure's own parts.
    panel: String,
    line: Option<[f64; 4]>,
    centre: Option<[f64; 2]>,
    /// The first circle's radius.
    radius: Option<f64>,
    texts: Vec<String>,
}

impl Part {
    fn length(&self) -> f64 {
        let l = self.line.expect("a line");
        (l[2] - l[0]).hypot(l[3] - l[1])
    }
    /// The shaft's direction from the tail to the tip, as a page angle [deg] (y down).
    fn direction_deg(&self) -> f64 {
        let l = self.line.expect("a line");
        (l[3] - l[1]).atan2(l[2] - l[0]).to_degrees()
    }
    fn label(&self) -> &str {
        self.texts.first().map_or("", String::as_str)
    }
}

fn parts(svg: &str) -> Vec<Part> {
    let doc = roxmltree::Document::parse(svg).expect("the diagram is well-formed SVG");
    let num = |n: &roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class").is_some())
        .map(|g| {
            let line = g
                .children()
                .find(|c| c.has_tag_name("line"))
                .map(|l| [num(&l, "x1"), num(&l, "y1"), num(&l, "x2"), num(&l, "y2")]);
            let circle = g.children().find(|c| c.has_tag_name("circle"));
            let centre = circle.map(|c| [num(&c, "cx"), num(&c, "cy")]);
            let radius = circle.map(|c| num(&c, "r"));
            let texts = g
                .children()
                .filter(|c| c.has_tag_name("text"))
                .map(|t| t.text().unwrap_or("").to_string())
                .collect();
            Part {
                class: g.attribute("class").unwrap().to_string(),
                symbol: g.attribute("data-symbol").unwrap_or("").to_string(),
                panel: g.attribute("data-panel").unwrap_or("").to_string(),
                line,
                centre,
                radius,
                texts,
            }
        })
        .collect()
}

/// The parts of panel `key` with the figure's own (its scale bars and notes).
fn panel(ps: &[Part], key: &str) -> Vec<Part> {
    let out: Vec<Part> = ps.iter().filter(|p| p.panel == key || p.panel.is_empty()).cloned().collect();
    assert!(out.iter().any(|p| p.panel == key), "no panel `{key}` in the diagram");
    out
}

fn part<'a>(ps: &'a [Part], class: &str, symbol: &str) -> &'a Part {
    ps.iter()
        .find(|p| p.class == class && p.symbol == symbol)
        .unwrap_or_else(|| panic!("no {class} `{symbol}` in the diagram: {ps:?}"))
}

/// The number in a label: after the first `= ` a number follows (`F = μ·W = 5 kN`: 5 kN), else at
/// its start; `kN` is 1000 N.
fn value(label: &str) -> f64 {
    let number = |r: &str| r.starts_with(|c: char| c.is_ascii_digit() || c == '-');
    let rest = label.match_indices("= ").map(|(i, _)| &label[i + 2..]).find(|r| number(r)).unwrap_or(label);
    let end = rest.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-')).unwrap_or(rest.len());
    let x: f64 = rest[..end].parse().unwrap_or_else(|_| panic!("no number in `{label}`"));
    if rest[end..].trim_start().starts_with("kN") { 1000.0 * x } else { x }
}

/// px per unit of the scale bar `symbol`.
fn scale(ps: &[Part], symbol: &str) -> f64 {
    let bar = part(ps, "scale", symbol);
    bar.length() / value(bar.label())
}

/// Writes the diagram of `args` to `name` in a scratch directory and returns the SVG.
fn draw(name: &str, args: &[&str]) -> String {
    // One directory per figure: the tests run in parallel, and `scratch` empties its directory.
    let dir = scratch(&format!("diagram-{name}"));
    let path = dir.join(name);
    let mut all: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    all.push("--diagram".into());
    all.push(path.to_string_lossy().into_owned());
    text(&all);
    std::fs::read_to_string(&path).unwrap()
}

/// |a − b| within `tol` relative (or absolute below 1).
fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * b.abs().max(1.0), "{what}: drawn {a}, expected {b}");
}

/// A force arrow's length ÷ the force scale and its label both give `expected` [N].
fn force_is(ps: &[Part], symbol: &str, expected: f64) {
    let f = part(ps, "force", symbol);
    let per_n = scale(ps, "force");
    // Coordinates are written to 0.01 px: well inside 0.5 % for arrows of tens of px, and within
    // 0.02 px for the shortest.
    let drawn = f.length() / per_n;
    if (drawn - expected.abs()).abs() > 0.02 / per_n {
        close(drawn, expected.abs(), 5e-3, &format!("{symbol} arrow"));
    }
    close(value(f.label()), expected.abs(), 5e-4, &format!("{symbol} label `{}`", f.label()));
}

#[test]
fn wheel_pulled_at_the_rim_is_drawn_to_scale() {
    // Lecture: a disk pulled at the top of the rim on level ground, F = +P/3 forward, N = W.
    let (m, g, p, r) = (10.0, 9.81, 30.0, 0.3);
    let svg = draw(
        "wheel.svg",
        &["wheel", "--mass", "10kg", "--radius", "0.3m", "--force", "30N", "--force-height", "0.6m"],
    );
    let ps = parts(&svg);
    force_is(&ps, "W", m * g);
    force_is(&ps, "N", m * g);
    force_is(&ps, "F", p / 3.0);
    force_is(&ps, "P", p);
    // W straight down; N up; F and P forward (+x, to the right on level ground).
    close(part(&ps, "force", "W").direction_deg(), 90.0, 1e-3, "W points down");
    close(part(&ps, "force", "N").direction_deg(), -90.0, 1e-3, "N points up");
    close(part(&ps, "force", "F").direction_deg(), 0.0, 1e-3, "F forward");
    close(part(&ps, "force", "P").direction_deg(), 0.0, 1e-3, "P forward");
    // The pull acts at the top of the rim: 2r above the contact, where N's tip is.
    let (pl, nl) = (part(&ps, "force", "P").line.unwrap(), part(&ps, "force", "N").line.unwrap());
    let per_m = scale(&ps, "length");
    close((nl[3] - pl[1]) / per_m, 2.0 * r, 1e-3, "height of the pull");
    for (sym, len) in [("r", r), ("H", 2.0 * r)] {
        let d = part(&ps, "dimension", sym);
        close(d.length() / per_m, len, 1e-3, &format!("dimension {sym}"));
        close(value(d.label()), len, 1e-9, &format!("label of {sym}"));
    }
    assert!(!ps.iter().any(|p| p.class == "slip"), "a rolling wheel has no slip arrow");
}

#[test]
fn wheel_sliding_down_an_incline_has_kinetic_friction_and_a_slip_arrow() {
    // tan 45° = 1 > 3 μs = 0.6: the disk slides; F = μk N up the slope, N = m g cos α.
    let (w, a, mu) = (10.0 * 9.81, 45f64.to_radians(), 0.2);
    let svg = draw(
        "wheel-slides.svg",
        &["wheel", "--mass", "10kg", "--radius", "0.3m", "--incline", "45deg", "--mu-s", "0.2"],
    );
    let ps = parts(&svg);
    force_is(&ps, "W", w);
    force_is(&ps, "N", w * a.cos());
    force_is(&ps, "F", mu * w * a.cos());
    // The slope falls to the right at α: N is along the normal, F up the slope (page angle 180° + α).
    close(part(&ps, "force", "N").direction_deg(), -45.0, 1e-3, "N along the normal");
    close(part(&ps, "force", "F").direction_deg(), -135.0, 1e-3, "F up the slope");
    let slip = part(&ps, "slip", "slip");
    assert!(slip.label().contains("x > Rθ"), "{}", slip.label());
    // The slip of the contact is down the slope, against the friction.
    close(slip.direction_deg(), 45.0, 1e-3, "slip down the slope");
    assert_eq!(value(part(&ps, "angle", "alpha").label()), 45.0);
}

#[test]
fn friction_block_on_an_incline_is_drawn_to_scale() {
    // N = W cos θ − P sin φ, T = P cos φ − W sin θ < μs N: static, F = −T.
    let (w, p, phi, th) = (100.0, 40.0, 30f64.to_radians(), 10f64.to_radians());
    let svg = draw(
        "block.svg",
        &[
            "friction",
            "--weight",
            "100N",
            "--pull",
            "40N",
            "--pull-angle",
            "30deg",
            "--incline",
            "10deg",
            "--mu-s",
            "0.4",
        ],
    );
    let ps = parts(&svg);
    let n = w * th.cos() - p * phi.sin();
    let t = p * phi.cos() - w * th.sin();
    force_is(&ps, "W", w);
    force_is(&ps, "N", n);
    force_is(&ps, "F", t);
    force_is(&ps, "P", p);
    // The pull at φ + θ above the horizontal (up the page is a negative page angle).
    close(part(&ps, "force", "P").direction_deg(), -40.0, 1e-3, "pull direction");
    // Friction down the slope (the drive is up it): page angle 180° − θ.
    close(part(&ps, "force", "F").direction_deg(), 170.0, 1e-3, "friction direction");
    assert_eq!(value(part(&ps, "angle", "theta").label()), 10.0);
    assert_eq!(value(part(&ps, "angle", "phi").label()), 30.0);
}

#[test]
fn a_block_the_pull_lifts_has_no_contact_forces() {
    // 300 N at 40° lifts a 100 N block: 300 sin 40° > 100.
    let svg = draw(
        "lifted.svg",
        &["friction", "--weight", "100N", "--pull", "300N", "--pull-angle", "40deg", "--mu-s", "0.4"],
    );
    let ps = parts(&svg);
    assert!(!ps.iter().any(|p| p.class == "force" && (p.symbol == "N" || p.symbol == "F")), "{ps:?}");
    assert!(part(&ps, "marker", "lift-off").label().contains("lifts off"));
    force_is(&ps, "P", 300.0);
    force_is(&ps, "W", 100.0);
}

/// The bmw-320i's CG to front and rear axle and front track [m], as `kinematics` reads them.
fn bmw() -> (f64, f64, f64) {
    let j = crate::util::json(&["kinematics", "--vehicle", "bmw-320i", "--velocity", "1,0", "--json"]);
    let f = |k: &str| j[k].as_f64().unwrap();
    (f("cg_to_front_axle_m"), f("cg_to_rear_axle_m"), f("track_front_m"))
}

#[test]
fn kinematics_rolling_turn_puts_every_axle_line_through_the_instant_centre() {
    // A turn about a centre R = 10 m right of the rear axle (SAE): r = 0.5 rad/s, v_x = r R,
    // v_y = b r, and each front wheel steered at atan(L / (R ∓ t/2)) rolls without side slip.
    let (a, b, tf) = bmw();
    let (r, big_r, l) = (0.5, 10.0, a + b);
    let (vx, vy) = (r * big_r, b * r);
    let left = (l / (big_r + tf / 2.0)).atan();
    let right = (l / (big_r - tf / 2.0)).atan();
    let svg = draw(
        "kin.svg",
        &[
            "kinematics",
            "--vehicle",
            "bmw-320i",
            "--velocity",
            &format!("{vx},{vy}"),
            "--yaw-rate",
            &format!("{r}"),
            "--steer",
            &format!("{left}rad,{right}rad"),
        ],
    );
    let ps = parts(&svg);
    let per_m = scale(&ps, "length");
    let per_mps = scale(&ps, "velocity");
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    let ic = part(&ps, "marker", "instant-centre").centre.unwrap();
    // SAE: x to the right, y down the page. The instant centre at (−v_y/r, v_x/r) = (−b, R).
    close((ic[0] - cg[0]) / per_m, -b, 2e-3, "instant centre x");
    close((ic[1] - cg[1]) / per_m, big_r, 2e-3, "instant centre y");
    for name in ["front_left", "front_right", "rear_left", "rear_right"] {
        let axle = part(&ps, "axle-line", name).line.unwrap();
        // The instant centre lies on the wheel's axle line.
        let (dx, dy) = (axle[2] - axle[0], axle[3] - axle[1]);
        let off = ((ic[0] - axle[0]) * dy - (ic[1] - axle[1]) * dx).abs() / dx.hypot(dy);
        assert!(off < 0.5, "{name}: the instant centre is {off} px off the axle line");
        // Its speed is r × its distance from the instant centre.
        let vel = part(&ps, "velocity", name);
        let l = vel.line.unwrap();
        let dist = ((l[0] - ic[0]) / per_m).hypot((l[1] - ic[1]) / per_m);
        close(vel.length() / per_mps, r * dist, 5e-3, &format!("{name} speed"));
        close(value(vel.label()), r * dist, 2e-3, &format!("{name} label `{}`", vel.label()));
        assert!(vel.label().ends_with("α = 0°"), "{name} rolls without slip: {}", vel.label());
        // Perpendicular to the radius from the instant centre.
        let dot = (l[2] - l[0]) * (l[0] - ic[0]) + (l[3] - l[1]) * (l[1] - ic[1]);
        assert!(dot.abs() / (vel.length() * dist * per_m) < 2e-3, "{name} not perpendicular to its radius");
    }
    assert!(svg.contains("Every wheel rolls without side slip"));
}

#[test]
fn kinematics_with_side_slip_says_the_axle_lines_do_not_meet() {
    let svg = draw(
        "kin-slip.svg",
        &[
            "kinematics",
            "--vehicle",
            "bmw-320i",
            "--velocity",
            "5,0.6",
            "--yaw-rate",
            "0.4",
            "--steer",
            "18deg",
        ],
    );
    let ps = parts(&svg);
    assert!(svg.contains("do not meet in one point: side slip"), "{svg}");
    // The body's instant centre is still drawn, at (−v_y/r, v_x/r) = (−1.5, 12.5) m.
    let per_m = scale(&ps, "length");
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    let ic = part(&ps, "marker", "instant-centre").centre.unwrap();
    close((ic[0] - cg[0]) / per_m, -1.5, 2e-3, "instant centre x");
    close((ic[1] - cg[1]) / per_m, 12.5, 2e-3, "instant centre y");
    // ISO draws y up the page: the same motion in ISO axes mirrors the drawing.
    let iso = draw(
        "kin-iso.svg",
        &[
            "kinematics",
            "--vehicle",
            "bmw-320i",
            "--velocity",
            "5,-0.6",
            "--yaw-rate=-0.4",
            "--steer=-18deg",
            "--convention",
            "iso",
        ],
    );
    let ps = parts(&iso);
    let per_m = scale(&ps, "length");
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    let ic = part(&ps, "marker", "instant-centre").centre.unwrap();
    close((ic[1] - cg[1]) / per_m, 12.5, 2e-3, "ISO: the same centre, down the page");
}

#[test]
fn kinematics_trailer_is_drawn_on_its_hitch() {
    let svg = draw(
        "kin-trailer.svg",
        &[
            "kinematics",
            "--vehicle",
            "bmw-320i",
            "--velocity",
            "15,0",
            "--yaw-rate",
            "0.1",
            "--steer",
            "3deg",
            "--trailer-length",
            "8m",
            "--hitch-behind-cg",
            "2m",
            "--trailer-track",
            "2m",
            "--hitch-angle",
            "10deg",
        ],
    );
    let ps = parts(&svg);
    let per_m = scale(&ps, "length");
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    let hitch = part(&ps, "marker", "hitch").centre.unwrap();
    close((hitch[0] - cg[0]) / per_m, -2.0, 2e-3, "hitch behind the CG");
    // The trailer wheels' centres: 8 m behind the hitch along the trailer, turned 10° clockwise.
    let g = 10f64.to_radians();
    for (name, side) in [("trailer_left", -1.0), ("trailer_right", 1.0)] {
        let l = part(&ps, "velocity", name).line.unwrap();
        let (x, y) = (-8.0 * g.cos() - side * 1.0 * g.sin(), -8.0 * g.sin() + side * 1.0 * g.cos());
        close((l[0] - hitch[0]) / per_m, x, 3e-3, &format!("{name} x"));
        close((l[1] - hitch[1]) / per_m, y, 3e-3, &format!("{name} y"));
    }
}

#[test]
fn steering_draws_the_turn_centre_the_angles_and_the_off_tracking() {
    let (l, t, r, lt) = (2.7, 1.5, 12.0, 8.0);
    let svg = draw(
        "steer.svg",
        &["steering", "--wheelbase", "2.7m", "--track", "1.5m", "--radius", "12m", "--trailer-length", "8m"],
    );
    let ps = parts(&svg);
    let per_m = scale(&ps, "length");
    let dim = part(&ps, "dimension", "R");
    close(dim.length() / per_m, r, 1e-3, "R");
    close(value(dim.label()), r, 1e-9, "R label");
    // Ackermann: δ_i = atan(L/(R − t/2)), δ_o = atan(L/(R + t/2)).
    close(value(part(&ps, "angle", "δ_i").label()), (l / (r - t / 2.0)).atan().to_degrees(), 5e-4, "δ_i");
    close(value(part(&ps, "angle", "δ_o").label()), (l / (r + t / 2.0)).atan().to_degrees(), 5e-4, "δ_o");
    // Each ray from the turn centre to a front wheel is its path radius √(L² + (R ∓ t/2)²).
    let c = part(&ps, "marker", "turn-centre").centre.unwrap();
    for (name, y) in [("front_left", r + t / 2.0), ("front_right", r - t / 2.0), ("rear_left", r + t / 2.0)] {
        let ray = part(&ps, "ray", name);
        let x = if name.starts_with("front") { l } else { 0.0 };
        close(ray.length() / per_m, x.hypot(y), 1e-3, &format!("{name} path radius"));
        let line = ray.line.unwrap();
        assert!((line[0] - c[0]).hypot(line[1] - c[1]) < 0.02, "{name}: the ray starts at the turn centre");
    }
    // Hitch on the rear axle: the trailer axle runs at √(R² − l_t²); off-tracking R − that.
    let off = part(&ps, "dimension", "off-tracking");
    let expected = r - (r * r - lt * lt).sqrt();
    close(off.length() / per_m, expected, 2e-3, "off-tracking");
    close(value(off.label()), expected, 5e-4, "off-tracking label");
}

#[test]
fn diagrams_as_png_decode_and_have_ink() {
    let dir = scratch("diagram-png");
    for (name, args) in [
        ("wheel.png", vec!["wheel", "--mass", "10kg", "--radius", "0.3m", "--force", "30N", "--torque", "2"]),
        (
            "block.png",
            vec!["friction", "--weight", "100N", "--pull", "50N", "--mu-s", "0.4", "--mu-k", "0.3"],
        ),
        ("kin.png", vec!["kinematics", "--vehicle", "bmw-320i", "--velocity", "20,0.5", "--yaw-rate", "0.2"]),
        ("limits.png", limits_args("0.8", &["--grade=-5deg"])),
        (
            "wheels.png",
            vec![
                "loads",
                "--weight",
                "3000N",
                "--wheel",
                "1,-0.05",
                "--wheel=-0.8,0.55",
                "--wheel=-0.8,-0.65",
            ],
        ),
        (
            "steer.PNG",
            vec![
                "steering",
                "--wheelbase",
                "2.7m",
                "--track",
                "1.5m",
                "--radius=-9m",
                "--rear-steer-ratio",
                "-0.3",
            ],
        ),
    ] {
        let path = dir.join(name);
        let mut all: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        all.extend(["--diagram".to_string(), path.to_string_lossy().into_owned()]);
        text(&all);
        let (w, h, dark) = png_ink(&path);
        assert!(w > 300 && h > 200, "{name}: {w}x{h}");
        assert!(dark > (w * h) as usize / 400, "{name}: only {dark} dark pixels");
    }
}

/// Width, height and the number of dark pixels of a PNG.
pub fn png_ink(path: &Path) -> (u32, u32, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let dark = buf[..info.buffer_size()]
        .chunks(channels)
        .filter(|p| p.iter().take(3).map(|&c| u32::from(c)).sum::<u32>() < 300)
        .count();
    (info.width, info.height, dark)
}

#[test]
fn bad_diagram_paths_are_one_line_errors() {
    let base = ["wheel", "--mass", "10kg", "--radius", "0.3m", "--diagram"];
    let with = |p: &str| {
        base.iter().map(|s| s.to_string()).chain(std::iter::once(p.to_string())).collect::<Vec<_>>()
    };
    fails_with(&with("figure.pdf"), &["--diagram", "figure.pdf", ".svg or .png"]);
    // The same for the new figures: all limits, and the wheel loads from above.
    fails_with(
        &limits_args("0.9", &["--diagram", "limits.jpg"]),
        &["--diagram", "limits.jpg", ".svg or .png"],
    );
    fails_with(
        &[
            "loads",
            "--weight",
            "3000N",
            "--wheel",
            "1,0",
            "--wheel=-1,0.5",
            "--wheel=-1,-0.5",
            "--diagram",
            "w",
        ],
        &["--diagram", "`w`", ".svg or .png"],
    );
    fails_with(&with("no-such-dir/figure.svg"), &["--diagram", "no-such-dir"]);
    let dir = scratch("diagram-bad");
    let target = dir.join("a-directory.svg");
    std::fs::create_dir_all(&target).unwrap();
    fails_with(&with(&target.to_string_lossy()), &["--diagram", "a-directory.svg"]);
}

/// The diagram of every command that draws one, as `(file name, arguments)`.
fn every_diagram() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        (
            "wheel.svg",
            vec![
                "wheel",
                "--mass",
                "10kg",
                "--radius",
                "0.3m",
                "--incline",
                "20deg",
                "--force",
                "30N",
                "--torque",
                "2",
            ],
        ),
        (
            "friction.svg",
            vec![
                "friction",
                "--weight",
                "100N",
                "--pull",
                "80N",
                "--pull-angle",
                "20deg",
                "--incline",
                "10deg",
                "--mu-s",
                "0.4",
            ],
        ),
        (
            "kinematics.svg",
            vec![
                "kinematics",
                "--vehicle",
                "bmw-320i",
                "--velocity",
                "5,0.6",
                "--yaw-rate",
                "0.4",
                "--steer",
                "18deg",
            ],
        ),
        (
            "steering.svg",
            vec![
                "steering",
                "--wheelbase",
                "2.7m",
                "--track",
                "1.5m",
                "--radius",
                "12m",
                "--trailer-length",
                "8m",
            ],
        ),
        (
            "loads.svg",
            vec![
                "loads",
                "--mass",
                "1500kg",
                "--wheelbase",
                "2.7m",
                "--cg-to-front",
                "1.2m",
                "--cg-height",
                "0.55m",
                "--grade",
                "8%",
                "--ax",
                "0.3g",
            ],
        ),
        (
            "wheels.svg",
            vec![
                "loads",
                "--mass",
                "1000kg",
                "--cg-height",
                "0.5m",
                "--ay",
                "0.5g",
                "--wheel",
                "1,-0.05",
                "--wheel=-0.8,0.55",
                "--wheel=-0.8,-0.65",
            ],
        ),
        (
            "limits.svg",
            limits_args(
                "0.9",
                &[
                    "--grade",
                    "6%",
                    "--drag",
                    "800N",
                    "--drag-height",
                    "0.6m",
                    "--rolling-resistance",
                    "0.015",
                ],
            ),
        ),
    ]
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_renders_every_diagram() {
    use std::process::Stdio;
    use std::time::Duration;
    use wait_timeout::ChildExt;
    let browser = crate::browser::browser();
    let dir = scratch("diagram-browser");
    for (name, args) in every_diagram() {
        let svg_path = dir.join(name);
        let mut all: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        all.extend(["--diagram".to_string(), svg_path.to_string_lossy().into_owned()]);
        text(&all);
        let shot = dir.join(format!("{name}.png"));
        let mut child = std::process::Command::new(&browser)
            .args(["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-sync"])
            .args(["--disable-background-networking", "--disable-component-update", "--hide-scrollbars"])
            .arg("--window-size=1200,1000")
            .arg(format!("--user-data-dir={}", dir.join(format!("profile-{name}")).display()))
            .arg(format!("--screenshot={}", shot.display()))
            .arg(format!("file://{}", svg_path.display()))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromium starts");
        match child.wait_timeout(Duration::from_secs(60)).unwrap() {
            Some(status) => assert!(status.success(), "chromium exited with {status} on {name}"),
            None => {
                let _ = child.kill();
                let _ = child.wait();
                panic!("chromium did not finish within 60 s on {name}");
            }
        }
        let _ = std::fs::remove_dir_all(dir.join(format!("profile-{name}")));
        // Not blank: the outlines, arrows and labels leave dark ink.
        let (w, h, dark) = png_ink(&shot);
        assert!(dark > (w * h) as usize / 500, "{name}: the browser drew only {dark} dark pixels of {w}x{h}");
    }
}

#[test]
fn loads_free_body_diagram_is_gillespie_2_3_and_2_4_to_scale() {
    // Level ground, a_x = 0.3 g, drag D_A at h_a and a trailer's pull R_hx at h_h, its weight
    // R_hz d_h behind the rear axle (Gillespie eqs. 2-3, 2-4).
    let (m, g, l, b, h) = (1500.0, 9.81, 2.7, 1.2, 0.55);
    let c = l - b;
    let (ax, da, ha, rx, rz, hh, dh) = (0.3 * g, 800.0, 0.6, 2000.0, 500.0, 0.5, 1.0);
    let w = m * g;
    let wf = (w * c - rx * hh - rz * dh - m * ax * h - da * ha) / l;
    let wr = (w * b + rx * hh + rz * (dh + l) + m * ax * h + da * ha) / l;
    let svg = draw(
        "loads.svg",
        &[
            "loads",
            "--mass",
            "1500kg",
            "--wheelbase",
            "2.7m",
            "--cg-to-front",
            "1.2m",
            "--cg-height",
            "0.55m",
            "--ax",
            "0.3g",
            "--drag",
            "800N",
            "--drag-height",
            "0.6m",
            "--hitch-x",
            "2000N",
            "--hitch-z",
            "500N",
            "--hitch-height",
            "0.5m",
            "--hitch-behind-rear",
            "1m",
        ],
    );
    let ps = parts(&svg);
    force_is(&ps, "W", w);
    force_is(&ps, "W_f", wf);
    force_is(&ps, "W_r", wr);
    force_is(&ps, "Ma", m * ax);
    force_is(&ps, "D_A", da);
    force_is(&ps, "R_hx", rx);
    force_is(&ps, "R_hz", rz);
    // ΣFx: the ground's total force drives the acceleration against drag and the pull.
    force_is(&ps, "F_x", m * ax + da + rx);
    // The weight comes straight down with its head at the CG.
    let wl = part(&ps, "force", "W").line.unwrap();
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    close(part(&ps, "force", "W").direction_deg(), 90.0, 1e-3, "W points down");
    assert!((wl[2] - cg[0]).hypot(wl[3] - cg[1]) < 0.02, "W's head at the CG");
    close(part(&ps, "force", "F_x").direction_deg(), 0.0, 1e-3, "F_x forward");
    close(part(&ps, "force", "D_A").direction_deg(), 180.0, 1e-3, "drag rearward");
    close(part(&ps, "force", "Ma").direction_deg(), 180.0, 1e-3, "inertia against a_x");
    let per_m = scale(&ps, "length");
    for (sym, len) in [("b", b), ("c", c), ("L", l), ("h", h), ("h_a", ha), ("h_h", hh), ("d_h", dh)] {
        let d = part(&ps, "dimension", sym);
        close(d.length() / per_m, len, 2e-3, &format!("dimension {sym}"));
        close(value(d.label()), len, 1e-9, &format!("label of {sym}"));
    }
    // The drag acts h_a above the ground at the front; W_f and W_r stand at the contacts, L apart.
    let (fl, rl) = (part(&ps, "force", "W_f").line.unwrap(), part(&ps, "force", "W_r").line.unwrap());
    close((fl[2] - rl[2]) / per_m, l, 2e-3, "contacts L apart");
    let dl = part(&ps, "force", "D_A").line.unwrap();
    close((fl[3] - dl[3]) / per_m, ha, 2e-3, "drag height");
}

#[test]
fn loads_that_pitch_over_draw_the_axle_off_the_ground_without_loads() {
    // Braking beyond g b/h = 2.18 g lifts the rear axle: 2.5 g.
    let svg = draw(
        "pitch.svg",
        &[
            "loads",
            "--mass",
            "1500kg",
            "--wheelbase",
            "2.7m",
            "--cg-to-front",
            "1.2m",
            "--cg-height",
            "0.55m",
            "--ax=-2.5g",
        ],
    );
    let ps = parts(&svg);
    assert!(!ps.iter().any(|p| p.class == "force" && (p.symbol == "W_f" || p.symbol == "W_r")), "{ps:?}");
    assert!(part(&ps, "marker", "lift-off-rear").label().contains("rear lifts off"));
    // The lift-off begins at a_x = −g b/h.
    let want = format!("a_x = {} g", vdyn_num(-1.2 / 0.55));
    assert!(svg.contains(&want), "`{want}` not in the notes");
}

/// Four significant figures, as the figures print numbers.
fn vdyn_num(x: f64) -> String {
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

/// The arguments of a `limits` run of the 1500 kg car (L = 2.7 m, b = 1.2 m, h = 0.55 m) on μ,
/// followed by `extra`.
fn limits_args<'a>(mu: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "limits",
        "--mass",
        "1500kg",
        "--wheelbase",
        "2.7m",
        "--cg-to-front",
        "1.2m",
        "--cg-height",
        "0.55m",
        "--mu",
        mu,
    ];
    a.extend_from_slice(extra);
    a
}

#[test]
fn limits_diagram_draws_every_limit_to_one_scale_as_the_closed_forms() {
    // Level, no external loads (Gillespie §2): each panel's axle loads, the friction μ W on the
    // driven or braked axles only, and the inertia force M a at the limit.
    let (m, g, l, b, h, mu) = (1500.0, 9.81, 2.7, 1.2, 0.55, 0.9);
    let c = l - b;
    let w = m * g;
    let svg = draw("limits.svg", &limits_args("0.9", &[]));
    let ps = parts(&svg);
    // (panel, a/g + forward, W_f, W_r, ground force at the front, at the rear [+ forward])
    let rwd = mu * b / (l - mu * h);
    let fwd = mu * c / (l + mu * h);
    let fb = mu * c / (l - mu * h);
    let rb = mu * b / (l + mu * h);
    let wf = |a_g: f64| w * (c - a_g * h) / l;
    let cases = [
        ("max_accel_rwd", rwd, wf(rwd), w * b / (l - mu * h), 0.0, mu * w * b / (l - mu * h)),
        ("max_accel_fwd", fwd, w * c / (l + mu * h), w - wf(fwd), mu * w * c / (l + mu * h), 0.0),
        ("max_accel_awd", mu, wf(mu), w - wf(mu), mu * wf(mu), mu * (w - wf(mu))),
        ("max_decel_front_brakes", -fb, w * c / (l - mu * h), w - wf(-fb), -mu * w * c / (l - mu * h), 0.0),
        ("max_decel_rear_brakes", -rb, wf(-rb), w * b / (l + mu * h), 0.0, -mu * w * b / (l + mu * h)),
        ("max_decel_all_brakes", -mu, wf(-mu), w - wf(-mu), -mu * wf(-mu), -mu * (w - wf(-mu))),
    ];
    // One force scale for every panel: the bar's.
    assert_eq!(ps.iter().filter(|p| p.class == "scale" && p.symbol == "force").count(), 1);
    for (key, a_g, front, rear, f_front, f_rear) in cases {
        let p = panel(&ps, key);
        force_is(&p, "W", w);
        force_is(&p, "W_f", front);
        force_is(&p, "W_r", rear);
        force_is(&p, "Ma", m * a_g.abs() * g);
        // The inertia force against the acceleration.
        let ma = part(&p, "force", "Ma").direction_deg();
        close(ma.abs(), if a_g > 0.0 { 180.0 } else { 0.0 }, 1e-3, &format!("{key}: inertia direction"));
        for (sym, f) in [("F_xf", f_front), ("F_xr", f_rear)] {
            if f == 0.0 {
                assert!(
                    !p.iter().any(|q| q.class == "force" && q.symbol == sym),
                    "{key}: a free axle has no {sym}"
                );
                continue;
            }
            force_is(&p, sym, f);
            let dir = part(&p, "force", sym).direction_deg().abs();
            close(dir, if f > 0.0 { 0.0 } else { 180.0 }, 1e-3, &format!("{key}: {sym} direction"));
            assert!(part(&p, "force", sym).label().contains("= μ·W_"), "{key}: {sym} says μ·W");
        }
        // `rear-wheel drive: max acceleration 0.4898 g, limited by traction`
        let caption = part(&p, "caption", key).label().to_string();
        let shown = caption.split(" g,").next().and_then(|s| s.rsplit(' ').next()).unwrap();
        close(value(shown), a_g.abs(), 5e-4, key);
        assert!(caption.contains("limited by traction"), "{caption}");
    }
    // The tipping points: one axle carries W and the whole M a; the other is drawn lifted.
    for (key, a_g, loaded, lifted) in
        [("tip_accel", c / h, "W_r", "front"), ("tip_decel", b / h, "W_f", "rear")]
    {
        let p = panel(&ps, key);
        force_is(&p, loaded, w);
        force_is(&p, "Ma", m * g * a_g);
        let other = if loaded == "W_f" { "W_r" } else { "W_f" };
        assert!(!p.iter().any(|q| q.class == "force" && q.symbol == other), "{key}: no {other}");
        assert!(part(&p, "marker", &format!("lift-off-{lifted}")).label().contains("lifts off"));
    }
    // The geometry panel carries the dimensions to the length scale.
    let geo = panel(&ps, "geometry");
    let per_m = scale(&geo, "length");
    for (sym, len) in [("b", b), ("c", c), ("L", l), ("h", h)] {
        let d = part(&geo, "dimension", sym);
        close(d.length() / per_m, len, 2e-3, &format!("dimension {sym}"));
        close(value(d.label()), len, 1e-9, &format!("label of {sym}"));
    }
    assert!(!ps.iter().any(|p| p.class == "dimension" && p.panel != "geometry"), "dimensions once");
}

#[test]
fn limits_diagram_with_grade_drag_hitch_and_rolling_resistance_is_the_librarys() {
    let extra = [
        "--grade",
        "6%",
        "--drag",
        "800N",
        "--drag-height",
        "0.6m",
        "--hitch-x",
        "2000N",
        "--hitch-z",
        "500N",
        "--hitch-height",
        "0.5m",
        "--hitch-behind-rear",
        "1m",
        "--rolling-resistance",
        "0.015",
    ];
    let (m, g, h) = (1500.0, 9.81, 0.55);
    let w = m * g;
    let th = 0.06f64.atan();
    let (da, rx, rz) = (800.0, 2000.0, 500.0);
    let mut json_args = limits_args("0.9", &extra);
    json_args.push("--json");
    let j = crate::util::json(&json_args);
    let svg = draw("limits-extra.svg", &limits_args("0.9", &extra));
    let ps = parts(&svg);
    // (panel, driven/braked front, rear)
    for (key, front_worked, rear_worked) in [
        ("max_accel_rwd", false, true),
        ("max_accel_fwd", true, false),
        ("max_accel_awd", true, true),
        ("max_decel_front_brakes", true, false),
        ("max_decel_rear_brakes", false, true),
        ("max_decel_all_brakes", true, true),
    ] {
        let lim = &j["at_limits"][key];
        let f = |k: &str| lim[k].as_f64().unwrap();
        let p = panel(&ps, key);
        force_is(&p, "W_f", f("front_axle_n"));
        force_is(&p, "W_r", f("rear_axle_n"));
        force_is(&p, "Ma", m * f("accel_mps2"));
        force_is(&p, "D_A", da);
        force_is(&p, "R_hx", rx);
        force_is(&p, "R_hz", rz);
        // ΣFz on the grade: W cos θ + R_hz on the two axles.
        close(f("front_axle_n") + f("rear_axle_n"), w * th.cos() + rz, 1e-9, &format!("{key}: ΣFz"));
        let mut along = 0.0;
        for (axle, worked, load) in [("f", front_worked, "front_axle_n"), ("r", rear_worked, "rear_axle_n")] {
            let ground = f(if axle == "f" { "front_ground_n" } else { "rear_ground_n" });
            along += ground;
            // The driven or braked axle at μ W, the free one at the rolling resistance f_r W.
            let (sym, coef) =
                if worked { (format!("F_x{axle}"), 0.9) } else { (format!("R_x{axle}"), 0.015) };
            force_is(&p, &sym, ground);
            close(ground.abs(), coef * f(load), 1e-9, &format!("{key}: {sym} = coefficient × load"));
        }
        // ΣFx: the ground forces drive M a against the grade, the drag and the trailer's pull.
        close(along, m * f("accel_mps2") + w * th.sin() + da + rx, 1e-9, &format!("{key}: ΣFx"));
    }
    // The weight resolved on the grade: W sin θ down the slope, W cos θ into the road.
    let geo = panel(&ps, "geometry");
    let comp = |sym: &str| part(&geo, "component", sym);
    let per_n = scale(&geo, "force");
    close(comp("W_sin").length() / per_n, w * th.sin(), 5e-3, "W sin θ");
    close(comp("W_cos").length() / per_n, w * th.cos(), 5e-3, "W cos θ");
    close(value(comp("W_cos").label()), w * th.cos(), 5e-4, "W cos θ label");
    close(comp("W_sin").direction_deg(), 180.0 - th.to_degrees(), 1e-2, "W sin θ down the slope");
    close(comp("W_cos").direction_deg(), 90.0 - th.to_degrees(), 1e-2, "W cos θ into the road");
    let per_m = scale(&geo, "length");
    for (sym, len) in [("h_a", 0.6), ("h_h", 0.5), ("d_h", 1.0), ("h", h)] {
        close(part(&geo, "dimension", sym).length() / per_m, len, 2e-3, &format!("dimension {sym}"));
    }
    close(value(part(&geo, "angle", "theta").label()), th.to_degrees(), 5e-4, "grade angle");
}

/// The load a wheel's circle stands for: its area against the key circle's [N].
fn circle_load(ps: &[Part], wheel: &str) -> f64 {
    let key = part(ps, "scale", "load");
    let r = part(ps, "load", wheel).radius.expect("a load circle");
    value(key.label()) * (r / key.radius.unwrap()).powi(2)
}

#[test]
fn wheel_loads_plan_view_is_the_rectangle_closed_form() {
    // A 1000 kg rectangle (b = 1.2 m, c = 1.5 m, t = 1.5 m, h = 0.5 m) at a_x = 0.2 g, a_y = 0.4 g:
    // each axle carries (W c − M a_x h)/L, (W b + M a_x h)/L, split with M a_y h/(2t) more on
    // each left wheel (y < 0) and less on each right one; the resultant at −h (a_x, a_y)/g.
    let (m, g, b, c, t, h, ax, ay) = (1000.0, 9.81, 1.2, 1.5, 1.5, 0.5, 0.2, 0.4);
    let (w, l) = (m * g, b + c);
    let front = (w * c - m * ax * g * h) / l;
    let rear = w - front;
    let side = m * ay * g * h / (2.0 * t);
    let svg = draw(
        "wheels.svg",
        &[
            "loads",
            "--mass",
            "1000kg",
            "--cg-height",
            "0.5m",
            "--ax",
            "0.2g",
            "--ay",
            "0.4g",
            "--wheel",
            "1.2,-0.75",
            "--wheel",
            "1.2,0.75",
            "--wheel=-1.5,-0.75",
            "--wheel=-1.5,0.75",
        ],
    );
    let ps = parts(&svg);
    let per_m = scale(&ps, "length");
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    for (wheel, (x, y), load) in [
        ("1", (b, -t / 2.0), front / 2.0 + side),
        ("2", (b, t / 2.0), front / 2.0 - side),
        ("3", (-c, -t / 2.0), rear / 2.0 + side),
        ("4", (-c, t / 2.0), rear / 2.0 - side),
    ] {
        let p = part(&ps, "load", wheel);
        let at = p.centre.unwrap();
        // SAE from above: x to the right of the page, y down it.
        close((at[0] - cg[0]) / per_m, x, 2e-3, &format!("wheel {wheel} x"));
        close((at[1] - cg[1]) / per_m, y, 2e-3, &format!("wheel {wheel} y"));
        close(circle_load(&ps, wheel), load, 2e-3, &format!("wheel {wheel} circle area"));
        close(value(p.label()), load, 5e-4, &format!("wheel {wheel} label `{}`", p.label()));
        assert!(p.label().starts_with(&format!("N{wheel} = ")), "{}", p.label());
    }
    let plan: Vec<Part> = ps.iter().filter(|p| p.panel.is_empty()).cloned().collect();
    let res = part(&plan, "marker", "resultant");
    let at = res.centre.unwrap();
    close((at[0] - cg[0]) / per_m, -h * ax, 2e-3, "resultant x");
    close((at[1] - cg[1]) / per_m, -h * ay, 2e-3, "resultant y");
    assert!(res.label().contains("inside the polygon"), "{}", res.label());
    assert!(!ps.iter().any(|p| p.class == "edge"), "a body that stands has no tipping edge");
    // The elevations: from the side the inertia M a_x at the CG, h above the ground, and the
    // resultant's line of action through the CG to the ground at X = −h a_x/g; from behind the
    // same with a_y and Y.
    for (view, inertia, accel, dim) in [("side", "Ma", ax, "X"), ("rear", "Ma_y", ay, "Y")] {
        // The view's own parts, with the scale bars.
        let p: Vec<Part> =
            panel(&ps, view).into_iter().filter(|q| q.panel == view || q.class == "scale").collect();
        force_is(&p, "W", w);
        force_is(&p, inertia, m * accel * g);
        close(part(&p, "force", inertia).direction_deg().abs(), 180.0, 1e-3, &format!("{view}: inertia"));
        let cg = part(&p, "marker", "CG").centre.unwrap();
        let foot = part(&p, "marker", "resultant").centre.unwrap();
        close((foot[1] - cg[1]) / per_m, h, 2e-3, &format!("{view}: CG height"));
        close((foot[0] - cg[0]) / per_m, -h * accel, 2e-3, &format!("{view}: resultant"));
        let d = part(&p, "dimension", dim);
        close(d.length() / per_m, h * accel, 2e-3, &format!("{view}: {dim}"));
        let l = part(&p, "line-of-action", view).line.unwrap();
        let off = ((cg[0] - l[0]) * (l[3] - l[1]) - (cg[1] - l[1]) * (l[2] - l[0])).abs()
            / (l[2] - l[0]).hypot(l[3] - l[1]);
        assert!(off < 0.05, "{view}: the line of action misses the CG by {off} px");
        close(part(&p, "dimension", "h").length() / per_m, h, 2e-3, &format!("{view}: h"));
    }
}

#[test]
fn a_three_wheeler_and_a_lifted_wheel_are_drawn_as_the_solver_says() {
    // The lecture's three-wheeler at rest: F_F = W l₂/L, F_RR = (e/d + l₁/L) W/2, F_LR = (l₁/L − e/d) W/2.
    let (w, l1, l2, d, e) = (3000.0, 1.0, 0.8, 0.6, 0.05);
    let l = l1 + l2;
    let svg = draw(
        "three.svg",
        &["loads", "--weight", "3000N", "--wheel", "1,-0.05", "--wheel=-0.8,0.55", "--wheel=-0.8,-0.65"],
    );
    let ps = parts(&svg);
    for (wheel, load) in
        [("1", w * l2 / l), ("2", (e / d + l1 / l) * w / 2.0), ("3", (l1 / l - e / d) * w / 2.0)]
    {
        close(circle_load(&ps, wheel), load, 2e-3, &format!("wheel {wheel}"));
    }
    let poly = ps.iter().find(|p| p.class == "polygon" && p.symbol == "support");
    assert!(poly.is_some(), "the support polygon is drawn");
    // A rectangle with the CG at 0.8 of its half-length and half-track from the centre stands on
    // three wheels: the one diagonally opposite lifts (the solver's answer).
    let args = [
        "loads",
        "--mass",
        "1000kg",
        "--wheel",
        "0.2,0.1",
        "--wheel",
        "0.2,-1.9",
        "--wheel=-3.8,0.1",
        "--wheel=-3.8,-1.9",
    ];
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let j = crate::util::json(&json_args);
    let loads: Vec<f64> =
        j["wheel_loads_n"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(j["lift_off"], serde_json::json!([3]));
    let svg = draw("lifted-wheel.svg", &args);
    let ps = parts(&svg);
    for (i, load) in loads.iter().enumerate().take(3) {
        close(circle_load(&ps, &(i + 1).to_string()), *load, 2e-3, &format!("wheel {}", i + 1));
    }
    let lifted = part(&ps, "load", "4");
    assert!(lifted.radius.is_none() && lifted.label().contains("lifted off: N4 = 0 N"), "{lifted:?}");
}

#[test]
fn wheel_loads_that_tip_draw_the_tipping_edge_and_no_loads() {
    // a_y = 2 g > (t/2)/h = 1.5 g: the resultant at y = −h a_y/g = −1 m is beyond the left wheels
    // (y = −0.75 m), about whose edge the body tips; the right wheels lift.
    let svg = draw(
        "wheels-tip.svg",
        &[
            "loads",
            "--mass",
            "1000kg",
            "--cg-height",
            "0.5m",
            "--ay",
            "2g",
            "--wheel",
            "1.2,-0.75",
            "--wheel",
            "1.2,0.75",
            "--wheel=-1.5,-0.75",
            "--wheel=-1.5,0.75",
        ],
    );
    let ps = parts(&svg);
    assert!(!ps.iter().any(|p| p.class == "load"), "no loads when the body tips");
    let per_m = scale(&ps, "length");
    let cg = part(&ps, "marker", "CG").centre.unwrap();
    let edge = part(&ps, "edge", "tipping");
    let e = edge.line.unwrap();
    for (px, py) in [(e[0], e[1]), (e[2], e[3])] {
        close((py - cg[1]) / per_m, -0.75, 2e-3, "the tipping edge is the left wheels' line");
        let x = (px - cg[0]) / per_m;
        assert!((x - 1.2).abs() < 3e-3 || (x + 1.5).abs() < 3e-3, "edge end at x = {x}");
    }
    let res = part(&ps, "marker", "resultant");
    close((res.centre.unwrap()[1] - cg[1]) / per_m, -1.0, 2e-3, "resultant y");
    assert!(res.label().contains("outside the polygon"));
    for wheel in ["2", "4"] {
        assert!(part(&ps, "contact", wheel).label().contains("lifts off"));
    }
    assert!(svg.contains("Tipping begins at a_y = 1.5 g"), "the threshold is noted");
}

#[test]
fn limits_diagram_at_a_tipping_limit_lifts_the_rear_axle() {
    // b/h = 0.5 < μ = 0.9: braking tips forward at 0.5 g; the front carries W and all of M a_x.
    let (m, g) = (1000.0, 9.81);
    let svg = draw(
        "tipping.svg",
        &[
            "limits",
            "--mass",
            "1000kg",
            "--wheelbase",
            "2.5m",
            "--cg-to-front",
            "0.5m",
            "--cg-height",
            "1m",
            "--mu",
            "0.9",
        ],
    );
    let ps = parts(&svg);
    let p = panel(&ps, "max_decel_all_brakes");
    force_is(&p, "W_f", m * g);
    force_is(&p, "F_xf", 0.5 * m * g);
    assert!(!p.iter().any(|p| p.class == "force" && (p.symbol == "W_r" || p.symbol == "F_xr")), "{p:?}");
    assert!(part(&p, "marker", "lift-off-rear").label().contains("rear lifts off"));
    assert!(part(&p, "caption", "max_decel_all_brakes").label().contains("0.5 g, limited by tipping"));
}

#[test]
fn a_body_at_rest_and_a_turn_centre_far_away_are_noted_not_drawn() {
    let svg =
        draw("rest.svg", &["kinematics", "--vehicle", "bmw-320i", "--velocity", "0,0", "--yaw-rate", "0"]);
    let ps = parts(&svg);
    assert!(!ps.iter().any(|p| p.class == "velocity" && p.line.is_some()), "no velocity arrows at rest");
    assert!(svg.contains("the instant centre is at infinity"));
    // R = 2 km: the rays point to the turn centre, which is left off the figure with a note.
    let svg = draw("far.svg", &["steering", "--wheelbase", "2.7m", "--track", "1.5m", "--radius", "2000m"]);
    let ps = parts(&svg);
    assert!(!ps.iter().any(|p| p.class == "marker" && p.symbol == "turn-centre"));
    assert!(svg.contains("R = 2000 m from the centreline, is beyond the figure"));
    // The rear wheels' rays run straight across the body towards the centre (+y: down the page).
    let ray = part(&ps, "ray", "rear_right").line.unwrap();
    close(ray[0], ray[2], 1e-9, "rear ray along the axle line");
    assert!(ray[1] > ray[3], "the ray runs from the centre's side to the wheel");
}
