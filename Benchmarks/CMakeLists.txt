# Benchmarks: added by the benchmark issue
