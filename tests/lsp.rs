//! The language server as an editor meets it: the real `asmc lsp` binary, driven over
//! JSON-RPC on its stdin and stdout.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// A client of one `asmc lsp` process.
struct Client {
    child: Child,
    stdin: ChildStdin,
    messages: Receiver<Value>,
    /// Notifications seen while waiting for something else.
    seen: Vec<Value>,
    next_id: i64,
}

// Generous: the compile with motion computes the arm's allowed-collision matrix afresh in
// each test's cache, slowly in a debug build.
const PATIENCE: Duration = Duration::from_secs(600);

impl Client {
    fn start(cache: &Path) -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_asmc"))
            .arg("lsp")
            .env("ASMC_CACHE_DIR", cache)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("asmc lsp starts");
        let stdin = child.stdin.take().expect("stdin");
        let stdout = child.stdout.take().expect("stdout");
        let (send, messages) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            loop {
                let mut length = None;
                loop {
                    let mut line = String::new();
                    if reader.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(n) = line.strip_prefix("Content-Length: ") {
                        length = n.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; length.expect("a Content-Length header")];
                if reader.read_exact(&mut body).is_err() {
                    return;
                }
                let value: Value = serde_json::from_slice(&body).expect("JSON");
                if send.send(value).is_err() {
                    return;
                }
            }
        });
        let mut client = Client { child, stdin, messages, seen: Vec::new(), next_id: 1 };
        let result = client.request("initialize", json!({ "processId": null, "rootUri": null, "capabilities": {} }));
        let caps = &result["capabilities"];
        assert_eq!(caps["textDocumentSync"]["change"], 2, "incremental sync: {caps}");
        for provider in [
            "hoverProvider",
            "definitionProvider",
            "documentSymbolProvider",
            "documentFormattingProvider",
            "codeActionProvider",
        ] {
            assert_eq!(caps[provider], true, "{provider}: {caps}");
        }
        assert!(caps["completionProvider"].is_object(), "{caps}");
        client.notify("initialized", json!({}));
        client
    }

    fn write(&mut self, value: Value) {
        let body = value.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write to the server");
        self.stdin.flush().expect("flush");
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.write(json!({ "jsonrpc": "2.0", "method": method, "params": params }));
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.write(json!({ "jsonrpc": "2.0", "id": id, "method": method, "params": params }));
        let deadline = Instant::now() + PATIENCE;
        loop {
            let message = self.next(deadline).unwrap_or_else(|| panic!("no answer to {method}"));
            if message["id"] == id {
                assert!(message.get("error").is_none(), "{method}: {message}");
                return message["result"].clone();
            }
            self.seen.push(message);
        }
    }

    fn next(&mut self, deadline: Instant) -> Option<Value> {
        self.messages.recv_timeout(deadline.saturating_duration_since(Instant::now())).ok()
    }

    /// The first notification (seen before or arriving within the patience) that
    /// `wanted` accepts; the ones before it stay seen.
    fn wait_for(&mut self, what: &str, wanted: impl Fn(&Value) -> bool) -> Value {
        if let Some(k) = self.seen.iter().position(&wanted) {
            return self.seen.remove(k);
        }
        let deadline = Instant::now() + PATIENCE;
        loop {
            let message =
                self.next(deadline).unwrap_or_else(|| panic!("waited in vain for {what}; seen {:?}", self.seen));
            if wanted(&message) {
                return message;
            }
            self.seen.push(message);
        }
    }

    /// The diagnostics published for `uri` at `version` once `done` accepts them.
    fn diagnostics(&mut self, uri: &str, version: i64, done: impl Fn(&[Value]) -> bool) -> Vec<Value> {
        let message = self.wait_for(&format!("diagnostics of {uri} version {version}"), |m| {
            m["method"] == "textDocument/publishDiagnostics"
                && m["params"]["uri"] == uri
                && m["params"]["version"] == version
                && done(m["params"]["diagnostics"].as_array().map(Vec::as_slice).unwrap_or(&[]))
        });
        message["params"]["diagnostics"].as_array().cloned().unwrap_or_default()
    }

    fn open(&mut self, uri: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({ "textDocument": { "uri": uri, "languageId": "asmc", "version": 1, "text": text } }),
        );
    }

    fn stop(mut self) {
        self.request("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        let deadline = Instant::now() + Duration::from_secs(20);
        while Instant::now() < deadline {
            if let Ok(Some(status)) = self.child.try_wait() {
                assert!(status.success(), "asmc lsp exits cleanly: {status}");
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        panic!("asmc lsp did not exit after `exit`");
    }
}

fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

/// Accepts the server's log line for a geometry and sequencing pass of `version` that
/// ended as `outcome` says (and, if it finished, was published).
fn pass_logged(version: i64, outcome: &'static str) -> impl Fn(&Value) -> bool {
    move |m: &Value| {
        m["method"] == "window/logMessage"
            && m["params"]["message"].as_str().is_some_and(|t| {
                t.contains(&format!("version {version}: geometry and sequencing {outcome}"))
                    && !t.ends_with("not published")
            })
    }
}

fn codes(diagnostics: &[Value]) -> Vec<String> {
    diagnostics.iter().map(|d| d["code"].as_str().unwrap_or("").to_string()).collect()
}

fn workspace() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let cache = dir.path().join("cache");
    std::fs::create_dir_all(&cache).expect("the cache folder");
    (dir, cache)
}

const TOWER: &str = include_str!("../examples/tower.asm");

#[test]
fn diagnostics_come_with_codes_and_ranges_and_clear_when_the_file_is_fixed() {
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("tower.asm");
    let broken = TOWER.replace("f: brick_2x4 at (0, 0) level 7", "f: brick_2x4x at (0, 0) level 7");
    let file = uri(&path);
    client.open(&file, &broken);
    let found = client.diagnostics(&file, 1, |d| !d.is_empty());
    assert_eq!(codes(&found), ["E0301"], "{found:?}");
    let line = broken.lines().position(|l| l.contains("brick_2x4x")).expect("the line") as i64;
    let column = broken.lines().nth(line as usize).expect("line").find("brick_2x4x").expect("column") as i64;
    assert_eq!(found[0]["range"]["start"], json!({ "line": line, "character": column }));
    assert_eq!(found[0]["range"]["end"], json!({ "line": line, "character": column + 10 }));
    assert!(found[0]["message"].as_str().expect("a message").contains("brick_2x4x"), "{found:?}");
    assert_eq!(found[0]["data"]["replacement"], "brick_2x4", "the did-you-mean rides along: {found:?}");
    // The quick fix for it.
    let actions = client.request(
        "textDocument/codeAction",
        json!({
            "textDocument": { "uri": file },
            "range": found[0]["range"],
            "context": { "diagnostics": [found[0]] },
        }),
    );
    let edit = &actions[0]["edit"]["changes"][&file][0];
    assert_eq!(edit["newText"], "brick_2x4", "{actions}");
    assert_eq!(edit["range"], found[0]["range"]);
    // An incremental edit that fixes it: the diagnostics clear, from the front end and
    // from the background pass alike.
    client.notify(
        "textDocument/didChange",
        json!({
            "textDocument": { "uri": file, "version": 2 },
            "contentChanges": [{ "range": found[0]["range"], "text": "brick_2x4" }],
        }),
    );
    assert!(client.diagnostics(&file, 2, |_| true).is_empty());
    client.wait_for("the background pass of version 2", pass_logged(2, "finished"));
    client.stop();
}

#[test]
fn a_misspelt_unit_is_fixed_by_its_quick_fix() {
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("tower.asm");
    let broken = TOWER.replacen("rot 90 deg", "rot 90 dgr", 1);
    let file = uri(&path);
    client.open(&file, &broken);
    let found = client.diagnostics(&file, 1, |d| !d.is_empty());
    assert_eq!(codes(&found), ["E0408"], "{found:?}");
    let line = broken.lines().position(|l| l.contains("dgr")).expect("the line") as i64;
    let column = broken.lines().nth(line as usize).expect("line").find("dgr").expect("column") as i64;
    assert_eq!(found[0]["range"]["start"], json!({ "line": line, "character": column }));
    assert_eq!(found[0]["range"]["end"], json!({ "line": line, "character": column + 3 }));
    assert_eq!(found[0]["data"]["replacement"], "deg", "{found:?}");
    let actions = client.request(
        "textDocument/codeAction",
        json!({
            "textDocument": { "uri": file },
            "range": found[0]["range"],
            "context": { "diagnostics": [found[0]] },
        }),
    );
    let edit = &actions[0]["edit"]["changes"][&file][0];
    assert_eq!(edit["newText"], "deg", "{actions}");
    assert_eq!(edit["range"], found[0]["range"]);
    client.notify(
        "textDocument/didChange",
        json!({
            "textDocument": { "uri": file, "version": 2 },
            "contentChanges": [{ "range": edit["range"], "text": "deg" }],
        }),
    );
    assert!(client.diagnostics(&file, 2, |_| true).is_empty());
    client.wait_for("the background pass of version 2", pass_logged(2, "finished"));
    client.stop();
}

#[test]
fn geometry_and_sequencing_problems_arrive_from_the_background_pass() {
    // Two bricks in one place: the front end finds nothing; geometry does.
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("tower.asm");
    let text = TOWER.replace("f: brick_2x4 at (0, 0) level 7", "f: brick_2x4 at (-1, 0) level 1 rot 90 deg");
    let file = uri(&path);
    client.open(&file, &text);
    let found = client.diagnostics(&file, 1, |d| !d.is_empty());
    assert!(found.iter().all(|d| d["source"] == "asmc"));
    let line = text.lines().position(|l| l.contains("f: brick_2x4")).expect("the line") as i64;
    // The overlap names `a`, and `f` as its secondary label: relatedInformation.
    assert!(
        found.iter().any(|d| d["code"] == "E0701"
            && d["relatedInformation"].as_array().is_some_and(|related| related.iter().any(|r| {
                r["location"]["uri"] == file
                    && r["location"]["range"]["start"]["line"] == line
                    && r["message"].as_str().is_some_and(|m| m.contains("overlaps"))
            }))),
        "an overlap points at `f`: {found:?}"
    );
    client.stop();
}

#[test]
fn hover_definition_completion_symbols_and_formatting_answer() {
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("tower.asm");
    let file = uri(&path);
    client.open(&file, TOWER);
    client.diagnostics(&file, 1, |_| true);
    let at = |needle: &str, shift: usize| {
        let offset = TOWER.find(needle).expect("in the example") + shift;
        let line = TOWER[..offset].matches('\n').count();
        let character = offset - TOWER[..offset].rfind('\n').map_or(0, |i| i + 1);
        json!({ "line": line, "character": character })
    };
    let position =
        |needle: &str, shift: usize| json!({ "textDocument": { "uri": file }, "position": at(needle, shift) });

    // Hover: a part's kind and size, a grasp's tool, a unit's SI value.
    let hover = client.request("textDocument/hover", position("brick_2x4 at (-1", 2));
    let text = hover["contents"]["value"].as_str().expect("markdown").to_string();
    assert!(text.contains("a part `std::lego::brick_2x4`"), "{text}");
    assert!(text.contains("part brick_2x4: brick(4, 2)"), "the declaration: {text}");
    assert!(text.contains("size 31.8 × 15.8 × 9.6 mm"), "4 x 2 studs less the play, one brick high: {text}");
    let hover = client.request("textDocument/hover", position("pinch_x, pinch_y, top\n    table", 1));
    let text = hover["contents"]["value"].as_str().expect("markdown").to_string();
    assert!(text.contains("a grasp") && text.contains("tool `std::tools::"), "{text}");
    let hover = client.request("textDocument/hover", position("800 mm, 800", 4));
    let text = hover["contents"]["value"].as_str().expect("markdown").to_string();
    assert!(text.contains("= 0.8 m"), "{text}");

    // Definition, into the standard library (written out where the editor can open it).
    let location = client.request("textDocument/definition", position("plate_6x6 at", 3));
    let target = location["uri"].as_str().expect("a URI");
    assert!(target.ends_with("/lego.asm"), "{location}");
    let written = std::fs::read_to_string(target.trim_start_matches("file://")).expect("the stdlib copy");
    let line = location["range"]["start"]["line"].as_u64().expect("a line") as usize;
    assert!(written.lines().nth(line).expect("the line").contains("plate_6x6"), "{location}");
    // ... and within the file.
    let location = client.request("textDocument/definition", position("in bench at", 4));
    assert_eq!(location["uri"], file);
    assert_eq!(location["range"]["start"], at("bench {", 0));

    // Completion: names in scope, keywords, units after a number, modules after `std::`.
    let labels = |items: &Value| -> Vec<String> {
        items.as_array().expect("items").iter().map(|i| i["label"].as_str().expect("a label").to_string()).collect()
    };
    let items = client.request("textDocument/completion", position("        f: brick_2x4", 11));
    let names = labels(&items);
    for name in ["brick_2x4", "plate_6x6", "pinch_x", "kr5_sixx", "bench", "assembly", "step"] {
        assert!(names.iter().any(|n| n == name), "{name} in {names:?}");
    }
    let items = client.request("textDocument/completion", position("800 mm, 800", 4));
    assert!(labels(&items).iter().any(|n| n == "mm") && labels(&items).iter().any(|n| n == "deg"), "{items}");
    let items = client.request("textDocument/completion", position("use std::grasps", 9));
    assert_eq!(labels(&items).iter().filter(|n| ["lego", "grasps", "robots"].contains(&n.as_str())).count(), 3);

    // The outline: the cell and the assembly, its steps, their parts.
    let symbols = client.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": file } }));
    let names: Vec<&str> =
        symbols.as_array().expect("symbols").iter().map(|s| s["name"].as_str().expect("a name")).collect();
    assert_eq!(names, ["bench", "tower", "plan"]);
    let steps = &symbols[1]["children"];
    assert_eq!(steps[0]["name"], "step \"base\"");
    assert_eq!(steps[2]["children"].as_array().expect("parts").len(), 3, "{steps}");
    assert_eq!(steps[2]["children"][2]["name"], "e");
    assert_eq!(steps[2]["children"][2]["detail"], "brick_1x2");

    // Formatting is `asmc fmt`'s: nothing to do for a formatted file, one edit otherwise.
    let edits = client.request(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": file }, "options": { "tabSize": 4, "insertSpaces": true } }),
    );
    assert_eq!(edits, json!([]));
    let messy = TOWER.replace("    step \"top\" {", "step   \"top\"{");
    client.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": file, "version": 2 }, "contentChanges": [{ "text": messy }] }),
    );
    let edits = client.request(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": file }, "options": { "tabSize": 4, "insertSpaces": true } }),
    );
    assert_eq!(edits[0]["newText"], TOWER, "{edits}");
    client.stop();
}

