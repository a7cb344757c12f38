//! `asmc lsp`: the language server, a thin layer over [`crate::driver`] speaking the
//! Language Server Protocol over stdio (`lsp-server`, as rust-analyzer does).
//!
//! After every change the front end (parse, resolve, check) runs on the new text and its
//! diagnostics go out at once. Then geometry, graph and sequencing run on a background
//! thread; a newer edit cancels that pass (through [`Cancel`], which the sequencer looks
//! at in its loops), and a pass's diagnostics are published only if the text has not
//! changed since. Saving runs the whole compile, motion included, the same way. Every
//! pass reads the open buffers (saved or not) through an overlay [`World`].

mod convert;
mod features;

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use crossbeam_channel::{Receiver, Sender, select};
use lsp_server::{Connection, Message, Notification, Request, RequestId, Response};
use lsp_types as lsp;
use lsp_types::notification::Notification as _;
use lsp_types::request::Request as _;

use crate::cancel::Cancel;
use crate::driver::{self, Checked};
use crate::source::{LdrawBody, World};

pub use convert::{offset_of, path_to_uri, position_of, uri_to_path};

/// The world the server runs in: the command line's (library folders, package paths,
/// cache), shared with the background passes.
pub type SharedWorld = &'static (dyn World + Send + Sync);

/// Serves one client over stdin and stdout until it says `exit`.
pub fn serve_stdio(world: SharedWorld) -> Result<(), String> {
    let (connection, threads) = Connection::stdio();
    serve(&connection, world)?;
    drop(connection);
    // The session is over: an editor that quits as it ends one closes its pipes, or sends
    // a last message after `exit`, and the reader or writer thread stops on that. Nothing
    // is lost then.
    let _ = threads.join();
    Ok(())
}

/// Serves one client over `connection` (stdio, or in memory for tests).
pub fn serve(connection: &Connection, world: SharedWorld) -> Result<(), String> {
    let capabilities = lsp::ServerCapabilities {
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(lsp::TextDocumentSyncOptions {
            open_close: Some(true),
            change: Some(lsp::TextDocumentSyncKind::INCREMENTAL),
            save: Some(lsp::TextDocumentSyncSaveOptions::SaveOptions(lsp::SaveOptions { include_text: Some(false) })),
            ..lsp::TextDocumentSyncOptions::default()
        })),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec![":".into(), " ".into()]),
            ..lsp::CompletionOptions::default()
        }),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        code_action_provider: Some(lsp::CodeActionProviderCapability::Simple(true)),
        ..lsp::ServerCapabilities::default()
    };
    let capabilities = serde_json::to_value(capabilities).map_err(|e| e.to_string())?;
    connection.initialize(capabilities).map_err(|e| format!("initialize: {e}"))?;
    let (results, finished) = crossbeam_channel::unbounded();
    let mut server = Server { connection, world, documents: HashMap::new(), results };
    server.run(&finished)
}

/// An open file.
struct Document {
    path: PathBuf,
    text: String,
    version: i32,
    /// The last diagnostics published for the file itself, for hover.
    diagnostics: Vec<lsp::Diagnostic>,
    /// Every file the document's diagnostics were last published to (itself, files it
    /// imports), so that those that became clean are cleared.
    published: HashSet<String>,
    /// The running background pass, cancelled by the next change.
    pass: Option<Cancel>,
    /// Counts the passes started: a pass's result is published only if no newer one
    /// started since (the text, or a buffer it reads, changed).
    passes: u64,
    /// The front end's last view of it, which requests are answered from; the files
    /// it read (itself and its imports) say which changes re-check it.
    checked: Option<Checked>,
}

/// What a background pass found.
struct PassResult {
    uri: lsp::Uri,
    version: i32,
    /// [`Document::passes`] when it started.
    pass: u64,
    kind: PassKind,
    /// `None`: cancelled.
    diagnostics: Option<BTreeMap<PathBuf, Vec<lsp::Diagnostic>>>,
    took: std::time::Duration,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum PassKind {
    /// Geometry, graph and sequencing.
    Plan,
    /// The whole compile, motion included (on save).
    Motion,
}

impl PassKind {
    fn describe(self) -> &'static str {
        match self {
            PassKind::Plan => "geometry and sequencing",
            PassKind::Motion => "the compile with motion",
        }
    }
}

struct Server<'c> {
    connection: &'c Connection,
    world: SharedWorld,
    /// By URI, as text: `lsp::Uri` caches its parts in cells, so it is no key.
    documents: HashMap<String, Document>,
    results: Sender<PassResult>,
}

