//! Atomic file output: every file meshpatch writes (meshes, JSON, PNG, text) goes through
//! [`write_atomic`], so a failed or interrupted write never leaves a partial file behind.
//! (Infrastructure; no paper section.)

use crate::error::MeshError;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically: the data goes to a temporary file in the same directory,
/// is flushed to disk, and is renamed over `path`. Readers see either the old file or the
/// complete new one; on any error the temporary file is removed and `path` is untouched.
///
/// Errors: [`MeshError::Io`] naming `path` when the directory is not writable, the disk is full
/// or the rename fails. Cost: O(bytes.len()) plus one fsync.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MeshError> {
    let io_err = |source: std::io::Error| MeshError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".meshpatch-").suffix(".tmp");
    // Temporary files are private (0600) by default; outputs are ordinary files.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o644));
    let mut tmp = builder.tempfile_in(dir).map_err(io_err)?;
    tmp.write_all(bytes).map_err(io_err)?;
    tmp.flush().map_err(io_err)?;
    tmp.as_file().sync_all().map_err(io_err)?;
    // On failure `persist` hands the temporary file back; dropping it deletes it.
    tmp.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_existing_file_and_leaves_no_temporaries() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("out.txt");
        write_atomic(&path, b"first").expect("write");
        write_atomic(&path, b"second").expect("overwrite");
        assert_eq!(std::fs::read(&path).expect("read"), b"second");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.txt")]);
    }

    #[test]
    fn missing_directory_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("no/such/dir/out.ply");
        let err = write_atomic(&path, b"x").expect_err("must fail");
        assert!(err.to_string().contains("out.ply"), "{err}");
        assert!(!path.exists());
    }
}
