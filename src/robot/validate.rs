//! A robot description's text, checked before it is read as URDF: the format (xacro,
//! SDF and MJCF are named, not misread), well-formed XML, unique link and joint names,
//! joints whose links and mimicked joints exist, one tree of links, and moving joints
//! with an axis. urdf-rs keeps the last of two links of one name and joins a link no
//! joint holds to the base, so these are found here, each with the line it is on.

use crate::diag::closest;

/// One thing wrong with a robot description.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub message: String,
    pub help: String,
    /// 1-based line of the element it concerns, where there is one.
    pub line: Option<u32>,
}

impl Problem {
    fn new(message: String, help: &str, line: Option<u32>) -> Problem {
        Problem { message, help: help.to_string(), line }
    }
}

const NAMES_HELP: &str = "link and joint names must be unique: urdf-rs keeps the last of two, so one link's geometry would silently replace the other's";
const TREE_HELP: &str = "a URDF is one tree: one root link, every other link the child of exactly one joint";
const MOVING: [&str; 3] = ["revolute", "continuous", "prismatic"];
const JOINT_TYPES: [&str; 6] = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar"];

/// Everything wrong with `text` as a URDF file (empty when it can be read).
pub fn validate(text: &str) -> Vec<Problem> {
    if let Some(problem) = foreign_format(text) {
        return vec![problem];
    }
    let document = match roxmltree::Document::parse(text) {
        Ok(document) => document,
        Err(error) => {
            let at = error.pos();
            return vec![Problem::new(
                format!("it is not well-formed XML: {error}"),
                if text.trim_end().ends_with("</robot>") {
                    "check the element at that line: every tag closed, attributes quoted"
                } else {
                    "the file ends before `</robot>`: it may be cut short (an interrupted download or copy)"
                },
                Some(at.row),
            )];
        }
    };
    let root = document.root_element();
    let line = |node: roxmltree::Node| Some(document.text_pos_at(node.range().start).row);
    match root.tag_name().name() {
        "robot" => {}
        "sdf" => return vec![sdf(line(root))],
        other => {
            return vec![Problem::new(
                format!("its root element is `<{other}>`, not `<robot>`: it is not a URDF file"),
                "give the robot's URDF file",
                line(root),
            )];
        }
    }
    let mut out = Vec::new();
    let elements = |tag: &'static str| root.children().filter(move |n| n.has_tag_name(tag));
    // Links and joints by name, each with its line; a second of one name is an error.
    let mut links: Vec<(&str, Option<u32>)> = Vec::new();
    for link in elements("link") {
        let Some(name) = link.attribute("name") else {
            out.push(Problem::new("a `<link>` has no `name`".into(), "give every link a name", line(link)));
            continue;
        };
        if let Some((_, first)) = links.iter().find(|(n, _)| *n == name) {
            out.push(Problem::new(
                format!("link `{name}` is defined twice (lines {} and {})", show(*first), show(line(link))),
                NAMES_HELP,
                line(link),
            ));
            continue;
        }
        links.push((name, line(link)));
    }
    struct JointText<'a> {
        name: &'a str,
        line: Option<u32>,
        parent: Option<&'a str>,
        child: Option<&'a str>,
    }
    let mut joints: Vec<JointText> = Vec::new();
    for joint in elements("joint") {
        let at = line(joint);
        let Some(name) = joint.attribute("name") else {
            out.push(Problem::new("a `<joint>` has no `name`".into(), "give every joint a name", at));
            continue;
        };
        if let Some(first) = joints.iter().find(|j| j.name == name) {
            out.push(Problem::new(
                format!("joint `{name}` is defined twice (lines {} and {})", show(first.line), show(at)),
                NAMES_HELP,
                at,
            ));
            continue;
        }
        let kind = joint.attribute("type").unwrap_or("");
        if !JOINT_TYPES.contains(&kind) {
            out.push(Problem::new(
                format!("joint `{name}` has the type `{kind}`, which URDF does not have"),
                "the joint types are revolute, continuous, prismatic, fixed, floating and planar",
                at,
            ));
        }
        let mut end = |tag: &str| -> Option<&str> {
            let found = joint.children().find(|n| n.has_tag_name(tag));
            let link = found.and_then(|n| n.attribute("link"));
            if link.is_none() {
                let others: Vec<String> = joint
                    .children()
                    .filter(|n| n.is_element() && !n.has_tag_name(tag))
                    .map(|n| n.tag_name().name().to_string())
                    .collect();
                let help = match closest(tag, others.iter().map(String::as_str)) {
                    Some(near) => format!("did you mean `<{tag}>` where it says `<{near}>`?"),
                    None => format!("a joint names its {tag} link: `<{tag} link=\"...\"/>`"),
                };
                let what = if found.is_some() { "no `link` in its" } else { "no" };
                out.push(Problem { message: format!("joint `{name}` has {what} `<{tag}>`"), help, line: at });
            }
            link
        };
        let (parent, child) = (end("parent"), end("child"));
        if MOVING.contains(&kind) {
            let axis = joint.children().find(|n| n.has_tag_name("axis")).and_then(|n| n.attribute("xyz"));
            // An omitted axis is x, as URDF says; a written one must have a direction.
            if let Some(xyz) = axis {
                let values: Vec<f64> = xyz.split_whitespace().filter_map(|v| v.parse().ok()).collect();
                if values.len() == 3 && values.iter().all(|v| v.is_finite()) && values.iter().all(|v| *v == 0.0) {
                    out.push(Problem::new(
                        format!("joint `{name}` turns or slides about a zero axis (`xyz=\"{xyz}\"`)"),
                        "give the joint's axis a direction, e.g. `<axis xyz=\"0 0 1\"/>`",
                        at,
                    ));
                }
            }
        }
        joints.push(JointText { name, line: at, parent, child });
    }
    // What the joints join, and what they mimic, must be there.
    let link_names: Vec<&str> = links.iter().map(|(n, _)| *n).collect();
    for j in &joints {
        for (role, link) in [("parent", j.parent), ("child", j.child)] {
            if let Some(link) = link.filter(|l| !link_names.contains(l)) {
                let help = match closest(link, link_names.iter().copied()) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => "every joint's parent and child are links of the file".to_string(),
                };
                out.push(Problem {
                    message: format!("joint `{}` has the {role} link `{link}`, which the file does not define", j.name),
                    help,
                    line: j.line,
                });
            }
        }
    }
    for joint in elements("joint") {
        let Some(mimic) = joint.children().find(|n| n.has_tag_name("mimic")) else { continue };
        let name = joint.attribute("name").unwrap_or("");
        match mimic.attribute("joint") {
            Some(target) if target == name => out.push(Problem::new(
                format!("joint `{name}` mimics itself"),
                "a mimic joint follows another joint",
                line(mimic),
            )),
            Some(target) if !joints.iter().any(|j| j.name == target) => {
                let help = match closest(target, joints.iter().map(|j| j.name)) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => "a mimic joint follows a joint of the file".to_string(),
                };
                out.push(Problem {
                    message: format!("joint `{name}` mimics `{target}`, which the file does not define"),
                    help,
                    line: line(mimic),
                });
            }
            Some(_) => {}
            None => out.push(Problem::new(
                format!("joint `{name}` has a `<mimic>` with no `joint`"),
                "name the joint it follows: `<mimic joint=\"...\"/>`",
                line(mimic),
            )),
        }
    }
    if !out.is_empty() {
        return out;
    }
    // One tree: each link the child of at most one joint, one link the child of none,
    // and no way round from a link back to itself.
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let index = |name: &str| link_names.iter().position(|n| *n == name);
    for (k, j) in joints.iter().enumerate() {
        let Some(child) = j.child.and_then(index) else { continue };
        if let Some(first) = parent_joint[child] {
            out.push(Problem::new(
                format!(
                    "link `{}` is the child of two joints, `{}` (line {}) and `{}`",
                    link_names[child],
                    joints[first].name,
                    show(joints[first].line),
                    j.name
                ),
                TREE_HELP,
                j.line,
            ));
        } else {
            parent_joint[child] = Some(k);
        }
    }
    if !out.is_empty() {
        return out;
    }
    let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    if roots.len() > 1 {
        let named: Vec<String> = roots.iter().skip(1).map(|&l| format!("`{}`", link_names[l])).collect();
        let (what, verb) = if named.len() == 1 { ("link", "is") } else { ("links", "are") };
        out.push(Problem::new(
            format!(
                "the {what} {} {verb} joined to nothing: only `{}` may be the root",
                named.join(", "),
                link_names[roots[0]]
            ),
            "join each of them to the robot with a joint (a `fixed` one for a rigid cover), or remove them",
            links[roots[1]].1,
        ));
    }
    for (start, start_name) in link_names.iter().enumerate() {
        // Up through the parents, back to `start`: a loop, named by its joints.
        let mut link = start;
        let mut chain: Vec<usize> = Vec::new();
        while chain.len() <= links.len() {
            let Some(j) = parent_joint[link] else { break };
            chain.push(j);
            match joints[j].parent.and_then(index) {
                Some(parent) if parent == start => {
                    let names: Vec<String> = chain.iter().map(|&k| format!("`{}`", joints[k].name)).collect();
                    out.push(Problem::new(
                        format!(
                            "the joints {} form a loop: `{}` hangs, through them, from itself",
                            names.join(", "),
                            start_name
                        ),
                        TREE_HELP,
                        joints[chain[0]].line,
                    ));
                    return out;
                }
                Some(parent) => link = parent,
                None => break,
            }
        }
    }
    out
}

