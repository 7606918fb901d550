//! `vdyn explore`: a local web page with the lecture's analyses as panels of sliders, each
//! answered by the same computation as its command (`--json` and `--diagram`), served on the
//! loopback interface only.

mod http;
mod simulate;

use super::sink::{Collected, Sink};
use anyhow::{Context, Result, bail};
use clap::{Args, FromArgMatches};
use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

/// The long `--help` text (set on the subcommand in `main`, where clap reads it).
pub const LONG_ABOUT: &str = "Serve the interactive explorer on this machine: a page with one panel per \
analysis (loads on two axles, limits, wheel, friction, kinematics, steering), each with its inputs \
as sliders and number fields, its diagram, its numbers and its worked solution (--explain), \
recomputed as the inputs move; and a simulation panel that re-runs a maneuver as the speed or a \
vehicle parameter moves and replays it in the animation player, with its plots.

The server listens on the loopback interface only (127.0.0.1 or ::1; another address is refused) \
and opens no browser: it prints `vdyn explore: serving http://127.0.0.1:PORT/ (Ctrl-C stops)` on \
standard error and the address alone on standard output, then serves until Ctrl-C. With --port 0 \
(the default) the system chooses a free port.

Routes (GET only):
  /                       the page, self-contained (no external scripts or fonts)
  /api/<analysis>?k=v&…   loads, limits, wheel, friction, kinematics or steering: the keys are the \
command's options without the leading -- (mass=10kg, force-height=0.6m), the values as on the \
command line; the answer is {\"result\": <the command's --json>, \"explanation\": [<the lines of \
its --explain>] (null for kinematics and steering, which have none), \"svg\": \"<its --diagram SVG>\"}, \
or status 400 with {\"error\": \"…\"} naming the key, the value and what was expected.
  /api/simulate?k=v&…     a run: vehicle (a preset), model, maneuver (step-steer, sine-with-dwell, \
lane-change, circle, braking), speed, duration, step, the maneuver's size (steer for the steering \
maneuvers, radius for circle, decel for braking) and vehicle.<parameter>=value for any key of a \
vehicle file (vehicle.mass=1500kg); at most 60 s and 60000 steps, and four runs at once (more are \
answered 503). The answer is {\"summary\": <vdyn \
simulate --json>, \"scenario\": \"<the scenario file that reproduces it>\", \"vehicle_file\": \"<the \
vehicle, when a parameter was changed>\", \"rows\": N, \"player\": \"<the vdyn animate page>\", \"plot\": \
\"<the vdyn plot SVG>\"}.";

/// Arguments of `vdyn explore`.
#[derive(Debug, Args)]
pub struct ExploreArgs {
    /// Port to listen on (0: one the system chooses, printed once bound).
    #[arg(long, default_value_t = 0)]
    port: u16,
    /// Address to listen on: a loopback address (127.0.0.1, ::1 or localhost).
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
}

/// The most connections answered at once; more are refused with 503 until one ends.
const MAX_CONNECTIONS: usize = 16;

/// How long a connection may take to send its request or read the answer.
const IO_LIMIT: Duration = Duration::from_secs(10);

/// The page, with the preset names put in where it says `/*PRESETS*/[]`.
const PAGE: &str = include_str!("page.html");

/// The analyses the explorer serves, by route name.
const ANALYSES: &[&str] = &["loads", "limits", "wheel", "friction", "kinematics", "steering"];

/// Options of the commands that the explorer does not take as keys: the output is its own, and it
/// writes no files.
const NOT_KEYS: &[&str] = &["json", "diagram", "help", "explain"];

/// The loopback address `host` names, or an error saying only loopback is served.
fn loopback(host: &str) -> Result<IpAddr> {
    let ip = match host {
        "localhost" => IpAddr::V4(Ipv4Addr::LOCALHOST),
        _ => host.trim_start_matches('[').trim_end_matches(']').parse::<IpAddr>().with_context(|| {
            format!("--host: `{host}` is not an IP address; expected 127.0.0.1, ::1 or localhost")
        })?,
    };
    if !ip.is_loopback() {
        bail!(
            "--host: `{host}` is not a loopback address; vdyn explore serves this machine only \
             (127.0.0.1, ::1 or localhost)"
        );
    }
    Ok(ip)
}

