//! The one error type of the pipeline: every failure names the file, the line (when there is
//! one) and what was expected.

use std::fmt;
use std::path::{Path, PathBuf};

/// A located pipeline error: `path:line: message`.
#[derive(Debug)]
pub struct Error {
    /// The file the error is about (may be a directory for batch-level errors).
    pub path: PathBuf,
    /// 1-based line number, when the error is tied to a line.
    pub line: Option<usize>,
    /// What went wrong and what was expected.
    pub kind: ErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The operating system refused a read or write.
    Io(String),
    /// The file holds no data at all.
    Empty,
    /// The file is not text (NUL bytes or invalid UTF-8).
    Binary,
    /// The content is not one of the accepted formats, or not of the format expected here.
    Format(String),
    /// A field that must be a number is not.
    NotANumber {
        /// The field as found.
        found: String,
    },
    /// A number is NaN or infinite.
    NotFinite {
        /// The field as found.
        found: String,
    },
    /// A value is out of its allowed set or range.
    Invalid(String),
    /// A check ran to the end and failed (results were written).
    CheckFailed(String),
}

impl Error {
    /// An error about `path`, at `line` if given.
    pub fn new(path: impl AsRef<Path>, line: Option<usize>, kind: ErrorKind) -> Self {
        Error {
            path: path.as_ref().to_path_buf(),
            line,
            kind,
        }
    }

    /// A [`ErrorKind::Format`] error.
    pub fn format(path: impl AsRef<Path>, line: Option<usize>, msg: impl Into<String>) -> Self {
        Self::new(path, line, ErrorKind::Format(msg.into()))
    }

    /// A [`ErrorKind::Invalid`] error.
    pub fn invalid(path: impl AsRef<Path>, line: Option<usize>, msg: impl Into<String>) -> Self {
        Self::new(path, line, ErrorKind::Invalid(msg.into()))
    }

    /// An I/O error on `path`.
    pub fn io(path: impl AsRef<Path>, err: std::io::Error) -> Self {
        Self::new(path, None, ErrorKind::Io(err.to_string()))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        match &self.kind {
            ErrorKind::Io(e) => write!(f, ": {e}"),
            ErrorKind::Empty => write!(f, ": the file is empty, expected data"),
            ErrorKind::Binary => write!(f, ": not a text file (NUL bytes or invalid UTF-8)"),
            ErrorKind::Format(m) | ErrorKind::Invalid(m) | ErrorKind::CheckFailed(m) => {
                write!(f, ": {m}")
            }
            ErrorKind::NotANumber { found } => write!(f, ": expected a number, found '{found}'"),
            ErrorKind::NotFinite { found } => {
                write!(f, ": expected a finite number, found '{found}'")
            }
        }
    }
}

impl std::error::Error for Error {}

/// Result with the pipeline's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// A TOML parse error of `text` (the file at `path`) as ours: its message at its 1-based
/// line.
pub fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> Error {
    let line = e
        .span()
        .map(|sp| text[..sp.start.min(text.len())].matches('\n').count() + 1);
    Error::format(path, line, e.message().to_string())
}

/// Parse a finite `f64` from a field, with the location for the error.
pub fn parse_f64(field: &str, path: &Path, line: usize) -> Result<f64> {
    let t = field.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(Error::new(
            path,
            Some(line),
            ErrorKind::NotFinite {
                found: t.to_string(),
            },
        )),
        Err(_) => {
            let lower = t.to_ascii_lowercase();
            let kind = if lower.contains("nan") || lower.contains("inf") {
                ErrorKind::NotFinite {
                    found: t.to_string(),
                }
            } else {
                ErrorKind::NotANumber {
                    found: t.chars().take(40).collect(),
                }
            };
            Err(Error::new(path, Some(line), kind))
        }
    }
}

/// Open an input file for reading: a regular file only, never waiting on a FIFO (a folder,
/// a FIFO, a device or a dangling symbolic link is refused naming what it is;
/// `hydrosim::input`). The file is noted as an input of the running command
/// ([`crate::session::note_input`]), on whichever of its threads this runs.
pub fn open_input(path: &Path) -> Result<std::fs::File> {
    let f = hydrosim::input::open(path).map_err(|e| Error::io(path, e))?;
    crate::session::note_input(path);
    Ok(f)
}

/// The first `limit` bytes of an input file (see [`open_input`]), for telling its kind from
/// its content; `None` when it cannot be opened or read (the reader then gives the error).
pub fn read_head(path: &Path, limit: u64) -> Option<Vec<u8>> {
    use std::io::Read;
    let f = open_input(path).ok()?;
    let mut head = Vec::new();
    f.take(limit).read_to_end(&mut head).ok()?;
    Some(head)
}

/// Refuse an input path that is not a regular file, naming what it is (see
/// [`open_input`]).
pub fn check_regular(path: &Path) -> Result<()> {
    hydrosim::input::check_regular(path).map_err(|e| Error::io(path, e))
}

/// The bytes of an input file (see [`open_input`]; noted as an input of the command).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let bytes = hydrosim::input::read(path).map_err(|e| Error::io(path, e))?;
    crate::session::note_input(path);
    Ok(bytes)
}

/// Read a file as text: refuses binary content, strips a UTF-8 BOM.
pub fn read_text(path: &Path) -> Result<String> {
    text_from_bytes(&read_bytes(path)?, path)
}

/// Decode bytes as text, refusing NUL bytes and invalid UTF-8.
pub fn text_from_bytes(bytes: &[u8], path: &Path) -> Result<String> {
    if bytes.contains(&0) {
        return Err(Error::new(path, None, ErrorKind::Binary));
    }
    let s = std::str::from_utf8(bytes).map_err(|_| Error::new(path, None, ErrorKind::Binary))?;
    Ok(s.strip_prefix('\u{feff}').unwrap_or(s).to_string())
}
