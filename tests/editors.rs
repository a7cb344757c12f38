//! The editor support in `editors/` keeps up with the language: the TextMate grammar
//! `editors/asm.tmLanguage.json` must highlight every keyword of `grammar/asm.pest`, its
//! booleans, its comments, and every unit the compiler knows (`asmc::units::Unit`).
//!
//! The keywords are read from the pest grammar itself: a keyword there is a word literal in
//! a rule that ends the word with `!ident_char` (`decl_kw`, `reserved`, `kw_use`, ...).
//! Every word literal of the grammar must be such a keyword, a unit, a boolean, or a known
//! lexical detail (an exponent's `e`, a string escape's letter), so a keyword added any other
//! way fails here too, until it is highlighted and classified.
//!
//! The TextMate grammar's regexes are read as text: a keyword counts as highlighted where it
//! is a literal word inside the part of a pattern that a `keyword.*` scope covers (the whole
//! `match` of a pattern so named, or the capture group a `keyword.*` capture names).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use asmc::units::Unit;
use serde_json::Value;

fn read(relative: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

// ---- the pest grammar ------------------------------------------------------------

/// A rule of the pest grammar: its name, its body's text and the string literals in it.
struct PestRule {
    name: String,
    body: String,
    literals: Vec<String>,
}

/// Reads the rules of a pest grammar: `name = modifier? { body }`, skipping `//` comments
/// and reading string literals (`"..."`, `^"..."`) with their escapes.
fn pest_rules(src: &str) -> Vec<PestRule> {
    let chars: Vec<char> = src.chars().collect();
    let mut rules = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let name: String = chars[start..i].iter().collect();
            while i < chars.len() && chars[i] != '{' {
                let c = chars[i];
                assert!(
                    c.is_whitespace() || "=_@$!".contains(c),
                    "grammar/asm.pest: unexpected {c:?} between rule `{name}` and its body"
                );
                i += 1;
            }
            assert!(i < chars.len(), "grammar/asm.pest: rule `{name}` has no body");
            i += 1;
            let body_start = i;
            let mut depth = 1;
            let mut literals = Vec::new();
            while depth > 0 {
                assert!(i < chars.len(), "grammar/asm.pest: rule `{name}` is not closed");
                match chars[i] {
                    '"' => {
                        let (literal, end) = pest_string(&chars, i + 1, '"');
                        literals.push(literal);
                        i = end;
                    }
                    '\'' => {
                        let (_, end) = pest_string(&chars, i + 1, '\'');
                        i = end;
                    }
                    '/' if chars.get(i + 1) == Some(&'/') => {
                        while i < chars.len() && chars[i] != '\n' {
                            i += 1;
                        }
                    }
                    '{' => {
                        depth += 1;
                        i += 1;
                    }
                    '}' => {
                        depth -= 1;
                        i += 1;
                    }
                    _ => i += 1,
                }
            }
            let body: String = chars[body_start..i - 1].iter().collect();
            rules.push(PestRule { name, body, literals });
        } else {
            panic!("grammar/asm.pest: unexpected {c:?} at the top level");
        }
    }
    rules
}

/// A pest string or character literal from just after its opening quote: its value and the
/// index just after its closing quote.
fn pest_string(chars: &[char], mut i: usize, quote: char) -> (String, usize) {
    let mut out = String::new();
    loop {
        let c = *chars.get(i).expect("grammar/asm.pest: a string literal is not closed");
        i += 1;
        if c == quote {
            return (out, i);
        }
        if c != '\\' {
            out.push(c);
            continue;
        }
        let escaped = *chars.get(i).expect("grammar/asm.pest: a string literal is not closed");
        i += 1;
        match escaped {
            'n' => out.push('\n'),
            'r' => out.push('\r'),
            't' => out.push('\t'),
            '0' => out.push('\0'),
            'u' => {
                // `\u{feff}`
                let close = (i..chars.len()).find(|&j| chars[j] == '}').expect("an unclosed \\u{...}");
                let hex: String = chars[i + 1..close].iter().collect();
                out.push(char::from_u32(u32::from_str_radix(&hex, 16).expect("a hex escape")).expect("a char"));
                i = close + 1;
            }
            other => out.push(other),
        }
    }
}

/// A literal that reads as a word: a letter, then letters, digits and `_` (so not `_` or `e1`).
fn is_word(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic()) && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The word literals of a rule, without repeats.
fn words(rule: &PestRule) -> BTreeSet<String> {
    rule.literals.iter().filter(|l| is_word(l)).cloned().collect()
}

/// Rules whose word literals are not keywords, units or booleans: the exponent's `e` of a
/// number, the letters of the string escapes `\n` and `\t`.
const LEXICAL_RULES: &[&str] = &["number", "string_inner"];

