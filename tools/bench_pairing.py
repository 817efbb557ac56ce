"""tools/bench-robustness --against: our runs paired, run by run on the same case files, with the
runs of an earlier tag (per cell both means and the ratio; a summary with the geometric mean of the
per-run ratios and its two standard errors). Imported by bench-robustness, which sits beside it."""
import json
import math
import os


def read_json(path):
    with open(path) as f:
        return json.load(f)


def against_run(b, cell, seed):
    """The eval.json of tag --against's run of `cell` at `seed`."""
    return os.path.join(b.case_folder(cell, seed), b.a.against, "eval.json")


def against(b, cells, seeds, results):
    """Pairs our runs with the runs of tag --against in the same case folders (main checked that
    they exist before running ours); prints the cells and a summary, returns them as a dict."""
    a = b.a
    rows, log_ratios = [], []
    lower = higher = 0
    print("paired against '%s' (A), run by run on the same cases; B = '%s'%s:"
          % (a.against, a.tag, (" (--set " + " ".join(a.set) + ")") if a.set else ""))
    fmt = "%-13s %-6s %-4s %-4s | %7s %7s %6s | %s"
    print(fmt % ("log", "noise", "step", "sens", "A", "B", "B/A", "per seed A -> B"))
    for c in cells:
        pairs = []
        for s in seeds:
            pairs.append((read_json(against_run(b, c, s))["ate_rmse_m"],
                          results[(c, s, "ours")]["ate_m"]))
        ma = sum(x for x, _ in pairs) / len(pairs)
        mb = sum(y for _, y in pairs) / len(pairs)
        lower += mb < 0.9 * ma
        higher += mb > 1.1 * ma
        log_ratios += [math.log(y / x) for x, y in pairs if x > 0 and y > 0]
        rows.append({"log": c[0], "noise": c[1], "spacing": c[2], "sensor": c[3],
                     "a_ate_m": [x for x, _ in pairs], "b_ate_m": [y for _, y in pairs]})
        print(fmt % (c[0][:13], c[1], c[2], c[3], "%.3f" % ma, "%.3f" % mb,
                     ("%.2f" % (mb / ma)) if ma > 0 else "-",
                     " ".join("%.3f -> %.3f" % p for p in pairs)))
    n = len(log_ratios)
    mean_a = sum(sum(r["a_ate_m"]) for r in rows) / (len(rows) * len(seeds))
    mean_b = sum(sum(r["b_ate_m"]) for r in rows) / (len(rows) * len(seeds))
    g = sum(log_ratios) / n if n else 0.0
    # Two standard errors of the mean log ratio (runs taken as independent), as a ratio range.
    se = (math.sqrt(sum((x - g) ** 2 for x in log_ratios) / (n - 1) / n) if n > 1 else 0.0)
    summary = {"cells": len(cells), "seeds": len(seeds), "b_lower": lower, "b_higher": higher,
               "mean_a_m": mean_a, "mean_b_m": mean_b, "geo_mean_ratio": math.exp(g),
               "geo_mean_ratio_2se": [math.exp(g - 2 * se), math.exp(g + 2 * se)]}
    print("paired summary: %d cells x %d seeds; B lower by over 10 %% in %d cells, higher by over "
          "10 %% in %d, within in %d; mean ATE A %.3f m, B %.3f m; geometric mean of B/A over %d "
          "runs %.3f (2 SE: %.3f to %.3f)"
          % (len(cells), len(seeds), lower, higher, len(cells) - lower - higher, mean_a, mean_b, n,
             math.exp(g), math.exp(g - 2 * se), math.exp(g + 2 * se)))
    return {"rows": rows, "summary": summary}
