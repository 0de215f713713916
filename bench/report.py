#!/usr/bin/env python3
"""BENCHMARKS.md from the CSV files of bench/run.sh, and its checker.

    bench/report.py write OUT_DIR BENCHMARKS.md   # tables, headline figures
    bench/report.py check OUT_DIR BENCHMARKS.md   # exit 1 if anything is missing

The paper's figures are those of Villatoro, Nebro and Fernandez,
"Distributed implementation of Radiance using PVM", section 7 (scene 2,
the conference room, where the paper gives it; scene 1 otherwise).
"""
import csv
import math
import os
import re
import sys

# The paper's Tables 2 to 6 and its animation figures.
PAPER_T2 = {64: (146.96, 13.14, 97.961, 6.535), 1024: (174.40, 11.88, 96.956, 6.407),
            4096: (177.72, 12.30, 97.969, 6.706)}  # scene 1: rays M and hours, off then on
PAPER_T3 = {"uniform": (1.30, 2.45, 4.66), "5r": (1.99, 3.96, 6.01), "5i": (2.08, 3.96, 7.25),
            "20r": (2.09, 3.60, 6.22), "20i": (2.02, 3.89, 6.98), "optimum": (2.07, 4.01, 7.37)}
PAPER_T4 = {1: (27.2, 1.0), 2: (27.1, 2.12), 4: (27.2, 4.00), 8: (27.2, 7.43)}  # scene 2
PAPER_T5 = {1: (27.2, 1.0), 2: (27.2, 1.76), 4: (27.2, 3.96), 8: (27.2, 7.62)}  # scene 2
PAPER_T6 = {2: (2.02, 2.02, 2.05, 2.02, 1.99), 4: (2.44, 3.81, 4.03, 3.96, 3.54),
            8: (2.64, 6.44, 6.87, 7.14, 6.48)}  # scene 2, windows 4 16 64 256 1024
PAPER_T6_WINDOWS = (4, 16, 64, 256, 1024)
PARTITION_NAMES = {"uniform": "Uniform", "5r": "Estim.5a (5 rays, counting rays)",
                   "5i": "Estim.5b (5 rays, counting intersections)",
                   "20r": "Estim.20a (20 rays, counting rays)",
                   "20i": "Estim.20b (20 rays, counting intersections)", "optimum": "Optimum"}
TEXT_COLUMNS = {"scene", "comparison", "mode", "program", "setting", "share", "partition",
                "balance", "source", "method", "figure", "target", "verdict", "paper", "note", "identical",
                "order"}
SECTIONS = ["Headline figures", "References", "Error against time", "Table 2", "Tables 3 and 4",
            "Table 5", "Table 6", "Animation", "Simulator output"]


def read(out, name):
    with open(os.path.join(out, name), newline="") as f:
        return list(csv.DictReader(f))


def meta(out):
    m = {}
    with open(os.path.join(out, "meta.txt")) as f:
        for line in f:
            k, _, v = line.rstrip("\n").partition("=")
            m[k] = v
    return m


def num(v):
    return float(v)


def fmt(v, d=3):
    if isinstance(v, str):
        return v
    if abs(v) >= 1e5:
        return f"{v:,.0f}"
    return f"{v:.{d}f}"


def table(head, rows):
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def error_pairs(rows, scene, mode, other=None):
    """(setting, ours, theirs) rows of one scene and mode, in setting order:
    theirs is rpict's default (1 thread) or rtrace's (every core), or
    `other`'s; settings it lacks are left out."""
    other = other or ("rpict" if mode == "single" else "rtrace")
    ours = [r for r in rows if r["scene"] == scene and r["mode"] == mode and r["program"] == "radfarm"]
    theirs = {r["setting"]: r for r in rows
              if r["scene"] == scene and r["mode"] == mode and r["program"] == other}
    return [(o["setting"], o, theirs[o["setting"]]) for o in ours if o["setting"] in theirs]


def pictures(r):
    """How many pictures a row's errors are the mean of (1 in old runs)."""
    return int(num(r.get("pictures") or "1"))


