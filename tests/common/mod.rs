//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};

/// The `.asm` files directly in `dir` (relative to the package root), sorted, as
/// absolute paths.
#[allow(dead_code)]
pub fn asm_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "asm"))
        .collect();
    files.sort();
    files
}

/// The files directly in `dir` with one of `extensions`, sorted, as absolute paths.
#[allow(dead_code)]
pub fn files_with(extensions: &[&str], dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|x| x.to_str()).is_some_and(|x| extensions.contains(&x)))
        .collect();
    files.sort();
    files
}

/// `line` after its first `n` words, trimmed: the file a type-1 line places, whose name may
/// hold spaces, after its 14 numbers.
#[allow(dead_code)]
fn after_words(line: &str, n: usize) -> &str {
    let mut rest = line.trim_start();
    for _ in 0..n {
        rest = rest.find(char::is_whitespace).map_or("", |end| rest[end..].trim_start());
    }
    rest.trim()
}

/// One part an LDraw document places, its submodels flattened: the part file (lower case,
/// `/`), the colour (16 resolved to the colour of what places it), then the matrix and the
/// position in the main model's frame, LDU, in thousandths.
#[allow(dead_code)]
pub type LdrawPart = (String, String, [i64; 12]);

/// Every part an LDraw document places, its submodels (the files of the document that are
/// not parts) flattened, sorted: two documents with the same list place the same parts.
#[allow(dead_code)]
pub fn ldraw_parts(text: &str) -> Vec<LdrawPart> {
    use nalgebra::{Matrix3, Vector3};
    let key = |name: &str| name.trim().replace('\\', "/").to_lowercase();
    let mut files: Vec<(String, Vec<&str>)> = Vec::new();
    let mut open = true;
    for raw in text.lines() {
        let line = raw.trim().trim_start_matches('\u{feff}');
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.len() >= 3 && words[0] == "0" && words[1].eq_ignore_ascii_case("FILE") {
            files.push((key(after_words(line, 2)), Vec::new()));
            open = true;
        } else if words.len() >= 2 && words[0] == "0" && words[1].eq_ignore_ascii_case("NOFILE") {
            open = false;
        } else if files.is_empty() {
            files.push(("<main>".to_string(), vec![line]));
        } else if open && let Some((_, lines)) = files.last_mut() {
            lines.push(line);
        }
    }
    let is_part = |lines: &[&str]| {
        lines.iter().any(|l| {
            let words: Vec<String> = l.split_whitespace().map(str::to_lowercase).collect();
            words.len() >= 3
                && words[0] == "0"
                && words[1] == "!ldraw_org"
                && !words[2].contains("model")
                && (words[2].contains("part") || words[2].contains("primitive"))
        })
    };
    let models: std::collections::HashMap<&str, &[&str]> =
        files.iter().filter(|(_, l)| !is_part(l)).map(|(k, l)| (k.as_str(), l.as_slice())).collect();
    let mut out = Vec::new();
    let mut stack =
        vec![(files.first().map_or("", |f| f.0.as_str()), "16".to_string(), Matrix3::identity(), Vector3::zeros(), 0)];
    while let Some((file, colour, matrix, offset, depth)) = stack.pop() {
        let Some(lines) = models.get(file) else { continue };
        for line in *lines {
            let words: Vec<&str> = line.split_whitespace().collect();
            if words.len() < 15 || words[0] != "1" {
                continue;
            }
            let numbers: Vec<f64> = words[2..14].iter().map(|w| w.parse().expect("a number")).collect();
            let own = Matrix3::from_row_slice(&numbers[3..12]);
            let at = offset + matrix * Vector3::new(numbers[0], numbers[1], numbers[2]);
            let placed = matrix * own;
            let colour = if matches!(words[1], "16" | "24") { colour.clone() } else { words[1].to_string() };
            let target = key(after_words(line, 14));
            if let Some((name, _)) = models.get_key_value(target.as_str()).filter(|_| depth < 64) {
                stack.push((name, colour, placed, at, depth + 1));
                continue;
            }
            let thousandths = |v: f64| (v * 1000.0).round() as i64;
            let mut numbers = [0i64; 12];
            for k in 0..9 {
                numbers[k] = thousandths(placed[(k / 3, k % 3)]);
            }
            for k in 0..3 {
                numbers[9 + k] = thousandths(at[k]);
            }
            out.push((target, colour, numbers));
        }
    }
    out.sort();
    out
}