/// Runs `vdyn explore`: binds, prints the address, and serves until the process is stopped.
pub fn run(a: &ExploreArgs) -> Result<()> {
    let ip = loopback(&a.host)?;
    let listener = TcpListener::bind((ip, a.port))
        .with_context(|| format!("--port: cannot listen on {ip} port {}", a.port))?;
    let addr = listener.local_addr().context("reading the bound address")?;
    let url = format!("http://{addr}/");
    eprintln!("vdyn explore: serving {url} (Ctrl-C stops)");
    crate::output::print(&format!("{url}\n"))?;
    let page = Arc::new(page());
    let active = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(mut stream) = stream else { continue };
        if active.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
            active.fetch_sub(1, Ordering::SeqCst);
            let _ = stream.write_all(&error(503, "too many connections at once; try again"));
            // Take in what the request has sent so far (without waiting), so that closing does
            // not reset the connection before the answer is read.
            if stream.set_nonblocking(true).is_ok() {
                let _ = std::io::Read::read(&mut stream, &mut [0_u8; 4096]);
            }
            let _ = stream.shutdown(std::net::Shutdown::Write);
            continue;
        }
        let (page, slot) = (Arc::clone(&page), Slot(Arc::clone(&active)));
        // The slot is given back when the thread ends, however it ends, or when it cannot start.
        let _ = std::thread::Builder::new().name("explore".into()).spawn(move || {
            let _slot = slot;
            serve(stream, &page);
        });
    }
    Ok(())
}

/// One of the [`MAX_CONNECTIONS`] taken; given back when dropped.
struct Slot(Arc<AtomicUsize>);

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// The most simulations run at once (each takes up to a few seconds of one core); more are
/// answered 503 until one ends.
const MAX_SIMULATIONS: usize = 4;

/// The simulations running now.
static SIMULATIONS: AtomicUsize = AtomicUsize::new(0);

/// Runs `run` if fewer than [`MAX_SIMULATIONS`] are counted in `running`, counting it while it
/// runs (however it ends); `None` when as many are running already.
fn simulating<T>(running: &AtomicUsize, run: impl FnOnce() -> T) -> Option<T> {
    /// Given back when dropped.
    struct Counted<'a>(&'a AtomicUsize);
    impl Drop for Counted<'_> {
        fn drop(&mut self) {
            self.0.fetch_sub(1, Ordering::SeqCst);
        }
    }
    if running.fetch_add(1, Ordering::SeqCst) >= MAX_SIMULATIONS {
        running.fetch_sub(1, Ordering::SeqCst);
        return None;
    }
    let _counted = Counted(running);
    Some(run())
}

/// The vehicle parameters the simulation panel offers to move, by their key in a vehicle file.
const MOVABLE: &[&str] =
    &["mass", "yaw_inertia", "cg_to_front_axle", "cg_to_rear_axle", "cg_height", "wheel_radius"];

/// The page with the preset vehicles' names, their movable parameters, the models and the
/// maneuvers filled in.
fn page() -> String {
    let names: Vec<&str> = vdyn::vehicle::PRESETS.iter().map(|p| p.name).collect();
    let list = serde_json::to_string(&names).unwrap_or_else(|_| "[]".into());
    // Each preset's value of each movable parameter (SI), for the slider's range.
    let mut values = serde_json::Map::new();
    for name in &names {
        let Ok(vehicle) = vdyn::Vehicle::preset(name) else { continue };
        let Ok(serde_json::Value::Object(all)) = serde_json::to_value(&vehicle) else { continue };
        let kept = MOVABLE
            .iter()
            .filter_map(|k| all.get(*k).filter(|v| v.is_number()).map(|v| ((*k).to_string(), v.clone())));
        values.insert((*name).to_string(), serde_json::Value::Object(kept.collect()));
    }
    // The models a maneuver or the driver can steer and drive (not pm's or rigid6's raw inputs).
    use vdyn::models::InputRole;
    let models: Vec<&str> = vdyn::models::ModelKind::ALL
        .iter()
        .filter(|k| {
            k.info().input_roles.iter().all(|r| {
                matches!(r, InputRole::SteerRate | InputRole::SteerAngle | InputRole::LongitudinalAccel)
            })
        })
        .map(|k| k.name())
        .collect();
    let maneuvers: Vec<serde_json::Value> = simulate::MANEUVERS
        .iter()
        .map(|m| {
            serde_json::json!({
                "name": m.name, "description": m.description, "speed": m.speed,
                "duration": m.duration, "size": m.size.map(|(key, _, default)| (key, default)),
            })
        })
        .collect();
    let json = |v: serde_json::Value| v.to_string().replace('<', "\\u003c");
    PAGE.replace("/*PRESETS*/[]", &list)
        .replace("/*PARAMETERS*/{}", &json(serde_json::Value::Object(values)))
        .replace("/*MODELS*/[]", &json(serde_json::json!(models)))
        .replace("/*MANEUVERS*/[]", &json(serde_json::json!(maneuvers)))
}

