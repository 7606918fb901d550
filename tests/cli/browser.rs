//! The animation in a real browser: Debian's `chromium`, headless, opens the page that
//! `vdyn animate` writes and we read back from the DOM what it drew.
//!
//! Oracle: a steady turn at constant speed, whose pose at any time is known in closed form
//! (`viz_support::Circle`). Opening the page at `?t=` the end time must put the vehicle at the
//! run's final position and heading; at a time between two embedded frames, at the closed-form
//! pose to within the chord error of linear interpolation.
//!
//! The package's build script looks for the browser (`VDYN_CHROMIUM`, else `chromium` or
//! `chromium-browser` on `PATH`): without one, `cargo test` lists these tests as ignored, with the
//! reason. In CI (`CI=true`) they always run, and a missing browser fails them by name, as it
//! does under `cargo test -- --include-ignored`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::util::vdyn;
use crate::viz_support::{
    BMW_CG_TO_REAR, BMW_WHEELBASE, COURSE_JSON, Circle, ks_turn_cg_pose, last_row, scratch,
    straight_with_trailer_csv,
};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Duration;
use wait_timeout::ChildExt;

/// The browser, looked up as the build script looks it up.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("VDYN_CHROMIUM") {
        let p = PathBuf::from(p);
        return p.is_file().then_some(p);
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// The browser, or a failure that says why there is none (the build script found one, or runs
/// in CI, or the test was asked for with `--include-ignored`).
pub(crate) fn browser() -> PathBuf {
    chromium().unwrap_or_else(|| {
        panic!(
            "chromium is not installed, so the browser test cannot run: install it (`apt-get install \
             -y chromium`, as .ci/run does) or name it with VDYN_CHROMIUM"
        )
    })
}

/// Loads `url` in headless chromium and returns the DOM after load, with a 60 s guard.
pub(crate) fn dump_dom(browser: &Path, url: &str, scratch_dir: &Path) -> String {
    let profile =
        scratch_dir.join(format!("profile-{}", url.len() ^ url.bytes().map(usize::from).sum::<usize>()));
    let _ = std::fs::remove_dir_all(&profile);
    let out_path = scratch_dir.join("dom.html");
    let out_file = std::fs::File::create(&out_path).unwrap();
    let mut child = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            "--disable-sync",
            "--disable-quic",
            "--window-size=1280,800",
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(url)
        .stdin(Stdio::null())
        .stdout(out_file)
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    match child.wait_timeout(Duration::from_secs(60)).unwrap() {
        Some(status) => assert!(status.success(), "chromium exited with {status} on {url}"),
        None => {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 60 s on {url}");
        }
    }
    let _ = std::fs::remove_dir_all(&profile);
    std::fs::read_to_string(&out_path).unwrap()
}

/// The attributes of the first start tag `<tag` (or `<tag ` with `id="..."`) in a serialised DOM.
fn attrs(dom: &str, start: &str) -> HashMap<String, String> {
    let at = dom
        .find(start)
        .unwrap_or_else(|| panic!("`{start}` not in the DOM:\n{}", &dom[..dom.len().min(2000)]));
    let tag = &dom[at..at + dom[at..].find('>').unwrap()];
    let mut map = HashMap::new();
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq].rsplit(|c: char| c.is_whitespace()).next().unwrap().to_string();
        let after = &rest[eq + 2..];
        let end = after.find('"').unwrap();
        map.insert(name, after[..end].replace("&amp;", "&"));
        rest = &after[end + 1..];
    }
    map
}

struct Shown {
    root: HashMap<String, String>,
    pose: HashMap<String, String>,
}

impl Shown {
    fn num(&self, key: &str) -> f64 {
        self.pose.get(key).unwrap_or_else(|| panic!("pose has no {key}: {:?}", self.pose)).parse().unwrap()
    }
    fn assert_healthy(&self) {
        assert_eq!(self.root.get("data-status").map(String::as_str), Some("ready"), "{:?}", self.root);
        assert!(!self.root.contains_key("data-errors"), "script errors: {:?}", self.root);
        let painted: usize = self.root["data-painted"].parse().unwrap();
        assert!(painted > 1000, "canvas looks blank: {painted} painted sample pixels");
    }
}

