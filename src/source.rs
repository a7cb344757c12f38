//! Source files and the one door through which the compiler reads anything.
//!
//! The library never touches the file system directly: the CLI, the tests and (later)
//! the language server each hand it a [`World`]. Files that were read are kept in a
//! [`SourceMap`] so diagnostics can point into them.

#![deny(missing_docs)]

use std::io::{self, Read};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::stdlib;

/// Index of a file in a [`SourceMap`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// A half-open byte range in one source file.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file the bytes are in.
    pub file: FileId,
    /// Offset of the first byte.
    pub start: u32,
    /// Offset one past the last byte.
    pub end: u32,
}

impl Span {
    /// The bytes `start..end` of `file`.
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        Span { file, start: start as u32, end: end as u32 }
    }

    /// The smallest span covering both (which must be in the same file).
    pub fn to(self, other: Span) -> Span {
        Span { file: self.file, start: self.start.min(other.start), end: self.end.max(other.end) }
    }

    /// The byte range, for slicing the file's text.
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// Reads files for the compiler. Paths starting with [`stdlib::ROOT`] are the embedded
/// standard library; implementors should delegate those to [`stdlib::read`].
pub trait World {
    /// The text of the file at `path`: a source, a URDF, an LDraw model.
    fn read(&self, path: &Path) -> io::Result<String>;

    /// Binary files (meshes).
    fn read_bytes(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.read(path).map(String::into_bytes)
    }

    /// The LDraw parts library (the folder holding `parts/` and `p/`), if any: by
    /// default the `LDRAWDIR` environment variable.
    fn ldraw_library(&self) -> Option<PathBuf> {
        std::env::var_os("LDRAWDIR").filter(|v| !v.is_empty()).map(PathBuf::from)
    }

    /// The LDCad shadow library (the folder holding its `parts/` and `p/`, with the
    /// `!LDCAD SNAP_*` connector lines of library parts), if any: by default the
    /// `LDRAW_SHADOW` environment variable. Read like the parts library, never outside it.
    fn ldraw_shadow(&self) -> Option<PathBuf> {
        std::env::var_os("LDRAW_SHADOW").filter(|v| !v.is_empty()).map(PathBuf::from)
    }

    /// The collision body LDraw library parts get.
    fn ldraw_body(&self) -> LdrawBody {
        LdrawBody::default()
    }

    /// Folders searched first for `package://NAME/...` URIs in URDF files (before
    /// `ROS_PACKAGE_PATH` and the URDF's ancestors).
    fn package_paths(&self) -> &[PathBuf] {
        &[]
    }

    /// What an earlier run stored under `key` (a file name made of letters, digits and
    /// `-`), if anything: results that are slow to compute and depend only on what the
    /// key hashes, such as a robot's allowed-collision matrix. By default there is no cache.
    fn cache_get(&self, _key: &str) -> Option<Vec<u8>> {
        None
    }

    /// Stores `bytes` under `key` for later runs; failures are ignored (the result is
    /// computed again next time).
    fn cache_put(&self, _key: &str, _bytes: &[u8]) {}
}

/// The largest text file (a source, a URDF) and binary file (a mesh) [`FsWorld`] reads,
/// and the largest cache entry.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;
/// The largest binary file (a mesh) [`FsWorld`] reads: 512 MiB.
pub const MAX_BINARY_BYTES: u64 = 512 << 20;
/// The largest cache entry [`FsWorld`] reads back: 64 MiB.
pub const MAX_CACHE_BYTES: u64 = 64 << 20;

/// Reads a regular file of at most `limit` bytes. Anything else (a FIFO, a device such as
/// `/dev/zero`, a folder) is refused before it is opened, so a path in a downloaded file
/// can neither hang asmc nor make it read without end.
pub fn read_regular(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(io::ErrorKind::InvalidInput, "not a regular file"));
    }
    read_at_most(std::fs::File::open(path)?, limit)
}

/// Reads at most `limit` bytes from any reader; more is an error, not a truncation.
pub fn read_at_most(reader: impl io::Read, limit: u64) -> io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("larger than {} MiB, the most asmc reads of such a file", limit >> 20),
        ));
    }
    Ok(bytes)
}

