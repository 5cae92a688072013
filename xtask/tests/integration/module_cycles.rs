//! ARCHITECTURE.md: "No module imports one that imports it back", in every
//! crate of the workspace, through a circle of any length.
//!
//! The graph is read from the sources, not from the compiler, so that this
//! test compiles no engine.
//!
//! **Modules.** A crate's modules are found from its roots (each lib and bin
//! target under `src/`, from `cargo metadata`) by following `mod`
//! declarations: `src/foo.rs` or `src/foo/mod.rs` is `foo`, `src/foo/bar.rs`
//! is `foo::bar`, and an inline `mod tests { … }` in `foo.rs` is
//! `foo::tests`. Every `.rs` file under a member's `src/` must be one of
//! them, so that no file escapes the check.
//!
//! **Edges.** A → B when a `use` declaration of A, or a path in A's code,
//! names B or an item of B: paths from `crate::`, `super::` and `self::`, and
//! paths from a name A has in scope (a child module, an import, a child or
//! import of a module A glob-imports). A name reached through an import or
//! re-export counts as the module that defines the item: `crate::Sample`,
//! with `pub use sample::Sample` in lib.rs, is an edge to `sample`, so a
//! circle cannot hide behind a facade (a name a module has by a glob
//! import counts as that module). Paths in comments and strings, and paths
//! into other crates, are not edges.
//!
//! **Not edges: a module's own ancestors.** A module naming an item defined
//! in one of its ancestors (`super::Results` in `report/html.rs`,
//! `super::positive_list` in `commands/run.rs`, `use super::*` in a `mod
//! tests`) makes no edge, and neither does declaring `mod child`. A module's
//! items are the context its submodules are written in, as a file's items
//! are for its `mod tests`: a parent that calls its children while they use
//! its types is one unit, not two modules importing each other. The rule
//! still fails any circle between siblings or cousins, however reached (as
//! `control → scenario → control` and `settle → engine → schedule → settle`
//! in `models`, or `report::html → report::animation → report::html` in
//! `landfish`, before their shared items moved), and one that leaves a
//! module's subtree and comes back to it (`report → csv → report`, were
//! `csv` to use the report's own items).
//! An inline `mod tests` is a module of its own, which nothing imports: a
//! test that drives its module through the CLI (`commands::converge::tests
//! → cli`, while `cli → commands::converge`) closes no circle.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::rust_source::{tokens, Kind, Token};
use crate::workspace;

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let mut reached = BTreeSet::new();
    let mut circles = String::new();
    let mut crates = 0;
    for package in workspace::members() {
        let src = workspace::package_dir(package).join("src");
        for target in package["targets"].as_array().expect("targets") {
            let root = PathBuf::from(target["src_path"].as_str().expect("src_path"));
            if !root.starts_with(&src) {
                continue; // build scripts, tests, benches, examples
            }
            let kind = target["kind"][0].as_str().expect("a target's kind");
            let name = match kind {
                "bin" => format!(
                    "{} (bin {})",
                    workspace::name(package),
                    target["name"].as_str().expect("a target's name")
                ),
                _ => workspace::name(package).to_string(),
            };
            let krate = Crate::read(&root, &|path| std::fs::read_to_string(path).ok());
            reached.extend(krate.modules.values().map(|m| m.file.clone()));
            for circle in krate.circles() {
                let _ = writeln!(circles, "{name}: {}", circle.describe());
            }
            crates += 1;
        }
        let unreached: Vec<String> = workspace::rust_files(&src)
            .into_iter()
            .filter(|f| !reached.contains(f))
            .map(|f| workspace::shown(&f))
            .collect();
        assert!(
            unreached.is_empty(),
            "no crate root reaches these files through `mod` declarations, so this test cannot \
             read them: {unreached:?}"
        );
    }
    assert!(crates >= 9, "read {crates} crates, expected every member's");
    assert!(
        circles.is_empty(),
        "modules that import each other (the rule is in \
         xtask/tests/integration/module_cycles.rs):\n{circles}"
    );
}

/// A module path inside its crate; empty for the crate root.
type ModPath = Vec<String>;

