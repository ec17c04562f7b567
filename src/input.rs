//! Reading files that a scene names: only regular files (a FIFO would block, `/dev/zero`
//! would never end), their length checked before reading, and the read itself stopped
//! past the limit in case the file grows meanwhile.

use std::io::Read;
use std::path::Path;

/// Why a bounded read failed.
#[derive(Debug)]
pub enum ReadError {
    /// The file could not be opened or read.
    Io(std::io::Error),
    /// A device, FIFO, socket or directory.
    NotAFile,
    /// Longer than the limit (`len` bytes where known).
    TooLarge {
        /// The file's length, where it was known before reading.
        len: Option<u64>,
        /// The limit in bytes.
        limit: u64,
    },
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::NotAFile => write!(f, "not a regular file"),
            ReadError::TooLarge { len: Some(len), limit } => write!(f, "{len} bytes exceed the limit of {limit}"),
            ReadError::TooLarge { len: None, limit } => write!(f, "the file exceeds the limit of {limit} bytes"),
        }
    }
}

/// The contents of the regular file at `path`, at most `limit` bytes.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let meta = std::fs::metadata(path).map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile);
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge { len: Some(meta.len()), limit });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    file.take(limit + 1).read_to_end(&mut bytes).map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { len: None, limit });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_oversized_files_are_refused_without_reading_them() {
        assert!(matches!(read_bounded(Path::new("/dev/zero"), 1 << 20), Err(ReadError::NotAFile)));
        assert!(matches!(read_bounded(Path::new("/"), 1 << 20), Err(ReadError::NotAFile)));
        let p = std::env::temp_dir().join(format!("shade-bounded-{}", std::process::id()));
        std::fs::write(&p, [7u8; 100]).unwrap();
        assert_eq!(read_bounded(&p, 100).unwrap().len(), 100);
        let e = read_bounded(&p, 99).unwrap_err();
        assert_eq!(e.to_string(), "100 bytes exceed the limit of 99");
        let _ = std::fs::remove_file(&p);
    }
}
