"""opapack: object-property-aware robotic bin packing, from Python (docs/python.md).

    import opapack
    result = opapack.pack("hm", subset="kitchen", seed=7)       # what `opapack pack --out` writes
    env = opapack.Env(subset="kitchen", seed=7)                 # the Gymnasium API
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(opapack.Planner("hm").decide(env))

Errors are the classes of opapack._errors, re-exported here: UsageError and InputError (both
ValueError), OutputError, UnavailableError and InternalError, all opapack.Error.
"""

import glob as _glob
import os as _os
import sys as _sys


def _use_debian_numpy_if_missing():
    # The arrays the module returns need numpy. An interpreter without one of its own (pyenv's,
    # on a Debian machine) may use Debian's python3-numpy when it is built for the same CPython.
    try:
        import numpy  # noqa: F401
        return
    except ImportError:
        pass
    debian = "/usr/lib/python3/dist-packages"
    tag = "cpython-%d%d" % _sys.version_info[:2]
    if _glob.glob(_os.path.join(debian, "numpy", "core", "_multiarray_umath.%s-*.so" % tag)):
        _sys.path.append(debian)


_use_debian_numpy_if_missing()

from . import _opapack  # noqa: E402
from ._errors import Error, InputError, InternalError, OutputError, UnavailableError, UsageError  # noqa: E402,F401
from ._opapack import Catalog, Env, Planner, evaluate, methods, pack, recognize  # noqa: E402,F401

__version__ = _opapack.__version__
commit = _opapack.commit

# The data and models of this copy: a pip-installed package carries share/opapack inside it, a
# build tree has it two folders up (<build>/share/opapack).
_here = _os.path.dirname(_os.path.abspath(__file__))
for _share in (_os.path.join(_here, "share", "opapack"), _os.path.join(_here, "..", "..", "share", "opapack")):
    if _os.path.isdir(_share):
        _opapack._set_share_hint(_os.path.normpath(_share))
        break

__all__ = ["Catalog", "Env", "Planner", "pack", "evaluate", "recognize", "methods", "Error", "UsageError", "InputError",
           "OutputError", "UnavailableError", "InternalError", "__version__", "commit"]
