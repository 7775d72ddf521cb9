#!/usr/bin/env python3
"""A second reader of codec 5 on face-pair tables, written from format-spec/vxt.md
alone (sections 3.2, 4.4, 5, 6.4, 6.5), kept out of the library: it decodes every
level-0 codec 5 chunk of a vector (any predictor 0-16, words 2 and 4, metrics 0
and 1) and compares each sample with the vector's `sample` rows, bit for bit.
Integers are Python's (exact); binary32 is NumPy's float32.  ctest spec_reader.
usage: tests/spec_reader/codec5.py VECTOR.vxt [VECTOR.expected]"""
import struct
import sys

import numpy as np

from quadtree import blocks, compare, u32, u64

M32 = 0xFFFFFFFF


class RangeDecoder:
    """Section 6.5's coder (LZMA's): 11-bit probabilities, direct bits."""

    def __init__(self, b):
        self.b, self.pos, self.range = b, 5, 0xFFFFFFFF
        self.code = int.from_bytes(b[0:5], "big")

    def _normalize(self):
        while self.range < 1 << 24:
            if self.pos >= len(self.b):
                raise ValueError("the stream needs a byte beyond its end")
            self.range = (self.range << 8) & M32
            self.code = ((self.code << 8) | self.b[self.pos]) & M32
            self.pos += 1

    def bit(self, probs, i):
        p = probs[i]
        bound = (self.range >> 11) * p
        if self.code < bound:
            self.range, probs[i] = bound, p + ((2048 - p) >> 5)
            b = 0
        else:
            self.code -= bound
            self.range -= bound
            probs[i] = p - (p >> 5)
            b = 1
        self._normalize()
        return b

    def direct(self):
        self.range >>= 1
        b = 1 if self.code >= self.range else 0
        if b:
            self.code -= self.range
        self._normalize()
        return b


class Residuals:
    """A residual in context x: its bit length in unary (len[x][j]), the bit below
    the leading one (mant[n]), the rest as direct bits, high first."""

    def __init__(self, rc):
        self.rc = rc
        self.len = [[1024] * 33 for _ in range(64)]
        self.mant = [1024] * 34

    def get(self, x):
        n = 0
        while self.rc.bit(self.len[x], n):
            n += 1
            if n > 32:
                raise ValueError("a bit length over 32")
        if n == 0:
            return 0
        z = 1
        if n >= 2:
            z = (z << 1) | self.rc.bit(self.mant, n)
            for _ in range(n - 2):
                z = (z << 1) | self.rc.direct()
        return z


def bitlen(z):
    return z.bit_length()


def fdiv(a, b):
    return a // b  # Python's // is the floor of the exact quotient


def signed32(x):
    x &= M32
    return x - (1 << 32) if x >> 31 else x


def blocks_of_run(grids, f):
    """Section 4.4: the run of face f is one J_g x K_g block per exit face g > f."""
    return [(grids[g][0], grids[g][1]) for g in range(f + 1, 6)]


def interp(vals):
    """Section 6.4's I from the samples at -3h, -h, +h, +3h (None where outside)."""
    a, b, c, d = vals
    if c is None:
        return b
    if a is None or d is None:
        return fdiv(b + c + 1, 2) & M32
    return fdiv(-a + 9 * b + 9 * c - d + 8, 16) & M32


def axis_samples(get, pos, axis, h, size):
    """The values at pos -3h, -h, +h, +3h along axis (None outside [0, size))."""
    out = []
    for o in (-3 * h, -h, h, 3 * h):
        p = list(pos)
        p[axis] += o
        out.append(get(tuple(p)) if 0 <= p[axis] < size else None)
    if out[1] is None:
        raise ValueError("interpolation without its -h sample")
    return out


def coarse_plan(w, h):
    """Predictors 8-10: the coarse-to-fine visit of a w x h block, with each step's axis."""
    S = 1
    while S < max(w, h) - 1:
        S *= 2
    plan = [((x, y), None, 0) for y in range(0, h, S) for x in range(0, w, S)]
    s2 = S
    while s2 >= 2:
        hh = s2 // 2
        plan += [((x, y), 0, hh) for y in range(0, h, s2) for x in range(hh, w, s2)]
        plan += [((x, y), 1, hh) for y in range(hh, h, s2) for x in range(0, w, hh)]
        s2 //= 2
    return plan


