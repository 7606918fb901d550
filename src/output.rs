//! Renderers for results: aligned text tables with units, and JSON.

use anyhow::Result;
use serde::Serialize;
use std::io::Write;

/// A two- or three-column text table: quantity, value, unit; with optional section headings.
#[derive(Debug, Default)]
pub struct Table {
    title: String,
    rows: Vec<Row>,
}

#[derive(Debug)]
enum Row {
    Heading(String),
    Value { label: String, value: String, unit: String },
    Text { label: String, value: String },
    Note(String),
}

pub use vdyn::units::format_number as fmt_num;

impl Table {
    /// A table with a title line.
    pub fn new(title: impl Into<String>) -> Self {
        Table { title: title.into(), rows: Vec::new() }
    }

    /// Adds a section heading.
    pub fn heading(&mut self, text: impl Into<String>) -> &mut Self {
        self.rows.push(Row::Heading(text.into()));
        self
    }

    /// Adds a numeric row with its unit.
    pub fn num(&mut self, label: impl Into<String>, value: f64, unit: &str) -> &mut Self {
        self.rows.push(Row::Value { label: label.into(), value: fmt_num(value), unit: unit.to_string() });
        self
    }

    /// Adds a vector row `[x, y, z]` with its unit.
    pub fn vec(&mut self, label: impl Into<String>, v: &[f64], unit: &str) -> &mut Self {
        let inner: Vec<String> = v.iter().map(|x| fmt_num(*x)).collect();
        self.rows.push(Row::Value {
            label: label.into(),
            value: format!("[{}]", inner.join(", ")),
            unit: unit.to_string(),
        });
        self
    }

    /// Adds a text row.
    pub fn text(&mut self, label: impl Into<String>, value: impl Into<String>) -> &mut Self {
        self.rows.push(Row::Text { label: label.into(), value: value.into() });
        self
    }

    /// Adds a free line of text (a warning or a note).
    pub fn note(&mut self, text: impl Into<String>) -> &mut Self {
        self.rows.push(Row::Note(text.into()));
        self
    }

    /// Adds each warning as a line `warning: …` (the same words as the JSON `warnings` list).
    pub fn warnings(&mut self, warnings: &[String]) -> &mut Self {
        for w in warnings {
            self.rows.push(Row::Note(format!("warning: {w}")));
        }
        self
    }

    /// Renders the table.
    pub fn render(&self) -> String {
        let label_w = self
            .rows
            .iter()
            .filter_map(|r| match r {
                Row::Value { label, .. } | Row::Text { label, .. } => Some(label.chars().count()),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        let value_w = self
            .rows
            .iter()
            .filter_map(|r| if let Row::Value { value, .. } = r { Some(value.chars().count()) } else { None })
            .max()
            .unwrap_or(0);
        let mut out = String::new();
        if !self.title.is_empty() {
            out.push_str(&self.title);
            out.push('\n');
        }
        for row in &self.rows {
            match row {
                Row::Heading(h) => {
                    out.push('\n');
                    out.push_str(h);
                    out.push('\n');
                }
                Row::Value { label, value, unit } => {
                    let line = format!("  {label:<label_w$}  {value:>value_w$} {unit}");
                    out.push_str(line.trim_end());
                    out.push('\n');
                }
                Row::Text { label, value } => {
                    out.push_str(format!("  {label:<label_w$}  {value}").trim_end());
                    out.push('\n');
                }
                Row::Note(n) => {
                    out.push_str("  ");
                    out.push_str(n);
                    out.push('\n');
                }
            }
        }
        out
    }
}

/// Writes text to stdout; a closed pipe ends quietly (see `main`).
pub fn print(text: &str) -> Result<()> {
    use anyhow::Context;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).context("writing to standard output")
}

/// A value as pretty JSON with a final newline; a negative zero is written `0.0`, as a reader
/// expects of a quantity that is zero.
pub fn json_text<T: Serialize>(value: &T) -> Result<String> {
    let mut v = serde_json::to_value(value)?;
    unsign_zeros(&mut v);
    let mut text = serde_json::to_string_pretty(&v)?;
    text.push('\n');
    Ok(text)
}

/// Replaces every `-0.0` in a JSON value by `0.0`.
fn unsign_zeros(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Number(n) if n.as_f64() == Some(0.0) && n.is_f64() => {
            *v = serde_json::json!(0.0);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(unsign_zeros),
        serde_json::Value::Object(map) => map.values_mut().for_each(unsign_zeros),
        _ => {}
    }
}

/// Writes a value as pretty JSON to stdout (see [`json_text`]).
pub fn print_json<T: Serialize>(value: &T) -> Result<()> {
    print(&json_text(value)?)
}

/// A result as a JSON value with its `warnings` list (an array of strings, empty when there are
/// none) added at the top level. A result that is not a JSON object is wrapped as `{"result": …}`.
/// Fails (naming the field) when the result holds a non-finite number ([`crate::finite`]).
pub fn with_warnings<T: Serialize>(value: &T, warnings: &[String]) -> Result<serde_json::Value> {
    crate::finite::ensure_finite(value)?;
    let mut v = serde_json::to_value(value)?;
    if !v.is_object() {
        v = serde_json::json!({ "result": v });
    }
    if let Some(obj) = v.as_object_mut() {
        obj.insert("warnings".into(), serde_json::json!(warnings));
    }
    Ok(v)
}

/// Writes a result as pretty JSON to stdout, with its `warnings` list (see [`with_warnings`]).
pub fn print_json_warned<T: Serialize>(value: &T, warnings: &[String]) -> Result<()> {
    print_json(&with_warnings(value, warnings)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_enough() {
        assert_eq!(fmt_num(5346.1234567), "5346.12");
        assert_eq!(fmt_num(0.510_234), "0.510234");
        assert_eq!(fmt_num(-12.0), "-12");
        assert_eq!(fmt_num(1.0e-9), "1.00000e-9");
        assert_eq!(fmt_num(0.0), "0");
    }

    #[test]
    fn no_negative_zero_in_json() {
        let text =
            json_text(&serde_json::json!({ "a": -0.0, "b": [0.0, -0.0, -1.5], "c": { "d": -0.0 } })).unwrap();
        assert!(!text.contains("-0"), "{text}");
        assert!(text.contains("-1.5"), "{text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["b"][1].as_f64(), Some(0.0));
    }

    #[test]
    fn warnings_are_always_a_list() {
        let v = with_warnings(&serde_json::json!({ "a_n": 1.0 }), &[]).unwrap();
        assert_eq!(v["warnings"], serde_json::json!([]));
        let v = with_warnings(&[1.0, 2.0], &["lifts off".to_string()]).unwrap();
        assert_eq!(v["warnings"], serde_json::json!(["lifts off"]));
        assert_eq!(v["result"], serde_json::json!([1.0, 2.0]));
        let mut t = Table::new("t");
        t.warnings(&["it slides".to_string()]);
        assert!(t.render().contains("warning: it slides"));
    }
}
