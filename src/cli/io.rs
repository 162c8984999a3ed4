//! Files and streams of the command line: reading problem files, the `--out` folder, JSON
//! encoding, and writes that leave a whole file or none (a temporary file in the same folder,
//! renamed when complete).

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;
use spheredrive::problem::{self, Problem};
use spheredrive::report::document::Document;

use super::Failure;

/// Reads and validates a problem file; every error names the file (and line and column).
pub fn load(path: &Path) -> Result<Problem, Failure> {
    let shown = path.display();
    if path.is_dir() {
        return Err(Failure::Input(format!("{shown}: is a directory, expected a problem file (YAML)")));
    }
    let bytes = fs::read(path).map_err(|e| Failure::Input(format!("{shown}: cannot read: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let before = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        Failure::Input(format!("{shown}:{line}:{column}: the file is not UTF-8 text"))
    })?;
    problem::parse(&text).map_err(|e| Failure::Input(format!("{shown}:{e}")))
}

/// Pretty JSON of a serde value.
pub fn to_json<T: Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(value).map_err(|e| Failure::Other(format!("cannot encode JSON: {e}")))
}

/// Fails early, before any work, when `--out` is not a writable folder.
pub fn check_out_dir(dir: Option<&Path>) -> Result<(), Failure> {
    let Some(dir) = dir else { return Ok(()) };
    if !dir.is_dir() {
        return Err(Failure::Input(format!("--out {}: no such folder (create it first)", dir.display())));
    }
    let probe = dir.join(format!(".spheredrive-probe-{}", std::process::id()));
    fs::write(&probe, b"")
        .and_then(|_| fs::remove_file(&probe))
        .map_err(|e| Failure::Input(format!("--out {}: folder is not writable: {e}", dir.display())))
}

/// Writes every file of a report (report.md, report.html, the plots), each atomically.
pub fn write_report(dir: &Path, doc: &Document) -> Result<(), Failure> {
    doc.files().iter().try_for_each(|(name, text)| write_atomic(&dir.join(name), text))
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
