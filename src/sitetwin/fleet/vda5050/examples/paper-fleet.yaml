# The paper case study's fleet (2xR1, 2xR2, R3, R6, R7) as VDA 5050 vehicles.
#   sitetwin robot-emulator --broker mqtt://127.0.0.1:1883 --fleet paper-fleet.yaml --speed 60
# runs all of them; set `emulated: false` on a type whose vehicles come from elsewhere (e.g.
# third-party AGVs), and give them their manufacturer and serial numbers.
interface_name: uagv
protocol_version: 2.0.0
manufacturer: sitetwin
map_id: site
locations:
  storage: [0, 10]
types:
  R1:
    count: 2
    actions:
      - when: delivery
        do:
          - {type: pick, at: pickup, share: 0.4,
             parameters: {stationType: floor, loadType: EPAL, loadId: "{material}", duration: "{duration_s}"}}
          - {type: drop, at: destination, share: 0.4,
             parameters: {stationType: floor, loadType: EPAL, loadId: "{material}", duration: "{duration_s}"}}
  R2: {count: 2}
  R3: {count: 1}
  R6: {count: 1}
  R7: {count: 1}
