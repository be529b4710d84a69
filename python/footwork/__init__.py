"""footwork: physics-based biped stepping (an inverted pendulum whose legs are held by contact
impulses, after Kenwright), for balance, gait and push-recovery studies.

- ``builtins()``: the names of the built-in scenarios.
- ``Scenario``: ``Scenario.builtin(name)``, ``Scenario.from_toml(text)``,
  ``Scenario.from_file(path)``; ``scenario.set("characters[0].mass_kg", 80.0)`` validated as a
  file is; ``scenario.run()`` -> ``RunResult``; ``scenario.world()`` -> ``World``.
- ``RunResult``: ``.summary`` (summary.json as a dict), ``.trajectory`` (numpy columns of
  trajectory.csv, every character), ``.poses()``, ``.write(dir)`` (the ``footwork`` command's files).
- ``World``: a live world; commands, pushes, ``step(n)`` without the GIL, ``state()`` and
  ``poses()`` as numpy arrays over every character; ``bind_rig(character)`` (a ``.glb``,
  ``.gltf`` or ``.bvh`` by path or bytes) and ``rig_pose(id)``: the pose on a user's rig, in
  its own bones, as numpy arrays.
- ``sample_rig(naming, format)``: a skinned humanoid character made in code (Mixamo, Rigify,
  Unreal, VRM, CMU or footwork names) as a file's bytes, for tests and demos.
- ``GAITS``: ``("standing", "walking", "running")``, the names of ``state()["gait"]``'s codes
  (``trajectory["gait"]`` has the names themselves).
- ``CODES``: every code of the state and events by name (``CODES["phase"]["flight"]``), the
  same as the C library's and the viewer's.
- ``sweep(scenarios, map=map)``: many runs with any map (``map``,
  ``ProcessPoolExecutor().map``, ``ray_map``); the same results whichever map.
- Errors: ``ScenarioError`` (a ``ValueError`` with ``line``, ``column``, ``field``, ``value``,
  ``allowed``), ``ParameterError`` (a ``ValueError`` with ``field``, ``value``, ``allowed``: a
  character parameter by the caller's name), ``SimulationError``; NaN or infinite inputs raise
  ``ValueError``, a parameter that is not a number ``TypeError``.
"""

from ._footwork import (
    CODES,
    GAITS,
    ParameterError,
    RunResult,
    Scenario,
    ScenarioError,
    SimulationError,
    World,
    builtins,
    sample_rig,
)
from ._sweep import ray_map, sweep

__all__ = [
    "CODES",
    "GAITS",
    "ParameterError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "SimulationError",
    "World",
    "builtins",
    "ray_map",
    "sample_rig",
    "sweep",
]
