#!/usr/bin/env python3
"""A second reader of the hardest bit-exact part of the format, written from
format-spec/vxt.md alone (sections 2, 3.1, 5, 6.2 and 6.3), kept out of the library:
it decodes the level-0 codec 2 and codec 3 (metric 0) chunks of a vector and compares
every sample with the vector's `sample` rows, bit for bit.  It uses no libvxt code; binary32
arithmetic is NumPy's float32 (IEEE, no fused multiply-add).  ctest spec_reader.
usage: tests/spec_reader/quadtree.py VECTOR.vxt [VECTOR.expected]"""
import struct
import sys
import zlib

import numpy as np

f32 = np.float32


def u32(b, o):
    return struct.unpack_from("<I", b, o)[0]


def u64(b, o):
    return struct.unpack_from("<Q", b, o)[0]


def blocks(data):
    """Section 2.3: the block sequence after the 76-byte magic and header."""
    off, end, out = u64(data, 36), u64(data, 36) + u64(data, 44), {}
    while off < end:
        kind, length = data[off:off + 4].decode("latin-1"), u64(data, off + 8)
        out[kind] = data[off + 16:off + 16 + length]
        off += 16 + length + 4
    return out


def varint(b, pos):
    """Section 6.2: zigzag LEB128, low 7 bits first, at most 10 bytes."""
    z, shift = 0, 0
    for _ in range(10):
        c = b[pos]
        pos += 1
        z |= (c & 0x7F) << shift
        shift += 7
        if not c & 0x80:
            return (z >> 1) ^ -(z & 1), pos
    raise ValueError("varint longer than 10 bytes")


def round_half_away(num, den):
    """round((num)/den) half away from zero, on integers."""
    q, r = divmod(abs(num), den)
    q += 2 * r >= den
    return q if num >= 0 else -q


def vertex_pred(K, n, x, y, x0, y0, s):
    """An edge midpoint's mean of its endpoints, the centre's of the four corners."""
    if y in (y0, y0 + s) and x not in (x0, x0 + s):
        return round_half_away(K[y * n + x0] + K[y * n + x0 + s], 2)
    if x in (x0, x0 + s) and y not in (y0, y0 + s):
        return round_half_away(K[y0 * n + x] + K[(y0 + s) * n + x], 2)
    c = K[y0 * n + x0] + K[y0 * n + x0 + s] + K[(y0 + s) * n + x0] + K[(y0 + s) * n + x0 + s]
    return round_half_away(c, 4)


def fill_edge(R, known, n, x0, y0, dx, dy, s):
    prev = 0
    for k in range(1, s + 1):
        at = (y0 + k * dy) * n + x0 + k * dx
        if not known[at]:
            continue
        A, B = R[(y0 + prev * dy) * n + x0 + prev * dx], R[at]
        for m in range(prev + 1, k):
            w = f32(m - prev) / f32(k - prev)
            R[(y0 + m * dy) * n + x0 + m * dx] = A + w * (B - A)
        prev = k


def fill_leaf(R, known, n, x0, y0, s):
    fill_edge(R, known, n, x0, y0, 1, 0, s)
    fill_edge(R, known, n, x0, y0 + s, 1, 0, s)
    fill_edge(R, known, n, x0, y0, 0, 1, s)
    fill_edge(R, known, n, x0 + s, y0, 0, 1, s)
    if s < 2:
        return
    one = f32(1)
    c00, c10 = R[y0 * n + x0], R[y0 * n + x0 + s]
    c01, c11 = R[(y0 + s) * n + x0], R[(y0 + s) * n + x0 + s]
    for y in range(1, s):
        v = f32(y) / f32(s)
        left, right = R[(y0 + y) * n + x0], R[(y0 + y) * n + x0 + s]
        for x in range(1, s):
            u = f32(x) / f32(s)
            bot, top = R[y0 * n + x0 + x], R[(y0 + s) * n + x0 + x]
            bil = (one - u) * (one - v) * c00 + u * (one - v) * c10 + (one - u) * v * c01 + u * v * c11
            val = (one - v) * bot + v * top + (one - u) * left + u * right - bil
            R[(y0 + y) * n + x0 + x] = val if val > 0 else f32(0)


