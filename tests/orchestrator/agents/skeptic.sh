#!/bin/sh
# A skeptic with two variants (one where the gain holds, one where it does not)
# and a failed outcome-neutral check.
cat <<'JSON'
{"protocol": 1, "agent": {"name": "skeptic", "version": "2"},
 "metrics": {},
 "variants": [
   {"label": "steep", "params": {"k": 3}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 3.0]}}},
   {"label": "flat", "params": {"k": 1}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 1.2]}}}
 ],
 "checks": [{"name": "model equals live model at alpha = 1", "passed": false, "detail": "off by 1e-3"}],
 "notes": {"comment": "skeptical"}}
JSON
