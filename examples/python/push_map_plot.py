# %% [markdown]
# # Push-recovery map
#
# Notebook-style (each `# %%` is a cell: open it in Jupyter with jupytext, or in VS Code, or
# run it as a script). It runs the push grid of `push_map_ray.py` (serially here; pass
# `--ray` to run each case as a Ray task on a local cluster) and plots, per body mass, the
# largest push impulse recovered from in each direction, as a polar plot.
#
#     python examples/python/push_map_plot.py --out push_map.png
#     python examples/python/push_map_plot.py --small --out push_map.png   # what make test runs

# %%
import argparse
import io
import math
import os
import sys

import matplotlib

if "ipykernel" not in sys.modules and not os.environ.get("DISPLAY"):
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import push_map_ray  # noqa: E402  (the grid and the case definition)

import footwork as fw  # noqa: E402

parser = argparse.ArgumentParser(description="Plot the push-recovery map.")
parser.add_argument("--small", action="store_true", help="the small grid")
parser.add_argument("--ray", action="store_true", help="run the cases on a local Ray cluster")
parser.add_argument("--out", default="push_map.png", help="the PNG to write (a new file: an existing one is refused)")
args, _ = parser.parse_known_args()
push_map_ray.refuse_existing(args.out)
grid = push_map_ray.SMALL_GRID if args.small else push_map_ray.FULL_GRID

# %% Run the grid.
if args.ray:
    import ray

    ray.init(num_cpus=2, include_dashboard=False)
    rows, _ = push_map_ray.push_map(grid, map=fw.ray_map)
    ray.shutdown()
else:
    rows, _ = push_map_ray.push_map(grid)
table = push_map_ray.largest_recovered(rows)
print(f"{len(rows)} cases run")

# %% Plot: one line per (mass, friction), radius = largest impulse recovered.
fig = plt.figure(figsize=(6, 6))
ax = fig.add_subplot(projection="polar")
ax.set_theta_zero_location("N")  # 0 deg = the way the character faces (+Z), up the page
ax.set_theta_direction(1)  # 90 deg = +X, the character's left, counter-clockwise
directions = sorted(set(grid["direction_deg"]))
for mass in grid["mass_kg"]:
    for friction in grid["friction_coefficient"]:
        radii = [
            next(
                t["largest_recovered_n_s"]
                for t in table
                if t["mass_kg"] == mass
                and t["friction_coefficient"] == friction
                and t["direction_deg"] == d
            )
            for d in directions
        ]
        theta = [math.radians(d) for d in directions]
        ax.plot(theta + theta[:1], radii + radii[:1], marker="o", label=f"{mass:.0f} kg, mu {friction}")
ax.set_title("Largest push recovered while standing (N s, 0.1 s pushes)")
ax.legend(loc="lower left", bbox_to_anchor=(-0.1, -0.15), fontsize=8)
fig.tight_layout()
png = io.BytesIO()
fig.savefig(png, format="png", dpi=100)
push_map_ray.write_new(args.out, png.getvalue())
print(f"plot written to {args.out}")
