//! `vdyn explore`: the server started on a port the system chooses, asked over a raw TCP
//! connection; its answers must be the commands' own `--json` and `--diagram` output.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::util::{scratch, text, vdyn};
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};
use std::time::Duration;

/// A running `vdyn explore`, killed when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Server {
    /// Starts the server and reads the address it printed once bound.
    fn start() -> Server {
        let mut child = vdyn()
            .args(["explore", "--port", "0"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("vdyn explore starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
        let addr = line
            .trim()
            .strip_prefix("http://")
            .and_then(|rest| rest.strip_suffix('/'))
            .unwrap_or_else(|| panic!("no address on stdout: {line:?}"))
            .to_string();
        Server { child, addr }
    }

    /// Sends `request` as written and returns the status code, the head and the body.
    fn raw(&self, request: &[u8]) -> (u16, String, String) {
        let mut stream = TcpStream::connect(&self.addr).expect("the printed address accepts");
        // A guard against a hang, not a wait: the server answers and closes at once.
        stream.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
        stream.write_all(request).unwrap();
        let mut bytes = Vec::new();
        stream.read_to_end(&mut bytes).unwrap();
        let reply = String::from_utf8(bytes).unwrap();
        let (head, body) = reply.split_once("\r\n\r\n").unwrap_or_else(|| panic!("no head: {reply:?}"));
        let status = head.split(' ').nth(1).unwrap().parse().unwrap();
        assert!(head.contains("\r\nConnection: close"), "{head}");
        (status, head.to_string(), body.to_string())
    }

    /// `GET path` with HTTP/1.1.
    fn get(&self, path: &str) -> (u16, String) {
        let (status, _, body) =
            self.raw(format!("GET {path} HTTP/1.1\r\nHost: {}\r\n\r\n", self.addr).as_bytes());
        (status, body)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Checks an answer against the command run with the same inputs: its `--json`, its `--diagram`.
fn same_as_command(server: &Server, path: &str, args: &[&str], name: &str) {
    let (status, body) = server.get(path);
    assert_eq!(status, 200, "{path}: {body}");
    let answer: Value = serde_json::from_str(&body).unwrap();
    let dir = scratch(name);
    let svg = dir.join("d.svg");
    let mut with_json: Vec<&str> = args.to_vec();
    with_json.push("--json");
    let expected: Value = serde_json::from_str(&text(&with_json)).unwrap();
    assert_eq!(answer["result"], expected, "{path}");
    // The worked solution is `--explain`'s, where the command has one.
    let explains = !matches!(args[0], "kinematics" | "steering");
    if explains {
        with_json.push("--explain");
        let explained: Value = serde_json::from_str(&text(&with_json)).unwrap();
        let lines = explained["explanation"].as_array().unwrap();
        assert!(lines.len() > 3, "{path}: {lines:?}");
        assert_eq!(answer["explanation"], explained["explanation"], "{path}");
    } else {
        assert_eq!(answer["explanation"], Value::Null, "{path}");
    }
    let mut with_diagram: Vec<String> = args.iter().map(|s| (*s).to_string()).collect();
    with_diagram.extend(["--diagram".to_string(), svg.display().to_string()]);
    text(&with_diagram);
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(answer["svg"].as_str().unwrap(), drawn, "{path}: the SVG differs from --diagram's");
}

#[test]
fn explore_answers_as_the_commands_do() {
    let server = Server::start();
    let (status, page) = server.get("/");
    assert_eq!(status, 200);
    for panel in ["loads", "limits", "wheel", "friction", "kinematics", "steering"] {
        assert!(page.contains(&format!("name: \"{panel}\"")), "no {panel} panel");
    }
    assert!(page.contains("\"bmw-320i\"") && !page.contains("/*PRESETS*/"), "presets not filled in");
    assert!(!page.contains("<script src") && !page.contains("@import"), "the page loads nothing");
    same_as_command(
        &server,
        "/api/loads?vehicle=bmw-320i&ax=0.3g&drag=800N&drag-height=0.6m&grade=-5deg",
        &[
            "loads",
            "--vehicle",
            "bmw-320i",
            "--ax",
            "0.3g",
            "--drag",
            "800N",
            "--drag-height",
            "0.6m",
            "--grade=-5deg",
        ],
        "explore-loads",
    );
    same_as_command(
        &server,
        "/api/wheel?mass=10%20kg&radius=0.3m&force=30N&force-height=0.6m&incline=5+deg",
        &[
            "wheel",
            "--mass",
            "10 kg",
            "--radius",
            "0.3m",
            "--force",
            "30N",
            "--force-height",
            "0.6m",
            "--incline",
            "5 deg",
        ],
        "explore-wheel",
    );
    same_as_command(
        &server,
        "/api/kinematics?vehicle=bmw-320i&velocity=5%2C0.6&yaw-rate=0.4&steer=0.3",
        &[
            "kinematics",
            "--vehicle",
            "bmw-320i",
            "--velocity",
            "5,0.6",
            "--yaw-rate",
            "0.4",
            "--steer",
            "0.3",
        ],
        "explore-kinematics",
    );
}

#[test]
fn explore_refuses_bad_input_with_a_reason() {
    let server = Server::start();
    let error = |path: &str, status: u16| {
        let (got, body) = server.get(path);
        assert_eq!(got, status, "{path}: {}", &body[..body.len().min(300)]);
        let v: Value = serde_json::from_str(&body).unwrap_or_else(|_| panic!("{path}: not JSON: {body}"));
        v["error"].as_str().unwrap().to_string()
    };
    let e = error("/api/wheel?mass=heavy&radius=0.3m", 400);
    assert!(e.contains("--mass") && e.contains("heavy") && e.contains("mass"), "{e}");
    let e = error("/api/loads?vehicle=bmw-320i&ax=3parsecs", 400);
    assert!(e.contains("--ax") && e.contains("3parsecs"), "{e}");
    let e = error("/api/wheel?radius=0.3m&mass=10kg&diagram=x.svg", 400);
    assert!(e.contains("diagram"), "{e}");
    let e = error("/api/friction?weight=%zz", 400);
    assert!(e.contains("%zz"), "{e}");
    let e = error("/api/simulate?maneuver=loop", 400);
    assert!(e.starts_with("maneuver: `loop` is not one of"), "{e}");
    error("/nothing/here", 404);
    let (status, head, _) = server.raw(b"POST / HTTP/1.1\r\nContent-Length: 0\r\n\r\n");
    assert_eq!(status, 405);
    assert!(head.contains("Allow: GET"), "{head}");
    for bad in [
        &b"nonsense\r\n\r\n"[..],
        b"GET / HTTP/9\r\n\r\n",
        b"GET noslash HTTP/1.1\r\n\r\n",
        b"\xff\xfe\r\n\r\n",
    ] {
        assert_eq!(server.raw(bad).0, 400, "{}", String::from_utf8_lossy(bad));
    }
    let long = format!("GET /?{} HTTP/1.1\r\n\r\n", "a".repeat(20_000));
    assert_eq!(server.raw(long.as_bytes()).0, 431);
    // Still serving after all of that.
    assert_eq!(server.get("/api/friction?weight=100N&pull=40N&mu-s=0.4").0, 200);
}

#[test]
fn explore_refuses_a_non_loopback_host() {
    crate::util::fails_with(&["explore", "--host", "0.0.0.0"], &["--host", "0.0.0.0", "loopback"]);
    crate::util::fails_with(&["explore", "--host", "example.org"], &["--host", "example.org"]);
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn explore_page_in_a_browser_draws_its_panels() {
    let browser = crate::browser::browser();
    let server = Server::start();
    let dir = scratch("explore-browser");
    let dom = crate::browser::dump_dom(&browser, &format!("http://{}/", server.addr), &dir);
    for panel in ["loads", "limits", "wheel", "friction", "kinematics", "steering", "simulate"] {
        assert!(dom.contains(&format!("id=\"panel-{panel}\"")), "no {panel} panel in the DOM");
    }
    // Each analysis fetched its answer and shows its diagram; the simulation its run.
    let figures = dom.matches("<div class=\"figure\"><svg").count();
    assert_eq!(figures, 6, "diagrams drawn: {figures}\n{}", &dom[..dom.len().min(3000)]);
    assert!(dom.contains("front_axle_n") && dom.contains("rolls_without_slip"), "numbers missing");
    assert!(!dom.contains("<div class=\"error\">no answer"), "a fetch failed");
    assert_eq!(dom.matches("<div class=\"error\"></div>").count(), 7, "a panel answered with an error");
    assert_eq!(dom.matches("data-state=\"ready\"").count(), 7, "a panel is not ready");
    assert!(
        dom.contains("<iframe class=\"player\"") && dom.contains("<div class=\"plot\"><svg"),
        "no run shown"
    );
}

#[test]
fn explore_turns_away_connections_beyond_its_limit() {
    let server = Server::start();
    // Sixteen connections that send nothing hold every slot (each until it closes).
    let idle: Vec<TcpStream> = (0..16).map(|_| TcpStream::connect(&server.addr).unwrap()).collect();
    // The next is answered 503 at once, before it sends anything.
    let mut turned_away = TcpStream::connect(&server.addr).unwrap();
    turned_away.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    let mut reply = String::new();
    turned_away.read_to_string(&mut reply).unwrap();
    assert!(reply.starts_with("HTTP/1.1 503 "), "{reply}");
    assert!(reply.contains("too many connections"), "{reply}");
    drop(idle);
}

/// The bmw-320i's distance from the CG to the rear axle [m] (its preset file).
const BMW_CG_TO_REAR: f64 = 1.4227170936;

/// Runs `/api/simulate?query` and checks the answer against `vdyn simulate` on the scenario file
/// (and vehicle file) the answer carries: the same summary as its `--json`, the same player page
/// as its `--animate`, the same plot as `vdyn plot` of its run file.
fn simulate_same_as_command(server: &Server, query: &str, name: &str) -> Value {
    let (status, body) = server.get(&format!("/api/simulate?{query}"));
    assert_eq!(status, 200, "{query}: {body}");
    let answer: Value = serde_json::from_str(&body).unwrap();
    let dir = scratch(name);
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, answer["scenario"].as_str().unwrap()).unwrap();
    if let Some(vehicle) = answer["vehicle_file"].as_str() {
        std::fs::write(dir.join("vehicle.toml"), vehicle).unwrap();
    }
    let (page, run) = (dir.join("page.html"), dir.join("run.csv"));
    let summary: Value = serde_json::from_str(&text(&[
        "simulate".as_ref(),
        scenario.as_os_str(),
        "--json".as_ref(),
        "--animate".as_ref(),
        page.as_os_str(),
        "-o".as_ref(),
        run.as_os_str(),
    ]))
    .unwrap();
    assert_eq!(answer["summary"], summary, "{query}");
    assert_eq!(
        answer["player"].as_str().unwrap(),
        std::fs::read_to_string(&page).unwrap(),
        "{query}: player"
    );
    let rows = std::fs::read_to_string(&run).unwrap().lines().filter(|l| !l.starts_with('#')).count() - 1;
    assert_eq!(answer["rows"], rows, "{query}");
    let plot = dir.join("plot.svg");
    let title = format!("vdyn simulate: model {} on {}", summary["model"].as_str().unwrap(), "bmw-320i");
    text(&[
        "plot".as_ref(),
        run.as_os_str(),
        "-o".as_ref(),
        plot.as_os_str(),
        "--size".as_ref(),
        "1000x760".as_ref(),
        "--title".as_ref(),
        title.as_ref(),
    ]);
    assert_eq!(answer["plot"].as_str().unwrap(), std::fs::read_to_string(&plot).unwrap(), "{query}: plot");
    answer
}

#[test]
fn explore_simulates_as_vdyn_simulate_does() {
    let server = Server::start();
    // The kinematic single-track model after a step steer: yaw rate r = v tan δ / L (CommonRoad
    // ks, the rear axle moving at v), exactly once the steer has settled.
    let (v, delta) = (20.0_f64, 2.0_f64.to_radians());
    let a = simulate_same_as_command(
        &server,
        "vehicle=bmw-320i&model=ks&maneuver=step-steer&speed=72%20km/h&steer=2deg",
        "explore-sim-ks",
    );
    let wheelbase = 1.1561957064 + BMW_CG_TO_REAR;
    // (The summary's final gain r/δ; its peak yaw rate is the CG's, which overshoots while the
    // steer ramps.)
    let r = a["summary"]["yaw_rate_gain_per_s"].as_f64().unwrap() * delta;
    assert!((r - v * delta.tan() / wheelbase).abs() < 1e-9, "yaw rate {r}");
    assert_eq!(a["vehicle_file"], Value::Null);
    assert_eq!(a["rows"], 4001);
    // A vehicle parameter moved: the CG 2 m behind the front axle makes the wheelbase longer.
    let b = simulate_same_as_command(
        &server,
        "vehicle=bmw-320i&model=ks&maneuver=step-steer&speed=72%20km/h&steer=2deg&vehicle.cg_to_front_axle=2m",
        "explore-sim-ks-long",
    );
    let r = b["summary"]["yaw_rate_gain_per_s"].as_f64().unwrap() * delta;
    assert!((r - v * delta.tan() / (2.0 + BMW_CG_TO_REAR)).abs() < 1e-9, "yaw rate {r}");
    assert!(b["scenario"].as_str().unwrap().contains("vehicle = \"vehicle.toml\""));
    // The driven maneuvers run too, with their course drawn.
    let c =
        simulate_same_as_command(&server, "model=st&maneuver=lane-change&speed=50km/h", "explore-sim-lane");
    assert_eq!(c["summary"]["cones_total"].as_u64().map(|n| n > 0), Some(true), "{}", c["summary"]);
    // Braking at 6 m/s² from 20 m/s stops within v²/2a = 33.3 m, and stands.
    let d = simulate_same_as_command(
        &server,
        "model=ks&maneuver=braking&speed=20m/s&decel=6m/s%5E2",
        "explore-sim-brake",
    );
    let distance = d["summary"]["distance_m"].as_f64().unwrap();
    assert!((distance - 20.0 * 20.0 / 12.0).abs() < 1e-3, "stopped after {distance} m");
    assert!(d["summary"]["final_speed_mps"].as_f64().unwrap().abs() < 1e-9, "{}", d["summary"]);
}

#[test]
fn explore_refuses_a_simulation_too_large_and_keeps_serving() {
    let server = Server::start();
    let error = |query: &str| {
        let (status, body) = server.get(&format!("/api/simulate?{query}"));
        assert_eq!(status, 400, "{query}: {}", &body[..body.len().min(300)]);
        let v: Value = serde_json::from_str(&body).unwrap();
        v["error"].as_str().unwrap().to_string()
    };
    let e = error("duration=1e9s");
    assert!(e.starts_with("duration: ") && e.contains("at most 60 s"), "{e}");
    let e = error("duration=60s&step=1e-9s");
    assert!(e.starts_with("step: ") && e.contains("at most 60000"), "{e}");
    let e = error("speed=warp9");
    assert!(e.starts_with("speed: ") && e.contains("warp9"), "{e}");
    let e = error("model=kst&vehicle=bmw-320i");
    assert!(e.contains("trailer"), "{e}");
    let e = error("vehicle.mass=-5kg");
    assert!(e.starts_with("vehicle.mass: ") && e.contains("mass"), "{e}");
    assert_eq!(server.get("/api/simulate?model=ks&duration=1s").0, 200);
}

/// The texts of an SVG's `<text>` elements, in order (as the browser's `textContent` of each).
fn svg_texts(svg: &str) -> Vec<String> {
    let options = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(svg, options).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.descendants().filter(|d| d.is_text()).filter_map(|d| d.text()).collect())
        .collect()
}

/// A panel's query (`k=v&…`, as `URLSearchParams` writes it) as the command's options.
fn query_args(query: &str) -> Vec<String> {
    query
        .split('&')
        .map(|pair| {
            let (k, v) = pair.split_once('=').unwrap();
            format!("--{k}={}", v.replace("%2C", ",").replace('+', " "))
        })
        .collect()
}

/// A result as the page's table lists it: `key` or `outer.inner`, without warnings and
/// explanation.
fn table_rows(result: &Value) -> Vec<(String, Value)> {
    let mut out = Vec::new();
    for (k, v) in result.as_object().unwrap() {
        if k == "warnings" || k == "explanation" {
            continue;
        }
        match v.as_object() {
            Some(inner) => out.extend(inner.iter().map(|(k2, v2)| (format!("{k}.{k2}"), v2.clone()))),
            None => out.push((k.clone(), v.clone())),
        }
    }
    out
}

/// Equal as JSON, numbers compared as f64 (the page writes 5.0 as 5).
fn same_value(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same_value(a, b))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same_value(v, w)))
        }
        _ => a == b,
    }
}

