//! `asmc view`'s page for generated stacks of 2x2 bricks, by part count: the view document
//! (meshes packed once per shape, items, actions) and the HTML around it.

use std::path::Path;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

use asmc::driver;
use asmc::emit::{plan_doc, view};
use asmc::generate::brick_stack;
use asmc::source::FsWorld;

fn page(c: &mut Criterion) {
    let mut group = c.benchmark_group("view");
    group.sample_size(10);
    for parts in [100, 1_000, 10_000] {
        let mut checked = driver::check_text(&FsWorld, Path::new("stack.asm"), brick_stack(parts));
        assert!(!checked.has_errors());
        let which = checked.model.plan.sequencer.clone();
        let planned = driver::plan(&FsWorld, &mut checked, Some(which)).expect("the stack plans");
        let doc = plan_doc::plan_doc(
            &checked.model,
            &planned.analyzed.geometry,
            &planned.sequence,
            &checked.program.sources,
            "stack.asm",
        );
        let input = view::ViewInput {
            model: &checked.model,
            geometry: &planned.analyzed.geometry,
            sequence: Some(&planned.sequence),
            stopped: false,
            doc: Some(&doc),
            robot: None,
            sources: &checked.program.sources,
            diagnostics: &checked.diagnostics,
            library: None,
            source: "stack.asm".to_string(),
        };
        let bytes = view::page(&input).len();
        eprintln!("view/{parts}: a page of {:.2} MB", bytes as f64 / 1e6);
        group.throughput(Throughput::Elements(parts as u64));
        group.bench_with_input(BenchmarkId::new("page", parts), &parts, |b, _| b.iter(|| view::page(&input)));
    }
    group.finish();
}

criterion_group!(benches, page);
criterion_main!(benches);
