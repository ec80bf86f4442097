# What happens during `sitetwin demo` (site-clock hours; at 60x one hour is one minute):
# the window frames arrive late, a heavy manipulator breaks down and is repaired, the duct
# framing goes slower than planned, and the site manager reports a longer window job.
seed: 7
disruptions:
  - {at: 0.0, kind: material_delay, material: M-T2, until: 0.75}
  - {at: 0.5, kind: task_slow, task: T10, factor: 1.5}
  - {at: 1.0, kind: robot_breakdown, robot: R2-1}
  - {at: 2.0, kind: robot_repair, robot: R2-1}
operator:
  - {at: 1.5, text: "Installing the window frame will take 2 hours."}
