"""Runs the add-on's tests inside Blender, as ctest does:
    BLENDER_USER_SCRIPTS=DIR GILAB_PYTHONPATH=MODULE_DIR \
        blender -b --factory-startup --python tests/blender/run.py -- [pytest args]
DIR/addons/gilab_blender is the add-on (a link to blender/gilab_blender in the build); the
process exits with pytest's code."""
import os
import sys

import pytest

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
code = pytest.main(["-q", "-p", "no:cacheprovider", os.path.dirname(os.path.abspath(__file__))] + args)
sys.stdout.flush()
os._exit(int(code))
