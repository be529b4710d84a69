"""What calling World.step(n) from Python costs over the same steps in Rust.

    target/venv/bin/python python/bench/step_overhead.py [--walkers 1000] [--seconds 10]

A benchmark, not a test (make test does not run it). Each call is timed twice, in on-CPU time
of the process (every thread: the core steps the characters on a rayon pool; the figure a
shared, loaded machine distorts least) and in wall clock: around the Python call and inside Rust around the stepping alone (the private
World._step_timed, the same wrapper as World.step: argument conversion, GIL released,
Simulation::step, GIL taken back, error mapping). The difference is what Python adds. Calls
alternate between step counts in rounds of 100 steps each, so a slower moment of the
machine affects them all alike.
Prints the median of each figure, then the overhead of one step(1) call against the number of
characters (0: an empty world, nothing to step).
"""

import argparse
import math
import statistics
import time

import footwork as fw


def walkers(n):
    """n walkers 1.5 m apart on a square grid, all walking +Z at 1 m/s."""
    w = fw.World()
    side = math.ceil(math.sqrt(n))
    for i in range(n):
        w.add_character(position_xz_m=(1.5 * (i % side), 1.5 * (i // side)))
    w.walk((0.0, 1.0))
    return w


def timed(world, n):
    """On-CPU seconds of the process around the Python call and inside Rust around the
    stepping alone (the same clock, CLOCK_PROCESS_CPUTIME_ID), then the same two in wall-clock
    seconds: ((python_cpu, rust_cpu), (python_wall, rust_wall))."""
    c0 = time.process_time_ns()
    t0 = time.perf_counter_ns()
    rust_wall_ns, rust_cpu_ns = world._step_timed(n)
    t1 = time.perf_counter_ns()
    c1 = time.process_time_ns()
    return ((c1 - c0) * 1e-9, rust_cpu_ns * 1e-9), ((t1 - t0) * 1e-9, rust_wall_ns * 1e-9)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--walkers", type=int, default=1000)
    parser.add_argument("--seconds", type=float, default=10.0, help="total time measured")
    args = parser.parse_args()

    world = walkers(args.walkers)
    world.step(100)  # past the start-up transient, into steady walking
    counts = (1, 10, 100)
    samples = {n: [] for n in counts}
    started = time.perf_counter()
    # Rounds of 100 steps per count: step(1) x 100, step(10) x 10, step(100) x 1.
    while time.perf_counter() - started < args.seconds:
        for n in counts:
            for _ in range(100 // n):
                samples[n].append(timed(world, n))
    fallen = int(world.state()["fallen"].sum())

    print(f"{args.walkers} walkers, {world.step_index} steps taken, {fallen} fell, "
          f"digest {world.digest():016x}")
    print("on-CPU time (the process, every thread), medians:")
    table(samples, 0)
    print("wall clock (includes time descheduled on a shared machine), medians:")
    table(samples, 1)

    # The cost of one call against the size of the world (step(1) each time), on-CPU.
    print(f"{'walkers':>8} {'calls':>6} {'rust us':>10} {'overhead us':>12}")
    for size in (0, 10, 100, args.walkers):
        w = walkers(size) if size else fw.World()
        w.step(100)
        calls = [timed(w, 1)[0] for _ in range(max(300, 20000 // (size + 1)))]
        rust = statistics.median(r for _, r in calls)
        over = statistics.median(a - r for a, r in calls)
        print(f"{size:>8} {len(calls):>6} {rust * 1e6:>10.1f} {over * 1e6:>12.2f}")


def table(samples, clock):
    """Per step count: the median Python-side and Rust-side time and their difference."""
    print(f"{'step(n)':>8} {'calls':>6} {'python ms':>10} {'rust ms':>10} "
          f"{'overhead us':>12} {'overhead %':>10}")
    for n, runs in samples.items():
        pairs = [r[clock] for r in runs]
        wall = statistics.median(p for p, _ in pairs)
        rust = statistics.median(r for _, r in pairs)
        over = statistics.median(p - r for p, r in pairs)
        print(f"{n:>8} {len(pairs):>6} {wall * 1e3:>10.3f} {rust * 1e3:>10.3f} "
              f"{over * 1e6:>12.2f} {100 * over / rust:>10.3f}")


if __name__ == "__main__":
    main()
