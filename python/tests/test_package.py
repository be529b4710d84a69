"""The installed package: one stable-ABI wheel for every CPython >= 3.9."""

from importlib import metadata

import footwork as fw


def test_the_installed_wheel_is_abi3_for_cpython_3_9_and_later():
    dist = metadata.distribution("footwork")
    wheel = next(f for f in dist.files if f.name == "WHEEL")
    tags = [line.split(":", 1)[1].strip() for line in wheel.read_text().splitlines() if line.startswith("Tag:")]
    assert tags and all(t.startswith("cp39-abi3-") for t in tags), tags
    assert dist.metadata["Requires-Python"] == ">=3.9"


def test_the_public_names():
    for name in fw.__all__:
        assert getattr(fw, name).__doc__, name
    assert issubclass(fw.ScenarioError, ValueError)
    assert issubclass(fw.SimulationError, RuntimeError)
