//! The HTTP/1.1 that `vdyn explore` speaks: one GET request per connection, its head read up to a
//! size limit and parsed strictly; the answer is sent with `Connection: close`.
//!
//! Self-contained (std only), so that the fuzz target `http_request` includes this file as it is
//! and checks `check_invariants` on any bytes; the unit tests replay its corpus on stable.

use std::io::Read;

/// The longest request head (request line and headers) read, in bytes.
pub const MAX_HEAD: usize = 16 * 1024;

/// A parsed request: its method, its decoded path and its decoded query pairs in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// The method (`GET`).
    pub method: String,
    /// The path, percent-decoded (`/api/loads`).
    pub path: String,
    /// The query's `key=value` pairs, percent-decoded with `+` as a space.
    pub query: Vec<(String, String)>,
    /// The `Host` header's value, if there is one.
    pub host: Option<String>,
}

/// Why no request could be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReadError {
    /// The head is longer than [`MAX_HEAD`].
    TooLarge,
    /// The connection closed (or failed) before the head ended.
    Incomplete,
}

/// Reads a request head, up to and including the blank line that ends it, at most [`MAX_HEAD`]
/// bytes. Any body is left unread (a GET has none).
pub fn read_head(stream: &mut impl Read) -> Result<Vec<u8>, ReadError> {
    let mut head = Vec::with_capacity(1024);
    let mut buf = [0_u8; 1024];
    loop {
        let n = match stream.read(&mut buf) {
            Ok(0) | Err(_) => return Err(ReadError::Incomplete),
            Ok(n) => n,
        };
        let searched_from = head.len().saturating_sub(3);
        head.extend_from_slice(&buf[..n]);
        if let Some(end) = find_end(&head[searched_from..]) {
            if searched_from + end > MAX_HEAD {
                return Err(ReadError::TooLarge);
            }
            head.truncate(searched_from + end);
            return Ok(head);
        }
        if head.len() > MAX_HEAD {
            return Err(ReadError::TooLarge);
        }
    }
}

/// The end of the head (just past `\r\n\r\n`), if it is in `bytes`.
fn find_end(bytes: &[u8]) -> Option<usize> {
    bytes.windows(4).position(|w| w == b"\r\n\r\n").map(|i| i + 4)
}

/// Parses a request head: `METHOD SP /target SP HTTP/1.x CRLF`, then header lines `Name: value`.
pub fn parse_head(head: &[u8]) -> Result<Request, String> {
    if head.len() > MAX_HEAD {
        return Err(format!("request head longer than {MAX_HEAD} bytes"));
    }
    let text = std::str::from_utf8(head).map_err(|_| "request head is not UTF-8".to_string())?;
    let mut lines = text.split("\r\n");
    let line = lines.next().unwrap_or_default();
    let parts: Vec<&str> = line.split(' ').collect();
    let [method, target, version] = parts.as_slice() else {
        return Err(format!("malformed request line `{}`", line.escape_debug()));
    };
    if method.is_empty() || !method.bytes().all(|b| b.is_ascii_uppercase()) {
        return Err(format!("malformed method `{}`", method.escape_debug()));
    }
    if *version != "HTTP/1.1" && *version != "HTTP/1.0" {
        return Err(format!("unsupported version `{}`; expected HTTP/1.1", version.escape_debug()));
    }
    if !target.starts_with('/') || target.bytes().any(|b| b <= b' ' || b == 0x7f) {
        return Err(format!("malformed target `{}`; expected a path starting with /", target.escape_debug()));
    }
    let mut host = None;
    for header in lines.take_while(|l| !l.is_empty()) {
        match header.split_once(':') {
            Some((name, value)) if !name.is_empty() && name.bytes().all(|b| b.is_ascii_graphic()) => {
                if name.eq_ignore_ascii_case("host") {
                    host = Some(value.trim().to_string());
                }
            }
            _ => return Err(format!("malformed header line `{}`", header.escape_debug())),
        }
    }
    let (path, query) = target.split_once('?').unwrap_or((target, ""));
    Ok(Request {
        method: (*method).to_string(),
        path: percent_decode(path, false)?,
        query: parse_query(query)?,
        host,
    })
}

