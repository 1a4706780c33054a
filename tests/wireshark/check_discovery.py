"""Asserts that a tshark capture of a pursuit run (capture_discovery.sh) shows, in the SEDP publications
(writer entity 0x000003c2), every topic of idl/pursuit.idl with its type name, the topic's reliability and
durability (dds/include/pursuit/dds/qos.hpp) and the type description the vendor announces.
usage: check_discovery.py IDL PUBLICATIONS.json VENDOR (PUBLICATIONS.json: tshark -T json --no-duplicate-keys)"""
import json
import re
import sys

# The topic of each wire type (DESIGN §7) and whether it is reliable and transient-local (qos.hpp).
TOPICS = {
    "pursuit/world/map": ("GridMap", True, True),
    "pursuit/world/state": ("WorldState", True, True),
    "pursuit/agent/intent": ("MoveIntent", True, False),
    "pursuit/coalition/advert": ("SkillAdvert", True, True),
    "pursuit/coalition/proposal": ("RoleProposal", True, True),
    "pursuit/coalition/commit": ("RoleCommit", True, True),
    "pursuit/agent/status": ("AgentStatus", False, False),
}
# What each vendor announces of a type: PID_TYPE_IDV1 (dds/fastdds/fastdds_bus.cpp), PID_TYPE_INFORMATION.
DESCRIPTION = {"fastdds": "0x0069", "cyclonedds": "0x0075"}


def as_list(v):
    return v if isinstance(v, list) else [v]


def submessages(node):
    """Every dissected submessage (a dict with rtps.sm.wrEntityId) under node."""
    if isinstance(node, dict):
        if "rtps.sm.wrEntityId" in node:
            yield node
        for v in node.values():
            yield from submessages(v)
    elif isinstance(node, list):
        for v in node:
            yield from submessages(v)


def parameters(sm):
    """{field: [values]} of the submessage's serialized parameter list, and its parameter ids."""
    fields, ids = {}, set()

    def walk(node):
        if isinstance(node, dict):
            for k, v in node.items():
                if isinstance(v, (dict, list)):
                    walk(v)
                elif k == "rtps.param.id":
                    ids.add(v)
                else:
                    fields.setdefault(k, []).append(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(sm.get("serializedData", {}))
    return fields, ids


def main():
    idl, capture, vendor = sys.argv[1:4]
    structs = set(re.findall(r"struct\s+(\w+)", re.sub(r"//[^\n]*", "", open(idl, encoding="utf-8").read())))
    seen = {}
    for packet in json.load(open(capture, encoding="utf-8")):
        for sm in submessages(packet["_source"]["layers"].get("rtps", {})):
            if "0x000003c2" not in as_list(sm["rtps.sm.wrEntityId"]):
                continue
            fields, ids = parameters(sm)
            for topic, typ in zip(fields.get("rtps.param.topicName", []), fields.get("rtps.param.typeName", [])):
                # Absent parameters are the defaults: a writer is reliable (2), volatile (0).
                rel = fields.get("rtps.reliability_kind", ["0x00000002"])[0]
                dur = fields.get("rtps.durability", ["0x00000000"])[0]
                seen.setdefault(topic, set()).add((typ, rel, dur, DESCRIPTION[vendor] in ids))
    errors = []
    for topic, (struct, reliable, transient) in TOPICS.items():
        if struct not in structs:
            errors.append(f"{struct} is not a struct of idl/pursuit.idl")
        want = (f"pursuit::{struct}", "0x00000002" if reliable else "0x00000001",
                "0x00000001" if transient else "0x00000000", True)
        got = seen.get(topic, set())
        if want in got:
            print(f"  ok: {topic} type {want[0]} reliability {want[1]} durability {want[2]} "
                  f"parameter {DESCRIPTION[vendor]}")
        else:
            errors.append(f"{topic}: no SEDP publication (type, reliability, durability, {DESCRIPTION[vendor]}) = "
                          f"{want}; saw {sorted(got)}")
    for e in errors:
        print("check_discovery:", e, file=sys.stderr)
    print(f"check_discovery: {len(TOPICS)} topics, {len(errors)} failed assertion(s)")
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