struct PestWords {
    /// Each keyword rule (its words end with `!ident_char`) and its words.
    keyword_rules: BTreeMap<String, BTreeSet<String>>,
    units: BTreeSet<String>,
    booleans: BTreeSet<String>,
    comment_literals: Vec<String>,
}

fn pest_words() -> PestWords {
    let rules = pest_rules(&read("grammar/asm.pest"));
    let rule = |name: &str| {
        rules.iter().find(|r| r.name == name).unwrap_or_else(|| panic!("grammar/asm.pest has no rule `{name}`"))
    };
    let units: BTreeSet<String> = rule("unit").literals.iter().cloned().collect();
    let booleans = words(rule("boolean"));
    let comment_literals = rule("COMMENT").literals.clone();
    let mut keyword_rules = BTreeMap::new();
    for r in &rules {
        let is_word_rule = r.body.contains("!ident_char");
        if is_word_rule && r.name != "unit" && r.name != "boolean" {
            keyword_rules.insert(r.name.clone(), words(r));
        } else if !is_word_rule && !LEXICAL_RULES.contains(&r.name.as_str()) {
            let stray = words(r);
            assert!(
                stray.is_empty(),
                "grammar/asm.pest: rule `{}` has the word literals {stray:?} but is not a keyword rule \
                 (one whose words end with `!ident_char`): highlight them in editors/asm.tmLanguage.json \
                 and classify the rule in tests/editors.rs",
                r.name
            );
        }
    }
    PestWords { keyword_rules, units, booleans, comment_literals }
}

// ---- the TextMate grammar ----------------------------------------------------------

fn tm_grammar() -> Value {
    serde_json::from_str(&read("editors/asm.tmLanguage.json"))
        .unwrap_or_else(|e| panic!("editors/asm.tmLanguage.json is not valid JSON: {e}"))
}

/// One rule of the TextMate grammar: where it is, and each scope it gives with the part of
/// a regex that scope covers.
struct TmRule {
    at: String,
    scoped: Vec<(String, String)>,
}

