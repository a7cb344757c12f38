//! Stage 1: text to syntax tree.

pub mod ast;
mod parse;

pub use parse::parse;
