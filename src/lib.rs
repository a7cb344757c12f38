//! asmc: a compiler for a declarative assembly-planning language.
//!
//! The pipeline is `syntax → resolve → check → (geometry → graph → sequence → motion)
//! → emit`; see `docs/ARCHITECTURE.md`. The library does no I/O of its own: it reads
//! through a [`source::World`].

pub mod atomic;
pub mod cancel;
pub mod check;
pub mod diag;
pub mod driver;
pub mod emit;

pub mod format;
#[doc(hidden)]
pub mod fuzzing;
pub mod generate;
pub mod geometry;
pub mod graph;
pub mod ldraw;
pub mod lsp;
pub mod mesh;
pub mod model;
pub mod motion;
pub mod moveit;
pub mod pose;
pub mod resolve;
pub mod robot;
pub mod sequence;
pub mod source;
pub mod stdlib;
pub mod syntax;
pub mod units;
pub mod verify;
