// The comparison of drawn states with trace.jsonl (trace_compare.js). Run: node --test (in tests/browser).
'use strict';

const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { test } = require('node:test');
const { readTrace, compareDrawn } = require('./trace_compare');

const line = (episode, tick, agents) => JSON.stringify({ episode, tick, task_epoch: 1, omega: 0.5, agents });
const drawn = (episode, tick, agents) => ({ episode, tick,
  agents: agents.map(([id, role, x, y, group]) => ({ id, role, x, y, group })) });
const AGENTS = [[0, 0, 1, 2, 100], [1, 0, 3, 4, -1], [100, 1, 5, 6, -1]];

function traceFile(text) {
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'trace-')), 'trace.jsonl');
  fs.writeFileSync(file, text);
  return file;
}

test('equal states compare equal, whatever the order of the agents', () => {
  const t = readTrace(traceFile(`${line(1, 0, AGENTS)}\n${line(1, 1, AGENTS)}\n`));
  assert.ok(t.ok);
  const r = compareDrawn([drawn(1, 0, AGENTS), drawn(1, 1, [...AGENTS].reverse())], t.lines);
  assert.deepEqual(r, { compared: 2, missing: 0, firstMissing: null, mismatch: null });
});

test('a moved agent, another group, a missing agent and an extra one are each a mismatch naming it', () => {
  const t = readTrace(traceFile(`${line(2, 7, AGENTS)}\n`)).lines;
  const moved = compareDrawn([drawn(2, 7, [[0, 0, 1, 3, 100], AGENTS[1], AGENTS[2]])], t);
  assert.match(moved.mismatch, /1 of 1 .* episode 2 tick 7: agent 0 drawn as role 0 at \(1,3\) group 100, the trace has role 0 at \(1,2\) group 100/);
  const regrouped = compareDrawn([drawn(2, 7, [AGENTS[0], [1, 0, 3, 4, 100], AGENTS[2]])], t);
  assert.match(regrouped.mismatch, /agent 1 drawn .* group 100, the trace .* group -1/);
  assert.match(compareDrawn([drawn(2, 7, AGENTS.slice(1))], t).mismatch, /agent 0 in the trace line but not drawn/);
  assert.match(compareDrawn([drawn(2, 7, [...AGENTS, [9, 0, 0, 0, -1]])], t).mismatch, /agent 9 drawn but not in the trace/);
});

test('a state without a trace line is counted as missing, not compared', () => {
  const t = readTrace(traceFile(`${line(1, 0, AGENTS)}\n`)).lines;
  const r = compareDrawn([drawn(1, 0, AGENTS), drawn(1, 5, AGENTS), drawn(3, 0, AGENTS)], t);
  assert.equal(r.compared, 1);
  assert.equal(r.missing, 2);
  assert.equal(r.firstMissing, 'episode 1 tick 5');
  assert.equal(r.mismatch, null);
});

test('a last line still being written is left for the next read; a bad line before it is an error', () => {
  const partial = readTrace(traceFile(`${line(1, 0, AGENTS)}\n{"episode":1,"ti`));
  assert.ok(partial.ok);
  assert.deepEqual([...partial.lines.keys()], ['1:0']);
  const bad = readTrace(traceFile(`${line(1, 0, AGENTS)}\nnot json\n${line(1, 1, AGENTS)}\n`));
  assert.equal(bad.ok, false);
  assert.match(bad.error, /trace\.jsonl:2: not JSON/);
  assert.match(readTrace(traceFile('{"episode":1}\n')).error, /:1: no episode, tick or agents/);
  assert.match(readTrace('/nonexistent/trace.jsonl').error, /ENOENT/);
});
