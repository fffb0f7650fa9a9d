#!/usr/bin/env bash
echo "make demo: the demo (simulated B21 hallway run through the nodelet stack) is not there yet." >&2
exit 1
