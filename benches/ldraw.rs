//! LDraw models by part count: read + lower + check ("import+check"), and that plus
//! geometry, graph, sequence and verification ("import+sequence", `compile --no-motion`).

use std::path::Path;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

use asmc::driver;
use asmc::generate::ldraw_stack;
use asmc::source::FsWorld;

fn ldraw(c: &mut Criterion) {
    let mut group = c.benchmark_group("ldraw");
    group.sample_size(10);
    let path = Path::new("stack.mpd");
    for parts in [100, 1_000, 10_000] {
        let text = ldraw_stack(parts);
        let mut checked = driver::check_text(&FsWorld, path, text.clone());
        assert!(!checked.has_errors() && checked.model.root.is_some(), "the generated model checks");
        assert!(driver::plan(&FsWorld, &mut checked, None).is_some(), "the generated model plans");
        group.throughput(Throughput::Elements(parts as u64));
        group.bench_with_input(BenchmarkId::new("import+check", parts), &text, |b, text| {
            b.iter(|| driver::check_text(&FsWorld, path, text.clone()));
        });
        group.bench_with_input(BenchmarkId::new("import+sequence", parts), &text, |b, text| {
            b.iter(|| {
                let mut checked = driver::check_text(&FsWorld, path, text.clone());
                driver::plan(&FsWorld, &mut checked, None).map(|p| p.sequence.nodes)
            });
        });
    }
    group.finish();
}

criterion_group!(benches, ldraw);
criterion_main!(benches);
