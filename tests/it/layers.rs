//! The layer rule of docs/dev/architecture.md: the crate's top-level modules form no cycle, and a
//! module uses only modules on the lines above its own in the doc's layer list.
//!
//! The edges are read from the source, not from rustdoc or cargo: every `crate::` path (a `use`
//! group such as `use crate::{a, b::{c, d}}` counts each of its items), every `super::` chain
//! that climbs out of its top-level module, and in the binary (`src/main.rs`, `src/cli/`) every
//! `irs::` path. Comments, string and character literals are blanked first, so a doc link or a
//! message naming a module is no edge. The layer list is read from the doc itself, so the two
//! cannot drift apart.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// One use of a top-level module by another, where it is written.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Edge {
    from: String,
    to: String,
    /// `src/lower.rs:73`.
    at: String,
    /// The path as written, e.g. `crate::kg::build::build`.
    path: String,
}

/// The source with comments, string and character literals replaced by spaces (newlines kept,
/// so byte offsets and line numbers stay those of the file).
fn blank_literals(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let blank = |c: char| if c == '\n' { '\n' } else { ' ' };
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            // Block comments nest in Rust.
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
        } else if c == 'r'
            && matches!(next, Some('"' | '#'))
            && (i == 0 || !ident(chars[i - 1]) || (chars[i - 1] == 'b' && (i < 2 || !ident(chars[i - 2]))))
        {
            // A raw string `r#"..."#`: it ends at a quote followed by as many hashes.
            let mut hashes = 0;
            let mut j = i + 1;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            while j < chars.len() && !(chars[j] == '"' && (1..=hashes).all(|k| chars.get(j + k) == Some(&'#'))) {
                j += 1;
            }
            let end = (j + 1 + hashes).min(chars.len());
            out.extend(chars[i..end].iter().map(|&c| blank(c)));
            i = end;
        } else if c == '"' {
            out.push(' ');
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                let step = if chars[i] == '\\' { 2 } else { 1 };
                for _ in 0..step {
                    if let Some(&c) = chars.get(i) {
                        out.push(blank(c));
                    }
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c == '\'' && (next == Some('\\') || chars.get(i + 2) == Some(&'\'')) {
            // A character literal (`'{'`, `'\''`, `'\u{7f}'`); a lifetime has no closing quote.
            let mut j = if next == Some('\\') { i + 3 } else { i + 2 };
            while j < chars.len() && chars[j] != '\'' {
                j += 1;
            }
            let end = (j + 1).min(chars.len());
            out.extend(chars[i..end].iter().map(|&c| blank(c)));
            i = end;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// The top-level module a file under `src/` belongs to (`lower` for `lower/family.rs`), its
/// module depth (1 for `lower.rs`, 2 for `lower/family.rs`), and whether it is the binary's.
/// `lib.rs` only declares the modules and belongs to none.
fn module_of(rel: &str) -> Option<(String, usize, bool)> {
    let parts: Vec<&str> = rel.trim_end_matches(".rs").split('/').collect();
    match parts.as_slice() {
        ["lib"] => None,
        ["main"] => Some(("cli".to_string(), 0, true)),
        [top, ..] => Some((top.to_string(), parts.len(), *top == "cli")),
        [] => None,
    }
}

/// The identifier starting at byte `at` (empty if none).
fn ident_at(text: &str, at: usize) -> &str {
    let rest = &text[at..];
    let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
    &rest[..end]
}

/// The path starting at `at` as written, `a::b::{c, d}` or `a::B as C` with whitespace
/// collapsed, cut short.
fn path_text(text: &str, at: usize) -> String {
    let rest = &text[at..];
    let mut depth = 0usize;
    let mut end = rest.len();
    for (k, c) in rest.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                end = k;
                break;
            }
            '}' => {
                depth -= 1;
                if depth == 0 {
                    end = k + 1;
                    break;
                }
            }
            _ if depth > 0 => {}
            c if c.is_alphanumeric() || c == '_' || c == ':' => {}
            ' ' if rest[k..].starts_with(" as ") || rest[..k].ends_with(" as") => {}
            _ => {
                end = k;
                break;
            }
        }
    }
    let text: String = rest[..end].split_whitespace().collect::<Vec<_>>().join(" ");
    if text.chars().count() > 80 {
        format!("{}…", text.chars().take(80).collect::<String>())
    } else {
        text
    }
}

