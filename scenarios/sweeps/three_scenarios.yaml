# 3 scenarios x 5 seeds with the robot file each scenario names (robots/sim-restaurant.yaml):
#   build/bin/testbed sweep scenarios/sweeps/three_scenarios.yaml [--jobs 2]
#   build/bin/testbed sweep scenarios/sweeps/three_scenarios.yaml --emit slurm   # then sbatch
name: three_scenarios
scenarios:
  - ../restaurant_loop.yaml
  - ../restaurant_busy.yaml
  - ../office_loop.yaml
seeds: {from: 1, to: 5}
threads: 1
