#!/bin/sh
# An endless document: the orchestrator must stop reading at its limit.
printf '{"protocol": 1, "notes": "'
yes xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx | tr -d '\n'
