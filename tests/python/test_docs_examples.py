"""Every ```python block of docs/python.md and docs/service.md runs as written (each file's
blocks in order, in one namespace). The service examples talk to port 8787; here they are sent
to a server started on a free port."""

import os
import re

import pytest

DOCS = os.path.join(os.path.dirname(__file__), "..", "..", "docs")


def python_blocks(name):
    with open(os.path.join(DOCS, name)) as f:
        blocks = re.findall(r"^```python\n(.*?)^```", f.read(), flags=re.S | re.M)
    assert blocks, name + " has no python example"
    return blocks


def run_blocks(blocks, name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__docs__"}
    for i, block in enumerate(blocks):
        try:
            exec(compile(block, "%s, python block %d" % (name, i + 1), "exec"), namespace)
        except Exception as e:
            pytest.fail("%s, python block %d: %s: %s" % (name, i + 1, type(e).__name__, e))


def test_python_md_examples_run(tmp_path, monkeypatch):
    run_blocks(python_blocks("python.md"), "python.md", tmp_path, monkeypatch)


def test_service_md_examples_run(server, tmp_path, monkeypatch):
    blocks = [b.replace("8787", str(server.port)) for b in python_blocks("service.md")]
    run_blocks(blocks, "service.md", tmp_path, monkeypatch)
