//! Files a run writes into its output folder (plots, CSV, JSON): one rule for names and one
//! atomic write, so no script can write outside the folder and no file is left half-written.

use std::io::Write;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A file that cannot be named or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A name that is refused (empty, absolute, `..`, another extension).
    #[error("bad output file \"{name}\": {why}")]
    BadName {
        /// The name given.
        name: String,
        /// Why it is refused.
        why: String,
    },
    /// Creating the folder or writing the file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
}

/// Resolve `name` inside `dir`: a plain relative name (sub-folders allowed, no absolute paths,
/// no `..`) with extension `ext` (added when the name has none). The error says why a name is
/// refused.
pub fn resolve(dir: &Path, name: &str, ext: &str) -> Result<PathBuf, OutputError> {
    let refuse = |why: String| OutputError::BadName { name: name.to_string(), why };
    let rel = Path::new(name);
    if name.trim().is_empty() {
        return Err(refuse("empty name".into()));
    }
    if rel.is_absolute() || name.starts_with('/') || name.starts_with('\\') || name.contains(':') {
        return Err(refuse(
            "absolute paths are refused; give a name inside the output folder".into(),
        ));
    }
    if rel.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir)) {
        return Err(refuse("`..` is refused; give a name inside the output folder".into()));
    }
    let mut file = dir.join(rel);
    match file.extension().and_then(|e| e.to_str()) {
        None => {
            file.set_extension(ext);
        }
        Some(e) if e.eq_ignore_ascii_case(ext) => {}
        Some(e) => return Err(refuse(format!("expected a .{ext} file, got .{e}"))),
    }
    Ok(file)
}

/// Resolve `name` inside `dir` (see [`resolve`]) and write `bytes` there atomically (see
/// [`write_atomic`]). Returns the path written.
pub fn write(dir: &Path, name: &str, ext: &str, bytes: &[u8]) -> Result<PathBuf, OutputError> {
    let path = resolve(dir, name, ext)?;
    write_atomic(&path, bytes).map_err(|source| OutputError::Io { path: path.clone(), source })?;
    Ok(path)
}

/// Write `bytes` to `path` through a temporary file in the same folder and a rename, creating
/// the folder on demand: a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path has no file name")
    })?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let tmp = dir.join(format!(
        ".{}.{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        // Best effort: the temporary file may not exist if creating it failed.
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
