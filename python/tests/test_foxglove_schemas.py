"""Every `/scene` and `/tf` message of a log, checked against Foxglove's official schemas.

Protobuf logs are decoded with the official FileDescriptorSet (unknown fields are refused,
so a wrong field number or wire type fails) and the decoded message is validated against the
official JSON Schema; JSON logs are validated against the JSON Schema directly. The runs
cover the agents only (P0), obstacles and a target (P3), and a load with cables (P2).
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

mcap_reader = pytest.importorskip("mcap.reader")
jsonschema = pytest.importorskip("jsonschema")
descriptor_pb2 = pytest.importorskip("google.protobuf.descriptor_pb2")
from google.protobuf import descriptor_pool, json_format, message_factory  # noqa: E402
from google.protobuf.unknown_fields import UnknownFieldSet  # noqa: E402

FIXTURES = Path(__file__).parent / "fixtures" / "foxglove"
SCHEMAS = {"/scene": "SceneUpdate", "/scene/static": "SceneUpdate", "/tf": "FrameTransforms"}
RUNS = {
    "p0": ("p0_collision_free_formation", "1"),
    "p3": ("p3_fencing_manoeuvring_target", "1"),
    "p2": ("p2_slung_load_transport", "0.5"),
}


def official_classes():
    files = descriptor_pb2.FileDescriptorSet.FromString((FIXTURES / "official.desc").read_bytes())
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:
        pool.Add(f)
    return {
        topic: message_factory.GetMessageClass(pool.FindMessageTypeByName(f"foxglove.{name}"))
        for topic, name in SCHEMAS.items()
    }


def official_json_schemas():
    return {topic: json.loads((FIXTURES / f"{name}.json").read_text()) for topic, name in SCHEMAS.items()}


def record(tmp_path, run, encoding):
    assert os.environ.get("FORMATION_CLI"), "set FORMATION_CLI to the formation binary (scripts/test does)"
    name, duration = RUNS[run]
    out = tmp_path / f"{run}-{encoding}"
    cli = [os.environ["FORMATION_CLI"], "run", name, "--duration", duration, "--out", str(out)]
    subprocess.run([*cli, "--log-encoding", encoding], check=True, capture_output=True)
    return out / "run.mcap"


def messages(path):
    with open(path, "rb") as f:
        for _, channel, message in mcap_reader.make_reader(f).iter_messages(topics=list(SCHEMAS)):
            yield channel, message


def no_unknown_fields(m, at):
    assert len(UnknownFieldSet(m)) == 0, f"{at}: fields the official schema does not define"
    for field, value in m.ListFields():
        if field.message_type is None:
            continue
        repeated = field.is_repeated if hasattr(field, "is_repeated") else field.label == field.LABEL_REPEATED
        for item in value if repeated else [value]:
            no_unknown_fields(item, f"{at}.{field.name}")


def entity_ids(decoded):
    return {e["id"] for e in decoded.get("entities", [])}


@pytest.mark.parametrize("run", sorted(RUNS))
def test_protobuf_log_matches_the_official_schemas(tmp_path, run):
    classes, schemas = official_classes(), official_json_schemas()
    counts, ids = {topic: 0 for topic in SCHEMAS}, set()
    for channel, message in messages(record(tmp_path, run, "protobuf")):
        assert channel.message_encoding == "protobuf"
        m = classes[channel.topic].FromString(message.data)
        no_unknown_fields(m, f"{channel.topic} at {message.log_time} ns")
        decoded = json_format.MessageToDict(m, preserving_proto_field_name=True, use_integers_for_enums=True)
        jsonschema.validate(proto_json_to_schema_json(decoded), schemas[channel.topic])
        counts[channel.topic] += 1
        ids |= entity_ids(decoded)
    assert counts["/scene"] > 0 and counts["/tf"] > 0, counts
    expected = {"p0": set(), "p3": {"target", "obstacle/0"}, "p2": {"load", "cables"}}[run]
    assert expected <= ids, f"{run}: {sorted(ids)[:10]}"
    # the obstacles, which never move, are one message on their own topic
    assert counts["/scene/static"] == (1 if run == "p3" else 0), counts


@pytest.mark.parametrize("run", ["p2", "p3"])
def test_json_log_matches_the_official_schemas(tmp_path, run):
    schemas = official_json_schemas()
    seen = set()
    for channel, message in messages(record(tmp_path, run, "json")):
        assert channel.message_encoding == "json"
        jsonschema.validate(json.loads(message.data), schemas[channel.topic])
        seen.add(channel.topic)
    assert seen == {"/scene", "/tf"} | ({"/scene/static"} if run == "p3" else set()), seen


def test_transforms_follow_the_agents(tmp_path):
    classes = official_classes()
    for channel, message in messages(record(tmp_path, "p0", "protobuf")):
        if channel.topic != "/tf":
            continue
        m = classes["/tf"].FromString(message.data)
        assert [t.child_frame_id for t in m.transforms] == [f"agent/{i}" for i in range(len(m.transforms))]
        for t in m.transforms:
            q = t.rotation
            assert t.parent_frame_id == "world"
            assert abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) < 1e-9
        assert len(m.transforms) == 10
        return
    pytest.fail("no /tf message")


def proto_json_to_schema_json(value):
    """Protobuf's JSON mapping writes Timestamp and Duration as strings; Foxglove's JSON
    Schemas describe them as {sec, nsec}: turn the one into the other, field by field."""
    if isinstance(value, dict):
        return {k: stamp(v) if k in ("timestamp", "lifetime") else proto_json_to_schema_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [proto_json_to_schema_json(v) for v in value]
    return value


def stamp(text):
    seconds = float(str(text).rstrip("s").replace("T", " ").split(" ")[-1]) if str(text).endswith("s") else None
    if seconds is None:
        # an RFC 3339 timestamp: only its seconds since the epoch matter to the schema's types
        from datetime import datetime

        seconds = datetime.fromisoformat(str(text).replace("Z", "+00:00")).timestamp()
    sec = int(seconds)
    return {"sec": sec, "nsec": int(round((seconds - sec) * 1e9))}
