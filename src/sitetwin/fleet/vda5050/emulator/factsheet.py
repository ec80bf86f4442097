"""The factsheet our emulated vehicles publish: who they are and which actions they know."""

from __future__ import annotations

from typing import Any

from sitetwin.fleet.vda5050.actions import WORK_ACTION

__all__ = ["NODE_ACTIONS", "factsheet_body"]

NODE_ACTIONS: dict[str, str] = {
    WORK_ACTION: "do the sitetwin task in parameter 'task' for 'duration' site seconds",
    "pick": "pick the load 'loadId' (takes 'duration' site seconds)",
    "drop": "drop the load carried (takes 'duration' site seconds)",
    "noop": "wait 'duration' site seconds",
}
INSTANT_ACTIONS: dict[str, str] = {
    "startPause": "pause driving and actions",
    "stopPause": "carry on",
    "cancelOrder": "cancel the order under way",
    "stateRequest": "publish the state now",
    "factsheetRequest": "publish the factsheet",
}


def factsheet_body(series: str) -> dict[str, Any]:
    """A VDA 5050 2.x factsheet (without header) for an emulated robot of type ``series``."""
    actions: list[dict[str, Any]] = [
        {
            "actionType": name,
            "actionDescription": text,
            "actionScopes": ["NODE"],
            "actionParameters": [
                {"key": "duration", "valueDataType": "NUMBER", "isOptional": True},
                {"key": "task", "valueDataType": "STRING", "isOptional": True},
            ],
        }
        for name, text in NODE_ACTIONS.items()
    ]
    actions += [
        {"actionType": name, "actionDescription": text, "actionScopes": ["INSTANT"]}
        for name, text in INSTANT_ACTIONS.items()
    ]
    return {
        "typeSpecification": {
            "seriesName": series,
            "seriesDescription": f"sitetwin emulated robot of type {series}",
            "agvKinematic": "DIFF",
            "agvClass": "CARRIER",
            "maxLoadMass": 500,
            "localizationTypes": ["NATURAL"],
            "navigationTypes": ["AUTONOMOUS"],
        },
        "physicalParameters": {
            "speedMin": 0.0,
            "speedMax": 1.0,
            "accelerationMax": 0.5,
            "decelerationMax": 0.5,
            "heightMin": 0.5,
            "heightMax": 1.8,
            "width": 0.8,
            "length": 1.2,
        },
        "protocolLimits": {
            "maxStringLens": {},
            "maxArrayLens": {},
            "timing": {"minOrderInterval": 0.0, "minStateInterval": 0.0},
        },
        "protocolFeatures": {"optionalParameters": [], "agvActions": actions},
        "agvGeometry": {},
        "loadSpecification": {"loadPositions": ["deck"]},
    }
