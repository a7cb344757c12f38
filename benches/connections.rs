//! Connection inference (`geometry::connect::joins`) by part count: 2x2 bricks in
//! columns of ten, each with four studs on top and four sockets below, so every brick
//! but the top of a column joins the one above by four studs. The spatial hash keeps it
//! linear: 1k to 10k parts should take about ten times as long, not a hundred.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};

use asmc::geometry::connect::{Placed, joins};
use asmc::model::{ConnectorKind, ConnectorSource};

const PITCH: f64 = 0.008;
const HEIGHT: f64 = 0.0096;
const COLUMN: usize = 10;

fn bricks(count: usize) -> Vec<Placed> {
    let columns = count.div_ceil(COLUMN);
    let side = (columns as f64).sqrt().ceil() as usize;
    let mut out = Vec::with_capacity(count * 8);
    for part in 0..count {
        let column = part / COLUMN;
        let level = (part % COLUMN) as f64;
        let (cx, cy) = ((column % side) as f64 * 3.0 * PITCH, (column / side) as f64 * 3.0 * PITCH);
        for (dx, dy) in [(-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)] {
            let (x, y) = (cx + dx * PITCH, cy + dy * PITCH);
            out.push(Placed {
                instance: part,
                kind: ConnectorKind::Stud,
                origin: Point3::new(x, y, (level + 1.0) * HEIGHT),
                axis: Vector3::z(),
                source: ConnectorSource::Shadow,
            });
            out.push(Placed {
                instance: part,
                kind: ConnectorKind::Socket,
                origin: Point3::new(x, y, level * HEIGHT),
                axis: -Vector3::z(),
                source: ConnectorSource::Shadow,
            });
        }
    }
    out
}

fn connections(c: &mut Criterion) {
    let mut group = c.benchmark_group("connections");
    group.sample_size(10);
    for parts in [1_000, 10_000] {
        let connectors = bricks(parts);
        let found = joins(parts, &connectors);
        let expected = parts - parts.div_ceil(COLUMN);
        assert_eq!(
            found.iter().map(Vec::len).sum::<usize>(),
            expected * 4 * 2,
            "every stud of a brick below a brick joins"
        );
        group.throughput(Throughput::Elements(parts as u64));
        group.bench_with_input(BenchmarkId::new("joins", parts), &connectors, |b, connectors| {
            b.iter(|| joins(parts, connectors));
        });
    }
    group.finish();
}

criterion_group!(benches, connections);
criterion_main!(benches);
