"""Reads a recording of formation-sim with the Python `mcap` reader (the one users script with).

Protobuf logs (the default) are decoded with the `protobuf` package from the FileDescriptorSet
in each schema record, as Foxglove does, then put in the shape of the JSON encoding
(`formation run --log-encoding json`) so that one set of checks covers both.

The recording to check is named by the environment variable FORMATION_TEST_LOG; the test fails
(it does not skip) when it is unset, so a CI that forgot to make one cannot pass on nothing.

    FORMATION_TEST_LOG=run.mcap python -m pytest tests/log_reader
"""

import json
import math
import os

import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader

EXPECTED_CHANNELS = {
    "/scene": "foxglove.SceneUpdate",
    "/swarm/state": "formation.SwarmState",
    "/metrics": "formation.Metrics",
    "/meta": "formation.Meta",
    "/tf": "foxglove.FrameTransforms",
}
# written only by runs that carry a slung load (P2): one message per frame
OPTIONAL_CHANNELS = {
    "/payload": "formation.Payload",
    # written once where the world has objects that never move (P3's obstacles)
    "/scene/static": "foxglove.SceneUpdate",
}
ROW_FIELDS = ["positions", "velocities", "attitudes", "commands", "disturbances"]
FLAG_FIELDS = ["saturated", "non_finite_input", "barrier_breached"]


def _refuse_constant(name):
    raise ValueError(f"{name} is not JSON")


def decode(data):
    """Strict JSON: NaN and Infinity tokens, which Python would otherwise accept, fail."""
    return json.loads(data, parse_constant=_refuse_constant)


def protobuf_class(schema):
    """The message class of an MCAP protobuf schema record (a FileDescriptorSet)."""
    files = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for file in files.file:
        pool.Add(file)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


# formation.Metrics scalars the JSON encoding leaves out when they are not finite
FINITE_OR_ABSENT = {"min_distance", "sync_error", "formation_error"}


def json_shape(message):
    """A protobuf message as the JSON encoding writes it: non-finite numbers None,
    formation.Vec3 as [x, y, z], Timestamp/Duration as {sec, nsec}, terms as {name: rows}."""
    name = message.DESCRIPTOR.full_name
    if name == "formation.Vec3":
        return [number(message.x), number(message.y), number(message.z)]
    if name in ("google.protobuf.Timestamp", "google.protobuf.Duration"):
        return {"sec": message.seconds, "nsec": message.nanos}
    out = {}
    for field in message.DESCRIPTOR.fields:
        value = getattr(message, field.name)
        if field.type == field.TYPE_MESSAGE:
            if is_repeated(field):
                out[field.name] = [json_shape(v) for v in value]
            elif message.HasField(field.name):
                out[field.name] = json_shape(value)
        elif is_repeated(field):
            out[field.name] = [number(v) for v in value]
        elif name == "formation.Metrics" and field.name in FINITE_OR_ABSENT:
            if math.isfinite(value):
                out[field.name] = value
        else:
            out[field.name] = number(value)
    if name == "formation.SwarmState":
        out["terms"] = {t["name"]: t["rows"] for t in out["terms"]}
        flags = out.pop("has_disturbance_estimate")
        out["disturbance_estimates"] = [r if has else None for r, has in zip(out["disturbance_estimates"], flags)]
    return out


def is_repeated(field):
    """`repeated` (protobuf 6.31 and later say it with `is_repeated`, earlier ones with `label`)."""
    if hasattr(field, "is_repeated"):
        return field.is_repeated
    return field.label == field.LABEL_REPEATED


def number(x):
    return None if isinstance(x, float) and not math.isfinite(x) else x


def decoder(schema, channel):
    """The function turning a message of `channel` into its JSON shape."""
    if channel.message_encoding == "json":
        return decode
    assert channel.message_encoding == "protobuf", channel.message_encoding
    cls = protobuf_class(schema)
    return lambda data: json_shape(cls.FromString(data))


@pytest.fixture(scope="module")
def log():
    path = os.environ.get("FORMATION_TEST_LOG")
    if not path:
        pytest.fail(
            "FORMATION_TEST_LOG is not set: point it at an MCAP file written by formation-sim "
            "(cargo test -p formation-sim record leaves one at <temp dir>/formation_record_test.mcap)"
        )
    if not os.path.isfile(path):
        pytest.fail(f"FORMATION_TEST_LOG={path} is not a file")
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        metadata = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]
        messages = [
            (channel.topic, schema, channel, message)
            for schema, channel, message in reader.iter_messages(log_time_order=False)
        ]
    decoders = {c.id: decoder(summary.schemas[c.schema_id], c) for c in summary.channels.values()}
    return {"summary": summary, "metadata": metadata, "messages": messages, "decoders": decoders}


