//! The library's layering, pinned: every `src/**/*.rs` is read, its module
//! edges collected, and checked against [`LAYERS`].
//!
//! An edge is a path that names another module of the crate: in a `use`
//! declaration (`crate::…`, `super::…`, `self::…`, a child module, or
//! `prism::…` in the binary) or inline in the code (`crate::x::f()`,
//! `super::x::Y`).  Comments and string literals are stripped first.  A
//! path is resolved to the file that defines what it names, following
//! `use` re-exports (so `crate::Error` is `src/error.rs`).
//!
//! Two rules:
//! - **Layers.** A top-level module imports only from modules in lower
//!   layers of [`LAYERS`] (not from its own layer's other modules, not
//!   upward, not from a module the table does not list).
//! - **No file cycles.** No two files import from each other, directly or
//!   through others.  A module file declaring or re-exporting its own
//!   children (`mod.rs` → `child.rs`) is containment, not an import, so a
//!   child may still use `super::Thing`.
//!
//! A failure names the file, the line and the path.  To change the
//! layering, change [`LAYERS`] (and the same table in `src/lib.rs` and
//! ARCHITECTURE.md).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, bottom first: a module may import from the modules of the
/// layers below its own.  Modules listed but not (yet) present are fine.
/// The binary (`src/main.rs` and the modules it declares) is `cli`.
const LAYERS: &[&[&str]] = &[
    &["error", "math", "simd"],     // L0: generic foundations
    &["spectra"],                   // L1: sampled spectra, shapes, interpolation
    &["data"],                      // L2: the embedded CIE tables
    &["colorimetry"],               // L3: spectrum → XYZ, observers, illuminants
    &["adaptation"],                // L4: chromatic adaptation
    &["models"],                    // L5: XYZ ↔ the colour models
    &["temperature", "difference"], // L6: CCT and daylight; colour difference
    &["recovery"],                  // L7: RGB → spectrum
    &["io", "report"],              // L8: image and spectrum files; the colour report
    &["render"],                    // L9: the renderer
    &["cli"],                       // L10: the command line (binary)
];

/// The crate's library name, as the binary imports it.
const LIBRARY: &str = "prism";

#[test]
fn modules_import_only_from_lower_layers_and_files_form_no_cycle() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tree = ModuleTree::read(crate_dir);
    let edges = tree.edges();
    let mut failures = Vec::new();
    failures.extend(layer_violations(&tree, &edges));
    failures.extend(cycles(&tree, &edges));
    assert!(
        failures.is_empty(),
        "the layering (tests/layering.rs, LAYERS) is broken:\n{}",
        failures.join("\n")
    );
    // The scan found what it must: a sanity check on the reader itself.
    assert!(
        tree.files.len() > 40,
        "only {} files read",
        tree.files.len()
    );
    assert!(edges.len() > 100, "only {} edges found", edges.len());
    assert!(
        edges
            .iter()
            .any(|e| tree.files[e.from].binary && !tree.files[e.to].binary),
        "no edge from the binary into the library (`{LIBRARY}::…`) found"
    );
}

/// The reader on small inputs: comments, strings and char literals go,
/// lifetimes stay; `use` trees expand.
/// The checker itself fails where it must: a planted upward edge (spectra
/// → render), a module missing from [`LAYERS`] and a two-file cycle inside
/// one module are each reported with their file and line.
#[test]
fn planted_violations_are_reported() {
    let dir = tempfile::tempdir().expect("temp dir");
    let src = dir.path().join("src");
    fs::create_dir_all(src.join("render")).unwrap();
    let files = [
        (
            "lib.rs",
            "pub mod spectra;\npub mod render;\npub mod stray;\n",
        ),
        ("spectra.rs", "use crate::render::a::A;\npub struct S;\n"),
        ("stray.rs", "pub struct T;\n"),
        ("render/mod.rs", "pub mod a;\npub mod b;\n"),
        (
            "render/a.rs",
            "use super::b::B;\nuse crate::stray::T;\npub struct A;\n",
        ),
        ("render/b.rs", "use super::a::A;\npub struct B;\n"),
    ];
    for (name, text) in files {
        fs::write(src.join(name), text).unwrap();
    }
    let tree = ModuleTree::read(dir.path());
    let edges = tree.edges();
    let layers = layer_violations(&tree, &edges).join("\n");
    assert!(
        layers.contains("src/spectra.rs:1"),
        "upward edge not reported:\n{layers}"
    );
    assert!(
        layers.contains("src/render/a.rs:2"),
        "unlisted module not reported:\n{layers}"
    );
    let cycles = cycles(&tree, &edges).join("\n");
    assert!(
        cycles.contains("src/render/a.rs") && cycles.contains("src/render/b.rs"),
        "file cycle not reported:\n{cycles}"
    );
}

