#!/usr/bin/env bash
echo "make bench: no benchmarks yet." >&2
exit 1
