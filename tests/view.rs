//! `asmc view` in a real browser: headless Chromium loads the page, steps to an action and
//! takes a screenshot, and the page's own report (`#asmc-status`, read from the DOM) says
//! what it shows. Skipped where no Chromium is installed; `.ci/run` installs Debian's
//! `chromium`. The LDraw test also needs `../shared/data` (skipped where it is absent).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"].into_iter().find(|name| {
        Command::new(name)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    })
}

fn asmc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_asmc"))
        .args(args)
        .current_dir(ROOT)
        .env("ASMC_CACHE_DIR", std::env::temp_dir().join("asmc-view-test-cache"))
        .output()
        .expect("asmc runs")
}

/// Runs the browser on `url` with `extra` arguments, at most a minute.
fn browse(browser: &str, profile: &Path, url: &str, extra: &[String]) -> Vec<u8> {
    let mut child = Command::new(browser)
        .args(["--headless", "--no-sandbox", "--use-angle=swiftshader-webgl", "--enable-unsafe-swiftshader"])
        .args(["--hide-scrollbars", "--window-size=1000,700", "--virtual-time-budget=5000"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the browser starts");
    let mut out = child.stdout.take().expect("stdout");
    let reader = std::thread::spawn(move || {
        let mut bytes = Vec::new();
        let _ = std::io::Read::read_to_end(&mut out, &mut bytes);
        bytes
    });
    let deadline = Instant::now() + Duration::from_secs(60);
    while child.try_wait().expect("the browser runs").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("the browser did not finish on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    reader.join().expect("output read")
}

/// What the page shows at `hash`: its report and its screenshot's pixels (RGBA, the 3D
/// view's part of the window only).
struct Shown {
    status: Value,
    errors: Vec<String>,
    pixels: Vec<u8>,
}

fn show(browser: &str, dir: &Path, page: &Path, hash: &str) -> Shown {
    let url = format!("file://{}#{hash}", page.display());
    let profile = dir.join("profile");
    let dom = String::from_utf8_lossy(&browse(browser, &profile, &url, &["--dump-dom".to_string()])).into_owned();
    let status = between(&dom, "<pre id=\"asmc-status\"", "</pre>").expect("the page has its status");
    let status = status.split_once('>').map(|(_, json)| json).unwrap_or_default();
    let status: Value = serde_json::from_str(&unescape(status)).unwrap_or_else(|e| panic!("status {status}: {e}"));
    let errors = between(&dom, "<ul id=\"asmc-errors\">", "</ul>")
        .map(|list| list.split("<li>").skip(1).map(|e| unescape(e.trim_end_matches("</li>"))).collect())
        .unwrap_or_default();
    let shot = dir.join(format!("shot-{}.png", hash.replace(['=', '&'], "-")));
    browse(browser, &profile, &url, &[format!("--screenshot={}", shot.display())]);
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).expect("a screenshot")));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buffer = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buffer).expect("pixels");
    let channels = info.color_type.samples();
    // The 3D view: the window less the panel on the right (320 px) and the timeline (52 px).
    let (width, height) = (info.width as usize, info.height as usize);
    let mut pixels = Vec::new();
    for y in 0..height.saturating_sub(52) {
        for x in 0..width.saturating_sub(320) {
            let at = (y * width + x) * channels;
            pixels.extend_from_slice(&buffer[at..at + 3]);
        }
    }
    Shown { status, errors, pixels }
}

fn between<'a>(text: &'a str, start: &str, end: &str) -> Option<&'a str> {
    let from = text.find(start)?;
    let to = text[from..].find(end)? + from;
    Some(&text[from + start.len()..to])
}

fn unescape(text: &str) -> String {
    text.replace("&quot;", "\"").replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
}

/// How many pixels of the view are not the background: a blank page has none.
fn drawn(pixels: &[u8]) -> usize {
    pixels.chunks(3).filter(|p| p.iter().zip([0xf2, 0xf3, 0xf5]).any(|(a, b)| a.abs_diff(b) > 8)).count()
}

fn differing(a: &[u8], b: &[u8]) -> usize {
    a.chunks(3).zip(b.chunks(3)).filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 8)).count()
}

/// Placements of single parts among the plan's first `k + 1` actions: the parts a page at
/// action `k` shows.
fn parts_placed(plan: &Value, k: usize) -> usize {
    plan["actions"].as_array().expect("actions")[..=k].iter().filter(|a| a["kind"] == "part").count()
}

fn assert_clean(shown: &Shown, what: &str) {
    assert!(shown.errors.is_empty(), "{what}: the page reports JavaScript errors: {:?}", shown.errors);
    assert_eq!(shown.status["errors"], 0, "{what}: {}", shown.status);
    assert_eq!(shown.status["ready"], true, "{what}: the page never drew a frame: {}", shown.status);
}

