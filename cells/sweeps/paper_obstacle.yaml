# How far may the obstacle move before the paper's cell stops being deployable? Its
# position on a 5 x 5 grid around the paper's (x 0, y 0.42).
cellplan_sweep: 1
cell: ../paper_pick_place.yaml
sampling: grid
parameters:
  - {name: obstacle_x, path: "objects[obstacle].pose.xyz[0]", range: [-0.1, 0.1], steps: 5}
  - {name: obstacle_y, path: "objects[obstacle].pose.xyz[1]", range: [0.36, 0.48], steps: 5}