/// Answers one connection: reads one request, writes one response, closes.
fn serve(mut stream: TcpStream, page: &str) {
    let _ = stream.set_read_timeout(Some(IO_LIMIT));
    let _ = stream.set_write_timeout(Some(IO_LIMIT));
    let answer = match http::read_head(&mut stream) {
        Ok(head) => match http::parse_head(&head) {
            // A defect that panics answers this request with 500; the server goes on serving.
            Ok(request) => std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| answer(&request, page)))
                .unwrap_or_else(|_| {
                    error(500, "vdyn explore failed on this request: a defect in vdyn, please report it")
                }),
            Err(why) => error(400, &why),
        },
        Err(http::ReadError::TooLarge) => {
            error(431, &format!("request head longer than {} bytes", http::MAX_HEAD))
        }
        Err(http::ReadError::Incomplete) => return,
    };
    let _ = stream.write_all(&answer).and_then(|()| stream.flush());
    let _ = stream.shutdown(std::net::Shutdown::Both);
}

/// A JSON error response `{"error": why}`.
fn error(status: u16, why: &str) -> Vec<u8> {
    let body = serde_json::json!({ "error": why.replace('\n', " ") }).to_string();
    http::response(status, "application/json", body.as_bytes())
}

/// The response to a parsed request.
fn answer(request: &http::Request, page: &str) -> Vec<u8> {
    if let Some(host) = &request.host
        && !addressed_here(host)
    {
        return error(
            400,
            &format!(
                "Host `{}` is not a loopback address; vdyn explore answers requests to 127.0.0.1, ::1 or localhost only",
                host.escape_debug()
            ),
        );
    }
    if request.method != "GET" {
        return error(405, &format!("method {} is not served; only GET", request.method));
    }
    if request.path == "/" {
        return http::response(200, "text/html; charset=utf-8", page.as_bytes());
    }
    match request.path.strip_prefix("/api/") {
        Some("simulate") => match simulating(&SIMULATIONS, || simulate::simulate(&request.query)) {
            None => error(
                503,
                &format!("{MAX_SIMULATIONS} simulations are running already; try again when one has ended"),
            ),
            Some(Ok(body)) => http::response(200, "application/json", body.as_bytes()),
            Some(Err(why)) => error(400, &why),
        },
        Some(name) if ANALYSES.contains(&name) => match analysis(name, &request.query) {
            Ok(body) => http::response(200, "application/json", body.as_bytes()),
            Err(why) => error(400, &why),
        },
        _ => error(
            404,
            &format!(
                "no such page `{}`; the analyses are /api/{}, and runs /api/simulate",
                request.path,
                ANALYSES.join(", /api/")
            ),
        ),
    }
}

/// True when a `Host` header (`127.0.0.1:8080`, `[::1]:8080`, `localhost`) names a loopback
/// address: a page elsewhere that makes its own name resolve here is not answered.
fn addressed_here(host: &str) -> bool {
    let name = match host.strip_prefix('[') {
        Some(rest) => rest.split_once(']').map_or(rest, |(inside, _)| inside),
        None => match host.rsplit_once(':') {
            Some((name, port)) if port.bytes().all(|b| b.is_ascii_digit()) => name,
            _ => host,
        },
    };
    loopback(name).is_ok()
}