#[test]
fn a_newer_edit_cancels_the_running_sequencing_pass() {
    // A build whose sequencing takes a while (a generated stack of 3,000 bricks), edited
    // right after it is opened, while its background pass runs: that pass is cancelled
    // and its diagnostics never published; the newer text's pass finishes and is.
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("stack.asm");
    let text = asmc::generate::reachable_brick_stack(3_000);
    let file = uri(&path);
    client.open(&file, &text);
    client.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": file, "version": 2 }, "contentChanges": [{ "text": format!("{text}\n// edited\n") }] }),
    );
    client.wait_for("version 1's pass cancelled", pass_logged(1, "cancelled"));
    client.wait_for("version 2's pass finished", pass_logged(2, "finished in"));
    // Version 1's front-end diagnostics (none) went out before the edit; nothing after.
    let from_version_1 = client
        .seen
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics" && m["params"]["version"] == 1)
        .count();
    assert_eq!(from_version_1, 1, "the front end's, and nothing from the cancelled pass: {:?}", client.seen);
    client.stop();
}

#[test]
fn a_broken_ldraw_file_gets_its_diagnostics_on_its_own_lines() {
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("model.ldr");
    let text = "0 a model\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n1 4 0 -24 zero 1 0 0 0 1 0 0 0 1 3001.dat\n";
    let file = uri(&path);
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": file, "languageId": "ldraw", "version": 1, "text": text } }),
    );
    let found = client.diagnostics(&file, 1, |d| !d.is_empty());
    assert!(found.iter().any(|d| d["range"]["start"]["line"] == 2), "the bad line is named: {found:?}");
    client.stop();
}

