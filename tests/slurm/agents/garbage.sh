#!/bin/sh
# Not a result document.
echo "this is not json"
