//! The module graph of `src/` has no circle: arrows point down (ARCHITECTURE.md).
//!
//! Every file is a module. A reference `crate::a::b::Item`, `super::x`, `self::x`, a child
//! module's name (`child::f`) or, in the binary, `sbp::a::Item`, is resolved to the file that
//! defines the item, following `pub use` re-exports of directory modules. A module's own unit
//! tests (`#[cfg(test)] mod tests { ... }`) are not part of the graph. The test fails on any
//! circle among files, and on any circle among the children of one module (their subtrees
//! taken as one node each), and prints the layers of the top-level modules.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path, `["optimal", "pdb"]`; the library root is `[]`, the binary's is `["<bin>"]`.
type ModPath = Vec<String>;

struct Module {
    file: PathBuf,
    /// Source with comments, strings and unit-test modules removed.
    code: String,
    /// Declared child modules.
    children: BTreeSet<String>,
    /// `pub use` re-exports: item name → the path it names.
    reexports: BTreeMap<String, Vec<String>>,
    /// Items defined here (fn, struct, enum, trait, type, const, static, macro).
    items: BTreeSet<String>,
}

fn strip(src: &str) -> String {
    // Comments and string/char literals out (a rough lexer is enough for this codebase).
    let b: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == '/' && b.get(i + 1) == Some(&'/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if b[i] == '/' && b.get(i + 1) == Some(&'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == '*' && b[i + 1] == '/') {
                i += 1;
            }
            i += 2;
        } else if b[i] == 'r' && (b.get(i + 1) == Some(&'#') || b.get(i + 1) == Some(&'"')) {
            // raw string r#"..."# or r"..."
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&'"') {
                out.push(b[i]);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|k| b.get(j + 1 + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if b[i] == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == '\'' && (b.get(i + 2) == Some(&'\'') || (b.get(i + 1) == Some(&'\\'))) {
            // a char literal ('a', '\n', '\''); lifetimes ('a) are left alone
            let mut j = i + 1;
            if b.get(j) == Some(&'\\') {
                j += 2;
                while j < b.len() && b[j] != '\'' {
                    j += 1;
                }
            } else {
                j += 1;
            }
            i = j + 1;
            out.push_str("' '");
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    remove_test_modules(&out)
}

/// Removes `#[cfg(test)] mod NAME { ... }` blocks.
fn remove_test_modules(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let after = &rest[at + "#[cfg(test)]".len()..];
        let trimmed = after.trim_start();
        if trimmed.starts_with("mod ") {
            if let Some(open) = after.find('{') {
                let semi = after.find(';').unwrap_or(usize::MAX);
                if semi < open {
                    rest = &after[semi + 1..];
                    continue;
                }
                let mut depth = 0;
                let mut end = after.len();
                for (k, ch) in after[open..].char_indices() {
                    match ch {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = open + k + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                rest = &after[end..];
                continue;
            }
        }
        rest = after;
    }
    out.push_str(rest);
    out
}

fn idents_after(code: &str, keyword: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (at, _) in code.match_indices(keyword) {
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let name: String = code[at + keyword.len()..]
            .chars()
            .skip_while(|c| *c == ' ')
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            found.push(name);
        }
    }
    found
}

/// `pub use a::b::{C, d::E as F};` → name → full path segments.
fn reexports(code: &str) -> BTreeMap<String, Vec<String>> {
    let mut map = BTreeMap::new();
    for stmt in code.split(';') {
        let s = stmt.trim();
        let Some(body) = s
            .strip_prefix("pub use ")
            .or_else(|| s.strip_prefix("pub(crate) use "))
        else {
            continue;
        };
        expand_use(
            &[],
            &body.replace(char::is_whitespace, ""),
            &mut |path, name| {
                map.insert(name, path);
            },
        );
    }
    map
}

fn expand_use(prefix: &[String], tree: &str, f: &mut dyn FnMut(Vec<String>, String)) {
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = tree[..open]
            .split("::")
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect();
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let mut p = prefix.to_vec();
        p.extend(head);
        let mut depth = 0;
        let mut start = 0;
        for (k, ch) in inner.char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand_use(&p, &inner[start..k], f);
                    start = k + 1;
                }
                _ => {}
            }
        }
        expand_use(&p, &inner[start..], f);
        return;
    }
    if tree.is_empty() {
        return;
    }
    let (path, alias) = match tree.split_once("as") {
        Some((p, a)) if tree.contains("::") || !p.is_empty() => (p, Some(a)),
        _ => (tree, None),
    };
    let mut segs: Vec<String> = prefix.to_vec();
    segs.extend(
        path.split("::")
            .filter(|s| !s.is_empty())
            .map(str::to_string),
    );
    let name = alias
        .map(str::to_string)
        .or_else(|| segs.last().cloned())
        .unwrap_or_default();
    if name == "self" {
        segs.pop();
        let n = segs.last().cloned().unwrap_or_default();
        f(segs, n);
    } else if name != "*" {
        f(segs, name);
    }
}

