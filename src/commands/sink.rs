//! Where a statics or kinematics command's answer goes: the terminal (its table or `--json`, and
//! the `--diagram` file), or memory, for `vdyn explore`, which serves the same JSON and figure.

use super::diagram::DiagramArg;
use super::statics_common::Explain;
use crate::output::{json_text, print, with_warnings};
use anyhow::Result;
use serde::Serialize;
use vdyn_viz::diagram::Figure;

/// The answer of one command, kept in memory: its `--json` value (when `--json` was asked), its
/// worked solution (when `--explain` was asked) and its diagram (always drawn).
#[derive(Default)]
pub struct Collected {
    /// The text `--json` prints (without the `explanation` that `--explain` adds to it).
    pub json: Option<String>,
    /// The lines of the worked solution, as `--json --explain` lists them under `explanation`.
    pub explanation: Option<Vec<String>>,
    /// The figure `--diagram` writes.
    pub figure: Option<Figure>,
}

/// The destination of a command's answer.
pub enum Sink {
    /// Standard output and the `--diagram` file.
    Terminal,
    /// Memory.
    Collect(Collected),
}

impl Sink {
    /// The diagram: written to `--diagram` on the terminal (drawn only then), kept when collecting.
    pub fn diagram(&mut self, arg: &DiagramArg, draw: impl FnOnce() -> Figure) -> Result<()> {
        match self {
            Sink::Terminal => arg.write(draw),
            Sink::Collect(c) => {
                c.figure = Some(draw());
                Ok(())
            }
        }
    }

    /// A value as the command's `--json` prints it.
    pub fn json<T: Serialize>(&mut self, value: &T) -> Result<()> {
        let text = json_text(value)?;
        match self {
            Sink::Terminal => print(&text),
            Sink::Collect(c) => {
                c.json = Some(text);
                Ok(())
            }
        }
    }

    /// Text for the terminal (the table); nothing is kept when collecting.
    pub fn text(&mut self, text: &str) -> Result<()> {
        match self {
            Sink::Terminal => print(text),
            Sink::Collect(_) => Ok(()),
        }
    }

    /// A result as JSON (with its `warnings` list, and `explanation` lines when asked) or as the
    /// explanation then the table. The table should already carry the warnings in words
    /// ([`crate::output::Table::warnings`]).
    pub fn emit<T: Serialize>(
        &mut self,
        json: bool,
        value: &T,
        explain: Option<&Explain>,
        table: String,
        warnings: &[String],
    ) -> Result<()> {
        crate::finite::ensure_finite(value)?;
        if let (Sink::Collect(c), true) = (&mut *self, json) {
            // Kept apart, so that the JSON is the command's `--json` to the byte.
            c.explanation = explain.map(|e| e.lines().to_vec());
            let v = with_warnings(value, warnings)?;
            return self.json(&v);
        }
        if json {
            let mut v = with_warnings(value, warnings)?;
            if let (Some(e), Some(obj)) = (explain, v.as_object_mut()) {
                obj.insert("explanation".into(), serde_json::json!(e.lines()));
            }
            return self.json(&v);
        }
        let mut text = String::new();
        if let Some(e) = explain {
            text.push_str(&e.render());
        }
        text.push_str(&table);
        self.text(&text)
    }
}
