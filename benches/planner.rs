//! Geometry + graph + sequence (and, separately, verification) of generated stacks of
//! 2x2 bricks, by part count.

use std::path::Path;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

use asmc::driver;
use asmc::generate::brick_stack;
use asmc::source::FsWorld;

fn planner(c: &mut Criterion) {
    let mut group = c.benchmark_group("planner");
    group.sample_size(10);
    for parts in [100, 1_000, 10_000] {
        let mut checked = driver::check_text(&FsWorld, Path::new("stack.asm"), brick_stack(parts));
        assert!(!checked.has_errors());
        let which = checked.model.plan.sequencer.clone();
        assert!(driver::plan(&FsWorld, &mut checked, Some(which.clone())).is_some(), "the stack plans");
        group.throughput(Throughput::Elements(parts as u64));
        group.bench_with_input(BenchmarkId::new("graph+sequence", parts), &parts, |b, _| {
            b.iter(|| {
                let mut diagnostics = asmc::diag::Diagnostics::default();
                let root = checked.model.root.expect("root");
                let geometry = asmc::geometry::build(&checked.model, root, &FsWorld, &mut diagnostics);
                let graph = asmc::graph::build(&checked.model, &geometry);
                let options = asmc::sequence::Options {
                    sequencer: &which,
                    relax_steps: false,
                    cancel: &asmc::cancel::Cancel::new(),
                    only: None,
                    failed_turns: None,
                };
                asmc::sequence::sequence(&checked.model, &geometry, &graph, &Default::default(), &options)
            });
        });
        let planned = {
            let mut again = driver::check_text(&FsWorld, Path::new("stack.asm"), brick_stack(parts));
            driver::plan(&FsWorld, &mut again, Some(which.clone())).map(|p| (again, p))
        };
        let (again, planned) = planned.expect("plans");
        let input = asmc::verify::PlanInput::of_sequence(&again.model, &planned.sequence, false);
        group.bench_with_input(BenchmarkId::new("verify", parts), &parts, |b, _| {
            b.iter(|| asmc::verify::verify(&again.model, &planned.analyzed.geometry, &input));
        });
    }
    group.finish();
}

criterion_group!(benches, planner);
criterion_main!(benches);
