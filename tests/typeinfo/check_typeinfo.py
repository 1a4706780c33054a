"""Asserts what pursuit_typeinfo (tests/typeinfo/*_typeinfo.cpp) reported of a `pursuit launch` on
scenarios/paper.yaml: for a reader of the run's own vendor, every topic of idl/pursuit.idl seen with its type
name, its members those of the IDL in their order and a sample with the scenario's values; across vendors,
exactly what Fast DDS 2.9.1 and Cyclone DDS 0.10.2 give each other (docs/decisions.md, 'Type information on the wire'): the type names
and nothing more, with the reader's exit 1 naming each topic."""
import argparse
import re
import sys

TOPICS = {
    "pursuit/world/map": "GridMap",
    "pursuit/world/state": "WorldState",
    "pursuit/agent/intent": "MoveIntent",
    "pursuit/coalition/advert": "SkillAdvert",
    "pursuit/coalition/proposal": "RoleProposal",
    "pursuit/coalition/commit": "RoleCommit",
    "pursuit/agent/status": "AgentStatus",
}
# What each vendor's discovery data carries of a type (dds/fastdds/fastdds_bus.cpp announceTypeIdentifier).
CARRIED = {"fastdds": "type identifier", "cyclonedds": "type information"}


def idl_members(path):
    """{struct: [member, ...]} of the IDL, in declaration order."""
    text = re.sub(r"//[^\n]*", "", open(path, encoding="utf-8").read())
    structs = {}
    for name, body in re.findall(r"struct\s+(\w+)\s*\{(.*?)\};", text, re.S):
        structs[name] = [m for m in re.findall(r"(\w+)\s*;", body)]
    return structs


def parse(out):
    """{kind: {topic: rest}} of the reader's lines (seen, members, sample, second)."""
    lines = {"seen": {}, "members": {}, "sample": {}, "second": {}}
    for line in open(out, encoding="utf-8"):
        kind, _, rest = line.rstrip("\n").partition(" ")
        topic, _, value = rest.partition(" ")
        if kind in lines:
            lines[kind][topic] = value
    return lines


def fields(sample):
    return dict(re.findall(r'(\w+)=("[^"]*"|\S+)', sample))


def check_same_vendor(a, lines, structs, vendor):
    errors = []
    if a.status != 0:
        errors.append(f"the reader exited {a.status}, not 0")
    for topic, struct in TOPICS.items():
        want_seen = f"type=pursuit::{struct} carried={CARRIED[vendor]}"
        if lines["seen"].get(topic) != want_seen:
            errors.append(f"{topic}: seen '{lines['seen'].get(topic)}', not '{want_seen}'")
        members = lines["members"].get(topic, "").split(",")
        if members != structs[struct]:
            errors.append(f"{topic}: members {members}, not the IDL's {structs[struct]}")
        sample = fields(lines["sample"].get(topic, ""))
        if list(sample) != structs[struct]:
            errors.append(f"{topic}: the sample's fields {list(sample)} are not the IDL's members")
    m = fields(lines["sample"].get("pursuit/world/map", ""))
    # 6400 cells travel plain in `cells`; `cells_packed` is empty (maps of at most 65536 cells)
    want = {"width": "80", "height": "80", "cells": "[6400]", "cells_packed": "[0]", "scenario": '"paper"', "seed": "7",
            "coalition": '"yamam"', "planner": '"qlearning"'}
    for key, value in want.items():
        if m.get(key) != value:
            errors.append(f"map: {key}={m.get(key)}, not {value} (scenarios/paper.yaml)")
    first, second = (fields(lines[k].get("pursuit/world/state", "")) for k in ("sample", "second"))
    for s, which in ((first, "first"), (second, "second")):
        # paper.yaml: ten pursuers and two evaders at an episode's tick 0; a captured evader leaves the list
        agents = s.get("agents", "")
        want = ("[12]",) if s.get("tick") == "0" else ("[10]", "[11]", "[12]")
        if agents not in want:
            errors.append(f"state ({which}, tick {s.get('tick')}): agents={agents}, not {' or '.join(want)} "
                          "(paper.yaml: ten pursuers and the two evaders, less those captured)")
        if s.get("run_id") != m.get("run_id"):
            errors.append(f"state ({which}): run_id={s.get('run_id')}, not the map's {m.get('run_id')}")
    try:
        if (int(second["episode"]), int(second["tick"])) <= (int(first["episode"]), int(first["tick"])):
            errors.append(f"state: the second sample (episode {second['episode']}, tick {second['tick']}) is not "
                          f"later than the first ({first['episode']}, {first['tick']})")
    except (KeyError, ValueError):
        errors.append("state: no two samples with an episode and a tick")
    status = fields(lines["sample"].get("pursuit/agent/status", ""))
    if not status.get("vendor", "").startswith(f'"{vendor} '):
        errors.append(f"status: vendor={status.get('vendor')}, not the run's {vendor}")
    if status.get("seed") not in ("7", "0"):
        errors.append(f"status: seed={status.get('seed')}, neither the scenario's 7 nor 0 (not joined yet)")
    for topic in ("pursuit/agent/intent", "pursuit/coalition/advert", "pursuit/coalition/proposal",
                  "pursuit/coalition/commit", "pursuit/agent/status"):
        agent = fields(lines["sample"].get(topic, "")).get("agent_id", "")
        if not agent.isdigit() or not (int(agent) < 10 or 100 <= int(agent) < 102):
            errors.append(f"{topic}: agent_id={agent}, not a pursuer (0-9) or an evader (100-101) of paper.yaml")
    return errors


def check_other_vendor(a, lines, err):
    """Fast DDS 2.9.1 and Cyclone DDS 0.10.2 read no type description of each other's: the type names only."""
    errors = []
    if a.status != 1:
        errors.append(f"the reader exited {a.status}, not 1: what crosses vendors changed (docs/decisions.md, 'Type information on the wire')")
    for topic, struct in TOPICS.items():
        want_seen = f"type=pursuit::{struct} carried=nothing"
        if lines["seen"].get(topic) != want_seen:
            errors.append(f"{topic}: seen '{lines['seen'].get(topic)}', not '{want_seen}'")
        for kind in ("members", "sample", "second"):
            if topic in lines[kind]:
                errors.append(f"{topic}: a '{kind}' line: the type was resolved across vendors, which it was not")
        if f"{topic}: type name pursuit::{struct} seen, type not resolved" not in err:
            errors.append(f"{topic}: the reader's error does not name it as seen but not resolved")
    return errors


def main():
    p = argparse.ArgumentParser()
    for flag in ("--idl", "--out", "--err", "--reader-vendor", "--world-vendor"):
        p.add_argument(flag, required=True)
    p.add_argument("--status", type=int, required=True)
    a = p.parse_args()
    lines, err = parse(a.out), open(a.err, encoding="utf-8").read()
    if a.reader_vendor == a.world_vendor:
        errors = check_same_vendor(a, lines, idl_members(a.idl), a.world_vendor)
    else:
        errors = check_other_vendor(a, lines, err)
    for e in errors:
        print("check_typeinfo:", e, file=sys.stderr)
    topics = len(TOPICS)
    print(f"check_typeinfo: {a.reader_vendor} reading {a.world_vendor}: {topics} topics, "
          f"{len(errors)} failed assertion(s)")
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
