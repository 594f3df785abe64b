# Where should the parts table of the KR 6 machine-tending cell stand? The table, the tray
# on it and the pick pose moved together in x and y: 16 Sobol samples. The place, guard
# and machine stay.
cellplan_sweep: 1
cell: ../kr6_pick_place.yaml
sampling: sobol
samples: 16
seed: 3
parameters:
  - name: table_dx
    paths: ["objects[table].pose.xyz[0]", "objects[tray].pose.xyz[0]", "task.pick.x"]
    mode: offset
    range: [-0.12, 0.08]
  - name: table_dy
    paths: ["objects[table].pose.xyz[1]", "objects[tray].pose.xyz[1]", "task.pick.y"]
    mode: offset
    range: [-0.10, 0.10]
