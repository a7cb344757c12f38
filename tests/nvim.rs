//! A real editor: headless Neovim attaches `asmc lsp` with its built-in LSP client
//! (`tests/nvim/diagnostics.lua`) and writes out the diagnostics it received. Skipped
//! where `nvim` is absent; `.ci/run` installs it.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

#[test]
fn neovim_shows_the_diagnostics_of_a_file_it_opens() {
    if Command::new("nvim").arg("--version").output().is_err() {
        eprintln!("skipped: nvim is absent (the Debian package `neovim`)");
        return;
    }
    let dir = tempfile::tempdir().expect("a temporary folder");
    let file = dir.path().join("tower.asm");
    let text = include_str!("../examples/tower.asm")
        .replace("f: brick_2x4 at (0, 0) level 7", "f: brick_2x4x at (0, 0) level 7")
        .replace("use std::grasps::{pinch_x, pinch_y, top}", "use std::grasps::{pinch_x, pinch_y, top, pinch_z}");
    std::fs::write(&file, &text).expect("write the file");
    let out = dir.path().join("diagnostics.txt");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/nvim/diagnostics.lua");
    let mut child = Command::new("nvim")
        .args(["--headless", "-n", "-i", "NONE", "-u", "NONE", "-c"])
        .arg(format!("luafile {}", script.display()))
        .env("ASMC_BIN", env!("CARGO_BIN_EXE_asmc"))
        .env("ASMC_FILE", &file)
        .env("ASMC_OUT", &out)
        .env("ASMC_CACHE_DIR", dir.path().join("cache"))
        .env("XDG_STATE_HOME", dir.path().join("state"))
        .env("XDG_CONFIG_HOME", dir.path().join("config"))
        .env("XDG_CACHE_HOME", dir.path().join("cache"))
        .spawn()
        .expect("nvim starts");
    let deadline = Instant::now() + Duration::from_secs(120);
    while child.try_wait().expect("nvim runs").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("nvim did not finish");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let written = std::fs::read_to_string(&out).expect("the script wrote the diagnostics");
    let line_of = |needle: &str| text.lines().position(|l| l.contains(needle)).expect("the line");
    let column_of = |needle: &str| text.lines().nth(line_of(needle)).and_then(|l| l.find(needle)).expect("the column");
    let mut expected = vec![
        format!("{}:{} E0301 cannot find `brick_2x4x` in this scope", line_of("brick_2x4x"), column_of("brick_2x4x")),
        format!("{}:{} E0306 `std::grasps` has no item `pinch_z`", line_of("pinch_z"), column_of("pinch_z")),
    ];
    expected.sort();
    assert_eq!(written.lines().collect::<Vec<_>>(), expected, "what Neovim shows");
    // The server wrote nothing to stderr (Neovim logs it: in its cache folder up to 0.7,
    // its state folder since), such as an error on the way out when the editor quits
    // right after ending the session.
    let log: String = ["cache/nvim/lsp.log", "state/nvim/lsp.log"]
        .iter()
        .filter_map(|p| std::fs::read_to_string(dir.path().join(p)).ok())
        .collect();
    assert!(!log.contains("\"stderr\""), "the server complained: {log}");
}
