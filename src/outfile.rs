//! Writing output files safely: atomically, or to stdout with `-`.
//!
//! Every subcommand that writes a file goes through [`Output`], so that all of them behave alike:
//!
//! - `-` means standard output; anything else is a file path.
//! - A file is written to a temporary name in the same directory (`.NAME.vdyn-tmp-PID`) and renamed
//!   over the target only by [`Output::finish`], so an existing file is never left half-overwritten:
//!   a run that stops with an error before `finish` leaves the old file as it was and removes the
//!   temporary one (on drop).
//! - A missing output directory is an error naming the option and the directory; so is a target that
//!   is itself a directory.
//! - A target that exists and is not a regular file (`/dev/null`, a named pipe, a terminal) is
//!   written in place: renaming over it would replace the device with a file. A symbolic link is
//!   followed, so the link stays and the file it points to is replaced.
//! - A closed stdout pipe (`vdyn simulate ... -o - | head`) is a quiet, successful end: the write
//!   error keeps its `BrokenPipe` kind, and `main` recognises it anywhere in the error chain.
//!
//! Use:
//!
//! ```ignore
//! // whole text at once
//! outfile::write_text("-o", &path, &csv_text)?;
//! // streaming rows; a run that fails half-way keeps (and flushes) the rows written so far
//! let mut out = Output::create("-o", &path)?;
//! for row in rows { writeln!(out, "{row}")?; }
//! out.finish()?;
//! ```
//!
//! A simulation that stops on a numerical fault should still call [`Output::finish`] with the rows
//! recorded up to the fault (they are complete lines), and then return its error: the file then holds
//! exactly the valid part of the run and the exit code is non-zero.

use anyhow::{Context, Result, bail};
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// An open output: stdout, or a temporary file renamed over the target on [`Output::finish`].
#[derive(Debug)]
pub struct Output {
    sink: Sink,
}

#[derive(Debug)]
enum Sink {
    Stdout(BufWriter<io::Stdout>),
    /// An existing target that is not a regular file, written in place; `what` names it in errors.
    InPlace {
        file: BufWriter<File>,
        what: String,
    },
    File {
        /// The buffered temporary file (taken on finish).
        file: Option<BufWriter<File>>,
        /// The temporary path in the target's directory.
        temp: PathBuf,
        /// The final path.
        target: PathBuf,
        /// The option that named the target, for errors.
        option: String,
    },
}

/// True for the target that means standard output.
pub fn is_stdout(target: &str) -> bool {
    target == "-"
}

/// Checks an output target before any work is done: a file target's directory must exist and the
/// target must not be a directory. `option` names the option in the error (`-o`, `--csv`).
pub fn check_target(option: &str, target: &str) -> Result<()> {
    if is_stdout(target) {
        return Ok(());
    }
    if target.is_empty() {
        bail!("{option}: the output path is empty; give a file name, or `-` for standard output");
    }
    let path = Path::new(target);
    if path.is_dir() {
        bail!("{option}: `{target}` is a directory; give a file name inside it");
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        bail!(
            "{option}: the output directory `{}` does not exist (for `{target}`); create it first",
            dir.display()
        );
    }
    Ok(())
}

/// The directory a path's file goes in (`.` for a bare file name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

