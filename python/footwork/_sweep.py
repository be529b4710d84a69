"""Running many scenarios with any map-like callable: the built-in ``map``,
``concurrent.futures.ProcessPoolExecutor().map``, or ``ray_map`` (one Ray task per case).
Each case is simulated by the same deterministic code, so the results are the same whichever
map runs them; scenarios and results pickle to travel to workers and back."""

from ._footwork import RunResult, Scenario


def run_case(scenario):
    """Runs one scenario and returns its ``RunResult`` (the function each map applies)."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"sweep cases must be footwork.Scenario, not {type(scenario).__name__}")
    return scenario.run()


def sweep(scenarios, map=map):
    """Runs every scenario of ``scenarios`` and returns their ``RunResult`` in the same order.

    ``map`` is any callable with the signature of the built-in ``map`` (``map(fn, items)``
    returning an iterable of results in order): ``map`` itself (serial, the default),
    ``ProcessPoolExecutor().map``, ``footwork.ray_map``, or a cluster scheduler's.
    """
    cases = list(scenarios)
    for i, s in enumerate(cases):
        if not isinstance(s, Scenario):
            raise TypeError(
                f"sweep case {i} is a {type(s).__name__}, not a footwork.Scenario"
            )
    results = list(map(run_case, cases))
    if len(results) != len(cases):
        raise RuntimeError(f"the map returned {len(results)} results for {len(cases)} cases")
    for i, r in enumerate(results):
        if not isinstance(r, RunResult):
            raise TypeError(f"the map returned a {type(r).__name__} for case {i}")
    return results


def ray_map(fn, items, *, num_cpus=1):
    """``map(fn, items)`` with each item a Ray task (``num_cpus`` each), results in order.

    Uses the Ray cluster this process is connected to: call ``ray.init(num_cpus=2)`` for a
    local one or ``ray.init(address="ray://host:10001")`` for a real one first (if none is,
    Ray starts a local one, as any first Ray call does).
    """
    import ray

    task = ray.remote(num_cpus=num_cpus)(fn)
    return ray.get([task.remote(item) for item in items])
