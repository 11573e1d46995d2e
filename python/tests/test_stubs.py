import importlib.util
import pathlib

import pytest

import bfar._bfar

STUB = pathlib.Path(__file__).resolve().parents[1] / "bfar" / "_bfar.pyi"
TOOL = STUB.parents[1] / "tools" / "make_stubs.py"


def test_stub_is_current():
    pytest.importorskip("nanobind.stubgen")
    spec = importlib.util.spec_from_file_location("make_stubs", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    assert tool.stub_text() == STUB.read_text(), "run python/tools/make_stubs.py"


def test_stub_names_every_public_binding():
    text = STUB.read_text()
    for name in dir(bfar._bfar):
        if not name.startswith("_"):
            assert f"def {name}(" in text or f"class {name}" in text, name
