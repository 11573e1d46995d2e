#!/usr/bin/env python3
"""Writes bfar/_bfar.pyi: nanobind's stubgen on the installed bfar._bfar, with
the NumPy array types the bindings return as plain objects spelled out, and
the exception classes (made at run time, see src/errors.cpp) declared.

    python python/tools/make_stubs.py [OUTPUT]     (default: python/bfar/_bfar.pyi)

tests/test_stubs.py checks that the committed stub is what this writes."""

import pathlib
import re
import sys

from nanobind.stubgen import StubGen

import bfar._bfar as module

ARRAY = "numpy.typing.NDArray[Any]"
# (class, attribute) -> type, for attributes stubgen can only call `object`.
TYPES = {
    **{("Detections", n): ARRAY for n in ("mask", "azimuth", "bin", "value")},
    **{("Detections", n): f"{ARRAY} | None" for n in ("range_m", "threshold", "noise")},
    **{("Scan", n): ARRAY for n in ("data", "timestamps_us", "angles_rad", "valid")},
    **{("Sequence", n): ARRAY for n in ("stamps_us", "relative_poses", "absolute_poses")},
}
SCAN_IN = f"{ARRAY} | Scan"
EXCEPTIONS = '''
class Error(Exception): ...
class ConfigError(Error, ValueError):
    field: str
    value: str
    reason: str
class InputError(Error, ValueError): ...
class IoError(Error, OSError):
    problem: str
class FileNotFound(IoError, FileNotFoundError): ...
class BackendError(Error, RuntimeError): ...
'''


def stub_text() -> str:
    gen = StubGen(module)
    gen.put(module)
    text = gen.get()
    # The exceptions' __module__ is "bfar": stubgen imports them from there.
    text = re.sub(r"from bfar import \([^)]*\)\n", "", text)
    lines, cls = [], None
    for line in text.splitlines():
        m = re.match(r"class (\w+)", line)
        if m:
            cls = m.group(1)
        elif line and not line.startswith((" ", "@", "#")):
            cls = None
        m = re.match(r"(\s+def (\w+)\(self\) -> )object(:.*)", line)
        if m and (cls, m.group(2)) in TYPES:
            line = m.group(1) + TYPES[(cls, m.group(2))] + m.group(3)
        line = line.replace("scan: object", f"scan: {SCAN_IN}")
        line = line.replace("scans: object", f"scans: {ARRAY} | _Sequence[{SCAN_IN}]")
        line = line.replace("detector: object | None", "detector: Detector | None")
        line = line.replace("sequence: object", "sequence: str | os.PathLike | Sequence")
        lines.append(line)
    docstring, rest = "\n".join(lines).split("\n", 1)  # stubgen writes a one-line docstring
    text = re.sub(r"\n{3,}", "\n\n", rest).strip()
    imports = "from typing import Any\n\nimport numpy\nimport numpy.typing\n"
    return f"{docstring}\n\n{imports}{text}\n{EXCEPTIONS}"


if __name__ == "__main__":
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[1] / "bfar" / "_bfar.pyi")
    out.write_text(stub_text())
