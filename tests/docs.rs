//! `docs/diagnostics.md` is generated from the code registry; this test keeps it true.
//! `ASMC_BLESS=1 cargo test --test docs` rewrites it.

use std::path::Path;

use asmc::diag::{Code, Severity};

fn diagnostics_markdown() -> String {
    let mut out = String::from(
        "# Diagnostics\n\n\
         Every diagnostic asmc prints has a stable code. Errors (`E`) stop compilation; warnings (`W`)\n\
         do not. `asmc explain CODE` prints the same text as below. The UI tests in `tests/ui/` show\n\
         each code on a real input.\n\n\
         This file is generated from `src/diag/codes.rs` by `ASMC_BLESS=1 cargo test --test docs`.\n\n\
         | code | severity | title |\n|---|---|---|\n",
    );
    for code in Code::ALL {
        let severity = if code.severity() == Severity::Error { "error" } else { "warning" };
        out.push_str(&format!(
            "| [{0}](#{1}) | {severity} | {2} |\n",
            code.as_str(),
            code.as_str().to_lowercase(),
            code.title()
        ));
    }
    for code in Code::ALL {
        out.push_str(&format!("\n## {}\n\n**{}**\n\n{}\n", code.as_str(), code.title(), code.explanation()));
    }
    out
}

#[test]
fn diagnostics_reference_matches_the_registry() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/diagnostics.md");
    let expected = diagnostics_markdown();
    if std::env::var_os("ASMC_BLESS").is_some() {
        std::fs::write(&path, &expected).expect("write docs/diagnostics.md");
        return;
    }
    let actual = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(actual == expected, "docs/diagnostics.md is stale: run `ASMC_BLESS=1 cargo test --test docs`");
}