fn load(root: &Path) -> BTreeMap<ModPath, Module> {
    let mut modules = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src readable") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(root).expect("under src");
            let mut segs: Vec<String> = rel
                .iter()
                .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
                .collect();
            if segs.last().is_some_and(|s| s == "mod") {
                segs.pop();
            }
            if segs == ["lib"] {
                segs.clear();
            } else if segs == ["main"] {
                segs = vec!["<bin>".into()];
            } else if segs.first().is_some_and(|s| s == "cli") {
                segs.insert(0, "<bin>".into());
            }
            let code = strip(&std::fs::read_to_string(&path).expect("readable"));
            let children = idents_after(&code, "mod ")
                .into_iter()
                .filter(|n| n != "tests")
                .collect();
            let mut items = BTreeSet::new();
            for kw in [
                "fn ",
                "struct ",
                "enum ",
                "trait ",
                "type ",
                "const ",
                "static ",
                "macro_rules! ",
            ] {
                items.extend(idents_after(&code, kw));
            }
            let reexports = reexports(&code);
            modules.insert(
                segs,
                Module {
                    file: path,
                    code,
                    children,
                    reexports,
                    items,
                },
            );
        }
    }
    modules
}

/// The file defining `segs` (absolute from the library root or the binary root).
fn resolve(modules: &BTreeMap<ModPath, Module>, segs: &[String], depth: usize) -> Option<ModPath> {
    if depth > 8 {
        return None;
    }
    let mut k = segs.len();
    while k > 0 && !modules.contains_key(&segs[..k].to_vec()) {
        k -= 1;
    }
    let base: ModPath = segs[..k].to_vec();
    let module = modules.get(&base)?;
    if let Some(next) = segs.get(k)
        && !module.items.contains(next)
        && let Some(target) = module.reexports.get(next)
    {
        let abs = absolute(&base, target);
        let mut full = abs;
        full.extend(segs[k + 1..].iter().cloned());
        if let Some(r) = resolve(modules, &full, depth + 1) {
            return Some(r);
        }
    }
    Some(base)
}

/// A `use` path as written in module `at` made absolute.
fn absolute(at: &[String], path: &[String]) -> Vec<String> {
    let bin = at.first().is_some_and(|s| s == "<bin>");
    match path.first().map(String::as_str) {
        Some("crate") => {
            let mut v = if bin {
                vec!["<bin>".to_string()]
            } else {
                vec![]
            };
            v.extend(path[1..].iter().cloned());
            v
        }
        Some("sbp") => path[1..].to_vec(),
        Some("super") => {
            let mut v = at.to_vec();
            let mut rest = path;
            while rest.first().is_some_and(|s| s == "super") {
                v.pop();
                rest = &rest[1..];
            }
            v.extend(rest.iter().cloned());
            v
        }
        Some("self") => {
            let mut v = at.to_vec();
            v.extend(path[1..].iter().cloned());
            v
        }
        _ => {
            let mut v = at.to_vec();
            v.extend(path.iter().cloned());
            v
        }
    }
}

