#!/usr/bin/env python3
"""The function-size ratchet: no function of radcam's C++ longer than 150 lines or with more than
7 parameters, except the ones listed in function_size_allowlist.txt, which may shrink but not
grow. Fails naming each offender with its file, line, length and parameters.

  function_size.py ROOT [--folders "core;sim;..."] [--write]
      --folders: the code folders to read (CMake passes RADCAM_CODE_FOLDERS, the one list of
                 rooms every guardrail uses); without it every top-level folder but build*/out
      --write:   rewrites the allowlist to today's offenders

Reads clang-formatted code (Google style), .cc and .h files alike: a free definition starts at
column 0 and its body ends at the next line that is exactly "}"; a member function defined in a
class body starts at the class's member indent and ends at the next line of that indent that is
exactly "}" (it is named Class::Function). Lambdas count with their enclosing function, as
clang-tidy's readability-function-size counts them.
"""
import os
import re
import sys

MAX_LINES = 150
MAX_PARAMS = 7
NOT_FUNCTIONS = re.compile(r"^(namespace|class|struct|enum|union|extern|using|typedef|#|//)")


def parameters(signature):
    """Top-level commas between the signature's outermost parentheses, plus one."""
    start = signature.find("(")
    if start < 0:
        return 0
    depth, commas, inside = 0, 0, ""
    for ch in signature[start:]:
        if ch in "(<[{":
            depth += 1
        elif ch in ")>]}":
            depth -= 1
            if depth == 0:
                break
        elif ch == "," and depth == 1:
            commas += 1
        if depth >= 1:
            inside += ch
    return 0 if inside.strip("( ") in ("", "void") else commas + 1


CLASS = re.compile(r"^( *)(?:template <.*> )?(?:class|struct|union) +(\w+)[^;()]*\{$")
NOT_MEMBERS = re.compile(r"^(public:|private:|protected:|using|typedef|friend|static_assert|"
                         r"enum|class|struct|union|return|#|//)")


def code(line):
    """The line without its trailing comment (clang-format puts spaces before one)."""
    return re.sub(r"(^|\s)//.*$", "", line).rstrip()


def definition(lines, i, indent, prefix):
    """The function whose signature starts at lines[i] with `indent` spaces: (name, first line,
    length, parameters, last line), or None where lines[i] starts no definition. The signature
    runs to the first line ending in "{" (a definition) or in ";" or "}" (a declaration, or a
    definition on one line, which no limit can catch)."""
    j = i
    while j < len(lines) and not code(lines[j]).endswith(("{", ";", "}")):
        j += 1
    if j >= len(lines) or not code(lines[j]).endswith("{"):
        return None
    close = " " * indent + "}"
    end = j + 1
    while end < len(lines) and lines[end] != close:
        end += 1
    name = re.match(r"[^(]*?([\w:~]+(?:<[^(]*>)?)\s*\(", lines[i])
    return (prefix + (name.group(1) if name else lines[i].strip()[:40]), i + 1, end - i + 1,
            parameters(" ".join(lines[i:j + 1])), end)


def functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and "(" in code(line) and not NOT_FUNCTIONS.match(line):
            found = definition(lines, i, 0, "")
            if found:
                yield found[:4]
                i = found[4]
        i += 1
    # Member functions defined in class bodies, at any depth (nested and local classes too).
    for k, line in enumerate(lines):
        head = CLASS.match(line)
        if not head:
            continue
        indent = len(head.group(1)) + 2
        close = head.group(1) + "};"
        i = k + 1
        while i < len(lines) and lines[i] != close:
            member = lines[i]
            if (len(member) > indent and member[:indent].isspace() and member[indent] != " " and
                    "(" in code(member) and not NOT_MEMBERS.match(member[indent:])):
                found = definition(lines, i, indent, head.group(2) + "::")
                if found:
                    yield found[:4]
                    i = found[4]
            i += 1


def main():
    root = sys.argv[1]
    if "--folders" in sys.argv:
        rooms = sys.argv[sys.argv.index("--folders") + 1].split(";")
    else:
        rooms = sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)) and
                       not d.startswith((".", "build", "out")))
    allow_path = os.path.join(root, "tests", "function_size_allowlist.txt")
    allowed = {}
    if os.path.exists(allow_path):
        for entry in open(allow_path, encoding="utf-8"):
            entry = entry.split("#")[0].split()
            if len(entry) == 3:
                allowed[entry[0]] = (int(entry[1]), int(entry[2]))
    offenders, problems = [], []
    for room in rooms:
        for folder, _, files in os.walk(os.path.join(root, room)):
            for f in sorted(files):
                if not f.endswith((".cc", ".h")):
                    continue
                path = os.path.join(folder, f)
                rel = os.path.relpath(path, root)
                for name, line, length, params in functions(path):
                    if length <= MAX_LINES and params <= MAX_PARAMS:
                        continue
                    key = rel + ":" + name
                    offenders.append((key, length, params))
                    limit = allowed.get(key)
                    if limit is None:
                        problems.append(f"{rel}:{line}: {name}: {length} lines, {params} parameters "
                                        f"(at most {MAX_LINES} and {MAX_PARAMS}; split it)")
                    elif length > limit[0] or params > limit[1]:
                        problems.append(f"{rel}:{line}: {name}: grew to {length} lines, {params} "
                                        f"parameters (allowlisted at {limit[0]}, {limit[1]})")
    if "--write" in sys.argv:
        with open(allow_path, "w", encoding="utf-8") as out:
            out.write("# Functions over 150 lines or 7 parameters when the ratchet began "
                      "(tests/function_size.py):\n# they may shrink, not grow. FILE:FUNCTION "
                      "LINES PARAMETERS\n")
            worst = {}
            for key, length, params in offenders:  # overloads share a key: their largest figures
                old = worst.get(key, (0, 0))
                worst[key] = (max(old[0], length), max(old[1], params))
            for key, (length, params) in sorted(worst.items()):
                out.write(f"{key} {length} {params}\n")
        return 0
    for p in problems:
        print(p)
    print(f"{len(offenders)} functions over the limits, all allowlisted and none grown"
          if not problems else f"{len(problems)} function(s) over the limits")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