#[test]
fn the_stdlib_copy_for_definitions_is_not_written_outside_the_cache() {
    // Go to definition writes the stdlib where the cache is, and nowhere else.
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("tower.asm");
    let file = uri(&path);
    client.open(&file, TOWER);
    let offset = TOWER.find("plate_6x6 at").expect("a use") + 2;
    let line = TOWER[..offset].matches('\n').count();
    let character = offset - TOWER[..offset].rfind('\n').map_or(0, |i| i + 1);
    let location = client.request(
        "textDocument/definition",
        json!({ "textDocument": { "uri": file }, "position": { "line": line, "character": character } }),
    );
    let target = PathBuf::from(location["uri"].as_str().expect("a URI").trim_start_matches("file://"));
    assert!(target.starts_with(&cache), "{} is in {}", target.display(), cache.display());
    client.stop();
}

#[test]
fn an_unsaved_import_is_read_from_its_buffer_and_a_code_is_explained_on_hover() {
    // `pegs.asm` on disk defines `peg`; its open buffer renames it. The importing file's
    // diagnostics follow the buffer, not the disk, as soon as the buffer changes.
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let parts = dir.path().join("pegs.asm");
    std::fs::write(&parts, "part peg {\n    shape box(8 mm, 8 mm, 9.6 mm) at (0, 0, 4.8 mm)\n}\n").expect("write");
    let main = dir.path().join("main.asm");
    let text = "use \"pegs.asm\"::peg\n\nassembly a {\n    step {\n        p: peg at (0, 0, 0)\n    }\n}\n";
    std::fs::write(&main, text).expect("write");
    let (parts_uri, main_uri) = (uri(&parts), uri(&main));
    client.open(&main_uri, text);
    assert!(client.diagnostics(&main_uri, 1, |_| true).is_empty(), "the file on disk defines `peg`");
    client.open(&parts_uri, "part pin {\n    shape box(8 mm, 8 mm, 9.6 mm) at (0, 0, 4.8 mm)\n}\n");
    // Opening (or editing) the imported file re-checks the file that imports it.
    let found = client.diagnostics(&main_uri, 1, |d| !d.is_empty());
    assert_eq!(codes(&found), ["E0306"], "{found:?}");
    // Hover on the diagnostic explains its code.
    let hover = client.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": main_uri }, "position": found[0]["range"]["start"] }),
    );
    let shown = hover["contents"]["value"].as_str().expect("markdown");
    assert!(shown.contains("**E0306**"), "{shown}");
    let explanation = std::process::Command::new(env!("CARGO_BIN_EXE_asmc")).args(["explain", "E0306"]).output();
    let explanation = String::from_utf8(explanation.expect("asmc explain").stdout).expect("UTF-8");
    let body = explanation.split("\n\n").nth(1).expect("an explanation").trim();
    assert!(shown.contains(body), "the explanation `asmc explain` gives: {shown}");
    client.stop();
}

