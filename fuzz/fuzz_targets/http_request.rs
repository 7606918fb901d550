//! Fuzz the request parser of `vdyn explore`: any bytes, read as a request head (at once and in
//! pieces) and parsed, must keep the parser's invariants (`check_invariants`) and never panic.
//! The parser is std only and lives in the command-line tool; it is included here as it is.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[allow(dead_code)]
#[path = "../../src/commands/explore/http.rs"]
mod http;

fuzz_target!(|data: &[u8]| {
    http::check_invariants(data);
});