/// Paths `a::b::c` in `code` that start with `crate`, `super`, `self`, `sbp` or a child.
fn paths(code: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = (i == 0
            || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == ':'))
            && (chars[i].is_alphabetic() || chars[i] == '_');
        if !starts {
            i += 1;
            continue;
        }
        let mut segs = Vec::new();
        let mut j = i;
        loop {
            let s: String = chars[j..]
                .iter()
                .take_while(|c| c.is_alphanumeric() || **c == '_')
                .collect();
            j += s.chars().count();
            segs.push(s);
            if chars.get(j) == Some(&':') && chars.get(j + 1) == Some(&':') {
                j += 2;
                if chars.get(j) == Some(&'{') {
                    // a use tree: expand it
                    let mut depth = 0;
                    let mut end = j;
                    for (k, c) in chars[j..].iter().enumerate() {
                        match c {
                            '{' => depth += 1,
                            '}' => {
                                depth -= 1;
                                if depth == 0 {
                                    end = j + k + 1;
                                    break;
                                }
                            }
                            _ => {}
                        }
                    }
                    let tree: String = chars[j..end]
                        .iter()
                        .filter(|c| !c.is_whitespace())
                        .collect();
                    expand_use(&segs, &tree, &mut |p, _| out.push(p));
                    j = end;
                    segs.clear();
                    break;
                }
                if !(chars.get(j).is_some_and(|c| c.is_alphabetic() || *c == '_')) {
                    break;
                }
            } else {
                break;
            }
        }
        if segs.len() >= 2 {
            let head = segs[0].as_str();
            if matches!(head, "crate" | "super" | "self" | "sbp") || children.contains(head) {
                out.push(segs);
            }
        }
        i = j.max(i + 1);
    }
    out.retain(|p| {
        p.first().is_some_and(|h| {
            matches!(h.as_str(), "crate" | "super" | "self" | "sbp") || children.contains(h)
        })
    });
    out
}

fn graph(modules: &BTreeMap<ModPath, Module>) -> BTreeMap<ModPath, BTreeSet<ModPath>> {
    let mut g: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
    for (at, m) in modules {
        let entry = g.entry(at.clone()).or_default();
        // Facade lines (declaring and re-exporting children) are not dependencies of the
        // module's own code.
        let own: String = m
            .code
            .split(';')
            .filter(|s| {
                let t = s.trim_start();
                !(t.starts_with("pub use ")
                    || t.starts_with("pub(crate) use ")
                    || t.contains("mod ") && !t.contains('{'))
            })
            .collect::<Vec<_>>()
            .join(";");
        for p in paths(&own, &m.children) {
            let abs = absolute(at, &p);
            if abs.first().is_some_and(|s| s == "<bin>") && at.first().is_none_or(|s| s != "<bin>")
            {
                continue;
            }
            if let Some(target) = resolve(modules, &abs, 0)
                && &target != at
                && !(target.is_empty() && at.first().is_none_or(|s| s != "<bin>"))
            {
                entry.insert(target);
            }
        }
    }
    g
}

