#!/bin/sh
# railfit against scipy.optimize.least_squares + numpy, same run: bench/fit/run.sh [BUILD]
exec /usr/bin/python3 "$(dirname "$0")/bench_fit.py" "${1:-build}"
