"""``fastschema`` answers exactly as ``jsonschema`` on every vendored VDA 5050 schema.

For each schema: a message with *every* property filled in (valid), then every mutation of it
that a bad vehicle could send — each property removed, each value replaced by a value of every
JSON type, numbers just past their bounds, strings outside their enum — plus random values at
random places (hypothesis). The compiled check must agree with ``Draft202012Validator`` on all.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Iterator
from importlib import resources
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from jsonschema import Draft202012Validator

from sitetwin.fleet.vda5050 import schema as vda_schema
from sitetwin.fleet.vda5050.fastschema import Unsupported, compile_schema
from sitetwin.fleet.vda5050.schema import SCHEMA_VERSIONS, message_errors
from sitetwin.fleet.vda5050.topics import Topic

Path = tuple[str | int, ...]

SCHEMAS = [(folder, topic) for folder in SCHEMA_VERSIONS.values() for topic in Topic]
WRONG_TYPES: list[Any] = [None, True, False, 0, -1, 1.5, 2.0, "x", "", [], [1], {}, {"a": 1}]


def load(folder: str, topic: Topic) -> dict[str, Any]:
    text = (
        resources.files("sitetwin.fleet.vda5050")
        .joinpath("schemas", folder, f"{topic}.schema")
        .read_text(encoding="utf-8")
    )
    schema: dict[str, Any] = json.loads(text)
    return schema


def resolve(root: dict[str, Any], schema: dict[str, Any]) -> dict[str, Any]:
    while "$ref" in schema:
        target: Any = root
        for part in schema["$ref"][2:].split("/"):
            target = target[part]
        schema = {**{k: v for k, v in schema.items() if k != "$ref"}, **target}
    return schema


def full(root: dict[str, Any], schema: dict[str, Any]) -> Any:
    """A valid instance of ``schema`` with every property it describes."""
    schema = resolve(root, schema)
    kind = schema.get("type", "object")
    if isinstance(kind, list):
        kind = "string" if "string" in kind else kind[0]
    if "enum" in schema and kind == "string":
        return schema["enum"][-1]
    if kind == "object":
        return {
            k: full(root, s)
            for k, s in schema.get("properties", {}).items()
            if not unsatisfiable(resolve(root, s))
        }
    if kind == "array":
        items = schema.get("items")
        return [full(root, items), full(root, items)] if isinstance(items, dict) else []
    if kind in ("number", "integer"):
        low, high = schema.get("minimum", 0), schema.get("maximum", low_default(schema))
        return type_of(kind)((low + high) / 2 if kind == "number" else low)
    if kind == "boolean":
        return True
    return "2024-05-01T10:00:03.120Z" if schema.get("format") == "date-time" else "text"


def unsatisfiable(schema: dict[str, Any]) -> bool:
    """The factsheet quirk (see the schemas' PROVENANCE.md): an array with a string enum."""
    return schema.get("type") == "array" and "enum" in schema


def low_default(schema: dict[str, Any]) -> float:
    return float(schema.get("minimum", 0)) + 10.0


def type_of(kind: str) -> type:
    return float if kind == "number" else int


def paths(value: Any, path: Path = ()) -> Iterator[Path]:
    """Every place in a message (objects' keys and arrays' indexes)."""
    yield path
    if isinstance(value, dict):
        for k, v in value.items():
            yield from paths(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from paths(v, (*path, i))


def replaced(message: Any, path: Path, new: Any) -> Any:
    out = copy.deepcopy(message)
    if not path:
        return new
    target = out
    for p in path[:-1]:
        target = target[p]
    target[path[-1]] = new
    return out


def removed(message: Any, path: Path) -> Any:
    out = copy.deepcopy(message)
    target = out
    for p in path[:-1]:
        target = target[p]
    del target[path[-1]]
    return out


def at(value: Any, path: Path) -> Any:
    for p in path:
        value = value[p]
    return value


def mutations(message: Any) -> Iterator[Any]:
    for path in paths(message):
        if path and isinstance(path[-1], str):
            yield removed(message, path)
        for wrong in WRONG_TYPES:
            yield replaced(message, path, wrong)
        value = at(message, path)
        if isinstance(value, int | float) and not isinstance(value, bool):
            for delta in (-1e9, -1.0, -1e-9, 1e-9, 1.0, 1e9):
                yield replaced(message, path, value + delta)
            yield replaced(message, path, float(value))
        if isinstance(value, str):
            yield replaced(message, path, value + "?")
            yield replaced(message, path, value.lower())
        if isinstance(value, list) and value:
            yield replaced(message, path, [*value, "extra"])
        if isinstance(value, dict):
            yield replaced(message, path, {**value, "unknownKey": [None]})


@pytest.fixture(scope="module", params=SCHEMAS, ids=lambda p: f"{p[0]}-{p[1]}")
def compiled(request: pytest.FixtureRequest) -> tuple[dict[str, Any], Any, Draft202012Validator]:
    folder, topic = request.param
    schema = load(folder, topic)
    return schema, compile_schema(schema), Draft202012Validator(schema)


def test_every_vendored_schema_compiles() -> None:
    for folder, topic in SCHEMAS:
        assert vda_schema._fast(folder, topic) is not None, (folder, topic)


def test_full_and_mutated_messages_get_the_same_answer(
    compiled: tuple[dict[str, Any], Any, Draft202012Validator],
) -> None:
    schema, fast, slow = compiled
    message = full(schema, schema)
    assert slow.is_valid(message), list(slow.iter_errors(message))[:3]
    assert fast(message)
    verdicts = {True: 0, False: 0}
    for bad in mutations(message):
        expected = slow.is_valid(bad)
        assert fast(bad) == expected, json.dumps(bad)[:400]
        verdicts[expected] += 1
    assert verdicts[False] > 50  # the mutations do reach the schema's assertions
    assert verdicts[True] > 10


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**40), 2**40)
    | st.floats(allow_nan=True)
    | st.sampled_from(["", "WAITING", "FATAL", "x", "2024-05-01T10:00:00Z"]),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner),
    max_leaves=6,
)


