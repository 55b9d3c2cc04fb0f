#!/usr/bin/env python3
"""tests/function_size.py on a made-up tree: it finds a long free function, a long member
function defined in a class body (a header's, a nested struct's), a member with too many
parameters, and is not fooled by parentheses in trailing comments; an allowlisted function may
shrink but not grow.

  function_size_test.py TESTS_DIR
"""
import os
import subprocess
import sys
import tempfile

BODY = "".join(f"    x += {k};\n" for k in range(150))

HEADER = f"""// A made-up header.
namespace radcam {{

struct Options {{
  double margin = 0.5;  // probability in (0, 1)
  int count = 3;        // at least (1)

  void Short() {{ margin = 1; }}
  int LongInline() {{
    int x = 0;
{BODY}    return x;
  }}

  struct Nested {{
    int Deep(int a, int b, int c, int d, int e, int f, int g, int h) {{
      return a + b + c + d + e + f + g + h;
    }}
  }};
}};

}}  // namespace radcam
"""

SOURCE = f"""// A made-up source.
namespace radcam {{

int LongFree() {{
  int x = 0;
{BODY.replace("    ", "  ")}  return x;
}}

int Shrunk() {{
  return 1;
}}

}}  // namespace radcam
"""


def run(script, root):
    p = subprocess.run([sys.executable, script, root], capture_output=True, text=True)
    return p.returncode, p.stdout


def main():
    script = os.path.join(sys.argv[1], "function_size.py")
    failures = []
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "core", "src"))
        os.makedirs(os.path.join(root, "tests"))
        with open(os.path.join(root, "core", "src", "made_up.h"), "w") as f:
            f.write(HEADER)
        with open(os.path.join(root, "core", "src", "made_up.cc"), "w") as f:
            f.write(SOURCE)
        rc, out = run(script, root)
        expected = ["core/src/made_up.h:9: Options::LongInline: 154 lines",
                    "core/src/made_up.h:165: Nested::Deep: 3 lines, 8 parameters",
                    "core/src/made_up.cc:4: LongFree: 154 lines"]
        for line in expected:
            if line not in out:
                failures.append(f"not reported: {line!r}")
        if rc == 0:
            failures.append("exited 0 with functions over the limits")
        if "Options::Short" in out or "margin" in out or "count" in out:
            failures.append("reported a one-line member or a data member:\n" + out)
        if "3 function(s) over the limits" not in out:
            failures.append("did not count exactly 3 offenders:\n" + out)

        # Allowlisted: the same figures pass, one line more fails.
        with open(os.path.join(root, "tests", "function_size_allowlist.txt"), "w") as f:
            f.write("core/src/made_up.h:Options::LongInline 154 1\n"
                    "core/src/made_up.h:Nested::Deep 3 8\n"
                    "core/src/made_up.cc:LongFree 153 1\n")
        rc, out = run(script, root)
        if rc == 0 or "LongFree: grew to 154 lines" not in out or "LongInline" in out:
            failures.append("the allowlist was not applied as a ratchet:\n" + out)
    for f in failures:
        print("FAIL:", f)
    print("ok: function_size.py" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
