name: Paper case study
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
  R1:
    name: Cargo robot
    capabilities:
      cargo: 1
  R2:
    name: Heavy precise manipulator
    capabilities:
      high_payload: 1
      precise_gripper: 1
      normal_gripper: 1
  R3:
    name: Heavy suction manipulator
    capabilities:
      high_payload: 1
      suction_gripper: 1
  R4:
    name: Heavy manipulator
    capabilities:
      high_payload: 1
      normal_gripper: 1
  R5:
    name: Precise manipulator
    capabilities:
      precise_gripper: 1
  R6:
    name: Sprayer robot
    capabilities:
      sprayer: 1
  R7:
    name: Inspection robot
    capabilities:
      camera: 1
      iaq_sensor: 1
tasks:
  T1:
    name: Move Electrical Conduit
    duration_hours: 0.25
    requires:
      cargo: 1
  T6:
    name: Drill Wall
    duration_hours: 0.5
    requires:
      high_payload: 1
      normal_gripper: 1
  T7:
    name: Install Electrical Conduit
    duration_hours: 1.0
    requires:
      precise_gripper: 1
    after:
    - T1
    - T6
  T12:
    name: Install Wiring
    duration_hours: 2.0
    requires:
      precise_gripper: 1
    after:
    - T7
  T13:
    name: Wall Painting
    duration_hours: 1.0
    requires:
      sprayer: 1
    after:
    - T12
  T2:
    name: Move Window Frame
    duration_hours: 0.25
    requires:
      cargo: 1
  T3:
    name: Move Window
    duration_hours: 0.25
    requires:
      cargo: 1
  T8:
    name: Install Window Frame
    duration_hours: 1.0
    requires:
      high_payload: 1
      normal_gripper: 1
    after:
    - T2
  T9:
    name: Install Window
    duration_hours: 0.5
    requires:
      high_payload: 1
      suction_gripper: 1
    after:
    - T3
    - T8
  T2.2:
    name: Move Window Frame
    duration_hours: 0.25
    requires:
      cargo: 1
    template: T2
  T3.2:
    name: Move Window
    duration_hours: 0.25
    requires:
      cargo: 1
    template: T3
  T8.2:
    name: Install Window Frame
    duration_hours: 1.0
    requires:
      high_payload: 1
      normal_gripper: 1
    after:
    - T2.2
    template: T8
  T9.2:
    name: Install Window
    duration_hours: 0.5
    requires:
      high_payload: 1
      suction_gripper: 1
    after:
    - T3.2
    - T8.2
    template: T9
  T4:
    name: Move Duct Structural Materials
    duration_hours: 0.25
    requires:
      cargo: 1
  T5:
    name: Move Duct
    duration_hours: 0.25
    requires:
      cargo: 1
  T10:
    name: Duct Structural Framing
    duration_hours: 2.0
    requires:
      high_payload: 1
      normal_gripper: 1
    after:
    - T4
  T11:
    name: Install HVAC Duct
    duration_hours: 2.0
    requires:
      high_payload: 1
      normal_gripper: 1
    after:
    - T5
    - T10
  T14:
    name: Construction Site Inspection
    duration_hours: 0.5
    requires:
      camera: 1
      iaq_sensor: 1
fleet:
  R1: 2
  R2: 2
  R3: 1
  R6: 1
  R7: 1
