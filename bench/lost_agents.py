#!/usr/bin/env python3
"""lost_agents.py RESULTS_JSON: prints nothing when the run lost no agent, otherwise which, one line:
"pursuer 3 (episode 1, tick 57, lease), ...". `pursuit launch` exits 0 when agents died during a run
(results.json lost[]); the scripts whose figures need every agent (bench/, ./run.sh demo) check it here."""
import json
import sys

if len(sys.argv) != 2:
    sys.exit("usage: lost_agents.py RESULTS_JSON")
lost = json.load(open(sys.argv[1])).get("lost", [])
print(", ".join(f"{l['role']} {l['agent']} (episode {l['episode']}, tick {l['tick']}, {l['reason']})" for l in lost))
