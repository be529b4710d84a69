//! Criterion benchmarks of one character-step of footwork.
//!
//! Groups:
//! - `character_step/*`: one character walking on flat ground (impulse and spring-damper
//!   legs), one world step per iteration, so the time is the cost of one character-step.
//!   Every bench steps clones of a warmed-up snapshot, restored (untimed) every
//!   `RESTART_EVERY_STEPS` steps, so all timed steps are of the steady walking cycle.
//! - `bridge/*`: one character crossing bridges of 10 and 1000 planks, 96 world steps per
//!   iteration (from the same snapshot each time); the cost should not grow with the
//!   bridge's length.
//! - `pose/*`: pose synthesis of one frame (`footwork_anim::pose_from_frame`) and a
//!   character-step plus its pose. `export/*`: BVH and GLB export of a 500-frame recording;
//!   throughput in frames, so the time per element is the export cost per frame.
//! - `exp/*`: a chain of 64 dependent exponentials (each argument from the last result), the
//!   planner's `footwork_core::math::exp` against `libm::exp`: the latency the plan waits on.
//! - `crowd/*`: N = 1 .. 100,000 walkers stepped in parallel with rayon, one world step per
//!   iteration; throughput in character-steps per second. Set `FOOTWORK_BENCH_MAX_CROWD`
//!   to cap N (default 100000).
//!
//! Run: `CARGO_TARGET_DIR=/tmp/target-bench cargo bench -p footwork-bench --bench step`.

#![allow(missing_docs)] // criterion_group! defines an undocumented function.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use footwork_bench::scenes::{self, Legs};
use footwork_bench::{step_clones, step_clones_with, Posing, Work};

fn character_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("character_step");
    g.throughput(Throughput::Elements(1));
    for (name, legs) in [
        ("impulse_flat", Legs::Impulse),
        ("spring_damper_flat", Legs::SpringDamper),
        ("impulse_point_mass_flat", Legs::ImpulsePointMass),
    ] {
        let world = scenes::warmed_up(scenes::walking_crowd(1, legs));
        g.bench_function(name, |b| b.iter_custom(|iters| step_clones(&world, iters)));
    }
    g.finish();
}

fn bridge(c: &mut Criterion) {
    const STEPS: u64 = scenes::BRIDGE_TIMED_STEPS;
    let mut g = c.benchmark_group("bridge");
    g.throughput(Throughput::Elements(STEPS));
    for planks in [10usize, 1000] {
        let start = scenes::bridge_walk(planks);
        g.bench_function(format!("{planks}_planks_96_steps"), |b| {
            b.iter_batched_ref(
                || start.clone(),
                |w| {
                    w.step_n(STEPS).expect("steps");
                    black_box(&*w);
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

fn pose_and_export(c: &mut Criterion) {
    use footwork_anim::{pose_from_frame, record_steps, to_bvh, to_glb, BvhOptions, WorldGeometry};
    let posing = Posing::default();
    let world = scenes::warmed_up(scenes::walking_crowd(1, Legs::Impulse));
    let frame = world.frame(0).expect("character 0");
    let mut g = c.benchmark_group("pose");
    g.throughput(Throughput::Elements(1));
    g.bench_function("pose_from_frame", |b| {
        b.iter(|| pose_from_frame(&posing.skeleton, black_box(&frame), &posing.style))
    });
    g.bench_function("step_plus_pose_impulse_1", |b| {
        b.iter_custom(|iters| step_clones_with(&world, iters, Work::WithPose(&posing)))
    });
    g.finish();

    // Exports of a 5 s recording (500 frames at 100 Hz), per frame.
    const FRAMES: u64 = 500;
    let mut w = world.clone();
    let recording = record_steps(&mut w, 0, FRAMES - 1, 1).expect("records");
    let geometry = WorldGeometry::from_world(&w);
    let mut g = c.benchmark_group("export");
    g.throughput(Throughput::Elements(recording.frame_count() as u64));
    g.sample_size(20);
    g.bench_function("bvh_500_frames", |b| {
        b.iter(|| to_bvh(black_box(&recording), BvhOptions::default()).expect("bvh"))
    });
    g.bench_function("glb_500_frames", |b| {
        b.iter(|| to_glb(black_box(&recording), &geometry).expect("glb"))
    });
    g.finish();
}

fn crowd(c: &mut Criterion) {
    let max: usize = std::env::var("FOOTWORK_BENCH_MAX_CROWD")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    let mut g = c.benchmark_group("crowd");
    for n in [1usize, 10, 100, 1000, 10_000, 100_000] {
        if n > max {
            continue;
        }
        // Keep the run time sane: fewer samples and a shorter window for big crowds.
        if n >= 10_000 {
            g.sample_size(10);
            g.warm_up_time(Duration::from_millis(500));
            g.measurement_time(Duration::from_secs(if n >= 100_000 { 8 } else { 3 }));
        } else {
            g.sample_size(30);
            g.warm_up_time(Duration::from_millis(500));
            g.measurement_time(Duration::from_secs(2));
        }
        g.throughput(Throughput::Elements(n as u64));
        let world = scenes::warmed_up(scenes::walking_crowd(n, Legs::Impulse));
        g.bench_function(format!("impulse_{n}"), |b| {
            b.iter_custom(|iters| step_clones(&world, iters))
        });
    }
    g.finish();
}

fn exp_latency(c: &mut Criterion) {
    const CHAIN: u64 = 64;
    let mut g = c.benchmark_group("exp");
    g.throughput(Throughput::Elements(CHAIN));
    // y -> 0.27 e^y settles near 0.41: arguments in the planner's range, each waiting on the
    // previous result.
    let chain = |exp: fn(f64) -> f64| {
        move || {
            let mut y = black_box(1.3);
            for _ in 0..CHAIN {
                y = exp(y) * 0.27;
            }
            y
        }
    };
    g.bench_function("libm_64_dependent", |b| b.iter(chain(libm::exp)));
    g.bench_function("footwork_math_64_dependent", |b| {
        b.iter(chain(footwork_core::math::exp))
    });
    g.finish();
}

criterion_group! {
    // (the macro defines `benches`)
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = character_step, bridge, pose_and_export, exp_latency, crowd
}
criterion_main!(benches);