/// What a panel shows: its state, the query answered, its numbers, diagram texts, worked
/// solution and error.
const READ_PANEL: &str = "(name => {
  const s = document.getElementById('panel-' + name);
  const rows = {};
  for (const tr of s.querySelectorAll('table.numbers tr[data-key]')) rows[tr.dataset.key] = JSON.parse(tr.querySelector('td.v').dataset.value);
  const explanation = s.querySelector('pre.explanation');
  const scenario = s.querySelector('pre.scenario');
  return { state: s.dataset.state, query: s.dataset.query, rows,
    texts: [...s.querySelectorAll('.figure svg text, .plot svg text')].map(t => t.textContent),
    explanation: explanation ? explanation.textContent : null,
    scenario: scenario ? scenario.textContent : null,
    error: s.querySelector('.error').textContent };
})";

/// Moves an input of a panel as a user does: sets the slider (or the number field) and sends
/// its `input` event; or picks an option of a select and sends `change`.
fn set_input(b: &mut crate::cdp::Browser, panel: &str, key: &str, kind: &str, value: &str) {
    let selector = match kind {
        "select" => format!("#panel-{panel} select[name=\"{key}\"]"),
        _ => format!("#panel-{panel} label[data-key=\"{key}\"] input[type={kind}]"),
    };
    let event = if kind == "select" { "change" } else { "input" };
    let found = b.eval(&format!(
        "(() => {{ const e = document.querySelector({sel}); if (!e) return false; e.value = {value};
           e.dispatchEvent(new Event('{event}')); return true; }})()",
        sel = serde_json::to_string(&selector).unwrap(),
        value = serde_json::to_string(value).unwrap(),
    ));
    assert_eq!(found, Value::Bool(true), "no {selector} on the page");
}