fn display(path: &[String]) -> String {
    if path.is_empty() {
        "crate".into()
    } else {
        path.join("::")
    }
}

/// A path as written in a module: its segments (`super`, `crate` and
/// `self` included; a leading `::` as the segment `::`), where it is.
#[derive(Debug, Clone)]
struct Reference {
    segments: Vec<String>,
    glob: bool,
    line: usize,
}

impl Reference {
    fn text(&self) -> String {
        let mut text = self.segments.join("::");
        if self.glob {
            text.push_str("::*");
        }
        text
    }
}

#[derive(Debug, Default)]
struct Module {
    file: PathBuf,
    children: BTreeSet<String>,
    /// The names `use` binds in this module, each to its path.
    imports: BTreeMap<String, Reference>,
    globs: Vec<Reference>,
    /// Every `use` path and every path in code.
    references: Vec<Reference>,
}

struct Crate {
    modules: BTreeMap<ModPath, Module>,
}

/// Why A → B: the first place A names B.
#[derive(Debug, Clone)]
struct Evidence {
    file: PathBuf,
    line: usize,
    text: String,
}

struct Circle {
    /// The modules in order; the last one imports the first.
    modules: Vec<ModPath>,
    evidence: Vec<Evidence>,
}

impl Circle {
    fn describe(&self) -> String {
        let mut names: Vec<String> = self.modules.iter().map(|m| display(m)).collect();
        names.push(display(&self.modules[0]));
        let mut text = names.join(" → ");
        for (k, evidence) in self.evidence.iter().enumerate() {
            let _ = write!(
                text,
                "\n    {} → {}: {}:{} `{}`",
                names[k],
                names[k + 1],
                workspace::shown(&evidence.file),
                evidence.line,
                evidence.text
            );
        }
        text
    }
}

/// How deep imports and re-exports are followed: further than any real
/// chain, and an end to a name that would resolve to itself.
const MAX_HOPS: usize = 16;

impl Crate {
    /// The crate whose root file is `root`, read through `read`.
    fn read(root: &Path, read: &dyn Fn(&Path) -> Option<String>) -> Crate {
        let mut crate_ = Crate {
            modules: BTreeMap::new(),
        };
        let mut pending = vec![(ModPath::new(), root.to_path_buf())];
        while let Some((path, file)) = pending.pop() {
            let source = read(&file).unwrap_or_else(|| panic!("cannot read {}", file.display()));
            let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            let dir = file.parent().expect("a source file has a directory");
            let dir = if path.is_empty() || stem == "mod" {
                dir.to_path_buf()
            } else {
                dir.join(stem)
            };
            crate_.read_file(path, &file, dir, &source, read, &mut pending);
        }
        crate_
    }

