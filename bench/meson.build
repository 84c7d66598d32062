# Benchmarks are run by hand (bench/README.md); nothing is built for them here.
