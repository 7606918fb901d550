//! A small client of the Chrome DevTools Protocol, enough to drive a page in headless Chromium:
//! the browser is started with `--remote-debugging-port=0` on the page, the page's target is found
//! through `/json/list`, and commands go over one WebSocket (RFC 6455, text frames, masked from
//! the client as the RFC requires). `Runtime.evaluate` with `awaitPromise` runs a script in the
//! page and returns its value; waiting is done in the page, by a promise that polls its condition
//! with a deadline and rejects, naming the condition, when the deadline passes.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// How long any one step may take before the test fails (a guard against a hang, not a wait).
const GUARD: Duration = Duration::from_secs(60);

/// A headless Chromium showing one page, killed when dropped.
pub struct Browser {
    socket: TcpStream,
    next_id: u64,
    // Last: killed after the socket is closed.
    _process: Process,
}

/// The browser's process, killed (and its profile removed) when dropped, also when starting it
/// fails half-way.
struct Process {
    child: Child,
    profile: std::path::PathBuf,
}

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

impl Browser {
    /// Starts `browser` on `url` with a fresh profile under `scratch_dir`, and connects to the page.
    pub fn open(browser: &Path, url: &str, scratch_dir: &Path) -> Browser {
        let profile = scratch_dir.join("cdp-profile");
        let _ = std::fs::remove_dir_all(&profile);
        let child = std::process::Command::new(browser)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--no-first-run",
                "--disable-sync",
                "--window-size=1280,1000",
                "--remote-debugging-port=0",
                "--remote-debugging-address=127.0.0.1",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        let mut process = Process { child, profile };
        // Chromium names its DevTools endpoint on standard error once it listens.
        let stderr = process.child.stderr.take().unwrap();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(at) = line.find("ws://") {
                    let _ = tx.send(line[at..].trim().to_string());
                }
            }
        });
        let Ok(endpoint) = rx.recv_timeout(GUARD) else {
            panic!("chromium did not open its DevTools endpoint within {GUARD:?}");
        };
        let host = endpoint.trim_start_matches("ws://").split('/').next().unwrap().to_string();
        let page = page_socket_path(&host);
        let socket = websocket(&host, &page);
        let mut b = Browser { socket, next_id: 0, _process: process };
        // Scripts are evaluated once the page has loaded, never in the blank page before it.
        b.call("Page.enable", json!({}));
        b.call("Page.navigate", json!({ "url": url }));
        b.event("Page.loadEventFired");
        b
    }

    /// Reads messages until the event `method` arrives.
    fn event(&mut self, method: &str) {
        loop {
            let message: Value = serde_json::from_str(&read_message(&mut self.socket)).unwrap();
            if message["method"] == method {
                return;
            }
        }
    }

    /// Sends a command and returns its result (events in between are skipped).
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        send_text(&mut self.socket, &json!({ "id": id, "method": method, "params": params }).to_string());
        loop {
            let message: Value = serde_json::from_str(&read_message(&mut self.socket)).unwrap();
            if message["id"] == id {
                if let Some(e) = message.get("error") {
                    panic!("{method}: {e}");
                }
                return message["result"].clone();
            }
        }
    }

    /// Evaluates `script` in the page (awaiting a promise) and returns its value; an exception is
    /// a failure with its text.
    pub fn eval(&mut self, script: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({ "expression": script, "awaitPromise": true, "returnByValue": true }),
        );
        if let Some(e) = r.get("exceptionDetails") {
            let text = e["exception"]["description"].as_str().or(e["text"].as_str()).unwrap_or("?");
            panic!("the page's script failed: {text}\nscript: {script}");
        }
        r["result"]["value"].clone()
    }

    /// Waits (in the page, at most 30 s) until the expression `condition` is truthy; returns its
    /// value. Fails naming the condition when it never holds.
    pub fn wait_for(&mut self, condition: &str) -> Value {
        let quoted = serde_json::to_string(condition).unwrap();
        self.eval(&format!(
            "new Promise((resolve, reject) => {{
               const deadline = performance.now() + 30000;
               (function poll() {{
                 let v;
                 try {{ v = ({condition}); }} catch (e) {{ v = undefined; }}
                 if (v) return resolve(v);
                 if (performance.now() > deadline) return reject(new Error('timed out waiting for ' + {quoted}));
                 setTimeout(poll, 20);
               }})();
             }})"
        ))
    }

    /// A PNG of the page as it is shown.
    pub fn screenshot(&mut self) -> Vec<u8> {
        let r =
            self.call("Page.captureScreenshot", json!({ "format": "png", "captureBeyondViewport": true }));
        decode_base64(r["data"].as_str().unwrap())
    }
}