/// A URI kept as text, back as a URI (it was one).
fn parse_uri(text: &str) -> lsp::Uri {
    use std::str::FromStr;
    lsp::Uri::from_str(text).unwrap_or_else(|_| path_to_uri(Path::new("/")))
}

/// The open buffers over the server's world: a pass sees unsaved text.
struct Overlay {
    world: SharedWorld,
    buffers: Arc<HashMap<PathBuf, String>>,
}

impl World for Overlay {
    fn read(&self, path: &Path) -> std::io::Result<String> {
        match self.buffers.get(path) {
            Some(text) => Ok(text.clone()),
            None => self.world.read(path),
        }
    }
    fn read_bytes(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        match self.buffers.get(path) {
            Some(text) => Ok(text.clone().into_bytes()),
            None => self.world.read_bytes(path),
        }
    }
    fn ldraw_library(&self) -> Option<PathBuf> {
        self.world.ldraw_library()
    }
    fn ldraw_shadow(&self) -> Option<PathBuf> {
        self.world.ldraw_shadow()
    }
    fn ldraw_body(&self) -> LdrawBody {
        self.world.ldraw_body()
    }
    fn package_paths(&self) -> &[PathBuf] {
        self.world.package_paths()
    }
    fn cache_get(&self, key: &str) -> Option<Vec<u8>> {
        self.world.cache_get(key)
    }
    fn cache_put(&self, key: &str, bytes: &[u8]) {
        self.world.cache_put(key, bytes)
    }
}