def decode_2d(rd, pred, run_blocks, cells, nj, word):
    """Predictors 0-10: spatial samples in tile order, each visiting its run's blocks."""
    P = sum(w * h for w, h in run_blocks)
    out, out_z = [], []  # each spatial sample's values and its residuals, by run position
    for c in range(cells):
        zz = [0] * P
        j, k = c % nj, c // nj
        L = out[c - 1] if j > 0 else None
        U = out[c - nj] if k > 0 else None
        D = out[c - nj - 1] if j > 0 and k > 0 else None
        planar = pred in (8, 9, 10) or pred & 2

        def E(s):
            if L is not None and U is not None and planar:
                return (L[s] + U[s] - D[s]) & M32
            if L is not None:
                return L[s]
            if U is not None:
                return U[s]
            return 0

        K = [None] * P
        e_prev, off = 0, 0
        for w, h in run_blocks:
            if pred < 8:
                visit = [((x, y), None, 0) for y in range(h) for x in range(w)]
            else:
                visit = coarse_plan(w, h)
            for (x, y), axis, hh in visit:
                s = off + y * w + x
                if pred < 8:
                    p = E(s)
                    left, up = pred & 1 and x > 0, pred & 4 and y > 0
                    if left:
                        p += K[s - 1] - E(s - 1)
                    if up:
                        p += K[s - w] - E(s - w)
                    if left and up:
                        p -= K[s - w - 1] - E(s - w - 1)
                elif axis is None:
                    p = E(s)
                else:
                    def at(arr):
                        return lambda q: arr[off + q[1] * w + q[0]]
                    size = w if axis == 0 else h
                    p = interp(axis_samples(at(K), (x, y), axis, hh, size))
                    R = L if L is not None else U
                    if pred == 10 and L is not None and U is not None:
                        sl = signed32(L[s] - interp(axis_samples(at(L), (x, y), axis, hh, size)))
                        su = signed32(U[s] - interp(axis_samples(at(U), (x, y), axis, hh, size)))
                        p += fdiv(sl + su + 1, 2)
                    elif pred >= 9 and R is not None:
                        p += R[s] - interp(axis_samples(at(R), (x, y), axis, hh, size))
                p &= M32
                # context: the residual before in this sample's plan, and its row and column neighbours'
                nb = max(bitlen(out_z[c - 1][s]) if j > 0 else 0, bitlen(out_z[c - nj][s]) if k > 0 else 0)
                z = rd.get(8 * min(e_prev, 7) + min(nb, 7))
                zz[s] = z
                e_prev = bitlen(z)
                r = (z >> 1) ^ (-(z & 1) & ((1 << 8 * word) - 1))
                K[s] = (p + r) & ((1 << 8 * word) - 1) if word == 2 else (p + r) & M32
            off += w * h
        out.append(K)
        out_z.append(zz)
    return out