@settings(max_examples=300, deadline=None)
@given(data=st.data())
def test_random_values_at_random_places_get_the_same_answer(data: st.DataObject) -> None:
    folder, topic = data.draw(st.sampled_from(SCHEMAS))
    schema = load(folder, topic)
    message = full(schema, schema)
    for _ in range(data.draw(st.integers(1, 3))):
        where = data.draw(st.sampled_from(list(paths(message))))
        message = replaced(message, where, data.draw(json_values))
    fast, slow = vda_schema._fast(folder, topic), vda_schema._validator(folder, topic)
    assert fast is not None
    assert fast(message) == slow.is_valid(message)


@pytest.mark.parametrize(
    "value", [0, 1, -3, 2**70, 1.0, -2.0, 1.5, float("nan"), float("inf"), True, False, "1", None]
)
@pytest.mark.parametrize("kind", ["integer", "number", "boolean", "string", "null"])
def test_types_as_draft_2020_12(kind: str, value: object) -> None:
    schema = {"type": kind}
    assert compile_schema(schema)(value) == Draft202012Validator(schema).is_valid(value)


@pytest.mark.parametrize(
    "schema",
    [
        {"type": "string", "pattern": "^a"},
        {"additionalProperties": False},
        {"enum": [1, 2]},
        {"$ref": "other.json#/x"},
        {"$schema": "http://json-schema.org/draft-07/schema#"},
    ],
)
def test_what_it_does_not_know_is_refused(schema: dict[str, Any]) -> None:
    with pytest.raises(Unsupported):
        compile_schema(schema)


def test_recursive_reference() -> None:
    schema = {
        "type": "object",
        "properties": {"next": {"$ref": "#"}, "n": {"type": "integer", "minimum": 0}},
    }
    check = compile_schema(schema)
    assert check({"n": 1, "next": {"n": 2, "next": {}}})
    assert not check({"n": 1, "next": {"n": -2}})


def test_errors_still_come_from_jsonschema() -> None:
    schema = load("v2_0_0", Topic.STATE)
    message = full(schema, schema)
    message["version"] = "2.0.0"
    message["batteryState"]["batteryCharge"] = "full"
    message["driving"] = "yes"
    assert message_errors(Topic.STATE, message) == [
        "batteryState/batteryCharge: 'full' is not of type 'number'",
        "driving: 'yes' is not of type 'boolean'",
    ]
