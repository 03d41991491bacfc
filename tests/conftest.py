"""The fixtures of the tests that drive the binary: the thicket program ($THICKET, which ctest sets, else
this checkout's build), the repository root, and whether the long validate variant is asked for
($THICKET_VALIDATE=1)."""
import os

import pytest

from thicket_tools import default_binary


@pytest.fixture
def thicket():
    return default_binary()


@pytest.fixture
def root():
    return os.path.dirname(os.path.dirname(os.path.realpath(__file__)))


@pytest.fixture
def validate():
    return os.environ.get("THICKET_VALIDATE") == "1"