fn tm_rules(grammar: &Value) -> Vec<TmRule> {
    fn visit(value: &Value, at: &str, out: &mut Vec<TmRule>) {
        match value {
            Value::Object(map) => {
                let regex = |key: &str| map.get(key).and_then(Value::as_str);
                if regex("match").is_some() || regex("begin").is_some() {
                    let mut scoped = Vec::new();
                    if let (Some(name), Some(m)) = (map.get("name").and_then(Value::as_str), regex("match")) {
                        scoped.push((name.to_string(), m.to_string()));
                    }
                    let sources = [
                        ("captures", regex("match").or(regex("begin"))),
                        ("captures", regex("end").filter(|_| regex("begin").is_some())),
                        ("beginCaptures", regex("begin")),
                        ("endCaptures", regex("end")),
                    ];
                    for (key, source) in sources {
                        let (Some(Value::Object(captures)), Some(source)) = (map.get(key), source) else { continue };
                        let groups = regex_groups(source);
                        for (number, capture) in captures {
                            let Some(name) = capture.get("name").and_then(Value::as_str) else { continue };
                            let number: usize = number.parse().unwrap_or_else(|_| panic!("{at}: capture {number:?}"));
                            if let Some(text) = groups.get(&number) {
                                scoped.push((name.to_string(), text.clone()));
                            } else if key == "captures" && regex("begin").is_none() {
                                panic!("{at}: capture {number} names no group of {source:?}");
                            }
                        }
                    }
                    out.push(TmRule { at: at.to_string(), scoped });
                }
                for (key, child) in map {
                    visit(child, &format!("{at}/{key}"), out);
                }
            }
            Value::Array(items) => {
                for (i, child) in items.iter().enumerate() {
                    visit(child, &format!("{at}/{i}"), out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    visit(grammar, "", &mut out);
    out
}

/// The text of each numbered capture group of an Oniguruma regex (0: the whole regex).
fn regex_groups(regex: &str) -> BTreeMap<usize, String> {
    let chars: Vec<char> = regex.chars().collect();
    let mut groups = BTreeMap::from([(0, regex.to_string())]);
    let mut open: Vec<(usize, Option<usize>)> = Vec::new();
    let mut count = 0;
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '\\' => i += 2,
            '[' => i = class_end(&chars, i),
            '(' => {
                let capturing = chars.get(i + 1) != Some(&'?');
                assert!(
                    !(chars.get(i + 1) == Some(&'?')
                        && chars.get(i + 2) == Some(&'<')
                        && chars.get(i + 3).is_some_and(|c| c.is_ascii_alphabetic())),
                    "named groups are not supported here: {regex:?}"
                );
                let number = capturing.then(|| {
                    count += 1;
                    count
                });
                open.push((i + 1, number));
                i += 1;
            }
            ')' => {
                let (start, number) = open.pop().unwrap_or_else(|| panic!("unbalanced `)` in {regex:?}"));
                if let Some(number) = number {
                    groups.insert(number, chars[start..i].iter().collect());
                }
                i += 1;
            }
            _ => i += 1,
        }
    }
    assert!(open.is_empty(), "unbalanced `(` in {regex:?}");
    groups
}

/// The index just after the character class that starts at `start` (a `[`).
fn class_end(chars: &[char], start: usize) -> usize {
    let mut i = start + 1;
    if chars.get(i) == Some(&'^') {
        i += 1;
    }
    if chars.get(i) == Some(&']') {
        i += 1;
    }
    let mut depth = 1;
    while i < chars.len() {
        match chars[i] {
            '\\' => i += 1,
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            _ => {}
        }
        i += 1;
    }
    panic!("unclosed character class in {:?}", chars.iter().collect::<String>())
}

/// The literal words (and `%` signs) of a regex: character classes, escapes such as `\b` and
/// `\s`, and the syntax of groups and lookarounds are not words.
fn regex_words(regex: &str) -> BTreeSet<String> {
    let chars: Vec<char> = regex.chars().collect();
    let mut out = BTreeSet::new();
    let mut word = String::new();
    fn flush(word: &mut String, out: &mut BTreeSet<String>) {
        if !word.is_empty() {
            out.insert(std::mem::take(word));
        }
    }
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
            i += 1;
            continue;
        }
        flush(&mut word, &mut out);
        match c {
            '\\' => {
                if chars.get(i + 1) == Some(&'%') {
                    out.insert("%".to_string());
                }
                i += 2;
            }
            '[' => i = class_end(&chars, i),
            '%' => {
                out.insert("%".to_string());
                i += 1;
            }
            _ => i += 1,
        }
    }
    flush(&mut word, &mut out);
    out
}

/// For each rule of the TextMate grammar, the words of the regex parts it scopes with a
/// scope accepted by `wanted`.
fn scoped_words(rules: &[TmRule], wanted: impl Fn(&str) -> bool) -> Vec<(&str, BTreeSet<String>)> {
    rules
        .iter()
        .map(|rule| {
            let words = rule.scoped.iter().filter(|(scope, _)| wanted(scope)).flat_map(|(_, text)| regex_words(text));
            (rule.at.as_str(), words.collect::<BTreeSet<String>>())
        })
        .filter(|(_, words)| !words.is_empty())
        .collect()
}

fn is_keyword_scope(scope: &str) -> bool {
    scope.starts_with("keyword.") && !scope.starts_with("keyword.other.unit") && !scope.starts_with("keyword.operator")
}

// ---- the tests ---------------------------------------------------------------------

#[test]
fn grammar_is_a_textmate_grammar_for_asm_files() {
    let grammar = tm_grammar();
    assert_eq!(grammar["scopeName"], "source.asm");
    let file_types = grammar["fileTypes"].as_array().expect("fileTypes is a list");
    assert!(file_types.iter().any(|t| t == "asm"), "fileTypes has no \"asm\": {file_types:?}");
    assert!(grammar["patterns"].as_array().is_some_and(|p| !p.is_empty()), "the grammar has no top-level patterns");

    // Every `#name` include names an entry of the repository, and every regex has balanced
    // groups and classes (regex_groups and class_end panic otherwise).
    let repository = grammar["repository"].as_object().expect("a repository");
    fn includes(value: &Value, out: &mut Vec<String>) {
        match value {
            Value::Object(map) => {
                if let Some(Value::String(include)) = map.get("include") {
                    out.push(include.clone());
                }
                for key in ["match", "begin", "end"] {
                    if let Some(Value::String(regex)) = map.get(key) {
                        assert!(!regex.is_empty(), "an empty {key} regex");
                        regex_groups(regex);
                    }
                }
                map.values().for_each(|v| includes(v, out));
            }
            Value::Array(items) => items.iter().for_each(|v| includes(v, out)),
            _ => {}
        }
    }
    let mut found = Vec::new();
    includes(&grammar, &mut found);
    assert!(!found.is_empty());
    for include in found {
        match include.strip_prefix('#') {
            Some(name) => assert!(repository.contains_key(name), "`include: {include}` names no repository entry"),
            None => assert!(include == "$self" || include == "$base", "an include of another grammar: {include}"),
        }
    }
}

#[test]
fn every_keyword_of_the_pest_grammar_is_highlighted() {
    let pest = pest_words();
    // The reading of the pest grammar found its keywords at all.
    let all: BTreeSet<&String> = pest.keyword_rules.values().flatten().collect();
    for expected in ["part", "assembly", "plan", "use", "const", "ldraw", "at", "before", "in", "as"] {
        assert!(all.iter().any(|k| *k == expected), "no keyword `{expected}` read from grammar/asm.pest: {all:?}");
    }

    let grammar = tm_grammar();
    let rules = tm_rules(&grammar);
    let keyword_words = scoped_words(&rules, is_keyword_scope);
    // Each keyword rule's words are highlighted together, by one pattern: the item kinds by
    // the declaration pattern, the reserved words by one pattern, and so on.
    for (rule, words) in &pest.keyword_rules {
        let best = keyword_words
            .iter()
            .filter(|(_, found)| !words.is_disjoint(found))
            .max_by_key(|(_, found)| words.intersection(found).count());
        let missing: Vec<&String> = match best {
            Some((_, found)) => words.difference(found).collect(),
            None => words.iter().collect(),
        };
        assert!(
            missing.is_empty(),
            "editors/asm.tmLanguage.json: no pattern highlights all the keywords of the pest rule `{rule}` \
             with a keyword.* scope; missing {missing:?} (closest: {:?})",
            best.map(|(at, _)| at)
        );
    }

    // The name after an item keyword is highlighted as a definition.
    let item_kinds = &pest.keyword_rules["decl_kw"];
    let definition = rules.iter().find(|rule| {
        let keywords: BTreeSet<String> = rule
            .scoped
            .iter()
            .filter(|(scope, _)| is_keyword_scope(scope))
            .flat_map(|(_, text)| regex_words(text))
            .collect();
        item_kinds.is_subset(&keywords) && rule.scoped.iter().any(|(scope, _)| scope.starts_with("entity.name."))
    });
    assert!(
        definition.is_some(),
        "no pattern highlights an item keyword together with the item's name as entity.name.*"
    );
}

#[test]
fn every_unit_is_highlighted_after_a_number() {
    let pest = pest_words();
    let mut units: BTreeSet<String> = Unit::ALL.iter().map(|u| u.symbol().to_string()).collect();
    assert!(units.contains("mm") && units.contains("%"), "Unit::ALL: {units:?}");
    units.extend(pest.units.iter().cloned());

    let grammar = tm_grammar();
    let rules = tm_rules(&grammar);
    let unit_patterns: Vec<&TmRule> =
        rules.iter().filter(|r| r.scoped.iter().any(|(scope, _)| scope.starts_with("keyword.other.unit"))).collect();
    assert!(!unit_patterns.is_empty(), "no pattern has a keyword.other.unit scope");
    for rule in unit_patterns {
        let found: BTreeSet<String> = rule
            .scoped
            .iter()
            .filter(|(scope, _)| scope.starts_with("keyword.other.unit"))
            .flat_map(|(_, text)| regex_words(text))
            .collect();
        let missing: Vec<&String> = units.difference(&found).collect();
        assert!(missing.is_empty(), "{}: the unit pattern lacks the units {missing:?}", rule.at);
        assert!(
            rule.scoped.iter().any(|(scope, _)| scope.starts_with("constant.numeric")),
            "{}: units are highlighted only after a number, in the number's pattern",
            rule.at
        );
    }
}

#[test]
fn booleans_and_comments_are_highlighted_as_the_pest_grammar_defines_them() {
    let pest = pest_words();
    let grammar = tm_grammar();
    let rules = tm_rules(&grammar);

    assert!(!pest.booleans.is_empty());
    let constants = scoped_words(&rules, |scope| scope.starts_with("constant.language"));
    assert!(
        constants.iter().any(|(_, found)| pest.booleans.is_subset(found)),
        "no constant.language pattern highlights {:?}",
        pest.booleans
    );

    // Line comments start as the grammar's COMMENT rule does; block comments are highlighted
    // only if the grammar has them.
    let opener = pest.comment_literals.first().expect("COMMENT starts with a literal");
    assert_eq!(opener, "//");
    let line_comment = rules.iter().any(|rule| {
        rule.scoped.iter().any(|(scope, regex)| {
            scope.starts_with("comment.line") && regex.trim_start_matches('(').starts_with(opener.as_str())
        })
    });
    assert!(line_comment, "no comment.line pattern starting with {opener:?}");
    let block_comments = pest.comment_literals.iter().any(|l| l.contains("/*"));
    let text = read("editors/asm.tmLanguage.json");
    assert_eq!(
        text.contains("comment.block"),
        block_comments,
        "comment.block patterns must match the grammar: it has block comments: {block_comments}"
    );
}

#[test]
fn regex_reading_helpers() {
    assert_eq!(
        regex_words(r"(?<![A-Za-z0-9_])(?:(at|level)|(in))(?![A-Za-z0-9_])\b%"),
        ["%", "at", "in", "level"].iter().map(|s| s.to_string()).collect()
    );
    let groups = regex_groups(r"(a(?:b|c))[(]\((d)");
    assert_eq!(groups[&1], "a(?:b|c)");
    assert_eq!(groups[&2], "d");
    assert_eq!(groups.len(), 3);
}