impl Server<'_> {
    fn run(&mut self, finished: &Receiver<PassResult>) -> Result<(), String> {
        loop {
            select! {
                recv(self.connection.receiver) -> message => {
                    let Ok(message) = message else { return Ok(()) };
                    match message {
                        Message::Request(request) => {
                            // After `shutdown`, the client may quit before it sends `exit`
                            // (an editor closing): the end of the session either way.
                            if self.connection.handle_shutdown(&request).unwrap_or(true) {
                                self.cancel_all();
                                return Ok(());
                            }
                            self.request(request);
                        }
                        Message::Notification(notification) => self.notification(notification),
                        Message::Response(_) => {}
                    }
                }
                recv(finished) -> result => {
                    if let Ok(result) = result {
                        self.pass_finished(result);
                    }
                }
            }
        }
    }

    fn cancel_all(&mut self) {
        for document in self.documents.values_mut() {
            if let Some(pass) = document.pass.take() {
                pass.cancel();
            }
        }
    }

    fn send(&self, message: Message) {
        // The client has gone when this fails: the loop ends at the next receive.
        let _ = self.connection.sender.send(message);
    }

    fn log(&self, text: String) {
        let params = lsp::LogMessageParams { typ: lsp::MessageType::LOG, message: text };
        self.send(Message::Notification(Notification::new(lsp::notification::LogMessage::METHOD.to_string(), params)));
    }

    fn notification(&mut self, notification: Notification) {
        use lsp::notification::{
            DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument,
        };
        match notification.method.as_str() {
            DidOpenTextDocument::METHOD => {
                let Ok(params) = serde_json::from_value::<lsp::DidOpenTextDocumentParams>(notification.params) else {
                    return;
                };
                let document = params.text_document;
                let Some(path) = uri_to_path(&document.uri) else {
                    self.log(format!("{}: not a file: URI, not checked", document.uri.as_str()));
                    return;
                };
                self.documents.insert(
                    document.uri.as_str().to_string(),
                    Document {
                        path,
                        text: document.text,
                        version: document.version,
                        diagnostics: Vec::new(),
                        published: HashSet::new(),
                        pass: None,
                        passes: 0,
                        checked: None,
                    },
                );
                self.changed(&document.uri);
            }
            DidChangeTextDocument::METHOD => {
                let Ok(params) = serde_json::from_value::<lsp::DidChangeTextDocumentParams>(notification.params) else {
                    return;
                };
                let uri = params.text_document.uri;
                let Some(document) = self.documents.get_mut(uri.as_str()) else { return };
                for change in params.content_changes {
                    match change.range {
                        Some(range) => {
                            let start = offset_of(&document.text, range.start);
                            let end = offset_of(&document.text, range.end).max(start);
                            document.text.replace_range(start..end, &change.text);
                        }
                        None => document.text = change.text,
                    }
                }
                document.version = params.text_document.version;
                self.changed(&uri);
            }
            DidSaveTextDocument::METHOD => {
                let Ok(params) = serde_json::from_value::<lsp::DidSaveTextDocumentParams>(notification.params) else {
                    return;
                };
                self.start_pass(&params.text_document.uri, PassKind::Motion);
            }
            DidCloseTextDocument::METHOD => {
                let Ok(params) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(notification.params) else {
                    return;
                };
                if let Some(mut document) = self.documents.remove(params.text_document.uri.as_str()) {
                    if let Some(pass) = document.pass.take() {
                        pass.cancel();
                    }
                    for uri in document.published {
                        self.publish(parse_uri(&uri), Vec::new(), None);
                    }
                }
            }
            _ => {}
        }
    }

    /// The buffers every pass reads.
    fn buffers(&self) -> Arc<HashMap<PathBuf, String>> {
        Arc::new(self.documents.values().map(|d| (d.path.clone(), d.text.clone())).collect())
    }

    fn overlay(&self) -> Overlay {
        Overlay { world: self.world, buffers: self.buffers() }
    }

    /// The document's text changed: its front end's diagnostics now, the rest in the
    /// background; and the same for the open documents that import it.
    fn changed(&mut self, uri: &lsp::Uri) {
        let Some(path) = self.documents.get(uri.as_str()).map(|d| d.path.clone()) else { return };
        self.check(uri);
        let importers: Vec<lsp::Uri> = self
            .documents
            .iter()
            .filter(|(key, d)| {
                key.as_str() != uri.as_str()
                    && d.checked.as_ref().is_some_and(|c| c.program.sources.paths().any(|p| p == path))
            })
            .map(|(key, _)| parse_uri(key))
            .collect();
        for importer in importers {
            self.check(&importer);
        }
    }

    fn check(&mut self, uri: &lsp::Uri) {
        let Some(document) = self.documents.get(uri.as_str()) else { return };
        let checked = driver::check_text(&self.overlay(), &document.path, document.text.clone());
        let by_file = convert::diagnostics_by_file(&checked.diagnostics, &checked.program.sources);
        let version = document.version;
        if let Some(document) = self.documents.get_mut(uri.as_str()) {
            document.checked = Some(checked);
        }
        self.publish_all(uri, by_file, version);
        self.start_pass(uri, PassKind::Plan);
    }

    /// Starts a background pass on the document's current text, cancelling the one
    /// running.
    fn start_pass(&mut self, uri: &lsp::Uri, kind: PassKind) {
        let overlay = self.overlay();
        let Some(document) = self.documents.get_mut(uri.as_str()) else { return };
        if let Some(running) = document.pass.take() {
            running.cancel();
        }
        let cancel = Cancel::new();
        document.pass = Some(cancel.clone());
        document.passes += 1;
        let pass = document.passes;
        let (path, text, version) = (document.path.clone(), document.text.clone(), document.version);
        let results = self.results.clone();
        let uri = uri.clone();
        std::thread::spawn(move || {
            let started = Instant::now();
            let checked: Checked = match kind {
                PassKind::Plan => driver::check_through_plan(&overlay, &path, text, &cancel),
                PassKind::Motion => {
                    let options = driver::CompileOptions {
                        until: driver::Until::Motion,
                        cancel: cancel.clone(),
                        ..driver::CompileOptions::default()
                    };
                    driver::compile(&overlay, &path, text, &options, &|_| {}).checked
                }
            };
            let diagnostics = (!cancel.is_cancelled())
                .then(|| convert::diagnostics_by_file(&checked.diagnostics, &checked.program.sources));
            let _ = results.send(PassResult { uri, version, pass, kind, diagnostics, took: started.elapsed() });
        });
    }

    fn pass_finished(&mut self, result: PassResult) {
        let current = self.documents.get(result.uri.as_str()).map(|d| d.passes);
        let took = result.took.as_secs_f64() * 1e3;
        let outcome = match &result.diagnostics {
            None => format!("cancelled after {took:.0} ms"),
            Some(_) if current == Some(result.pass) => format!("finished in {took:.0} ms"),
            Some(_) => format!("finished in {took:.0} ms on older text, not published"),
        };
        let (name, kind) = (result.uri.as_str(), result.kind.describe());
        self.log(format!("{name} version {}: {kind} {outcome}", result.version));
        if let Some(by_file) = result.diagnostics
            && current == Some(result.pass)
        {
            self.publish_all(&result.uri, by_file, result.version);
        }
    }

    /// Publishes a document's diagnostics to every file they are in, and clears the
    /// files that had some from it before and have none now.
    fn publish_all(&mut self, uri: &lsp::Uri, by_file: BTreeMap<PathBuf, Vec<lsp::Diagnostic>>, version: i32) {
        let Some(document) = self.documents.get(uri.as_str()) else { return };
        let mut published = HashSet::new();
        let mut own = Vec::new();
        let mut sends = Vec::new();
        for (path, diagnostics) in by_file {
            let target = if path == document.path { uri.clone() } else { path_to_uri(&path) };
            if target == *uri {
                own = diagnostics.clone();
            }
            published.insert(target.as_str().to_string());
            sends.push((target, diagnostics));
        }
        let stale: Vec<lsp::Uri> = document.published.difference(&published).map(|u| parse_uri(u)).collect();
        if !published.contains(uri.as_str()) {
            // The document itself is always published: clean is news too.
            sends.push((uri.clone(), Vec::new()));
        }
        for target in stale {
            if target != *uri {
                sends.push((target, Vec::new()));
            }
        }
        for (target, diagnostics) in sends {
            let version = (target == *uri).then_some(version);
            self.publish(target, diagnostics, version);
        }
        if let Some(document) = self.documents.get_mut(uri.as_str()) {
            document.published = published;
            document.diagnostics = own;
        }
    }

    fn publish(&self, uri: lsp::Uri, diagnostics: Vec<lsp::Diagnostic>, version: Option<i32>) {
        let params = lsp::PublishDiagnosticsParams { uri, diagnostics, version };
        self.send(Message::Notification(Notification::new(
            lsp::notification::PublishDiagnostics::METHOD.to_string(),
            params,
        )));
    }

    fn respond(&self, id: RequestId, result: impl serde::Serialize) {
        self.send(Message::Response(Response::new_ok(id, result)));
    }

    /// The front end's view of an open document, for a request about it.
    fn checked(&self, uri: &lsp::Uri) -> Option<(&Checked, &Document)> {
        let document = self.documents.get(uri.as_str())?;
        Some((document.checked.as_ref()?, document))
    }

    fn request(&mut self, request: Request) {
        use lsp::request::{
            CodeActionRequest, Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest,
        };
        let Request { id, method, params } = request;
        macro_rules! params {
            ($t:ty) => {
                match serde_json::from_value::<$t>(params) {
                    Ok(p) => p,
                    Err(e) => {
                        let code = lsp_server::ErrorCode::InvalidParams as i32;
                        self.send(Message::Response(Response::new_err(id, code, e.to_string())));
                        return;
                    }
                }
            };
        }
        match method.as_str() {
            DocumentSymbolRequest::METHOD => {
                let p = params!(lsp::DocumentSymbolParams);
                let symbols = self.checked(&p.text_document.uri).map(|(c, _)| features::symbols(c));
                self.respond(id, symbols.map(lsp::DocumentSymbolResponse::Nested));
            }
            GotoDefinition::METHOD => {
                let p = params!(lsp::GotoDefinitionParams);
                let at = p.text_document_position_params;
                let found = self
                    .checked(&at.text_document.uri)
                    .and_then(|(c, d)| features::definition(c, &d.text, at.position));
                self.respond(id, found.map(lsp::GotoDefinitionResponse::Scalar));
            }
            HoverRequest::METHOD => {
                let p = params!(lsp::HoverParams);
                let at = p.text_document_position_params;
                let hover = self
                    .checked(&at.text_document.uri)
                    .and_then(|(c, d)| features::hover(c, &d.text, at.position, &d.diagnostics));
                self.respond(id, hover);
            }
            Completion::METHOD => {
                let p = params!(lsp::CompletionParams);
                let at = p.text_document_position;
                let items = self
                    .checked(&at.text_document.uri)
                    .map(|(c, d)| features::completion(c, &d.text, at.position))
                    .unwrap_or_default();
                self.respond(id, lsp::CompletionResponse::Array(items));
            }
            Formatting::METHOD => {
                let p = params!(lsp::DocumentFormattingParams);
                let edits =
                    self.documents.get(p.text_document.uri.as_str()).and_then(|d| features::formatting(&d.text));
                self.respond(id, edits);
            }
            CodeActionRequest::METHOD => {
                let p = params!(lsp::CodeActionParams);
                self.respond(id, features::code_actions(&p.text_document.uri, &p.context.diagnostics));
            }
            _ => {
                let code = lsp_server::ErrorCode::MethodNotFound as i32;
                self.send(Message::Response(Response::new_err(id, code, format!("{method} is not supported"))));
            }
        }
    }
}