fn xacro(line: Option<u32>) -> Problem {
    Problem::new(
        "it is a xacro file, not yet expanded to URDF".to_string(),
        "expand it first: `xacro robot.urdf.xacro > robot.urdf` (ROS's `xacro` package), and give the result",
        line,
    )
}

/// `text` with each `<!-- ... -->` comment blanked out, newlines kept, so that offsets
/// still give lines.
fn without_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(open) = rest.find("<!--") {
        out.push_str(&rest[..open]);
        let after = &rest[open..];
        let close = after.find("-->").map_or(after.len(), |c| c + 3);
        out.extend(after[..close].chars().map(|c| if c == '\n' { '\n' } else { ' ' }));
        rest = &after[close..];
    }
    out.push_str(rest);
    out
}

fn show(line: Option<u32>) -> String {
    line.map_or("?".to_string(), |l| l.to_string())
}

fn sdf(line: Option<u32>) -> Problem {
    Problem::new(
        "it is an SDF file (Gazebo's format), not URDF".to_string(),
        "asmc reads URDF: export the robot's URDF (most robot packages ship one beside the SDF)",
        line,
    )
}

/// A description in a format asmc does not read, named: xacro (before expansion), SDF,
/// MJCF.
fn foreign_format(text: &str) -> Option<Problem> {
    let line_of =
        |needle: &str| text.find(needle).map(|at| text[..at].bytes().filter(|&b| b == b'\n').count() as u32 + 1);
    // Expanded files keep the `xmlns:xacro` declaration, and often the original lines in
    // comments; what is left unexpanded is a `<xacro:...>` element or a `${...}` or
    // `$(...)` substitution outside comments.
    let code = without_comments(text);
    if let Some(at) = ["<xacro:", "${", "$("].iter().filter_map(|n| code.find(n)).min() {
        return Some(xacro(Some(code[..at].bytes().filter(|&b| b == b'\n').count() as u32 + 1)));
    }
    let head = text.trim_start_matches('\u{feff}').trim_start();
    let first_element = head
        .match_indices('<')
        .map(|(i, _)| &head[i + 1..])
        .find(|rest| !rest.starts_with('?') && !rest.starts_with('!'))?;
    let tag: String = first_element.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
    match tag.as_str() {
        "sdf" => Some(sdf(line_of("<sdf"))),
        "mujoco" => Some(Problem::new(
            "it is an MJCF file (MuJoCo's format), not URDF".to_string(),
            "asmc reads URDF: give the robot's URDF file",
            line_of("<mujoco"),
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(body: &str) -> String {
        format!("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n{body}</robot>\n")
    }

    fn messages(text: &str) -> Vec<(String, Option<u32>)> {
        validate(text).into_iter().map(|p| (p.message, p.line)).collect()
    }

    const ARM: &str = "<link name=\"base\"/>\n<link name=\"arm\"/>\n<joint name=\"j1\" type=\"revolute\">\n  <parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 0 1\"/>\n  <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n</joint>\n";

    #[test]
    fn a_plain_arm_passes() {
        assert_eq!(messages(&robot(ARM)), []);
    }

    #[test]
    fn a_second_link_of_one_name_is_named_with_both_lines() {
        let text = robot(&format!("{ARM}<link name=\"arm\"/>\n"));
        assert_eq!(messages(&text), [("link `arm` is defined twice (lines 4 and 9)".to_string(), Some(9))]);
    }

    #[test]
    fn a_second_joint_of_one_name_is_named() {
        let text = robot(&format!(
            "{ARM}<link name=\"hand\"/>\n<joint name=\"j1\" type=\"fixed\"><parent link=\"arm\"/><child link=\"hand\"/></joint>\n"
        ));
        assert_eq!(messages(&text), [("joint `j1` is defined twice (lines 5 and 10)".to_string(), Some(10))]);
    }

    #[test]
    fn a_link_no_joint_holds_is_not_silently_the_base() {
        let text = robot(&format!("{ARM}<link name=\"cover\"/>\n"));
        assert_eq!(messages(&text)[0].0, "the link `cover` is joined to nothing: only `base` may be the root");
    }

    #[test]
    fn a_loop_names_its_joints() {
        let text = robot(
            "<link name=\"base\"/><link name=\"a\"/><link name=\"b\"/>\n<joint name=\"to_a\" type=\"fixed\"><parent link=\"base\"/><child link=\"a\"/></joint>\n<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n",
        );
        assert_eq!(messages(&text)[0].0, "link `a` is the child of two joints, `to_a` (line 4) and `ba`");
        let cycle = robot(
            "<link name=\"base\"/><link name=\"a\"/><link name=\"b\"/>\n<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n",
        );
        let found = messages(&cycle);
        assert!(
            found.iter().any(|(m, _)| m == "the joints `ba`, `ab` form a loop: `a` hangs, through them, from itself"),
            "{found:?}"
        );
    }

    #[test]
    fn a_zero_axis_and_a_misspelled_child_are_found() {
        let zero = robot(&ARM.replace("0 0 1", "0 0 0"));
        assert_eq!(messages(&zero)[0].0, "joint `j1` turns or slides about a zero axis (`xyz=\"0 0 0\"`)");
        let misspelled = validate(&robot(&ARM.replace("<child link", "<chlid link")));
        assert_eq!(misspelled[0].message, "joint `j1` has no `<child>`");
        assert_eq!(misspelled[0].help, "did you mean `<child>` where it says `<chlid>`?");
        assert_eq!(misspelled[0].line, Some(5));
    }

    #[test]
    fn a_mimic_of_an_unknown_joint_is_named() {
        let text = robot(&format!(
            "{ARM}<link name=\"f\"/>\n<joint name=\"f\" type=\"prismatic\"><parent link=\"arm\"/><child link=\"f\"/><mimic joint=\"j1_\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
        ));
        let found = validate(&text);
        assert_eq!(found[0].message, "joint `f` mimics `j1_`, which the file does not define");
        assert_eq!(found[0].help, "did you mean `j1`?");
    }

    #[test]
    fn other_formats_and_cut_files_are_named() {
        assert_eq!(
            messages("<?xml version=\"1.0\"?>\n<sdf version=\"1.6\"><model/></sdf>")[0].0,
            "it is an SDF file (Gazebo's format), not URDF"
        );
        let xacro =
            "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"r\">\n<link name=\"${prefix}base\"/></robot>";
        assert_eq!(messages(xacro)[0], ("it is a xacro file, not yet expanded to URDF".to_string(), Some(2)));
        let expanded = robot(ARM).replace("<robot name", "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name");
        assert_eq!(messages(&expanded), [], "an expanded file keeps the namespace");
        let commented =
            robot(ARM).replace("<link name=\"arm\"/>", "<link name=\"arm\"/><!-- <origin xyz=\"${offset} 0 0\"/> -->");
        assert_eq!(messages(&commented), [], "and the original lines in comments");
        let text = robot(ARM);
        let cut = &text[..text.len() / 2];
        let found = validate(cut);
        assert!(found[0].message.starts_with("it is not well-formed XML"), "{found:?}");
        assert!(found[0].help.contains("cut short"), "{found:?}");
    }
}
