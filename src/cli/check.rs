//! `spheredrive check`: validates problem files without running them.

use std::path::PathBuf;

use spheredrive::problem::Subject;

use super::Failure;
use super::io::{load, out};

/// Checks every file, printing one line each (`ok` on stdout, an error on stderr); fails when
/// any is invalid.
pub fn run(files: &[PathBuf]) -> Result<(), Failure> {
    let mut first_error = None;
    for f in files {
        match load(f) {
            Ok(p) => {
                let what = match &p.subject {
                    Subject::Layouts(layouts, None) => format!("{} layout(s)", layouts.len()),
                    Subject::Layouts(layouts, Some(_)) => format!("{} layout(s) and a design", layouts.len()),
                    Subject::Design(_) => "a design".to_string(),
                };
                out(&format!("{}: ok ({}: {what}, {} commands)\n", f.display(), p.name, p.commands.len()))?;
            }
            Err(e) => {
                super::say(e.message());
                first_error.get_or_insert(e);
            }
        }
    }
    match first_error {
        // Every message was printed above; the last line says how many failed.
        Some(_) => Err(Failure::Input("check: some problem files are not valid".into())),
        None => Ok(()),
    }
}
