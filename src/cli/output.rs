//! The one writer of every output file (`--out`, `--out-plan`, `--out-moves`, `--svg`,
//! `--svg-frames`, `--cast`, `--plot`, ...).
//!
//! - A regular file, or a path that does not exist yet, is written through a temporary file
//!   beside it and renamed into place when complete, so it never holds a half-written result.
//! - A symlink is followed: its final target is written (atomically when that is a regular file
//!   or does not exist yet), the link itself stays.
//! - Anything else that exists — a FIFO, a character or block device such as `/dev/null` or
//!   `/dev/stdout`, a socket — is opened and written in place: renaming over it would replace
//!   the device by a regular file, and no temporary file is ever created beside it (in `/dev`).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, bail};

/// How many symlinks are followed before the path counts as a loop (as Linux's `ELOOP`).
const MAX_LINKS: usize = 40;

/// Where the bytes go until [`Output::commit`].
enum Target {
    /// A temporary file, renamed to `dest` on commit.
    Atomic { tmp: PathBuf, dest: PathBuf },
    /// The file itself (a FIFO or a device), written in place.
    Direct,
}

/// An output file being written (see the module documentation for what happens to FIFOs,
/// devices and symlinks). Dropped without [`commit`](Self::commit), a temporary file is
/// removed and the destination is left as it was.
pub struct Output {
    path: PathBuf,
    target: Target,
    writer: Option<BufWriter<File>>,
}

/// `path` with every symlink in its last component followed (relative links resolve against
/// the link's directory). A dangling link gives the path it points at.
fn resolve_links(path: &Path) -> anyhow::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)
                    .with_context(|| format!("cannot read the symlink {}", current.display()))?;
                current = if link.is_absolute() {
                    link
                } else {
                    current.parent().unwrap_or(Path::new("")).join(link)
                };
            }
            _ => return Ok(current),
        }
    }
    bail!("{}: too many levels of symbolic links", path.display())
}

/// A temporary name beside `dest`, unique within this process.
fn temp_beside(dest: &Path) -> anyhow::Result<PathBuf> {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let dir = dest
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = dest
        .file_name()
        .with_context(|| format!("{}: the output path has no file name", dest.display()))?;
    Ok(dir.join(format!(
        ".{}.{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    )))
}

impl Output {
    /// Opens `path` for writing: a temporary file beside a regular (or new) file, the file
    /// itself for a FIFO or a device.
    ///
    /// # Errors
    /// A directory as the output, a symlink loop, and the operating system's refusals, each
    /// naming the path.
    pub fn create(path: &Path) -> anyhow::Result<Output> {
        let dest = resolve_links(path)?;
        let existing = std::fs::metadata(&dest).ok();
        if existing.as_ref().is_some_and(std::fs::Metadata::is_dir) {
            bail!("{}: is a directory, not an output file", path.display());
        }
        let (file, target) = match existing {
            Some(meta) if !meta.is_file() => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&dest)
                    .with_context(|| format!("cannot open {} for writing", path.display()))?;
                (file, Target::Direct)
            }
            _ => {
                let tmp = temp_beside(&dest)?;
                let file = File::create(&tmp).with_context(|| {
                    let dir = tmp.parent().unwrap_or(Path::new("."));
                    format!(
                        "cannot write {}: cannot create a temporary file in {} (the output is written beside itself and renamed into place)",
                        path.display(),
                        dir.display()
                    )
                })?;
                (file, Target::Atomic { tmp, dest })
            }
        };
        Ok(Output {
            path: path.to_path_buf(),
            target,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The buffered writer (open until committed).
    fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("open until committed")
    }

    /// Flushes; for a temporary file also syncs it and renames it into place.
    ///
    /// # Errors
    /// A failed write, sync or rename, naming the path.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let mut writer = self.writer.take().expect("open until committed");
        let what = || format!("cannot write {}", self.path.display());
        writer.flush().with_context(what)?;
        let file = writer
            .into_inner()
            .map_err(std::io::IntoInnerError::into_error);
        let file = file.with_context(what)?;
        match &self.target {
            Target::Direct => Ok(()),
            Target::Atomic { tmp, dest } => {
                file.sync_all().with_context(what)?;
                drop(file);
                let renamed = std::fs::rename(tmp, dest).with_context(what);
                if renamed.is_err() {
                    let _ = std::fs::remove_file(tmp);
                }
                renamed
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer().write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if self.writer.take().is_some()
            && let Target::Atomic { tmp, .. } = &self.target
        {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Writes `bytes` to `path` through an [`Output`]: atomically for a regular (or new) file, in
/// place for a FIFO or a device, through symlinks to their target.
///
/// # Errors
/// Those of [`Output::create`] and [`Output::commit`].
pub fn write_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut out = Output::create(path)?;
    out.write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    out.commit()
}

/// Writes to `path` what `fill` writes into an [`Output`], committed only when `fill`
/// succeeds (streamed: nothing is held in memory beyond the buffer).
///
/// # Errors
/// Those of `fill` and of [`Output`].
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut Output) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let mut out = Output::create(path)?;
    fill(&mut out)?;
    out.commit()
}
