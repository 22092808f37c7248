#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""docs/cli.md matches `--help`, flag by flag (ctest cli_docs): runs `obscura --help`, finds every
subcommand (and the subcommands of a subcommand), runs each one's `--help`, and compares the flags
it prints (the Options: section; -h/--help excepted) with the flags listed in docs/cli.md between
`<!-- flags: NAME -->` and `<!-- /flags -->` (first table column). Fails on a flag missing from the
docs, a documented flag gone from --help, or a subcommand without a documented table.
Usage: cli_docs_test.py OBSCURA_BINARY DOCS_CLI_MD"""
import re
import subprocess
import sys

obscura, docs_path = sys.argv[1], sys.argv[2]


def help_text(path):
    return subprocess.run([obscura, *path, "--help"], capture_output=True, text=True, check=True).stdout


def section(text, name):
    """Lines of a help section ("Options:", "Subcommands:") up to the next blank line."""
    lines, inside = [], False
    for line in text.splitlines():
        if line.strip() == name:
            inside = True
        elif inside and not line.strip():
            inside = False
        elif inside:
            lines.append(line)
    return lines


def help_flags(text):
    flags = set()
    for line in section(text, "Options:"):
        if not line.startswith("  -"):
            continue  # a wrapped description
        for tok in line.split()[0].split(","):
            if tok.startswith("-"):
                flags.add(tok)
    return flags - {"-h", "--help"}


def subcommands(text):
    return [line.split()[0] for line in section(text, "Subcommands:") if line.startswith("  ") and line.split()]


docs = open(docs_path).read()
documented = {}
for m in re.finditer(r"<!-- flags: (.+?) -->(.*?)<!-- /flags -->", docs, re.S):
    flags = set()
    for row in m.group(2).splitlines():
        cells = row.split("|")
        if len(cells) > 2:
            flags |= set(re.findall(r"`(-{1,2}[A-Za-z][\w-]*)`", cells[1]))
    documented[m.group(1).strip()] = flags

failures = []
todo = [[]]
checked = 0
while todo:
    path = todo.pop(0)
    text = help_text(path)
    subs = subcommands(text)
    todo.extend(path + [s] for s in subs)
    name = " ".join(path) or "root"
    flags = help_flags(text)
    if subs and not path == [] and not flags:
        continue  # a group such as `occluder`: only its subcommands have flags
    checked += 1
    if name not in documented:
        failures.append(f"{name}: no '<!-- flags: {name} -->' table in docs/cli.md (flags: {sorted(flags)})")
        continue
    for f in sorted(flags - documented[name]):
        failures.append(f"{name}: {f} is in --help but not in docs/cli.md")
    for f in sorted(documented[name] - flags):
        failures.append(f"{name}: {f} is in docs/cli.md but not in --help")
    print(f"ok {name}: {len(flags)} flags" if not (flags ^ documented[name]) else f"-- {name}")
for name in documented:
    path = [] if name == "root" else name.split()
    try:
        help_text(path)
    except subprocess.CalledProcessError:
        failures.append(f"{name}: documented in docs/cli.md but not a subcommand")
for f in failures:
    print("FAIL", f)
print(f"{checked} commands checked")
sys.exit(1 if failures else 0)
