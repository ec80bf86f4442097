# Maps the classes of examples/demo-building.ifc to the paper's task templates (T1-T14).
#   sitetwin ifc import examples/demo-building.ifc --mapping examples/demo-mapping.yaml -o site.yaml
# gives the paper's case study: the wall, its conduit run, two windows, a duct run, one storey.
# `after: [connected:T6]` waits for T6 of the elements joined by an IfcRelConnectsElements
# (the conduit run is fixed to the wall it needs drilled; the wall is painted after the wiring).
name: Paper case study (demo building)
capabilities:
  cargo: Cargo container
  high_payload: High-payload
  suction_gripper: Suction-based gripper
  precise_gripper: Precise parallel gripper
  normal_gripper: Normal parallel gripper
  sprayer: Sprayer
  camera: Camera
  iaq_sensor: IAQ sensors
robot_types:
  R1: {name: Cargo robot, capabilities: [cargo]}
  R2: {name: Heavy precise manipulator, capabilities: [high_payload, precise_gripper, normal_gripper]}
  R3: {name: Heavy suction manipulator, capabilities: [high_payload, suction_gripper]}
  R4: {name: Heavy manipulator, capabilities: [high_payload, normal_gripper]}
  R5: {name: Precise manipulator, capabilities: [precise_gripper]}
  R6: {name: Sprayer robot, capabilities: [sprayer]}
  R7: {name: Inspection robot, capabilities: [camera, iaq_sensor]}
fleet: {R1: 2, R2: 2, R3: 1, R6: 1, R7: 1}
templates:
  T1: {name: Move Electrical Conduit, duration_hours: 0.25, requires: [cargo]}
  T2: {name: Move Window Frame, duration_hours: 0.25, requires: [cargo]}
  T3: {name: Move Window, duration_hours: 0.25, requires: [cargo]}
  T4: {name: Move Duct Structural Materials, duration_hours: 0.25, requires: [cargo]}
  T5: {name: Move Duct, duration_hours: 0.25, requires: [cargo]}
  T6: {name: Drill Wall, duration_hours: 0.5, requires: [high_payload, normal_gripper]}
  T7: {name: Install Electrical Conduit, duration_hours: 1.0, requires: [precise_gripper]}
  T8: {name: Install Window Frame, duration_hours: 1.0, requires: [high_payload, normal_gripper]}
  T9: {name: Install Window, duration_hours: 0.5, requires: [high_payload, suction_gripper]}
  T10: {name: Duct Structural Framing, duration_hours: 2.0, requires: [high_payload, normal_gripper]}
  T11: {name: Install HVAC Duct, duration_hours: 2.0, requires: [high_payload, normal_gripper]}
  T12: {name: Install Wiring, duration_hours: 2.0, requires: [precise_gripper]}
  T13: {name: Wall Painting, duration_hours: 1.0, requires: [sprayer]}
  T14: {name: Construction Site Inspection, duration_hours: 0.5, requires: [camera, iaq_sensor]}
elements:
  - class: IfcWall
    tasks: {T6: [], T13: ["connected:T12"]}
  - class: IfcCableCarrierSegment
    tasks: {T1: [], T7: [T1, "connected:T6"], T12: [T7]}
  - class: IfcWindow
    tasks: {T2: [], T3: [], T8: [T2], T9: [T3, T8]}
  - class: IfcDuctSegment
    tasks: {T4: [], T5: [], T10: [T4], T11: [T5, T10]}
  - class: IfcBuildingStorey
    tasks: {T14: []}
