//! Replays the recorded fuzz corpora (`fuzz/corpus/`) through the parsers on stable Rust, so that
//! every input the fuzzers kept is checked by `cargo test` too: a finite value or an error, no panic.
//! (The corpus of `http_request`, the explorer's request parser in the command-line tool, is
//! replayed by a unit test beside that parser, `src/commands/explore/http.rs`.)

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "tests fail loudly on broken fixtures")]

use std::path::Path;
use vdyn::Vehicle;
use vdyn::units::{Dimension, UnitContext, parse_any, parse_quantity};

fn corpus(name: &str) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(name);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).expect("corpus file")).collect()
}

#[test]
fn unit_corpus_parses_to_finite_values_or_errors() {
    let inputs = corpus("units");
    assert!(inputs.len() >= 10, "the unit corpus is missing");
    let ctx = UnitContext::default();
    let mut parsed = 0;
    for data in inputs {
        let Ok(text) = std::str::from_utf8(&data) else { continue };
        for dim in Dimension::ALL {
            if let Ok(v) = parse_quantity(text, dim, &ctx) {
                assert!(v.is_finite(), "{text:?}");
                parsed += 1;
            }
        }
        if let Ok((v, _)) = parse_any(text, &ctx) {
            assert!(v.is_finite());
        }
    }
    assert!(parsed > 0);
}

#[test]
fn vehicle_corpus_gives_valid_vehicles_or_errors() {
    let inputs = corpus("vehicle_file");
    assert!(inputs.len() >= 4, "the vehicle corpus is missing");
    let mut ok = 0;
    for data in inputs {
        let Ok(text) = std::str::from_utf8(&data) else { continue };
        if let Ok(v) = Vehicle::from_toml(text, "corpus", &vdyn::UnitContext::default()) {
            assert!(v.wheelbase() > 0.0);
            ok += 1;
        }
    }
    assert!(ok >= 4, "the presets in the corpus must parse");
}

#[test]
fn scenario_corpus_gives_prepared_runs_or_errors() {
    use vdyn::sim::Scenario;
    let inputs = corpus("scenario_file");
    assert!(inputs.len() >= 6, "the scenario corpus is missing");
    let mut prepared = 0;
    for data in inputs {
        let Ok(text) = std::str::from_utf8(&data) else { continue };
        let Ok(scenario) = Scenario::from_toml(text, "corpus", &vdyn::UnitContext::default()) else {
            continue;
        };
        let Ok(vehicle) = Vehicle::preset(&scenario.vehicle) else { continue };
        if let Ok(p) = vdyn::sim::job::prepare(&scenario, &vehicle, "corpus") {
            assert!(p.spec.duration > 0.0 && p.spec.duration.is_finite());
            assert!(p.spec.solver.step > 0.0 && p.spec.solver.step.is_finite());
            prepared += 1;
        }
    }
    assert!(prepared >= 6, "the shipped scenarios in the corpus must prepare");
}

#[test]
fn tir_corpus_gives_tires_or_errors() {
    use vdyn::tire::{MagicFormula, TirFile, TireInput, TireModel};
    let inputs = corpus("tir_file");
    assert!(inputs.len() >= 14, "the .tir corpus is missing");
    let mut tires = 0;
    for data in inputs {
        let Ok(file) = TirFile::parse_bytes(&data, "corpus.tir") else { continue };
        let _ = file.units();
        if let Ok(t) = MagicFormula::from_tir(&file) {
            assert!(t.fnomin > 0.0 && t.unloaded_radius > 0.0);
            for (fz, kappa, alpha) in [(t.fnomin, 0.05, 0.05), (0.5 * t.fnomin, -0.2, -0.1), (0.0, 0.0, 0.0)]
            {
                let _ = t.evaluate(&TireInput::new(fz, kappa, alpha).with_camber(0.02));
            }
            tires += 1;
        }
    }
    assert!(tires >= 7, "the shipped files in the corpus must give tires");
}
