//! # footwork-bench
//!
//! Measures what one character-step of footwork costs: the library behind `footwork bench`
//! (and the standalone `footwork-bench` binary), the worlds the criterion benchmarks step
//! ([`scenes`]), and the helpers the determinism and no-allocation tests use.
//!
//! ```no_run
//! use footwork_bench::{run, BenchOptions};
//! let report = run(&BenchOptions::default());
//! println!("{report}");
//! ```
//!
//! Speed is only ever measured here, never asserted: the tests of this crate check that
//! results do not depend on the thread count and that a step allocates nothing.

use std::fmt;
use std::time::{Duration, Instant};

use footwork_core::World;

pub mod scenes;

use scenes::Legs;

/// Name of the figures of the core alone with impulse legs.
pub const FIG_CORE_IMPULSE: &str = "core, impulse legs";
/// Name of the figures of the core alone with spring-damper legs.
pub const FIG_CORE_SPRING: &str = "core, spring-damper legs";
/// Name of the figures of the core plus pose synthesis, impulse legs.
pub const FIG_POSE_IMPULSE: &str = "core + pose, impulse legs";
/// Name of the figures of the core alone with impulse legs on the paper's point mass.
pub const FIG_CORE_POINT_MASS: &str = "core, impulse, point mass";

/// What [`run`] measures and for how long.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOptions {
    /// Size of the crowd for the throughput figures (the target is 10,000 at 100 Hz).
    pub characters: usize,
    /// Wall-clock time spent timing each figure, s (after the warm-up), split into
    /// [`ROUNDS`] rounds of which the fastest is reported.
    pub seconds_per_figure: f64,
    /// Threads for the "all cores" figures; `None` uses every available core.
    pub threads: Option<usize>,
    /// Plank counts of the bridge figures (cost must not grow with the bridge's length).
    pub bridge_planks: Vec<usize>,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            characters: 10_000,
            seconds_per_figure: 1.0,
            threads: None,
            bridge_planks: vec![10, 1000],
        }
    }
}

impl BenchOptions {
    /// A fast configuration for tests and smoke runs (small crowd, short timing).
    pub fn quick() -> Self {
        Self {
            characters: 200,
            seconds_per_figure: 0.05,
            threads: None,
            bridge_planks: vec![10, 100],
        }
    }
}

/// One measured configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// What was stepped, e.g. "core, impulse legs".
    pub name: String,
    /// Characters in the world.
    pub characters: usize,
    /// Threads of the rayon pool the world stepped in.
    pub threads: usize,
    /// World steps timed.
    pub world_steps: u64,
    /// Wall-clock time of those steps, s.
    pub elapsed_s: f64,
    /// Step rate of the simulation, Hz (1 / dt).
    pub step_rate_hz: f64,
    /// Most characters found fallen at the end of a timed stretch (0 for an honest figure:
    /// a fallen character is cheap to step).
    pub fallen: usize,
    /// On-CPU time of the process's threads during the timed steps, s (0 if unknown).
    pub cpu_s: f64,
    /// Time the process's threads waited for a core during the timed steps, s: how much
    /// other tenants slowed the wall-clock figure.
    pub waiting_s: f64,
}

impl Figure {
    /// Character-steps timed.
    pub fn character_steps(&self) -> f64 {
        self.world_steps as f64 * self.characters as f64
    }

    /// Wall-clock nanoseconds per character-step (divide by nothing else: with several
    /// threads this is the machine's throughput, not one core's).
    pub fn ns_per_character_step(&self) -> f64 {
        self.elapsed_s * 1e9 / self.character_steps()
    }

    /// Nanoseconds of one core per character-step (wall time x threads / character-steps).
    pub fn core_ns_per_character_step(&self) -> f64 {
        self.ns_per_character_step() * self.threads as f64
    }

    /// Character-steps per second per core.
    pub fn character_steps_per_s_per_core(&self) -> f64 {
        1e9 / self.core_ns_per_character_step()
    }

    /// Characters that this configuration steps in real time at `step_rate_hz`, with its
    /// threads (one core when `threads == 1`).
    pub fn realtime_characters(&self) -> f64 {
        1e9 / self.ns_per_character_step() / self.step_rate_hz
    }

    /// On-CPU nanoseconds per character-step (all threads): what a character-step costs a
    /// core when the core is not shared, the load-independent figure (`None` if unknown).
    /// With several threads it includes rayon's idle spinning.
    pub fn cpu_ns_per_character_step(&self) -> Option<f64> {
        (self.cpu_s > 0.0).then(|| self.cpu_s * 1e9 / self.character_steps())
    }