def by_topic(log, topic):
    return [(m, log["decoders"][c.id](m.data)) for t, _, c, m in log["messages"] if t == topic]


def meta(log):
    [(_, value)] = by_topic(log, "/meta")
    return value


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def assert_rows(rows, n, what, finite=False, nullable_rows=False):
    assert isinstance(rows, list) and len(rows) == n, f"{what}: expected {n} rows"
    for i, row in enumerate(rows):
        if nullable_rows and row is None:
            continue
        assert isinstance(row, list) and len(row) == 3, f"{what}[{i}] is not [x, y, z]"
        for x in row:
            if finite:
                assert is_number(x) and math.isfinite(x), f"{what}[{i}] = {row} is not finite"
            else:
                assert x is None or is_number(x), f"{what}[{i}] = {row}"


def foxglove_parse_problem(schema, at=""):
    """What Foxglove's JSON Schema parser would refuse, mirroring its parseJsonSchema."""
    if schema.get("type") != "object" or not isinstance(schema.get("properties"), dict):
        return f"{at}: not an object with properties"
    for name, field in schema["properties"].items():
        path = f"{at}.{name}"
        if isinstance(field.get("oneOf"), list):
            if not all(is_number(a.get("const")) for a in field["oneOf"]):
                return f"{path}: oneOf alternatives must be numbers"
            continue
        kind = field.get("type")
        if kind in ("boolean", "number", "integer"):
            continue
        if kind == "string":
            if field.get("contentEncoding") not in (None, "base64"):
                return f"{path}: contentEncoding"
        elif kind == "object":
            problem = foxglove_parse_problem(field, path)
            if problem:
                return problem
        elif kind == "array":
            items = field.get("items", {})
            item_kind = items.get("type")
            if item_kind == "object":
                problem = foxglove_parse_problem(items, path)
                if problem:
                    return problem
            elif item_kind not in ("boolean", "number", "integer", "string"):
                return f"{path}: array items of type {item_kind!r}"
        else:
            return f"{path}: type {kind!r}"
    return None


def test_five_channels_with_schema_names_and_encodings(log):
    channels = log["summary"].channels.values()
    schemas = log["summary"].schemas
    found = {c.topic: (schemas[c.schema_id].name, schemas[c.schema_id].encoding, c.message_encoding) for c in channels}
    optional = {t: found.pop(t) for t in list(found) if t in OPTIONAL_CHANNELS}
    encodings = {(schema, message) for _, schema, message in found.values()}
    assert encodings in ({("jsonschema", "json")}, {("protobuf", "protobuf")}), encodings
    [(schema_encoding, message_encoding)] = encodings
    expected = (schema_encoding, message_encoding)
    assert found == {topic: (name, *expected) for topic, name in EXPECTED_CHANNELS.items()}
    assert optional == {t: (OPTIONAL_CHANNELS[t], *expected) for t in optional}


def test_schemas_are_json_schemas_foxglove_can_parse_or_protobuf_descriptors(log):
    for schema in log["summary"].schemas.values():
        if schema.encoding == "protobuf":
            # the whole message is described, down to every type it refers to
            fields = {f.name: f.number for f in protobuf_class(schema).DESCRIPTOR.fields}
            if schema.name == "foxglove.SceneUpdate":
                assert fields == {"deletions": 1, "entities": 2}
            continue
        text = decode(schema.data)
        assert text["title"] == schema.name
        assert foxglove_parse_problem(text) is None, (schema.name, foxglove_parse_problem(text))


def test_summary_statistics_and_message_indexes(log):
    summary = log["summary"]
    assert summary.statistics.message_count == len(log["messages"])
    assert summary.chunk_indexes, "the file is chunked"
    for chunk in summary.chunk_indexes:
        assert chunk.message_index_offsets, "every chunk has message indexes"
    counts = {}
    for topic, _, _, _ in log["messages"]:
        counts[topic] = counts.get(topic, 0) + 1
    assert counts["/meta"] == 1
    assert counts["/scene"] == counts["/swarm/state"] == counts["/metrics"] > 0
    assert counts.get("/payload", counts["/swarm/state"]) == counts["/swarm/state"]


def test_meta_message_and_metadata_record_agree(log):
    m = meta(log)
    assert m["agent_count"] > 0 and m["safety_distance"] >= 0
    records = dict(log["metadata"])
    assert "formation" in records
    record = records["formation"]
    assert int(record["agent_count"]) == m["agent_count"]
    assert json.loads(record["term_names"]) == m["term_names"]
    [(message, _)] = by_topic(log, "/meta")
    assert message.log_time == 0