/// The items of a `{...}` group starting right after its `{` at `at`: each item's first
/// identifier with its byte offset.
fn group_items(text: &str, at: usize) -> Vec<(usize, String)> {
    let mut items = Vec::new();
    let mut depth = 0usize;
    // True from the start of the group and after each top-level comma, until the item's first
    // non-blank character.
    let mut item_start = true;
    for (k, c) in text[at..].char_indices() {
        let here = at + k;
        if item_start && !c.is_whitespace() {
            if c.is_alphanumeric() || c == '_' {
                items.push((here, ident_at(text, here).to_string()));
            }
            item_start = false;
        }
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => item_start = true,
            _ => {}
        }
    }
    items
}

/// Every path starting with `root` (`crate::`) in `code` that is not the tail of a longer path:
/// `push(name, at, path)` with the identifier after `root`, or once per item of a `{...}` group.
fn each_path(code: &str, root: &str, push: &mut impl FnMut(&str, usize, String)) {
    let bytes = code.as_bytes();
    for (at, _) in code.match_indices(root) {
        if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_' || bytes[at - 1] == b':') {
            continue;
        }
        let after = at + root.len();
        if code[after..].starts_with('{') {
            for (item_at, name) in group_items(code, after + 1) {
                push(&name, item_at, format!("{root}{{{}}}", path_text(code, item_at)));
            }
        } else {
            push(ident_at(code, after), after, path_text(code, at));
        }
    }
}

/// The edges one file's text gives: `rel` is its path under `src/`.
fn file_edges(rel: &str, text: &str) -> Vec<Edge> {
    let Some((from, depth, binary)) = module_of(rel) else { return Vec::new() };
    let code = blank_literals(text);
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut edges = Vec::new();
    let mut push = |to: &str, at: usize, path: String| {
        if !to.is_empty() && to != from && to != "self" && to != "super" && to != "crate" {
            edges.push(Edge { from: from.clone(), to: to.to_string(), at: format!("src/{rel}:{}", line_of(at)), path });
        }
    };
    let bytes = code.as_bytes();
    let is_ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    // In the library `crate::` names a top-level module; in the binary `irs::` does (its own
    // `crate::` is the binary, which is `cli` as a whole).
    let roots: &[&str] = if binary { &["irs::"] } else { &["crate::"] };
    for root in roots {
        each_path(&code, root, &mut push);
    }
    // `super::` chains: one that climbs as many levels as the file (plus its inline modules)
    // is deep reaches the crate root, and the identifier after it is a top-level module.
    let mut inline_mods: Vec<usize> = Vec::new();
    let mut braces = 0usize;
    let mut k = 0;
    while k < code.len() {
        let rest = &code[k..];
        let starts_word = k == 0 || !is_ident(bytes[k - 1]);
        if starts_word && rest.starts_with("mod ") {
            let name_at = k + 4 + (rest[4..].len() - rest[4..].trim_start().len());
            let name = ident_at(&code, name_at);
            let after = code[name_at + name.len()..].trim_start();
            if after.starts_with('{') {
                inline_mods.push(braces);
            }
        } else if starts_word && rest.starts_with("super::") {
            let mut levels = 0;
            let mut j = k;
            while code[j..].starts_with("super::") {
                levels += 1;
                j += "super::".len();
            }
            if !binary && levels >= depth + inline_mods.len() {
                push(ident_at(&code, j), k, path_text(&code, k));
            }
            k = j;
            continue;
        } else if bytes[k] == b'{' {
            braces += 1;
        } else if bytes[k] == b'}' {
            braces = braces.saturating_sub(1);
            if inline_mods.last() == Some(&braces) {
                inline_mods.pop();
            }
        }
        k += rest.chars().next().map_or(1, char::len_utf8);
    }
    edges
}

