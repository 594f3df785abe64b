#!/usr/bin/env python3
"""No function in src/ over 150 lines (issue 33): each function one job, short enough to
read at once. Generated code (src/generated/) is exempt.

Counts the lines from a function's opening brace to its closing one, lambdas and nested
blocks included, after removing comments and string literals (so braces in them do not
count). A brace opens a function when the text before it ends like a signature: `)`,
optionally `const`, `noexcept`, `override` or a trailing return type — and it is not
inside another function (a lambda or a block belongs to its function) and not a
control statement (`if (...) {`, `for (...) {`, ...).

  scripts/function_lengths.py [--max N] [--self-test] [ROOT]
"""
import argparse
import os
import re
import sys

CONTROL = re.compile(r"\b(if|for|while|switch|catch)\s*\(.*\)\s*$")
SIGNATURE = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>,\s&*]+)?$")
NAMESPACE = re.compile(r'(namespace\s*[\w:]*|extern\s*"C")\s*$')


def strip(text):
    """The text with comments, raw strings, strings and character literals blanked
    (newlines kept, so line numbers stay)."""
    text = re.sub(r'R"(\w*)\((.*?)\)\1"', lambda m: '""' + "\n" * m.group(2).count("\n"), text, flags=re.S)
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    text = re.sub(r"'(\\.|[^'\\\n])*'", "''", text)
    return text


def functions(text):
    """(first line, length in lines, signature line) of every function in the text."""
    lines = strip(text).split("\n")
    stack, found = [], []
    for i, line in enumerate(lines):
        for j, c in enumerate(line):
            if c == "{":
                before = (" ".join(lines[max(0, i - 3):i]) + " " + line[:j]).strip()
                last_statement = re.split(r"[;{}]", before)[-1]
                kind = "block"
                if NAMESPACE.search(before):
                    kind = "namespace"
                elif SIGNATURE.search(before) and not CONTROL.search(last_statement):
                    kind = "function"
                if kind == "function" and any(k == "function" for k, _ in stack):
                    kind = "block"  # a lambda: part of its function
                stack.append((kind, i))
            elif c == "}" and stack:
                kind, start = stack.pop()
                if kind == "function":
                    found.append((start + 1, i - start + 1, lines[start].strip()))
    return found


def self_test(limit):
    body = "\n".join("  x += %d;" % i for i in range(limit))
    long_fn = "namespace a {\nint f(int x) {\n" + body + "\n  if (x) {\n    return 1;\n  }\n  return x;\n}\n}\n"
    short_fn = "struct S {\n  int g() const { return 1; }\n};\nauto h = [](int y) { return y; };\n"
    strings = 'void s() {\n  const char* t = "{ not a brace";  // nor { this\n}\n'
    got = functions(long_fn + short_fn + strings)
    assert [(n, l) for n, l, _ in got] == [(2, limit + 6), (limit + 10, 1), (limit + 12, 1), (limit + 13, 3)], got
    print("function_lengths: self-test passed")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root", nargs="?", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--max", type=int, default=150)
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    self_test(args.max)
    if args.self_test:
        return 0
    src = os.path.join(args.root, "src")
    over = []
    for folder, _, files in sorted(os.walk(src)):
        if os.path.relpath(folder, src).split(os.sep)[0] == "generated":
            continue
        for name in sorted(files):
            if not name.endswith((".cpp", ".h")):
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8") as f:
                for line, length, signature in functions(f.read()):
                    if length > args.max:
                        over.append((length, os.path.relpath(path, args.root), line, signature))
    for length, path, line, signature in sorted(over, reverse=True):
        print("%s:%d: %d lines (more than %d): %s" % (path, line, length, args.max, signature))
    if over:
        print("function_lengths: split these into named steps (docs/architecture.md)")
        return 1
    print("function_lengths: every function in src/ is at most %d lines" % args.max)
    return 0


if __name__ == "__main__":
    sys.exit(main())
