//! End-to-end tests of `vdyn animate` and `vdyn plot`: success and failure paths.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::util::{fails_with, json, text};
use crate::viz_support::{
    BMW_CG_TO_REAR, BMW_WHEELBASE, COURSE_JSON, Circle, ks_turn_cg_pose, last_row, scratch,
    straight_with_trailer_csv,
};
use serde_json::Value;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Every value of the attribute `attr` (`src`, `href`) in an HTML text, quoted or not.
fn attribute_values(html: &str, attr: &str) -> Vec<String> {
    let lower = html.to_ascii_lowercase();
    let needle = format!("{attr}=");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(pos) = lower[from..].find(&needle) {
        let start = from + pos;
        let before = lower[..start].chars().last().unwrap_or(' ');
        from = start + needle.len();
        if before.is_ascii_alphanumeric() || before == '-' {
            continue; // part of a longer name, e.g. data-src
        }
        let rest = &html[from..];
        let value = match rest.chars().next() {
            Some(q @ ('"' | '\'')) => rest[1..].split(q).next().unwrap_or("").to_string(),
            _ => rest.split(|c: char| c.is_whitespace() || c == '>').next().unwrap_or("").to_string(),
        };
        out.push(value);
    }
    out
}

/// The run data the page embeds.
fn embedded_data(page: &str) -> Value {
    let open = r#"<script type="application/json" id="run-data">"#;
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

#[test]
fn animate_writes_a_self_contained_page_and_reports_it() {
    let dir = scratch("animate");
    let csv = write(&dir, "circle.csv", &Circle { r: 20.0, v: 10.0 }.csv(10.0, 1e-3, 0.12));
    let html = dir.join("circle.html");
    let report = json(&["animate", &csv, "-o", html.to_str().unwrap(), "--json"]);
    assert_eq!(report["samples"], 10_001);
    assert_eq!(report["frames"], 501, "10 s at 50 frames/s, both ends kept");
    assert_eq!(report["vehicle"], "bmw-320i");
    assert!((report["duration_s"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert_eq!(report["warnings"].as_array().unwrap().len(), 0, "{report}");
    let page = std::fs::read_to_string(&html).unwrap();
    assert_eq!(report["size_bytes"].as_u64().unwrap() as usize, page.len());
    // Self-contained: no external URL in any src/href, no linked resources at all.
    for attr in ["src", "href"] {
        for v in attribute_values(&page, attr) {
            let v = v.trim().to_ascii_lowercase();
            assert!(
                !(v.starts_with("http://") || v.starts_with("https://") || v.starts_with("//")),
                "{attr}={v}"
            );
        }
    }
    assert!(!page.contains("http://") && !page.contains("https://"), "no URL anywhere in the page");
    assert!(!page.to_ascii_lowercase().contains("<link"), "no linked stylesheets or fonts");
    assert!(!page.contains("@import") && !page.contains("url("), "no CSS-loaded resources");
}

#[test]
fn the_url_scanner_finds_what_it_should() {
    // The scanner above must be able to fail: it finds quoted, unquoted and protocol-relative URLs.
    let html = r#"<img src="https://x.test/a.png"><a href=//cdn.test/b><p data-src="ok">"#;
    assert_eq!(attribute_values(html, "src"), ["https://x.test/a.png"]);
    assert_eq!(attribute_values(html, "href"), ["//cdn.test/b"]);
}

#[test]
fn animate_a_trailer_run_with_a_course() {
    let dir = scratch("animate-trailer");
    let csv = write(&dir, "truck.csv", &straight_with_trailer_csv(4.0, 0.01, 8.0, 0.2));
    let course = write(&dir, "course.json", COURSE_JSON);
    let html = dir.join("truck.html");
    let h = html.to_str().unwrap();
    // A hitch angle with no --vehicle draws the truck preset, trailer included.
    let report = json(&["animate", &csv, "-o", h, "--course", &course, "--json"]);
    assert_eq!(report["vehicle"], "semi-trailer-truck");
    assert_eq!(report["warnings"].as_array().unwrap().len(), 0, "{report}");
    let page = std::fs::read_to_string(&html).unwrap();
    let data = embedded_data(&page);
    assert_eq!(data["course"]["cones"].as_array().unwrap().len(), 4, "the course is embedded");
    assert_eq!(data["course"]["cones"][0]["x"], 20.0);
    assert_eq!(data["course"]["lane_boundaries"][1][1]["y"], 1.75);
    assert_eq!(data["hitch"][0], 0.2);
    assert!(data["vehicle"]["trailer"]["hitch_to_axle"].as_f64().unwrap() > 0.0, "the trailer is drawn");
    // A car has no trailer: the hitch angle is not drawn, and the user is told.
    let report = json(&["animate", &csv, "-o", h, "--vehicle", "bmw-320i", "--json"]);
    let w = report["warnings"].as_array().unwrap();
    assert!(w.iter().any(|w| w.as_str().unwrap().contains("no trailer")), "{report}");
}

#[test]
fn animate_table_output_says_units() {
    let dir = scratch("animate-table");
    let csv = write(&dir, "c.csv", &Circle { r: 10.0, v: 5.0 }.csv(2.0, 0.01, 0.1));
    let out = text(&["animate", &csv, "-o", dir.join("c.html").to_str().unwrap(), "--fps", "25Hz"]);
    assert!(out.contains("wrote") && out.contains(" s\n") && out.contains("kB"), "{out}");
    assert!(out.contains("51 at 25 frames/s"), "{out}");
    // The readout's g is the tool's gravity constant.
    let html = dir.join("g.html");
    text(&["animate", "--gravity", "10m/s^2", &csv, "-o", html.to_str().unwrap()]);
    assert_eq!(embedded_data(&std::fs::read_to_string(&html).unwrap())["gravity"], 10.0);
}

#[test]
fn animate_failures_are_one_line_and_name_the_problem() {
    let dir = scratch("animate-fail");
    let out = dir.join("x.html");
    let o = out.to_str().unwrap();
    let no_lat = write(&dir, "no-lat.csv", "t,cg_x,cg_y,yaw,speed,yaw_rate,steer\n0,0,0,0,1,0,0\n");
    fails_with(&["animate", &no_lat, "-o", o], &["lateral acceleration", "`lat_accel`", "no-lat.csv"]);
    fails_with(&["animate", "/nonexistent/run.csv", "-o", o], &["cannot read run", "/nonexistent/run.csv"]);
    let good = write(&dir, "good.csv", &Circle { r: 10.0, v: 5.0 }.csv(1.0, 0.01, 0.1));
    fails_with(&["animate", &good, "-o", o, "--fps", "0"], &["--fps", "1 to 240"]);
    fails_with(&["animate", &good, "-o", o, "--fps", "3m"], &["--fps"]);
    fails_with(&["animate", &good, "-o", o, "--vehicle", "tractor"], &["unknown vehicle preset `tractor`"]);
    let bad_course = write(&dir, "bad.json", r#"{"cones": [[1, "a"]]}"#);
    fails_with(&["animate", &good, "-o", o, "--course", &bad_course], &["bad.json", "cone"]);
    let bad_row = write(&dir, "bad-row.csv", "t,cg_x\n0,1\n0.1,zz\n");
    fails_with(&["animate", &bad_row, "-o", o], &["bad-row.csv:3", "`cg_x`", "zz"]);
    let backwards = write(
        &dir,
        "back.csv",
        &format!("{}0.5,0,0,0,5,0.5,2.5,0.1\n", Circle { r: 10.0, v: 5.0 }.csv(1.0, 0.1, 0.1)),
    );
    fails_with(&["animate", &backwards, "-o", o], &["back.csv:13", "increasing"]);
    assert!(!out.exists(), "no page is written on failure");
}

fn svg_root(path: &Path) -> (f64, f64, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let num = |a: &str| root.attribute(a).unwrap().trim_end_matches("px").parse::<f64>().unwrap();
    let texts = doc.descendants().filter(|n| n.has_tag_name("text")).count();
    (num("width"), num("height"), texts)
}

/// Width and height from a PNG's IHDR chunk (PNG spec §11.2.2), and a full decode.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("decodable PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("decodable image data");
    assert_eq!((info.width, info.height), (w, h));
    // Not blank: a plot has both white background and dark ink.
    let (min, max) = buf.iter().fold((255u8, 0u8), |(lo, hi), &b| (lo.min(b), hi.max(b)));
    assert!(min < 100 && max == 255, "ink and paper expected, got {min}..{max}");
    (w, h)
}

#[test]
fn plot_writes_svg_and_png_of_the_requested_size() {
    let dir = scratch("plot");
    let csv = write(&dir, "circle.csv", &Circle { r: 20.0, v: 10.0 }.csv(10.0, 1e-3, 0.12));
    let svg = dir.join("p.svg");
    let report = json(&["plot", &csv, "-o", svg.to_str().unwrap(), "--size", "900x600", "--json"]);
    assert_eq!(report["format"], "svg");
    assert_eq!(report["columns"], serde_json::json!(["speed", "yaw_rate", "lat_accel", "steer", "path"]));
    let (w, h, texts) = svg_root(&svg);
    assert_eq!((w, h), (900.0, 600.0));
    assert!(texts > 20, "axis labels and tick labels are text: {texts}");
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    for label in ["time t [s]", "yaw rate [deg/s]", "speed [m/s]", "x (east) [m]", "y (north) [m]"] {
        assert!(svg_text.contains(label), "label `{label}` missing");
    }
    let png = dir.join("p.png");
    text(&["plot", &csv, "-o", png.to_str().unwrap(), "--size", "640x480"]);
    assert_eq!(png_size(&png), (640, 480));
    // Chosen columns, the run's own names and an alias; no path plot unless asked for.
    let png2 = dir.join("q.PNG");
    let report = json(&["plot", &csv, "-o", png2.to_str().unwrap(), "--columns", "cg_x,steer", "--json"]);
    assert_eq!(report["format"], "png");
    assert_eq!(png_size(&png2), (1200, 800));
    let svg2 = dir.join("q.svg");
    text(&["plot", &csv, "-o", svg2.to_str().unwrap(), "--columns", "yaw_rate"]);
    let text = std::fs::read_to_string(&svg2).unwrap();
    assert!(text.contains("yaw rate [deg/s]") && !text.contains("x (east) [m]"));
}

#[test]
fn plot_draws_the_course_on_the_path() {
    let dir = scratch("plot-course");
    let csv = write(&dir, "truck.csv", &straight_with_trailer_csv(4.0, 0.01, 8.0, 0.2));
    let course = write(&dir, "course.json", COURSE_JSON);
    let with = dir.join("with.svg");
    let without = dir.join("without.svg");
    text(&["plot", &csv, "-o", with.to_str().unwrap(), "--course", &course, "--columns", "path"]);
    text(&["plot", &csv, "-o", without.to_str().unwrap(), "--columns", "path"]);
    let count = |p: &Path| std::fs::read_to_string(p).unwrap().matches("<circle").count();
    // Four cones more than the start and end markers, and the legend's cone.
    assert_eq!(count(&with), count(&without) + 4 + 1);
    // The simulation's course format, with one cone hit: that one is drawn red.
    let sim_course = write(
        &dir,
        "sim-course.json",
        r#"{"name": "polyline", "reference": {"points": [[0, 0], [60, 0]], "closed": false},
            "boundaries": [], "cones": [{"x": 20, "y": 2, "hit": false}, {"x": 40, "y": 2, "hit": true}],
            "cone_radius": 0.1}"#,
    );
    let hit = dir.join("hit.svg");
    text(&["plot", &csv, "-o", hit.to_str().unwrap(), "--course", &sim_course, "--columns", "path"]);
    let text = std::fs::read_to_string(&hit).unwrap();
    // One cone of each kind, and one of each in the legend.
    assert_eq!(text.matches(r##"fill="#C80000""##).count(), 2, "one hit cone in red");
    assert_eq!(text.matches(r##"fill="#F07C00""##).count(), 2, "one cone not hit");
    for label in ["cone hit", "cone", "reference path", "start", "end", "CG path"] {
        assert!(text.contains(&format!(">\n{label}\n</text>")), "legend entry {label} missing");
    }
}

#[test]
fn plot_failures_are_one_line_and_name_the_problem() {
    let dir = scratch("plot-fail");
    let csv = write(&dir, "c.csv", &Circle { r: 10.0, v: 5.0 }.csv(1.0, 0.01, 0.1));
    let svg = dir.join("p.svg");
    let s = svg.to_str().unwrap();
    fails_with(&["plot", &csv, "-o", dir.join("p.jpg").to_str().unwrap()], &["--output", ".svg or .png"]);
    fails_with(&["plot", &csv, "-o", s, "--size", "big"], &["--size", "WIDTHxHEIGHT"]);
    fails_with(&["plot", &csv, "-o", s, "--size", "100x50"], &["--size", "out of range"]);
    fails_with(
        &["plot", &csv, "-o", s, "--columns", "torque"],
        &["--columns: `torque`", "(columns: t, cg_x"],
    );
    fails_with(&["plot", &csv, "-o", s, "--columns", ","], &["--columns"]);
    let only_t = write(&dir, "t.csv", "t,speed\n0,1\n1,2\n");
    fails_with(&["plot", &only_t, "-o", s, "--columns", "path"], &["CG x position", "`cg_x`, `x`"]);
    fails_with(&["plot", "/nonexistent.csv", "-o", s], &["cannot read run"]);
    assert!(!svg.exists());
}

fn last_of(data: &Value, key: &str) -> f64 {
    data[key].as_array().unwrap().last().unwrap().as_f64().unwrap()
}

#[test]
fn demo_writes_the_animation_and_the_plot_beside_the_csv() {
    let dir = scratch("demo");
    let out = text(&["demo", "--out-dir", dir.to_str().unwrap()]);
    let html = dir.join("lane-change.html");
    let svg = dir.join("lane-change.svg");
    assert!(out.contains(&html.display().to_string()) && out.contains(&svg.display().to_string()), "{out}");
    assert_eq!(svg_root(&svg).0, 1200.0);
    let data = embedded_data(&std::fs::read_to_string(&html).unwrap());
    assert!(data["course"]["cones"].as_array().unwrap().len() > 20, "the ISO 3888-2 cones are drawn");
    assert!(!data["course"]["reference_path"].as_array().unwrap().is_empty());
    // The page ends where the recorded run ends.
    let end = last_row(&std::fs::read_to_string(dir.join("lane-change.csv")).unwrap());
    assert!((last_of(&data, "t") - end["t"]).abs() < 1e-9);
    assert!((last_of(&data, "x") - end["cg_x"]).abs() <= 0.5e-4 + 1e-12);
    assert!((last_of(&data, "y") - end["cg_y"]).abs() <= 0.5e-4 + 1e-12);
    assert!((last_of(&data, "yaw") - end["heading"]).abs() <= 0.5e-5 + 1e-12);
}

#[test]
fn simulate_animate_writes_the_page_of_the_run() {
    let dir = scratch("simulate-animate");
    let html = dir.join("ks.html");
    let out = text(&[
        "simulate",
        "--model",
        "ks",
        "--vehicle",
        "bmw-320i",
        "--init",
        "0,0,0.1,10,0,0,0",
        "--input",
        "0,0",
        "--duration",
        "3",
        "--animate",
        html.to_str().unwrap(),
    ]);
    assert!(out.contains("vdyn animate: wrote") && out.contains("151 at 50 frames/s"), "{out}");
    let data = embedded_data(&std::fs::read_to_string(&html).unwrap());
    // Closed form of the kinematic single-track's steady turn.
    let (x, y, psi) = ks_turn_cg_pose(BMW_WHEELBASE, BMW_CG_TO_REAR, 0.1, 10.0, 3.0);
    assert!((last_of(&data, "x") - x).abs() < 1e-4, "{} vs {x}", last_of(&data, "x"));
    assert!((last_of(&data, "y") - y).abs() < 1e-4, "{} vs {y}", last_of(&data, "y"));
    assert!((last_of(&data, "yaw") - psi).abs() < 1e-5);
    assert_eq!(data["course"], Value::Null, "a flag-form run has no course");
    fails_with(
        &[
            "simulate",
            "--model",
            "ks",
            "--vehicle",
            "bmw-320i",
            "--init",
            "0,0,0.1,10,0,0,0",
            "--input",
            "0,0",
            "--duration",
            "1",
            "--animate",
            "/proc/no/such/dir/x.html",
        ],
        &["--animate", "/proc/no/such/dir"],
    );
}

/// Every `<text>` of an SVG: (x, y, anchor, font size, rotated, content).
fn svg_texts(svg: &str) -> Vec<(f64, f64, String, f64, bool, String)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let num = |a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
            (
                num("x"),
                num("y"),
                n.attribute("text-anchor").unwrap_or("start").to_string(),
                num("font-size"),
                n.attribute("transform").is_some(),
                n.text().unwrap_or("").trim().to_string(),
            )
        })
        .collect()
}

#[test]
fn plot_labels_time_under_every_column_and_cuts_no_label() {
    let dir = scratch("plot-geometry");
    // A lane change (strip layout: two columns of time histories) and a circle (one column).
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios/iso3888-2-lane-change.toml");
    let lc = dir.join("lc.csv");
    text(&["simulate", scenario.to_str().unwrap(), "-o", lc.to_str().unwrap()]);
    let circle = write(&dir, "circle.csv", &Circle { r: 20.0, v: 10.0 }.csv(10.0, 1e-2, 0.12));
    for (run, columns) in [(lc.to_str().unwrap(), 2), (circle.as_str(), 1)] {
        let svg_path = dir.join("g.svg");
        text(&["plot", run, "-o", svg_path.to_str().unwrap()]);
        let svg = std::fs::read_to_string(&svg_path).unwrap();
        let texts = svg_texts(&svg);
        let time_labels = texts.iter().filter(|t| t.5 == "time t [s]").count();
        assert_eq!(time_labels, columns, "{run}: one time label under each column");
        // Each horizontal text, at the width the embedded font gives it, lies inside the image;
        // each y tick label (right-aligned) stays clear of its axis's rotated description.
        let (w, _, _) = svg_root(&svg_path);
        for (x, _, anchor, size, rotated, content) in texts.iter().filter(|t| !t.4) {
            let width = vdyn_viz::typeset::text_width(*size, content);
            let x0 = match anchor.as_str() {
                "middle" => x - 0.5 * width,
                "end" => x - width,
                _ => *x,
            };
            assert!(
                !rotated && x0 >= 0.0 && x0 + width <= w,
                "{run}: `{content}` spans {x0}..{} of {w}",
                x0 + width
            );
        }
        let descriptions: Vec<f64> = texts.iter().filter(|t| t.4).map(|t| t.0 + 0.5 * t.3).collect();
        for (x, _, _, size, _, content) in texts.iter().filter(|t| !t.4 && t.2 == "end") {
            let x0 = x - vdyn_viz::typeset::text_width(*size, content);
            let nearest = descriptions.iter().filter(|d| **d < *x).fold(f64::NEG_INFINITY, |a, b| a.max(*b));
            assert!(
                x0 > nearest,
                "{run}: tick label `{content}` at {x0} reaches its axis description at {nearest}"
            );
        }
        // The legend names the start and end markers and, with a course, the reference path.
        for entry in ["start", "end", "CG path"] {
            assert!(texts.iter().any(|t| t.5 == entry), "{run}: legend entry `{entry}`");
        }
        assert_eq!(texts.iter().any(|t| t.5 == "reference path"), columns == 2, "{run}");
    }
}
