# The obstacle of the pick-around-obstacle cell moved within +-5 cm in x and y: 8 Latin
# hypercube samples. Every variant needs a detour (OMPL proposals).
cellplan_sweep: 1
cell: ../pick_around_obstacle.yaml
sampling: lhs
samples: 8
seed: 7
shard_size: 2
parameters:
  - {name: obstacle_dx, path: "objects[obstacle].pose.xyz[0]", mode: offset, range: [-0.05, 0.05]}
  - {name: obstacle_dy, path: "objects[obstacle].pose.xyz[1]", mode: offset, range: [-0.05, 0.05]}
