#!/usr/bin/env python3
"""The include rules of docs/architecture.md, checked over every #include "<folder>/..." line.

Each library folder may include only the folders below it (the layers); tests/, bench/ and examples/ may
include any. Run from anywhere: check_includes.py [REPO_ROOT]; exits 1 listing every line that breaks a
rule. --self-test checks that a rule broken on purpose is caught (a check that cannot fail is no check).
"""
import os
import re
import sys
import tempfile

# Folder -> the folders its sources may include (besides itself). The order is the layers', bottom first.
ALLOWED = {
    "input": set(),
    "engine": {"input"},
    "model_file": {"input", "engine"},
    "psd": {"input"},
    "eurocode": {"input", "engine"},
    "campaigns": {"input", "engine", "model_file", "psd", "eurocode"},
    "reports": {"input", "engine", "model_file", "psd", "eurocode", "campaigns"},
    "verification": {"input", "engine", "model_file", "psd", "eurocode", "campaigns", "reports"},
    "apps": {"input", "engine", "model_file", "psd", "eurocode", "campaigns", "reports", "verification"},
    "python": {"input", "engine", "model_file", "psd", "eurocode", "campaigns", "reports", "verification"},
}
# campaigns/ in parts (docs/architecture.md), bottom first: a part includes only the parts before it.
CAMPAIGN_PARTS = ["statistics", "file", "cases", "store", "summary", "procedure", "run"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([A-Za-z0-9_]+)/')
PART_INCLUDE = re.compile(r'^\s*#\s*include\s+"campaigns/([A-Za-z0-9_]+)/')
SOURCES = (".cpp", ".hpp", ".inc", ".h")


def violations(root):
    out = []
    for folder, allowed in ALLOWED.items():
        base = os.path.join(root, folder)
        for dirpath, _, files in os.walk(base):
            for name in sorted(files):
                if not name.endswith(SOURCES):
                    continue
                path = os.path.join(dirpath, name)
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m or m.group(1) == folder or m.group(1) not in ALLOWED:
                            continue
                        if m.group(1) not in allowed:
                            rel = os.path.relpath(path, root)
                            out.append(f"{rel}:{number}: {folder}/ includes {m.group(1)}/, which is above it "
                                       f"(allowed: {', '.join(sorted(allowed)) or 'none'})")
    out += part_violations(root)
    return out


def part_violations(root):
    """Each campaigns/<part>/ source includes campaigns/<other>/ only for a part before its own."""
    out = []
    base = os.path.join(root, "campaigns")
    for dirpath, _, files in os.walk(base):
        rel_dir = os.path.relpath(dirpath, base)
        part = rel_dir.split(os.sep)[0]
        for name in sorted(files):
            if not name.endswith(SOURCES):
                continue
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            if part not in CAMPAIGN_PARTS:
                out.append(f"{rel}: campaigns/ sources live in one of its parts ({', '.join(CAMPAIGN_PARTS)})")
                continue
            with open(path, encoding="utf-8", errors="replace") as f:
                for number, line in enumerate(f, 1):
                    m = PART_INCLUDE.match(line)
                    if not m:
                        continue
                    other = m.group(1)
                    if other not in CAMPAIGN_PARTS:
                        out.append(f"{rel}:{number}: includes campaigns/{other}/, which is no part of campaigns/")
                    elif CAMPAIGN_PARTS.index(other) > CAMPAIGN_PARTS.index(part):
                        out.append(f"{rel}:{number}: campaigns/{part}/ includes campaigns/{other}/, a part above it "
                                   f"(order: {' < '.join(CAMPAIGN_PARTS)})")
    return out


def self_test():
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "engine"))
        with open(os.path.join(d, "engine", "x.cpp"), "w") as f:
            f.write('#include "engine/x.hpp"\n#include "input/json_input.hpp"\n#include "campaigns/run/runner.hpp"\n')
        found = violations(d)
        os.makedirs(os.path.join(d, "campaigns", "store"))
        with open(os.path.join(d, "campaigns", "store", "y.cpp"), "w") as f:
            f.write('#include "campaigns/cases/case_result.hpp"\n#include "campaigns/run/runner.hpp"\n')
        found_parts = part_violations(d)
    if len(found) != 1 or "engine/ includes campaigns/" not in found[0]:
        print("self-test: the broken rule was not caught:", found, file=sys.stderr)
        return 1
    if len(found_parts) != 1 or "campaigns/store/ includes campaigns/run/" not in found_parts[0]:
        print("self-test: the broken part rule was not caught:", found_parts, file=sys.stderr)
        return 1
    print("self-test: an engine source including campaigns/ is caught, and a store source including the run")
    return 0


def main(argv):
    if "--self-test" in argv:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    found = violations(root)
    for v in found:
        print(v, file=sys.stderr)
    if found:
        print(f"{len(found)} include(s) break the layers of docs/architecture.md", file=sys.stderr)
        return 1
    print("includes: every library includes only the layers below it")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
