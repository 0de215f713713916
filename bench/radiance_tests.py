#!/usr/bin/env python3
"""The parsing and arithmetic of bench/radiance-tests.sh.

    radiance_tests.py plan RAD.txt VIEWDIR HELP.txt PLAN.tsv  # rad's commands, sorted
    radiance_tests.py census RENDER.err                      # unsupported types
    radiance_tests.py compare REF.hdr TEST.hdr               # radcompare's figures
    radiance_tests.py table RESULTS.tsv                       # markdown table + summary

`plan` reads what `rad -n -e -v VIEW NAME.rif` printed and writes one
line per step, tab-separated: `prep CMD` (oconv, mkillum, mkpmap: run
with sh as rad would, keeping mkillum's output), `rpict CMD` (the
ambient overture, then the picture; `rpict_prep CMD`: mkpmap, which
only rpict reads), `pfilt OPTS...` (rad's own
reduction of the picture, without its input), `inputs FILE...` (the
scene files for radfarm: oconv's inputs, inline commands written to
files, mkillum's output), `ours_pre ARGS...`, `ours ARGS...` (radfarm's
options for the same two renders), `dropped OPT...` (rpict options left
out, see DROPPABLE), `blocked OPT...` (rpict options radfarm lacks),
`amb FILE`, `unf FILE`, `hdr FILE`.

`compare` computes what Radiance's radcompare (src/util/radcompare.c)
tests on two pictures: for each pixel two values, the mean of the three
channels and the channel that is largest in REF, and for each the
relative difference d = |a - b| / max(REL, (|a| + |b|) / 2) with
REL = 0.007 (radcompare's `-rel`, a floor on the denominator, not a
tolerance). It prints `mean rms max`: the mean of d, its root mean
square (radcompare's RMS, limit 0.1) and its largest value (limit 1.5).
The headers are not compared (radcompare compares them too).
"""
import array
import math
import os
import re
import shlex
import subprocess
import sys

REL, RMS_LIMIT, MAX_LIMIT = 0.007, 0.1, 1.5

# rpict's options and how many values each takes (Radiance's
# getrenderopt, getviewopt, rpict's main); switches take none.
ARITY = {"-vp": 3, "-vd": 3, "-vu": 3, "-av": 3, "-me": 3, "-ma": 3, "-cw": 2}
for w in ("vh vv vo va vs vl vf x y ps pt pj pa pm pd dj ds dt dc dr dp ss st ab aa ar ad "
          "as aw ae ai aE aI af am mg ms lr lw t S o r z ro P PP e cs").split():
    ARITY["-" + w] = 1
SWITCHES = ("-i", "-u", "-bv", "-dv", "-w", "-I")
# rpict options radfarm may lack that change nothing it is judged on:
# -u (rpict's seed; radfarm's random numbers are keyed by pixel and
# sample), -ms (mist sampling: only a mist, which radfarm would report as
# an unsupported type, reads it), -t (progress reports).
DROPPABLE = ("-u", "-ms", "-t")


def words(tokens, viewdir):
    """rpict's arguments as (option, values) pairs, `@file`s expanded."""
    out, i = [], 0
    while i < len(tokens):
        t = tokens[i]
        if t.startswith("@"):
            with open(os.path.join(viewdir, t[1:])) as f:
                text = "\n".join(ln for ln in f if not ln.lstrip().startswith("#"))
            out += words(shlex.split(text), viewdir)
            i += 1
            continue
        base = t.rstrip("+-") if t.rstrip("+-") in SWITCHES else t
        if base in SWITCHES or re.fullmatch(r"-vt[a-z]", t):
            out.append((t, []))
            i += 1
        elif t == "-ap":  # photon map: a file and an optional count
            n = 2 if i + 2 < len(tokens) and re.fullmatch(r"[0-9]+", tokens[i + 2]) else 1
            out.append((t, tokens[i + 1:i + 1 + n]))
            i += 1 + n
        else:
            n = ARITY.get(t)
            if n is None:
                raise SystemExit(f"radiance_tests.py: unknown rpict option {t!r}")
            out.append((t, tokens[i + 1:i + 1 + n]))
            i += 1 + n
    return out


def supported(help_text):
    """The rpict options `render --help` names."""
    found = set(re.findall(r"rpict (-[A-Za-z]+)", help_text))
    found |= set(re.findall(r"^\s+(-a[A-Za-z])\s", help_text, re.M))
    return found


def radfarm_args(opts, ok, amb):
    """radfarm's arguments for rpict's `opts`: (args, dropped, blocked)."""
    args, dropped, blocked = [], [], []
    # rpict takes the last of a repeated option; radfarm's clap refuses
    # repeats except of view and ambient options, which it applies in order.
    last = {o: k for k, (o, _) in enumerate(opts)}
    opts = [(o, v) for k, (o, v) in enumerate(opts)
            if k == last[o] or o.startswith("-v") or (o.startswith("-a") and o != "-af")]
    for opt, vals in opts:
        base = opt.rstrip("+-") if opt.rstrip("+-") in SWITCHES else opt
        if opt == "-af":
            args += ["--af", amb]
        elif opt.startswith("-v") or base in ok:
            args += [opt] + vals
        elif base in DROPPABLE:
            dropped.append(" ".join([opt] + vals))
        elif base not in blocked:
            blocked.append(base)
    return args, dropped, blocked