#[test]
fn saving_runs_the_compile_with_motion_and_publishes_what_it_finds() {
    // The tower moved out of the arm's reach: geometry and sequencing have nothing to say
    // without the robot; the compile with motion (on save) reports the reach.
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    let path = dir.path().join("far.asm");
    let text = TOWER.replace("assembly tower in bench at (420 mm, 0, 0)", "assembly tower in bench at (1200 mm, 0, 0)");
    std::fs::write(&path, &text).expect("write");
    let file = uri(&path);
    client.open(&file, &text);
    client.wait_for("the background pass", pass_logged(1, "finished"));
    assert!(client.diagnostics(&file, 1, |_| true).is_empty(), "nothing without the robot");
    client.notify("textDocument/didSave", json!({ "textDocument": { "uri": file } }));
    let found = client.diagnostics(&file, 1, |d| !d.is_empty());
    assert!(codes(&found).iter().any(|c| c == "W0703"), "the reach: {found:?}");
    assert!(found.iter().any(|d| d["message"].as_str().is_some_and(|m| m.contains("beyond the arm's reach"))));
    client.stop();
}

#[test]
fn bad_requests_get_errors_and_bad_edits_do_not_stop_the_server() {
    let (dir, cache) = workspace();
    let mut client = Client::start(&cache);
    // Unknown method, malformed parameters: error responses, not a crash.
    client.write(json!({ "jsonrpc": "2.0", "id": 900, "method": "textDocument/rename", "params": {} }));
    client.write(json!({ "jsonrpc": "2.0", "id": 901, "method": "textDocument/hover", "params": { "nonsense": 1 } }));
    for id in [900, 901] {
        let deadline = Instant::now() + PATIENCE;
        let answer = loop {
            let message = client.next(deadline).expect("an answer");
            if message["id"] == id {
                break message;
            }
        };
        assert!(answer["error"]["code"].is_i64(), "{answer}");
    }
    // Edits of a file never opened, and ranges past the end of the text, are taken in
    // stride; the file's text stays what the edits make of it.
    let file = uri(&dir.path().join("a.asm"));
    client.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": uri(&dir.path().join("never.asm")), "version": 2 }, "contentChanges": [{ "text": "x" }] }),
    );
    client.open(&file, "const a = 1 mm\n");
    client.diagnostics(&file, 1, |_| true);
    client.notify(
        "textDocument/didChange",
        json!({
            "textDocument": { "uri": file, "version": 2 },
            "contentChanges": [{ "range": { "start": { "line": 40, "character": 3 }, "end": { "line": 2, "character": 0 } }, "text": "const b = 2 mm\n" }],
        }),
    );
    assert!(client.diagnostics(&file, 2, |_| true).is_empty());
    let symbols = client.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": file } }));
    let names: Vec<&str> =
        symbols.as_array().expect("symbols").iter().map(|s| s["name"].as_str().expect("a name")).collect();
    assert_eq!(names, ["a", "b"], "the edit past the end appended");
    client.stop();
}