/// Waits until `panel` shows the answer to a query containing `part`, in state `state`.
fn wait_panel(b: &mut crate::cdp::Browser, panel: &str, part: &str, state: &str) -> Value {
    b.wait_for(&format!(
        "(s => s && s.dataset.state === '{state}' && (s.dataset.query || '').includes({part}))(document.getElementById('panel-{panel}'))",
        part = serde_json::to_string(part).unwrap()
    ));
    b.eval(&format!("{READ_PANEL}('{panel}')"))
}

/// The numbers, diagram and worked solution a panel shows are those of the command run with the
/// panel's inputs.
fn assert_panel_is_the_command(shown: &Value, name: &str, dir: &std::path::Path) {
    let query = shown["query"].as_str().unwrap();
    let mut args = vec![name.to_string()];
    args.extend(query_args(query));
    let svg = dir.join(format!("{name}.svg"));
    args.extend(["--json".to_string(), "--diagram".to_string(), svg.display().to_string()]);
    let mut explained = args.clone();
    explained.push("--explain".to_string());
    let expected: Value =
        serde_json::from_str(&text(if name == "kinematics" { &args } else { &explained })).unwrap();
    let rows = shown["rows"].as_object().unwrap();
    let want = table_rows(&expected);
    assert_eq!(rows.len(), want.len(), "{name}: rows {rows:?}");
    for (k, v) in &want {
        assert!(same_value(&rows[k], v), "{name} {query}: {k} shows {} but the command says {v}", rows[k]);
    }
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(shown["texts"], json!(svg_texts(&drawn)), "{name}: the diagram is not the command's");
    match expected["explanation"].as_array() {
        Some(lines) => {
            let lines: Vec<&str> = lines.iter().map(|l| l.as_str().unwrap()).collect();
            assert_eq!(shown["explanation"], lines.join("\n"), "{name}: worked solution");
        }
        None => assert!(shown["explanation"].as_str().unwrap().contains("has no --explain"), "{name}"),
    }
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn explore_in_a_browser_follows_its_sliders_and_shows_errors() {
    let browser = crate::browser::browser();
    let server = Server::start();
    let dir = scratch("explore-cdp-panels");
    let mut b = crate::cdp::Browser::open(&browser, &format!("http://{}/#wheel", server.addr), &dir);
    for (panel, key, value, sent) in [
        ("wheel", "mass", "25", "mass=25"),
        ("loads", "ax", "-4.5", "ax=-4.5"),
        ("friction", "pull-angle", "45", "pull-angle=0.785398"),
        ("kinematics", "steer", "-12", "steer=-0.20943"),
    ] {
        let before = wait_panel(&mut b, panel, "", "ready");
        assert_panel_is_the_command(&before, panel, &dir);
        set_input(&mut b, panel, key, "range", value);
        let after = wait_panel(&mut b, panel, sent, "ready");
        assert_panel_is_the_command(&after, panel, &dir);
        assert_ne!(before["texts"], after["texts"], "{panel}: the diagram did not change");
        assert_ne!(before["rows"], after["rows"], "{panel}: the numbers did not change");
        assert_eq!(after["error"], "");
        if panel == "wheel" {
            // And the physics: on the level (incline 0) the ground carries the weight, N = m g.
            let normal = after["rows"]["normal_n"].as_f64().unwrap();
            assert!((normal - 25.0 * 9.81).abs() < 1e-9, "N = {normal}");
        }
    }
    // A bad value: the command's own one-line error, in the page; the panel recovers.
    set_input(&mut b, "wheel", "mass", "number", "-3");
    let shown = wait_panel(&mut b, "wheel", "mass=-3", "error");
    let mut args = vec!["wheel".to_string()];
    args.extend(query_args(shown["query"].as_str().unwrap()));
    let out = crate::util::vdyn().args(&args).output().unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(shown["error"].as_str().unwrap(), stderr.trim_end().trim_start_matches("error: "));
    assert!(
        shown["error"].as_str().unwrap().starts_with("--mass: `-3` must be positive"),
        "{}",
        shown["error"]
    );
    set_input(&mut b, "wheel", "mass", "number", "12");
    let shown = wait_panel(&mut b, "wheel", "mass=12", "ready");
    assert_eq!(shown["error"], "");
    assert_panel_is_the_command(&shown, "wheel", &dir);
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn explore_in_a_browser_resimulates_and_replays_the_run() {
    let browser = crate::browser::browser();
    let server = Server::start();
    let dir = scratch("explore-cdp-simulate");
    let mut b = crate::cdp::Browser::open(&browser, &format!("http://{}/#simulate", server.addr), &dir);
    wait_panel(&mut b, "simulate", "maneuver=step-steer", "ready");
    // The kinematic model at 72 km/h (20 m/s) after a 2° step steer: r = v tan δ / L.
    set_input(&mut b, "simulate", "model", "select", "ks");
    set_input(&mut b, "simulate", "speed", "range", "72");
    let shown = wait_panel(&mut b, "simulate", "model=ks&maneuver=step-steer&speed=20&", "ready");
    let (v, delta) = (20.0_f64, 2.0_f64.to_radians());
    let check = |shown: &Value, b: &mut crate::cdp::Browser, wheelbase: f64, name: &str| {
        // The summary shown is vdyn simulate's on the scenario (and vehicle) file the page shows.
        let scenario_text = shown["scenario"].as_str().unwrap();
        let (scenario, vehicle) = match scenario_text.split_once("\n# vehicle.toml:\n") {
            Some((s, v)) => (s, Some(v)),
            None => (scenario_text, None),
        };
        let case = dir.join(name);
        std::fs::create_dir_all(&case).unwrap();
        std::fs::write(case.join("scenario.toml"), scenario).unwrap();
        if let Some(v) = vehicle {
            std::fs::write(case.join("vehicle.toml"), v).unwrap();
        }
        let run = case.join("run.csv");
        let summary: Value = serde_json::from_str(&text(&[
            "simulate".as_ref(),
            case.join("scenario.toml").as_os_str(),
            "--json".as_ref(),
            "-o".as_ref(),
            run.as_os_str(),
        ]))
        .unwrap();
        let rows = shown["rows"].as_object().unwrap();
        for (k, want) in table_rows(&summary) {
            assert!(
                same_value(&rows[&k], &want),
                "{name}: {k} shows {} but vdyn simulate says {want}",
                rows[&k]
            );
        }
        let r = rows["yaw_rate_gain_per_s"].as_f64().unwrap() * delta;
        assert!((r - v * delta.tan() / wheelbase).abs() < 1e-9, "{name}: yaw rate {r}");
        // The player is fed with this run: its samples, and its last pose the run's last row.
        let player = b.wait_for(
            "(f => { const d = f && f.contentDocument; if (!d || d.documentElement.dataset.status !== 'ready') return null;
               // The frame's document is the page just given (not the one before it, still shown
               // until the new one is parsed).
               const embedded = d.getElementById('run-data').textContent;
               if (!f.srcdoc.includes(embedded)) return null;
               const data = JSON.parse(embedded);
               return { title: d.title, samples: data.samples, x: data.x[data.x.length - 1],
                        y: data.y[data.y.length - 1], yaw: data.yaw[data.yaw.length - 1],
                        errors: d.documentElement.dataset.errors || null }; })
             (document.querySelector('#panel-simulate iframe'))",
        );
        assert_eq!(player["title"], format!("vdyn simulate: model ks on bmw-320i"), "{name}");
        assert_eq!(player["errors"], Value::Null, "{name}: the player reports script errors");
        let csv = std::fs::read_to_string(&run).unwrap();
        let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let data: Vec<&str> = lines.collect();
        assert_eq!(player["samples"], data.len(), "{name}");
        assert_eq!(rows["rows"], data.len(), "{name}");
        let last: Vec<f64> = data.last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
        let col = |c: &str| last[header.iter().position(|h| *h == c).unwrap()];
        assert!((player["x"].as_f64().unwrap() - col("cg_x")).abs() <= 0.5e-4 + 1e-12, "{name}: {player}");
        assert!((player["y"].as_f64().unwrap() - col("cg_y")).abs() <= 0.5e-4 + 1e-12, "{name}: {player}");
        assert!(
            (player["yaw"].as_f64().unwrap() - col("heading")).abs() <= 0.5e-5 + 1e-12,
            "{name}: {player}"
        );
        // And the plots are vdyn plot's of the run.
        let plot = case.join("plot.svg");
        text(&[
            "plot".as_ref(),
            run.as_os_str(),
            "-o".as_ref(),
            plot.as_os_str(),
            "--size".as_ref(),
            "1000x760".as_ref(),
            "--title".as_ref(),
            "vdyn simulate: model ks on bmw-320i".as_ref(),
        ]);
        assert_eq!(
            shown["texts"],
            json!(svg_texts(&std::fs::read_to_string(&plot).unwrap())),
            "{name}: plot"
        );
    };
    check(&shown, &mut b, 1.1561957064 + BMW_CG_TO_REAR, "ks");
    // A vehicle parameter moved: the CG 2 m behind the front axle.
    set_input(&mut b, "simulate", "parameter", "select", "cg_to_front_axle");
    set_input(&mut b, "simulate", "value", "number", "2");
    let shown = wait_panel(&mut b, "simulate", "vehicle.cg_to_front_axle=2", "ready");
    check(&shown, &mut b, 2.0 + BMW_CG_TO_REAR, "ks-long");
    let png = b.screenshot();
    assert!(png.starts_with(b"\x89PNG") && png.len() > 10_000, "screenshot of {} bytes", png.len());
    std::fs::write(dir.join("simulate.png"), png).unwrap();
    // A run too long is refused in the page with the server's reason; the last run stays shown.
    set_input(&mut b, "simulate", "duration", "number", "600");
    let shown = wait_panel(&mut b, "simulate", "duration=600", "error");
    let (status, body) = server.get(&format!("/api/simulate?{}", shown["query"].as_str().unwrap()));
    assert_eq!(status, 400);
    let refused: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(shown["error"], refused["error"]);
    assert!(shown["error"].as_str().unwrap().starts_with("duration: 600 s is longer"), "{}", shown["error"]);
    assert!(!shown["texts"].as_array().unwrap().is_empty(), "the last run's plot is still shown");
}