/// The WebSocket path of the browser's page target (from `/json/list`).
fn page_socket_path(host: &str) -> String {
    let mut stream = TcpStream::connect(host).unwrap();
    stream.set_read_timeout(Some(GUARD)).unwrap();
    write!(stream, "GET /json/list HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap();
    // The head, then as many bytes as it says (the DevTools server keeps the connection open).
    let mut reader = BufReader::new(stream);
    let mut length = 0;
    loop {
        let mut line = String::new();
        reader.read_line(&mut line).expect("/json/list is answered");
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some((name, value)) = line.split_once(':')
            && name.eq_ignore_ascii_case("content-length")
        {
            length = value.trim().parse().unwrap();
        }
    }
    let mut bytes = vec![0_u8; length];
    reader.read_exact(&mut bytes).unwrap();
    let body = String::from_utf8(bytes).unwrap();
    let reply = &body;
    let targets: Value = serde_json::from_str(&body).unwrap_or_else(|e| panic!("/json/list: {e}: {reply}"));
    let page = targets
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["type"] == "page")
        .unwrap_or_else(|| panic!("no page target: {targets}"));
    let ws = page["webSocketDebuggerUrl"].as_str().unwrap();
    ws.trim_start_matches("ws://").split_once('/').map(|(_, p)| format!("/{p}")).unwrap()
}

/// Opens a WebSocket to `path` on `host`.
fn websocket(host: &str, path: &str) -> TcpStream {
    let mut stream = TcpStream::connect(host).unwrap();
    stream.set_read_timeout(Some(GUARD)).unwrap();
    write!(
        stream,
        "GET {path} HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
         Sec-WebSocket-Key: dmR5bi1leHBsb3JlLXRlc3Q=\r\nSec-WebSocket-Version: 13\r\n\r\n"
    )
    .unwrap();
    // The handshake's answer ends with a blank line; read it byte by byte so that no frame is
    // taken with it.
    let mut head = Vec::new();
    let mut byte = [0_u8; 1];
    while !head.ends_with(b"\r\n\r\n") {
        stream.read_exact(&mut byte).expect("the WebSocket handshake is answered");
        head.push(byte[0]);
    }
    let head = String::from_utf8_lossy(&head);
    assert!(head.starts_with("HTTP/1.1 101"), "WebSocket refused: {head}");
    stream
}

/// Sends one masked text frame.
fn send_text(stream: &mut TcpStream, text: &str) {
    let payload = text.as_bytes();
    let mut frame = vec![0x81_u8];
    match payload.len() {
        n if n < 126 => frame.push(0x80 | n as u8),
        n if n <= 0xffff => {
            frame.push(0x80 | 126);
            frame.extend_from_slice(&(n as u16).to_be_bytes());
        }
        n => {
            frame.push(0x80 | 127);
            frame.extend_from_slice(&(n as u64).to_be_bytes());
        }
    }
    let mask = [0x5a_u8, 0x13, 0xc7, 0x2e];
    frame.extend_from_slice(&mask);
    frame.extend(payload.iter().enumerate().map(|(i, b)| b ^ mask[i % 4]));
    stream.write_all(&frame).unwrap();
}

/// Reads one whole message (joining continuation frames), answering pings.
fn read_message(stream: &mut TcpStream) -> String {
    let mut message = Vec::new();
    loop {
        let mut head = [0_u8; 2];
        stream.read_exact(&mut head).expect("a frame from chromium within the guard");
        let (fin, opcode) = (head[0] & 0x80 != 0, head[0] & 0x0f);
        let len = match head[1] & 0x7f {
            126 => {
                let mut b = [0_u8; 2];
                stream.read_exact(&mut b).unwrap();
                u64::from(u16::from_be_bytes(b))
            }
            127 => {
                let mut b = [0_u8; 8];
                stream.read_exact(&mut b).unwrap();
                u64::from_be_bytes(b)
            }
            n => u64::from(n),
        };
        let mut payload = vec![0_u8; usize::try_from(len).unwrap()];
        stream.read_exact(&mut payload).unwrap();
        match opcode {
            0x8 => panic!("chromium closed the DevTools connection"),
            0x9 => {
                // Ping: answer with a pong carrying the same data.
                let mask = [0_u8; 4];
                let mut pong = vec![0x8a_u8, 0x80 | payload.len() as u8];
                pong.extend_from_slice(&mask);
                pong.extend_from_slice(&payload);
                stream.write_all(&pong).unwrap();
            }
            0xa => {}
            _ => {
                message.extend_from_slice(&payload);
                if fin {
                    return String::from_utf8(message).unwrap();
                }
            }
        }
    }
}

/// Decodes standard base64 (the screenshot's data).
fn decode_base64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let digits: Vec<u8> = text.bytes().filter(|&c| c != b'=').map(value).collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n = chunk.iter().enumerate().fold(0_u32, |n, (i, &d)| n | (u32::from(d) << (18 - 6 * i)));
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    out
}
