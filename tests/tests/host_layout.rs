//! The host's layout tells its architecture: no import circles between its modules, file by
//! file (`script/api_sim.rs` and `script/api_link.rs` included) and folder by folder (`sim/`
//! never uses `script/`, `hil/` never `commands/`, …), and the binary is only its argument
//! parser (every module is the library's). The modules' uses are read from the sources:
//! `crate::…` and `super::…` paths in code and `use` trees (comments and `#[cfg(test)]`
//! modules left out: a test may reach anywhere); a module using its own descendants or
//! ancestors is one folder and no circle.

use dasmat_tests::workspace_root;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Module = Vec<String>;

/// Every `.rs` file under `dir`, with its module path (`a/b.rs` and `a/b/mod.rs` are `a::b`,
/// `lib.rs` and `main.rs` the crate root).
fn files(dir: &Path, root: &Path, out: &mut Vec<(Module, String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, root, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(root).unwrap().with_extension("");
            let mut m: Module = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
            if m.last().is_some_and(|l| l == "mod") || (m.len() == 1 && (m[0] == "lib" || m[0] == "main")) {
                m.pop();
            }
            let name = rel.display().to_string();
            out.push((m, name, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

/// The source without comments and without `#[cfg(test)]` modules.
fn code(src: &str) -> String {
    if src.lines().any(|l| l.trim() == "#![cfg(test)]") {
        return String::new();
    }
    let mut out = String::new();
    let mut lines = src.lines().peekable();
    while let Some(l) = lines.next() {
        let t = l.trim_start();
        if t.starts_with("//") {
            continue;
        }
        if t.starts_with("#[cfg(test)]") {
            let next = lines.peek().map(|n| n.trim_start()).unwrap_or("");
            if (next.starts_with("mod ") || next.starts_with("pub mod ")) && next.ends_with('{') {
                let mut depth = 0i32;
                for m in lines.by_ref() {
                    depth += m.matches('{').count() as i32 - m.matches('}').count() as i32;
                    if depth <= 0 && m.contains('}') {
                        break;
                    }
                }
            }
            continue;
        }
        let l = l.split(" // ").next().unwrap_or(l);
        out.push_str(l);
        out.push('\n');
    }
    out
}

/// Expands a `use` tree (`a::{b, c::{d, e}}`) into its paths.
fn expand(prefix: &[String], tree: &str, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if tree.is_empty() {
        return;
    }
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = tree[..open]
            .split("::")
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let mut base = prefix.to_vec();
        base.extend(head);
        let (mut depth, mut start) = (0, 0);
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&base, &inner[start..i], out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand(&base, &inner[start..], out);
    } else {
        let path = tree.split(" as ").next().unwrap_or(tree);
        let mut p = prefix.to_vec();
        p.extend(
            path.split("::")
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(String::from),
        );
        out.push(p);
    }
}

/// The absolute paths `src` (of module `m`) names through `crate::` and `super::`.
fn paths(m: &Module, src: &str) -> Vec<Vec<String>> {
    let mut out = vec![];
    // `use` trees, whole statements (they may span lines).
    let mut rest = src;
    while let Some(i) = rest.find("use ") {
        let before = rest[..i].chars().last();
        rest = &rest[i + 4..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let Some(end) = rest.find(';') else { break };
        expand(&[], &rest[..end], &mut out);
    }
    // Paths in code: every `crate::a::b` and `super::a` (a `use` tree's head is one too).
    for key in ["crate::", "super::"] {
        let mut s = src;
        while let Some(i) = s.find(key) {
            let before = s[..i].chars().last();
            s = &s[i..];
            let len = s
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(s.len());
            if !before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$' || c == ':') {
                out.push(
                    s[..len]
                        .split("::")
                        .filter(|x| !x.is_empty())
                        .map(String::from)
                        .collect(),
                );
            }
            s = &s[key.len()..];
        }
    }
    // Relative to the crate root.
    out.into_iter()
        .filter_map(|p| match p.first().map(String::as_str) {
            Some("crate") => Some(p[1..].to_vec()),
            Some("super") => {
                let mut base = m.clone();
                let mut rest = &p[..];
                while rest.first().is_some_and(|s| s == "super") {
                    base.pop();
                    rest = &rest[1..];
                }
                base.extend(rest.iter().cloned());
                Some(base)
            }
            Some("self") => {
                let mut base = m.clone();
                base.extend(p[1..].iter().cloned());
                Some(base)
            }
            _ => None,
        })
        .collect()
}

/// The circles of `graph` (its strongly connected components of more than one node).
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    // Kosaraju: finishing order on the graph, then components on the reversed graph.
    let nodes: BTreeSet<&String> = graph.keys().chain(graph.values().flatten()).collect();
    let mut seen = BTreeSet::new();
    let mut order = vec![];
    for &n in &nodes {
        let mut stack = vec![(n, false)];
        while let Some((v, done)) = stack.pop() {
            if done {
                order.push(v);
                continue;
            }
            if !seen.insert(v) {
                continue;
            }
            stack.push((v, true));
            for w in graph.get(v).into_iter().flatten() {
                if !seen.contains(w) {
                    stack.push((w, false));
                }
            }
        }
    }
    let mut reverse: BTreeMap<&String, Vec<&String>> = BTreeMap::new();
    for (a, bs) in graph {
        for b in bs {
            reverse.entry(b).or_default().push(a);
        }
    }
    let mut assigned = BTreeSet::new();
    let mut out = vec![];
    for &v in order.iter().rev() {
        if assigned.contains(v) {
            continue;
        }
        let mut comp = vec![];
        let mut stack = vec![v];
        assigned.insert(v);
        while let Some(x) = stack.pop() {
            comp.push(x.clone());
            for &y in reverse.get(x).into_iter().flatten() {
                if assigned.insert(y) {
                    stack.push(y);
                }
            }
        }
        if comp.len() > 1 {
            comp.sort();
            out.push(comp);
        }
    }
    out
}

fn related(a: &Module, b: &Module) -> bool {
    a.starts_with(b) || b.starts_with(a)
}

#[test]
fn host_modules_have_no_import_circles_file_by_file_or_folder_by_folder() {
    let src = workspace_root().join("host-cli/src");
    let mut all = vec![];
    files(&src, &src, &mut all);
    let modules: BTreeSet<Module> = all.iter().map(|(m, ..)| m.clone()).collect();
    assert!(
        modules.len() > 50,
        "found only {} modules under {}",
        modules.len(),
        src.display()
    );
    let resolve = |p: &[String]| -> Option<Module> {
        (1..=p.len())
            .rev()
            .map(|k| p[..k].to_vec())
            .find(|c| modules.contains(c))
    };
    let mut files_graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut folders: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut evidence: BTreeMap<(String, String), String> = BTreeMap::new();
    for (m, name, text) in &all {
        for p in paths(m, &code(text)) {
            let Some(r) = resolve(&p) else { continue };
            if related(m, &r) {
                continue;
            }
            let (a, b) = (m.join("::"), r.join("::"));
            files_graph.entry(a.clone()).or_default().insert(b.clone());
            evidence
                .entry((a, b))
                .or_insert_with(|| format!("{name}: {}", p.join("::")));
            let (fa, fb) = (m[0].clone(), r[0].clone());
            if fa != fb {
                folders.entry(fa.clone()).or_default().insert(fb.clone());
                evidence
                    .entry((fa, fb))
                    .or_insert_with(|| format!("{name}: {}", p.join("::")));
            }
        }
    }
    // The reader must see the uses: a layout with almost none means the reading broke.
    let uses: usize = files_graph.values().map(BTreeSet::len).sum();
    assert!(uses > 200, "only {uses} uses between modules read");
    let mut report = String::new();
    for (what, graph) in [("file", &files_graph), ("folder", &folders)] {
        for c in circles(graph) {
            report += &format!("a circle of {what}s: {}\n", c.join(" -> "));
            for a in &c {
                for b in graph.get(a).into_iter().flatten().filter(|b| c.contains(b)) {
                    report += &format!("    {a} uses {b} ({})\n", evidence[&(a.clone(), b.clone())]);
                }
            }
        }
    }
    assert!(report.is_empty(), "import circles in host-cli/src:\n{report}");
}

#[test]
fn the_binary_is_only_its_argument_parser() {
    let main = std::fs::read_to_string(workspace_root().join("host-cli/src/main.rs")).unwrap();
    let modules: Vec<&str> = main
        .lines()
        .filter(|l| l.trim_start().starts_with("mod ") || l.trim_start().starts_with("pub mod "))
        .collect();
    assert!(
        modules.is_empty(),
        "main.rs declares modules (they belong in the library): {modules:?}"
    );
    assert!(
        main.contains("use dasmat::commands;"),
        "main.rs does not call the library's commands"
    );
    assert!(
        main.lines().count() < 200,
        "main.rs has grown past its argument parsing"
    );
}
