"""Just enough of ELF32/ELF64 (little endian) to size an image and read its symbols and
its `.stack_sizes` section: no dependency beyond the standard library."""

import struct


class Elf:
    def __init__(self, path):
        with open(path, "rb") as f:
            self.data = f.read()
        d = self.data
        if d[:4] != b"\x7fELF" or d[5] != 1:
            raise ValueError(f"{path}: not a little-endian ELF file")
        self.is64 = d[4] == 2
        if self.is64:
            (shoff,) = struct.unpack_from("<Q", d, 0x28)
            shentsize, shnum, shstrndx = struct.unpack_from("<HHH", d, 0x3A)
        else:
            (shoff,) = struct.unpack_from("<I", d, 0x20)
            shentsize, shnum, shstrndx = struct.unpack_from("<HHH", d, 0x2E)
        self.sections = []
        for i in range(shnum):
            off = shoff + i * shentsize
            if self.is64:
                name, typ, flags, addr, offset, size, link = struct.unpack_from("<IIQQQQI", d, off)
            else:
                name, typ, flags, addr, offset, size, link = struct.unpack_from("<IIIIIII", d, off)
            self.sections.append(dict(name_off=name, type=typ, flags=flags, addr=addr, offset=offset, size=size, link=link))
        strtab = self.sections[shstrndx]
        for s in self.sections:
            s["name"] = self._cstr(strtab["offset"] + s["name_off"])

    def _cstr(self, off):
        end = self.data.index(b"\0", off)
        return self.data[off:end].decode()

    def section(self, name):
        return next((s for s in self.sections if s["name"] == name), None)

    def size_berkeley(self):
        """(text, data, bss) as `size` reports them: read-only allocated bytes, writable
        allocated bytes with contents, writable allocated bytes without."""
        SHF_WRITE, SHF_ALLOC, SHT_NOBITS = 0x1, 0x2, 8
        text = data = bss = 0
        for s in self.sections:
            if not s["flags"] & SHF_ALLOC:
                continue
            if s["type"] == SHT_NOBITS:
                bss += s["size"]
            elif s["flags"] & SHF_WRITE:
                data += s["size"]
            else:
                text += s["size"]
        return text, data, bss

    def functions(self):
        """{address (Thumb bit cleared): (name, size in bytes)} of every function symbol."""
        symtab = self.section(".symtab")
        if symtab is None:
            return {}
        strtab = self.sections[symtab["link"]]
        out = {}
        entsize = 24 if self.is64 else 16
        for k in range(symtab["size"] // entsize):
            off = symtab["offset"] + k * entsize
            if self.is64:
                name, info, _, _, value, size = struct.unpack_from("<IBBHQQ", self.data, off)
            else:
                name, value, size, info, _, _ = struct.unpack_from("<IIIBBH", self.data, off)
            if info & 0xF == 2:  # STT_FUNC
                out[value & ~1] = (self._cstr(strtab["offset"] + name), size)
        return out

    def stack_sizes(self):
        """{function address: frame size in bytes} from every `.stack_sizes` section
        (`-Z emit-stack-sizes`): pairs of a target address and a ULEB128 size."""
        out = {}
        width = 8 if self.is64 else 4
        for s in self.sections:
            if s["name"] != ".stack_sizes":
                continue
            pos, end = s["offset"], s["offset"] + s["size"]
            while pos < end:
                (addr,) = struct.unpack_from("<Q" if self.is64 else "<I", self.data, pos)
                pos += width
                size, shift = 0, 0
                while True:
                    b = self.data[pos]
                    pos += 1
                    size |= (b & 0x7F) << shift
                    shift += 7
                    if b < 0x80:
                        break
                out[addr & ~1] = size
        return out