def decode_4d(rd, pred, run_blocks, nj, nk, word):
    """Predictors 11-16: each block of the run as a 4D array A(x, y, j, k) over the tile."""
    cubic_entry, surplus = (pred - 11) & 1, (pred - 11) >> 1
    P = sum(w * h for w, h in run_blocks)
    vals = [[None] * P for _ in range(nj * nk)]
    e_prev, off = 0, 0
    mask = (1 << 8 * word) - 1
    for w, h in run_blocks:
        dims = (w, h, nj, nk)
        A, Z = {}, {}
        S = 1
        while S < max(dims) - 1:
            S *= 2

        def code(pos, p, nbz):
            nonlocal e_prev
            z = rd.get(8 * min(e_prev, 7) + min(nbz, 7))
            e_prev = bitlen(z)
            r = (z >> 1) ^ (-(z & 1) & mask)
            A[pos] = (p + r) & mask
            Z[pos] = z

        def raster(steps):
            return [(x, y, j, k) for k in range(0, nk, steps[3]) for j in range(0, nj, steps[2])
                    for y in range(0, h, steps[1]) for x in range(0, w, steps[0])]

        for pos in raster((S, S, S, S)):  # the coarsest lattice: 4D Lorenzo
            p, nbz = 0, 0
            axes = [a for a in range(4) if pos[a] >= S]
            for m in range(1, 1 << len(axes)):
                sub = [axes[i] for i in range(len(axes)) if m >> i & 1]
                q = list(pos)
                for a in sub:
                    q[a] -= S
                p += A[tuple(q)] * (1 if len(sub) % 2 else -1)
            for a in axes:
                q = list(pos)
                q[a] -= S
                nbz = max(nbz, bitlen(Z[tuple(q)]))
            code(pos, p & M32, nbz)
        s2 = S
        while s2 >= 2:
            hh = s2 // 2
            for a in range(4):
                stp = [hh if b < a else s2 for b in range(4)]
                stp[a] = s2
                start = [0, 0, 0, 0]
                start[a] = hh
                pts = [(x, y, j, k) for k in range(start[3], nk, stp[3]) for j in range(start[2], nj, stp[2])
                       for y in range(start[1], h, stp[1]) for x in range(start[0], w, stp[0])]
                stp_b = [hh if b < a else s2 for b in range(4)]
                for pos in pts:
                    def interp_at(center):
                        vv = []
                        for o in (-3 * hh, -hh, hh, 3 * hh):
                            q = list(center)
                            q[a] += o
                            vv.append(A.get(tuple(q)) if 0 <= q[a] < dims[a] else None)
                        if a >= 2 and not cubic_entry:
                            vv[0] = vv[3] = None  # the mean or the copy on the entry axes
                        return interp(vv)
                    p = interp_at(pos)
                    sig, nbz = [], 0
                    for b in range(4):
                        if b == a or pos[b] < stp_b[b]:
                            continue
                        q = list(pos)
                        q[b] -= stp_b[b]
                        q = tuple(q)
                        sig.append(signed32(A[q] - interp_at(q)))
                        nbz = max(nbz, bitlen(Z[q]))
                    if pos[a] >= 3 * hh:
                        q = list(pos)
                        q[a] -= 2 * hh
                        nbz = max(nbz, bitlen(Z[tuple(q)]))
                    N, tot = len(sig), sum(sig)
                    if surplus == 1 and N:
                        p += fdiv(tot + N, 2 * N)
                    elif surplus == 2 and N:
                        p += fdiv(2 * tot + N, 2 * N)
                    code(pos, p & M32, nbz)
            s2 //= 2
        for (x, y, j, k), v in A.items():
            vals[k * nj + j][off + y * w + x] = v
        off += w * h
    return vals


def decode(path):
    data = open(path, "rb").read()
    B = blocks(data)
    face, indx = B["FACE"], B["INDX"]
    grids = [(u32(face, 320 * f + 4), u32(face, 320 * f + 8)) for f in range(6)]
    samples = {}
    for e in range(u32(indx, 0)):
        o = 8 + 64 * e
        level, f, j0, k0, nj, nk, codec = (u32(indx, o + 4 * i) for i in range(7))
        if level != 0 or codec != 5 or f == 5:
            continue
        offset, stored = u64(indx, o + 32), u64(indx, o + 40)
        raw = data[offset + 32:offset + 32 + stored]
        q, _, metric = struct.unpack_from("<ddI", raw, 0)
        word, pred, entropy = raw[20], raw[21], raw[22]
        assert entropy == 1 and metric in (0, 1), (entropy, metric)
        rd = Residuals(RangeDecoder(raw[24:]))
        run = blocks_of_run(grids, f)
        if pred <= 10:
            K = decode_2d(rd, pred, run, nj * nk, nj, word)
        else:
            K = decode_4d(rd, pred, run, nj, nk, word)
        if rd.rc.pos != len(raw) - 24:
            raise ValueError("bytes left after the last residual")
        for c, ks in enumerate(K):
            j, k = j0 + c % nj, k0 + c // nj
            for a, kv in enumerate(ks):
                v = np.float64(kv) * np.float64(q)
                tau = -np.log(max(1.0 - v, q / 4)) if metric == 0 else v
                samples[(f, j, k, a)] = np.float32(tau)
    return samples


def main():
    # face 5's runs are empty (section 4.4); the run index A is the fourth coordinate
    compare(sys.argv[1], decode(sys.argv[1]), lambda w: tuple(int(x) for x in w[1:5]),
            skip=lambda w: int(w[1]) == 5)


if __name__ == "__main__":
    main()
