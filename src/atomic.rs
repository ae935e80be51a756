//! Atomic file writes: a temporary file in the same folder, flushed and renamed into place,
//! so a crash leaves the old file or the new one, never a torn one. A path that is not a
//! regular file (a FIFO, `/dev/null`, a terminal) is written through instead: renaming over
//! it would replace the node and its reader would get nothing.

use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically (a path that exists and is not a regular file, such as
/// a FIFO or a device, is written through and kept).
///
/// # Errors
/// Any I/O error of creating, writing, syncing or renaming the temporary file (or of writing
/// through: `/dev/full` is full); the temporary file is removed on failure.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
        && !meta.is_dir()
    {
        let mut file = std::fs::OpenOptions::new().write(true).open(path)?;
        file.write_all(bytes)?;
        return file.flush();
    }
    // A symbolic link (`/dev/stdout` redirected to a file, a link to a shared file) stays a
    // link: the file it points to is the one replaced.
    let resolved;
    let path = if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        resolved = std::fs::canonicalize(path)?;
        resolved.as_path()
    } else {
        path
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    // Created exclusively (O_EXCL: never through a link planted at its name) under a name no
    // other process can guess; removed if anything fails before the rename.
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}.tmp-{}-", std::process::id()))
        .permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666))
        .tempfile_in(dir)
        .map_err(without_temporary_path)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// `e`, a failure to make a temporary file, without the temporary file's name that tempfile
/// appends to the message (` at path "…"`): the caller names the file it meant to write.
///
/// # Examples
/// ```
/// let e = tempfile::Builder::new().tempfile_in("/no/such/folder").unwrap_err();
/// let plain = hfriq::without_temporary_path(e);
/// assert_eq!(plain.kind(), std::io::ErrorKind::NotFound);
/// assert!(!plain.to_string().contains("at path"), "{plain}");
/// ```
pub fn without_temporary_path(e: std::io::Error) -> std::io::Error {
    let message = e.to_string();
    let plain = message.split(" at path \"").next().unwrap_or_default().to_string();
    std::io::Error::new(e.kind(), plain)
}

/// Remove what writes of `name` into `dir` by processes that no longer run left behind (a
/// `kill -9` between creating the temporary file and renaming it).
pub fn remove_stale_temporaries(dir: &Path, name: &str) {
    let prefix = format!(".{name}.tmp-");
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let pid = file.strip_prefix(&prefix).and_then(|p| p.split('-').next()).and_then(|p| p.parse::<u32>().ok());
        let Some(pid) = pid else { continue };
        // A temporary file of a live process is its write in progress.
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_symbolic_link_stays_a_link_and_its_target_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let (target, link) = (dir.path().join("target.json"), dir.path().join("link.json"));
        std::fs::write(&target, b"old").unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
    }

    #[test]
    fn replaces_the_file_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
    }

    #[test]
    fn a_device_is_written_through_and_kept() {
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file(), "/dev/null is still a device");
        let full = write_atomic(Path::new("/dev/full"), b"x").unwrap_err();
        assert_eq!(full.raw_os_error(), Some(28), "ENOSPC: {full}");
    }

    #[test]
    fn stale_temporaries_of_dead_processes_go() {
        let dir = tempfile::tempdir().unwrap();
        // No process has pid 4194305 (above Linux's largest).
        let stale = dir.path().join(".checkpoint.json.tmp-4194305-x9Y8z7");
        let mine = dir.path().join(format!(".checkpoint.json.tmp-{}-a1B2c3", std::process::id()));
        for p in [&stale, &mine] {
            std::fs::write(p, b"x").unwrap();
        }
        remove_stale_temporaries(dir.path(), "checkpoint.json");
        assert!(!stale.exists() && mine.exists());
    }

    #[test]
    fn a_link_planted_at_a_temporary_name_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim");
        std::fs::write(&victim, b"precious").unwrap();
        // The names an older writer used: `.out.json.tmp-<pid>`, and a few with suffixes.
        for name in [format!(".out.json.tmp-{}", std::process::id()), format!(".out.json.tmp-{}-0", std::process::id())]
        {
            std::os::unix::fs::symlink(&victim, dir.path().join(name)).unwrap();
        }
        let out = dir.path().join("out.json");
        write_atomic(&out, b"new").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert_eq!(std::fs::read(&out).unwrap(), b"new");
        assert!(std::fs::symlink_metadata(&out).unwrap().file_type().is_file(), "the output is a file, not a link");
    }

    #[test]
    fn the_output_has_the_mode_a_created_file_has() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let (out, plain) = (dir.path().join("out.json"), dir.path().join("plain.json"));
        write_atomic(&out, b"x").unwrap();
        std::fs::File::create(&plain).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&out), mode(&plain), "the umask applies as to any new file");
    }

    #[test]
    fn missing_folder_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        assert!(write_atomic(&dir.path().join("no/such/dir/out"), b"x").is_err());
    }
}