fn open(browser: &Path, page: &Path, suffix: &str, dir: &Path) -> Shown {
    let url = format!("file://{}{suffix}", page.canonicalize().unwrap().display());
    let dom = dump_dom(browser, &url, dir);
    Shown { root: attrs(&dom, "<html"), pose: attrs(&dom, "<output id=\"pose\"") }
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn animate(dir: &Path, csv_name: &str, csv: &str, extra: &[&str]) -> PathBuf {
    let csv_path = dir.join(csv_name);
    std::fs::write(&csv_path, csv).unwrap();
    let html = dir.join(csv_name.replace(".csv", ".html"));
    let out = vdyn().arg("animate").arg(&csv_path).arg("-o").arg(&html).args(extra).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    html
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_shows_the_final_pose_at_the_end_time() {
    let browser = browser();
    let dir = scratch("browser-end");
    // 12 s at 1 kHz: ψ(T) = 6 rad, past a full turn's fold at ±π in the CSV.
    let circle = Circle { r: 20.0, v: 10.0 };
    let end = 12.0;
    let page = animate(&dir, "circle.csv", &circle.csv(end, 1e-3, 0.12), &[]);
    let (x, y, psi) = circle.pose(end);
    for suffix in [format!("?t={end}"), format!("#t={end}"), "?t=1000".to_string()] {
        let shown = open(&browser, &page, &suffix, &dir);
        shown.assert_healthy();
        assert!((shown.num("data-t") - end).abs() < 1e-9, "{suffix}: t {:?}", shown.pose);
        // The embedded data are rounded to 0.1 mm and 10 µrad.
        assert!((shown.num("data-cg-x") - x).abs() < 1e-4, "{suffix}: x {} vs {x}", shown.num("data-cg-x"));
        assert!((shown.num("data-cg-y") - y).abs() < 1e-4, "{suffix}: y {} vs {y}", shown.num("data-cg-y"));
        assert!(
            wrap(shown.num("data-yaw") - psi).abs() < 1e-5,
            "{suffix}: yaw {} vs {psi}",
            shown.num("data-yaw")
        );
        assert!((shown.num("data-steer") - 0.12).abs() < 1e-5);
    }
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_interpolates_between_frames_and_starts_at_zero() {
    let browser = browser();
    let dir = scratch("browser-mid");
    let circle = Circle { r: 20.0, v: 10.0 };
    let page = animate(&dir, "circle.csv", &circle.csv(8.0, 1e-3, 0.12), &[]);
    // 3.21 s lies between the 50 frames/s samples at 3.20 and 3.22 s. Linear interpolation along a
    // chord of Δψ = ωΔt = 0.01 rad errs by at most R(1 − cos(Δψ/2)) = 0.25 mm in position.
    let t = 3.21;
    let shown = open(&browser, &page, &format!("?t={t}"), &dir);
    shown.assert_healthy();
    let (x, y, psi) = circle.pose(t);
    let chord = circle.r * (1.0 - (0.5 * circle.omega() * 0.02).cos());
    assert!((shown.num("data-cg-x") - x).abs() < chord + 1e-4, "x {} vs {x}", shown.num("data-cg-x"));
    assert!((shown.num("data-cg-y") - y).abs() < chord + 1e-4, "y {} vs {y}", shown.num("data-cg-y"));
    assert!(wrap(shown.num("data-yaw") - psi).abs() < 1e-5);
    // Before the start: clamped to the first sample, the origin heading east.
    let shown = open(&browser, &page, "?t=-5", &dir);
    assert!(shown.num("data-cg-x").abs() < 1e-9 && shown.num("data-cg-y").abs() < 1e-9);
    assert!(shown.num("data-yaw").abs() < 1e-9);
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_plays_a_trailer_run_with_a_course_without_errors() {
    let browser = browser();
    let dir = scratch("browser-trailer");
    let course = dir.join("course.json");
    std::fs::write(&course, COURSE_JSON).unwrap();
    let page = animate(
        &dir,
        "truck.csv",
        &straight_with_trailer_csv(5.0, 0.01, 8.0, 0.2),
        &["--course", course.to_str().unwrap()],
    );
    // No ?t=: the page starts playing by itself.
    let shown = open(&browser, &page, "", &dir);
    shown.assert_healthy();
    assert!((shown.num("data-hitch") - 0.2).abs() < 1e-9);
    let shown = open(&browser, &page, "?t=5", &dir);
    shown.assert_healthy();
    assert!((shown.num("data-cg-x") - 40.0).abs() < 1e-4);
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_check_detects_a_script_error() {
    // The "no script error" check above must be able to fail: a page with a broken script reports it.
    let browser = browser();
    let dir = scratch("browser-error");
    let page = animate(&dir, "circle.csv", &Circle { r: 20.0, v: 10.0 }.csv(2.0, 0.01, 0.1), &[]);
    let html = std::fs::read_to_string(&page).unwrap();
    let broken = dir.join("broken.html");
    std::fs::write(&broken, html.replace("</body>", "<script>notDefinedAnywhere();</script></body>"))
        .unwrap();
    let shown = open(&browser, &broken, "?t=1", &dir);
    assert_eq!(shown.root.get("data-errors").map(String::as_str), Some("1"), "{:?}", shown.root);
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_controls_scrub_switch_camera_and_play() {
    let browser = browser();
    let dir = scratch("browser-controls");
    let circle = Circle { r: 20.0, v: 10.0 };
    let page = animate(&dir, "circle.csv", &circle.csv(8.0, 1e-3, 0.12), &[]);
    // A user's actions, scripted: drag the slider to 4 s, switch the camera, pick 4x, play for
    // half a second, pause. Results go into data- attributes of the root element.
    let actions = r#"<script>
window.addEventListener("load", function () {
  var root = document.documentElement, pose = document.getElementById("pose");
  var slider = document.getElementById("time");
  slider.value = "4"; slider.dispatchEvent(new Event("input"));
  root.setAttribute("data-after-scrub", pose.getAttribute("data-t"));
  root.setAttribute("data-x-after-scrub", pose.getAttribute("data-cg-x"));
  var camera = document.getElementById("camera");
  camera.click();
  root.setAttribute("data-camera", camera.textContent);
  var rate = document.getElementById("rate");
  rate.value = "4"; rate.dispatchEvent(new Event("change"));
  var play = document.getElementById("play");
  var started = performance.now();
  play.click();
  root.setAttribute("data-play-label", play.textContent);
  setTimeout(function () {
    root.setAttribute("data-elapsed-ms", String(performance.now() - started));
    play.click();
    root.setAttribute("data-after-play", pose.getAttribute("data-t"));
    root.setAttribute("data-pause-label", play.textContent);
  }, 500);
});
</script></body>"#;
    let html = std::fs::read_to_string(&page).unwrap();
    let scripted = dir.join("scripted.html");
    std::fs::write(&scripted, html.replace("</body>", actions)).unwrap();
    let shown = open(&browser, &scripted, "?t=1", &dir);
    shown.assert_healthy();
    let r = |k: &str| shown.root.get(k).unwrap_or_else(|| panic!("{k} missing: {:?}", shown.root)).clone();
    assert_eq!(r("data-after-scrub").parse::<f64>().unwrap(), 4.0);
    let (x4, _, _) = circle.pose(4.0);
    assert!((r("data-x-after-scrub").parse::<f64>().unwrap() - x4).abs() < 1e-3);
    assert_eq!(r("data-camera"), "Camera: whole path");
    assert_eq!(r("data-play-label"), "Pause");
    assert_eq!(r("data-pause-label"), "Play");
    // Playing at 4x for the elapsed (page) time moves the clock by at most 4x that time, and,
    // frames being at most a timer period apart, by clearly more than real time (1x).
    let after = r("data-after-play").parse::<f64>().unwrap();
    let elapsed = r("data-elapsed-ms").parse::<f64>().unwrap() / 1000.0;
    assert!(elapsed >= 0.5, "{elapsed}");
    let advance = after - 4.0;
    assert!(advance <= 4.0 * elapsed + 1e-6, "played {advance} s in {elapsed} s at 4x");
    // (The run ends 4 s after the start point: the clock stops there.)
    assert!(advance >= (2.0 * elapsed).min(4.0), "played only {advance} s in {elapsed} s at 4x");
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_demo_lane_change_ends_where_the_run_ends() {
    let browser = browser();
    let dir = scratch("browser-demo");
    let out = vdyn().args(["demo", "--out-dir"]).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let end = last_row(&std::fs::read_to_string(dir.join("lane-change.csv")).unwrap());
    let page = dir.join("lane-change.html");
    let shown = open(&browser, &page, &format!("?t={}", end["t"]), &dir);
    shown.assert_healthy();
    assert!((shown.num("data-cg-x") - end["cg_x"]).abs() < 1e-4);
    assert!((shown.num("data-cg-y") - end["cg_y"]).abs() < 1e-4);
    assert!(wrap(shown.num("data-yaw") - end["heading"]).abs() < 1e-5);
    // Opened without ?t= it plays by itself, without errors.
    open(&browser, &page, "", &dir).assert_healthy();
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_simulated_steady_turn_ends_at_the_closed_form_pose() {
    let browser = browser();
    let dir = scratch("browser-ks");
    let page = dir.join("ks.html");
    let out = vdyn()
        .args(["simulate", "--model", "ks", "--vehicle", "bmw-320i", "--init", "0,0,0.1,10,0,0,0"])
        .args(["--input", "0,0", "--duration", "3", "--animate"])
        .arg(&page)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let shown = open(&browser, &page, "?t=3", &dir);
    shown.assert_healthy();
    let (x, y, psi) = ks_turn_cg_pose(BMW_WHEELBASE, BMW_CG_TO_REAR, 0.1, 10.0, 3.0);
    assert!((shown.num("data-cg-x") - x).abs() < 1e-4, "x {} vs {x}", shown.num("data-cg-x"));
    assert!((shown.num("data-cg-y") - y).abs() < 1e-4, "y {} vs {y}", shown.num("data-cg-y"));
    assert!(wrap(shown.num("data-yaw") - psi).abs() < 1e-5);
    assert!((shown.num("data-steer") - 0.1).abs() < 1e-9, "the front wheels turn with the steer angle");
}

#[test]
#[cfg_attr(
    not(vdyn_chromium),
    ignore = "chromium not found (apt-get install chromium, or set VDYN_CHROMIUM)"
)]
fn browser_simulated_truck_settles_at_the_steady_hitch_angle() {
    let browser = browser();
    let dir = scratch("browser-kst");
    // Through the run file: `vdyn animate` takes the truck and its trailer from the file's
    // metadata, with no --vehicle.
    let run = dir.join("kst.csv");
    let page = dir.join("kst.html");
    let out = vdyn()
        .args(["simulate", "--model", "kst", "--vehicle", "semi-trailer-truck", "--state", "0,0,0.1,8,0,0"])
        .args(["--input", "0,0", "--duration", "20", "-o"])
        .arg(&run)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = vdyn().arg("animate").arg(&run).arg("-o").arg(&page).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let shown = open(&browser, &page, "?t=20", &dir);
    shown.assert_healthy();
    // The trailer's readout row is shown only when the vehicle drawn has a trailer.
    assert!(shown.pose.contains_key("data-hitch"), "the trailer is drawn: {:?}", shown.pose);
    // On-axle trailer in a steady turn (CommonRoad kst, hitch rate zero): sin α = −l_t tan δ / L,
    // with tractor wheelbase L = 3.6 m and trailer wheelbase l_t = 8.1 m; after 20 s at 8 m/s the
    // transient (rate v cos α / l_t ≈ 1/s) has died out.
    let steady = -(8.1 * 0.1f64.tan() / 3.6).asin();
    assert!((shown.num("data-hitch") - steady).abs() < 1e-4, "hitch {} vs {steady}", shown.num("data-hitch"));
    // The tractor's heading: ψ = v tan δ / L · t.
    let psi = 8.0 * 0.1f64.tan() / 3.6 * 20.0;
    assert!(wrap(shown.num("data-yaw") - psi).abs() < 1e-4);
}