#[test]
fn reader_strips_comments_and_expands_use_trees() {
    let text = "use a::{b, c::{d, self}}; // crate::x\n/* super::y /* nested */ */ let s = \"crate::z\"; let c = '\"'; fn f<'a>(_: &'a str) {}\nr#\"crate::w\"#;";
    let code = strip(text);
    assert!(
        !code.contains("crate::") && !code.contains("super::"),
        "{code}"
    );
    assert!(code.contains("<'a>(_: &'a str)"), "{code}");
    assert_eq!(code.lines().count(), text.lines().count());
    let mut paths = Vec::new();
    expand_use_tree("a::{b, c::{d, self}}", &mut Vec::new(), &mut paths);
    assert_eq!(
        paths,
        ["a::b", "a::c::d", "a::c"].map(|p| p.split("::").map(String::from).collect::<Vec<_>>())
    );
}

/// One module-naming path found in a file.
#[derive(Debug, Clone)]
struct Edge {
    from: usize,
    to: usize,
    line: usize,
    path: String,
}

/// A source file and the module it is.
#[derive(Debug)]
struct File {
    path: PathBuf,
    /// `true` for the binary crate (`src/main.rs` and its modules).
    binary: bool,
    /// Module path inside its crate (`["recovery", "jakob2019"]`).
    module: Vec<String>,
    /// Comments and literals blanked out, line structure kept.
    code: String,
}

/// Every file of both crates, by module path.
struct ModuleTree {
    crate_dir: PathBuf,
    files: Vec<File>,
    /// (binary, module path) → file index.
    by_module: BTreeMap<(bool, Vec<String>), usize>,
}

impl ModuleTree {
    fn read(crate_dir: &Path) -> ModuleTree {
        let mut tree = ModuleTree {
            crate_dir: crate_dir.to_path_buf(),
            files: Vec::new(),
            by_module: BTreeMap::new(),
        };
        let src = crate_dir.join("src");
        tree.add(src.join("lib.rs"), false, Vec::new());
        if src.join("main.rs").exists() {
            tree.add(src.join("main.rs"), true, Vec::new());
        }
        // Every .rs file under src/ must be reached from a crate root.
        let reached: BTreeSet<PathBuf> = tree.files.iter().map(|f| f.path.clone()).collect();
        for file in rust_files(&src) {
            assert!(
                reached.contains(&file),
                "{} is not declared by any module (the scan would miss it)",
                tree.relative(&file)
            );
        }
        tree
    }

    /// Read `path` as module `module`, then its `mod name;` children.
    fn add(&mut self, path: PathBuf, binary: bool, module: Vec<String>) {
        let text = fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let code = strip(&text);
        let children = declared_modules(&code);
        let index = self.files.len();
        self.by_module.insert((binary, module.clone()), index);
        self.files.push(File {
            path: path.clone(),
            binary,
            module: module.clone(),
            code,
        });
        // Children of lib.rs, main.rs and mod.rs sit beside them; of foo.rs, in foo/.
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let dir = if module.is_empty() || stem == "mod" {
            path.parent().unwrap().to_path_buf()
        } else {
            path.with_extension("")
        };
        for child in children {
            let flat = dir.join(format!("{child}.rs"));
            let nested = dir.join(&child).join("mod.rs");
            let file = if flat.exists() { flat } else { nested };
            assert!(
                file.exists(),
                "{}: `mod {child};` has no file",
                self.relative(&path)
            );
            let mut m = module.clone();
            m.push(child);
            self.add(file, binary, m);
        }
    }

    fn relative(&self, path: &Path) -> String {
        path.strip_prefix(&self.crate_dir)
            .unwrap_or(path)
            .display()
            .to_string()
    }

    /// The layer-table name of a file: its top-level module; `cli` for the binary.
    fn top(&self, file: usize) -> &str {
        let f = &self.files[file];
        if f.binary {
            "cli"
        } else {
            f.module.first().map_or("", String::as_str)
        }
    }