    /// Share of the threads' time spent waiting for a core, % (0 if unknown).
    pub fn wait_percent(&self) -> f64 {
        let total = self.cpu_s + self.waiting_s;
        if total > 0.0 {
            100.0 * self.waiting_s / total
        } else {
            0.0
        }
    }

    /// Wall-clock microseconds per world step.
    pub fn us_per_world_step(&self) -> f64 {
        self.elapsed_s * 1e6 / self.world_steps as f64
    }
}

/// Facts about the machine a report was measured on.
#[derive(Debug, Clone, PartialEq)]
pub struct MachineInfo {
    /// CPU model name (from /proc/cpuinfo), or "unknown".
    pub cpu: String,
    /// Logical cores available to this process.
    pub cores: usize,
    /// Whether this was an optimised build (debug figures are meaningless).
    pub optimised: bool,
    /// The 1-minute load average when the run started (from /proc/loadavg), if known: above
    /// zero, other processes shared the cores and the figures are lower than the machine's.
    pub load_average: Option<f64>,
}

impl MachineInfo {
    /// Reads the machine's description.
    pub fn detect() -> Self {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|m| m.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".to_string());
        let load_average = std::fs::read_to_string("/proc/loadavg")
            .ok()
            .and_then(|s| s.split_whitespace().next().and_then(|l| l.parse().ok()));
        Self {
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            optimised: !cfg!(debug_assertions),
            load_average,
        }
    }
}

/// The result of [`run`]: one [`Figure`] per configuration, printed as a table by `Display`.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchReport {
    /// The machine.
    pub machine: MachineInfo,
    /// Crowd figures (core alone, by leg model and thread count).
    pub figures: Vec<Figure>,
    /// Bridge figures: one character crossing bridges of different lengths.
    pub bridge: Vec<Figure>,
}

impl BenchReport {
    /// The figure with this name and thread count, if measured.
    pub fn figure(&self, name: &str, threads: usize) -> Option<&Figure> {
        self.figures
            .iter()
            .find(|f| f.name == name && f.threads == threads)
    }

    /// Characters that would run in real time on all of this machine's cores if they were
    /// not shared: cores x 1e9 / (on-CPU ns per character-step of the 1-thread crowd figure
    /// `name`) / step rate. An estimate (it assumes perfect parallel scaling, which the
    /// core's rayon stepping nearly gives for big crowds); `None` without CPU times.
    pub fn unshared_realtime_estimate(&self, name: &str) -> Option<f64> {
        let f = self
            .figures
            .iter()
            .filter(|f| f.name == name && f.threads == 1)
            .max_by_key(|f| f.characters)?;
        let cpu = f.cpu_ns_per_character_step()?;
        Some(self.machine.cores as f64 * 1e9 / cpu / f.step_rate_hz)
    }

    /// The report as a JSON object (for scripts such as `bench/compare_mujoco.py`).
    pub fn to_json(&self) -> String {
        let fig = |f: &Figure| {
            format!(
                "{{\"name\":{},\"characters\":{},\"threads\":{},\"world_steps\":{},\
                 \"elapsed_s\":{},\"step_rate_hz\":{},\"ns_per_character_step\":{},\
                 \"core_ns_per_character_step\":{},\"character_steps_per_s_per_core\":{},\
                 \"realtime_characters\":{},\"us_per_world_step\":{},\"fallen\":{},\"cpu_s\":{},\"waiting_s\":{},\"cpu_ns_per_character_step\":{}}}",
                json_str(&f.name),
                f.characters,
                f.threads,
                f.world_steps,
                f.elapsed_s,
                f.step_rate_hz,
                f.ns_per_character_step(),
                f.core_ns_per_character_step(),
                f.character_steps_per_s_per_core(),
                f.realtime_characters(),
                f.us_per_world_step(),
                f.fallen,
                f.cpu_s,
                f.waiting_s,
                f.cpu_ns_per_character_step()
                    .map_or("null".to_string(), |c| c.to_string()),
            )
        };
        let list = |v: &[Figure]| v.iter().map(fig).collect::<Vec<_>>().join(",");
        format!(
            "{{\"machine\":{{\"cpu\":{},\"cores\":{},\"optimised\":{},\"load_average\":{}}},\"figures\":[{}],\"bridge\":[{}]}}",
            json_str(&self.machine.cpu),
            self.machine.cores,
            self.machine.optimised,
            self.machine
                .load_average
                .map_or("null".to_string(), |l| l.to_string()),
            list(&self.figures),
            list(&self.bridge),
        )
    }
}

