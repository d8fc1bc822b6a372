#!/usr/bin/env python3
"""Sums the campaign's log (campaign.tsv, one row per leg of tests/fuzz/campaign.sh) per harness
into the Markdown table of docs/fuzzing.md:

    /usr/bin/python3 tests/fuzz/campaign_table.py [/work/fuzz-campaign/campaign.tsv]
"""
import collections
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "/work/fuzz-campaign/campaign.tsv"
legs = collections.OrderedDict()
for line in open(path):
    fields = line.rstrip("\n").split("\t")
    if len(fields) < 7:
        continue
    start, harness, wall, cpu, execs, findings, commit = fields[:7]
    row = legs.setdefault(harness, {"legs": 0, "cpu": 0.0, "execs": 0, "findings": 0, "first": start,
                                    "last": start, "commits": []})
    row["legs"] += 1
    row["cpu"] += float(cpu or 0)
    row["execs"] += int(execs or 0)
    row["findings"] = max(row["findings"], int(findings or 0))
    row["last"] = start
    if commit not in row["commits"]:
        row["commits"].append(commit)
print("| harness | legs | CPU-hours | executions | saved findings | first leg | last leg | commits |")
print("|---|---|---|---|---|---|---|---|")
for harness, r in legs.items():
    print(f"| {harness} | {r['legs']} | {r['cpu'] / 3600:.2f} | {r['execs']:,} | {r['findings']} | "
          f"{r['first'][:16]} | {r['last'][:16]} | {', '.join(r['commits'])} |")
