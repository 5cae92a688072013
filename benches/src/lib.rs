//! Criterion benchmarks of the landfish engines (issue: performance). Not built yet.
