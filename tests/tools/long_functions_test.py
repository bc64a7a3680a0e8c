#!/usr/bin/env python3
"""tools/long_functions.py on synthetic C++: which functions it flags, and its exit status.

Usage: long_functions_test.py SOURCE_DIR   (exit 0 when every case holds)
"""

import os
import subprocess
import sys
import tempfile


def function(name, lines, header="int {name}(int x) {{", reason=None):
    """A function of exactly `lines` lines, header and closing brace included; its body holds
    braces in strings, comments and a lambda, which must not end it early."""
    body = ['  const char* s = "}";  // }', "  auto f = [](int y) { return y; };"]
    body += ["  x += f(1);"] * (lines - 2 - len(body))
    text = ([f"// Long function: {reason}"] if reason else []) + [header.format(name=name)]
    return "\n".join(text + body + ["}"]) + "\n"


def run(script, *args):
    done = subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
    return done.returncode, done.stdout


def main():
    script = os.path.join(sys.argv[1], "tools", "long_functions.py")
    failures = []

    def check(what, condition):
        print(("ok   " if condition else "FAIL ") + what)
        if not condition:
            failures.append(what)

    with tempfile.TemporaryDirectory() as folder:
        source = os.path.join(folder, "synthetic.cpp")
        table_rows = "\n".join(f"    {{{k}, {k}}}," for k in range(95))
        with open(source, "w") as f:
            f.write("namespace demo {\nnamespace {\n")
            f.write(function("ninety", 90))
            f.write(function("eighty", 80))
            f.write(function("explained", 90, reason="one row per case, read as a table"))
            f.write(f"const int kTable[][2] = {{\n{table_rows}\n}};\n")
            f.write("struct Holder {\n" + function("member", 85, "  int {name}(int x) const {{"))
            f.write("};\n}  // namespace\n")
            f.write(function("Holder::qualified", 81, "int {name}(int x) noexcept {{"))
            f.write("}  // namespace demo\n")

        status, out = run(script, source)
        flagged = {line.split(": ")[1] for line in out.splitlines() if ": " in line}
        check("a 90-line function is flagged with its length",
              any("ninety: 90 lines" in line for line in out.splitlines()))
        check("an 80-line function is not flagged", "eighty" not in flagged)
        check("a function with a 'Long function:' reason is not flagged",
              "explained" not in flagged)
        check("a 95-row table initialiser is not a function", "kTable" not in out)
        check("a long member function defined in its class is flagged", "member" in flagged)
        check("a qualified name with noexcept is flagged at 81 lines",
              "Holder::qualified" in flagged)
        check("exit status 1 when a function lacks a reason", status == 1)

        status, out = run(script, "--all", source)
        check("--all lists the explained one with its reason",
              "explained: 90 lines (reason: one row per case, read as a table)" in out)

        status, out = run(script, "--max-lines", "200", source)
        check("exit status 0 when nothing is over the limit", status == 0 and out == "")

        status, _ = run(script, os.path.join(folder, "missing"))
        check("exit status 2 for a missing path", status == 2)

    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
