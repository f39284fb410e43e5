"""The Python package's tests (make test-python). They import the package
from python/ in this repository and load the library SEWERRT_LIBRARY names
(the Makefile sets it to the build's), else the one beside the package
(build/libsewerrt.so.0). SEWERRT_BIN names the program (default
build/sewerrt), SEWERRT_BUILD the build folder (default build)."""
import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir, os.pardir))
sys.path.insert(0, os.path.join(ROOT, "python"))
# absolute, for the programs the tests run in other folders
if os.environ.get("SEWERRT_LIBRARY"):
    os.environ["SEWERRT_LIBRARY"] = os.path.abspath(os.environ["SEWERRT_LIBRARY"])

BUILD = os.path.abspath(os.environ.get("SEWERRT_BUILD", os.path.join(ROOT, "build")))
BIN = os.path.abspath(os.environ.get("SEWERRT_BIN", os.path.join(BUILD, "sewerrt")))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def program():
    return BIN


@pytest.fixture
def thesis():
    """scenes/thesis.json, the thesis's comparison scene, rendered small."""
    import sewerrt
    with sewerrt.Scene.load(os.path.join(ROOT, "scenes", "thesis.json")) as scene:
        scene.settings.update(width=64, height=48)
        yield scene
