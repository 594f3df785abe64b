# Where should the tray go? The paper's cell with the tray (and the pick P1, P2 in it)
# moved out or in along its radius and up or down: a 3 x 3 grid, 9 variants.
cellplan_sweep: 1
cell: ../paper_pick_place.yaml
sampling: grid
parameters:
  # The tray's radial distance and the pick points' r, scaled together.
  - name: tray_radius_scale
    paths: ["objects[tray].pose.xyz[0]", "objects[tray].pose.xyz[1]", "task.points[0].r", "task.points[1].r"]
    mode: scale
    values: [0.9, 1.0, 1.1]
  # The tray's height and the pick points' zeta, offset together (m).
  - name: tray_dz
    paths: ["objects[tray].pose.xyz[2]", "task.points[0].zeta", "task.points[1].zeta"]
    mode: offset
    range: [-0.04, 0.04]
    steps: 3
