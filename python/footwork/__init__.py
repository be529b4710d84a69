"""footwork: physics-based biped stepping (inverted pendulum + impulse-constrained legs).

Scenarios (``Scenario``), their runs (``Scenario.run()`` -> ``RunResult``), live worlds
(``World``) as numpy arrays, and sweeps over many scenarios with any map (``sweep``,
``ray_map``). See python/README.md.
"""

from ._footwork import Scenario, ScenarioError, SimulationError, builtins

__all__ = ["Scenario", "ScenarioError", "SimulationError", "builtins"]
