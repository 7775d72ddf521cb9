#!/usr/bin/env python3
"""A second reader of emission tables' encoding 3 (format-spec 16.4: 16-bit codes of a
power-of-two step a run; the block's versions 1 and 2, with a colour), written from
format-spec/vxt.md alone (sections 2.3, 4.4 and 16.4), kept out of the library.  It decodes the emis block of a vector in encoding 3 and
one of the same bake in encoding 1 (float32 values) and checks every run's step is the
least power of two with the run's largest float32 value at most 65535 x step, and every
decoded value within half a step of the float32 one.  ctest spec_reader.emission.
usage: tests/spec_reader/emission.py CODES.vxt FLOAT32.vxt (their .expected beside them)"""
import math
import struct
import sys
import zlib


def blocks(data):
    """Section 2.3: the block sequence after the 76-byte magic and header."""
    off = struct.unpack_from("<Q", data, 36)[0]
    end = off + struct.unpack_from("<Q", data, 44)[0]
    out = {}
    while off < end:
        kind, length = data[off:off + 4].decode("latin-1"), struct.unpack_from("<Q", data, off + 8)[0]
        out[kind] = data[off + 16:off + 16 + length]
        off += 16 + length + 4
    return out


def grids(expected):
    """Each face's spatial samples (J, K), from the vector's `cells` rows."""
    g = {}
    for line in open(expected):
        w = line.split()
        if w[:1] == ["cells"]:
            g[int(w[1])] = (int(w[2]), int(w[3]))
    return [g[f] for f in range(6)]


def emis(path):
    """(encoding, values): for f = 0..5, for X_f then X_g, the list of face f's runs' values."""
    data = open(path, "rb").read()
    p = blocks(data)["emis"]
    version, enc = struct.unpack_from("<II", p, 0)
    raw_size, name_len = struct.unpack_from("<QI", p, 24)
    assert version in (1, 2), version
    head = 40 if version == 1 else 64  # version 2: the colour, three f64, before the name
    color = struct.unpack_from("<3d", p, 40) if version == 2 else (1.0, 1.0, 1.0)
    assert all(math.isfinite(c) and c >= 0 for c in color), color
    print("%s: emis version %d, encoding %d, colour %s, name %r" % (path, version, enc, color,
                                                                  p[head:head + name_len].decode()))
    raw = zlib.decompress(p[head + name_len:])
    assert len(raw) == raw_size, (len(raw), raw_size)
    G = grids(path[:-4] + ".expected")
    per = [sum(G[g][0] * G[g][1] for g in range(f + 1, 6)) for f in range(6)]
    at, faces = 0, []
    for f in range(6):
        runs = G[f][0] * G[f][1]
        for _ in range(2):
            if enc == 1:
                vals = struct.unpack_from("<%df" % (runs * per[f]), raw, at)
                at += 4 * runs * per[f]
                faces.append([(None, vals[c * per[f]:(c + 1) * per[f]]) for c in range(runs)])
                continue
            assert enc == 3, enc
            steps = struct.unpack_from("<%db" % runs, raw, at)
            deltas = struct.unpack_from("<%dH" % (runs * per[f]), raw, at + runs)
            at += runs + 2 * runs * per[f]
            code, out = 0, []
            for c in range(runs):
                k = steps[c]
                assert -126 <= k <= 83, k
                vals = []
                for s in range(per[f]):
                    code = (code + deltas[c * per[f] + s]) % 65536
                    vals.append(math.ldexp(code, k))
                out.append((k, vals))
            faces.append(out)
    assert at == len(raw)
    return enc, faces


def main(codes_path, f32_path):
    e3, coded = emis(codes_path)
    e1, exact = emis(f32_path)
    assert (e3, e1) == (3, 1), (e3, e1)
    n = worst = 0
    for cf, ef in zip(coded, exact):
        for (k, cv), (_, ev) in zip(cf, ef):
            m = max(ev, default=0)
            want = -126
            if m > 0:
                want = math.frexp(m)[1] - 17
                while 65535 * 2.0**want < m:
                    want += 1
                want = max(-126, min(83, want))
            assert k == want, (k, want, m)
            for a, b in zip(cv, ev):
                assert abs(a - b) <= 2.0**(k - 1), (a, b, k)
                worst = max(worst, abs(a - b) / 2.0**k)
                n += 1
    print("%d values: steps as specified, each within %.3f of a step of the float32 value" % (n, worst))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