/// Every edge between top-level modules of the crate, and every top-level module.
fn crate_edges(src: &Path) -> (BTreeSet<String>, Vec<Edge>) {
    let mut modules = BTreeSet::new();
    let mut edges = Vec::new();
    for path in crate::common::rust_files(&[src.to_path_buf()]) {
        let rel = path.strip_prefix(src).unwrap().to_string_lossy().replace('\\', "/");
        if let Some((module, _, _)) = module_of(&rel) {
            modules.insert(module);
        }
        edges.extend(file_edges(&rel, &std::fs::read_to_string(&path).unwrap()));
    }
    edges.sort();
    edges.dedup();
    (modules, edges)
}

/// The layer list of docs/dev/architecture.md, bottom first: the numbered lines under
/// `## Layers`, each naming its modules in backticks before an optional ` — ` description.
fn doc_layers(doc: &str) -> Vec<Vec<String>> {
    let section = doc.split("\n## Layers\n").nth(1).expect("docs/dev/architecture.md has a `## Layers` section");
    let section = section.split("\n## ").next().unwrap_or(section);
    let mut layers = Vec::new();
    for line in section.lines() {
        let line = line.trim();
        let Some((number, rest)) = line.split_once(". ") else { continue };
        if number.is_empty() || !number.chars().all(|c| c.is_ascii_digit()) {
            continue;
        }
        let names = rest.split(" — ").next().unwrap_or(rest);
        let modules: Vec<String> = names.split('`').skip(1).step_by(2).map(str::to_string).collect();
        layers.push(modules);
    }
    layers
}

/// Everything wrong with `edges` against `layers`: a module of the crate missing from the list,
/// a listed module the crate lacks, an edge to a module on the same or a higher line, and every
/// cycle (one per strongly connected component, shown through the edges that close it).
fn violations(layers: &[Vec<String>], modules: &BTreeSet<String>, edges: &[Edge]) -> Vec<String> {
    let mut out = Vec::new();
    let mut layer_of: BTreeMap<&str, usize> = BTreeMap::new();
    for (k, layer) in layers.iter().enumerate() {
        for module in layer {
            if layer_of.insert(module, k + 1).is_some() {
                out.push(format!("`{module}` is listed twice in the layer list"));
            }
        }
    }
    for module in modules {
        if !layer_of.contains_key(module.as_str()) {
            out.push(format!("the top-level module `{module}` is missing from the layer list"));
        }
    }
    for module in layer_of.keys() {
        if !modules.contains(*module) {
            out.push(format!("the layer list names `{module}`, which is not a top-level module"));
        }
    }
    for edge in edges {
        match (layer_of.get(edge.from.as_str()), layer_of.get(edge.to.as_str())) {
            (Some(from), Some(to)) if to >= from => out.push(format!(
                "{}: `{}` uses `{}` (`{}`), but `{}` is on layer {} and `{}` on layer {}: a module may use only \
                 modules on lower layers",
                edge.at, edge.from, edge.to, edge.path, edge.from, from, edge.to, to
            )),
            (Some(_), None) => out.push(format!(
                "{}: `{}` uses `{}` (`{}`), which is missing from the layer list",
                edge.at, edge.from, edge.to, edge.path
            )),
            _ => {}
        }
    }
    out.extend(cycles(edges));
    out
}

