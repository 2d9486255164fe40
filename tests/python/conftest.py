"""pytest fixtures for the Python module's tests (tests/python/test_*.py other than the tools').

The module is imported from TANGENT_PYTHONPATH (ctest sets it to the build tree's python/ folder,
the install test to an installed dist-packages), else from build/python beside the sources.
"""
import os
import sys

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED = os.path.abspath(os.path.join(REPO, "..", "shared"))
_module_dir = os.environ.get("TANGENT_PYTHONPATH", os.path.join(REPO, "build", "python"))
if _module_dir not in sys.path:
    sys.path.insert(0, _module_dir)

import tangent  # noqa: E402

FR3 = os.path.join(REPO, "data", "robots", "fr3", "fr3.yaml")
IIWA = os.path.join(REPO, "data", "robots", "iiwa14", "iiwa14.yaml")
FR3_FILTER = os.path.join(REPO, "data", "filters", "pick_fr3.yaml")
IIWA_FILTER = os.path.join(REPO, "data", "filters", "air_hockey_iiwa14.yaml")
FR3_TABLETOP = os.path.join(REPO, "data", "replay", "fr3_tabletop.yaml")
AIR_HOCKEY = os.path.join(REPO, "data", "replay", "air_hockey.yaml")
FR3_Q0 = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
IIWA_Q0 = [0.3291, 1.416, 0.5264, -0.5442, -0.7982, 0.6595, -0.2795]


def data(*parts):
    return os.path.join(REPO, "data", *parts)


def module_env():
    """The environment for a subprocess that imports tangent as these tests do."""
    env = dict(os.environ)
    env["PYTHONPATH"] = _module_dir + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


@pytest.fixture
def fr3_filter():
    return tangent.Filter(FR3, FR3_TABLETOP, config=FR3_FILTER)


@pytest.fixture
def fr3():
    return tangent.RobotModel(FR3)
