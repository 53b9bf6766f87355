//! The layering ARCHITECTURE.md states, checked on the sources: the crates depend on each other
//! only downwards (grasp on neither perception nor ONNX Runtime), and inside each crate the
//! modules form no cycle.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const CRATES: [&str; 6] = [
    "core",
    "perception",
    "robot-model",
    "grasp",
    "sim-harness",
    ".",
];

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The `[dependencies]` names of a crate's Cargo.toml.
fn dependencies(krate: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(workspace().join(krate).join("Cargo.toml")).unwrap();
    let mut in_section = false;
    let mut names = BTreeSet::new();
    for line in text.lines() {
        if line.starts_with('[') {
            in_section = line == "[dependencies]";
        } else if in_section {
            if let Some((name, _)) = line.split_once(['=', '.']) {
                if !name.trim().is_empty() && !name.starts_with('#') {
                    names.insert(name.trim().to_owned());
                }
            }
        }
    }
    names
}

/// Everything `krate` builds on, through the workspace's own crates.
fn closure(krate: &str) -> BTreeSet<String> {
    let folder = |name: &str| match name {
        "densegrasp-core" => Some("core".to_owned()),
        "perception" | "robot-model" | "grasp" | "sim-harness" => Some(name.to_owned()),
        _ => None,
    };
    let mut seen = BTreeSet::new();
    let mut todo = vec![krate.to_owned()];
    while let Some(k) = todo.pop() {
        for dep in dependencies(&k) {
            if seen.insert(dep.clone()) {
                if let Some(f) = folder(&dep) {
                    todo.push(f);
                }
            }
        }
    }
    seen
}

#[test]
fn crates_depend_only_downwards() {
    let grasp = closure("grasp");
    assert!(grasp.contains("densegrasp-core") && grasp.contains("robot-model"));
    for forbidden in ["perception", "ort", "sim-harness"] {
        assert!(!grasp.contains(forbidden), "grasp builds on {forbidden}");
    }
    for lower in ["core", "robot-model"] {
        let deps = closure(lower);
        for upper in ["perception", "grasp", "sim-harness", "ort"] {
            assert!(!deps.contains(upper), "{lower} builds on {upper}");
        }
    }
    assert!(!closure("perception").contains("grasp"));
}

/// The module path of a source file (`protocol::judge` for src/protocol/judge.rs).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Per module, the sibling-or-cousin modules its non-test code names through `crate::` or
/// `super::` (a module's own parents and children are not edges).
fn module_graph(krate: &str) -> BTreeMap<String, BTreeSet<String>> {
    let src = workspace().join(krate).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let modules: BTreeSet<String> = files
        .iter()
        .map(|f| module_of(&src, f).join("::"))
        .collect();
    let mut graph = BTreeMap::new();
    for file in &files {
        let here = module_of(&src, file);
        let text = std::fs::read_to_string(file).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap();
        let mut edges = BTreeSet::new();
        let mut add = |path: Vec<String>| {
            // The longest prefix that is a module of the crate.
            for k in (1..=path.len()).rev() {
                let name = path[..k].join("::");
                if modules.contains(&name) {
                    let me = here.join("::");
                    let related = name.starts_with(&format!("{me}::"))
                        || me.starts_with(&format!("{name}::"))
                        || name == me;
                    if !related {
                        edges.insert(name);
                    }
                    return;
                }
            }
        };
        for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
            for (prefix, base) in [("crate::", Vec::new()), ("super::", parent(&here))] {
                for (i, _) in line.match_indices(prefix) {
                    let rest: String = line[i + prefix.len()..]
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                        .collect();
                    let mut path = base.clone();
                    path.extend(
                        rest.split("::")
                            .filter(|s| !s.is_empty())
                            .map(str::to_owned),
                    );
                    add(path);
                }
            }
        }
        graph.insert(here.join("::"), edges);
    }
    graph
}

/// The module `super::` names from module `here` (a folder's `mod.rs` is the folder's module).
fn parent(here: &[String]) -> Vec<String> {
    here[..here.len().saturating_sub(1)].to_vec()
}

/// A cycle through the graph, if there is one (depth-first search).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|n| n == node) {
            return Some(stack[at..].to_vec());
        }
        if !done.insert(node.to_owned()) {
            return None;
        }
        stack.push(node.to_owned());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, graph, stack, done) {
                return Some(cycle);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut Vec::new(), &mut done))
}

#[test]
fn modules_form_no_cycle_inside_any_crate() {
    for krate in CRATES {
        let graph = module_graph(krate);
        assert!(graph.len() > 3, "{krate}: no modules found");
        assert_eq!(find_cycle(&graph), None, "module cycle in {krate}");
    }
}

#[test]
fn the_cycle_check_finds_a_cycle() {
    let mut graph = BTreeMap::new();
    graph.insert("a".to_owned(), BTreeSet::from(["b".to_owned()]));
    graph.insert("b".to_owned(), BTreeSet::from(["c".to_owned()]));
    graph.insert("c".to_owned(), BTreeSet::from(["a".to_owned()]));
    assert_eq!(find_cycle(&graph).map(|c| c.len()), Some(3));
    graph.insert("c".to_owned(), BTreeSet::new());
    assert_eq!(find_cycle(&graph), None);
}