/// The folder [`FsWorld`] caches in: `ASMC_CACHE_DIR` (empty: no cache), else
/// `XDG_CACHE_HOME/asmc`, else `HOME/.cache/asmc`.
pub fn cache_dir() -> Option<PathBuf> {
    let var = |name: &str| std::env::var_os(name).map(PathBuf::from);
    match var("ASMC_CACHE_DIR") {
        Some(dir) if dir.as_os_str().is_empty() => None,
        Some(dir) => Some(dir),
        None => var("XDG_CACHE_HOME")
            .filter(|d| d.is_absolute())
            .map(|d| d.join("asmc"))
            .or_else(|| var("HOME").filter(|d| d.is_absolute()).map(|d| d.join(".cache").join("asmc"))),
    }
}

/// The collision body of an LDraw library part, made from its geometry without its male
/// top studs.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum LdrawBody {
    /// Its bounding box.
    Box,
    /// Its convex hull.
    Hull,
    /// A few boxes that follow its notches, arms and arches (voxelised, merged).
    #[default]
    Solid,
}

/// Another world with the command line's settings (`--ldraw-library`, `--ldraw-shadow`,
/// `--ldraw-shape`, `--package-path`).
pub struct Configured<W: World> {
    /// The world that reads the files, and whose library and cache are used unless
    /// overridden here.
    pub inner: W,
    /// `None`: the inner world's library.
    pub library: Option<PathBuf>,
    /// `None`: the inner world's shadow library.
    pub shadow: Option<PathBuf>,
    /// `--ldraw-shape`: the collision body LDraw library parts get.
    pub body: LdrawBody,
    /// `--package-path`: folders searched first for `package://NAME/...` URIs.
    pub package_paths: Vec<PathBuf>,
    /// `--no-cache`: compute everything afresh and store nothing.
    pub no_cache: bool,
}

impl<W: World> Configured<W> {
    /// `inner` with no option given: its library, bounding boxes, no package paths, and
    /// the cache in use.
    pub fn new(inner: W) -> Configured<W> {
        Configured {
            inner,
            library: None,
            shadow: None,
            body: LdrawBody::default(),
            package_paths: Vec::new(),
            no_cache: false,
        }
    }
}

impl<W: World> World for Configured<W> {
    fn read(&self, path: &Path) -> io::Result<String> {
        self.inner.read(path)
    }
    fn read_bytes(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.inner.read_bytes(path)
    }
    fn ldraw_library(&self) -> Option<PathBuf> {
        self.library.clone().or_else(|| self.inner.ldraw_library())
    }
    fn ldraw_shadow(&self) -> Option<PathBuf> {
        self.shadow.clone().or_else(|| self.inner.ldraw_shadow())
    }
    fn ldraw_body(&self) -> LdrawBody {
        self.body
    }
    fn package_paths(&self) -> &[PathBuf] {
        &self.package_paths
    }
    fn cache_get(&self, key: &str) -> Option<Vec<u8>> {
        if self.no_cache { None } else { self.inner.cache_get(key) }
    }
    fn cache_put(&self, key: &str, bytes: &[u8]) {
        if !self.no_cache {
            self.inner.cache_put(key, bytes);
        }
    }
}

/// The file system, plus the embedded standard library.
#[derive(Default)]
pub struct FsWorld;

impl World for FsWorld {
    fn read(&self, path: &Path) -> io::Result<String> {
        if let Some(text) = stdlib::read(path) {
            return Ok(text.to_string());
        }
        String::from_utf8(read_regular(path, MAX_TEXT_BYTES)?)
            .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "not UTF-8 text"))
    }

    fn read_bytes(&self, path: &Path) -> io::Result<Vec<u8>> {
        if let Some(text) = stdlib::read(path) {
            return Ok(text.as_bytes().to_vec());
        }
        read_regular(path, MAX_BINARY_BYTES)
    }

    fn cache_get(&self, key: &str) -> Option<Vec<u8>> {
        read_regular(&cache_dir()?.join(key), MAX_CACHE_BYTES).ok()
    }

    fn cache_put(&self, key: &str, bytes: &[u8]) {
        let Some(dir) = cache_dir() else { return };
        // Whole or not at all, so a reader never sees half a file; a failure only means
        // the result is computed again next time.
        let _ = std::fs::create_dir_all(&dir).and_then(|()| crate::atomic::replace(&dir.join(key), bytes));
    }
}

/// One loaded file: its display path, text and line table.
pub struct SourceFile {
    /// The path it was read from, as diagnostics show it.
    pub path: PathBuf,
    /// The whole text; empty once forgotten ([`SourceMap::forget_text`]).
    pub text: Arc<str>,
    line_starts: Vec<u32>,
    /// For text made from another file (an LDraw model read as `.asm`): byte ranges of
    /// this text and the spans of the original they stand for, sorted.
    origins: Vec<(std::ops::Range<usize>, Span)>,
}

