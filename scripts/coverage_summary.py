#!/usr/bin/env python3
"""What a scripts/test run covered, printed at its end: the ISAs and backends
the detector suites ran on, the optional components (OpenCL device, MPI,
Python, the sanitizer lane, fuzzing) and every test that skipped itself.

  coverage_summary.py BACKENDS_JSON RELEASE_JUNIT [SAN_JUNIT ...]
with PYTEST_STATUS, SAN_STATUS (ok, failed, skipped: <why>) in the
environment. BACKENDS_JSON is `bfar backends --json`; the JUnit files are
ctest's --output-junit. Missing files are reported, never fatal."""
import json
import os
import re
import sys
import xml.etree.ElementTree as ET


def tests(path):
    """(name, status, skip message) of every test in a ctest JUnit file."""
    if not path or not os.path.exists(path):
        return None
    out = []
    for case in ET.parse(path).getroot().iter("testcase"):
        skipped = case.find("skipped")
        failed = case.find("failure")
        status = "skipped" if skipped is not None else "failed" if failed is not None else "passed"
        message = ""
        if skipped is not None:
            # GTEST_SKIP() << reason prints "file:line: Skipped" then the reason.
            output = (case.findtext("system-out") or "").splitlines()
            for i, text in enumerate(output[:-1]):
                if text.endswith(": Skipped"):
                    message = output[i + 1].strip()
                    break
        out.append((case.get("name", "?"), status, message))
    return out


def line(what, verdict):
    print(f"  {what:<22} {verdict}")


def count(cases, prefix):
    run = [c for c in cases if c[0].startswith(prefix)]
    passed = sum(1 for c in run if c[1] == "passed")
    return run, passed


def main():
    backends_path, release_path = sys.argv[1], sys.argv[2]
    san_paths = sys.argv[3:]
    print("\nCoverage of this run (scripts/test):")
    try:
        with open(backends_path) as f:
            backends = json.load(f)
    except (OSError, ValueError) as e:
        backends = {"compiled": []}
        line("backends", f"unknown (bfar backends --json failed: {e})")
    release = tests(release_path)
    if release is None:
        line("Release ctest", f"unknown: no {release_path}")
        release = []
    for b in backends["compiled"]:
        kind = "OpenCL" if b["name"] == "opencl" else "ISA " + b["name"]
        # Parameterized suites name their instance after the backend (".../avx2").
        ran = [c for c in release if re.search(r"[/.]" + b["name"] + r"(\b|$)", c[0])
               and c[1] != "skipped"]
        # The scalar backend is the oracle: every parity test runs it next to the
        # backend the test is named after, and ScalarOracle.* checks it on its own.
        oracle_of = [c for c in release if re.search(r"^ScalarOracle\.|Parity\.", c[0])
                     and c[1] != "skipped"] if b["name"] == "scalar" else []
        if not b["supported"]:
            line(kind, "SKIPPED: not supported on this machine (" + b["description"] + ")")
        elif oracle_of and not ran:
            line(kind, f"covered: the oracle of {len(oracle_of)} parity tests ({b['description']})")
        elif ran:
            line(kind, f"covered: {len(ran)} tests ran on it ({b['description']})")
        else:
            line(kind, "supported here, but no test named after it ran (" + b["description"] + ")")
    if not any(b["name"] == "opencl" for b in backends["compiled"]):
        line("OpenCL", "SKIPPED: not compiled in")
    mpi, passed = count(release, "GridMpi.")
    line("MPI", f"covered: {passed}/{len(mpi)} tests passed" if mpi
         else "SKIPPED: no GridMpi test ran (MPI not found at configure, or filtered out)")
    line("Python (pytest)", os.environ.get("PYTEST_STATUS", "unknown"))
    san = None
    for path in san_paths:  # the lane's main run, then its MPI run
        found = tests(path)
        if found is not None:
            san = (san or []) + found
    status = os.environ.get("SAN_STATUS", "unknown")
    if san is None:
        line("sanitizer lane", status)
        line("fuzz (short runs)", "SKIPPED with the sanitizer lane")
    else:
        suite = [c for c in san if not c[0].startswith("fuzz_")]
        fuzz = [c for c in san if c[0].startswith("fuzz_") and c[0] != "fuzz_seeds"]
        ok = lambda cs: sum(1 for c in cs if c[1] != "failed")
        line("sanitizer lane", f"{status}: {ok(suite)}/{len(suite)} tests under ASan+UBSan "
             "(consumer_* excluded: plain-flag builds cannot link ASan objects)")
        line("fuzz (short runs)", f"{status}: {ok(fuzz)}/{len(fuzz)} targets without a finding")
    skipped = [c for c in release if c[1] == "skipped"]
    print(f"  {'skipped tests':<22} {len(skipped)} in the Release lane" + (":" if skipped else ""))
    for name, _, message in skipped:
        print(f"    {name}" + (f": {message}" if message else ""))


if __name__ == "__main__":
    main()
