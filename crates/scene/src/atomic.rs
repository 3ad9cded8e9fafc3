//! Writing a file all or nothing: the bytes go to a temporary file beside
//! the destination, which is renamed over it only once complete, so an error
//! never leaves a partial or truncated file (the temporary is removed when
//! dropped). The one place scanlux writes output files from (images, tiles,
//! plots); it lives here, the lowest crate every writer depends on.
//!
//! Permissions: tempfile creates temporaries private (0600). A file that
//! replaces an existing one gets that file's permissions; a new file the
//! usual 0644 on Unix (elsewhere the platform's default).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The directory a file path lies in: its parent, or `.` for a bare name.
pub fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// A temporary file beside its destination, to be written through
/// [`AtomicFile::file`] and renamed into place by [`AtomicFile::commit`].
/// Dropping it uncommitted removes the temporary.
#[derive(Debug)]
pub struct AtomicFile {
    tmp: tempfile::NamedTempFile,
    path: PathBuf,
}

impl AtomicFile {
    /// Creates the temporary (named `.scanlux-*.partial`) in `path`'s
    /// directory, with the permissions the result will have (see the module
    /// docs).
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let mut builder = tempfile::Builder::new();
        builder.prefix(".scanlux-").suffix(".partial");
        let permissions = match std::fs::metadata(path) {
            Ok(m) => Some(m.permissions()),
            Err(_) => default_permissions(),
        };
        if let Some(p) = permissions {
            builder.permissions(p);
        }
        let tmp = builder.tempfile_in(parent_dir(path))?;
        Ok(Self {
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// The temporary file, to write to.
    pub fn file(&self) -> &File {
        self.tmp.as_file()
    }

    /// The destination.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Syncs the temporary's contents to disk (before [`AtomicFile::commit`]).
    pub fn sync(&self) -> std::io::Result<()> {
        self.tmp.as_file().sync_all()
    }

    /// Renames the temporary over the destination.
    pub fn commit(self) -> std::io::Result<()> {
        self.tmp.persist(&self.path).map_err(|e| e.error)?;
        Ok(())
    }
}

/// Writes `bytes` to `path` all or nothing: [`AtomicFile::create`], write,
/// sync, commit.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file = AtomicFile::create(path)?;
    file.file().write_all(bytes)?;
    file.sync()?;
    file.commit()
}

#[cfg(unix)]
fn default_permissions() -> Option<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Some(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn default_permissions() -> Option<std::fs::Permissions> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bare_name_lies_in_the_current_directory() {
        assert_eq!(parent_dir(Path::new("a.png")), Path::new("."));
        assert_eq!(parent_dir(Path::new("out/a.png")), Path::new("out"));
        assert_eq!(parent_dir(Path::new("/a.png")), Path::new("/"));
    }

    #[test]
    fn an_uncommitted_file_leaves_nothing_and_keeps_an_existing_one() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.png");
        let f = AtomicFile::create(&p).unwrap();
        f.file().write_all(b"half").unwrap();
        drop(f);
        assert!(!p.exists());
        std::fs::write(&p, b"old").unwrap();
        drop(AtomicFile::create(&p).unwrap());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn new_files_are_world_readable_and_replaced_files_keep_their_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.png");
        write_atomic(&p, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&p), 0o644);
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_atomic(&p, b"y").unwrap();
        assert_eq!(mode(&p), 0o600);
        assert_eq!(std::fs::read(&p).unwrap(), b"y");
    }
}