/// One message per cycle among the modules: the strongly connected components with more than
/// one module, each shown as one closed walk with the file and path of every edge on it.
fn cycles(edges: &[Edge]) -> Vec<String> {
    let mut graph: BTreeMap<&str, BTreeMap<&str, &Edge>> = BTreeMap::new();
    for edge in edges {
        graph.entry(&edge.from).or_default().entry(&edge.to).or_insert(edge);
        graph.entry(&edge.to).or_default();
    }
    let reach = |start: &str| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![start.to_string()];
        while let Some(node) = stack.pop() {
            for next in graph.get(node.as_str()).into_iter().flat_map(|m| m.keys()) {
                if seen.insert(next.to_string()) {
                    stack.push(next.to_string());
                }
            }
        }
        seen
    };
    let reachable: BTreeMap<&str, BTreeSet<String>> = graph.keys().map(|&node| (node, reach(node))).collect();
    let mut done: BTreeSet<&str> = BTreeSet::new();
    let mut out = Vec::new();
    for &node in graph.keys() {
        if done.contains(node) || !reachable[node].contains(node) {
            continue;
        }
        let component: BTreeSet<&str> = graph
            .keys()
            .copied()
            .filter(|&other| reachable[node].contains(other) && reachable[other].contains(node))
            .collect();
        done.extend(component.iter().copied());
        // The shortest walk back to `node` inside the component, by breadth-first search.
        let mut previous: BTreeMap<&str, &str> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([node]);
        'search: while let Some(at) = queue.pop_front() {
            for &next in graph[at].keys().filter(|n| component.contains(*n)) {
                if next == node {
                    previous.insert(node, at);
                    break 'search;
                }
                if !previous.contains_key(next) {
                    previous.insert(next, at);
                    queue.push_back(next);
                }
            }
        }
        let mut walk = vec![node];
        let mut at = previous[node];
        while at != node {
            walk.push(at);
            at = previous[at];
        }
        walk.reverse();
        walk.rotate_right(1);
        let steps: Vec<String> = walk
            .iter()
            .zip(walk.iter().cycle().skip(1))
            .map(|(a, b)| {
                let edge = graph[a][b];
                format!("`{a}` → `{b}` at {} (`{}`)", edge.at, edge.path)
            })
            .collect();
        let names: Vec<&str> = component.iter().copied().collect();
        out.push(format!("cycle among `{}`: {}", names.join("`, `"), steps.join(", ")));
    }
    out
}

#[test]
fn modules_follow_the_layer_list_without_cycles() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (modules, edges) = crate_edges(&root.join("src"));
    let doc = std::fs::read_to_string(root.join("docs/dev/architecture.md")).unwrap();
    let layers = doc_layers(&doc);
    assert!(layers.len() >= 2, "the layer list of docs/dev/architecture.md has {} lines", layers.len());
    // The extraction must see the crate's real structure, or the rule below holds vacuously.
    assert!(modules.len() >= 10, "found only {modules:?}");
    assert!(edges.iter().any(|e| e.from == "plan" && e.to == "model"), "no `plan` → `model` edge found");
    assert!(edges.iter().any(|e| e.from == "cli" && e.to == "driver"), "no `cli` → `driver` edge found");
    let problems = violations(&layers, &modules, &edges);
    assert!(problems.is_empty(), "the module layers are broken:\n{}", problems.join("\n"));
}