/// A 0-based line and a 0-based column counted in UTF-16 code units, as LSP wants.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Position {
    /// 0-based line.
    pub line: u32,
    /// 0-based column, in UTF-16 code units.
    pub character: u32,
}

impl SourceFile {
    /// A file of `text`, with its line table; it stands for no other file.
    pub fn new(path: PathBuf, text: impl Into<Arc<str>>) -> SourceFile {
        let text: Arc<str> = text.into();
        let mut line_starts = vec![0];
        line_starts.extend(text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i as u32 + 1));
        SourceFile { path, text, line_starts, origins: Vec::new() }
    }

    /// 0-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&(offset as u32)) {
            Ok(line) => line,
            Err(next) => next - 1,
        }
    }

    /// The byte range of the lines that `start..end` touches, with `context` more lines on
    /// either side.
    pub fn line_range(&self, start: usize, end: usize, context: usize) -> (usize, usize) {
        let first = self.line_of(start.min(self.text.len())).saturating_sub(context);
        let last = self.line_of(end.min(self.text.len())) + context + 1;
        let to = self.line_starts.get(last).map_or(self.text.len(), |&s| s as usize);
        (self.line_starts[first] as usize, to)
    }

    /// The LSP position of a byte offset. An offset past the end counts as the end, one
    /// inside a character as that character's start.
    pub fn position(&self, offset: usize) -> Position {
        let offset = offset.min(self.text.len());
        let line = self.line_of(offset);
        let start = self.line_starts[line] as usize;
        let mut end = offset;
        while !self.text.is_char_boundary(end) {
            end -= 1;
        }
        let character = self.text[start..end].encode_utf16().count() as u32;
        Position { line: line as u32, character }
    }
}

/// Every file the compiler has read in one run.
#[derive(Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// Keeps a file that was read and gives it the next id.
    pub fn add(&mut self, path: PathBuf, text: impl Into<Arc<str>>) -> FileId {
        self.files.push(SourceFile::new(path, text));
        FileId(self.files.len() as u32 - 1)
    }

    /// Adds text made from another file, with the ranges that stand for its spans.
    pub fn add_derived(
        &mut self,
        path: PathBuf,
        text: impl Into<Arc<str>>,
        mut origins: Vec<(std::ops::Range<usize>, Span)>,
    ) -> FileId {
        let id = self.add(path, text);
        origins.sort_by_key(|(r, _)| r.start);
        self.files[id.0 as usize].origins = origins;
        id
    }

    /// The span in the original file that `span` stands for, or `span` itself.
    pub fn original(&self, span: Span) -> Span {
        let origins = &self.get(span.file).origins;
        let start = span.start as usize;
        match origins.partition_point(|(r, _)| r.start <= start) {
            0 => span,
            k if origins[k - 1].0.contains(&start) => origins[k - 1].1,
            _ => span,
        }
    }

    /// The file with this id, which must come from this map.
    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// Forgets what a file says, keeping its place: diagnostics may still point at it, but
    /// none can quote it.
    pub fn forget_text(&mut self, id: FileId) {
        let file = &mut self.files[id.0 as usize];
        *file = SourceFile::new(std::mem::take(&mut file.path), "");
    }

    /// The paths of every file read.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(|f| f.path.as_path())
    }

    /// The file read from `path`, if any (the first, if it was read twice).
    pub fn find(&self, path: &Path) -> Option<FileId> {
        self.files.iter().position(|f| f.path == path).map(|i| FileId(i as u32))
    }

    /// The text `span` covers; empty when it is not within the file's text (a forgotten
    /// file, or a span not on character boundaries).
    pub fn text(&self, span: Span) -> &str {
        let text = &self.get(span.file).text;
        text.get(span.range()).unwrap_or("")
    }

    /// 1-based line number of a span's start, as people count lines.
    pub fn line_number(&self, span: Span) -> usize {
        self.get(span.file).line_of(span.start as usize) + 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units() {
        let file = SourceFile::new("a".into(), "ab\n\u{1F600}x\n");
        assert_eq!(file.position(0), Position { line: 0, character: 0 });
        assert_eq!(file.position(3), Position { line: 1, character: 0 });
        // The emoji is 4 bytes and 2 UTF-16 units.
        assert_eq!(file.position(7), Position { line: 1, character: 2 });
        assert_eq!(file.line_of(8), 1);
    }
}
