#!/usr/bin/env python3
"""Where two renderers' pictures differ beyond their noise (pure Python).

Luminance of Radiance .hdr pictures (flat or run-length RGBE), box-reduced
by 2 (a 256-wide picture to 128, as `render compare --reduce 128`), then:

  residual.py table A1.hdr,A2.hdr B1.hdr[,B2.hdr] [--bsame]
      per box size: RMS of the signed relative difference between the mean
      of group A and the mean of group B, the RMS that noise explains (from
      A1-A2 and B1-B2; --bsame: B's pictures are as noisy as A's), the
      systematic rest, and the mean signed difference.
  residual.py map A.hdr[,..] B.hdr[,..] [--block 8]
      the signed difference of the group means in % per block of reduced
      pixels (+: A brighter).
  residual.py null H1.hdr H2.hdr T.hdr N1.hdr[,N2.hdr..] [--block 8]
      mean |T - mean(H1,H2)| (relative, per reduced pixel) against the same
      for independent pictures N of H's renderer: the noise-only figure for
      a single picture against the mean of two. Per block, 100 x (T's
      figure - the N's). Noise here is sparse (edges, glints), so the
      Gaussian rule (0.866 x mean |H1 - H2|) underestimates this null.
"""
import argparse
import math


def load(path):
    """(width, height, rows of luminance) of a Radiance picture."""
    with open(path, "rb") as f:
        while f.readline() not in (b"\n", b""):
            pass
        res = f.readline().split()
        h, w = int(res[1]), int(res[3])
        data = f.read()
    pos, rows = 0, []
    for _ in range(h):
        row = [[0] * w for _ in range(4)]
        if data[pos] == 2 and data[pos + 1] == 2 and 8 <= w < 32768:
            pos += 4
            for c in range(4):
                x = 0
                while x < w:
                    n = data[pos]
                    pos += 1
                    if n > 128:
                        n -= 128
                        row[c][x:x + n] = [data[pos]] * n
                        pos += 1
                    else:
                        row[c][x:x + n] = data[pos:pos + n]
                        pos += n
                    x += n
        else:
            for x in range(w):
                for c in range(4):
                    row[c][x] = data[pos + c]
                pos += 4
        out = []
        for x in range(w):
            e = row[3][x]
            if e == 0:
                out.append(0.0)
                continue
            s = math.ldexp(1.0, e - 136)
            r, g, b = ((row[c][x] + 0.5) * s for c in range(3))
            out.append(179.0 * (0.265 * r + 0.670 * g + 0.065 * b))
        rows.append(out)
    return w, h, rows


def reduce(img, k):
    w, h, lum = img
    W, H = w // k, h // k
    return W, H, [[sum(sum(lum[y][X * k:X * k + k]) for y in range(Y * k, Y * k + k)) / (k * k)
                   for X in range(W)] for Y in range(H)]


def mean_img(imgs):
    w, h, _ = imgs[0]
    return w, h, [[sum(i[2][y][x] for i in imgs) / len(imgs) for x in range(w)] for y in range(h)]


def rel(a, b):
    m = (a + b) / 2
    return (a - b) / m if m > 0 else 0.0


def rd(a, b):
    return [rel(x, y) for ra, rb in zip(a[2], b[2]) for x, y in zip(ra, rb)]


def ms(v):
    return sum(t * t for t in v) / len(v)


def group(arg, k=2):
    return [reduce(load(p), k) for p in arg.split(",")]


def table(args):
    A0, B0 = [load(p) for p in args.a.split(",")], [load(p) for p in args.b.split(",")]
    print("box  rms_cross  rms_noise  rms_syst  mean(A/B-1)")
    for k in (2, 4, 8, 16, 32):
        a, b = [reduce(i, k) for i in A0], [reduce(i, k) for i in B0]
        wa = ms(rd(a[0], a[1])) if len(a) > 1 else 0.0
        wb = ms(rd(b[0], b[1])) if len(b) > 1 else (wa if args.bsame else 0.0)
        noise = wa / 2 / len(a) + wb / 2 / len(b)
        cross = rd(mean_img(a), mean_img(b))
        c = ms(cross)
        print(f"{k:3d}  {math.sqrt(c):.4f}     {math.sqrt(noise):.4f}     "
              f"{math.sqrt(max(c - noise, 0.0)):.4f}    {sum(cross) / len(cross):+.4f}")


def blocks(w, h, b, f):
    """Rows of f(list of (x, y)) over blocks of b x b pixels."""
    return [[f([(x, y) for y in range(Y, min(Y + b, h)) for x in range(X, min(X + b, w))])
             for X in range(0, w, b)] for Y in range(0, h, b)]


def show(rows):
    for row in rows:
        print(" ".join(f"{v:+5.1f}" for v in row))


def signed_map(args):
    a, b = mean_img(group(args.a)), mean_img(group(args.b))

    def f(px):
        sa, sb = sum(a[2][y][x] for x, y in px), sum(b[2][y][x] for x, y in px)
        return 100 * rel(sa, sb)
    show(blocks(a[0], a[1], args.block, f))


def null(args):
    h1, h2, t = group(args.h1)[0], group(args.h2)[0], group(args.t)[0]
    ns = group(args.n)
    m = mean_img([h1, h2])
    tot = [0.0, 0.0]

    def f(px):
        st = sum(abs(rel(t[2][y][x], m[2][y][x])) for x, y in px)
        sn = sum(abs(rel(n[2][y][x], m[2][y][x])) for x, y in px for n in ns) / len(ns)
        tot[0] += st
        tot[1] += sn
        return 100 * (st - sn) / len(px)
    show(blocks(m[0], m[1], args.block, f))
    npx = m[0] * m[1]
    print(f"mean |T - mean(H1,H2)| {tot[0] / npx:.4f}; noise only (N): {tot[1] / npx:.4f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("table")
    s.add_argument("a")
    s.add_argument("b")
    s.add_argument("--bsame", action="store_true")
    s.set_defaults(run=table)
    s = sub.add_parser("map")
    s.add_argument("a")
    s.add_argument("b")
    s.add_argument("--block", type=int, default=8)
    s.set_defaults(run=signed_map)
    s = sub.add_parser("null")
    for name in ("h1", "h2", "t", "n"):
        s.add_argument(name)
    s.add_argument("--block", type=int, default=8)
    s.set_defaults(run=null)
    args = p.parse_args()
    args.run(args)


main()