/// The JSON answer of one analysis, `{"result": …, "svg": "…"}`, or the one-line error.
pub fn analysis(name: &str, query: &[(String, String)]) -> Result<String, String> {
    let mut words = vec!["--json".to_string()];
    for (key, value) in query {
        let flag_like = !key.is_empty()
            && !key.starts_with('-')
            && key.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-');
        if !flag_like || NOT_KEYS.contains(&key.as_str()) {
            return Err(format!(
                "{name}: `{}` is not an input of {name}; expected one of its options without --",
                key.escape_debug()
            ));
        }
        if key == "vehicle" {
            preset(value)?;
        }
        words.push(format!("--{key}={value}"));
    }
    use super::{friction, kinematics, limits, loads, steering, wheel};
    let collected = match name {
        "loads" => compute("loads", &words, loads::evaluate)?,
        "limits" => compute("limits", &words, limits::evaluate)?,
        "wheel" => compute("wheel", &words, wheel::evaluate)?,
        "friction" => compute("friction", &words, friction::evaluate)?,
        "kinematics" => compute("kinematics", &words, kinematics::evaluate)?,
        "steering" => compute("steering", &words, steering::evaluate)?,
        _ => return Err(format!("no analysis `{name}`")),
    };
    let (Some(result), Some(figure)) = (collected.json, collected.figure) else {
        return Err(format!("{name}: no diagram is drawn for these inputs"));
    };
    let svg = serde_json::to_string(&figure.to_svg()).map_err(|e| e.to_string())?;
    let explanation = serde_json::to_string(&collected.explanation).map_err(|e| e.to_string())?;
    Ok(format!("{{\"result\": {}, \"explanation\": {explanation}, \"svg\": {svg}}}\n", result.trim_end()))
}

