//! A writer that counts the bytes it passes on: the size of a page or picture written to a
//! stream, known without seeking or buffering it.

use std::io::Write;

/// Wraps a writer and counts the bytes written through it. O(1) per write.
#[derive(Debug)]
pub struct CountingWriter<W> {
    inner: W,
    bytes: u64,
}

impl<W> CountingWriter<W> {
    /// Starts counting at zero.
    pub fn new(inner: W) -> Self {
        CountingWriter { inner, bytes: 0 }
    }

    /// The bytes written so far.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The wrapped writer and the count.
    pub fn into_parts(self) -> (W, u64) {
        (self.inner, self.bytes)
    }
}

impl<W: Write> Write for CountingWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_what_reaches_the_inner_writer() {
        let mut w = CountingWriter::new(Vec::new());
        w.write_all(b"hello").unwrap();
        write!(w, " {}", 42).unwrap();
        assert_eq!(w.bytes(), 8);
        let (inner, n) = w.into_parts();
        assert_eq!(inner, b"hello 42");
        assert_eq!(n, 8);
    }
}