#[test]
fn a_cycle_and_a_back_edge_are_both_reported() {
    let edge = |from: &str, to: &str, at: &str| Edge {
        from: from.to_string(),
        to: to.to_string(),
        at: at.to_string(),
        path: format!("crate::{to}::Thing"),
    };
    let layers =
        vec![vec!["source".to_string()], vec!["model".to_string()], vec!["plan".to_string(), "pddl".to_string()]];
    let modules: BTreeSet<String> =
        ["source", "model", "plan", "pddl", "extra"].iter().map(|m| m.to_string()).collect();
    let edges = vec![
        edge("model", "source", "src/model.rs:3"),
        // A back edge: `model` is below `plan`.
        edge("model", "plan", "src/model/step.rs:9"),
        // A cycle inside one layer, which is also a same-layer edge each way.
        edge("plan", "pddl", "src/plan/ground.rs:12"),
        edge("pddl", "plan", "src/pddl/export/names.rs:84"),
        edge("plan", "ghost", "src/plan.rs:5"),
    ];
    let problems = violations(&layers, &modules, &edges);
    let has = |parts: &[&str]| problems.iter().any(|p| parts.iter().all(|part| p.contains(part)));
    assert!(
        has(&["src/model/step.rs:9", "`model` uses `plan`", "crate::plan::Thing", "layer 2", "layer 3"]),
        "{problems:#?}"
    );
    assert!(
        has(&["cycle among `pddl`, `plan`", "src/plan/ground.rs:12", "src/pddl/export/names.rs:84"]),
        "{problems:#?}"
    );
    assert!(has(&["src/plan.rs:5", "`ghost`", "missing from the layer list"]), "{problems:#?}");
    assert!(has(&["`extra` is missing from the layer list"]), "{problems:#?}");
    assert!(!has(&["src/model.rs:3"]), "a downward edge is fine: {problems:#?}");
    // The bare cycle finder, on a three-module cycle across layers.
    let ring = [edge("a", "b", "a.rs:1"), edge("b", "c", "b.rs:1"), edge("c", "a", "c.rs:1"), edge("c", "d", "c.rs:2")];
    let found = cycles(&ring);
    assert_eq!(found.len(), 1, "{found:#?}");
    assert!(found[0].starts_with("cycle among `a`, `b`, `c`: `a` → `b` at a.rs:1"), "{found:#?}");
    assert!(found[0].contains("`c` → `a` at c.rs:1") && !found[0].contains("c.rs:2"), "{found:#?}");
}

#[test]
fn edges_are_read_from_paths_groups_and_super_chains_but_not_from_comments_or_literals() {
    let text = r#"//! A module doc naming crate::doclink.
use crate::{alpha, beta::{x, y}, gamma::Z as W};
use super::sibling::Thing;
/// See [`crate::docref`].
fn f() -> char {
    let _ = "crate::in_string";
    let _ = r"crate::in_raw";
    let _ = crate::delta::call('{');
    let _ = ['\'', '"'];
    '}'
}
mod tests {
    use super::*;
    use super::super::epsilon::Helper;
    /* crate::in_block /* nested */ crate::still_comment */
}
"#;
    let edges = file_edges("lower/family.rs", text);
    let found: Vec<(&str, &str)> = edges.iter().map(|e| (e.to.as_str(), e.at.as_str())).collect();
    assert_eq!(
        found,
        [
            ("alpha", "src/lower/family.rs:2"),
            ("beta", "src/lower/family.rs:2"),
            ("gamma", "src/lower/family.rs:2"),
            ("delta", "src/lower/family.rs:8"),
        ]
    );
    assert_eq!(edges[1].path, "crate::{beta::{x, y}}");
    assert_eq!(edges[2].path, "crate::{gamma::Z as W}");
    assert_eq!(edges[3].path, "crate::delta::call");
    // In a top-level file, `super::` climbs to the crate root (inside `mod tests` it does not).
    let top = file_edges("lower.rs", "use super::kg::Graph;\nmod tests { use super::Unit; }\n");
    assert_eq!(top.iter().map(|e| e.to.as_str()).collect::<Vec<_>>(), ["kg"]);
    // The binary names the library `irs`.
    let bin = file_edges("cli/plan.rs", "use irs::driver::task;\nuse crate::cli::ExitStatus;\n");
    assert_eq!(bin.iter().map(|e| (e.from.as_str(), e.to.as_str())).collect::<Vec<_>>(), [("cli", "driver")]);
}

#[test]
fn the_layer_list_is_read_line_by_line() {
    let doc = "# A\n\n## Layers\n\nBottom to top:\n\n1. `source` — spans\n2. `model`, `diag` — shared types, `not_a_module` in prose\n\n## Next\n\n3. `x`\n";
    assert_eq!(doc_layers(doc), [vec!["source".to_string()], vec!["model".to_string(), "diag".to_string()]]);
}

