#!/bin/sh
# A skeptic with one variant on each side of the rule and a failed check.
cat <<'JSON'
{"protocol": 1, "agent": {"name": "skeptic", "version": "1"},
 "metrics": {},
 "variants": [
   {"label": "steep", "params": {"k": 3}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 3.0]}}},
   {"label": "flat", "params": {"k": 1}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 1.2]}}}
 ],
 "checks": [{"name": "model equals live model at alpha = 1", "passed": false, "detail": "off by 1e-3"}]}
JSON