fn json_str(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

impl fmt::Display for BenchReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = &self.machine;
        write!(f, "footwork bench on {} ({} cores)", m.cpu, m.cores)?;
        match m.load_average {
            Some(l) => writeln!(f, ", load average {l:.2} at start")?,
            None => writeln!(f)?,
        }
        if !m.optimised {
            writeln!(
                f,
                "WARNING: debug build; figures are meaningless (use --release)"
            )?;
        }
        writeln!(
            f,
            "{:<26} {:>6} {:>3} {:>12} {:>12} {:>17} {:>14} {:>11} {:>6}",
            "configuration",
            "chars",
            "thr",
            "ns/char-step",
            "core-ns/step",
            "char-steps/s/core",
            "realtime chars",
            "cpu-ns/step",
            "wait%"
        )?;
        for x in self.figures.iter().chain(&self.bridge) {
            if x.fallen > 0 {
                writeln!(
                    f,
                    "WARNING: {} ({} characters): {} fell while timed; that figure is too low",
                    x.name, x.characters, x.fallen
                )?;
            }
        }
        for x in &self.figures {
            writeln!(
                f,
                "{:<26} {:>6} {:>3} {:>12.1} {:>12.1} {:>17.3e} {:>14.0} {:>11} {:>6.0}",
                x.name,
                x.characters,
                x.threads,
                x.ns_per_character_step(),
                x.core_ns_per_character_step(),
                x.character_steps_per_s_per_core(),
                x.realtime_characters(),
                x.cpu_ns_per_character_step()
                    .map_or("-".to_string(), |c| format!("{c:.1}")),
                x.wait_percent(),
            )?;
        }
        writeln!(
            f,
            "ns/char-step: wall clock; core-ns: x threads; realtime chars: stepped in real time at \
             {:.0} Hz with that many threads; cpu-ns: on-CPU time; wait%: time runnable but \
             waiting for a core (other tenants)",
            self.figures.first().map_or(100.0, |x| x.step_rate_hz)
        )?;
        for name in [FIG_CORE_IMPULSE, FIG_POSE_IMPULSE] {
            if let Some(est) = self.unshared_realtime_estimate(name) {
                writeln!(
                    f,
                    "unshared estimate, {name}: {est:.0} characters in real time on {} cores \
                     (from the 1-thread crowd's cpu-ns)",
                    m.cores
                )?;
            }
        }
        if !self.bridge.is_empty() {
            writeln!(f, "bridge (1 character crossing, 1 thread):")?;
            writeln!(
                f,
                "{:<26} {:>14} {:>17} {:>6}",
                "planks", "us/world-step", "cpu-us/world-step", "wait%"
            )?;
            for x in &self.bridge {
                writeln!(
                    f,
                    "{:<26} {:>14.3} {:>17} {:>6.0}",
                    x.name,
                    x.us_per_world_step(),
                    x.cpu_ns_per_character_step()
                        .map_or("-".to_string(), |c| format!("{:.3}", c / 1e3)),
                    x.wait_percent(),
                )?;
            }
        }
        Ok(())
    }
}

/// A rayon pool of `threads` threads (panics only if the OS refuses to start threads).
pub fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("rayon thread pool")
}

/// Characters stepped from one snapshot before it is restored: 10 s of simulated walking.
/// Restoring keeps every timed step in the steady walking cycle (a world stepped for
/// millions of steps walks kilometres away from its start, and a walker that falls would
/// make the rest of the run cheap and meaningless).
pub const RESTART_EVERY_STEPS: u64 = 1000;

/// What [`time_from`] measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Timing {
    /// World steps timed.
    pub steps: u64,
    /// Wall-clock time of those steps (restoring the snapshot is not included).
    pub elapsed: Duration,
    /// Most characters found fallen at the end of any stretch from the snapshot.
    pub fallen: usize,
    /// On-CPU time of all the process's threads during those steps (from
    /// /proc/self/task/*/schedstat; zero where that is not available).
    pub cpu: Duration,
    /// Time the process's threads were runnable but waiting for a core (other tenants).
    pub waiting: Duration,
}

/// On-CPU time of all threads of this process so far, ns (`clock_gettime` with
/// `CLOCK_PROCESS_CPUTIME_ID`, exact to the moment of the call), and the time they spent
/// runnable but waiting for a core, ns (`/proc/self/task/*/schedstat`, Linux only; the
/// kernel updates it at scheduler ticks, so it is approximate over short intervals).
pub fn process_cpu_and_wait_ns() -> (u64, u64) {
    (process_cpu_ns(), process_wait_ns())
}

#[allow(unsafe_code)] // One libc call with a local out-parameter.
fn process_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec for the duration of the call.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return 0;
    }
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

