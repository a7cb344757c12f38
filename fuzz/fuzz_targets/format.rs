//! The formatter on arbitrary bytes: a file that parses formats to text with the same
//! syntax tree and comments, which formats to itself. Run with
//! `cargo +nightly fuzz run format`; `tests/properties.rs` runs the same body on random
//! inputs and on damaged copies of the examples and the standard library.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| asmc::fuzzing::format(data));
