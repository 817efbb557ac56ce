# Google Benchmark programs: speed and memory targets live here, not in timed tests.
