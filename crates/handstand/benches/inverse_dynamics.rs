//! Inverse dynamics per frame, and a whole analysis of a long trial without file I/O.
//! Run: `cargo bench -p handstand` (see docs/BENCHMARKS.md).

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use handstand::analysis::{analyze, AnalysisOptions, Trial};
use handstand::inverse_dynamics::inverse_dynamics;
use handstand::kinematics::chain_motion;
use handstand::posture::Posture;
use handstand::segments::{dempster, Subject};
use handstand::vec2::Vec2;

fn frames(n: usize) -> Vec<(Posture, [handstand::kinematics::LinkMotion; 3])> {
    let model = Subject::new(70.0, dempster())
        .body_model([0.6, 0.55, 0.9])
        .unwrap();
    (0..n)
        .map(|k| {
            let t = k as f64 * 1e-3;
            chain_motion(
                &model,
                Vec2::ZERO,
                [1.5 + 0.1 * t.sin(), 2.0 - 0.5 * t, 3.0 - t],
                [0.1, -0.5, -1.0],
                [0.2, 0.1, -0.3],
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let model = Subject::new(70.0, dempster())
        .body_model([0.6, 0.55, 0.9])
        .unwrap();
    let data = frames(10_000);
    let mut g = c.benchmark_group("inverse_dynamics");
    g.throughput(Throughput::Elements(data.len() as u64));
    g.bench_function("per_frame_x10000", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (p, m) in &data {
                acc += inverse_dynamics(black_box(&model), p, m)[1].torque_nm;
            }
            acc
        })
    });
    g.finish();

    let n = 100_000;
    let time_s: Vec<f64> = (0..n).map(|k| k as f64 / 1000.0).collect();
    let postures = time_s
        .iter()
        .map(|&t| {
            Posture::from_angles(
                Vec2::ZERO,
                [
                    1.45 + 0.1 * (0.6 * t).sin(),
                    1.9 - 0.5 * (0.6 * t).sin(),
                    3.1 - 1.5 * (0.6 * t).sin(),
                ],
                [0.6, 0.55, 0.88],
            )
        })
        .collect();
    let trial = Trial { time_s, postures };
    let subject = Subject::new(70.0, dempster());
    let mut g = c.benchmark_group("analyze");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("2hz_100000_frames", |b| {
        b.iter_batched(
            || trial.clone(),
            |t| analyze(&t, &subject, &AnalysisOptions::default()).map(|a| a.frames.len()),
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
