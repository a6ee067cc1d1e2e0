//! `sbp solve --out-moves FILE`: the moves written as they are made, atomically.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::Context;
use sbp::agents::{MoveSink, Phase};
use sbp::puzzle::Move;

/// Moves per line of a moves file.
const PER_LINE: usize = 16;

/// A file written through a temporary file in the same directory and renamed into place by
/// [`commit`](Self::commit); dropped uncommitted, the temporary file is removed and `path` is
/// left as it was.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file for `path`.
    pub fn create(path: &Path) -> anyhow::Result<AtomicFile> {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path.file_name().context("output path has no file name")?;
        let tmp = dir.join(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file =
            File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The open file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("open until committed")
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let mut writer = self.writer.take().expect("open until committed");
        writer.flush()?;
        writer.get_ref().sync_all()?;
        drop(writer);
        std::fs::rename(&self.tmp, &self.path)
            .with_context(|| format!("cannot write {}", self.path.display()))
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes moves as `label` + direction tokens (`7L 12U`), [`PER_LINE`] to a line, as they come.
pub struct MovesFile<'a> {
    file: AtomicFile,
    labels: &'a [String],
    count: usize,
    error: Option<std::io::Error>,
}

impl<'a> MovesFile<'a> {
    /// A moves file at `path` for a puzzle with these tile labels.
    pub fn create(path: &Path, labels: &'a [String]) -> anyhow::Result<MovesFile<'a>> {
        Ok(MovesFile {
            file: AtomicFile::create(path)?,
            labels,
            count: 0,
            error: None,
        })
    }

    /// Ends the last line and renames the file into place; the first write error, if any.
    pub fn commit(mut self) -> anyhow::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e).context("cannot write the moves file");
        }
        if self.count % PER_LINE != 0 {
            self.file.writer().write_all(b"\n")?;
        }
        self.file.commit()
    }
}

impl MoveSink for MovesFile<'_> {
    fn push(&mut self, mv: Move, _phase: Phase) {
        if self.error.is_some() {
            return;
        }
        let end = if (self.count + 1) % PER_LINE == 0 {
            '\n'
        } else {
            ' '
        };
        let label = &self.labels[mv.tile as usize];
        let result = write!(self.file.writer(), "{label}{}{end}", mv.dir.letter());
        self.count += 1;
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
}
