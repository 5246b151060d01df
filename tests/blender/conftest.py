"""Blender's headless tests run inside Blender (tests/blender/run.py starts pytest there): each
test starts from an empty scene with the add-on enabled."""
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))


@pytest.fixture(autouse=True)
def empty_scene():
    import scene_kit
    scene_kit.fresh()
    yield
