"""Worst-case stack depth of functions of a Thumb ELF image: each function's frame (from
`.stack_sizes`) plus the deepest chain of direct calls below it (from llvm-objdump's
disassembly). Indirect calls and recursion cannot be bounded this way: they are reported,
and the script fails when a measured root has either.

usage: python3 stack_depth.py [--toml OUT] [--without SYMBOL_PART] ELF ROOT_SYMBOL...
  --toml OUT       also write `"root" = bytes` lines to OUT (a `[stack]` table; a root's
                   `_tick` suffix is dropped)
  --without PART   also report each bound with the functions whose name contains PART cut
                   from the call graph (to show what one rarely taken path costs)"""

import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from elf import Elf  # noqa: E402

args = sys.argv[1:]
toml_out, without = None, None
while args and args[0].startswith("--"):
    flag, value, args = args[0], args[1], args[2:]
    if flag == "--toml":
        toml_out = value
    elif flag == "--without":
        without = value
    else:
        sys.exit(f"unknown option {flag}")
path, roots = args[0], args[1:]
elf = Elf(path)
frames = elf.stack_sizes()
functions = elf.functions()
names = {addr: name for addr, (name, _) in functions.items()}
by_name = {name: addr for addr, name in names.items()}
if not frames:
    sys.exit(f"{path}: no .stack_sizes section (build with -Z emit-stack-sizes)")

objdump = shutil.which("llvm-objdump") or sys.exit("llvm-objdump not found")
listing = subprocess.run([objdump, "-d", "--no-show-raw-insn", path], check=True, capture_output=True, text=True).stdout
calls, indirect, pushed = {}, set(), {}
current = None
header = re.compile(r"^([0-9a-f]+) <(.+)>:$")
direct = re.compile(r"\s(bl|blx|b|b\.w)\s+(?:#-?\w+\s+)?(?:0x)?([0-9a-f]+)\s+<([^>+]+)(\+0x[0-9a-f]+)?>")
for line in listing.splitlines():
    m = header.match(line)
    if m and m.group(2).startswith("$"):
        continue  # ARM mapping symbols ($t thumb code, $d data: a literal pool) inside a function
    if m:
        current = int(m.group(1), 16) & ~1
        calls.setdefault(current, set())
        continue
    if current is None:
        continue
    # fallback frame for code built without stack sizes (compiler_builtins): pushes and sp adjustments
    m = re.search(r"\s(push|stmdb|vpush)(?:\.w)?\s+(?:sp!,\s*)?\{([^}]*)\}", line)
    if m:
        regs = 0
        for part in m.group(2).split(","):
            part = part.strip()
            if "-" in part:
                a, b = part.split("-")
                regs += int(b.strip()[1:]) - int(a.strip()[1:]) + 1
            elif part:
                regs += 1
        width = 8 if m.group(1) == "vpush" and m.group(2).strip().startswith("d") else 4
        pushed[current] = pushed.get(current, 0) + regs * width
    m = re.search(r"\ssub(?:\.w)?\s+sp,\s*(?:sp,\s*)?#(0x[0-9a-f]+|\d+)", line)
    if m:
        pushed[current] = pushed.get(current, 0) + int(m.group(1), 0)
    m = direct.search(line)
    if m and m.group(4) is None and m.group(3) in by_name:
        target = by_name[m.group(3)]
        if target != current:
            calls[current].add(target)
    elif re.search(r"\sblx\s+r\d+", line) or re.search(r"\sbx\s+r(?!14|lr)\d+", line):
        indirect.add(current)


cut = set()  # functions left out of the graph (--without)


def depth(addr, seen):
    """(bytes, chain) of the deepest path from `addr`."""
    if addr in cut:
        return 0, []
    if addr in seen:
        raise RecursionError(" -> ".join(names.get(a, hex(a)) for a in seen + [addr]))
    own = frames.get(addr)
    if own is None:
        if addr not in pushed and addr not in calls:
            raise KeyError(f"no frame size for {names.get(addr, hex(addr))}")
        own = pushed.get(addr, 0)  # read from the disassembly
        estimated.add(addr)
    best, chain = 0, []
    for callee in sorted(calls.get(addr, ())):
        d, c = depth(callee, seen + [addr])
        if d > best:
            best, chain = d, c
    return own + best, [(names.get(addr, hex(addr)), own)] + chain


estimated = set()
failed = False
results, code = {}, {}
for root in roots:
    if root not in by_name:
        sys.exit(f"{root}: no such function in {path}")
    total, chain = depth(by_name[root], [])
    results[root] = total
    print(f"{root}: worst-case stack {total} bytes")
    for name, own in chain:
        print(f"  {own:>5} B  {name}")
    reachable, todo = set(), [by_name[root]]
    while todo:
        a = todo.pop()
        if a not in reachable:
            reachable.add(a)
            todo.extend(calls.get(a, ()))
    bad = sorted(names.get(a, hex(a)) for a in reachable & indirect)
    if bad:
        failed = True
        print(f"  indirect calls in {bad}: the bound above does not cover them")
    code[root] = sum(functions[a][1] for a in reachable if a in functions)
    print(f"  {len(reachable)} functions reachable, {code[root]} bytes of code")
    est = sorted(names.get(a, hex(a)) for a in reachable & estimated)
    if est:
        print(f"  frames read from the disassembly (built without stack sizes): {est}")
    if without:
        cut = {a for a in reachable if without in names.get(a, "")}
        if cut:
            bound, _ = depth(by_name[root], [])
            print(f"  without the functions named *{without}*: {bound} bytes")
        cut = set()
if toml_out:
    with open(toml_out, "w") as f:
        f.write("# Worst-case stack of one f32 tick on thumbv7em-none-eabihf [bytes]: the out-of-line\n")
        f.write("# wrapper of crates/formation-firmware-example/src/ticks.rs and everything it calls\n")
        f.write("# (frames from -Z emit-stack-sizes, direct calls from the disassembly).\n")
        f.write("# Regenerate with scripts/stack-sizes.\n\n[stack]\n")
        wrappers = [r for r in roots if re.fullmatch(r"p\d+_\w+_tick", r)]
        for root in wrappers:
            f.write(f'"{root.removesuffix("_tick")}" = {results[root]}\n')
        f.write("\n# Code the same wrapper reaches (the tick and every function it can call, shared\n")
        f.write("# ones such as libm counted for each tick) [bytes of .text]\n[code]\n")
        for root in wrappers:
            f.write(f'"{root.removesuffix("_tick")}" = {code[root]}\n')
    print(f"wrote {len(wrappers)} stack bounds to {toml_out}")
sys.exit(1 if failed else 0)