def decode_tree(b, pos, n, q, P):
    """One tree (section 6.2 "One tree's bytes"), then its reconstruction."""
    L = (n - 1).bit_length() - 1
    K, known = [0] * (n * n), [False] * (n * n)
    for c in (0, n - 1, (n - 1) * n, n * n - 1):
        d, pos = varint(b, pos)
        K[c] = (P[c] if P else 0) + d
        known[c] = True
    split = {}
    for lv in range(L):
        side, s = 1 << lv, (n - 1) >> lv
        for j in range(side):
            for i in range(side):
                if lv == 0 or split.get((lv - 1, i // 2, j // 2)):
                    split[(lv, i, j)] = b[pos]
                    pos += 1
        for j in range(side):
            for i in range(side):
                if not split.get((lv, i, j)):
                    continue
                x0, y0, h = i * s, j * s, s // 2
                # bottom, left, centre, right, top
                for x, y in ((x0 + h, y0), (x0, y0 + h), (x0 + h, y0 + h), (x0 + s, y0 + h), (x0 + h, y0 + s)):
                    at = y * n + x
                    if known[at]:
                        continue
                    d, pos = varint(b, pos)
                    pred = vertex_pred(K, n, x, y, x0, y0, s)
                    if P:
                        pred += P[at] - vertex_pred(P, n, x, y, x0, y0, s)
                    K[at] = pred + d
                    known[at] = True
    R = [f32(0)] * (n * n)
    for at in range(n * n):
        if known[at]:
            R[at] = f32(np.float64(K[at]) * np.float64(q))  # binary64 product, rounded once

    def leaves(lv, i, j):
        s = (n - 1) >> lv
        if split.get((lv, i, j)):
            for dj in (0, 1):
                for di in (0, 1):
                    leaves(lv + 1, 2 * i + di, 2 * j + dj)
        else:
            fill_leaf(R, known, n, i * s, j * s, s)

    leaves(0, 0, 0)
    nextP = [int(np.floor(np.float64(r) / np.float64(q) + 0.5)) if r > 0 else 0 for r in R]
    return R, nextP, pos


def decode(path):
    data = open(path, "rb").read()
    B = blocks(data)
    texr, indx = B["TEXR"], B["INDX"]
    n = u32(texr, 4)
    samples = {}
    for e in range(u32(indx, 0)):
        o = 8 + 64 * e
        level, face, j0, k0, nj, nk, codec = (u32(indx, o + 4 * i) for i in range(7))
        if level != 0 or codec not in (2, 3):
            continue
        offset, stored = u64(indx, o + 32), u64(indx, o + 40)
        raw = zlib.decompress(data[offset + 32:offset + 32 + stored])
        q = struct.unpack_from("<d", raw, 0)[0]
        if codec == 3 and u32(raw, 16) != 0:
            raise SystemExit("codec 3 with metric %d: this reader does section 6.3's opacity only" % u32(raw, 16))
        pos, P = 24, None
        for k in range(k0, k0 + nk):  # tile order: k, then j
            for j in range(j0, j0 + nj):
                R, P, pos = decode_tree(raw, pos, n, q, P)
                if codec == 3:  # opacity back to tau, in binary64 from the binary32 R (section 6.3)
                    R = [f32(-np.log(max(1.0 - np.float64(r), q / 4))) for r in R]
                for bb in range(n):
                    for a in range(n):
                        samples[(face, j, k, a, bb)] = R[bb * n + a]
        assert pos == len(raw), "trailing bytes in a chunk"
    return samples


def compare(vxt, got, key_of, skip=lambda w: False):
    """Every `sample` row of the vector's .expected against the decoded samples,
    keyed by key_of(row's words); exit status 1 on any difference or none compared."""
    expected = sys.argv[2] if len(sys.argv) > 2 else vxt[:-4] + ".expected"
    rows = bad = 0
    for line in open(expected):
        w = line.split()
        if not w or w[0] != "sample" or skip(w):
            continue
        key = key_of(w)
        rows += 1
        if got.get(key) != f32(float(w[6])):
            bad += 1
            if bad <= 5:
                print("sample %s: reader %r, vector %s" % (key, got.get(key), w[6]))
    print("%s: %d level-0 samples decoded from the spec alone, %d rows compared, %d differ"
          % (vxt.split("/")[-1], len(got), rows, bad))
    sys.exit(1 if bad or not rows else 0)


def main():
    compare(sys.argv[1], decode(sys.argv[1]), lambda w: tuple(int(x) for x in w[1:6]))


if __name__ == "__main__":
    main()
