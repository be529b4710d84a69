"""Push-recovery map on Ray: which pushes a standing person recovers from, over a grid of body
mass x ground friction x push direction x push impulse, each case a Ray task.

    python examples/python/push_map_ray.py                     # a local Ray cluster, 2 CPUs
    python examples/python/push_map_ray.py --address auto      # the cluster of `ray start --head`
    python examples/python/push_map_ray.py --address ray://head:10001 --out map.json
    python examples/python/push_map_ray.py --small --check-serial   # what `make test` runs

On a real cluster every worker needs the same `footwork` wheel installed (pip install
./python on each node, or a Ray runtime environment that installs it). Each case is the
built-in `stand` scenario with the case's mass, friction and one push of 0.1 s at t = 1 s,
run for 4 s; the map records whether the character fell, its steps and its recovery time,
and, per mass, friction and direction, the largest impulse it recovered from (with every
smaller one of the grid).
"""

import argparse
import itertools
import json
import math
import os
import sys

import footwork as fw

PUSH_START_S = 1.0
PUSH_DURATION_S = 0.1
DURATION_S = 4.0

FULL_GRID = {
    "mass_kg": [55.0, 70.0, 85.0, 100.0],
    "friction_coefficient": [0.4, 0.8],
    "direction_deg": [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0],
    "impulse_n_s": [30.0, 60.0, 90.0, 120.0, 150.0, 180.0, 210.0, 240.0],
}
SMALL_GRID = {
    "mass_kg": [60.0, 90.0],
    "friction_coefficient": [0.8],
    "direction_deg": [0.0, 90.0],
    "impulse_n_s": [60.0, 120.0, 180.0],
}


def case_scenario(mass_kg, friction_coefficient, direction_deg, impulse_n_s):
    """The `stand` scenario with this body, ground and push (direction 0 = +Z, the way the
    character faces; 90 = +X, its left)."""
    s = fw.Scenario.builtin("stand")
    force_n = impulse_n_s / PUSH_DURATION_S
    heading = math.radians(direction_deg)
    s.set("duration_s", DURATION_S)
    s.set("characters[0].mass_kg", mass_kg)
    s.set("characters[0].friction_coefficient", friction_coefficient)
    s.set(
        "characters[0].pushes",
        [
            {
                "force_n": [force_n * math.sin(heading), 0.0, force_n * math.cos(heading)],
                "start_s": PUSH_START_S,
                "duration_s": PUSH_DURATION_S,
            }
        ],
    )
    # The built-in's expectations (no step at all) are about standing unpushed: drop them.
    s.set("characters[0].expect", {})
    return s


def grid_cases(grid):
    """Every (mass, friction, direction, impulse) of the grid, in a fixed order."""
    keys = ["mass_kg", "friction_coefficient", "direction_deg", "impulse_n_s"]
    return [dict(zip(keys, values)) for values in itertools.product(*(grid[k] for k in keys))]


def push_map(grid, map=map):
    """Runs the grid with `map` and returns (cases with their outcome, the raw results)."""
    cases = grid_cases(grid)
    results = fw.sweep([case_scenario(**c) for c in cases], map=map)
    rows = []
    for c, r in zip(cases, results):
        character = r.summary["characters"][0]
        push = character["pushes"][0]
        rows.append(
            {
                **c,
                "fell": character["fell"],
                "steps": character["steps"],
                "recovery_time_s": push["recovery_time_s"],
                "distance_m": character["distance_m"],
            }
        )
    return rows, results


def largest_recovered(rows):
    """Per (mass, friction, direction): the largest impulse of the grid such that it and every
    smaller one were recovered from (no fall, back to standing still), N s; 0 when the
    smallest already was not (the definition of `footwork sweep`)."""
    by_key = {}
    for r in rows:
        key = (r["mass_kg"], r["friction_coefficient"], r["direction_deg"])
        by_key.setdefault(key, []).append(r)
    table = []
    for (m, f, d), cases in sorted(by_key.items()):
        largest = 0.0
        for c in sorted(cases, key=lambda c: c["impulse_n_s"]):
            if c["fell"] or c["recovery_time_s"] is None:
                break
            largest = c["impulse_n_s"]
        table.append(
            {"mass_kg": m, "friction_coefficient": f, "direction_deg": d, "largest_recovered_n_s": largest}
        )
    return table


def refuse_existing(path):
    """Exits with an error when `path` exists: the examples write only new files, never over
    someone else's."""
    if path and os.path.lexists(path):
        sys.exit(f"{sys.argv[0]}: --out {path}: the file exists; choose another name or move it away")


def write_new(path, data):
    """Writes `data` (bytes) into a new file at `path`, refusing an existing one."""
    try:
        with open(path, "xb") as f:
            f.write(data)
    except FileExistsError:
        refuse_existing(path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--address", help="Ray cluster address (default: start a local one)")
    parser.add_argument("--num-cpus", type=int, default=2, help="CPUs of the local cluster")
    parser.add_argument("--small", action="store_true", help="the small grid (12 cases)")
    parser.add_argument(
        "--check-serial",
        action="store_true",
        help="also run the grid with the built-in map and fail unless the results are identical",
    )
    parser.add_argument("--out", help="write the map as JSON to this new file (an existing one is refused)")
    args = parser.parse_args(argv)
    refuse_existing(args.out)

    import ray

    if args.address:
        ray.init(address=args.address)
    else:
        ray.init(num_cpus=args.num_cpus, include_dashboard=False)
    grid = SMALL_GRID if args.small else FULL_GRID
    try:
        rows, results = push_map(grid, map=fw.ray_map)
    finally:
        ray.shutdown()

    table = largest_recovered(rows)
    print(f"{len(rows)} cases on Ray; largest impulse recovered (N s):")
    print(f"{'mass_kg':>8} {'friction':>8} {'dir_deg':>8} {'impulse':>8}")
    for t in table:
        print(
            f"{t['mass_kg']:8.1f} {t['friction_coefficient']:8.2f} "
            f"{t['direction_deg']:8.1f} {t['largest_recovered_n_s']:8.1f}"
        )
    if args.out:
        text = json.dumps({"grid": grid, "cases": rows, "largest_recovered": table}, indent=2)
        write_new(args.out, text.encode())
        print(f"map written to {args.out}")
    if args.check_serial:
        serial_rows, serial_results = push_map(grid, map=map)
        same = serial_rows == rows and all(a == b for a, b in zip(results, serial_results))
        if not same:
            print("Ray and serial results differ", file=sys.stderr)
            return 1
        print(f"Ray and serial results identical: {len(rows)} cases")
    return 0


if __name__ == "__main__":
    sys.exit(main())
