//! The optimal press of the baseline's docstring case (`bench/ocp/optimal_press.py`): 65 kg,
//! links 0.60/0.55/0.90 m, T = 5.5 s, IP S = 10°, H = 90°, H_min = 35°, GHJF at 35 %.
//! Run: `cargo bench -p handstand --bench optimal_press` (see docs/BENCHMARKS.md).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use handstand::optimal_press::{optimize, GhjfShare, Objective, PressProblem};
use handstand::segments::{dempster, Subject};

fn bench(c: &mut Criterion) {
    let model = Subject::new(65.0, dempster())
        .body_model([0.60, 0.55, 0.90])
        .unwrap();
    let pb = PressProblem::new(
        model,
        5.5,
        (10f64.to_radians(), 90f64.to_radians()),
        35f64.to_radians(),
        GhjfShare::Fixed(0.35),
    );
    let mut g = c.benchmark_group("optimal_press");
    g.sample_size(10);
    g.bench_function("docstring_case_4_starts", |b| {
        b.iter(|| optimize(black_box(&pb)).unwrap().effort)
    });
    let mut one = pb.clone();
    one.solver.starts = 1;
    g.bench_function("docstring_case_1_start", |b| {
        b.iter(|| optimize(black_box(&one)).unwrap().effort)
    });
    let mut refined = pb.clone();
    refined.solver.refine = true;
    g.bench_function("docstring_case_4_starts_and_refinement", |b| {
        b.iter(|| optimize(black_box(&refined)).unwrap().effort)
    });
    let mut peak = pb.clone();
    peak.objective = Objective::PeakShoulder;
    g.bench_function("docstring_case_peak", |b| {
        b.iter(|| optimize(black_box(&peak)).unwrap().objective_value)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
