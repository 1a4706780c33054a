// What a page drew against the run's trace.jsonl (runtime/include/pursuit/runtime/trace.hpp): one line per
// tick, {"episode","tick","task_epoch","omega",...,"agents":[[id,role,x,y,group],...]}. A drawn state equals
// its line when both hold the same agents (by id) with the same role, cell and group.
'use strict';

const fs = require('fs');

// The trace's lines by "episode:tick" → Map(id → [role, x, y, group]). A last line without its newline is
// one being written and is left for the next read; any other bad line is an error naming it.
function readTrace(file) {
  let text;
  try {
    text = fs.readFileSync(file, 'utf8');
  } catch (e) {
    return { ok: false, error: `${file}: ${e.code || e.message}` };
  }
  const rows = text.split('\n');
  rows.pop();  // '' when the file ends with a newline, else a line still being written
  const lines = new Map();
  for (let i = 0; i < rows.length; ++i) {
    if (!rows[i].trim()) continue;
    let t;
    try {
      t = JSON.parse(rows[i]);
    } catch (e) {
      return { ok: false, error: `${file}:${i + 1}: not JSON (${e.message})` };
    }
    if (!Number.isInteger(t.episode) || !Number.isInteger(t.tick) || !Array.isArray(t.agents))
      return { ok: false, error: `${file}:${i + 1}: no episode, tick or agents` };
    const key = `${t.episode}:${t.tick}`;
    if (!lines.has(key)) lines.set(key, new Map(t.agents.map(([id, role, x, y, group]) => [id, [role, x, y, group]])));
  }
  return { ok: true, lines };
}

// The first difference between a drawn state and its trace line, as a sentence; null when they are equal.
function difference(drawn, line) {
  const where = `episode ${drawn.episode} tick ${drawn.tick}`;
  const seen = new Set();
  for (const a of drawn.agents) {
    seen.add(a.id);
    const t = line.get(a.id);
    if (!t) return `${where}: agent ${a.id} drawn but not in the trace line`;
    const [role, x, y, group] = t;
    if (a.role !== role || a.x !== x || a.y !== y || a.group !== group) {
      return `${where}: agent ${a.id} drawn as role ${a.role} at (${a.x},${a.y}) group ${a.group}, ` +
        `the trace has role ${role} at (${x},${y}) group ${group}`;
    }
  }
  for (const id of line.keys()) if (!seen.has(id)) return `${where}: agent ${id} in the trace line but not drawn`;
  return null;
}

// Every sample against its line: how many were compared, how many had no line, the first mismatch.
function compareDrawn(samples, lines) {
  let compared = 0, missing = 0, mismatched = 0, firstMissing = null, first = null;
  for (const s of samples) {
    const line = lines.get(`${s.episode}:${s.tick}`);
    if (!line) {
      ++missing;
      firstMissing = firstMissing || `episode ${s.episode} tick ${s.tick}`;
      continue;
    }
    ++compared;
    const d = difference(s, line);
    if (d) { ++mismatched; first = first || d; }
  }
  const mismatch = first ? `${mismatched} of ${compared} drawn states differ from the trace, the first: ${first}` : null;
  return { compared, missing, firstMissing, mismatch };
}

module.exports = { readTrace, compareDrawn, difference };
