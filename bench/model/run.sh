#!/bin/sh
# railmodel forces against the numpy model, same run: bench/model/run.sh [BUILD]
exec /usr/bin/python3 "$(dirname "$0")/bench_forces.py" "${1:-build}"
