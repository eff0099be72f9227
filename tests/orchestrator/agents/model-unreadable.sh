#!/bin/sh
# Fails naming the paths it was handed, as a real agent's error does: the model copy
# and the job document, both in a job directory that is gone when the reason is read.
model=$(sed -n 's/.*"model": *"\([^"]*\)".*/\1/p' "$2" | head -n 1)
echo "cannot parse $model (job $2, cwd $(pwd))" >&2
exit 1