def test_log_times_increase(log):
    last = {}
    for topic, _, _, message in log["messages"]:
        assert message.publish_time == message.log_time
        if topic in last:
            assert message.log_time > last[topic], f"{topic}: log time went from {last[topic]} to {message.log_time}"
        last[topic] = message.log_time
    state_times = [m.log_time for m, _ in by_topic(log, "/swarm/state")]
    assert state_times == [m.log_time for m, _ in by_topic(log, "/scene")]
    assert state_times == [m.log_time for m, _ in by_topic(log, "/metrics")]
    payload_times = [m.log_time for m, _ in by_topic(log, "/payload")]
    assert payload_times in ([], state_times)


def test_swarm_state_rows_have_shape_n_by_3(log):
    m = meta(log)
    n = m["agent_count"]
    for message, state in by_topic(log, "/swarm/state"):
        assert round(state["time"] * 1e9) == message.log_time
        assert_rows(state["positions"], n, "positions", finite=True)
        for field in ROW_FIELDS[1:]:
            assert_rows(state[field], n, field)
        assert_rows(state["disturbance_estimates"], n, "disturbance_estimates", nullable_rows=True)
        assert list(state["terms"]) == m["term_names"]
        for name, rows in state["terms"].items():
            assert_rows(rows, n, f"terms.{name}")
        for field in FLAG_FIELDS:
            assert len(state[field]) == n and all(isinstance(b, bool) for b in state[field]), field


def test_scene_has_one_entity_with_spheres_per_agent_then_the_objects(log):
    m = meta(log)
    n, d = m["agent_count"], m["safety_distance"]
    scenes = by_topic(log, "/scene")
    assert scenes
    for message, scene in scenes:
        assert scene["deletions"] == []
        # the agents first, then the world's objects (obstacles, a target, a load and its cables)
        entities, objects = scene["entities"][:n], scene["entities"][n:]
        assert [e["id"] for e in entities] == [f"agent/{i}" for i in range(n)]
        assert not any(o["id"].startswith("agent/") for o in objects)
        for e in entities:
            assert e["frame_id"] == "world"
            assert e["timestamp"]["sec"] * 10**9 + e["timestamp"]["nsec"] == message.log_time
            # positions are finite (checked on /swarm/state), so every agent is drawn:
            # a translucent safety sphere of diameter d (none when d is 0), then the body
            spheres = e["spheres"]
            assert len(spheres) == (2 if d > 0 else 1), f"{e['id']}: {len(spheres)} spheres"
            for sphere in spheres:
                assert set(sphere["pose"]["position"]) == {"x", "y", "z"}
                assert set(sphere["pose"]["orientation"]) == {"x", "y", "z", "w"}
                assert set(sphere["size"]) == {"x", "y", "z"}
                assert set(sphere["color"]) == {"r", "g", "b", "a"}
            if d > 0:
                assert spheres[0]["size"] == {"x": d, "y": d, "z": d}
                assert spheres[0]["color"]["a"] < 1
            for key in ("arrows", "cubes", "cylinders", "lines", "triangles", "texts", "models", "metadata"):
                assert isinstance(e[key], list), key


def test_metrics_fields(log):
    n = meta(log)["agent_count"]
    for message, metrics in by_topic(log, "/metrics"):
        assert round(metrics["time"] * 1e9) == message.log_time
        assert len(metrics["min_pair"]) == 2 and all(0 <= i < n for i in metrics["min_pair"])
        assert len(metrics["disturbance_error"]) in (0, n)
        assert isinstance(metrics["link_count"], int)
        for key in ("min_distance", "sync_error", "formation_error"):
            assert key not in metrics or (is_number(metrics[key]) and math.isfinite(metrics[key])), key


def test_payload_rows_when_there_is_a_load(log):
    """P2 logs: the load, one tension and slack flag per cable; other logs have no /payload."""
    n = meta(log)["agent_count"]
    for message, p in by_topic(log, "/payload"):
        assert round(p["time"] * 1e9) == message.log_time
        for key in ("load_position", "load_velocity", "wind", "downwash"):
            assert len(p[key]) == 3 and all(x is None or is_number(x) for x in p[key]), key
        assert "load_reference" not in p or len(p["load_reference"]) == 3
        assert len(p["tensions"]) == len(p["cable_lengths"]) == len(p["slack"]) == n
        assert p["slack_count"] == sum(p["slack"])
        assert [t is not None and t < 0 for t in p["tensions"]] == p["slack"]
        assert_rows(p["cable_forces"], n, "cable_forces")
        assert_rows(p["fault_forces"], n, "fault_forces")