/// The edges among the submodules of top-level module `module` (`lower` → `lower/family.rs` is
/// `family`): every `crate::MODULE::X` path (each item of a group) and every single `super::X`
/// in a file directly under `src/MODULE/`, where `X` is one of its submodules. A name the parent
/// re-exports (`crate::lower::Domain`) is no edge: it is an item of the parent, not a sibling.
fn submodule_edges(src: &Path, module: &str) -> Vec<Edge> {
    let folder = src.join(module);
    let rel = |path: &Path| path.strip_prefix(&folder).unwrap().to_string_lossy().replace('\\', "/");
    let files = crate::common::rust_files(std::slice::from_ref(&folder));
    let submodule = |rel: &str| rel.split('/').next().unwrap_or_default().trim_end_matches(".rs").to_string();
    let names: BTreeSet<String> = files.iter().map(|path| submodule(&rel(path))).collect();
    let mut edges = Vec::new();
    for path in &files {
        let file = rel(path);
        let from = submodule(&file);
        let code = blank_literals(&std::fs::read_to_string(path).unwrap());
        let line_of = |at: usize| code[..at].matches('\n').count() + 1;
        let mut push = |to: &str, at: usize, path: String| {
            if to != from && names.contains(to) {
                edges.push(Edge {
                    from: from.clone(),
                    to: to.to_string(),
                    at: format!("src/{module}/{file}:{}", line_of(at)),
                    path,
                });
            }
        };
        each_path(&code, &format!("crate::{module}::"), &mut push);
        // `super::X` from a file directly under the folder names a sibling; deeper files and
        // longer chains are covered by the `crate::` paths the crate's style prefers.
        if !file.contains('/') {
            for (at, _) in code.match_indices("super::") {
                let starts_word = at == 0 || !code.as_bytes()[at - 1].is_ascii_alphanumeric();
                if starts_word && !code[at + "super::".len()..].starts_with("super::") {
                    push(ident_at(&code, at + "super::".len()), at, path_text(&code, at));
                }
            }
        }
    }
    edges.sort();
    edges.dedup();
    edges
}

#[test]
fn lower_submodules_form_no_cycle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let edges = submodule_edges(&src, "lower");
    // The extraction must see the split of families, instances, scenes and values, and the
    // vocabulary that the resolver and the domain lowering share.
    for (from, to) in [
        ("family", "value"),
        ("family", "instance"),
        ("instance", "scene"),
        ("scene", "value"),
        ("cond", "vocab"),
        ("domain", "vocab"),
        ("domain", "cond"),
    ] {
        assert!(edges.iter().any(|e| e.from == from && e.to == to), "no `{from}` → `{to}` edge found in {edges:#?}");
    }
    let found = cycles(&edges);
    assert!(found.is_empty(), "cycles among `lower`'s submodules:\n{found:#?}");
}

#[test]
fn submodule_edges_are_read_and_a_cycle_among_them_is_reported() {
    let dir = std::env::temp_dir().join(format!("irs-layers-sub-{}", std::process::id()));
    let folder = dir.join("m");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("a.rs"), "//! a\nuse crate::m::{b, Item};\n// crate::m::c in a comment\n").unwrap();
    std::fs::write(folder.join("b.rs"), "//! b\nuse super::c::f;\n").unwrap();
    std::fs::write(folder.join("c.rs"), "//! c\nfn g() { crate::m::a::h(); let _ = \"crate::m::b\"; }\n").unwrap();
    let edges = submodule_edges(&dir, "m");
    std::fs::remove_dir_all(&dir).unwrap();
    let pairs: Vec<(&str, &str)> = edges.iter().map(|e| (e.from.as_str(), e.to.as_str())).collect();
    assert_eq!(pairs, [("a", "b"), ("b", "c"), ("c", "a")]);
    let found = cycles(&edges);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("cycle among `a`, `b`, `c`:"), "{}", found[0]);
}