def plan(rad_txt, viewdir, help_txt, out):
    with open(help_txt) as f:
        ok = supported(f.read())
    cmds = [ln.strip() for ln in open(rad_txt) if ln.startswith("\t")]
    # mkillum's output has a random name (rad's temporary file): give it a
    # fixed one, so that rad's commands key the rpict cache.
    for c in cmds:
        tok = shlex.split(c)
        if tok[0] == "mkillum":
            tmp = tok[tok.index(">") + 1]
            cmds = [re.sub(rf"\b{re.escape(tmp)}\b", "mkillum_out.rad", x) for x in cmds]
    steps, inputs, rpicts, ill = [], None, [], []
    for c in cmds:
        tok = shlex.split(c)
        if tok[0] == "rm":
            continue  # keep mkillum's output (radfarm reads it)
        if tok[0] == "rpict":
            rpicts.append((c, tok))
        elif tok[0] == "pfilt":
            steps.append(["pfilt"] + tok[1:-3])
            steps.append(["unf", tok[-3]])
            steps.append(["hdr", tok[-1]])
        elif tok[0] == "mkpmap":
            steps.append(["rpict_prep", c])  # photon maps: rpict's alone
        else:
            steps.append(["prep", c])
            if tok[0] == "oconv" and inputs is None:
                files = tok[1:tok.index(">")]
                inputs = [f for f in files if not f.startswith("-")]
            elif tok[0] == "oconv" and "-i" in tok and tok[0:2] != ["oconv", "-i"]:
                ill += tok[tok.index("-i") + 2:tok.index(">")]
    scene = []
    for k, f in enumerate(inputs or []):
        if f.startswith("!"):
            name = f"inline{k}.rad"
            with open(os.path.join(viewdir, name), "w") as g:
                g.write(f + "\n")
            scene.append(name)
        else:
            scene.append(f)
    steps.append(["inputs"] + scene + ill)
    dropped, blocked = [], []
    for k, (c, tok) in enumerate(rpicts):
        steps.append(["rpict", c])
        gt = tok.index(">")
        opts = words(tok[1:gt - 1], viewdir)
        args, d, b = radfarm_args(opts, ok, "ours.amb")
        dropped += [x for x in d if x not in dropped]
        blocked += [x for x in b if x not in blocked]
        last = k == len(rpicts) - 1
        steps.append(["ours" if last else "ours_pre"] + args)
        if last and not any(s[0] == "hdr" for s in steps):
            steps.append(["hdr", tok[gt + 1]])
        if any(o == "-af" for o, _ in opts):
            steps.append(["amb", next(v[0] for o, v in opts if o == "-af")])
    steps.append(["dropped"] + dropped)
    steps.append(["blocked"] + blocked)
    with open(out, "w") as g:
        for s in steps:
            g.write("\t".join(s) + "\n")


def needs(plan_tsv, viewdir, *absent):
    """Which of the `absent` files the scene reads, following file names
    from radfarm's inputs and rad's `objects` through every text file."""
    names = set(os.listdir(viewdir)) | set(absent)
    todo = []
    for line in open(plan_tsv):
        f = line.rstrip("\n").split("\t")
        if f[0] == "inputs":
            todo += f[1:]
    seen, found = set(), []
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        if f in absent and f not in found:
            found.append(f)
        path = os.path.join(viewdir, f)
        if not os.path.isfile(path) or f.endswith((".hdr", ".octf", ".oct", ".rtm")):
            continue
        text = open(path, errors="replace").read()
        todo += [t for t in re.findall(r"[\w.-]+", text) if t in names]
    print(",".join(sorted(found)))


def census(err_file):
    """Unsupported types from radfarm's --skip-unsupported warnings."""
    found = re.findall(r'unsupported type "([^"]+)"', open(err_file).read())
    print(",".join(dict.fromkeys(found)))


def pixels(path):
    res = subprocess.run(["getinfo", "-d", path], capture_output=True, text=True, check=True)
    data = subprocess.run(["pvalue", "-h", "-H", "-df", path], capture_output=True,
                          check=True).stdout
    vals = array.array("f")
    vals.frombytes(data)
    return res.stdout.split(":", 1)[-1].split(), vals


def rel2(a, b):
    d = a - b
    av = 0.5 * (abs(a) + abs(b))
    return d * d / max(av, REL) ** 2