fn process_wait_ns() -> u64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0;
    };
    tasks
        .flatten()
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| {
            s.split_whitespace()
                .nth(1)
                .and_then(|w| w.parse::<u64>().ok())
        })
        .sum()
}

/// Steps clones of `snapshot` in `pool` for at least `seconds` of stepping time and at
/// least `min_steps` steps, restoring the snapshot every [`RESTART_EVERY_STEPS`] steps
/// (untimed).
pub fn time_from(
    snapshot: &World,
    pool: &rayon::ThreadPool,
    seconds: f64,
    min_steps: u64,
) -> Timing {
    time_work_from(snapshot, pool, seconds, min_steps, Work::Core)
}

/// What one timed step does.
#[derive(Debug, Clone, Copy)]
pub enum Work<'a> {
    /// `World::step` alone.
    Core,
    /// `World::step`, then every character's frame posed by `pose_into` into a reused
    /// per-thread pose (in parallel from 64 characters, like the core).
    WithPose(&'a Posing),
}

/// A skeleton and pose style for [`Work::WithPose`].
#[derive(Debug, Clone)]
pub struct Posing {
    /// The skeleton posed for every character (the default humanoid for 1 m legs).
    pub skeleton: footwork_anim::Skeleton,
    /// Style of the pose.
    pub style: footwork_anim::PoseStyle,
}

impl Default for Posing {
    fn default() -> Self {
        Self {
            skeleton: footwork_anim::Skeleton::humanoid(1.0).expect("default humanoid"),
            style: footwork_anim::PoseStyle::default(),
        }
    }
}

/// Steps `world` once and, for [`Work::WithPose`], poses every character.
pub fn step_work(world: &mut World, work: Work<'_>) {
    world.step().expect("benchmark world steps without error");
    if let Work::WithPose(p) = work {
        thread_local! {
            // One pose buffer per thread, reused frame after frame (`pose_into`): posing
            // allocates nothing once warm, as a host posing every frame would do it.
            static POSE: std::cell::RefCell<Option<footwork_anim::Pose>> =
                const { std::cell::RefCell::new(None) };
        }
        let pose_one = |id: usize| {
            let frame = world.frame(id).expect("character id");
            POSE.with(|cell| {
                let mut slot = cell.borrow_mut();
                match slot.as_mut() {
                    Some(pose) => footwork_anim::pose_into(&p.skeleton, &frame, &p.style, pose)
                        .expect("a walking character's frame poses"),
                    None => {
                        *slot = Some(
                            footwork_anim::pose_from_frame(&p.skeleton, &frame, &p.style)
                                .expect("a walking character's frame poses"),
                        )
                    }
                }
                std::hint::black_box(slot.as_ref());
            });
        };
        let n = world.character_count();
        if n >= 64 {
            use rayon::prelude::*;
            (0..n).into_par_iter().with_min_len(32).for_each(pose_one);
        } else {
            (0..n).for_each(pose_one);
        }
    }
}

/// [`time_from`] for any [`Work`].
pub fn time_work_from(
    snapshot: &World,
    pool: &rayon::ThreadPool,
    seconds: f64,
    min_steps: u64,
    work: Work<'_>,
) -> Timing {
    let budget = Duration::from_secs_f64(seconds);
    pool.install(|| {
        let mut t = Timing {
            steps: 0,
            elapsed: Duration::ZERO,
            fallen: 0,
            cpu: Duration::ZERO,
            waiting: Duration::ZERO,
        };
        loop {
            let mut world = snapshot.clone();
            let mut stretch = 0;
            let (cpu0, wait0) = process_cpu_and_wait_ns();
            let start = Instant::now();
            while stretch < RESTART_EVERY_STEPS
                && (t.steps < min_steps || start.elapsed() + t.elapsed < budget)
            {
                // Batches of steps so the clock is read rarely.
                for _ in 0..8 {
                    step_work(&mut world, work);
                }
                stretch += 8;
                t.steps += 8;
            }
            t.elapsed += start.elapsed();
            let (cpu1, wait1) = process_cpu_and_wait_ns();
            t.cpu += Duration::from_nanos(cpu1.saturating_sub(cpu0));
            t.waiting += Duration::from_nanos(wait1.saturating_sub(wait0));
            t.fallen = t
                .fallen
                .max(world.characters().iter().filter(|c| c.fallen()).count());
            if t.elapsed >= budget && t.steps >= min_steps {
                return t;
            }
        }
    })
}

