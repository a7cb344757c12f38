//! Parse + resolve + check of generated assemblies (the front end), by part count.

use std::path::Path;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

use asmc::driver;
use asmc::generate::brick_stack;
use asmc::source::FsWorld;

fn frontend(c: &mut Criterion) {
    let mut group = c.benchmark_group("frontend");
    group.sample_size(20);
    for parts in [100, 1_000, 10_000] {
        let text = brick_stack(parts);
        let checked = driver::check_text(&FsWorld, Path::new("stack.asm"), text.clone());
        assert!(!checked.has_errors(), "the generated model checks");
        group.throughput(Throughput::Bytes(text.len() as u64));
        group.bench_with_input(BenchmarkId::new("parse", parts), &text, |b, text| {
            b.iter(|| asmc::syntax::parse(asmc::source::FileId(0), text));
        });
        group.bench_with_input(BenchmarkId::new("check", parts), &text, |b, text| {
            b.iter(|| driver::check_text(&FsWorld, Path::new("stack.asm"), text.clone()));
        });
    }
    group.finish();
}

criterion_group!(benches, frontend);
criterion_main!(benches);
