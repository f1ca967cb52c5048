"""Append to OUT the survivors (exit 0) and no-test mutants (33, 5) of a mutmut 3 run not yet listed there,
each with its diff (docs/mutation-testing.md); works while `mutmut run` is still going (it reads the
meta file that mutmut updates after every mutant).

usage: python tools/mutants_survivors.py CLONE MODULE_RELPATH OUT   (MODULE_RELPATH e.g.
certify/check/replay_spectrum.py; needs /tmp/mutvenv/bin/mutmut, or set MUTMUT)"""
import json, os, re, subprocess, sys, time
clone, mod, out = sys.argv[1:4]
for attempt in range(10):          # mutmut rewrites the meta file after every mutant: a read may catch it half-written
    try:
        d = json.load(open(f"{clone}/mutants/{mod}.meta"))["exit_code_by_key"]
        break
    except json.JSONDecodeError:
        time.sleep(0.5)
else:
    sys.exit(f"{clone}/mutants/{mod}.meta: not readable as JSON after 10 tries")
seen = set(re.findall(r"^##### (\S+)", open(out).read(), re.M)) if os.path.exists(out) else set()
sel = [k for k, v in d.items() if v in (0, 33, 5) and k not in seen]
with open(out, "a") as f:
    for k in sel:
        diff = subprocess.run([os.environ.get("MUTMUT", "/tmp/mutvenv/bin/mutmut"), "show", k], cwd=clone, capture_output=True, text=True).stdout
        lines = [l for l in diff.splitlines() if l[:1] in "+-" and not l.startswith(("+++", "---"))]
        f.write(f"##### {k} exit={d[k]}\n" + "\n".join(lines) + "\n")
print(len(sel), "new;", sum(v is not None for v in d.values()), "done of", len(d))
