#!/usr/bin/env python3
"""List the C++ functions longer than a limit (default 80 lines) in the given files or folders.

Usage: tools/long_functions.py [--max-lines N] [PATH ...]   (default paths: src include)

A brace-matching scan, not a parser: comments, string and character literals are blanked out,
then every '{' is classified by the text before it (since the last ';', '{' or '}'):
namespace, class, struct, union, enum and extern "C" blocks are scopes that may hold functions;
a block whose header ends in a parameter list (with qualifiers, a trailing return type or a
constructor's initialiser list) is a function; anything else at scope level (a table's
initialiser) is not. Lambdas and blocks inside a function count as part of that function.
A function's length runs from the first line of its header to its closing brace.

A function over the limit is accepted when the comment just above it (or on its header's first
line) contains "long function:" followed by the reason, e.g.
    // Long function: one row per MIL-F-8785C band; split, the table could not be read as one.
Accepted ones are listed with their reason under --all.

Exit status: 0 when every long function is accepted, 1 when some are not, 2 on a bad argument.
"""

import argparse
import os
import re
import sys

SUFFIXES = (".cpp", ".hpp", ".h", ".cc")
REASON_MARK = "long function:"
SCOPE_HEADER = re.compile(r'^(?:template\s*<.*>\s*)?(?:namespace\b|extern\s+"C"|'
                          r'(?:(?:typedef|export)\s+)?(?:class|struct|union|enum)\b)', re.S)
CONTROL_HEADER = re.compile(r'\b(?:if|for|while|switch|catch|do|else|try)\s*$')
FUNCTION_NAME = re.compile(r'((?:operator\s*\S+?|~?[A-Za-z_]\w*(?:\s*::\s*~?[A-Za-z_]\w*)*))\s*$')


def blank_comments_and_literals(text):
    """The text with comments and literals replaced by spaces (newlines kept, so line numbers
    stay), and the comment text of each line, for the reason marks."""
    out = []
    comments = {}
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            comments.setdefault(line, []).append(text[i:end])
            out.append(" " * (end - i))
            i = end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            chunk = text[i:end]
            for k, piece in enumerate(chunk.split("\n")):
                comments.setdefault(line + k, []).append(piece)
            out.append(re.sub(r"[^\n]", " ", chunk))
            line += chunk.count("\n")
            i = end
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            open_paren = text.find("(", i + 2)
            delimiter = text[i + 2:open_paren]
            end = text.find(")" + delimiter + '"', open_paren)
            end = n if end < 0 else end + len(delimiter) + 2
            chunk = text[i:end]
            out.append(re.sub(r"[^\n]", " ", chunk))
            line += chunk.count("\n")
            i = end
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator: 1'000
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            if c == "\n":
                line += 1
            out.append(c)
            i += 1
    return "".join(out), comments


def classify(header):
    """'scope', 'function' or 'other' for the text before a '{' at scope level."""
    header = re.sub(r"^\s*#.*$", "", header, flags=re.M).strip()
    header = re.sub(r"^(?:public|private|protected)\s*:", "", header).strip()
    if not header:
        return "other"
    if SCOPE_HEADER.match(header):
        return "other" if "=" in header.split("{")[0] and "enum" not in header else "scope"
    if CONTROL_HEADER.search(header) or header.endswith("=") or header.endswith(","):
        return "other"
    if "(" not in header or re.search(r"=\s*[^=]*$", header.split(")")[-1]):
        return "other"
    return "function"


def function_name(header):
    """The name before the parameter list at parenthesis depth 0 (the first such '(')."""
    depth = 0
    for k, c in enumerate(header):
        if c in "<([":
            if c == "(" and depth == 0:
                match = FUNCTION_NAME.search(header[:k])
                if match:
                    return re.sub(r"\s+", "", match.group(1))
            depth += 1
        elif c in ">)]":
            depth = max(depth - 1, 0)
    return header.split("(")[0].split()[-1] if "(" in header else "?"


def reason_for(comments, header_line):
    """The reason text from the comment lines just above the header (or on its first line)."""
    lines = []
    k = header_line
    if k in comments:
        lines.extend(comments[k])
    k -= 1
    while k in comments:
        lines[:0] = comments[k]
        k -= 1
    text = " ".join(piece.strip().lstrip("/*").strip() for piece in lines)
    at = text.lower().find(REASON_MARK)
    return text[at + len(REASON_MARK):].strip() if at >= 0 else None


def scan(path, max_lines):
    """(first line, last line, name, reason or None) for each function over max_lines."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text, comments = blank_comments_and_literals(f.read())
    found = []
    stack = []  # per open brace: (kind, start line, name)
    last_break = 0
    for i, c in enumerate(text):
        if c not in "{};":
            continue
        inside_function = any(kind == "function" for kind, _, _ in stack)
        if c == ";":
            if not inside_function:
                last_break = i + 1
            continue
        if c == "{":
            if inside_function or (stack and stack[-1][0] == "other"):
                stack.append(("block", 0, ""))
                continue
            header = text[last_break:i]
            kind = classify(header)
            lead = len(header) - len(header.lstrip())
            start = text.count("\n", 0, last_break + lead) + 1
            stack.append((kind, start, function_name(header.strip()) if kind == "function" else ""))
            last_break = i + 1
            continue
        if stack:
            kind, start, name = stack.pop()
            if kind == "function":
                end = text.count("\n", 0, i) + 1
                if end - start + 1 > max_lines:
                    found.append((start, end, name, reason_for(comments, start)))
        if not any(kind == "function" for kind, _, _ in stack):
            last_break = i + 1
    return found


def files_under(paths):
    for path in paths:
        if os.path.isfile(path):
            yield path
        elif os.path.isdir(path):
            for root, _, names in sorted(os.walk(path)):
                for name in sorted(names):
                    if name.endswith(SUFFIXES):
                        yield os.path.join(root, name)
        else:
            raise FileNotFoundError(path)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="*", default=["src", "include"])
    parser.add_argument("--max-lines", type=int, default=80,
                        help="longest function accepted without a reason (default 80)")
    parser.add_argument("--all", action="store_true",
                        help="also list the long functions that carry a reason")
    args = parser.parse_args(argv)
    if args.max_lines < 1:
        parser.error(f"--max-lines {args.max_lines}: must be at least 1")
    unexplained = 0
    try:
        for path in files_under(args.paths):
            for start, end, name, reason in scan(path, args.max_lines):
                length = end - start + 1
                if reason is None:
                    unexplained += 1
                    print(f"{path}:{start}: {name}: {length} lines")
                elif args.all:
                    print(f"{path}:{start}: {name}: {length} lines (reason: {reason})")
    except FileNotFoundError as error:
        parser.error(f"path {error}: no such file or folder")
    if unexplained:
        print(f"{unexplained} function(s) over {args.max_lines} lines without a reason",
              file=sys.stderr)
    return 1 if unexplained else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