impl Output {
    /// Opens `target` (`-` for stdout) for writing. For a file, creates the temporary file next to
    /// it; the target itself is untouched until [`Output::finish`].
    pub fn create(option: &str, target: &str) -> Result<Output> {
        check_target(option, target)?;
        if is_stdout(target) {
            return Ok(Output { sink: Sink::Stdout(BufWriter::new(io::stdout())) });
        }
        let mut path = PathBuf::from(target);
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
            // Replace what the link points to, not the link (a dangling link stays an error below).
            path = std::fs::canonicalize(&path)
                .with_context(|| format!("{option}: cannot follow the link `{target}`"))?;
        }
        if std::fs::metadata(&path).is_ok_and(|m| !m.is_file()) {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(&path)
                .with_context(|| format!("{option}: cannot open `{target}` for writing"))?;
            let what = format!("{option}: writing `{target}`");
            return Ok(Output { sink: Sink::InPlace { file: BufWriter::new(file), what } });
        }
        let name = path.file_name().map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
        let temp = parent_dir(&path).join(format!(".{name}.vdyn-tmp-{}", std::process::id()));
        let file = File::create(&temp)
            .with_context(|| format!("{option}: cannot create a temporary file `{}`", temp.display()))?;
        Ok(Output {
            sink: Sink::File {
                file: Some(BufWriter::new(file)),
                temp,
                target: path,
                option: option.to_string(),
            },
        })
    }

    /// Flushes everything and, for a file, moves it into place (replacing an existing file in one
    /// step). A closed stdout pipe comes back as an error whose chain holds `BrokenPipe`, which
    /// `main` turns into a quiet success.
    pub fn finish(mut self) -> Result<()> {
        match &mut self.sink {
            Sink::Stdout(w) => w.flush().context("writing to standard output"),
            Sink::InPlace { file, what } => file.flush().with_context(|| what.clone()),
            Sink::File { file, temp, target, option } => {
                let Some(w) = file.take() else { return Ok(()) };
                let f = w
                    .into_inner()
                    .map_err(|e| e.into_error())
                    .with_context(|| format!("{option}: writing `{}`", temp.display()))?;
                f.sync_all().with_context(|| format!("{option}: writing `{}`", temp.display()))?;
                drop(f);
                std::fs::rename(&*temp, &*target).with_context(|| {
                    format!("{option}: cannot move `{}` to `{}`", temp.display(), target.display())
                })?;
                Ok(())
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Stdout(w) => w.write(buf),
            Sink::InPlace { file, .. } => file.write(buf),
            Sink::File { file: Some(w), .. } => w.write(buf),
            Sink::File { file: None, .. } => Err(io::Error::other("output already finished")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Stdout(w) => w.flush(),
            Sink::InPlace { file, .. } => file.flush(),
            Sink::File { file: Some(w), .. } => w.flush(),
            Sink::File { file: None, .. } => Ok(()),
        }
    }
}

impl Drop for Output {
    /// An output dropped without [`Output::finish`] (an error part-way) removes its temporary
    /// file and leaves the target as it was.
    fn drop(&mut self) {
        if let Sink::File { file, temp, .. } = &mut self.sink
            && file.take().is_some()
        {
            let _ = std::fs::remove_file(&*temp);
        }
    }
}

/// Writes `data` (text or bytes) to `target` (`-` for stdout) atomically, in one call.
pub fn write_text(option: &str, target: &str, data: impl AsRef<[u8]>) -> Result<()> {
    write_with(option, target, |w| w.write_all(data.as_ref()))
}

/// [`write_text`] for a path (`-` for stdout).
pub fn write_path(option: &str, target: &Path, data: impl AsRef<[u8]>) -> Result<()> {
    write_text(option, &target.to_string_lossy(), data)
}

/// [`check_target`] for a path.
pub fn check_path(option: &str, target: &Path) -> Result<()> {
    check_target(option, &target.to_string_lossy())
}

/// Writes to `target` (`-` for stdout) atomically with a closure that streams into it.
pub fn write_with(
    option: &str,
    target: &str,
    body: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<()> {
    let mut out = Output::create(option, target)?;
    body(&mut out).with_context(|| {
        if is_stdout(target) {
            "writing to standard output".to_string()
        } else {
            format!("{option}: writing `{target}`")
        }
    })?;
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("vdyn-outfile-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("{e}"));
        d
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .map(|r| r.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
            .unwrap_or_default();
        v.sort();
        v
    }

    #[test]
    fn writes_and_replaces_in_one_step() {
        let d = temp_dir("replace");
        let target = d.join("out.csv");
        let t = target.to_string_lossy().into_owned();
        write_text("-o", &t, "old\n").unwrap_or_else(|e| panic!("{e}"));
        write_text("-o", &t, "new\n").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(std::fs::read_to_string(&target).ok().as_deref(), Some("new\n"));
        assert_eq!(entries(&d), vec!["out.csv".to_string()], "no temporary file is left behind");
    }

    #[test]
    fn an_error_part_way_leaves_the_old_file_whole() {
        let d = temp_dir("partial");
        let target = d.join("out.csv");
        let t = target.to_string_lossy().into_owned();
        write_text("-o", &t, "complete old contents\n").unwrap_or_else(|e| panic!("{e}"));
        let r = write_with("-o", &t, |w| {
            w.write_all(b"half of the new")?;
            Err(io::Error::other("the run failed"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&target).ok().as_deref(), Some("complete old contents\n"));
        assert_eq!(entries(&d), vec!["out.csv".to_string()]);
    }

    #[test]
    fn devices_and_pipes_are_written_in_place_and_links_followed() {
        use std::os::unix::fs::FileTypeExt;
        let d = temp_dir("special");
        // A named pipe stands for /dev/null and its kind: renaming a file over it would replace it.
        let fifo = d.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success());
        if made {
            let reader = {
                let fifo = fifo.clone();
                std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap_or_default())
            };
            write_text("-o", &fifo.to_string_lossy(), "through the pipe\n").unwrap_or_else(|e| panic!("{e}"));
            // Checked before joining: a replaced pipe would leave the reader waiting for a writer.
            let kind = std::fs::symlink_metadata(&fifo).map(|m| m.file_type().is_fifo());
            assert!(matches!(kind, Ok(true)), "the pipe must stay a pipe: {kind:?}");
            assert_eq!(reader.join().ok().as_deref(), Some("through the pipe\n"));
        } else {
            eprintln!("mkfifo is not available: the named-pipe case is not exercised");
        }
        // A link to a regular file: the link stays, the file behind it is replaced atomically.
        let real = d.join("real.csv");
        std::fs::write(&real, "old\n").unwrap_or_else(|e| panic!("{e}"));
        let link = d.join("link.csv");
        std::os::unix::fs::symlink(&real, &link).unwrap_or_else(|e| panic!("{e}"));
        write_text("-o", &link.to_string_lossy(), "new\n").unwrap_or_else(|e| panic!("{e}"));
        assert!(std::fs::symlink_metadata(&link).is_ok_and(|m| m.file_type().is_symlink()));
        assert_eq!(std::fs::read_to_string(&real).ok().as_deref(), Some("new\n"));
    }

    #[test]
    fn a_missing_directory_is_named() {
        let d = temp_dir("missing");
        let t = d.join("no/such/dir/out.csv").to_string_lossy().into_owned();
        let err = write_text("--csv", &t, "x").err().map(|e| format!("{e:#}")).unwrap_or_default();
        assert!(err.starts_with("--csv: the output directory"), "{err}");
        assert!(err.contains("no/such/dir"), "{err}");
        let err = check_target("-o", &d.to_string_lossy()).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err.contains("is a directory"), "{err}");
        assert!(check_target("-o", "-").is_ok());
        assert!(check_target("-o", "").is_err());
    }
}