    /// All module edges of all files (self-edges dropped).
    fn edges(&self) -> Vec<Edge> {
        let mut edges = Vec::new();
        for (from, file) in self.files.iter().enumerate() {
            for found in paths_in(&file.code) {
                let at: Vec<String> = file.module.iter().cloned().chain(found.inline).collect();
                if let Some(to) = self.resolve(file.binary, &at, &found.segments, 0)
                    && to != from
                {
                    edges.push(Edge {
                        from,
                        to,
                        line: found.line,
                        path: found.segments.join("::"),
                    });
                }
            }
        }
        edges
    }

    /// The file defining what `path` names, seen from module `at` of the
    /// library or the binary; `None` for paths outside both crates.
    fn resolve(&self, binary: bool, at: &[String], path: &[String], depth: usize) -> Option<usize> {
        let (mut crate_is_bin, mut module): (bool, Vec<String>);
        let mut rest = path;
        match path.first()?.as_str() {
            "crate" => {
                (crate_is_bin, module) = (binary, Vec::new());
                rest = &rest[1..];
            }
            LIBRARY if binary => {
                (crate_is_bin, module) = (false, Vec::new());
                rest = &rest[1..];
            }
            "self" | "super" => {
                (crate_is_bin, module) = (binary, at.to_vec());
                while let Some(first) = rest.first() {
                    match first.as_str() {
                        "self" => {}
                        "super" => {
                            module.pop()?;
                        }
                        _ => break,
                    }
                    rest = &rest[1..];
                }
            }
            child => {
                // A child module of the current one (edition 2018 paths).
                let mut m = at.to_vec();
                m.push(child.to_string());
                if !self.by_module.contains_key(&(binary, m)) {
                    return None;
                }
                (crate_is_bin, module) = (binary, at.to_vec());
            }
        }
        // Inline modules (`mod tests { … }`) are part of their file.
        while !self.by_module.contains_key(&(crate_is_bin, module.clone())) {
            module.pop()?;
        }
        // The longest prefix of `rest` that is a module.
        for segment in rest {
            let mut m = module.clone();
            m.push(segment.clone());
            if self.by_module.contains_key(&(crate_is_bin, m.clone())) {
                module = m;
                rest = &rest[1..];
            } else {
                break;
            }
        }
        let file = self.by_module[&(crate_is_bin, module.clone())];
        // An item re-exported (or imported) by that module: follow it.
        if let Some(name) = rest.first()
            && depth < 8
        {
            crate_is_bin = self.files[file].binary;
            for found in paths_in(&self.files[file].code) {
                let target = &found.segments;
                if found.from_use
                    && found.inline.is_empty()
                    && target.len() > 1
                    && target.last() == Some(name)
                    && let Some(to) = self.resolve(crate_is_bin, &module, target, depth + 1)
                {
                    return Some(to);
                }
            }
        }
        Some(file)
    }

    /// Whether `to` is `from` or inside it (a module's own descendant).
    fn contains(&self, from: usize, to: usize) -> bool {
        let (a, b) = (&self.files[from], &self.files[to]);
        a.binary == b.binary && b.module.starts_with(&a.module)
    }
}

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

fn layer_violations(tree: &ModuleTree, edges: &[Edge]) -> Vec<String> {
    let mut out = Vec::new();
    for e in edges {
        let (from, to) = (tree.top(e.from), tree.top(e.to));
        if from == to || from.is_empty() || to.is_empty() {
            continue;
        }
        let why = match (layer_of(from), layer_of(to)) {
            (None, _) => format!("module `{from}` is not in LAYERS"),
            (_, None) => format!("module `{to}` is not in LAYERS"),
            (Some(a), Some(b)) if b == a => format!("`{from}` and `{to}` share layer L{a}"),
            (Some(a), Some(b)) if b > a => {
                format!("`{from}` (L{a}) imports upward from `{to}` (L{b})")
            }
            _ => continue,
        };
        out.push(format!(
            "  {}:{}: `{}`: {why}",
            tree.relative(&tree.files[e.from].path),
            e.line,
            e.path
        ));
    }
    out
}

