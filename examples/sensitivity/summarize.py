#!/usr/bin/env python3
"""Collects the sensitivity study (run.sh) into OUT/sensitivity.md: per change, w_c from the τ
divergence (the line `w_c (tau divergence) = X ± Y` of its report.md, and which fit gave it), the
free-α outcome, the runs, the steps simulated and the wall time it took."""
import glob
import os
import re
import sys

import h5py


def report_line(text, prefix):
    for line in text.splitlines():
        line = line.strip()
        if line.startswith(prefix):
            return line[len(prefix):].strip()
    return ""


def main(out):
    rows = []
    with open(os.path.join(out, "variants.txt")) as f:
        entries = [line.rstrip("\n").split("|") for line in f if line.strip()]
    for name, sets, slug, status, seconds in entries:
        folder = os.path.join(out, slug)
        report = ""
        if os.path.exists(os.path.join(folder, "report.md")):
            report = open(os.path.join(folder, "report.md")).read()
        runs, steps = 0, 0
        for path in glob.glob(os.path.join(folder, "points", "p*", "run-*", "run.h5")):
            try:
                with h5py.File(path, "r") as h:
                    steps += int(h["timeseries/step"][-1])
                    runs += 1
            except (OSError, KeyError):
                pass
        wc = report_line(report, "w_c (tau divergence) =")
        free = report_line(report, "free α:")
        one = report_line(report, "w_c (tau divergence, alpha = 1) =").split("  (")[0] or "—"
        if free.startswith("not determined"):
            m = re.search(r"α → ([0-9.]+)", free)
            free = "w_c at its bound 2a" + (f", α → {m.group(1)}" if m else "")
        elif free.startswith("w_c ="):
            free = free.split("  (")[0]
        if status == "skipped":
            rows.append((name, sets or "(none)", "not run (SKIP)", "—", "", "—", 0, 0, "—"))
            continue
        if status != "0":
            log = open(os.path.join(out, slug + ".log")).read() if os.path.exists(os.path.join(out, slug + ".log")) else ""
            failed = re.findall(r"(\d+) runs? failed", log)
            wc = "— (sweep failed: " + (failed[-1] + " runs failed" if failed else "status " + status) + ")"
        m = re.match(r"([0-9.]+) ± ([0-9.]+)\s+\((.*?) fit", wc)
        value = f"{m.group(1)} ± {m.group(2)}" if m else (wc or "—")
        source = m.group(3) if m else ""
        rows.append((name, sets or "(none)", one, value, source, free or "—", runs, steps, seconds))
    lines = ["| change | overrides | w_c (α = 1) | w_c (τ divergence, as quoted) | fit | free α | runs | steps | wall s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join(str(x) for x in r) + " |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "sensitivity.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/sensitivity")