def compare(ref, test):
    (rr, a), (rt, b) = pixels(ref), pixels(test)
    if rr != rt or len(a) != len(b):
        raise SystemExit(f"radiance_tests.py: sizes differ: {ref} {rr}, {test} {rt}")
    total, big, n = 0.0, 0.0, 0
    s_mean = 0.0
    for i in range(0, len(a), 3):
        p, q = a[i:i + 3], b[i:i + 3]
        c = 1 if p[1] > p[0] else 0  # REF's largest channel, as radcompare picks it
        if p[2] > p[c]:
            c = 2
        for x, y in ((sum(p) / 3, sum(q) / 3), (p[c], q[c])):
            d2 = rel2(x, y)
            total += d2
            s_mean += math.sqrt(d2)
            big = max(big, d2)
            n += 1
    print(f"{s_mean / n:.5f} {math.sqrt(total / n):.5f} {math.sqrt(big):.5f}")


COLUMNS = ("rif view status against ours_mean ours_rms ours_max rpict_mean rpict_rms "
           "rpict_max ours_s rpict_s blocked missing dropped commit res").split()


def read_tsv(path):
    """Rows as dicts; a column an older file lacks reads as "-"."""
    with open(path) as f:
        head = f.readline().rstrip("\n").split("\t")
        rows = [dict(zip(head, ln.rstrip("\n").split("\t"))) for ln in f if ln.strip()]
    return [{c: r.get(c, "-") for c in COLUMNS} for r in rows]


def merge(tsv, *new_rows):
    """Rows of `new_rows` files replace those of the same view in `tsv`."""
    rows = {(r["rif"], r["view"]): r for r in read_tsv(tsv)} if os.path.exists(tsv) else {}
    for f in new_rows:
        for r in read_tsv(f):
            rows[(r["rif"], r["view"])] = r
    with open(tsv, "w") as g:
        g.write("\t".join(COLUMNS) + "\n")
        for k in sorted(rows):
            g.write("\t".join(rows[k].get(c, "-") for c in COLUMNS) + "\n")


def figs(r, who):
    v = [r[f"{who}_{k}"] for k in ("mean", "rms", "max")]
    return "-" if "-" in v else "/".join(v)


def table(tsv):
    rows = read_tsv(tsv)
    print("| rif | view | res | status | against | radfarm vs it (mean/rms/max) "
          "| rpict vs ref (mean/rms/max) | radfarm s | rpict s | radfarm/rpict | notes |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ratio = "-"
        if re.fullmatch(r"[0-9.]+", r["ours_s"]) and re.fullmatch(r"[0-9.]+", r["rpict_s"]):
            ratio = f"{float(r['ours_s']) / float(r['rpict_s']):.2f}"
        notes = []
        if r["missing"] != "-":
            notes.append(f"missing input {r['missing']} (stand-in)")
        if r["dropped"] != "-":
            notes.append(f"not given to radfarm: {r['dropped']}")
        print(f"| {r['rif']} | {r['view']} | {r.get('res', '-')} | {r['status']} | {r['against']} | {figs(r, 'ours')} "
              f"| {figs(r, 'rpict')} | {r['ours_s']} | {r['rpict_s']} | {ratio} "
              f"| {'; '.join(notes) or '-'} |")
    count = lambda p: sum(1 for r in rows if p(r["status"]))
    blockers = {}
    for r in rows:
        if r["blocked"] != "-":
            for t in r["blocked"].split(","):
                blockers[t] = blockers.get(t, 0) + 1
    floor = [r for r in rows if r["rpict_rms"] != "-"]
    floor_ok = sum(1 for r in floor if verdict(r["rpict_rms"], r["rpict_max"]) == "pass")
    print()
    print(f"{len(rows)} views: {count(lambda s: s == 'pass')} pass, "
          f"{count(lambda s: s == 'fail')} fail, {count(lambda s: s.startswith('blocked'))} blocked, "
          f"{count(lambda s: s == 'timeout')} timeout, {count(lambda s: s.startswith('error'))} error; "
          f"{sum(1 for r in rows if r['missing'] != '-')} need a missing input (stand-in, "
          f"compared with a fresh rpict render); rpict's own fresh render passes against ref/ "
          f"in {floor_ok} of {len(floor)}.")
    order = sorted(blockers.items(), key=lambda kv: (-kv[1], kv[0]))
    print("Blocking: " + (", ".join(f"{t} ({n})" for t, n in order) or "nothing") + ".")


def verdict(rms, mx):
    return "pass" if float(rms) <= RMS_LIMIT and float(mx) <= MAX_LIMIT else "fail"


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "plan":
        plan(*args)
    elif cmd == "needs":
        needs(*args)
    elif cmd == "census":
        census(*args)
    elif cmd == "compare":
        compare(*args)
    elif cmd == "verdict":
        print(verdict(*args))
    elif cmd == "merge":
        merge(*args)
    elif cmd == "table":
        table(*args)
    else:
        raise SystemExit(__doc__)
