// Third-party VDA 5050 vehicles for sitetwin's interoperability test: N virtual AGVs of the
// MIT-licensed vda-5050-lib (AgvController + VirtualAgvAdapter), one MQTT client each.
//
//   node virtual-agvs.js --broker mqtt://127.0.0.1:1883 --username vehicle --password vehicle-secret \
//       --interface uagv --manufacturer vda5050-lib --serials R1-1,R1-2 --docks "0,0;2,0" \
//       --map site --time-lapse 600
//
// Prints one JSON line {"agv": "ready", "serials": [...]} once every AGV is connected, and stops
// them cleanly (connection OFFLINE) on SIGTERM or SIGINT. DEBUG=vda-5050:* shows the library's log.
"use strict";

const { AgvController, VirtualAgvAdapter } = require("vda-5050-lib");

function args(argv) {
    const out = {};
    for (let i = 0; i < argv.length; i += 2) {
        if (!argv[i].startsWith("--") || argv[i + 1] === undefined) {
            throw new Error(`bad argument ${argv[i]}`);
        }
        out[argv[i].slice(2)] = argv[i + 1];
    }
    return out;
}

// What the virtual AGV can do (the VirtualAgvAdapter's action definitions), as a factsheet
// that satisfies the VDA 5050 2.0 schema, so that master control can read it.
const ACTIONS = [
    ["noop", ["INSTANT", "NODE", "EDGE"]],
    ["pick", ["NODE"]],
    ["drop", ["NODE"]],
    ["initPosition", ["INSTANT", "NODE"]],
    ["startPause", ["INSTANT"]],
    ["stopPause", ["INSTANT"]],
    ["startCharging", ["INSTANT", "NODE"]],
    ["stopCharging", ["INSTANT", "NODE"]],
    ["cancelOrder", ["INSTANT"]],
    ["stateRequest", ["INSTANT"]],
    ["factsheetRequest", ["INSTANT"]],
    ["orderExecutionTime", ["INSTANT"]],
];

function factsheet() {
    return {
        typeSpecification: {
            seriesName: "vda-5050-lib VirtualAgvAdapter",
            agvKinematic: "OMNI",
            agvClass: "CARRIER",
            maxLoadMass: 20,
            localizationTypes: ["NATURAL"],
            navigationTypes: ["AUTONOMOUS"],
        },
        physicalParameters: {
            speedMin: 0, speedMax: 2, accelerationMax: 1, decelerationMax: 1,
            heightMin: 0.5, heightMax: 1.5, width: 1, length: 1,
        },
        protocolLimits: {
            maxStringLens: {}, maxArrayLens: {},
            timing: { minOrderInterval: 0, minStateInterval: 0 },
        },
        protocolFeatures: {
            optionalParameters: [],
            agvActions: ACTIONS.map(([actionType, actionScopes]) => ({ actionType, actionScopes })),
        },
        agvGeometry: {},
        loadSpecification: { loadPositions: ["deck"] },
    };
}

async function main() {
    const a = args(process.argv.slice(2));
    const serials = a.serials.split(",");
    const docks = (a.docks || "").split(";").filter(Boolean).map(d => d.split(",").map(Number));
    const timeLapse = Number(a["time-lapse"] || 1);
    const agvs = serials.map((serialNumber, i) => new AgvController(
        { manufacturer: a.manufacturer, serialNumber },
        {
            interfaceName: a.interface || "uagv",
            transport: { brokerUrl: a.broker, username: a.username, password: a.password },
            vdaVersion: "2.0.0",
        },
        { agvAdapterType: VirtualAgvAdapter, publishStateInterval: 2000, publishVisualizationInterval: 0 },
        {
            initialPosition: {
                mapId: a.map || "site",
                x: (docks[i] || [2 * i, 0])[0],
                y: (docks[i] || [2 * i, 0])[1],
                theta: 0,
                lastNodeId: `dock:${serialNumber}`,
            },
            timeLapse,
            tickRate: 20,
            vehicleSpeed: 1,
        },
    ));
    let stopping = false;
    const stop = async () => {
        if (stopping) return;
        stopping = true;
        await Promise.all(agvs.map(agv => agv.stop().catch(() => undefined)));
        process.exit(0);
    };
    process.on("SIGTERM", stop);
    process.on("SIGINT", stop);
    await Promise.all(agvs.map(agv => agv.start()));
    for (const agv of agvs) {
        agv.updateFactsheet(factsheet());
    }
    console.log(JSON.stringify({ agv: "ready", serials }));
}

main().catch(err => {
    console.error(err);
    process.exit(1);
});
