#!/bin/sh
# Sleeps $PROOFLINE_TEST_SLOW seconds (if set) before answering like good.sh; its pid
# goes to $PROOFLINE_TEST_PID_DIR so a test can check it is gone after Ctrl-C.
if [ -n "$PROOFLINE_TEST_SLOW" ]; then
  [ -n "$PROOFLINE_TEST_PID_DIR" ] && echo $$ > "$PROOFLINE_TEST_PID_DIR/slow.$$.pid"
  sleep "$PROOFLINE_TEST_SLOW"
fi
echo '{"protocol": 1, "agent": {"name": "slow", "version": "1"}, "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}}}'
