"""The PEP 517 backend of `pip install .`: builds the module with CMake and packs a wheel.

It needs no package from PyPI (the machine may be offline). The build folder is
$OPAPACK_BUILD_DIR, else build-python/ in the source tree; ccache keeps a rebuild short. A new
folder is configured for the module alone; an existing one (the main build/) is only built, as
it is configured, after checking that it builds for this interpreter's Python version. The
wheel holds the package, the compiled module and share/opapack (data and models), and links the
system's libraries (LibTorch, Bullet, OpenCV, ...) as the build did.
"""

import base64
import hashlib
import os
import subprocess
import sys
import sysconfig
import zipfile

NAME = "opapack"
VERSION = "0.1.0"


def _source_root():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _tag():
    python = "cp%d%d" % sys.version_info[:2]
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "%s-%s-%s" % (python, python + sys.abiflags, platform)


def _cached_python(build_dir):
    cache = os.path.join(build_dir, "CMakeCache.txt")
    if not os.path.exists(cache):
        return None
    with open(cache) as f:
        for line in f:
            if line.startswith("Python_EXECUTABLE:"):
                return line.split("=", 1)[1].strip()
    return ""


def _build(build_dir):
    cached = _cached_python(build_dir)
    if cached is None:  # a new folder: only what the module needs
        configure = ["cmake", "-S", _source_root(), "-B", build_dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                     "-DOPAPACK_BUILD_PYTHON=ON", "-DOPAPACK_BUILD_TESTS=OFF", "-DOPAPACK_BUILD_BENCHMARKS=OFF",
                     "-DOPAPACK_BUILD_CLI=OFF", "-DPython_EXECUTABLE=" + sys.executable]
        subprocess.run(configure, check=True, stdout=sys.stderr)
    else:  # an existing build folder (OPAPACK_BUILD_DIR=build) is built as it is configured
        version = subprocess.run([cached or "python3", "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                                 capture_output=True, text=True).stdout.strip()
        if version != "%d.%d" % sys.version_info[:2]:
            raise RuntimeError("%s builds the module for Python %s (%s), not for this pip's Python %d.%d: use another "
                               "OPAPACK_BUILD_DIR" % (build_dir, version or "?", cached, *sys.version_info[:2]))
    subprocess.run(["cmake", "--build", build_dir, "--target", "opapack_python"], check=True, stdout=sys.stderr)


def _files(build_dir):
    """(path in the wheel, file on disk) of everything the wheel holds."""
    package = os.path.join(build_dir, "python", NAME)
    out = [(NAME + "/" + f, os.path.join(package, f)) for f in sorted(os.listdir(package))
           if f.endswith(".py") or f.endswith(".so")]
    source = _source_root()
    for folder in ("data", "models"):
        root = os.path.join(source, folder)
        for directory, _, names in sorted(os.walk(root, followlinks=True)):
            for name in sorted(names):
                path = os.path.join(directory, name)
                out.append((NAME + "/share/opapack/" + os.path.relpath(path, source).replace(os.sep, "/"), path))
    return out


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (arcname, digest, len(data))


def _metadata():
    return ("Metadata-Version: 2.1\nName: %s\nVersion: %s\nSummary: Object-property-aware robotic bin packing\n"
            "Requires-Python: >=3.9\n" % (NAME, VERSION))


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    build_dir = os.environ.get("OPAPACK_BUILD_DIR") or os.path.join(_source_root(), "build-python")
    _build(os.path.abspath(build_dir))
    tag = _tag()
    wheel_name = "%s-%s-%s.whl" % (NAME, VERSION, tag)
    dist_info = "%s-%s.dist-info" % (NAME, VERSION)
    records = []
    with zipfile.ZipFile(os.path.join(wheel_directory, wheel_name), "w", zipfile.ZIP_DEFLATED) as wheel:
        def add(arcname, data):
            wheel.writestr(arcname, data)
            records.append(_record_line(arcname, data))

        for arcname, path in _files(os.path.abspath(build_dir)):
            with open(path, "rb") as f:
                add(arcname, f.read())
        add(dist_info + "/METADATA", _metadata().encode())
        add(dist_info + "/WHEEL", ("Wheel-Version: 1.0\nGenerator: opapack build_backend\nRoot-Is-Purelib: false\n"
                                   "Tag: %s\n" % tag).encode())
        add(dist_info + "/top_level.txt", (NAME + "\n").encode())
        records.append(dist_info + "/RECORD,,")
        wheel.writestr(dist_info + "/RECORD", "\n".join(records) + "\n")
    return wheel_name


def get_requires_for_build_wheel(config_settings=None):
    return []
