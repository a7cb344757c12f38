//! The LDraw reader, lowering and `.asm` writer on arbitrary bytes: never a panic, a hang
//! or a stack overflow. Run with `cargo +nightly fuzz run ldraw_reader` from the repository root.

#![no_main]

use libfuzzer_sys::fuzz_target;

use asmc::ldraw::{library::Library, lower, read, write};
use asmc::source::FileId;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut diagnostics = Vec::new();
    let files = read::read(FileId(0), "fuzz.mpd", &text, &mut diagnostics);
    let mut library = Library::new(None);
    let lowered = lower::lower(&files, &mut library, &mut diagnostics);
    let written = write::write(&lowered, "fuzz.mpd", &write::Mode::Module);
    for d in &diagnostics {
        assert!(d.primary.span.end as usize <= text.len());
    }
    assert!(asmc::syntax::parse(FileId(1), &written.text).1.is_empty(), "the written .asm parses");
});