/// Every strongly connected set of more than one file, with its edges.
fn cycles(tree: &ModuleTree, edges: &[Edge]) -> Vec<String> {
    let n = tree.files.len();
    let mut next: Vec<Vec<&Edge>> = vec![Vec::new(); n];
    for e in edges {
        if !tree.contains(e.from, e.to) {
            next[e.from].push(e);
        }
    }
    // Tarjan's strongly connected components.
    struct State<'a> {
        next: &'a [Vec<&'a Edge>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        count: usize,
        components: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.count);
        s.low[v] = s.count;
        s.count += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        let next = s.next;
        for e in &next[v] {
            let w = e.to;
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(i) if s.on_stack[w] => s.low[v] = s.low[v].min(i),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            s.components.push(component);
        }
    }
    let mut s = State {
        next: &next,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        count: 0,
        components: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    let mut out = Vec::new();
    for component in s.components.iter().filter(|c| c.len() > 1) {
        let names: Vec<String> = component
            .iter()
            .map(|&f| tree.relative(&tree.files[f].path))
            .collect();
        out.push(format!("  file cycle: {}", names.join(" ⇄ ")));
        for &f in component {
            for e in &next[f] {
                if component.contains(&e.to) {
                    out.push(format!(
                        "    {}:{}: `{}` → {}",
                        tree.relative(&tree.files[f].path),
                        e.line,
                        e.path,
                        tree.relative(&tree.files[e.to].path)
                    ));
                }
            }
        }
    }
    out
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out
}

