#!/usr/bin/env python3
"""Every top-level folder that holds C++ sources is in RADCAM_CODE_FOLDERS (the root
CMakeLists.txt), so that clang-format, the function-size ratchet and clang-tidy read it; and every
listed folder exists. Fails naming each folder.

  code_folders_test.py ROOT "core;sim;..."
"""
import os
import sys


def main():
    root, listed = sys.argv[1], [f for f in sys.argv[2].split(";") if f]
    problems = []
    for folder in sorted(os.listdir(root)):
        path = os.path.join(root, folder)
        if not os.path.isdir(path) or folder.startswith((".", "build", "out")):
            continue
        has_code = any(f.endswith((".cc", ".h")) for _, _, files in os.walk(path) for f in files)
        if has_code and folder not in listed:
            problems.append(f"{folder}/ holds C++ sources but is not in RADCAM_CODE_FOLDERS "
                            "(CMakeLists.txt): no guardrail reads it")
    for folder in listed:
        if not os.path.isdir(os.path.join(root, folder)):
            problems.append(f"{folder}/ is in RADCAM_CODE_FOLDERS but does not exist")
    for p in problems:
        print(p)
    print(f"{len(listed)} folders listed, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
