//! The stages use only earlier stages (and the shared leaf modules), as
//! `docs/ARCHITECTURE.md` draws them: a `crate::` path in a module's code (tests aside)
//! that points the other way fails here, naming the file and the line.

use std::path::Path;

/// Modules in order: each may use those before it, never those after. `verify::motion`
/// comes after `motion`, which it checks; the rest of `verify` before.
const ORDER: &[&str] = &[
    // Leaves shared by every stage.
    "stdlib",
    "atomic",
    "cancel",
    "source",
    "diag",
    "units",
    "pose",
    "mesh",
    "robot",
    // Readers of other tools' files that only the back end uses.
    "moveit",
    // The front end.
    "syntax",
    "format",
    "ldraw",
    "resolve",
    "model",
    "check",
    // The back end.
    "geometry",
    "graph",
    "sequence",
    "verify",
    "motion",
    "verify::motion",
    "emit",
    // Orchestration, and the language server over it.
    "driver",
    "lsp",
    "generate",
    "fuzzing",
];

/// The module a file belongs to: `src/verify/motion.rs` is `verify::motion`, any other
/// file its top folder or file.
fn module_of(relative: &Path) -> String {
    let parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
    if parts.len() >= 2 && parts[0] == "verify" && parts[1] == "motion" {
        return "verify::motion".to_string();
    }
    parts[0].clone()
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn stages_use_only_earlier_stages() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    all.sort();
    let rank = |module: &str| ORDER.iter().position(|m| *m == module);
    let mut wrong = Vec::new();
    for file in all {
        let relative = file.strip_prefix(&src).expect("under src");
        let module = module_of(relative);
        if module == "lib" || module == "main" {
            continue;
        }
        let Some(own) = rank(&module) else {
            wrong.push(format!(
                "{}: module `{module}` is not in the stage order of tests/layering.rs",
                relative.display()
            ));
            continue;
        };
        let text = std::fs::read_to_string(&file).expect("source");
        // Unit tests may drive the whole pipeline.
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        for (number, line) in code.lines().enumerate() {
            let trimmed = line.trim_start();
            if trimmed.starts_with("//") {
                continue;
            }
            for (at, _) in line.match_indices("crate::") {
                let path: String =
                    line[at + 7..].chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
                let mut segments = path.split("::");
                let first = segments.next().unwrap_or("");
                let target = match (first, segments.next()) {
                    ("verify", Some("motion")) => "verify::motion".to_string(),
                    (first, _) => first.to_string(),
                };
                if target.is_empty() || target == module {
                    continue;
                }
                match rank(&target) {
                    Some(theirs) if theirs < own => {}
                    Some(_) => wrong.push(format!(
                        "{}:{}: `{module}` uses `{target}`, a later stage: {}",
                        relative.display(),
                        number + 1,
                        trimmed
                    )),
                    None => wrong.push(format!("{}:{}: unknown module `{target}`", relative.display(), number + 1)),
                }
            }
        }
    }
    assert!(wrong.is_empty(), "stage order broken:\n{}", wrong.join("\n"));
}
