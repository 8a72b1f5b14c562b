"""Compares gungraun's instruction counts with the checked-in baseline.

usage: python3 instructions.py check|update OUTPUT BASELINE
  OUTPUT    gungraun's terminal output (`cargo bench --bench tick_instructions`, colour off)
  BASELINE  benches/baseline/instructions.toml

check fails (exit 1) when a count grows by more than 10 % against the baseline, or a
baseline entry was not measured; counts not yet in the baseline are listed, not failed
(record them with `scripts/instructions --update`)."""

import re
import subprocess
import sys
import tomllib

TOLERANCE = 0.10
NEIGHBOURS = [1, 4, 9, 16, 32]  # benches/support/mod.rs


def parse(text):
    """{bench: instructions}, bench = `function` or `function/argument`."""
    counts, current = {}, None
    header = re.compile(r"^\S*tick_instructions::(\w+)::(\w+) (\w+):")
    for line in text.splitlines():
        m = header.match(line)
        if m:
            _, function, bench_id = m.groups()
            n = re.fullmatch(r"neighbours_(\d+)", bench_id)
            # `#[benches::neighbours(args = [1, 4, 9, 16, 32])]` numbers its benches from 0
            current = f"{function}/{NEIGHBOURS[int(n.group(1))]}" if n else function
            continue
        m = re.match(r"^\s+Instructions:\s+([0-9]+)", line)
        if m and current:
            counts[current] = int(m.group(1))
            current = None
    return counts


def main():
    mode, output, baseline_path = sys.argv[1:4]
    with open(output) as f:
        measured = parse(f.read())
    if not measured:
        sys.exit(f"no instruction counts found in {output}")
    if mode == "update":
        rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
        with open(baseline_path, "w") as f:
            f.write("# Instructions executed by one call (callgrind via gungraun 0.20, x86_64 release build,\n")
            f.write(f"# {rustc}). A count more than 10 % above these fails scripts/instructions.\n")
            f.write("# Regenerate after an intended change: scripts/instructions --update\n\n[instructions]\n")
            for k in sorted(measured):
                f.write(f'"{k}" = {measured[k]}\n')
        print(f"wrote {len(measured)} counts to {baseline_path}")
        return
    with open(baseline_path, "rb") as f:
        baseline = tomllib.load(f)["instructions"]
    failed = False
    print(f"{'bench':<48} {'baseline':>9} {'now':>9} {'change':>8}")
    for k in sorted(set(baseline) | set(measured)):
        if k not in measured:
            print(f"{k:<48} {baseline[k]:>9} {'-':>9}   MISSING")
            failed = True
            continue
        if k not in baseline:
            print(f"{k:<48} {'-':>9} {measured[k]:>9}   new (not in the baseline)")
            continue
        change = measured[k] / baseline[k] - 1.0
        verdict = "REGRESSION" if change > TOLERANCE else ""
        failed |= change > TOLERANCE
        print(f"{k:<48} {baseline[k]:>9} {measured[k]:>9} {change:>+7.1%}  {verdict}")
    if failed:
        sys.exit(f"instruction counts regressed by more than {TOLERANCE:.0%} (or went missing) against {baseline_path}")
    print(f"all counts within +{TOLERANCE:.0%} of {baseline_path}")


main()
