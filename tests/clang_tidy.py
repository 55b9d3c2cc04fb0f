#!/usr/bin/env python3
"""Runs clang-tidy with the root .clang-tidy (the function-size ratchet) over radcam's own sources
in the rooms that do not parse libtorch's headers, two files at a time, and fails naming every
warning with its file and line.

  clang_tidy.py ROOT BUILD_DIR CLANG_TIDY "core;sim;..."   (the folders: RADCAM_CODE_FOLDERS)

The compile commands are BUILD_DIR/compile_commands.json without GCC's precompiled-header flags
(clang cannot read a GCC .gch). train/ and eval/, and the tests, are left out: parsing libtorch
takes about 20 s a file on 2 cores; tests/function_size.py checks them with the same thresholds.
"""
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import tempfile



def main():
    root, build = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    tidy = sys.argv[3] if len(sys.argv) > 3 else "clang-tidy"
    # tests/ stays out: it parses gtest and, in train/ and eval/'s tests, libtorch.
    rooms = [r for r in sys.argv[4].split(";") if r != "tests"] if len(sys.argv) > 4 else []
    with open(os.path.join(build, "compile_commands.json")) as f:
        db = json.load(f)
    files = []
    for entry in db:
        entry["command"] = re.sub(r"-include \S*cmake_pch\.hxx|-Winvalid-pch", "", entry["command"])
        rel = os.path.relpath(entry["file"], root)
        room = rel.split(os.sep)[0]
        # A file compiled with libtorch's include paths may parse its headers (through train/'s).
        if room in rooms and rel.endswith(".cc") and "torch" not in entry["command"]:
            files.append(entry["file"])
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "compile_commands.json"), "w") as f:
            json.dump(db, f)

        def run(path):
            p = subprocess.run([tidy, "-p", tmp, "--quiet", path], capture_output=True, text=True)
            lines = [l for l in p.stdout.splitlines() if "warning:" in l or "error:" in l]
            return path, p.returncode, lines

        failures = 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            for path, rc, lines in pool.map(run, sorted(files)):
                if rc != 0 or lines:
                    failures += 1
                    print("\n".join(lines) or f"{path}: clang-tidy exited with {rc}")
    print(f"clang-tidy: {len(files)} files, {failures} with findings")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
