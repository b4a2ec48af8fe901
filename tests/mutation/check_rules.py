#!/usr/bin/env python3
"""Removes one safety rule at a time and expects a red test (tests/mutation/README.md).

Each rule in tests/mutation/*.rules names a source file, an exact text that occurs there once
(the rule) and its replacement (the rule removed), and the gtest target whose tests must catch the
removal. For each: apply, build the target, run it, restore the file. A rule whose removal leaves
every test green (or no longer applies, or no longer compiles) is reported and the exit status is 1,
unless the rule says `redundant = <why>`: a defensive check that no input can reach past an
earlier one (removing it cannot change behaviour, so no test can go red); those are listed as such.
  tests/mutation/check_rules.py --build build [--only ID ...] [--list] [--markdown out.md]
"""
import argparse
import configparser
import os
import pathlib
import re
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
HERE = pathlib.Path(__file__).resolve().parent


def load_rules(paths):
    rules = []
    for path in paths:
        cp = configparser.ConfigParser(interpolation=None)
        cp.optionxform = str
        cp.read(path)
        for rid in cp.sections():
            s = cp[rid]
            # Values are stripped by configparser; "\n" in from/to stands for a line break.
            unescape = lambda v: v.replace("\\n", "\n")
            rules.append(dict(id=rid, rule=s["rule"], file=s["file"], target=s["target"],
                              frm=unescape(s["from"]), to=unescape(s.get("to", "")),
                              redundant=s.get("redundant", ""), source=path.name))
    return rules


def find_binary(build, target):
    for p in pathlib.Path(build).rglob(target):
        if p.is_file() and os.access(p, os.X_OK):
            return p
    sys.exit(f"check_rules: no executable '{target}' under {build} (built?)")


def build(build_dir, target, jobs):
    r = subprocess.run(["cmake", "--build", build_dir, "-j", str(jobs), "--target", target],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return r.returncode == 0, r.stdout


def run_tests(binary, timeout_s):
    """Returns (exit code, names of failed tests); a crash or timeout counts as red."""
    try:
        r = subprocess.run([str(binary), "--gtest_color=no"], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=timeout_s,
                           env=dict(os.environ, TUNNELFLY_SOURCE_DIR=str(ROOT)))
    except subprocess.TimeoutExpired:
        return -1, ["(timeout)"]
    failed = sorted(set(re.findall(r"^\[  FAILED  \] (\S+\.\S+?)(?:,| \(|$)", r.stdout, re.M)))
    if r.returncode != 0 and not failed:
        failed = [f"(exit {r.returncode}, no FAILED line: crash?)"]
    return r.returncode, failed


def check(rule, args):
    path = ROOT / rule["file"]
    original = path.read_text()
    if original.count(rule["frm"]) != 1:
        return "stale", f"rule text occurs {original.count(rule['frm'])} times in {rule['file']}"
    try:
        path.write_text(original.replace(rule["frm"], rule["to"], 1))
        ok, log = build(args.build, rule["target"], args.jobs)
        if not ok:
            return "no-build", log[-2000:]
        code, failed = run_tests(find_binary(args.build, rule["target"]), args.timeout)
    finally:
        path.write_text(original)  # always restore, even on Ctrl-C
    if code == 0:
        return "survived", "every test green without the rule"
    return "caught", ", ".join(failed)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build"), help="configured build directory")
    ap.add_argument("--rules", nargs="*", type=pathlib.Path,
                    default=sorted(HERE.glob("*.rules")))
    ap.add_argument("--only", nargs="*", default=[], help="rule ids to check")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=900.0, help="per test binary run [s]")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--markdown", type=pathlib.Path, help="write the result table here")
    args = ap.parse_args()
    rules = [r for r in load_rules(args.rules) if not args.only or r["id"] in args.only]
    if args.list:
        for r in rules:
            print(f"{r['id']:40s} {r['target']:16s} {r['rule']}")
        return 0

    rows, bad = [], 0
    for r in rules:
        t0 = time.time()
        verdict, detail = check(r, args)
        if verdict == "survived" and r["redundant"]:
            verdict, detail = "redundant", r["redundant"]
        bad += verdict not in ("caught", "redundant")
        print(f"check_rules: {r['id']}: {verdict} ({time.time() - t0:.0f} s): "
              f"{detail.splitlines()[-1] if verdict == 'no-build' else detail}", flush=True)
        rows.append((r, verdict, detail))
    # Rebuild the unmutated target so the build directory is left as the sources are.
    for target in sorted({r["target"] for r in rules}):
        build(args.build, target, args.jobs)
    if args.markdown:
        lines = ["| rule | where | removal caught by | verdict |", "|---|---|---|---|"]
        for r, verdict, detail in rows:
            shown = detail if verdict != "no-build" else "does not build"
            lines.append(f"| {r['rule']} (`{r['id']}`) | `{r['file']}` | {shown} | {verdict} |")
        args.markdown.write_text("\n".join(lines) + "\n")
    redundant = sum(v == "redundant" for _, v, _ in rows)
    print(f"check_rules: {len(rows) - bad - redundant} of {len(rows)} rule removals caught by a "
          f"test, {redundant} documented redundant, {bad} not caught")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
