#!/bin/sh
# Dies of SIGSEGV.
echo "about to crash" >&2
kill -SEGV $$
