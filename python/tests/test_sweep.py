"""sweep(): the same results whichever map runs the cases (serial, processes, Ray)."""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import pytest

import footwork as fw


def cases():
    """Four short standing cases: two masses x two forward pushes, one of which fells."""
    out = []
    for mass in (60.0, 90.0):
        for force in (400.0, 4000.0):
            s = fw.Scenario.builtin("stand")
            s.set("duration_s", 3.0)
            s.set("characters[0].mass_kg", mass)
            s.set(
                "characters[0].pushes",
                [{"force_n": [0.0, 0.0, force], "start_s": 0.5, "duration_s": 0.1}],
            )
            out.append(s)
    return out


@pytest.fixture(scope="module")
def serial():
    return fw.sweep(cases())


def test_serial_sweep_runs_every_case_in_order(serial):
    assert len(serial) == 4
    masses = [r.scenario.get("characters[0].mass_kg") for r in serial]
    assert masses == [60.0, 60.0, 90.0, 90.0]
    fell = [r.summary["fell"] for r in serial]
    # 40 N s is recovered at either mass; 400 N s (6.7 m/s on 60 kg) fells the light one.
    assert fell[0] is False and fell[2] is False and fell[1] is True
    assert serial == fw.sweep(cases(), map=map)


def test_a_process_pool_gives_the_same_results(serial):
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        pooled = fw.sweep(cases(), map=pool.map)
    assert pooled == serial


def test_ray_tasks_give_the_same_results(serial):
    import ray  # installed by scripts/test-python.sh (python/requirements-test.txt)

    ray.init(num_cpus=2, include_dashboard=False)
    try:
        on_ray = fw.sweep(cases(), map=fw.ray_map)
    finally:
        ray.shutdown()
    assert on_ray == serial
    for a, b in zip(on_ray, serial):
        assert a.summary["characters"] == b.summary["characters"]


def test_sweep_rejects_what_is_not_a_scenario():
    with pytest.raises(TypeError, match="case 1"):
        fw.sweep([fw.Scenario.builtin("stand"), "stand"])
