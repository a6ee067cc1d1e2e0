//! The progress bar of pattern-table builds, drawn on standard error when it is a terminal
//! (the library reports progress through [`BuildProgress`] and prints nothing itself).

use std::io::IsTerminal;
use std::sync::Mutex;

use sbp::optimal::BuildProgress;

/// An indicatif bar per table build; silent when standard error is not a terminal.
pub struct TableBar {
    show: bool,
    bar: Mutex<Option<indicatif::ProgressBar>>,
}

impl TableBar {
    /// A bar that draws only on a terminal.
    pub fn new() -> TableBar {
        TableBar {
            show: std::io::stderr().is_terminal(),
            bar: Mutex::new(None),
        }
    }
}

impl BuildProgress for TableBar {
    fn start(&self, index: usize, count: usize, tiles: usize, entries: u64) {
        if !self.show {
            return;
        }
        let bar = indicatif::ProgressBar::new(entries);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} {bar:30} {percent}%  {elapsed} elapsed (built once, then cached)",
            )
            .expect("valid template"),
        );
        bar.set_message(format!(
            "pattern database {}/{count} ({tiles} tiles, {entries} entries)",
            index + 1
        ));
        *self.bar.lock().expect("bar lock") = Some(bar);
    }

    fn advance(&self, settled: u64) {
        if let Some(b) = self.bar.lock().expect("bar lock").as_ref() {
            b.inc(settled);
        }
    }

    fn finish(&self) {
        if let Some(b) = self.bar.lock().expect("bar lock").take() {
            b.finish_and_clear();
        }
    }
}
