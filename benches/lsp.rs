//! The language server's latency on a 1,000-part file, through the protocol (an
//! in-memory connection, JSON both ways): from a change sent until the front end's
//! diagnostics arrive, and until the background pass's (geometry, graph, sequencing).

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use lsp_server::{Connection, Message, Notification, Request, RequestId};
use serde_json::json;

use asmc::source::FsWorld;

static WORLD: FsWorld = FsWorld;

/// A server on its own thread and the client's end of the connection.
struct Session {
    client: Connection,
    version: i64,
    uri: String,
}

impl Session {
    fn start(text: &str) -> Session {
        let (server, client) = Connection::memory();
        std::thread::spawn(move || asmc::lsp::serve(&server, &WORLD));
        let init = Request::new(RequestId::from(1), "initialize".into(), json!({ "capabilities": {} }));
        client.sender.send(Message::Request(init)).expect("send");
        loop {
            if let Ok(Message::Response(_)) = client.receiver.recv() {
                break;
            }
        }
        client.sender.send(Message::Notification(Notification::new("initialized".into(), json!({})))).expect("send");
        let uri = format!("file://{}/bench-stack.asm", std::env::temp_dir().display());
        let open = json!({ "textDocument": { "uri": uri, "languageId": "asmc", "version": 1, "text": text } });
        client
            .sender
            .send(Message::Notification(Notification::new("textDocument/didOpen".into(), open)))
            .expect("send");
        let mut session = Session { client, version: 1, uri };
        session.wait(|m| Session::pass_done(m, 1));
        // The pass's diagnostics follow its log line: none, so the whole pipeline ran.
        let mut published = None;
        session.wait(|m| {
            let done = m.method == "textDocument/publishDiagnostics";
            if done {
                published = Some(m.params["diagnostics"].clone());
            }
            done
        });
        assert_eq!(published, Some(json!([])), "the stack sequences without a diagnostic");
        session
    }

    fn pass_done(m: &Notification, version: i64) -> bool {
        m.method == "window/logMessage"
            && m.params["message"]
                .as_str()
                .is_some_and(|t| t.contains(&format!("version {version}: geometry and sequencing finished")))
    }

    fn wait(&mut self, mut done: impl FnMut(&Notification) -> bool) {
        loop {
            match self.client.receiver.recv_timeout(Duration::from_secs(120)) {
                Ok(Message::Notification(n)) if done(&n) => return,
                Ok(_) => {}
                Err(e) => panic!("the server went quiet: {e}"),
            }
        }
    }

    /// Sends the whole text as a change; returns the time to the front end's diagnostics
    /// and to the background pass's.
    fn change(&mut self, text: &str) -> (Duration, Duration) {
        self.version += 1;
        let version = self.version;
        let params = json!({
            "textDocument": { "uri": self.uri, "version": version },
            "contentChanges": [{ "text": text }],
        });
        let sent = Instant::now();
        let change = Notification::new("textDocument/didChange".into(), params);
        self.client.sender.send(Message::Notification(change)).expect("send");
        self.wait(|m| m.method == "textDocument/publishDiagnostics" && m.params["version"] == version);
        let front = sent.elapsed();
        self.wait(|m| Session::pass_done(m, version));
        (front, sent.elapsed())
    }
}

fn lsp(c: &mut Criterion) {
    let text = asmc::generate::reachable_brick_stack(1_000);
    let mut session = Session::start(&text);
    let mut group = c.benchmark_group("lsp (1,000 parts)");
    group.sample_size(10);
    group.bench_function("front-end diagnostics after a change", |b| {
        b.iter_custom(|n| (0..n).map(|_| session.change(&text).0).sum())
    });
    group.bench_function("geometry and sequencing diagnostics after a change", |b| {
        b.iter_custom(|n| (0..n).map(|_| session.change(&text).1).sum())
    });
    group.finish();
}

criterion_group!(benches, lsp);
criterion_main!(benches);
