//! Stage 1: text to syntax tree.

pub mod ast;
mod parse;

pub use parse::parse;

/// Words that cannot name an item or an instance (keywords, and the words that start
/// a declaration).
pub fn is_reserved(word: &str) -> bool {
    const RESERVED: &[&str] = &[
        "at", "level", "rot", "before", "in", "as", "use", "const", "true", "false", "part", "tool", "grasp", "robot",
        "cell", "assembly", "plan", "ldraw",
    ];
    RESERVED.contains(&word)
}
