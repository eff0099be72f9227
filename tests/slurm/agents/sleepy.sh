#!/bin/sh
# Touches $PROOFLINE_TEST_STARTED (if set) once running, sleeps
# $PROOFLINE_TEST_SLEEP seconds (default 60), then answers like good.sh.
[ -n "${PROOFLINE_TEST_STARTED:-}" ] && : >"$PROOFLINE_TEST_STARTED"
sleep "${PROOFLINE_TEST_SLEEP:-60}"
echo '{"protocol": 1, "agent": {"name": "sleepy", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}'
