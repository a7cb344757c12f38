//! The formatter on every file we ship and every UI input: idempotent, and it keeps
//! every comment, in order.

mod common;

use asmc::format::format_source;
use asmc::stdlib;

use common::asm_files;

fn comments(text: &str) -> Vec<String> {
    text.lines().filter_map(|l| l.find("//").map(|i| l[i..].trim_end().to_string())).collect()
}

#[test]
fn formatting_is_idempotent_and_keeps_comments() {
    let mut sources: Vec<(String, String)> = stdlib::files()
        .filter(|(p, _)| p.extension().is_some_and(|x| x == "asm"))
        .map(|(p, t)| (p.display().to_string(), t.to_string()))
        .collect();
    for dir in ["examples", "tests/ui"] {
        for file in asm_files(dir) {
            sources.push((file.display().to_string(), std::fs::read_to_string(&file).expect("readable")));
        }
    }
    let mut formatted_count = 0;
    for (name, text) in &sources {
        let Ok(once) = format_source(text) else { continue };
        formatted_count += 1;
        let twice = format_source(&once).expect("formatted output parses");
        assert_eq!(once, twice, "{name}: formatting twice changes it");
        // Strings in these files contain no `//`, so every `//` is a comment.
        assert_eq!(comments(text), comments(&once), "{name}: comments changed");
    }
    assert!(formatted_count > 40, "only {formatted_count} files parsed");
}
