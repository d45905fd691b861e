#!/usr/bin/env python3
"""Lists the public C functions (include/mvfit/*.h) that no test under tests/
calls, apart from the argument sweep (tests/sweep calls every function with bad
arguments only, which says nothing about what a function does). Exits 1 if
there is one: every public function needs a test of its behaviour.
   untested_functions.py SOURCE_DIR"""
import pathlib
import re
import sys


def public_functions(include):
    names = set()
    for h in sorted(include.glob("*.h")):
        text = re.sub(r"/\*.*?\*/", "", h.read_text(), flags=re.S)
        text = "\n".join(l for l in text.splitlines() if not l.lstrip().startswith("#"))
        for decl in re.findall(r"MVFIT_EXTERN([^;]*);", text):
            m = re.search(r"(mvfit_\w+)\s*\(", decl)
            if m:
                names.add(m.group(1))
    return names


def main():
    root = pathlib.Path(sys.argv[1])
    names = public_functions(root / "include" / "mvfit")
    called = set()
    for f in (root / "tests").rglob("*"):
        if f.suffix not in (".c", ".cpp", ".h", ".hpp") or "sweep" in f.relative_to(root / "tests").parts:
            continue
        called |= set(re.findall(r"\b(mvfit_\w+)\s*\(", f.read_text(errors="replace")))
    missing = sorted(names - called)
    print(f"{len(names)} public functions, {len(names) - len(missing)} called by a test outside tests/sweep")
    for n in missing:
        print(f"  never called by a behaviour test: {n}")
    if len(names) < 140:
        print("the header parser found too few functions")
        return 1
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
