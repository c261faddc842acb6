#!/usr/bin/env python3
"""scripts/union-reports on small synthetic reports: the union counts, the ablation rows left
out by default, the condition filter and the errors for bad input."""
import json
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "union-reports")


def rec(obj, seed, config, first, either):
    return {"object": obj, "seed": seed, "configuration": config, "first_success": first, "either_success": either}


def write(d, name, views, records):
    # The configurations as `poegrasp evaluate` describes them: its ablation rows say so.
    names = sorted({r["configuration"] for r in records})
    configs = [{"name": n, "description": "ablation: seeds without optimisation" if n == "no-optimisation"
                else "config graph %s.yaml" % n} for n in names]
    os.makedirs(os.path.join(d, name))
    with open(os.path.join(d, name, "report.json"), "w") as f:
        json.dump({"views": views, "configurations": configs, "records": records}, f)
    return os.path.join(d, name)


def run(*args):
    return subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)


def main():
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    with tempfile.TemporaryDirectory() as d:
        # Trial (a, 1) lifts first only in run A; (b, 1) lifts only as a 2nd choice in run B;
        # (c, 1) lifts only in B's ablation row; (d, 1) never lifts.
        a = write(d, "A", 7, [rec("a", 1, "x", True, True), rec("b", 1, "x", False, False),
                              rec("c", 1, "x", False, False), rec("d", 1, "x", False, False)])
        b = write(d, "B", 7, [rec("a", 1, "y", False, False), rec("b", 1, "y", False, True),
                              rec("c", 1, "y", False, False), rec("d", 1, "y", False, False),
                              rec("c", 1, "no-optimisation", True, True)])
        one = write(d, "C", 1, [rec("a", 1, "z", True, True), rec("b", 1, "friction-test", True, True)])
        out = os.path.join(d, "u.json")
        r = run(a, b, one, "--json", out)
        check(r.returncode == 0, "exit 0 on good reports: %s" % r.stderr)
        u = json.load(open(out))
        check(u["7"]["trials"] == 4, "7 views: 4 trials, got %s" % u["7"]["trials"])
        check(u["7"]["first_union"] == 1, "7 views: first-choice union 1, got %s" % u["7"]["first_union"])
        check(u["7"]["either_union"] == 2, "7 views: 1st-or-2nd union 2, got %s" % u["7"]["either_union"])
        check(u["7"]["per_object"]["d"] == [], "object d lifts nowhere")
        check(len(u["7"]["runs"]) == 2, "the ablation row is left out by default")
        check(u["1"]["first_union"] == 2 and u["1"]["trials"] == 2,
              "the 1-view report is its own condition, and a configuration named like an ablation is kept")
        r = run(a, b, "--ablations", "--views", "7", "--json", out)
        u = json.load(open(out))
        check(r.returncode == 0 and "1" not in u, "--views 7 keeps only the 7-view reports")
        check(u["7"]["first_union"] == 2, "--ablations counts the ablation row: union 2, got %s" % u["7"]["first_union"])
        # Bad input: a missing file, a JSON file that is no report, an unknown option.
        with open(os.path.join(d, "other.json"), "w") as f:
            json.dump({"grasps": []}, f)
        for args, words in (([os.path.join(d, "missing")], "cannot read"),
                            ([os.path.join(d, "other.json")], "not a poegrasp evaluate report"),
                            ([a, "--frobnicate"], "unknown option"),
                            ([a, "--views", "3"], "--views")):
            r = run(*args)
            check(r.returncode != 0 and words in r.stderr, "%s: non-zero exit naming '%s' (got %d: %s)" % (args, words, r.returncode, r.stderr.strip()))
    for f in failures:
        print("FAIL:", f)
    print("%d checks failed" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