def headline(out, m):
    """Rows of (figure, measured, target, paper, note) and their CSV form."""
    et = read(out, "error_time.csv")
    scenes = list(dict.fromkeys(r["scene"] for r in et))
    rows = []
    for s in scenes:
        pairs = error_pairs(et, s, "single")
        ratios = [num(o["time_s"]) / num(t["time_s"]) for _, o, t in pairs]
        errs = [num(o["mean_rel"]) / num(t["mean_rel"]) for _, o, t in pairs]
        le = sum(e <= 1 for e in errs)
        n = pictures(pairs[0][1])
        ours = f"radfarm's mean error over {n} seeds" if n > 1 else "radfarm's error"
        upairs = error_pairs(et, s, "single", "rpict -u+")
        ue = [num(o["mean_rel"]) / num(t["mean_rel"]) for _, o, t in upairs]
        # The target is a time at rpict's error: met only where the error
        # is at or under rpict's expected (-u+) error at every setting too.
        at_error = all(e <= 1 for e in ue) if ue else le == len(pairs)
        rows.append((f"{s}: radfarm time / rpict time, 1 thread, worst setting", max(ratios),
                     "<= 0.7 at rpict's error", "-",
                     f"{ours} <= rpict's at {le} of {len(pairs)} settings",
                     "met" if max(ratios) <= 0.7 and at_error else "missed"))
        worst = max(range(len(errs)), key=errs.__getitem__)
        rows.append((f"{s}: radfarm's error / rpict's, 1 thread, worst setting", errs[worst], "<= 1",
                     "-", f"{ours} against rpict's default (-u-, one fixed draw) at "
                     f"{pairs[worst][0]}"))
        if upairs:
            worst = max(range(len(ue)), key=ue.__getitem__)
            rows.append((f"{s}: radfarm's error / rpict -u+'s, 1 thread, worst setting", ue[worst],
                         "<= 1", "-",
                         f"means over {n} and {pictures(upairs[0][2])} independent pictures "
                         f"(rpict's expected error); <= 1 at {sum(e <= 1 for e in ue)} of "
                         f"{len(ue)} settings; worst at {upairs[worst][0]}"))
        pairs = error_pairs(et, s, "cores")
        ratios = [num(o["time_s"]) / num(t["time_s"]) for _, o, t in pairs]
        le = sum(num(o["mean_rel"]) <= num(t["mean_rel"]) for _, o, t in pairs)
        rows.append((f"{s}: radfarm / rtrace -n {m['cores']} time, {m['cores']} cores, worst setting",
                     max(ratios), "-", "-",
                     f"radfarm's error <= rtrace's at {le} of {len(pairs)} settings"))
    refs = read(out, "references.csv")
    for s in scenes:
        halves = [num(r["mean_rel"]) for r in refs
                  if r["scene"] == s and r["comparison"].startswith("radfarm half")][0]
        rp = [num(r["mean_rel"]) for r in refs
              if r["scene"] == s and r["comparison"] == "rpict vs the reference"][0]
        rph = [num(r["mean_rel"]) for r in refs
               if r["scene"] == s and r["comparison"].startswith("rpict vs radfarm half")]
        rows.append((f"{s}: reference, half against half (mean rel. error)", halves, "<= 0.03", "-",
                     "the reference's own noise"))
        rows.append((f"{s}: rpict's picture at the reference's options against the reference",
                     rp, f"within the noise ({halves:.4f})", "-",
                     "one rpict picture against the mean of two halves (the same estimate "
                     f"would give {0.87 * halves:.4f})"))
        rpr = [num(r["mean_rel"]) for r in refs
               if r["scene"] == s and r["comparison"].startswith("rpict's reference")]
        rpp = [num(r["mean_rel"]) for r in refs
               if r["scene"] == s and r["comparison"] in ("rpict vs rpict -u+", "rpict -pj .67 vs rpict -pj .66")]
        if rpr and rpp:
            rows.append((f"{s}: rpict's reference (its two pictures, averaged) against ours",
                         rpr[0], f"within the noise ({halves:.4f})", "-",
                         f"reference against reference, both made alike; rpict's two pictures are "
                         f"{rpp[0]:.4f} apart (ours {halves:.4f}); the same estimate would give "
                         f"{halves / 2 ** 0.5:.4f}"))
        if rph:
            rows.append((f"{s}: rpict's picture against each half, mean",
                         sum(rph) / len(rph), f"half against half ({halves:.4f})", "-",
                         "the same estimate would give the halves' figure"))
    th = read(out, "threads.csv")
    for r in th:
        if int(r["threads"]) > 1:
            note = "same run, interleaved, medians"
            if r["identical"] != "-":
                note += "; images identical" if r["identical"] == "yes" else "; images DIFFER"
            rows.append((f"conference: radfarm {r['threads']} threads against 1 ({r['setting']})",
                         num(r["speedup"]), ">= 1.8", "-", note))
    t2 = read(out, "table2.csv")
    red = {}
    for key in dict.fromkeys((r["windows"], r.get("order", "backward")) for r in t2):
        off, on = ([num(r["rays"]) for r in t2 if (r["windows"], r.get("order", "backward")) == key
                    and r["share"] == s][0] for s in ("off", "on"))
        red[key] = 1 - on / off
    per = ", ".join(f"{n} {o} {100 * x:.1f}%" for (n, o), x in red.items())
    for word, pick in (("least", min), ("most", max)):
        key = pick(red, key=red.get)
        rows.append((f"Table 2: fewer rays with sharing, 4 clients ({word} over window counts "
                     f"and orders: {key[0]} {key[1]})", 100 * red[key], ">= 40%",
                     "33-45% (Table 2; the text says 55-65%)", "per window count: " + per))
    maps = [("simulate.txt", f"{m['farm_size']}-wide map at this machine's cost")]
    maps += [(f"simulate-1024-{c}.txt", f"1024x705 map at {w}") for c, w in
             (("own", "this machine's cost"), ("paper", "the paper's 3290 s"))
             if os.path.exists(os.path.join(out, f"simulate-1024-{c}.txt"))]
    for file, where in maps:
        sim = simulated(out, file)
        for p, target, paper in ((8, ">= 7.7", "7.62 scanbar, 7.87 windows (scene 1)"),
                                 (64, ">= 56", "-")):
            # Window rows without `*` charge only the pixels' cost (upper bounds).
            name, v = max(((k, s) for (k, c), s in sim.items() if c == p and "optimum" not in k
                           and not (k.startswith("window-") and not k.endswith("*"))),
                          key=lambda x: x[1])
            rows.append((f"best strategy on {p} clients (simulated, {where})", v, target, paper,
                         name))
    t4 = {(r["clients"], r["source"]): r for r in read(out, "table4.csv")}
    rows.append(("static 5b + load balancing, 2 clients (measured)", num(t4[("2", "measured")]["speedup"]),
                 "-", "2.12 (Table 4, scene 2)", "2 local clients of 1 thread against 1 thread"))
    t5 = {(r["clients"], r["source"]): r for r in read(out, "table5.csv")}
    rows.append(("scanbar, 2 clients (measured)", num(t5[("2", "measured")]["speedup"]), "-",
                 "1.76 (Table 5, scene 2)", "2 local clients of 1 thread against 1 thread"))
    an = {r["method"]: r for r in read(out, "animation.csv")}
    fbf, pool = an["frame by frame"], an["animation pool"]
    rows.append(("animation: frame-by-frame time / pool time", num(fbf["time_s"]) / num(pool["time_s"]),
                 "-", "2.58 (Mmack, 12 frames), 2.66 (Townhouse)",
                 f"rays {num(fbf['rays']) / num(pool['rays']):.2f}x"))
    rows = [(*r[:5], r[5] if len(r) > 5 else verdict(r[1], r[2])) for r in rows]
    with open(os.path.join(out, "headline.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["figure", "measured", "target", "verdict", "paper", "note"])
        for r in rows:
            w.writerow([r[0], f"{r[1]:.4f}", r[2], r[5], r[3], r[4]])
    return rows


def verdict(measured, target):
    """`met` or `missed` for a target written `<= X`, `>= X`, `>= X%`, or
    a bound in brackets (`within the noise (X)`: at most X); `-` where
    there is no target. Nothing is rounded: 0.0104 misses `(0.0101)`."""
    if target == "-":
        return "-"
    m = re.match(r"([<>]=)\s*([0-9.]+)", target) or re.search(r"\(()([0-9.]+)\)", target)
    if not m:
        raise ValueError(f"no rule for the target {target!r}")
    bound = float(m.group(2))
    ok = measured >= bound if m.group(1) == ">=" else measured <= bound
    return "met" if ok else "missed"


def simulated(out, name="simulate.txt"):
    """{(strategy, clients): speedup} from a `render simulate` output."""
    sim = {}
    with open(os.path.join(out, name)) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 3 and parts[1].isdigit():
                sim[(parts[0], int(parts[1]))] = float(parts[2])
    return sim


def write(out, md):
    m = meta(out)
    rel = os.path.relpath(out, os.path.dirname(os.path.abspath(md)))
    img = lambda name: f"![{name}]({rel}/{name})\n"  # noqa: E731
    doc = ["# Benchmarks\n\n",
           f"Made by `{m['command']}` ({m['mode']} mode, scale {m['scale']}, {m['reps']} timed "
           f"repeats, {m['profile']} build) on {m['date']}, commit {m['commit']}, in "
           f"{float(m['total_s']) / 60:.1f} minutes (build {float(m['build_s']):.0f} s).\n\n",
           f"Machine: {m['cores']} cores, {m['cpu']}, {m['memory']}; load average "
           f"{m['load_start']} at the start, {m['load_end']} at the end (the machine is shared: "
           "times are noisy; every ratio is of runs interleaved in this run, medians of the repeats).\n\n",
           f"Options given to every run: `{m['common']}`. CSV files and plots: `{rel}/`.\n"]
    if m["mode"] == "quick":
        doc.append("\n**Quick mode**: small pictures, for checking that every table is made; "
                   "its figures are not the ones to quote (see the full run).\n")
    doc.append("\n## Headline figures\n\n")
    heads = headline(out, m)
    met = sum(h[5] == "met" for h in heads)
    missed = sum(h[5] == "missed" for h in heads)
    doc.append(f"Targets: {met} met, {missed} missed (a figure against its target as measured, "
               "unrounded; `-` where there is none).\n\n")
    doc.append(table(["figure", "measured", "target", "met?", "paper", "note"],
                     [(h[0], h[1], h[2], h[5], h[3], h[4]) for h in heads]))
    for h in heads:
        print(f"{h[0]}: {fmt(h[1])} (target {h[2]}: {h[5]}; paper {h[3]}; {h[4]})")

    doc.append("\n## References\n\nConverged references, one per scene: "
               f"`{m['ref']}`, radfarm on every core as two halves (`--seed 1`, `--seed 2`) "
               "averaged with pcomb; and rpict at the same options compared with it. Cached in "
               "target/bench-cache (key: the scene's files, view, options).\n\n")
    doc.append(table(["scene", "comparison", "mean rel. error", "rel. RMSE", "time (s)"],
                     [(r["scene"], r["comparison"], num(r["mean_rel"]), num(r["rel_rmse"]),
                       num(r["time_s"]) if r["time_s"] != "-" else "-")
                      for r in read(out, "references.csv")]))

    et = read(out, "error_time.csv")
    doc.append(f"\n## Error against time\n\n{m['size']}x{m['size']} pictures (rpict's -ps 4 for "
               "rpict and radfarm; rtrace traces every pixel), errors against the reference after "
               "box reduction to 128x128. Times are wall seconds including loading (and oconv).\n")
    if any(pictures(r) > 1 for r in et):
        doc.append("\nWhere a program's row is the mean of several pictures (radfarm at several "
                   "`--seed`s, rpict `-u+`), the errors are means over them and `sd` is the "
                   "standard deviation of one picture's mean relative error; the time is the "
                   "median. rpict's default `-u-` draws from one fixed random table, so its "
                   "picture is the same every run: one draw of its noise. `rpict -u+` pictures "
                   "are seeded by the clock and independent; their mean is rpict's expected "
                   "error.\n")
    for s in dict.fromkeys(r["scene"] for r in et):
        for mode, other in (("single", "rpict"), ("cores", f"rtrace -n {m['cores']}")):
            label = "1 thread" if mode == "single" else f"{m['cores']} cores"
            doc.append(f"\n### {s}, {label}: radfarm against {other}\n\n")
            pairs = error_pairs(et, s, mode)
            if mode == "single":
                extra = {st: t for st, _, t in error_pairs(et, s, mode, "rpict -u+")}
                head = ["setting", "radfarm s", "rpict s", "time ratio", "radfarm mean rel. (sd, n)",
                        "rpict mean rel.", "error ratio", "rpict -u+ mean rel. (sd, n)", "radfarm RMSE",
                        "rpict RMSE"]
                spread = lambda r: f"{num(r['mean_rel']):.4f} ({num(r.get('mean_rel_sd') or '0'):.4f}, {pictures(r)})"
                doc.append(table(head, [
                    (st, num(o["time_s"]), num(t["time_s"]), num(o["time_s"]) / num(t["time_s"]),
                     spread(o), f"{num(t['mean_rel']):.4f}", num(o["mean_rel"]) / num(t["mean_rel"]),
                     spread(extra[st]) if st in extra else "-", num(o["rel_rmse"]),
                     num(t["rel_rmse"])) for st, o, t in pairs]))
            else:
                doc.append(table(["setting", "radfarm s", f"{other} s", "time ratio",
                                  "radfarm mean rel.", f"{other} mean rel.", "radfarm RMSE",
                                  f"{other} RMSE"],
                                 [(st, num(o["time_s"]), num(t["time_s"]),
                                   num(o["time_s"]) / num(t["time_s"]), num(o["mean_rel"]),
                                   num(t["mean_rel"]), num(o["rel_rmse"]), num(t["rel_rmse"]))
                                  for st, o, t in pairs]))
            doc.append("\n" + img(f"error-{s}-{mode}.png"))

    t2 = read(out, "table2.csv")
    doc.append(f"\n## Table 2\n\nWindow strategy, 4 local clients of one thread, conference room, "
               f"`{m['farm_opts']}`, {m['farm_size']}x{m['farm_size']}; measured. Paper: scene 1 "
               "(Mmack), rays in millions and hours.\n\n")
    doc.append(table(["windows", "order", "sharing", "rays", "time (s)", "paper rays (M)",
                      "paper time (h)"],
                     [(r["windows"], r.get("order", "backward"), r["share"], num(r["rays"]),
                       num(r["time_s"]),
                       PAPER_T2[int(r["windows"])][0 if r["share"] == "off" else 2],
                       PAPER_T2[int(r["windows"])][1 if r["share"] == "off" else 3]) for r in t2]))

    t3 = read(out, "table3.csv")
    doc.append("\n## Tables 3 and 4\n\nStatic partitions. Speedups with 2, 4 and 8 clients are "
               "simulated (`render simulate` on the sequential render's cost map); the `2 measured` "
               "column is 2 local clients of one thread against one thread, in this run. Paper: "
               "Table 3, scene 2, without load balancing.\n\n")
    rows3 = []
    for part in PARTITION_NAMES:
        for lb in ("off", "on"):
            sel = {(r["clients"], r["source"]): r for r in t3 if r["partition"] == part and r["balance"] == lb}
            meas = sel.get(("2", "measured"))
            paper = PAPER_T3[part] if lb == "off" else ("-",) * 3
            rows3.append((PARTITION_NAMES[part], lb,
                          *(num(sel[(str(p), "simulated")]["speedup"]) for p in (2, 4, 8)),
                          num(meas["speedup"]) if meas else "-", *paper))
    doc.append(table(["partition", "balance", "2 sim.", "4 sim.", "8 sim.", "2 measured",
                      "paper 2", "paper 4", "paper 8"], rows3))
    doc.append("\nTable 4: static, estimate of 5 rays counting intersections, with load balancing "
               "(simulated rows carry the cost map's rays: the simulator does not change rays). Measured "
               "times include the estimate, as the paper's do; simulated ones leave it out.\n\n")
    doc.append(table(["clients", "rays", "speedup", "source", "paper rays (M)", "paper speedup"],
                     [(r["clients"], num(r["rays"]), num(r["speedup"]), r["source"],
                       *PAPER_T4.get(int(r["clients"]), ("-", "-"))) for r in read(out, "table4.csv")]))

    doc.append("\n## Table 5\n\nScanbar strategy (measured: 2 local clients of one thread against "
               "one; simulated: the cost map).\n\n")
    doc.append(table(["clients", "rays", "speedup", "source", "paper rays (M)", "paper speedup"],
                     [(r["clients"], num(r["rays"]), num(r["speedup"]), r["source"],
                       *PAPER_T5.get(int(r["clients"]), ("-", "-"))) for r in read(out, "table5.csv")]))

    t6 = read(out, "table6.csv")
    wins = list(dict.fromkeys(int(r["windows"]) for r in t6))
    doc.append("\n## Table 6\n\nWindow strategy, speedup by windows and clients. Simulated "
               "speedups charge each window the rays it traced in a one-client window render (the "
               "pattern restart included) at the sequential render's seconds per ray; the measured "
               "row is 2 local clients in this run. "
               "Paper: scene 2.\n\n")
    rows6 = []
    for src, p in [("measured", 2)] + [("simulated", int(c)) for c in
                                         dict.fromkeys(r["clients"] for r in t6 if r["source"] == "simulated")]:
        sel = {int(r["windows"]): r for r in t6 if r["source"] == src and int(r["clients"]) == p}
        rows6.append((f"{p} clients ({src})", *(num(sel[n]["speedup"]) for n in wins)))
        if src == "simulated" and p in PAPER_T6:
            rows6.append((f"{p} clients (paper)",
                          *(PAPER_T6[p][PAPER_T6_WINDOWS.index(n)] if n in PAPER_T6_WINDOWS else "-"
                            for n in wins)))
    doc.append(table(["clients"] + [f"{n} windows" for n in wins], rows6))
    meas = [r for r in t6 if r["source"] == "measured"]
    doc.append("\nRays of the measured 2-client renders: " +
               ", ".join(f"{r['windows']} windows {num(r['rays']):,.0f}" for r in meas) + ".\n\n")
    doc.append(img("table6.png"))

    doc.append(f"\n## Animation\n\nThe 12-frame walk (scenes/conference/walk.views), "
               f"{m['anim_size']}x{m['anim_size']}, `{m['farm_opts']}`, 2 local clients of one "
               "thread, 25 windows a frame; measured. Paper: Mmack, 12 frames on 8 clients, 15.42 h "
               "frame by frame against 5.98 h for the pool.\n\n")
    doc.append(table(["method", "frames", "rays", "time (s)"],
                     [(r["method"], r["frames"], num(r["rays"]), num(r["time_s"]))
                      for r in read(out, "animation.csv")]))
    with open(os.path.join(out, "simulate.txt")) as f:
        doc.append("\n## Simulator output\n\n`render simulate` on the cost map (every strategy; "
                   "`+lb` is load balancing):\n\n```\n" + f.read() + "```\n")
    for c, what in (("own", "at this machine's cost"),
                    ("paper", "scaled to the paper's sequential time (0.914 h = 3290 s)")):
        path = os.path.join(out, f"simulate-1024-{c}.txt")
        if os.path.exists(path):
            with open(path) as f:
                doc.append(f"\n`render simulate` on the 1024x705 `-ab 1` map, {what}, windows "
                           "charged what one-client window renders measured, the server 6 us a "
                           "message:\n\n```\n" + f.read() + "```\n")
    with open(md, "w") as f:
        f.write("".join(doc))


REQUIRED = {
    "threads.csv": (("threads",), [("1",)]),
    "table2.csv": (("windows", "share"), [(w, s) for w in ("64", "1024", "4096") for s in ("off", "on")]),
    "table3.csv": (("partition", "balance", "clients", "source"),
                   [(p, b, c, "simulated") for p in PARTITION_NAMES for b in ("off", "on")
                    for c in ("2", "4", "8")]),
    "table4.csv": (("clients", "source"), [("1", "measured"), ("2", "measured")] +
                   [(c, "simulated") for c in ("2", "4", "8")]),
    "table5.csv": (("clients", "source"), [("1", "measured"), ("2", "measured")] +
                   [(c, "simulated") for c in ("2", "4", "8", "64")]),
    "table6.csv": (("windows", "clients", "source"),
                   [(w, "2", "measured") for w in ("4", "16", "64", "256", "1024")] +
                   [(w, c, "simulated") for w in ("4", "16", "64", "256", "1024")
                    for c in ("2", "4", "8", "64")]),
    "animation.csv": (("method",), [("frame by frame",), ("animation pool",)]),
}


def check(out, md):
    bad = []
    files = sorted(f for f in os.listdir(out) if f.endswith(".csv"))
    for name in ["references.csv", "error_time.csv", "headline.csv"] + list(REQUIRED):
        if name not in files:
            bad.append(f"{name}: missing")
    for name in files:
        rows = read(out, name)
        if not rows:
            bad.append(f"{name}: no rows")
        for i, r in enumerate(rows):
            for k, v in r.items():
                if v is None or v.strip() == "":
                    bad.append(f"{name}:{i + 2}: {k} is empty")
                elif k not in TEXT_COLUMNS:
                    try:
                        if not math.isfinite(float(v)):
                            bad.append(f"{name}:{i + 2}: {k} is {v}")
                    except ValueError:
                        bad.append(f"{name}:{i + 2}: {k} = {v!r} is not a number")
        if name in REQUIRED:
            keys, want = REQUIRED[name]
            have = {tuple(r[k] for k in keys) for r in rows}
            bad += [f"{name}: no row {dict(zip(keys, w))}" for w in want if w not in have]
    if "error_time.csv" in files:
        et = read(out, "error_time.csv")
        for s in dict.fromkeys(r["scene"] for r in et):
            for mode, prog in (("single", "radfarm"), ("single", "rpict"), ("cores", "radfarm"),
                               ("cores", "rtrace")):
                n = sum(r["scene"] == s and r["mode"] == mode and r["program"] == prog for r in et)
                if n < 2:
                    bad.append(f"error_time.csv: {s} {mode} {prog} has {n} settings (at least 2)")
            m = meta(out)
            want = [("radfarm", len(m.get("seeds", "0").split()))]
            if int(m.get("rpict_random", "0")) > 0:
                want.append(("rpict -u+", int(m["rpict_random"])))
            for prog, n in want:
                rs = [r for r in et if r["scene"] == s and r["mode"] == "single" and r["program"] == prog]
                if not rs:
                    bad.append(f"error_time.csv: {s} has no {prog} rows")
                bad += [f"error_time.csv: {s} {prog} at {r['setting']}: {pictures(r)} pictures, "
                        f"not {n}" for r in rs if pictures(r) != n]
    if "threads.csv" in files:
        bad += [f"threads.csv: {r['threads']} threads gave a different image at {r['setting']}"
                for r in read(out, "threads.csv") if r["identical"] == "no"]
    pngs = [f for f in os.listdir(out) if f.endswith(".png")]
    if not any(f.startswith("error-") for f in pngs) or "table6.png" not in pngs:
        bad.append(f"plots missing in {out}")
    bad += [f"{out}/{f}: empty" for f in pngs if os.path.getsize(os.path.join(out, f)) == 0]
    text = open(md).read() if os.path.exists(md) else ""
    bad += [f"{md}: no section {s}" for s in SECTIONS if f"## {s}" not in text]
    if re.search(r"\b(nan|inf)\b", text, re.IGNORECASE):
        bad.append(f"{md}: a figure is NaN or infinite")
    for b in bad:
        print(f"bench check: {b}", file=sys.stderr)
    print(f"bench check: {len(files)} tables, {len(bad)} problems", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] not in ("write", "check"):
        sys.exit(__doc__)
    if sys.argv[1] == "write":
        write(sys.argv[2], sys.argv[3])
    sys.exit(check(sys.argv[2], sys.argv[3]) if sys.argv[1] == "check" else 0)
