"""Shared fixtures of the Python suite. ctest runs it with PYTHONPATH=<build>/python and
OPAPACK_BIN=<build>/opapack (tests/CMakeLists.txt); run by hand the same way:
PYTHONPATH=build/python OPAPACK_BIN=build/opapack python3 -m pytest tests/python
"""

import os
import re
import signal
import subprocess

import pytest


@pytest.fixture(scope="session")
def opapack_bin():
    path = os.environ.get("OPAPACK_BIN", "")
    if not os.path.exists(path):
        pytest.skip("OPAPACK_BIN does not name the opapack command")
    return path


@pytest.fixture(scope="session")
def catalog():
    import opapack
    return opapack.Catalog()


class Server:
    """`opapack serve` on a free loopback port, stopped with SIGTERM."""

    def __init__(self, opapack_bin):
        self.process = subprocess.Popen([opapack_bin, "serve", "--port", "0", "--threads", "2"], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)
        line = self.process.stdout.readline()
        found = re.search(r"listening on http://127\.0\.0\.1:(\d+)", line)
        if not found:
            self.process.kill()
            raise AssertionError("opapack serve did not start: %r %r" % (line, self.process.stderr.read()))
        self.port = int(found.group(1))

    def stop(self):
        self.process.send_signal(signal.SIGTERM)
        out, _ = self.process.communicate(timeout=60)
        return self.process.returncode, out


@pytest.fixture
def server(opapack_bin):
    s = Server(opapack_bin)
    yield s
    if s.process.poll() is None:
        s.process.kill()
        s.process.wait()
