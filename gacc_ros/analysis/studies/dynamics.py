"""What CONE's self-regulation did over a run (2.3, 2.4 step 7), from its generations.jsonl:
the GDM's and SDM's similar fractions, GST and SST moves in each direction, and the fitness
climb over the last generations.
"""

from __future__ import annotations

import numpy as np

BAND = (0.1, 0.9)  # a metric that passes some pairs and refuses others (E-10b)


def _moves(values: list) -> tuple[int, int]:
    """Moves up and down of a threshold (CCGA logs none: None values count no move)."""
    steps = np.diff(np.asarray([np.nan if v is None else v for v in values], dtype=np.float64))
    steps = steps[np.isfinite(steps)]
    return int(np.sum(steps > 1e-12)), int(np.sum(steps < -1e-12))


def _in_band(values: list) -> float | None:
    v = np.array([x for x in values if x is not None], dtype=np.float64)
    if len(v) == 0:
        return None
    return float(np.mean((v > BAND[0]) & (v < BAND[1])))


def summarise(rows: list[dict], last: int = 10) -> dict:
    """One run's dynamics: generations; share of generations whose GDM / SDM similar fraction lies
    strictly inside BAND (None when the method judges none, MESP); their means; GST and SST
    moves up and down; best fitness per generation over the last `last` generations (slope)."""
    gst_up, gst_down = _moves([r["gst"] for r in rows])
    sst_up, sst_down = _moves([r["sst"] for r in rows])
    best = np.asarray([r["best"] for r in rows], dtype=np.float64)
    tail = best[-last:]
    slope = float(np.polyfit(np.arange(len(tail)), tail, 1)[0]) if len(tail) > 1 else 0.0
    gdm = [r.get("gdm_similar") for r in rows]
    sdm = [r.get("sdm_similar") for r in rows]

    def mean(values):
        v = [x for x in values if x is not None]
        return float(np.mean(v)) if v else None

    return {"generations": len(rows), "gdm_in_band": _in_band(gdm), "sdm_in_band": _in_band(sdm),
            "gdm_similar_mean": mean(gdm), "sdm_similar_mean": mean(sdm),
            "gst_up": gst_up, "gst_down": gst_down, "sst_up": sst_up, "sst_down": sst_down,
            "gst_first": rows[0]["gst"], "gst_last": rows[-1]["gst"],
            "best_ever": float(np.max([r["best_ever"] for r in rows])), f"climb_last_{last}": slope}
