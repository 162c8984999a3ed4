//! Files and streams of the command line: reading problem files and results, stdout, the
//! `--out` folder, JSON encoding, and writes that leave a whole file or none (a temporary file
//! in the same folder, renamed when complete).

use std::fs::{self, File};
use std::io::{BufWriter, ErrorKind, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;
use spheredrive::problem::{self, Layouts, Problem};
use spheredrive::report::document::Document;

use super::{Failure, Output};

/// True for a file that `load` reads as an optimisation result (`optimize --json`).
pub fn is_result(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "json")
}

/// Reads and validates a problem file, or the best layout(s) of an optimisation result (a
/// `.json` file); every error names the file (and line and column). Warnings go to stderr.
pub fn load(path: &Path) -> Result<Problem, Failure> {
    let shown = path.display();
    if path.is_dir() {
        return Err(Failure::Input(format!("{shown}: is a directory, expected a problem file (YAML)")));
    }
    let bytes = fs::read(path).map_err(|e| Failure::Input(format!("{shown}: cannot read: {e}")))?;
    let parsed = problem::text_of(&bytes)
        .and_then(|text| if is_result(path) { problem::parse_result(text) } else { problem::parse(text) });
    let problem = parsed.map_err(|e| Failure::Input(format!("{shown}:{e}")))?;
    for w in &problem.warnings {
        super::say(&format!("warning: {shown}:{w}"));
    }
    Ok(problem)
}

/// The layouts of a loaded problem; for a file with only a `design:`, the advice to run
/// `optimize` first.
pub fn layouts_of<'p>(problem: &'p Problem, path: &Path) -> Result<&'p Layouts, Failure> {
    let shown = path.display();
    problem.layouts().map_err(|_| {
        Failure::Input(format!(
            "{shown}: the file has only a `design:` and no layout; run `spheredrive optimize {shown} --out DIR` to find one, then use `DIR/best.yaml`"
        ))
    })
}

/// Writes text to stdout. A reader that has closed the pipe (`| head`) is not an error: the
/// rest of the output is dropped and the command goes on (exit code 0).
pub fn out(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()).or_else(closed_is_fine)
}

/// Ok for a pipe that the reader closed; otherwise the failure to write stdout.
pub fn closed_is_fine(e: std::io::Error) -> Result<(), Failure> {
    if e.kind() == ErrorKind::BrokenPipe { Ok(()) } else { Err(Failure::Other(format!("cannot write to stdout: {e}"))) }
}

/// Pretty JSON of a serde value.
pub fn to_json<T: Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(value).map_err(|e| Failure::Other(format!("cannot encode JSON: {e}")))
}

/// The `--out` folder: created (with its parents) when missing, checked writable before any
/// work; every file written into it is announced on stderr unless `--quiet` or `--json`.
pub struct OutDir {
    path: PathBuf,
    announce: bool,
}

impl OutDir {
    /// The folder of `--out`, if given, ready to write into.
    pub fn open(output: &Output) -> Result<Option<OutDir>, Failure> {
        let Some(dir) = &output.out else { return Ok(None) };
        let shown = dir.display();
        if dir.exists() && !dir.is_dir() {
            return Err(Failure::Input(format!("--out {shown}: exists and is not a folder")));
        }
        fs::create_dir_all(dir).map_err(|e| Failure::Input(format!("--out {shown}: cannot create the folder: {e}")))?;
        let probe = dir.join(format!(".spheredrive-probe-{}", std::process::id()));
        fs::write(&probe, b"")
            .and_then(|_| fs::remove_file(&probe))
            .map_err(|e| Failure::Input(format!("--out {shown}: folder is not writable: {e}")))?;
        Ok(Some(OutDir { path: dir.clone(), announce: !output.quiet && !output.json }))
    }

    /// Writes `name` in the folder, whole or not at all.
    pub fn write(&self, name: &str, contents: &str) -> Result<(), Failure> {
        write_atomic(&self.path.join(name), contents)?;
        self.wrote(name);
        Ok(())
    }

    /// Writes every file of a report (report.md, report.html, the plots).
    pub fn write_report(&self, doc: &Document) -> Result<(), Failure> {
        doc.files().iter().try_for_each(|(name, text)| self.write(name, text))
    }

    /// A file to stream into; [`OutDir::wrote`] it once finished.
    pub fn create(&self, name: &str) -> Result<AtomicFile, Failure> {
        AtomicFile::create(&self.path.join(name))
    }

    /// Says on stderr that `name` was written (unless quiet).
    pub fn wrote(&self, name: &str) {
        if self.announce {
            super::say(&format!("wrote {}", self.path.join(name).display()));
        }
    }
}

/// Writes a file whole or not at all.
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), Failure> {
    let mut file = AtomicFile::create(path)?;
    file.out.write_all(contents.as_bytes()).map_err(|e| file.failure(e))?;
    file.finish()
}

/// A file written through a temporary name in the same folder and renamed when complete;
/// dropped unfinished, it leaves nothing behind.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    /// The buffered temporary file.
    pub out: BufWriter<File>,
}

impl AtomicFile {
    /// Opens the temporary file beside `path`.
    pub fn create(path: &Path) -> Result<Self, Failure> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let file = File::create(&tmp).map_err(|e| Failure::Other(format!("{}: cannot write: {e}", path.display())))?;
        Ok(AtomicFile { path: path.to_path_buf(), tmp, out: BufWriter::new(file) })
    }

    /// The failure of a write to this file.
    pub fn failure(&self, e: std::io::Error) -> Failure {
        Failure::Other(format!("{}: cannot write: {e}", self.path.display()))
    }

    /// Flushes, syncs and renames the file into place.
    pub fn finish(mut self) -> Result<(), Failure> {
        self.out.flush().map_err(|e| self.failure(e))?;
        self.out.get_ref().sync_all().map_err(|e| self.failure(e))?;
        fs::rename(&self.tmp, &self.path).map_err(|e| self.failure(e))
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.tmp); // a no-op once renamed
    }
}
