"""The examples in examples/python, run as a user runs them."""

import json
import os
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"


def run(args, tmp_path, **env):
    return subprocess.run(
        [sys.executable, *map(str, args)],
        cwd=tmp_path,
        env={**os.environ, **env},
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_push_map_on_ray_equals_the_serial_run(tmp_path):
    out = tmp_path / "map.json"
    p = run([EXAMPLES / "push_map_ray.py", "--small", "--check-serial", "--out", out], tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "Ray and serial results identical: 12 cases" in p.stdout
    data = json.loads(out.read_text())
    assert len(data["cases"]) == 12
    # Pushed forward, the heavier body recovers from more (the same impulse is a smaller
    # velocity change), and no body recovers from more sideways than forwards.
    limit = {
        (t["mass_kg"], t["direction_deg"]): t["largest_recovered_n_s"]
        for t in data["largest_recovered"]
    }
    assert limit[(90.0, 0.0)] >= limit[(60.0, 0.0)]
    assert limit[(60.0, 90.0)] <= limit[(60.0, 0.0)]


def test_the_plot_example_writes_a_non_blank_png(tmp_path):
    import matplotlib.image as image
    import numpy as np

    out = tmp_path / "push_map.png"
    p = run([EXAMPLES / "push_map_plot.py", "--small", "--out", out], tmp_path, MPLBACKEND="Agg")
    assert p.returncode == 0, p.stdout + p.stderr
    assert out.is_file() and out.stat().st_size > 10_000
    pixels = image.imread(out)
    # Not one colour: lines and text on the background.
    assert pixels.ndim == 3 and pixels.shape[0] >= 400
    assert np.std(pixels[..., :3]) > 0.05
    colours = np.unique(pixels[..., :3].reshape(-1, 3).round(2), axis=0)
    assert len(colours) > 20


def test_the_examples_refuse_an_existing_out_file_and_leave_it(tmp_path):
    mine = tmp_path / "mine.txt"
    mine.write_text("my own file")
    for example in ("push_map_ray.py", "push_map_plot.py"):
        p = run([EXAMPLES / example, "--small", "--out", mine], tmp_path, MPLBACKEND="Agg")
        assert p.returncode != 0, example
        assert f"--out {mine}: the file exists" in p.stderr, p.stderr
        assert mine.read_text() == "my own file"
    assert sorted(f.name for f in tmp_path.iterdir()) == ["mine.txt"]
