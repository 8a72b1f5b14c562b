"""Which panics each tick of the firmware image can reach.

Reads the direct-call graph of a thumbv7em-none-eabihf ELF (llvm-objdump's disassembly,
demangled) and, for each root function (the out-of-line tick wrappers of
crates/formation-firmware-example/src/ticks.rs), lists the chains that end in a function of
`core::panicking` (bounds checks, slice indexing, unwraps, arithmetic overflow). A reachable
panic is a path the compiler kept, not proof it is taken; the rule is that a tick keeps none.

usage: panic_paths.py ELF ROOT... (exit 1 when a root reaches a panic)
"""
import re
import shutil
import subprocess
import sys

path, roots = sys.argv[1], sys.argv[2:]
objdump = shutil.which("llvm-objdump") or sys.exit("llvm-objdump not found (Debian package llvm)")
listing = subprocess.run([objdump, "-d", "-C", "--no-show-raw-insn", path], check=True, capture_output=True,
                         text=True).stdout
header = re.compile(r"^[0-9a-f]+ <(.+)>:$")
call = re.compile(r"\s(?:bl|blx|b|b\.w|b\.n|beq|bne|bhi|bls|bhs|blo|bcs|bcc|bgt|bge|blt|ble|bmi|bpl|bvs|bvc)"
                  r"(?:\.w|\.n)?\s+(?:#-?\w+\s+)?(?:0x)?[0-9a-f]+\s+<([^>]+?)(\+0x[0-9a-f]+)?>")
calls, current = {}, None
for line in listing.splitlines():
    m = header.match(line)
    if m and m.group(1).startswith("$"):
        continue  # ARM mapping symbols ($t thumb code, $d data) inside a function
    if m:
        current = m.group(1)
        calls.setdefault(current, set())
        continue
    if current is None:
        continue
    m = call.search(line)
    if m and m.group(2) is None and m.group(1) != current:
        calls[current].add(m.group(1))


def is_panic(name):
    return name.startswith("core::panicking::") or "4core9panicking" in name or name.startswith("core::slice::index::") \
        or "panic_bounds_check" in name or "slice_index_fail" in name or name.startswith("core::option::unwrap_failed") \
        or name.startswith("core::result::unwrap_failed")


failed = False
for root in roots:
    if root not in calls:
        sys.exit(f"{root}: no such function in {path}")
    parent, todo = {root: None}, [root]
    while todo:
        f = todo.pop()
        for g in sorted(calls.get(f, ())):
            if g not in parent:
                parent[g] = f
                if not is_panic(g):
                    todo.append(g)
    hits = sorted(g for g in parent if is_panic(g))
    if not hits:
        print(f"{root}: no panic reachable ({len(parent)} functions)")
        continue
    failed = True
    print(f"{root}: reaches {len(hits)} panic function(s)")
    for h in hits:
        chain, f = [], h
        while f is not None:
            chain.append(f)
            f = parent[f]
        print("  " + " <- ".join(chain))
sys.exit(1 if failed else 0)