/// Times `steps` world steps of clones of `snapshot` on the current rayon pool, restoring the
/// snapshot (untimed) every [`RESTART_EVERY_STEPS`] steps: criterion's `iter_custom` body.
pub fn step_clones(snapshot: &World, steps: u64) -> Duration {
    step_clones_with(snapshot, steps, Work::Core)
}

/// [`step_clones`] for any [`Work`].
pub fn step_clones_with(snapshot: &World, steps: u64, work: Work<'_>) -> Duration {
    let mut elapsed = Duration::ZERO;
    let mut left = steps;
    while left > 0 {
        let stretch = left.min(RESTART_EVERY_STEPS);
        let mut world = snapshot.clone();
        let start = Instant::now();
        for _ in 0..stretch {
            step_work(&mut world, work);
        }
        elapsed += start.elapsed();
        std::hint::black_box(&world);
        left -= stretch;
    }
    elapsed
}

/// Rounds each figure's time is split into; a figure is its fastest round.
pub const ROUNDS: usize = 5;

fn measure(
    name: &str,
    snapshot: &World,
    pool: &rayon::ThreadPool,
    threads: usize,
    seconds: f64,
    work: Work<'_>,
) -> Figure {
    // Best of rounds: on a shared machine the other tenants only ever slow a round down.
    let t = (0..ROUNDS)
        .map(|_| time_work_from(snapshot, pool, seconds / ROUNDS as f64, 8, work))
        .min_by(|a, b| {
            let per = |t: &Timing| t.elapsed.as_secs_f64() / t.steps as f64;
            per(a).total_cmp(&per(b))
        })
        .expect("at least one round");
    Figure {
        name: name.to_string(),
        characters: snapshot.character_count(),
        threads,
        world_steps: t.steps,
        elapsed_s: t.elapsed.as_secs_f64(),
        step_rate_hz: 1.0 / snapshot.dt_s(),
        fallen: t.fallen,
        cpu_s: t.cpu.as_secs_f64(),
        waiting_s: t.waiting.as_secs_f64(),
    }
}

/// Runs the benchmark report: the core alone with impulse and spring-damper legs, and the
/// core plus full-body pose synthesis (impulse legs), each for one character and for a
/// crowd of `opts.characters` on one thread and on all threads; then one character
/// crossing bridges of `opts.bridge_planks` planks.
pub fn run(opts: &BenchOptions) -> BenchReport {
    let machine = MachineInfo::detect();
    let threads = opts.threads.unwrap_or(machine.cores).max(1);
    let one = pool(1);
    let all = pool(threads);
    let secs = opts.seconds_per_figure;
    let n = opts.characters.max(1);
    let mut figures = Vec::new();
    let posing = Posing::default();
    for (legs, label, work) in [
        (Legs::Impulse, FIG_CORE_IMPULSE, Work::Core),
        (Legs::SpringDamper, FIG_CORE_SPRING, Work::Core),
        (Legs::Impulse, FIG_POSE_IMPULSE, Work::WithPose(&posing)),
        (Legs::ImpulsePointMass, FIG_CORE_POINT_MASS, Work::Core),
    ] {
        let w = scenes::warmed_up(scenes::walking_crowd(1, legs));
        figures.push(measure(label, &w, &one, 1, secs, work));
        let crowd = scenes::warmed_up(scenes::walking_crowd(n, legs));
        figures.push(measure(label, &crowd, &one, 1, secs, work));
        if threads > 1 {
            figures.push(measure(label, &crowd, &all, threads, secs, work));
        }
    }
    let bridge = opts
        .bridge_planks
        .iter()
        .map(|&planks| {
            // A short warm-up and short stretches keep the character on even the shortest
            // bridge while timed.
            let w = scenes::bridge_walk(planks);
            let mut total = Duration::ZERO;
            let mut steps = 0;
            let mut fallen = 0;
            let (mut cpu, mut waiting) = (Duration::ZERO, Duration::ZERO);
            let budget = Duration::from_secs_f64(secs);
            while total < budget {
                let t = time_from(&w, &one, 0.0, scenes::BRIDGE_TIMED_STEPS);
                total += t.elapsed;
                steps += t.steps;
                fallen = fallen.max(t.fallen);
                cpu += t.cpu;
                waiting += t.waiting;
            }
            Figure {
                name: format!("{planks} planks"),
                characters: 1,
                threads: 1,
                world_steps: steps,
                elapsed_s: total.as_secs_f64(),
                step_rate_hz: 1.0 / w.dt_s(),
                fallen,
                cpu_s: cpu.as_secs_f64(),
                waiting_s: waiting.as_secs_f64(),
            }
        })
        .collect();
    BenchReport {
        machine,
        figures,
        bridge,
    }
}
