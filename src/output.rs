//! Files a run writes into its output folder (plots, CSV, JSON): one rule for names and one
//! atomic write, so no script can write outside the folder and no file is left half-written.
//!
//! A name is a plain relative path: sub-folders allowed; no absolute paths, `..`, `:` or
//! control characters; it must name a file (not the folder itself or a sub-folder). The
//! sub-folders are created one by one and none may be a symbolic link, so a link placed
//! inside the folder cannot lead a write outside it. The file is written to a fresh
//! temporary file (created exclusively, never through an existing name or link) in the same
//! folder and renamed into place; a link already at the target name is replaced, not
//! followed.

use std::io::Write;
use std::path::{Component, Path, PathBuf};

/// A file that cannot be named or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A name that is refused (empty, absolute, `..`, another extension).
    #[error("bad output file \"{name}\": {why}")]
    BadName {
        /// The name given (control characters shown escaped).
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

/// `name` with control characters escaped (`\n`, `\u{1}`), for messages.
fn shown(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
        .collect()
}

/// Resolve `name` inside `dir`: a plain relative file name (sub-folders allowed) with
/// extension `ext` (added when the name has none). `.` segments are dropped; the result is
/// `dir` joined with the remaining segments, so it always lies inside `dir` and is never
/// `dir` itself. The error says why a name is refused.
pub fn resolve(dir: &Path, name: &str, ext: &str) -> Result<PathBuf, OutputError> {
    let refuse = |why: &str| OutputError::BadName { name: shown(name), why: why.to_string() };
    if name.trim().is_empty() {
        return Err(refuse("empty name"));
    }
    if name.chars().any(char::is_control) {
        return Err(refuse("control characters (newline, tab, ...) are refused in file names"));
    }
    let rel = Path::new(name);
    if rel.is_absolute() || name.starts_with('/') || name.starts_with('\\') {
        return Err(refuse("absolute paths are refused; give a name inside the output folder"));
    }
    if name.contains(':') {
        return Err(refuse("`:` is refused in file names (a drive or stream on Windows)"));
    }
    let mut parts = Vec::new();
    for c in rel.components() {
        match c {
            Component::Normal(part) => parts.push(part),
            Component::CurDir => {}
            _ => return Err(refuse("`..` is refused; give a name inside the output folder")),
        }
    }
    // `Path` forgets a trailing `/` or `/.`: look at the text's last segment.
    let last = name.rsplit(['/', '\\']).next().unwrap_or_default();
    if parts.is_empty() || last.is_empty() || last == "." {
        return Err(refuse("names a folder, not a file; give a file name"));
    }
    // The folder as its components (`sub/./` is `sub`), so that creating it works.
    let mut file: PathBuf = dir.components().collect();
    file.extend(&parts);
    match file.extension().and_then(|e| e.to_str()) {
        None => {
            file.set_extension(ext);
        }
        Some(e) if e.eq_ignore_ascii_case(ext) => {}
        Some(e) => return Err(refuse(&format!("expected a .{ext} file, got .{e}"))),
    }
    Ok(file)
}

/// Resolve `name` inside `dir` (see [`resolve`]), create its sub-folders (refusing symbolic
/// links among them) and write `bytes` there atomically (see [`write_atomic`]). Returns the
/// path written.
pub fn write(dir: &Path, name: &str, ext: &str, bytes: &[u8]) -> Result<PathBuf, OutputError> {
    let path = resolve(dir, name, ext)?;
    let dir: PathBuf = dir.components().collect();
    let dir = dir.as_path();
    fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
        move |source| OutputError::Io { path: path.to_path_buf(), source }
    }
    if dir.exists() && !dir.is_dir() {
        let why = "--out is not a folder: it names an existing file (give a folder to write into)";
        return Err(io(dir)(std::io::Error::other(why)));
    }
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let inside = path.strip_prefix(dir).unwrap_or(&path);
    let mut folder = dir.to_path_buf();
    for part in inside.parent().into_iter().flat_map(Path::components) {
        folder.push(part);
        enter_folder(&folder).map_err(|e| match e {
            Entry::Link => OutputError::BadName {
                name: shown(name),
                why: format!(
                    "{} is a symbolic link; links inside the output folder are not followed",
                    folder.display()
                ),
            },
            Entry::Io(source) => OutputError::Io { path: folder.clone(), source },
        })?;
    }
    write_atomic(&path, bytes).map_err(io(&path))?;
    Ok(path)
}

enum Entry {
    Link,
    Io(std::io::Error),
}

/// Make sure `folder` is a real folder (created if missing), not a symbolic link.
fn enter_folder(folder: &Path) -> Result<(), Entry> {
    for _ in 0..2 {
        match std::fs::symlink_metadata(folder) {
            Ok(m) if m.file_type().is_symlink() => return Err(Entry::Link),
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(_) => {
                return Err(Entry::Io(std::io::Error::new(
                    std::io::ErrorKind::AlreadyExists,
                    "a file of that name is in the way of a folder",
                )))
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                match std::fs::create_dir(folder) {
                    // Created here, or by someone else meanwhile: look again.
                    Ok(()) => return Ok(()),
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                    Err(e) => return Err(Entry::Io(e)),
                }
            }
            Err(e) => return Err(Entry::Io(e)),
        }
    }
    Err(Entry::Io(std::io::Error::other("the folder keeps changing")))
}

/// Write `bytes` to `path` through a temporary file in the same folder and a rename, creating
/// the folder on demand: a reader never sees a half-written file. The temporary file has a
/// random name and is created exclusively (`O_CREAT | O_EXCL`, which also refuses any
/// symbolic link at that name, as `O_NOFOLLOW` would), so nothing placed in the folder
/// beforehand can redirect the write.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path has no file name")
    })?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let prefix = format!(".{}.", name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        // The usual mode of a new file (the umask applies), not tempfile's private 0600.
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    // On failure the temporary file is removed when `tmp` (inside the error) is dropped.
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::resolve;
    use std::path::Path;

    #[test]
    fn names_resolve_inside_the_folder_or_are_refused() {
        let dir = Path::new("deep/o");
        let ok = |name: &str| resolve(dir, name, "svg").unwrap();
        assert_eq!(ok("a"), Path::new("deep/o/a.svg"));
        assert_eq!(ok("./sub/./b.SVG"), Path::new("deep/o/sub/b.SVG"));
        assert_eq!(resolve(Path::new("sub/./"), "x", "svg").unwrap(), Path::new("sub/x.svg"));
        for bad in [".", "./.", "./", "a/.", "a/", "sub/./", "..", "a/../b", "/x", "a:b", "a\nb"] {
            let err = resolve(dir, bad, "svg").unwrap_err().to_string();
            assert!(err.starts_with("bad output file"), "{bad:?}: {err}");
        }
        let err = resolve(dir, "a\tb.svg", "svg").unwrap_err().to_string();
        assert!(err.contains("a\\tb.svg") && err.contains("control characters"), "{err}");
        assert!(resolve(dir, "a:b.svg", "svg").unwrap_err().to_string().contains("`:`"));
    }
}
