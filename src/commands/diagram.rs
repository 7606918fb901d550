//! `--diagram FILE.svg|FILE.png`: the figure of a statics or kinematics command, drawn to scale
//! by `vdyn_viz::diagram` from the command's result, written as SVG or PNG by its extension.

use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use vdyn_viz::ImageFormat;
use vdyn_viz::diagram::Figure;

/// The `--diagram` option, flattened into each command that draws one.
#[derive(Debug, Clone, Args)]
pub struct DiagramArg {
    /// Write the diagram to scale (forces, lengths, velocities) to FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE.svg|FILE.png", value_parser = diagram_path)]
    pub diagram: Option<PathBuf>,
}

/// A path ending in `.svg` or `.png` (any case) whose directory exists.
fn diagram_path(text: &str) -> Result<PathBuf, String> {
    if ImageFormat::from_path(text).is_none() {
        return Err(format!("`{text}` has no .svg or .png extension; expected FILE.svg or FILE.png"));
    }
    crate::outfile::check_target("--diagram", text).map_err(|e| format!("{e:#}"))?;
    Ok(PathBuf::from(text))
}

impl DiagramArg {
    /// Writes the figure `draw` makes, if `--diagram` was given (`draw` is not called otherwise).
    pub fn write(&self, draw: impl FnOnce() -> Figure) -> Result<()> {
        let Some(path) = &self.diagram else { return Ok(()) };
        let format = ImageFormat::from_path(&path.to_string_lossy())
            .with_context(|| format!("--diagram: `{}` has no .svg or .png extension", path.display()))?;
        let bytes = draw().render(format)?;
        crate::outfile::write_path("--diagram", path, &bytes)
    }
}
