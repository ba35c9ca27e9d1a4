# benchmarks are scripts; see bench/README.md
