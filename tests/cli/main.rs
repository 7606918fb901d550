//! End-to-end tests of the `vdyn` command-line tool, linked as one test binary
//! (`cargo test --test cli`; one area: `cargo test --test cli sweep::`).
//!
//! One module per area of the tool; the helpers that run the binary and check its output are in
//! `util`, the closed-form runs that the animation and plot tests draw in `viz_support`.

mod util;
mod viz_support;

mod browser;
mod cdp;
mod diagram;
mod edge;
mod explore;
mod fmu;
mod foundation;
mod kinematics;
mod models;
mod no_panic;
mod performance;
mod presentation;
mod robust;
mod runfile;
mod simulate;
mod standstill;
mod statics;
mod sweep;
mod tire;
mod understeer;
mod viz;