/// Splits a query string into decoded `key=value` pairs (empty pieces skipped; a key without
/// `=` has the empty value).
pub fn parse_query(query: &str) -> Result<Vec<(String, String)>, String> {
    let mut pairs = Vec::new();
    for piece in query.split('&').filter(|p| !p.is_empty()) {
        let (key, value) = piece.split_once('=').unwrap_or((piece, ""));
        pairs.push((percent_decode(key, true)?, percent_decode(value, true)?));
    }
    Ok(pairs)
}

/// Decodes `%XX` escapes (and `+` as a space when `plus_is_space`, as in a query); the result
/// must be UTF-8.
pub fn percent_decode(text: &str, plus_is_space: bool) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'%' => {
                let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
                let byte = hex
                    .filter(|h| h.bytes().all(|b| b.is_ascii_hexdigit()))
                    .and_then(|h| u8::from_str_radix(h, 16).ok())
                    .ok_or_else(|| {
                        format!(
                            "bad percent escape in `{}`; expected %XX, two hex digits",
                            text.escape_debug()
                        )
                    })?;
                out.push(byte);
                i += 3;
            }
            b'+' if plus_is_space => {
                out.push(b' ');
                i += 1;
            }
            b => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8(out).map_err(|_| format!("`{}` does not decode to UTF-8", text.escape_debug()))
}

/// What must hold for any bytes a connection sends: reading and parsing end without a panic; the
/// head read is the start of the bytes, ends at their first blank line and is within
/// [`MAX_HEAD`], whether the bytes arrive at once or in pieces; a parsed request has an
/// upper-case method and a path starting with `/`. Panics when one of these fails.
#[cfg(any(test, fuzzing))]
pub fn check_invariants(data: &[u8]) {
    /// A stream that hands out `data` `piece` bytes at a time.
    struct Pieces<'a> {
        data: &'a [u8],
        piece: usize,
    }
    impl Read for Pieces<'_> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            let n = self.piece.min(buf.len()).min(self.data.len());
            buf[..n].copy_from_slice(&self.data[..n]);
            self.data = &self.data[n..];
            Ok(n)
        }
    }
    let whole = read_head(&mut Pieces { data, piece: usize::MAX });
    let piece = 1 + data.first().map_or(0, |b| usize::from(*b % 7));
    assert_eq!(read_head(&mut Pieces { data, piece }), whole, "read in pieces of {piece}");
    if let Ok(head) = &whole {
        assert!(data.starts_with(head) && head.len() <= MAX_HEAD);
        assert_eq!(find_end(head), Some(head.len()), "the head ends at the first blank line");
    }
    if let Ok(request) = parse_head(whole.as_deref().unwrap_or(data)) {
        assert!(request.path.starts_with('/'), "{request:?}");
        assert!(!request.method.is_empty() && request.method.bytes().all(|b| b.is_ascii_uppercase()));
    }
    if let Ok(text) = std::str::from_utf8(data) {
        for plus_is_space in [false, true] {
            if let Ok(decoded) = percent_decode(text, plus_is_space) {
                assert!(decoded.len() <= text.len());
            }
        }
        let _ = parse_query(text);
    }
}

/// The reason phrase of a status code the server sends.
fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        404 => "Not Found",
        405 => "Method Not Allowed",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        _ => "Internal Server Error",
    }
}

