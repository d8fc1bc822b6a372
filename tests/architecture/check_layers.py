#!/usr/bin/env python3
"""Checks every #include "..." of the source tree against the layer table of ARCHITECTURE.md.

A file in folder F may include its own folder's files and those of the folders F may include
(an entry "sim" allows every sim/* folder). Exits 1 and names each include the table does not
allow, or a folder the table does not list; 0 when every include is allowed.
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
text = (root / "ARCHITECTURE.md").read_text()
table = text[text.index("<!-- layers:"):text.index("<!-- end layers -->")]
allowed = {}
for line in table.splitlines():
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) < 3 or not cells[0].startswith("`"):
        continue
    folder = cells[0].strip("`")
    targets = [] if cells[1] in ("—", "-", "") else [t.strip().strip("`") for t in cells[1].split(",")]
    allowed[folder] = targets

def folder_of(path):
    """The table's folder that holds path (the longest matching prefix), or None."""
    best = None
    for folder in allowed:
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best):
                best = folder
    return best

def permits(source, target):
    if target == source or target == "sim":  # sim/version.h: every folder may include it
        return True
    return any(target == t or target.startswith(t + "/") for t in allowed[source])

problems = []
files = [p for top in ("sim", "analysis", "accuracy", "render", "cli", "python") for p in (root / top).rglob("*")
         if p.suffix in (".h", ".cpp")]
for path in sorted(files):
    relative = path.relative_to(root).as_posix()
    source = folder_of(str(pathlib.PurePosixPath(relative).parent))
    if source is None:
        problems.append(f"{relative}: its folder is not in ARCHITECTURE.md's layer table")
        continue
    for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
        m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
        if not m or "/" not in m.group(1):
            continue  # <system> headers, and build_info.h (generated)
        target = folder_of(str(pathlib.PurePosixPath(m.group(1)).parent))
        if target is None:
            problems.append(f"{relative}:{number}: includes {m.group(1)}, whose folder is not in the table")
        elif not permits(source, target):
            problems.append(f"{relative}:{number}: {source} may not include {m.group(1)} ({target})")
for p in problems:
    print(p)
print(f"check_layers: {len(files)} files, {len(allowed)} folders, {len(problems)} problems")
sys.exit(1 if problems else 0)
