// A stand-in for `pursuit view --serve`: serves a page file at GET /, the latest state at GET /state.json
// and plays a synthetic run (synthetic_run.js) over a WebSocket at /ws by the page's protocol
// (view/include/pursuit/view/frames.hpp): a snapshot on every connection, then status, run and state
// frames. A connection that falls behind loses frames and gets a fresh snapshot, as the real server does.
// With --trace it writes one trace.jsonl line per state sent, so a page check can compare what it drew.
'use strict';

const fs = require('fs');
const http = require('http');
const { WebSocketServer } = require('ws');
const { parseOptions } = require('./options');
const { SyntheticRun } = require('./synthetic_run');

const opts = parseOptions('frame_server', {
  page: { kind: 'string', required: true, help: 'the page file served at /' },
  host: { kind: 'string', default: '127.0.0.1', help: 'the address to listen on' },
  port: { kind: 'int', default: 8090, min: 0, max: 65535, help: 'the port (0: any free one)' },
  width: { kind: 'int', default: 80, min: 2, max: 4000, help: 'grid width' },
  height: { kind: 'int', default: 80, min: 2, max: 4000, help: 'grid height' },
  agents: { kind: 'int', default: 12, min: 2, help: 'agents, pursuers and evaders' },
  evaders: { kind: 'int', min: 1, help: 'evaders among them (default a third)' },
  rate: { kind: 'number', default: 20, min: 0.1, max: 1000, help: 'states per second' },
  ticks: { kind: 'int', default: 0, min: 0, help: 'ticks of the run, then run over (0: endless)' },
  'episode-ticks': { kind: 'int', default: 150, min: 1, help: 'ticks before an episode ends uncaptured' },
  'lose-at': { kind: 'int', default: 40, min: 0, help: 'the tick of the run at which pursuer 1 is lost (0: never)' },
  wait: { kind: 'number', default: 0, min: 0, help: 'seconds of "waiting for a world" before the run' },
  seed: { kind: 'int', default: 7, min: 0, help: 'the seed of the synthetic run' },
  controls: { kind: 'flag', help: 'act as a replay: the page shows controls, pause/play/step/speed work' },
  refuse: { kind: 'flag', help: 'the world refuses the run instead of playing it' },
  trace: { kind: 'string', help: 'write a trace.jsonl line for every state sent to this file' },
});
const evaders = opts.evaders ?? Math.max(1, Math.round(opts.agents / 3));
if (evaders >= opts.agents) {
  process.stderr.write(`frame_server: --evaders ${evaders}: must leave at least one pursuer of ${opts.agents}\n`);
  process.exit(2);
}
try {
  fs.accessSync(opts.page, fs.constants.R_OK);
} catch (e) {
  process.stderr.write(`frame_server: --page ${opts.page}: ${e.code || e.message}\n`);
  process.exit(2);
}
const trace = opts.trace ? fs.openSync(opts.trace, 'w') : null;

const run = new SyntheticRun({
  width: opts.width, height: opts.height, agents: opts.agents, evaders, seed: opts.seed,
  episodeTicks: opts['episode-ticks'], loseAt: opts['lose-at'], scenario: `synthetic-${opts.width}x${opts.height}`,
});
const where = opts.controls ? 'run out/synthetic' : 'domain 0';
const source = opts.controls ? 'replay' : 'dds';
let status = { status: 'waiting', text: `waiting for a world on ${where}` };
let started = false;  // the run frame has been sent
let speed = 1, paused = false;

function snapshot() {
  return JSON.stringify({
    type: 'snapshot', source, where, controls: opts.controls, status, run: started ? run.runInfo() : null,
    ...run.snapshotParts(), paper: { yamam: 90.5, agr: 131.2 },
  });
}

function stateJson() {
  const s = run.state;
  if (!s) return JSON.stringify({ source, status: status.status });
  return JSON.stringify({ source, status: status.status, episode: s.episode, tick: s.tick, phase: s.phase,
    agents: s.agents.map(([id, role, x, y, group]) => ({ id, role, x, y, group })) });
}

