"""Finding gilab's Python module: beside this add-on where `cmake --install` put both, where the
installer recorded it (install_location.py, written into the add-on's zip), on $GILAB_PYTHONPATH,
or already importable. Says exactly what is missing when it is none of these."""
import importlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def candidates():
    dirs = []
    env = os.environ.get("GILAB_PYTHONPATH")
    if env:
        dirs += env.split(os.pathsep)
    try:
        from . import install_location  # written by cmake --install into the zipped add-on
        dirs.append(install_location.PYTHON_DIR)
    except ImportError:
        pass
    # <prefix>/lib/gilab/blender/gilab_blender -> <prefix>/lib/gilab/python
    dirs.append(os.path.normpath(os.path.join(HERE, "..", "..", "python")))
    return dirs


def gilab_module():
    """The gilab module, or ImportError saying where it was looked for and why it failed."""
    tried = []
    for d in candidates():
        if d and os.path.isdir(d) and d not in sys.path:
            sys.path.append(d)
        tried.append(d)
    try:
        return importlib.import_module("gilab")
    except ImportError as e:
        raise ImportError(
            "gilab's Python module was not found (looked in %s and on sys.path; Blender's Python "
            "is %d.%d, and the module must be built for the same version): %s. Build gilab and "
            "run cmake --install, or set GILAB_PYTHONPATH to the folder holding gilab*.so"
            % (", ".join(tried) or "nowhere", sys.version_info[0], sys.version_info[1], e)) from e