/// `text` with comments, string, byte-string, raw-string and char literals
/// replaced by spaces (newlines kept, so line numbers hold).
fn strip(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < c.len() {
        let at = |k: usize| c.get(k).copied().unwrap_or('\0');
        if at(i) == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if at(i) == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if at(i) == '/' && at(i + 1) == '*' {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if at(i) == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if (at(i) == 'r' || (at(i) == 'b' && at(i + 1) == 'r'))
            && !is_ident(at(i.wrapping_sub(1)))
            && {
                let s = if at(i) == 'b' { i + 2 } else { i + 1 };
                let mut k = s;
                while at(k) == '#' {
                    k += 1;
                }
                at(k) == '"'
            }
        {
            // Raw string: r"…", r#"…"#, br"…".
            let s = if at(i) == 'b' { i + 2 } else { i + 1 };
            let mut k = s;
            while at(k) == '#' {
                k += 1;
            }
            let hashes = k - s;
            for _ in i..=k {
                out.push(' ');
            }
            i = k + 1;
            while i < c.len() {
                if c[i] == '"' && (0..hashes).all(|h| at(i + 1 + h) == '#') {
                    for _ in 0..=hashes {
                        out.push(' ');
                    }
                    i += 1 + hashes;
                    break;
                }
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if at(i) == '"' {
            i = blank_quoted(&c, i, '"', &mut out);
        } else if at(i) == '\'' && (at(i + 1) == '\\' || at(i + 2) == '\'') {
            // A char literal ('x', '\n', '\u{…}'), not a lifetime.
            i = blank_quoted(&c, i, '\'', &mut out);
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// A blank for `ch` (newlines kept, so line numbers stay).
fn blank(out: &mut String, ch: char) {
    out.push(if ch == '\n' { '\n' } else { ' ' });
}

/// Blanks the literal quoted by `quote` that opens at `c[i]` (escapes
/// skipped) and returns the index just after it.
fn blank_quoted(c: &[char], mut i: usize, quote: char, out: &mut String) -> usize {
    out.push(' ');
    i += 1;
    while i < c.len() && c[i] != quote {
        if c[i] == '\\' {
            out.push(' ');
            i += 1;
        }
        if i < c.len() {
            blank(out, c[i]);
            i += 1;
        }
    }
    out.push(' ');
    i + 1
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Names of the `mod name;` declarations (files), not inline `mod name { … }`.
fn declared_modules(code: &str) -> Vec<String> {
    let words = tokens(code);
    let mut out = Vec::new();
    for w in words.windows(3) {
        if w[0].1 == "mod" && is_ident_str(&w[1].1) && w[2].1 == ";" {
            out.push(w[1].1.clone());
        }
    }
    out
}

fn is_ident_str(s: &str) -> bool {
    s.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && s.chars().all(is_ident)
}

/// The code as (byte offset, token): identifiers, `::` and single punctuation.
fn tokens(code: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let b: Vec<(usize, char)> = code.char_indices().collect();
    let mut i = 0;
    while i < b.len() {
        let (at, ch) = b[i];
        if ch.is_whitespace() {
            i += 1;
        } else if is_ident(ch) {
            let start = i;
            while i < b.len() && is_ident(b[i].1) {
                i += 1;
            }
            out.push((at, b[start..i].iter().map(|x| x.1).collect()));
        } else if ch == ':' && b.get(i + 1).is_some_and(|x| x.1 == ':') {
            out.push((at, "::".to_string()));
            i += 2;
        } else {
            out.push((at, ch.to_string()));
            i += 1;
        }
    }
    out
}

/// A path found in a file.
struct Found {
    line: usize,
    segments: Vec<String>,
    /// The inline modules (`mod tests { … }`) it sits in.
    inline: Vec<String>,
    /// From a `use` declaration (an import or re-export).
    from_use: bool,
}

/// Every module-naming path of a file.  `use` declarations are expanded;
/// elsewhere, paths starting with `crate`, `super`, `self` or the
/// library's name.
fn paths_in(code: &str) -> Vec<Found> {
    let toks = tokens(code);
    let line_of = |offset: usize| code[..offset].matches('\n').count() + 1;
    // Inline modules: `mod name {` … its closing brace.
    let mut inline: Vec<(String, usize)> = Vec::new(); // (name, brace depth inside)
    let mut depth = 0usize;
    let mut out = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        let t = toks[i].1.as_str();
        match t {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if inline.last().is_some_and(|(_, d)| *d == depth + 1) {
                    inline.pop();
                }
            }
            _ => {}
        }
        if t == "mod" && toks.get(i + 2).is_some_and(|x| x.1 == "{") {
            inline.push((toks[i + 1].1.clone(), depth + 1));
            depth += 1;
            i += 3;
            continue;
        }
        let inside: Vec<String> = inline.iter().map(|(n, _)| n.clone()).collect();
        if t == "use" && toks.get(i.wrapping_sub(1)).is_none_or(|x| x.1 != "::") {
            // A `use` declaration up to its `;`.
            let start = toks[i].0;
            let end = toks[i..]
                .iter()
                .find(|x| x.1 == ";")
                .map_or(code.len(), |x| x.0);
            let mut paths = Vec::new();
            expand_use_tree(&code[start + 3..end], &mut Vec::new(), &mut paths);
            for segments in paths {
                out.push(Found {
                    line: line_of(start),
                    segments,
                    inline: inside.clone(),
                    from_use: true,
                });
            }
            while i < toks.len() && toks[i].1 != ";" {
                i += 1;
            }
            i += 1;
            continue;
        }
        let starts_path = matches!(t, "crate" | "super" | "self" | LIBRARY)
            && toks.get(i + 1).is_some_and(|x| x.1 == "::")
            && !toks
                .get(i.wrapping_sub(1))
                .is_some_and(|x| x.1 == "::" || x.1 == "$");
        if starts_path {
            let mut path = vec![t.to_string()];
            let mut k = i + 1;
            while toks.get(k).is_some_and(|x| x.1 == "::")
                && toks.get(k + 1).is_some_and(|x| is_ident_str(&x.1))
            {
                path.push(toks[k + 1].1.clone());
                k += 2;
            }
            out.push(Found {
                line: line_of(toks[i].0),
                segments: path,
                inline: inside,
                from_use: false,
            });
            i = k;
            continue;
        }
        i += 1;
    }
    out
}

/// `a::{b, c::{d, self}} as e`-style use trees → full paths (aliases and
/// globs dropped: `a::*` is the module `a`).
fn expand_use_tree(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = segments(&tree[..open]);
        let close = tree.rfind('}').expect("balanced use tree");
        let inner = &tree[open + 1..close];
        let n = prefix.len();
        prefix.extend(head);
        // Split on top-level commas.
        let (mut level, mut start) = (0, 0);
        for (k, ch) in inner.char_indices() {
            match ch {
                '{' => level += 1,
                '}' => level -= 1,
                ',' if level == 0 => {
                    expand_use_tree(&inner[start..k], prefix, out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        expand_use_tree(&inner[start..], prefix, out);
        prefix.truncate(n);
    } else if !tree.is_empty() {
        let tree = tree.split(" as ").next().unwrap();
        let mut path = prefix.clone();
        for s in segments(tree) {
            if s == "self" && !path.is_empty() {
                continue;
            }
            path.push(s);
        }
        if !path.is_empty() {
            out.push(path);
        }
    }
}

fn segments(s: &str) -> Vec<String> {
    s.split("::")
        .map(str::trim)
        .filter(|x| !x.is_empty() && *x != "*")
        .map(String::from)
        .collect()
}