/// One step of an instructions file: the section it is in, the plan actions its
/// `0 // asmc: action N:` comment names, its lines, and the line that ends it.
#[allow(dead_code)]
pub struct LdrawStep {
    pub section: String,
    pub actions: Vec<usize>,
    pub lines: Vec<String>,
    pub end: String,
}

/// The steps of an instructions file, in order; a line outside a step panics.
#[allow(dead_code)]
pub fn ldraw_steps(text: &str) -> Vec<LdrawStep> {
    let mut steps: Vec<LdrawStep> = Vec::new();
    let mut section = String::new();
    let mut open: Option<LdrawStep> = None;
    for line in text.lines() {
        if let Some(name) = line.strip_prefix("0 FILE ") {
            assert!(open.is_none(), "a step runs into `{line}`");
            section = name.to_string();
        } else if let Some(rest) = line.strip_prefix("0 // asmc: action") {
            assert!(open.is_none(), "a step runs into `{line}`");
            let list = rest.trim_start_matches('s').split(':').next().expect("a list");
            let actions = list.split(',').map(|n| n.trim().parse().expect("an action index")).collect();
            open = Some(LdrawStep { section: section.clone(), actions, lines: Vec::new(), end: String::new() });
        } else if line == "0 STEP" || line.starts_with("0 ROTSTEP") {
            let mut step = open.take().unwrap_or_else(|| panic!("`{line}` ends no step"));
            step.end = line.to_string();
            steps.push(step);
        } else if let Some(step) = &mut open {
            step.lines.push(line.to_string());
        }
    }
    assert!(open.is_none(), "the last step has no end");
    steps
}

/// Every part of assembly `id` with its pose in the frame `parent_T_id` is in, its
/// subassemblies flattened: (part type, pose).
#[allow(dead_code)]
pub fn flat_poses(
    model: &asmc::model::Model,
    id: asmc::model::AssemblyId,
    parent_t_id: asmc::pose::Pose,
    out: &mut Vec<(String, asmc::pose::Pose)>,
) {
    for instance in &model.assembly(id).instances {
        let pose = parent_t_id * instance.pose;
        match instance.kind {
            asmc::model::InstanceKind::Part(t) => out.push((model.part_type(t).name.clone(), pose)),
            asmc::model::InstanceKind::Subassembly(s) => flat_poses(model, s, pose, out),
        }
    }
}

/// Whether two sets of placed parts are the same parts at the same poses, one set moved by
/// a translation (a model read back from LDraw is centred anew): each side's positions are
/// taken from the lowest corner of all of them.
#[allow(dead_code)]
pub fn same_up_to_a_shift(a: &[(String, asmc::pose::Pose)], b: &[(String, asmc::pose::Pose)]) -> Result<(), String> {
    let normal = |parts: &[(String, asmc::pose::Pose)]| {
        let corner =
            parts.iter().fold(nalgebra::Vector3::repeat(f64::INFINITY), |c, (_, p)| c.inf(&p.translation.vector));
        let micro = |v: f64| (v * 1e6).round() as i64;
        let mut out: Vec<(String, [i64; 12])> = parts
            .iter()
            .map(|(name, p)| {
                let t = p.translation.vector - corner;
                let r = p.rotation.to_rotation_matrix();
                let mut key = [0i64; 12];
                for k in 0..9 {
                    key[k] = micro(r[(k / 3, k % 3)]);
                }
                for k in 0..3 {
                    key[9 + k] = micro(t[k]);
                }
                (name.clone(), key)
            })
            .collect();
        out.sort();
        out
    };
    let (a, b) = (normal(a), normal(b));
    if a == b {
        return Ok(());
    }
    let only = |x: &[(String, [i64; 12])], y: &[(String, [i64; 12])]| -> Vec<String> {
        x.iter().filter(|p| !y.contains(p)).map(|(n, k)| format!("{n} {k:?}")).collect()
    };
    Err(format!("only in the first: {:?}; only in the second: {:?}", only(&a, &b), only(&b, &a)))
}