    fn read_file(
        &mut self,
        path: ModPath,
        file: &Path,
        dir: PathBuf,
        source: &str,
        read: &dyn Fn(&Path) -> Option<String>,
        pending: &mut Vec<(ModPath, PathBuf)>,
    ) {
        let toks = tokens(source);
        let ident = |i: usize| match toks.get(i).map(|t| &t.kind) {
            Some(Kind::Ident(s)) => Some(s.as_str()),
            _ => None,
        };
        let is = |i: usize, kind: Kind| toks.get(i).map(|t| &t.kind) == Some(&kind);
        self.module(&path).file = file.to_path_buf();
        // The inline modules open at this point: (module, its directory, the
        // brace depth inside it).
        let mut stack = vec![(path, dir, 0usize)];
        let mut depth = 0;
        let mut i = 0;
        while i < toks.len() {
            let (current, current_dir, _) = stack.last().cloned().expect("the file's module");
            match &toks[i].kind {
                Kind::Punct('{') => depth += 1,
                Kind::Punct('}') => {
                    if stack.len() > 1 && stack.last().is_some_and(|f| f.2 == depth) {
                        stack.pop();
                    }
                    depth -= 1;
                }
                Kind::Ident(word) if word == "mod" && ident(i + 1).is_some() => {
                    let name = ident(i + 1).expect("checked").to_string();
                    let mut child = current.clone();
                    child.push(name.clone());
                    self.module(&current).children.insert(name.clone());
                    if is(i + 2, Kind::Punct(';')) {
                        let flat = current_dir.join(format!("{name}.rs"));
                        let nested = current_dir.join(&name).join("mod.rs");
                        let found = match (read(&flat).is_some(), read(&nested).is_some()) {
                            (true, false) => flat,
                            (false, true) => nested,
                            _ => panic!(
                                "{}: `mod {name};` needs exactly one of {} and {}",
                                file.display(),
                                flat.display(),
                                nested.display()
                            ),
                        };
                        pending.push((child, found));
                        i += 3;
                        continue;
                    }
                    if is(i + 2, Kind::Punct('{')) {
                        self.module(&child).file = file.to_path_buf();
                        depth += 1;
                        stack.push((child, current_dir.join(&name), depth));
                        i += 3;
                        continue;
                    }
                }
                Kind::Ident(word) if word == "use" => {
                    i += 1;
                    let mut uses = Vec::new();
                    parse_use_tree(&toks, &mut i, Vec::new(), &mut uses);
                    let module = self.module(&current);
                    for (reference, binds) in uses {
                        if reference.glob {
                            module.globs.push(reference.clone());
                        } else if let Some(name) = binds {
                            module.imports.insert(name, reference.clone());
                        }
                        module.references.push(reference);
                    }
                    continue;
                }
                Kind::Ident(first)
                    if is(i + 1, Kind::PathSep) && !(i > 0 && is(i - 1, Kind::PathSep)) =>
                {
                    let line = toks[i].line;
                    let mut segments = vec![first.clone()];
                    let mut j = i + 1;
                    while is(j, Kind::PathSep) {
                        match ident(j + 1) {
                            Some(s) => segments.push(s.to_string()),
                            None => break,
                        }
                        j += 2;
                    }
                    self.module(&current).references.push(Reference {
                        segments,
                        glob: false,
                        line,
                    });
                    i = j;
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
    }

    fn module(&mut self, path: &[String]) -> &mut Module {
        self.modules.entry(path.to_vec()).or_default()
    }

    /// `segments`, written in `module`, as a path from the crate root;
    /// `None` when it leaves the crate (another crate, std, a local name).
    fn resolve(&self, module: &[String], segments: &[String], hops: usize) -> Option<ModPath> {
        let (first, rest) = segments.split_first()?;
        if hops > MAX_HOPS {
            return None;
        }
        let m = self.modules.get(module)?;
        let joined = |base: ModPath, rest: &[String]| -> ModPath {
            base.into_iter().chain(rest.iter().cloned()).collect()
        };
        match first.as_str() {
            "crate" => Some(rest.to_vec()),
            "self" => Some(joined(module.to_vec(), rest)),
            "super" => {
                let mut base = module.to_vec();
                base.pop()?;
                let mut rest = rest;
                while rest.first().is_some_and(|s| s == "super") {
                    base.pop()?;
                    rest = &rest[1..];
                }
                Some(joined(base, rest))
            }
            _ if m.children.contains(first) => Some(joined(module.to_vec(), segments)),
            _ if m.imports.contains_key(first) => {
                let base = self.resolve(module, &m.imports[first].segments, hops + 1)?;
                Some(joined(base, rest))
            }
            _ => m.globs.iter().find_map(|glob| {
                let from = self.resolve(module, &glob.segments, hops + 1)?;
                let g = self.modules.get(&from)?;
                if g.children.contains(first) {
                    Some(joined(from, segments))
                } else {
                    let base = self.resolve(&from, &g.imports.get(first)?.segments, hops + 1)?;
                    Some(joined(base, rest))
                }
            }),
        }
    }

    /// The module that defines what the crate-rooted `path` names: the
    /// longest prefix that is a module, followed through that module's
    /// imports and re-exports; `None` when those lead out of the crate.
    fn defining_module(&self, path: &[String], hops: usize) -> Option<ModPath> {
        if hops > MAX_HOPS {
            return None;
        }
        let k = (0..=path.len())
            .rev()
            .find(|&k| self.modules.contains_key(&path[..k]))?;
        let module = &path[..k];
        match path
            .get(k)
            .and_then(|name| self.modules[module].imports.get(name))
        {
            Some(import) => {
                let mut through = self.resolve(module, &import.segments, hops + 1)?;
                through.extend(path[k + 1..].iter().cloned());
                self.defining_module(&through, hops + 1)
            }
            None => Some(module.to_vec()),
        }
    }

    /// A → B for every module B that A names, but for A's ancestors (see the
    /// file's doc comment), each with the first place A names it.
    fn edges(&self) -> BTreeMap<ModPath, BTreeMap<ModPath, Evidence>> {
        let mut edges: BTreeMap<ModPath, BTreeMap<ModPath, Evidence>> = BTreeMap::new();
        for (from, module) in &self.modules {
            for reference in &module.references {
                let Some(to) = self
                    .resolve(from, &reference.segments, 0)
                    .and_then(|path| self.defining_module(&path, 0))
                else {
                    continue;
                };
                if from.starts_with(&to) {
                    continue; // itself or an ancestor
                }
                edges
                    .entry(from.clone())
                    .or_default()
                    .entry(to)
                    .or_insert_with(|| Evidence {
                        file: module.file.clone(),
                        line: reference.line,
                        text: reference.text(),
                    });
            }
        }
        edges
    }

    /// One shortest circle through each module that is on one, each circle
    /// once, starting from its smallest module.
    fn circles(&self) -> Vec<Circle> {
        let edges = self.edges();
        let none = BTreeMap::new();
        let next = |m: &ModPath| edges.get(m).unwrap_or(&none);
        let mut found: BTreeMap<Vec<ModPath>, Circle> = BTreeMap::new();
        for start in self.modules.keys() {
            // Breadth first from `start` until an edge leads back to it.
            let mut parent: BTreeMap<&ModPath, &ModPath> = BTreeMap::new();
            let mut queue = VecDeque::from([start]);
            let mut last = None;
            'search: while let Some(m) = queue.pop_front() {
                for to in next(m).keys() {
                    if to == start {
                        last = Some(m);
                        break 'search;
                    }
                    if !parent.contains_key(to) {
                        parent.insert(to, m);
                        queue.push_back(to);
                    }
                }
            }
            let Some(mut m) = last else { continue };
            let mut modules = vec![m.clone()];
            while m != start {
                m = parent[m];
                modules.push(m.clone());
            }
            modules.reverse();
            let smallest = (0..modules.len())
                .min_by_key(|&k| &modules[k])
                .expect("a circle has a module");
            modules.rotate_left(smallest);
            let evidence = (0..modules.len())
                .map(|k| next(&modules[k])[&modules[(k + 1) % modules.len()]].clone())
                .collect();
            found
                .entry(modules.clone())
                .or_insert(Circle { modules, evidence });
        }
        found.into_values().collect()
    }
}

/// Reads one use tree at `*i` (after `use`), up to and past its `;` or the
/// `,`/`}` that ends it inside braces; pushes each path with the name it
/// binds (`None` for a glob or `as _`).
fn parse_use_tree(
    toks: &[Token],
    i: &mut usize,
    prefix: Vec<String>,
    out: &mut Vec<(Reference, Option<String>)>,
) {
    let kind = |i: usize| toks.get(i).map(|t| &t.kind);
    let line = toks.get(*i).map_or(0, |t| t.line);
    let mut segments = prefix;
    if kind(*i) == Some(&Kind::PathSep) {
        segments.push("::".into());
        *i += 1;
    }
    let mut glob = false;
    loop {
        match kind(*i) {
            Some(Kind::Ident(s)) => {
                segments.push(s.clone());
                *i += 1;
                if kind(*i) == Some(&Kind::PathSep) {
                    *i += 1;
                    continue;
                }
                break;
            }
            Some(Kind::Punct('*')) => {
                glob = true;
                *i += 1;
                break;
            }
            Some(Kind::Punct('{')) => {
                *i += 1;
                while !matches!(kind(*i), Some(Kind::Punct('}')) | None) {
                    parse_use_tree(toks, i, segments.clone(), out);
                    if kind(*i) == Some(&Kind::Punct(',')) {
                        *i += 1;
                    }
                }
                *i += 1;
                finish(toks, i);
                return;
            }
            _ => break,
        }
    }
    let mut binds = segments.last().cloned();
    if kind(*i) == Some(&Kind::Ident("as".into())) {
        binds = match kind(*i + 1) {
            Some(Kind::Ident(alias)) if alias != "_" => Some(alias.clone()),
            _ => None,
        };
        *i += 2;
    }
    if segments.last().is_some_and(|s| s == "self") {
        segments.pop();
        if binds.as_deref() == Some("self") {
            binds = segments.last().cloned();
        }
    }
    if glob {
        binds = None;
    }
    out.push((
        Reference {
            segments,
            glob,
            line,
        },
        binds,
    ));
    finish(toks, i);
}

/// Steps past the `;` that ends a whole use declaration.
fn finish(toks: &[Token], i: &mut usize) {
    if toks.get(*i).map(|t| &t.kind) == Some(&Kind::Punct(';')) {
        *i += 1;
    }
}

/// The circles of a crate made of `files` (path under `src/` → text).
fn circles_of(files: &[(&str, &str)]) -> Vec<String> {
    let files: BTreeMap<PathBuf, String> = files
        .iter()
        .map(|(path, text)| (Path::new("src").join(path), text.to_string()))
        .collect();
    Crate::read(Path::new("src/lib.rs"), &|path| files.get(path).cloned())
        .circles()
        .iter()
        .map(|c| {
            let mut names: Vec<String> = c.modules.iter().map(|m| display(m)).collect();
            names.push(names[0].clone());
            names.join(" → ")
        })
        .collect()
}

#[test]
fn a_circle_between_siblings_fails_with_its_modules_in_order() {
    let circles = circles_of(&[
        ("lib.rs", "pub mod control; pub mod scenario;"),
        (
            "control.rs",
            "fn f() { let _ = crate::scenario::MAX_STAGES; }",
        ),
        ("scenario.rs", "use crate::control::Control;"),
    ]);
    assert_eq!(circles, ["control → scenario → control"]);
}

#[test]
fn a_circle_through_a_re_export_fails() {
    // settle names `Sample` through lib.rs's re-export; the edge is to
    // `engine`, which defines it.
    let circles = circles_of(&[
        (
            "lib.rs",
            "pub mod engine; pub mod schedule; pub mod settle;\npub use engine::Sample;",
        ),
        ("settle.rs", "use crate::Sample;"),
        ("engine.rs", "use crate::schedule::{self, Switch};"),
        ("schedule.rs", "fn f(s: &super::settle::Settle) {}"),
    ]);
    assert_eq!(circles, ["engine → schedule → settle → engine"]);
}

#[test]
fn a_circle_through_a_nested_module_and_an_alias_fails() {
    let circles = circles_of(&[
        ("lib.rs", "mod report; mod csv;"),
        ("report/mod.rs", "mod html;\nuse crate::csv as table;"),
        ("report/html.rs", "fn f() { super::table::write(); }"),
        ("report/animation.rs", "// not declared: never read"),
        ("csv.rs", "fn g() { crate::report::html::escape(); }"),
    ]);
    assert_eq!(circles, ["csv → report::html → csv"]);
}

#[test]
fn a_parent_and_its_children_sharing_its_items_is_no_circle() {
    let circles = circles_of(&[
        (
            "lib.rs",
            "pub mod report; pub mod params; pub use params::Params;",
        ),
        (
            "params.rs",
            "pub struct Params;\n#[cfg(test)]\nmod tests { use super::*; use crate::report::run; }",
        ),
        (
            "report/mod.rs",
            "mod html;\npub struct Results;\npub fn run() { html::write(); }\n\
             #[cfg(test)]\nmod tests { use super::*; fn t() { html::write(); } }",
        ),
        (
            "report/html.rs",
            "use super::Results; use crate::Params;\n\
             // crate::report::html in a comment, and in a string:\n\
             const S: &str = \"crate::csv\";",
        ),
    ]);
    assert!(circles.is_empty(), "{circles:?}");
}
