//! `sbp solve --out-moves FILE`: the moves written as they are made, through the one output
//! writer ([`Output`]: atomic for regular files).

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use sbp::puzzle::Move;
use sbp::solution::{MoveSink, Phase};

use super::output::Output;

/// Moves per line of a moves file.
const PER_LINE: usize = 16;

/// Writes moves as `label` + direction tokens (`7L 12U`), [`PER_LINE`] to a line, as they come.
pub struct MovesFile<'a> {
    file: Output,
    labels: &'a [String],
    count: usize,
    error: Option<std::io::Error>,
}

impl<'a> MovesFile<'a> {
    /// A moves file at `path` for a puzzle with these tile labels.
    pub fn create(path: &Path, labels: &'a [String]) -> anyhow::Result<MovesFile<'a>> {
        Ok(MovesFile {
            file: Output::create(path)?,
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
            self.file.write_all(b"\n")?;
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
        let result = write!(self.file, "{label}{}{end}", mv.dir.letter());
        self.count += 1;
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
}
