//! `sbp completions SHELL` and `sbp man`: what a command-line tool installs besides itself.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use clap_complete::Shell;
use clap_mangen::roff::{Roff, bold, roman};

use super::EXIT_OK;

/// Arguments of `sbp completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    #[arg(value_enum)]
    shell: Shell,
}

/// Arguments of `sbp man`.
#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write one page per command (`sbp.1`, `sbp-solve.1`, `sbp-graph-field.1`, ...) into this
    /// directory instead of printing `sbp.1`.
    #[arg(long, value_name = "DIR")]
    dir: Option<PathBuf>,
}

/// Prints the completion script for a shell, for the command-line definition `cmd`.
pub fn completions(args: &CompletionsArgs, mut cmd: clap::Command) -> anyhow::Result<u8> {
    // Generated into memory first: clap_complete panics on a failed write, and a closed pipe
    // (`sbp completions zsh | head -1`) is a normal end.
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "sbp", &mut buf);
    let mut out = std::io::stdout().lock();
    out.write_all(&buf)?;
    out.flush()?;
    Ok(EXIT_OK)
}

/// Prints the top-level manual page of the command-line definition `cmd`, or writes every
/// command's page into a directory.
pub fn man(args: &ManArgs, cmd: clap::Command) -> anyhow::Result<u8> {
    // No `help` subcommand in the pages: it has no page of its own (`sbp-help(1)`).
    let mut cmd = cmd.disable_help_subcommand(true);
    cmd.build();
    if let Some(dir) = &args.dir {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        write_pages(cmd, dir, true)
            .with_context(|| format!("cannot write the pages into {}", dir.display()))?;
    } else {
        let page = page(&clap_mangen::Man::new(cmd), true)?;
        let mut out = std::io::stdout().lock();
        out.write_all(page.as_bytes())?;
        out.flush()?;
    }
    Ok(EXIT_OK)
}

/// Writes the page of `cmd` and of each of its visible subcommands, recursively, into `dir`
/// (`sbp.1`, `sbp-solve.1`, `sbp-graph-field.1`, ...).
fn write_pages(cmd: clap::Command, dir: &Path, top: bool) -> std::io::Result<()> {
    for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()).cloned() {
        write_pages(sub, dir, false)?;
    }
    let man = clap_mangen::Man::new(cmd);
    let path = dir.join(man.get_filename());
    std::fs::write(path, page(&man, top)?)
}

/// One page: what `clap_mangen` generates from the argument definitions, with the sections it
/// cannot know inserted before VERSION: the puzzle FORMAT, EXIT STATUS, FILES and EXAMPLES on
/// the top-level page; EXIT STATUS and SEE ALSO on each command's page.
fn page(man: &clap_mangen::Man, top: bool) -> std::io::Result<String> {
    let mut buf = Vec::new();
    man.render(&mut buf)?;
    let generated = String::from_utf8_lossy(&buf).into_owned();
    let mut extra = Roff::default();
    if top {
        section(&mut extra, "FORMAT", FORMAT);
    }
    section(&mut extra, "EXIT STATUS", EXIT_STATUS);
    if top {
        section(&mut extra, "FILES", FILES);
        section(&mut extra, "EXAMPLES", EXAMPLES);
    } else {
        section(&mut extra, "SEE ALSO", SEE_ALSO);
    }
    let extra = extra.to_roff();
    Ok(match generated.find("\n.SH VERSION") {
        Some(at) => format!("{}\n{}{}", &generated[..at], extra, &generated[at + 1..]),
        None => generated + &extra,
    })
}

/// Appends a section: paragraphs separated by empty lines; a paragraph whose lines start with
/// `$ ` is an example, set as indented literal lines.
fn section(roff: &mut Roff, name: &str, text: &str) {
    roff.control("SH", [name]);
    for paragraph in text.trim().split("\n\n") {
        if paragraph.starts_with("$ ") || paragraph.starts_with("  ") {
            roff.control("PP", [])
                .control("RS", ["4"])
                .control("nf", []);
            for line in paragraph.lines() {
                roff.text([roman(line)]);
            }
            roff.control("fi", []).control("RE", []);
        } else if let Some((tag, body)) = paragraph.split_once(" :: ") {
            roff.control("TP", []).text([bold(tag)]).text([roman(body)]);
        } else {
            roff.control("PP", [])
                .text([roman(paragraph.replace('\n', " "))]);
        }
    }
}

const FORMAT: &str = "
A puzzle file holds the start board and, after an empty line, an optional goal board. Each \
board row is one line of cells separated by spaces: . is a blank, # a wall, anything else \
(letters, digits, _ and -) a tile label; 0 is a label, not a blank. Lines starting with ; are \
comments. Without a goal block the goal puts the labels in ascending order (numeric when all \
are integers) row-major over the open cells, the blanks last. A file argument of - reads \
standard input.

  ; a comment line
   7  .  12
   1  #  3

   1  3  7
  12  #  .

Errors name the file, line and column. MovingAI maps (.map: type octile, height, width, map, \
then the rows; . G S passable, anything else blocked) and scenarios (.scen, version 1, one \
agent a line: bucket, map, width, height, start x, start y, goal x, goal y, length) are read \
by solve, check, gen --map and mapf; x is the column, y the row.";

const EXIT_STATUS: &str = "
0 :: Success: solved, solvable, written, or a valid plan.

1 :: Not solved: a best-effort planner gave up or a limit (--time-limit, --max-nodes) was \
reached; check: the verdict is unknown (a resource limit); batch: a solution failed its \
replay or a claimed optimum is wrong; mapf --check: the plan is invalid.

2 :: Bad usage or bad input; the message names the file, line and column.

3 :: Proven unsolvable (the reason is printed).

130, 143 :: sbp batch stopped by SIGINT or SIGTERM after the record being written; its \
journal FILE.partial.jsonl is kept for --resume.";

const FILES: &str = "
$XDG_CACHE_HOME/sbp, else $HOME/.cache/sbp :: The pattern-database cache of --planner \
optimal and bounded: one file per pattern (a header naming the board, the pattern and the \
abstraction, one byte per placement, a checksum), built once and rebuilt when a file does not \
match; --pdb-dir DIR uses DIR instead. Nothing else is written there.

FILE.partial.jsonl :: The journal of sbp batch --out FILE: finished records, one a line, \
removed once FILE is complete; --resume continues from it.";

const EXAMPLES: &str = "
$ sbp solve puzzles/15-2blank.txt
$ sbp solve puzzles/15-2blank.txt --format json
$ sbp solve puzzles/8-1blank.txt --animate
$ sbp solve puzzles/15-1blank.txt --planner optimal
$ sbp check puzzles/15-unsolvable.txt
$ sbp gen --size 6x6 --blanks 2 | sbp solve -
$ sbp batch --size 3x3,4x4 --blanks 1,2 --count 100 --planner field,hybrid
$ sbp mapf MAP.map --scen MAP.scen --agents 200 --out plan.txt
$ sbp graph field graph.txt --source 1 --target 5

The bundled puzzles are in puzzles/ of the source tree; its README and docs/guide.md describe \
every command, format and output.";

// A plain paragraph, not a tagged one: a bold tag would set the reference as `\fBsbp(1)`.
const SEE_ALSO: &str = "
sbp(1): the puzzle format, exit status, files and examples; sbp man --dir DIR writes every \
command page.";
