"""How much of the gap between the best baseline and the privileged oracle a method closes.

headroom closed = (best baseline - method) / (best baseline - oracle), on one slice and metric of the intent
rows (`intent_eval.evaluate`): 0 is the best baseline's error, 1 the oracle's, below 0 worse than the best
baseline, above 1 better than the oracle (possible: the oracle is the human's plan, not the truth). Where
the oracle is no better than the best baseline there is no headroom and the share means nothing: None, with
the reason.
"""

from __future__ import annotations

import math

HEADROOM_SLICES = ("all", "after intent change")
HEADROOM_METRIC = "ade_1s_mm"


def _value(rows: list[dict], method: str, slice_: str, metric: str) -> float | None:
    for r in rows:
        if r["method"] == method and r["slice"] == slice_ and isinstance(r.get(metric), (int, float)):
            return None if math.isnan(r[metric]) else float(r[metric])
    return None


def best_baseline(rows: list[dict], baselines: list[str], slice_: str, metric: str) -> tuple[str, float] | None:
    """(name, value) of the baseline with the lowest `metric` on `slice_`, None when none has one."""
    scored = [(name, v) for name in baselines if (v := _value(rows, name, slice_, metric)) is not None]
    return min(scored, key=lambda nv: nv[1]) if scored else None


def headroom_closed(rows: list[dict], method: str, baselines: list[str], oracle: str | None, slice_: str,
                    metric: str = HEADROOM_METRIC) -> tuple[float | None, str | None]:
    """(share of the best baseline's headroom to the oracle that `method` closes, None) or (None, why not)."""
    best = best_baseline(rows, baselines, slice_, metric)
    mine = _value(rows, method, slice_, metric)
    bound = _value(rows, oracle, slice_, metric) if oracle else None
    if best is None or mine is None or bound is None:
        missing = [name for name, v in ((method, mine), ("a baseline", best), (oracle or "the oracle", bound))
                   if v is None]
        return None, f"no {metric} of {', '.join(missing)} on the slice {slice_!r}"
    (best_name, best_value) = best
    if best_value - bound <= 0:
        return None, (f"no headroom on {slice_!r}: the oracle ({bound:.2f}) is no better than the best "
                      f"baseline, {best_name} ({best_value:.2f})")
    return (best_value - mine) / (best_value - bound), None


def headroom_table(rows: list[dict], methods: list[str], baselines: list[str], oracle: str | None,
                   slices=HEADROOM_SLICES, metric: str = HEADROOM_METRIC, no_oracle: str | None = None) -> dict:
    """{method: {slice: {"ratio": method / best baseline, "headroom_closed", "why": None or why it is None}}};
    `no_oracle` replaces the reason everywhere when no oracle was scored (oracle None)."""
    out = {}
    for method in methods:
        out[method] = {}
        for slice_ in slices:
            best, mine = best_baseline(rows, baselines, slice_, metric), _value(rows, method, slice_, metric)
            ratio = mine / best[1] if best and mine is not None and best[1] > 0 else None
            share, why = headroom_closed(rows, method, baselines, oracle, slice_, metric)
            if oracle is None and no_oracle:
                why = no_oracle
            out[method][slice_] = {"ratio": ratio, "headroom_closed": share, "why": why}
    return out
