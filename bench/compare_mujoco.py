"""Side by side, in one run on one machine: footwork's character step and MuJoCo's humanoid.

Run through bench/compare_mujoco.sh (which makes the venv and builds footwork-bench), or:
    bench/.venv/bin/python bench/compare_mujoco.py FOOTWORK_BENCH_BINARY [--seconds S]

MuJoCo: /work/shared/bench/mujoco-humanoid.xml (27-DoF humanoid, dt 5 ms), zero control from
its initial state (it falls and lies in contact, as in MuJoCo's own speed test), stepped with
mujoco.rollout.rollout, which loops in C. footwork: impulse-leg walkers at 100 Hz, via the
footwork-bench binary's JSON report. Characters in real time per core = simulated seconds per
wall-clock second per core: steps/s x dt.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

MODEL = os.environ.get("MUJOCO_HUMANOID", "/work/shared/bench/mujoco-humanoid.xml")


def time_mujoco(threads, seconds, nstep=2000):
    """Best and median steps/s over rounds of `nstep`-step rollouts (10 s of simulated time)."""
    model = mujoco.MjModel.from_xml_path(MODEL)
    datas = [mujoco.MjData(model) for _ in range(threads)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, datas[0], state, spec)
    nbatch = 2 * threads  # two rollouts per thread per call
    init = np.tile(state, (nbatch, 1))
    data_arg = datas[0] if threads == 1 else datas
    # A persistent pool for the threaded case, so thread start-up is not timed.
    kw = {} if threads == 1 else {"persistent_pool": True}
    rollout.rollout(model, data_arg, init, nstep=nstep, **kw)  # warm-up (and pool start)
    rates, cpu_rates = [], []
    start = time.perf_counter()
    while time.perf_counter() - start < seconds or len(rates) < 3:
        t, c = time.perf_counter(), time.process_time()
        rollout.rollout(model, data_arg, init, nstep=nstep, **kw)
        rates.append(nbatch * nstep / (time.perf_counter() - t))
        cpu_rates.append(nbatch * nstep / max(time.process_time() - c, 1e-9))
    if threads > 1:
        rollout.shutdown_persistent_pool()
    return {
        "threads": threads,
        "dt_s": model.opt.timestep,
        "best_steps_per_s": max(rates),
        # Steps per on-CPU second of all threads: per core, whatever else the machine runs.
        "cpu_steps_per_s": max(cpu_rates),
        "median_steps_per_s": statistics.median(rates),
        "rounds": len(rates),
        "nv": model.nv,
    }


def run_footwork(binary, seconds, characters, threads):
    out = subprocess.run(
        [binary, "--json", "--seconds", str(seconds), "--characters", str(characters),
         "--threads", str(threads), "--planks", "10"],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("footwork_bench")
    ap.add_argument("--seconds", type=float, default=3.0, help="timing per figure")
    ap.add_argument("--characters", type=int, default=1000, help="footwork crowd size")
    args = ap.parse_args()
    threads = os.cpu_count() or 1

    ff = run_footwork(args.footwork_bench, args.seconds, args.characters, threads)
    mj1 = time_mujoco(1, args.seconds)
    mjn = time_mujoco(threads, args.seconds) if threads > 1 else None

    print(f"machine: {ff['machine']['cpu']}, {threads} cores; python {platform.python_version()}, "
          f"mujoco {mujoco.__version__}")
    rows = []
    for f in ff["figures"]:
        if f["name"] != "core, impulse legs":
            continue
        sps_core = f["character_steps_per_s_per_core"]
        cpu_sps = 1e9 / f["cpu_ns_per_character_step"] if f.get("cpu_ns_per_character_step") else float("nan")
        rows.append((f"footwork IIP walker ({f['characters']} chars, {f['threads']} thr)",
                     f["threads"], 1.0 / f["step_rate_hz"], sps_core,
                     sps_core / f["step_rate_hz"], f["realtime_characters"], f["fallen"],
                     cpu_sps, cpu_sps / f["step_rate_hz"]))
    for mj in [mj1, mjn]:
        if mj is None:
            continue
        sps_core = mj["best_steps_per_s"] / mj["threads"]
        rows.append((f"MuJoCo humanoid (rollout, {mj['threads']} thr)", mj["threads"], mj["dt_s"],
                     sps_core, sps_core * mj["dt_s"], mj["best_steps_per_s"] * mj["dt_s"], None,
                     mj["cpu_steps_per_s"], mj["cpu_steps_per_s"] * mj["dt_s"]))
    hdr = (f"{'system':<42} {'dt (s)':>7} {'steps/s/core':>13} {'realtime chars/core':>20} "
           f"{'realtime chars, all thr':>24} {'cpu steps/s':>12} {'cpu realtime/core':>18}")
    print(hdr)
    print("-" * len(hdr))
    for name, _thr, dt, sps, rt_core, rt_all, fallen, cpu_sps, cpu_rt in rows:
        note = "" if not fallen else f"  ({fallen} fell: figure too low)"
        print(f"{name:<42} {dt:7.3f} {sps:13.4g} {rt_core:20.1f} {rt_all:24.1f} {cpu_sps:12.4g} {cpu_rt:18.1f}{note}")
    print("(wall-clock columns: best round; cpu columns: per on-CPU second of all threads, i.e. "
          "per core whatever else the machine runs)")
    ours = next(r for r in rows if r[0].startswith("footwork") and r[1] == 1 and "(1 chars" not in r[0])
    theirs = next(r for r in rows if r[0].startswith("MuJoCo") and r[1] == 1)
    print(f"load average at start: {ff['machine'].get('load_average')}")
    print(f"\nper core, characters in real time: footwork / MuJoCo = {ours[4] / theirs[4]:.0f}x wall, "
          f"{ours[8] / theirs[8]:.0f}x cpu "
          f"(MuJoCo: best of {mj1['rounds']} rounds of 2 x 2000-step rollouts; median "
          f"{mj1['median_steps_per_s']:.4g} steps/s)")
    print("note: MuJoCo's humanoid runs with zero control (it falls and lies in contact); "
          "footwork's characters walk at 1.3 m/s with their full controller.")


if __name__ == "__main__":
    sys.exit(main())
