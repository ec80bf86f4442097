"""VDA 5050 MQTT topics: ``{interfaceName}/{majorVersion}/{manufacturer}/{serialNumber}/{topic}``.

A vehicle is named by its manufacturer and serial number (``VehicleId``); both are single topic
levels, so they may not contain ``/``, ``+`` or ``#`` (VDA 5050 further restricts serial numbers
to ``A-Z a-z 0-9 _ . : -``, which we enforce too).
"""

from __future__ import annotations

import re
from enum import StrEnum
from typing import NamedTuple

from sitetwin.errors import InvalidValueError

__all__ = [
    "DEFAULT_INTERFACE",
    "MASTER_TOPICS",
    "VEHICLE_TOPICS",
    "Topic",
    "VehicleId",
    "check_level",
    "major_version",
    "parse_topic",
    "subscription",
    "topic_name",
]

DEFAULT_INTERFACE = "uagv"


class Topic(StrEnum):
    """The subtopics of VDA 5050 2.x (the last topic level)."""

    ORDER = "order"
    INSTANT_ACTIONS = "instantActions"
    STATE = "state"
    CONNECTION = "connection"
    FACTSHEET = "factsheet"
    VISUALIZATION = "visualization"


MASTER_TOPICS = frozenset({Topic.ORDER, Topic.INSTANT_ACTIONS})
"""What master control publishes (and a vehicle subscribes to)."""
VEHICLE_TOPICS = frozenset({Topic.STATE, Topic.CONNECTION, Topic.FACTSHEET, Topic.VISUALIZATION})
"""What a vehicle publishes."""

_ILLEGAL = re.compile(r"[\x00/+#]")
_SERIAL = re.compile(r"^[A-Za-z0-9_.:-]+$")


class VehicleId(NamedTuple):
    manufacturer: str
    serial_number: str

    def __str__(self) -> str:
        return f"{self.manufacturer}/{self.serial_number}"


def check_level(value: str, field: str, *, serial: bool = False) -> str:
    """``value`` if it can be one MQTT topic level (a VDA 5050 serial number if ``serial``)."""
    if not value or _ILLEGAL.search(value):
        raise InvalidValueError(f"{value!r} is not a valid MQTT topic level", field=field)
    if serial and not _SERIAL.match(value):
        raise InvalidValueError(
            f"serial number {value!r} may only use A-Z a-z 0-9 _ . : -", field=field
        )
    return value


def major_version(version: str) -> str:
    """The topic's version level: ``v2`` for ``2.0.0``."""
    major = version.split(".", 1)[0]
    if not major.isdigit():
        raise InvalidValueError(
            f"{version!r} is not a [Major].[Minor].[Patch] version", field="version"
        )
    return f"v{major}"


def topic_name(interface: str, version: str, vehicle: VehicleId, topic: Topic) -> str:
    major = major_version(version)
    return f"{interface}/{major}/{vehicle.manufacturer}/{vehicle.serial_number}/{topic}"


def subscription(interface: str, version: str, topic: Topic) -> str:
    """The filter for ``topic`` of every vehicle on this interface."""
    return f"{interface}/{major_version(version)}/+/+/{topic}"


def parse_topic(name: str, interface: str, version: str) -> tuple[VehicleId, Topic] | None:
    """The vehicle and subtopic of a topic name, or None if it is not one of ours."""
    parts = name.split("/")
    if len(parts) != 5 or parts[0] != interface or parts[1] != major_version(version):
        return None
    try:
        topic = Topic(parts[4])
    except ValueError:
        return None
    if not parts[2] or not parts[3]:
        return None
    return VehicleId(parts[2], parts[3]), topic