#[test]
fn the_tower_plays_its_plan_in_a_real_browser() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no Chromium (the Debian package `chromium`)");
        return;
    };
    let dir = tempfile::tempdir().expect("a temporary folder");
    let plan_path = dir.path().join("plan.json");
    let compiled = asmc(&["compile", "examples/tower.asm", "-o", plan_path.to_str().unwrap()]);
    assert!(compiled.status.success(), "{}", String::from_utf8_lossy(&compiled.stderr));
    let plan: Value = serde_json::from_slice(&std::fs::read(&plan_path).unwrap()).unwrap();
    let page = dir.path().join("tower.html");
    let viewed =
        asmc(&["view", "examples/tower.asm", "--plan", plan_path.to_str().unwrap(), "-o", page.to_str().unwrap()]);
    assert!(viewed.status.success(), "{}", String::from_utf8_lossy(&viewed.stderr));
    let actions = plan["actions"].as_array().unwrap().len();
    let mut shots = Vec::new();
    for k in [0, 3, actions - 1] {
        let shown = show(browser, dir.path(), &page, &format!("action={k}"));
        assert_clean(&shown, &format!("action {k}"));
        assert_eq!(shown.status["actions"], actions, "{}", shown.status);
        assert_eq!(shown.status["action"], k, "{}", shown.status);
        assert_eq!(shown.status["visible_parts"], parts_placed(&plan, k), "action {k}: {}", shown.status);
        assert!(drawn(&shown.pixels) > 5_000, "action {k}: the view is blank");
        shots.push(shown.pixels);
    }
    assert!(differing(&shots[0], &shots[1]) > 200, "actions 0 and 3 look the same");
    assert!(differing(&shots[1], &shots[2]) > 200, "actions 3 and the last look the same");
}

#[test]
fn mid_action_the_robot_carries_the_part() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no Chromium (the Debian package `chromium`)");
        return;
    };
    let dir = tempfile::tempdir().expect("a temporary folder");
    let page = dir.path().join("tower.html");
    let viewed = asmc(&["view", "examples/tower.asm", "-o", page.to_str().unwrap()]);
    assert!(viewed.status.success(), "{}", String::from_utf8_lossy(&viewed.stderr));
    // Halfway through action 2 the part is in the air: drawn, but not where it ends.
    let moving = show(browser, dir.path(), &page, "action=2&at=0.5");
    let placed = show(browser, dir.path(), &page, "action=2");
    assert_clean(&moving, "mid-action");
    assert_eq!(moving.status["visible_parts"], placed.status["visible_parts"]);
    assert!(differing(&moving.pixels, &placed.pixels) > 200, "the part and the arm do not move during an action");
}

#[test]
fn a_real_ldraw_model_with_turnovers_and_subassemblies() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no Chromium (the Debian package `chromium`)");
        return;
    };
    let shared = Path::new(ROOT).join("../shared/data");
    if !shared.join("ldraw").is_dir() {
        eprintln!("skipped: ../shared/data is absent");
        return;
    }
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = shared.join("ldraw/omr_40191_ferrari_f12_berlinetta.mpd");
    let library = ["--ldraw-library", "../shared/data/ldraw-parts", "--ldraw-shadow", "../shared/data/ldraw-shadow"];
    let plan_path = dir.path().join("plan.json");
    let mut args: Vec<&str> = library.to_vec();
    args.extend(["compile", "--no-motion", model.to_str().unwrap(), "-o", plan_path.to_str().unwrap()]);
    let compiled = asmc(&args);
    assert!(compiled.status.success(), "{}", String::from_utf8_lossy(&compiled.stderr));
    let plan: Value = serde_json::from_slice(&std::fs::read(&plan_path).unwrap()).unwrap();
    let page = dir.path().join("ferrari.html");
    let mut args: Vec<&str> = library.to_vec();
    args.extend(["view", "--plan", plan_path.to_str().unwrap(), model.to_str().unwrap(), "-o", page.to_str().unwrap()]);
    let viewed = asmc(&args);
    assert!(viewed.status.success(), "{}", String::from_utf8_lossy(&viewed.stderr));
    let actions = plan["actions"].as_array().unwrap();
    let turnover = actions.iter().position(|a| a["kind"] == "turn_over").expect("the Ferrari is turned over");
    let placed_sub = actions.iter().position(|a| a["kind"] == "subassembly").expect("it has subassemblies");
    for k in [turnover, placed_sub, actions.len() - 1] {
        let shown = show(browser, dir.path(), &page, &format!("action={k}"));
        assert_clean(&shown, &format!("action {k}"));
        assert_eq!(shown.status["parts"], parts_placed(&plan, actions.len() - 1), "{}", shown.status);
        assert_eq!(shown.status["turnovers"], plan["stats"]["turnovers"], "{}", shown.status);
        assert_eq!(shown.status["visible_parts"], parts_placed(&plan, k), "action {k}: {}", shown.status);
        assert!(drawn(&shown.pixels) > 2_000, "action {k}: the view is blank");
    }
    // The parts are drawn from the library, so the page holds their real faces.
    let status = show(browser, dir.path(), &page, "").status;
    assert!(status["triangles"].as_u64().unwrap() > 10_000, "{status}");
}

#[test]
fn a_build_that_fails_still_gets_its_page() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no Chromium (the Debian package `chromium`)");
        return;
    };
    let dir = tempfile::tempdir().expect("a temporary folder");
    let page = dir.path().join("boxed.html");
    let viewed = asmc(&["view", "--no-motion", "tests/ui/infeasible_boxed_in.asm", "-o", page.to_str().unwrap()]);
    assert_eq!(viewed.status.code(), Some(1), "{}", String::from_utf8_lossy(&viewed.stderr));
    assert!(String::from_utf8_lossy(&viewed.stderr).contains("E0801"));
    let shown = show(browser, dir.path(), &page, "");
    assert_clean(&shown, "a failed build");
    assert_eq!(shown.status["failed"], true, "{}", shown.status);
    assert!(drawn(&shown.pixels) > 2_000, "the view is blank");
}

#[test]
fn the_page_is_html_only() {
    let out = asmc(&["view", "examples/tower.asm", "--no-motion", "-o", "tower.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("-o tower.html"), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!PathBuf::from(ROOT).join("tower.png").exists());
}
