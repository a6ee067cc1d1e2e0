//! Shared pieces of the text readers: located parse errors, file reading and tokenizing.

use std::fmt;
use std::path::{Path, PathBuf};

/// A parse error located in a source file: `file:line:column: message` (1-based line and
/// column, the column counted in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// The file name as given (or a stand-in such as `<stdin>`).
    pub file: String,
    /// 1-based line number.
    pub line: usize,
    /// 1-based column (characters, not bytes).
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl ParseError {
    /// An error at `line`, `column` of `file`.
    pub fn new(file: &str, line: usize, column: usize, message: impl Into<String>) -> ParseError {
        ParseError {
            file: file.to_string(),
            line,
            column,
            message: message.into(),
        }
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for ParseError {}

/// Errors from reading a text file: the file could not be read, or its contents are wrong.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path that failed.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The contents do not parse.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// The input is larger than the limit (an endless stream such as `/dev/zero`, or the wrong
    /// file).
    #[error(
        "{}: larger than the input limit of {} MiB (an endless stream, or not the file meant?)",
        path.display(),
        limit >> 20
    )]
    TooLarge {
        /// The path read.
        path: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
}

/// The largest input any reader accepts, in bytes (256 MiB): several times the largest
/// MovingAI map, scenario or puzzle within the solve limits, and small enough that an endless
/// stream such as `/dev/zero` is refused within a fraction of a second.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Reads at most `limit` bytes of `path` (`-` for standard input), streaming: an input longer
/// than `limit` is refused as soon as the byte after the limit arrives, so memory stays within
/// `limit` whatever the source (a FIFO, a device, an endless stream).
///
/// # Errors
/// I/O failures and [`ReadError::TooLarge`].
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut buf = Vec::new();
    if path.as_os_str() == "-" {
        std::io::stdin()
            .lock()
            .take(limit + 1)
            .read_to_end(&mut buf)
            .map_err(io)?;
    } else {
        let file = std::fs::File::open(path).map_err(io)?;
        if let Ok(meta) = file.metadata() {
            if meta.is_dir() {
                return Err(io(std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "is a directory, not a file",
                )));
            }
            if meta.is_file() {
                buf.reserve(usize::try_from(meta.len().min(limit + 1)).unwrap_or(0));
            }
        }
        file.take(limit + 1).read_to_end(&mut buf).map_err(io)?;
    }
    if buf.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            limit,
        });
    }
    Ok(buf)
}

/// The name `path` goes by in messages: `<stdin>` for `-`, else the path as given.
pub fn source_name(path: &Path) -> String {
    if path.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// Reads `path` as UTF-8 text, `-` meaning standard input, up to [`MAX_INPUT_BYTES`]. A
/// leading byte-order mark is dropped; invalid UTF-8 is a [`ParseError`] at the first bad byte.
///
/// # Errors
/// I/O failures, an input above the limit, and invalid UTF-8.
pub fn read_text(path: &Path) -> Result<String, ReadError> {
    read_text_limited(path, MAX_INPUT_BYTES)
}

/// [`read_text`] with a size limit of `limit` bytes (see [`read_bytes`]).
///
/// # Errors
/// I/O failures, [`ReadError::TooLarge`] and invalid UTF-8.
///
/// # Panics
/// Never: the bytes before the first invalid one are valid UTF-8.
pub fn read_text_limited(path: &Path, limit: u64) -> Result<String, ReadError> {
    let bytes = read_bytes(path, limit)?;
    let mut text = String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let text = std::str::from_utf8(good).expect("valid prefix");
        let line = text.matches('\n').count() + 1;
        let column = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        ReadError::Parse(ParseError::new(
            &source_name(path),
            line,
            column,
            "invalid UTF-8",
        ))
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// A token of a line with its 1-based character column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token<'a> {
    /// 1-based column of the first character.
    pub column: usize,
    /// The text.
    pub text: &'a str,
}

/// Splits `line` at spaces and tabs, keeping each token's column. `O(len)`.
pub fn tokens(line: &str) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    let mut start: Option<(usize, usize)> = None; // (byte, column)
    let mut column = 0;
    for (byte, ch) in line.char_indices() {
        column += 1;
        let blank = ch == ' ' || ch == '\t' || ch == '\r';
        match (blank, start) {
            (false, None) => start = Some((byte, column)),
            (true, Some((b, c))) => {
                out.push(Token {
                    column: c,
                    text: &line[b..byte],
                });
                start = None;
            }
            _ => {}
        }
    }
    if let Some((b, c)) = start {
        out.push(Token {
            column: c,
            text: &line[b..],
        });
    }
    out
}

/// Column just past the last character of `line` (where a missing token would start).
pub fn end_column(line: &str) -> usize {
    line.trim_end().chars().count() + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_keep_columns() {
        let t = tokens("  a\tbc  d");
        let got: Vec<(usize, &str)> = t.iter().map(|t| (t.column, t.text)).collect();
        assert_eq!(got, vec![(3, "a"), (5, "bc"), (9, "d")]);
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let t = tokens("é x");
        assert_eq!(t[1].column, 3);
    }

    #[test]
    fn display_is_file_line_column() {
        let e = ParseError::new("g.txt", 3, 7, "bad");
        assert_eq!(e.to_string(), "g.txt:3:7: bad");
    }
}