const server = http.createServer((req, res) => {
  const path = new URL(req.url, 'http://x').pathname;
  if (req.method !== 'GET') { res.writeHead(405).end(); return; }
  if (path === '/' || path === '/index.html') {
    res.writeHead(200, { 'content-type': 'text/html; charset=utf-8', 'cache-control': 'no-store' });
    res.end(fs.readFileSync(opts.page));  // read again each time: an edited page shows on reload
  } else if (path === '/state.json') {
    res.writeHead(200, { 'content-type': 'application/json', 'cache-control': 'no-store' }).end(stateJson());
  } else {
    res.writeHead(404, { 'content-type': 'text/plain' }).end('not found\n');
  }
});

// Connections: each gets a snapshot first; one whose socket buffers more than kBehind is skipped until it
// drains, then resynced with a snapshot (a slow page loses frames, never the picture).
const kBehind = 1 << 20;
const wss = new WebSocketServer({ noServer: true });
const clients = new Set();
server.on('upgrade', (req, socket, head) => {
  if (new URL(req.url, 'http://x').pathname !== '/ws') { socket.destroy(); return; }
  wss.handleUpgrade(req, socket, head, (ws) => {
    const client = { ws, stale: false };
    clients.add(client);
    ws.send(snapshot());
    ws.on('message', (data) => control(String(data)));
    ws.on('close', () => clients.delete(client));
    ws.on('error', () => clients.delete(client));
  });
});

function publish(frame) {
  for (const c of clients) {
    if (c.ws.readyState !== c.ws.OPEN) continue;
    if (c.ws.bufferedAmount > kBehind) { c.stale = true; continue; }
    if (c.stale) { c.stale = false; c.ws.send(snapshot()); continue; }
    c.ws.send(frame);
  }
}

function setStatus(kind, text) {
  status = { status: kind, text };
  publish(JSON.stringify({ type: 'status', ...status }));
}

// A replay's controls (a live run ignores them, as `view` does).
function control(text) {
  if (!opts.controls) return;
  let m;
  try { m = JSON.parse(text); } catch { return; }
  if (m.op === 'pause') paused = true;
  else if (m.op === 'play') paused = false;
  else if (m.op === 'step') { paused = true; tick(); }
  else if (m.op === 'speed' && Number.isFinite(m.value) && m.value > 0) speed = Math.min(m.value, 64);
}

function start() {
  started = true;
  publish(JSON.stringify({ type: 'run', ...run.runInfo() }));
  if (opts.refuse) {
    setStatus('refused', 'refused: not every agent reached every other (see the world\'s log)');
    run.beginEpisode();
    run.phase = 'refused';
    publish(JSON.stringify(run.stateFrame(null)));
    return;
  }
  setStatus('running', `running on ${where}`);
  schedule();
}

function tick() {
  const frame = run.advance(opts.ticks > 0 ? opts.ticks : Infinity);
  if (!frame) return false;
  // The world writes one trace line per tick played; the run-over state repeats the last tick's.
  if (trace && frame.phase !== 'run_over') fs.writeSync(trace, run.traceLine() + '\n');
  publish(JSON.stringify(frame));
  if (frame.phase === 'run_over') {
    setStatus('over', 'run over');
    if (trace) fs.closeSync(trace);
    return false;
  }
  return true;
}

// States at --rate (times the replay's speed), on a clock that does not drift with the timer's lateness.
let next = 0;
function schedule() {
  const period = 1000 / (opts.rate * speed);
  const now = performance.now();
  next = Math.max(next + period, now);
  setTimeout(() => {
    if (!paused && !tick()) return;
    schedule();
  }, next - now);
}

server.on('error', (e) => {
  process.stderr.write(`frame_server: ${opts.host}:${opts.port}: ${e.code || e.message}\n`);
  process.exit(2);
});
server.listen(opts.port, opts.host, () => {
  const { port } = server.address();
  process.stdout.write(`frame_server: serving ${opts.page} at http://${opts.host}:${port}/ ` +
    `(${opts.width}x${opts.height}, ${opts.agents} agents, ${evaders} evaders, ${opts.rate} Hz)\n`);
  setTimeout(start, opts.wait * 1000);
});
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => process.exit(0));