/// A circle in `g`, if any (depth-first search).
fn circle<T: Ord + Clone>(g: &BTreeMap<T, BTreeSet<T>>) -> Option<Vec<T>> {
    fn visit<T: Ord + Clone>(
        v: &T,
        g: &BTreeMap<T, BTreeSet<T>>,
        state: &mut BTreeMap<T, u8>,
        stack: &mut Vec<T>,
    ) -> Option<Vec<T>> {
        state.insert(v.clone(), 1);
        stack.push(v.clone());
        for w in g.get(v).into_iter().flatten() {
            match state.get(w).copied().unwrap_or(0) {
                1 => {
                    let from = stack.iter().position(|x| x == w).unwrap_or(0);
                    let mut c = stack[from..].to_vec();
                    c.push(w.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(w, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(v.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in g.keys() {
        if state.get(v).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(v, g, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

fn name(p: &ModPath) -> String {
    if p.is_empty() {
        "crate".into()
    } else {
        p.join("::")
    }
}

/// The graph among the children of `parent` (each child's subtree one node; the parent's own
/// file is the node `self`).
fn sibling_graph(
    parent: &ModPath,
    g: &BTreeMap<ModPath, BTreeSet<ModPath>>,
) -> BTreeMap<String, BTreeSet<String>> {
    let node = |p: &ModPath| -> Option<String> {
        if !p.starts_with(parent) {
            return None;
        }
        Some(
            p.get(parent.len())
                .cloned()
                .unwrap_or_else(|| "self".into()),
        )
    };
    let mut s: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, targets) in g {
        let Some(na) = node(a) else { continue };
        for b in targets {
            if let Some(nb) = node(b)
                && nb != na
            {
                s.entry(na.clone()).or_default().insert(nb);
            }
        }
        s.entry(na).or_default();
    }
    s
}

#[test]
fn the_module_graph_has_no_circle() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let modules = load(&root);
    let g = graph(&modules);
    let mut problems = Vec::new();
    if let Some(c) = circle(&g) {
        let files: Vec<String> = c
            .iter()
            .map(|p| {
                modules[p]
                    .file
                    .strip_prefix(&root)
                    .unwrap_or(&modules[p].file)
                    .display()
                    .to_string()
            })
            .collect();
        problems.push(format!("circle among files: {}", files.join(" → ")));
    }
    let parents: BTreeSet<ModPath> = modules
        .keys()
        .filter(|p| !modules[*p].children.is_empty())
        .cloned()
        .collect();
    for parent in &parents {
        let s = sibling_graph(parent, &g);
        if let Some(c) = circle(&s) {
            problems.push(format!(
                "circle among the children of {}: {}",
                name(parent),
                c.join(" → ")
            ));
        }
    }
    // The layers of the library's top-level modules, bottom first.
    let top = sibling_graph(&Vec::new(), &g);
    let mut layer: BTreeMap<String, usize> = BTreeMap::new();
    let mut changed = true;
    let mut rounds = 0;
    while changed && rounds < 100 {
        changed = false;
        rounds += 1;
        for (a, deps) in &top {
            let l = deps
                .iter()
                .map(|d| layer.get(d).copied().unwrap_or(0) + 1)
                .max()
                .unwrap_or(0);
            if layer.get(a).copied() != Some(l) {
                layer.insert(a.clone(), l);
                changed = true;
            }
        }
    }
    let mut by_layer: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for (m, l) in &layer {
        by_layer.entry(*l).or_default().push(m.clone());
    }
    println!("layers of src/ (bottom first; a module imports only from lower layers):");
    for (l, ms) in &by_layer {
        println!("  {l}: {}", ms.join(", "));
    }
    println!(
        "{} modules, {} import edges",
        modules.len(),
        g.values().map(BTreeSet::len).sum::<usize>()
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_checker_finds_a_planted_circle() {
    let mut g: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
    let a = vec!["a".to_string()];
    let b = vec!["b".to_string()];
    let c = vec!["b".to_string(), "c".to_string()];
    g.entry(a.clone()).or_default().insert(c.clone());
    g.entry(c.clone()).or_default();
    g.entry(b.clone()).or_default().insert(a.clone());
    assert!(circle(&g).is_none(), "a file-level DAG");
    // ... but a and b depend on each other's subtrees.
    let s = sibling_graph(&Vec::new(), &g);
    assert!(circle(&s).is_some());
    let code = strip("use crate::x::{y::Z, w};\n#[cfg(test)]\nmod tests { use crate::q::R; }\n");
    let p = paths(&code, &BTreeSet::new());
    assert_eq!(
        p,
        vec![vec!["crate", "x", "y", "Z"], vec!["crate", "x", "w"]]
    );
}
