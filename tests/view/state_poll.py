#!/usr/bin/env python3
"""Polls a view's /state.json until the run is over, and checks every state it saw against the run's trace.

usage: state_poll.py poll URL OUT.jsonl [--seconds S]   (exits 0 once /state.json says the run is over)
       state_poll.py compare OUT.jsonl TRACE.jsonl [--min N] [--groups same|previous]
The comparison: each polled state (episode, tick, agents) must equal the trace line of the same episode and
tick, agent by agent (id, role, x, y, group); at least N distinct ticks must have been seen. The groups:
a world state of tick T carries the groups its pursuers announced with their intents of tick T-1 (none at
tick 0), while the trace line of tick T has those of tick T (runtime/src/world_server.cpp, advance()): for a
live view, `--groups previous` compares a state's groups with the trace line before it. A replay shows the
trace lines as they are (`same`, the default).
"""
import json
import sys
import time
import urllib.request


def poll(url, out, seconds):
    deadline = time.monotonic() + seconds
    seen = 0
    last = None
    with open(out, "w") as f:
        while time.monotonic() < deadline:
            try:
                with urllib.request.urlopen(url, timeout=5) as r:
                    body = r.read().decode()
                    if r.headers.get("Content-Type", "").split(";")[0] != "application/json":
                        sys.exit(f"{url}: Content-Type {r.headers.get('Content-Type')!r}, not application/json")
            except OSError as e:  # the server not up yet
                last = str(e)
                time.sleep(0.02)
                continue
            state = json.loads(body)
            f.write(json.dumps(state) + "\n")
            seen += 1
            if state.get("phase") == "run_over" or state.get("status") == "over":
                print(f"state_poll: {seen} states polled, the run is over")
                return
            time.sleep(0.01)
    sys.exit(f"state_poll: the run was not over after {seconds} s ({seen} states polled; last error {last})")


def expected(trace, groups):
    """(episode, tick) -> the sorted (id, role, x, y, group) the view must show for it."""
    lines = {}
    previous = {}
    for line in open(trace):
        t = json.loads(line)
        if groups == "previous":
            before = previous.get((t["episode"], t["tick"] - 1), {})
            agents = [(a[0], a[1], a[2], a[3], before.get(a[0], -1)) for a in t["agents"]]
        else:
            agents = [tuple(a) for a in t["agents"]]
        previous[(t["episode"], t["tick"])] = {a[0]: a[4] for a in t["agents"]}
        lines[(t["episode"], t["tick"])] = sorted(agents)
    return lines


def compare(polled, trace, minimum, groups):
    lines = expected(trace, groups)
    ticks = set()
    for line in open(polled):
        s = json.loads(line)
        if "tick" not in s or s.get("phase") == "run_over":  # waiting; the run's end repeats the last tick
            continue
        key = (s["episode"], s["tick"])
        got = sorted((a["id"], a["role"], a["x"], a["y"], a["group"]) for a in s["agents"])
        if key not in lines:
            sys.exit(f"state_poll: episode {key[0]} tick {key[1]} was shown but is not in the trace")
        if got != lines[key]:
            sys.exit(f"state_poll: episode {key[0]} tick {key[1]}: shown {got}, the trace has {lines[key]}")
        ticks.add(key)
    if len(ticks) < minimum:
        sys.exit(f"state_poll: only {len(ticks)} distinct ticks were seen (at least {minimum} expected)")
    print(f"state_poll: {len(ticks)} distinct ticks shown, each equal to the trace (groups: {groups})")


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "poll":
        poll(sys.argv[2], sys.argv[3], float(sys.argv[5]) if len(sys.argv) > 5 else 120)
    elif len(sys.argv) >= 4 and sys.argv[1] == "compare":
        extra = dict(zip(sys.argv[4::2], sys.argv[5::2]))
        compare(sys.argv[2], sys.argv[3], int(extra.get("--min", 1)), extra.get("--groups", "same"))
    else:
        sys.exit(__doc__)