/// A complete response with `Connection: close`.
pub fn response(status: u16, content_type: &str, body: &[u8]) -> Vec<u8> {
    let mut out = format!(
        "HTTP/1.1 {status} {}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nConnection: close\r\n",
        reason(status),
        body.len()
    );
    if status == 405 {
        out.push_str("Allow: GET\r\n");
    }
    out.push_str("\r\n");
    let mut bytes = out.into_bytes();
    bytes.extend_from_slice(body);
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explore_parses_a_get_with_its_query() {
        let r = parse_head(b"GET /api/loads?vehicle=bmw-320i&ax=0.3g HTTP/1.1\r\nHost: x\r\n\r\n").unwrap();
        assert_eq!(r.method, "GET");
        assert_eq!(r.path, "/api/loads");
        assert_eq!(r.query, vec![("vehicle".into(), "bmw-320i".into()), ("ax".into(), "0.3g".into())]);
    }

    #[test]
    fn explore_decodes_percent_escapes_and_plus() {
        assert_eq!(percent_decode("100%20km%2Fh", true).unwrap(), "100 km/h");
        assert_eq!(percent_decode("a+b", true).unwrap(), "a b");
        assert_eq!(percent_decode("a+b", false).unwrap(), "a+b");
        assert_eq!(percent_decode("%C2%B0", true).unwrap(), "°");
        let q = parse_query("grade=-5deg&&force=1%2B2&flag&=x").unwrap();
        assert_eq!(
            q,
            vec![
                ("grade".into(), "-5deg".into()),
                ("force".into(), "1+2".into()),
                ("flag".into(), String::new()),
                (String::new(), "x".into()),
            ]
        );
    }

    #[test]
    fn explore_refuses_bad_escapes() {
        for bad in ["%", "%2", "%zz", "a%g1", "%FF", "%C3"] {
            let err = percent_decode(bad, true).unwrap_err();
            assert!(err.contains(bad), "{bad}: {err}");
        }
        assert!(parse_query("mass=%Q0").is_err());
    }

    #[test]
    fn explore_refuses_malformed_heads() {
        for bad in [
            &b""[..],
            b"\r\n\r\n",
            b"GET\r\n\r\n",
            b"GET / HTTP/1.1 extra\r\n\r\n",
            b"get / HTTP/1.1\r\n\r\n",
            b"GET api HTTP/1.1\r\n\r\n",
            b"GET / HTTP/2\r\n\r\n",
            b"GET / HTTP/1.1\r\nno colon\r\n\r\n",
            b"GET /%zz HTTP/1.1\r\n\r\n",
            b"GET /\xff HTTP/1.1\r\n\r\n",
        ] {
            assert!(parse_head(bad).is_err(), "{}", String::from_utf8_lossy(bad));
        }
    }

    #[test]
    fn explore_reads_a_head_up_to_its_limit() {
        let mut ok: &[u8] = b"GET / HTTP/1.1\r\nHost: x\r\n\r\nbody";
        assert_eq!(read_head(&mut ok).unwrap(), b"GET / HTTP/1.1\r\nHost: x\r\n\r\n");
        let mut cut: &[u8] = b"GET / HTTP/1.1\r\n";
        assert_eq!(read_head(&mut cut), Err(ReadError::Incomplete));
        let long = format!("GET /{} HTTP/1.1\r\n\r\n", "a".repeat(MAX_HEAD));
        assert_eq!(read_head(&mut long.as_bytes()), Err(ReadError::TooLarge));
    }

    #[test]
    fn explore_request_fuzz_corpus_keeps_the_invariants() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/http_request");
        let mut seen = 0;
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.unwrap().path();
            check_invariants(&std::fs::read(&path).unwrap());
            seen += 1;
        }
        assert!(seen >= 8, "the corpus of the http_request fuzz target is missing ({seen} files)");
    }

    #[test]
    fn explore_responses_close_the_connection() {
        let r = String::from_utf8(response(405, "text/plain", b"no")).unwrap();
        assert!(r.starts_with("HTTP/1.1 405 Method Not Allowed\r\n"), "{r}");
        assert!(r.contains("Connection: close\r\n") && r.contains("Allow: GET\r\n"), "{r}");
        assert!(
            r.ends_with(
                "Content-Length: 2\r\nCache-Control: no-store\r\nConnection: close\r\nAllow: GET\r\n\r\nno"
            ),
            "{r}"
        );
    }
}
