"""What a stage's /run group says about its cost, for the reports."""

import numpy as np


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def step_bounds(attrs):
    """'bonds 98.5 %, contact (kinematic) 1.5 %': what set the steps (/run@dt_bound_labels and
    dt_bound_steps, docs/running.md), by share of the steps; '–' for a file without them."""
    labels = [_text(x) for x in np.atleast_1d(attrs.get("dt_bound_labels", []))]
    steps = np.atleast_1d(attrs.get("dt_bound_steps", [])).astype(float)
    if not labels or steps.sum() <= 0:
        return "–"
    order = np.argsort(-steps, kind="stable")
    return ", ".join(f"{labels[k]} {100 * steps[k] / steps.sum():.1f} %" for k in order)
