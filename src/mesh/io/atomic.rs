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
/// Errors: [`MeshError::Io`] naming `path` and the OS reason (never the temporary file) when
/// the directory is not writable, the disk is full or the rename fails. Cost: O(bytes.len())
/// plus one fsync.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MeshError> {
    write_atomic_io(path, bytes)
        .map_err(|source| MeshError::Io(crate::FileError::new(path.to_path_buf(), source)))
}

/// [`write_atomic`] with the bare I/O error, for writers whose error type names `path` itself
/// (symmetry maps).
pub(crate) fn write_atomic_io(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".meshpatch-").suffix(".tmp");
    // The file is opened here rather than by `tempfile_in` (and written through `as_file_mut`
    // rather than the `NamedTempFile` writer), because tempfile appends the temporary path to
    // its errors ("... at path \"/dir/.tmpXXXX\""): our errors name `path` and the OS reason
    // only. Outputs are ordinary files (0644 before the umask), not private temporaries.
    let mut tmp = builder.make_in(dir, |tmp_path| {
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o644);
        options.open(tmp_path)
    })?;
    tmp.as_file_mut().write_all(bytes)?;
    tmp.as_file_mut().flush()?;
    tmp.as_file().sync_all()?;
    // On failure `persist` hands the temporary file back; dropping it deletes it.
    tmp.persist(path).map_err(|e| e.error)?;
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
        // The intended path and the OS reason, not tempfile's temporary path.
        assert_eq!(
            err.to_string(),
            format!("{}: No such file or directory (os error 2)", path.display())
        );
        assert!(!path.exists());
        // A rename onto a directory fails after the write: same wording, no temporary left.
        let target = dir.path().join("taken");
        std::fs::create_dir(&target).expect("dir");
        let err = write_atomic(&target, b"x").expect_err("must fail");
        assert_eq!(
            err.to_string(),
            format!("{}: Is a directory (os error 21)", target.display())
        );
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("taken")]);
    }
}
