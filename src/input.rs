//! Reading input files with a bound on their size: a file larger than any input hfriq makes
//! (or an endless one, such as `/dev/zero`) is refused with its bound before it fills the
//! memory.

use std::io::Read;
use std::path::Path;

/// The largest input file hfriq reads: 1 GiB (a plan of the most runs an experiment may have,
/// 100 000, takes about half of it).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The bytes of the file at `path`, at most [`MAX_INPUT_BYTES`] of them.
///
/// # Errors
/// The file's own I/O error, or [`std::io::ErrorKind::FileTooLarge`] saying the bound when it
/// holds more.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("a.rules");
/// std::fs::write(&path, "# nothing yet\n").unwrap();
/// assert_eq!(hfriq::read_bounded(&path).unwrap(), b"# nothing yet\n");
/// ```
pub fn read_bounded(path: &Path) -> std::io::Result<Vec<u8>> {
    read_at_most(path, MAX_INPUT_BYTES)
}

/// The bytes of `path`, refused when there are more than `limit`.
fn read_at_most(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    read_stream_at_most(std::fs::File::open(path)?, limit)
}

/// The bytes of `reader` (a file, an archive's entry as it inflates), at most
/// [`MAX_INPUT_BYTES`] of them.
///
/// # Errors
/// As [`read_bounded`].
pub(crate) fn read_stream_bounded(reader: impl Read) -> std::io::Result<Vec<u8>> {
    read_stream_at_most(reader, MAX_INPUT_BYTES)
}

/// The bytes of `reader`, refused when there are more than `limit`.
fn read_stream_at_most(reader: impl Read, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("larger than {limit} bytes, the most hfriq reads from an input file"),
        ));
    }
    Ok(bytes)
}

/// The text of the file at `path` ([`read_bounded`]), which must be UTF-8.
///
/// # Errors
/// As [`read_bounded`], and [`std::io::ErrorKind::InvalidData`] for bytes that are not UTF-8.
pub fn read_text_bounded(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read_bounded(path)?)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, format!("not UTF-8 text: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_input_is_cut_at_the_bound() {
        let e = read_at_most(Path::new("/dev/zero"), 1 << 16).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::FileTooLarge);
        assert!(e.to_string().contains("larger than 65536 bytes"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("small");
        std::fs::write(&path, [7u8; 100]).unwrap();
        assert_eq!(read_at_most(&path, 100).unwrap().len(), 100);
        assert!(read_at_most(&path, 99).is_err());
    }
}