/// The preset vehicle `name`, or the error saying that the explorer takes preset names only: a
/// page on this machine may send any text, and the explorer reads no file it is named.
fn preset(name: &str) -> Result<vdyn::Vehicle, String> {
    match vdyn::vehicle::PRESETS.iter().any(|p| p.name == name) {
        true => vdyn::Vehicle::preset(name).map_err(|e| format!("vehicle: {e}")),
        false => Err(format!(
            "vehicle: `{}` is not a preset; the explorer takes preset names only ({}); vehicle \
             files go to the command itself",
            name.escape_debug(),
            vdyn::vehicle::PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// Parses `words` as the options of command `name` and evaluates it into memory.
fn compute<A: Args + FromArgMatches>(
    name: &'static str,
    words: &[String],
    evaluate: fn(&A, &mut Sink) -> Result<()>,
) -> Result<Collected, String> {
    let command = crate::args::accept_negative_values(A::augment_args(clap::Command::new(name)))
        .no_binary_name(true)
        .disable_help_flag(true);
    // The worked solution, from the commands that write one.
    let mut words = words.to_vec();
    if command.get_arguments().any(|a| a.get_id() == "explain") {
        words.push("--explain".to_string());
    }
    let parsed = command.try_get_matches_from(&words).and_then(|m| A::from_arg_matches(&m)).map_err(|e| {
        let line = crate::one_line_usage_error(&e.to_string());
        line.strip_prefix("error: ").unwrap_or(&line).to_string()
    })?;
    let mut sink = Sink::Collect(Collected::default());
    evaluate(&parsed, &mut sink).map_err(|e| format!("{e:#}").replace('\n', " "))?;
    match sink {
        Sink::Collect(c) => Ok(c),
        Sink::Terminal => Err(format!("{name}: nothing was computed")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::Ipv6Addr;

    #[test]
    fn explore_serves_loopback_only() {
        assert_eq!(loopback("127.0.0.1").unwrap(), IpAddr::V4(Ipv4Addr::LOCALHOST));
        assert_eq!(loopback("localhost").unwrap(), IpAddr::V4(Ipv4Addr::LOCALHOST));
        assert_eq!(loopback("[::1]").unwrap(), IpAddr::V6(Ipv6Addr::LOCALHOST));
        for bad in ["0.0.0.0", "192.168.1.2", "::", "example.org"] {
            let err = format!("{:#}", loopback(bad).unwrap_err());
            assert!(err.contains("--host") && err.contains(bad), "{err}");
        }
    }

    #[test]
    fn explore_answers_requests_addressed_to_loopback_only() {
        for ok in ["127.0.0.1:8080", "127.0.0.1", "localhost:1", "[::1]:8080", "[::1]"] {
            assert!(addressed_here(ok), "{ok}");
        }
        for bad in ["evil.example:8080", "evil.example", "10.0.0.1:80", "[::]:80", ""] {
            assert!(!addressed_here(bad), "{bad}");
        }
        let r = http::parse_head(b"GET / HTTP/1.1\r\nHost: evil.example:8080\r\n\r\n").unwrap();
        let reply = String::from_utf8(answer(&r, "PAGE")).unwrap();
        assert!(reply.starts_with("HTTP/1.1 400 ") && reply.contains("evil.example"), "{reply}");
    }

    #[test]
    fn explore_names_the_key_of_a_bad_value() {
        let q = |k: &str, v: &str| vec![(k.to_string(), v.to_string())];
        let err = analysis("wheel", &[q("radius", "0.3m"), q("mass", "heavy")].concat()).unwrap_err();
        assert!(err.contains("--mass") && err.contains("heavy"), "{err}");
        let err = analysis("wheel", &q("diagram", "x.svg")).unwrap_err();
        assert!(err.contains("`diagram` is not an input of wheel"), "{err}");
        let err = analysis("friction", &q("colour", "red")).unwrap_err();
        assert!(err.contains("colour"), "{err}");
        let err = analysis("limits", &[q("vehicle", "/etc/passwd"), q("mu", "0.9")].concat()).unwrap_err();
        assert!(
            err.starts_with("vehicle: `/etc/passwd` is not a preset") && err.contains("bmw-320i"),
            "{err}"
        );
        assert!(analysis("limits", &[q("vehicle", "bmw-320i"), q("mu", "0.9")].concat()).is_ok());
    }

    #[test]
    fn explore_runs_a_few_simulations_at_once_only() {
        let running = AtomicUsize::new(0);
        // Each run started inside the one before it: the fifth finds four running.
        let nested = simulating(&running, || {
            simulating(&running, || {
                simulating(&running, || {
                    simulating(&running, || (running.load(Ordering::SeqCst), simulating(&running, || ())))
                })
            })
        });
        assert_eq!(nested, Some(Some(Some(Some((4, None))))));
        assert_eq!(running.load(Ordering::SeqCst), 0, "every slot is given back");
        // Also when a run panics.
        let caught = std::panic::catch_unwind(|| simulating(&running, || panic!("a defect")));
        assert!(caught.is_err());
        assert_eq!(running.load(Ordering::SeqCst), 0);
    }

    #[test]
    fn explore_routes() {
        let get = |path: &str| {
            let r = http::parse_head(format!("GET {path} HTTP/1.1\r\n\r\n").as_bytes()).unwrap();
            String::from_utf8(answer(&r, "PAGE")).unwrap()
        };
        assert!(get("/").starts_with("HTTP/1.1 200 OK\r\n") && get("/").ends_with("PAGE"));
        assert!(get("/nope").starts_with("HTTP/1.1 404 "));
        assert!(get("/api/simulate?maneuver=nope").starts_with("HTTP/1.1 400 "));
        assert!(get("/api/wheel?mass=-1kg&radius=0.3m").starts_with("HTTP/1.1 400 "));
        let ok = get("/api/wheel?mass=10kg&radius=0.3m");
        assert!(ok.starts_with("HTTP/1.1 200 OK\r\n"), "{ok}");
        let post = http::parse_head(b"POST / HTTP/1.1\r\n\r\n").unwrap();
        assert!(String::from_utf8(answer(&post, "")).unwrap().starts_with("HTTP/1.1 405 "));
        assert!(page().contains("\"bmw-320i\""));
        // The simulation panel offers the models a maneuver can drive, and every maneuver.
        assert!(page().contains(r#"const MODELS = ["ks","kst","st","stn","std","mb"];"#), "{}", page());
        for m in simulate::MANEUVERS {
            assert!(page().contains(&format!("\"name\":\"{}\"", m.name)), "{}", m.name);
        }
    }
}
