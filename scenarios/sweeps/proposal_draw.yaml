# Three values of one option, paired run by run: the depth-camera profile's draw at a tenth of the
# fitted spread (eq. (16), the default) against half and the whole of it (the paper's), the floors
# left at the profile's 0.0002 rad and 1 mm, on two scenarios x 4 seeds. The sweep writes
# comparison.csv and a table at the top of index.html: each value against the first on the same
# scenario and seed, the geometric mean of the per-run ATE ratios with two standard errors
# (tools/testbed/sweep_compare.hpp says why paired, and why one set of seeds does not decide).
#   build/bin/testbed sweep scenarios/sweeps/proposal_draw.yaml --jobs 2
name: proposal_draw
scenarios:
  - ../restaurant_loop.yaml
  - ../corridor_loop.yaml
seeds: {from: 210, to: 213}
threads: 1
set:
  slam.proposal_sample_scale: [0.1, 0.5, 1.0]
