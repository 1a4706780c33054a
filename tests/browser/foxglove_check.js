// A Foxglove client's view of a live run (`pursuit view --serve`), for tests/view/foxglove.sh: npm's
// FoxgloveClient (@foxglove/ws-protocol, foxglove.websocket.v1) subscribes to every channel from before the
// run to its end; every advertised channel has a schema that parses (the omgidl one with
// @foxglove/omgidl-parser, the JSON Schemas as JSON); the cdr channels decode (@foxglove/omgidl-serialization).
// Written to --out: `subscribed` once subscribed, and states.jsonl, each world state decoded (state_poll.py
// compares them with the trace). Checked here: each /viz/grid message has the cells of the world state of its log time. Mid
// run, raw clients on foxglove.sdk.v1 speak wrongly (unknown op, bad JSON, bad and reused subscription
// ids, an unknown channel: status errors, and the session goes on; a binary frame: a status error and a
// policy close), and the run's end is still seen. After it, a client that comes late gets the latched map,
// state, grid, scene and metrics. Exit 0 when all holds; 1 naming what did not; 2 for bad arguments.
'use strict';

const fs = require('fs');
const path = require('path');
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const { parseIDL } = require('@foxglove/omgidl-parser');
const { MessageReader } = require('@foxglove/omgidl-serialization');
const WebSocket = require('ws');
const { parseOptions } = require('./options');

const opts = parseOptions('foxglove_check', {
  url: { kind: 'string', required: true },        // ws://127.0.0.1:PORT/
  out: { kind: 'string', required: true },        // a folder for states.jsonl
  timeout: { kind: 'number', default: 180, min: 1 },
  'min-states': { kind: 'int', default: 50, min: 0 },
});

const fail = (text) => {
  process.stderr.write(`foxglove_check: ${text}\n`);
  process.exit(1);
};
const ok = (text) => process.stdout.write(`  ok: ${text}\n`);
setTimeout(() => fail(`the run was not seen to its end within ${opts.timeout} s`), opts.timeout * 1000).unref();

const CELL = { evader: 2, grouped: 3, spare: 4 };
const PHASES = ['running', 'episode_over', 'run_over', 'refused'];

// The readers of the advertised channels, by id: a decoder for cdr, JSON.parse for json; a schema that
// does not parse fails the check.
function readersOf(channels) {
  if (channels.length !== 11) fail(`${channels.length} channels advertised, not 11`);
  const readers = new Map();
  for (const c of channels) {
    if (!c.schema || !c.schemaName) fail(`channel ${c.id} ${c.topic}: no schema`);
    if (c.encoding === 'cdr' && c.schemaEncoding === 'omgidl') {
      let reader;
      try {
        reader = new MessageReader(c.schemaName, parseIDL(c.schema));
      } catch (e) {
        fail(`channel ${c.topic}: its omgidl schema ${c.schemaName} does not parse: ${e.message}`);
      }
      readers.set(c.id, { topic: c.topic, read: (bytes) => reader.readMessage(bytes) });
    } else if (c.encoding === 'json' && c.schemaEncoding === 'jsonschema') {
      try {
        JSON.parse(c.schema);
      } catch (e) {
        fail(`channel ${c.topic}: its JSON Schema is not JSON: ${e.message}`);
      }
      readers.set(c.id, { topic: c.topic, read: (bytes) => JSON.parse(Buffer.from(bytes).toString('utf8')) });
    } else {
      fail(`channel ${c.topic}: encoding ${c.encoding} with schema encoding ${c.schemaEncoding}`);
    }
  }
  return readers;
}

// A raw client: every message queued, `next(test)` waits for the first that passes test.
class Raw {
  constructor(url, protocol) {
    this.ws = new WebSocket(url, [protocol]);
    this.queue = [];
    this.waiters = [];
    this.closed = null;
    this.ws.on('message', (data, binary) => this.push(binary ? { binary: Buffer.from(data) } : JSON.parse(data)));
    this.ws.on('close', (code) => { this.closed = code; this.push({ closed: code }); });
    this.ws.on('error', () => {});
    this.opened = new Promise((resolve, reject) => { this.ws.on('open', resolve); this.ws.on('error', reject); });
  }
  push(m) {
    this.queue.push(m);
    for (const w of this.waiters.splice(0)) w();
  }
  async next(test, what, ms = 10000) {
    const deadline = Date.now() + ms;
    for (;;) {
      const i = this.queue.findIndex(test);
      if (i >= 0) return this.queue.splice(i, 1)[0];
      if (Date.now() > deadline) fail(`${what}: not received within ${ms} ms`);
      await new Promise((resolve) => {
        this.waiters.push(resolve);
        setTimeout(resolve, 100);
      });
    }
  }
  send(m) { this.ws.send(typeof m === 'string' || Buffer.isBuffer(m) ? m : JSON.stringify(m)); }
  async status(words) {
    const s = await this.next((m) => m.op === 'status', `a status naming '${words}'`);
    if (s.level !== 2 || !s.message.includes(words)) fail(`status ${JSON.stringify(s)}: not an error naming '${words}'`);
  }
}

// The cell codes the grid must show for a decoded world state.
function expectedCells(state, width) {
  const cells = new Map();
  const rank = (c) => (c === CELL.evader ? 3 : c === CELL.grouped ? 2 : 1);
  for (const a of state.agents) {
    const code = a.role === 1 ? CELL.evader : a.group >= 0 ? CELL.grouped : CELL.spare;
    const at = a.y * width + a.x;
    if (!cells.has(at) || rank(code) > rank(cells.get(at))) cells.set(at, code);
  }
  return cells;
}

function checkGrid(grid, state, index) {
  const cells = Buffer.from(grid.data, 'base64');
  const want = expectedCells(state, grid.column_count);
  for (let i = 0; i < cells.length; ++i) {
    const got = cells[i] >= 2 ? cells[i] : 0;
    if (got !== (want.get(i) || 0))
      fail(`grid ${index} (episode ${state.episode} tick ${state.tick}): cell (${i % grid.column_count},` +
        `${Math.floor(i / grid.column_count)}) is ${cells[i]}, the state's agents give ${want.get(i) || 'none'}`);
  }
}

// The main client, from before the run to its end: what it received goes into `seen`; resolves with the
// client once it has had the run-over state (and half a second more for what follows it).
function watch(seen) {
  return new Promise((resolve) => {
    const ws = new WebSocket(opts.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    const channelOf = new Map();
    client.on('serverInfo', (info) => { seen.info = info; });
    client.on('status', (s) => fail(`the main client got a status: ${JSON.stringify(s)}`));
    client.on('advertise', (channels) => {
      seen.readers = readersOf(channels);
      for (const c of channels) channelOf.set(client.subscribe(c.id), c.id);
      fs.writeFileSync(path.join(opts.out, 'subscribed'), `${channels.length} channels\n`);  // for the script
    });
    client.on('message', ({ subscriptionId, timestamp, data }) => {
      const reader = seen.readers.get(channelOf.get(subscriptionId));
      let m;
      try {
        m = reader.read(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
      } catch (e) {
        fail(`a message of ${reader.topic} does not decode: ${e.message}`);
      }
      const t = String(timestamp);
      if (reader.topic === 'pursuit/world/state') seen.states.set(t, m);
      else if (reader.topic === '/viz/grid') seen.grids.push({ t, grid: m });
      else if (reader.topic === '/viz/metrics') ++seen.metrics;
      else if (reader.topic === '/viz/scene') ++seen.scenes;
      else if (reader.topic === '/viz/events') seen.events.push(m);
      if (reader.topic === 'pursuit/world/state' && m.phase === 2) setTimeout(() => resolve(client), 500);
    });
    client.on('error', (e) => fail(`the main client: ${e.message || e}`));
  });
}

// Mid run: wrong speech on foxglove.sdk.v1, each answered, the session still serving; then garbage.
async function speakWrongly() {
  const raw = new Raw(opts.url, 'foxglove.sdk.v1');
  await raw.opened;
  if (raw.ws.protocol !== 'foxglove.sdk.v1') fail(`offered foxglove.sdk.v1, answered '${raw.ws.protocol}'`);
  const info = await raw.next((m) => m.op === 'serverInfo', 'serverInfo');
  const adv = await raw.next((m) => m.op === 'advertise', 'advertise');
  ok(`foxglove.sdk.v1 answered: serverInfo '${info.name}', ${adv.channels.length} channels`);
  const state = adv.channels.find((c) => c.topic === 'pursuit/world/state').id;
  raw.send({ op: 'frobnicate' });
  await raw.status("unknown op 'frobnicate'");
  raw.send('{"op": "subscribe", ');
  await raw.status('not JSON');
  raw.send({ op: 'subscribe', subscriptions: [{ id: 'one', channelId: state }] });
  await raw.status('subscriptions[0]');
  raw.send({ op: 'subscribe', subscriptions: [{ id: 5, channelId: 4242 }] });
  await raw.status('no channel 4242');
  raw.send({ op: 'subscribe', subscriptions: [{ id: 5, channelId: state }] });
  raw.send({ op: 'subscribe', subscriptions: [{ id: 5, channelId: state + 1 }] });
  await raw.status('subscription id 5 is already in use');
  raw.send({ op: 'unsubscribe', subscriptionIds: [77] });
  await raw.status('no subscription 77');
  const map = adv.channels.find((c) => c.topic === 'pursuit/world/map').id;
  raw.send({ op: 'subscribe', subscriptions: [{ id: 6, channelId: map }] });
  const frame = await raw.next((m) => m.binary && m.binary.readUInt32LE(1) === 6, 'the map after the errors');
  if (frame.binary[0] !== 1) fail(`a Message Data frame with opcode ${frame.binary[0]}`);
  ok('unknown op, bad JSON, a bad, a reused and an unknown subscription id, an unknown channel: ' +
    'each a status error, and the session goes on serving');
  raw.send(Buffer.from([0x01, 0, 0, 0, 0, 0xde, 0xad]));
  await raw.status('binary');
  await raw.next((m) => m.closed !== undefined, 'the close after a binary frame');
  if (raw.closed !== 1008) fail(`a binary frame closed the connection with ${raw.closed}, not 1008`);
  ok('a binary frame: a status error, then closed as a policy violation (1008)');
}

// After the run: a client that comes late gets each latched channel at once.
async function comeLate() {
  const raw = new Raw(opts.url, 'foxglove.websocket.v1');
  await raw.opened;
  const adv = await raw.next((m) => m.op === 'advertise', 'advertise (late)');
  const wanted = ['pursuit/world/map', 'pursuit/world/state', '/viz/grid', '/viz/scene', '/viz/metrics'];
  const ids = wanted.map((topic) => adv.channels.find((c) => c.topic === topic).id);
  raw.send({ op: 'subscribe', subscriptions: ids.map((channelId, i) => ({ id: 100 + i, channelId })) });
  for (let i = 0; i < ids.length; ++i)
    await raw.next((m) => m.binary && m.binary.readUInt32LE(1) === 100 + i, `the latched ${wanted[i]}`);
  raw.ws.close();
  ok(`a client that came after the run got the latched ${wanted.join(', ')}`);
}

async function main() {
  const seen = { states: new Map(), grids: [], metrics: 0, scenes: 0, events: [], info: null, readers: null };
  const ended = watch(seen);
  for (const deadline = Date.now() + opts.timeout * 1000; seen.states.size < 20;) {
    if (Date.now() > deadline) fail('fewer than 20 world states received');
    await new Promise((resolve) => setTimeout(resolve, 50));
  }
  await speakWrongly();
  const client = await ended;
  client.close();
  if (seen.info.name !== 'pursuit view') fail(`serverInfo name '${seen.info.name}'`);
  ok(`foxglove.websocket.v1 (FoxgloveClient): serverInfo '${seen.info.name}' (vendor ${seen.info.metadata.vendor}), ` +
    '11 channels, every schema parses');
  const states = [...seen.states.values()];
  if (states.length < opts['min-states']) fail(`only ${states.length} world states received`);
  fs.writeFileSync(path.join(opts.out, 'states.jsonl'), states.map((s) => JSON.stringify({
    episode: s.episode, tick: s.tick, phase: PHASES[s.phase],
    agents: s.agents.map((a) => ({ id: a.agent_id, role: a.role, x: a.x, y: a.y, group: a.group })),
  })).join('\n') + '\n');
  seen.grids.forEach(({ t, grid }, i) => {
    const state = seen.states.get(t);
    if (!state) fail(`grid ${i} has log time ${t}, which no world state has`);
    const ns = BigInt(grid.timestamp.sec) * 1000000000n + BigInt(grid.timestamp.nsec);
    if (String(ns) !== t) fail(`grid ${i}: its timestamp ${ns} is not its log time ${t}`);
    checkGrid(grid, state, i);
  });
  if (seen.grids.length < 10) fail(`only ${seen.grids.length} grids received`);
  ok(`${states.length} world states decoded; ${seen.grids.length} grids, each with the cells of the state of its ` +
    `log time; ${seen.scenes} scene updates, ${seen.metrics} metrics`);
  if (!seen.events.some((e) => e.message === 'run over'))
    fail(`no 'run over' event (events: ${seen.events.map((e) => e.message).join('; ')})`);
  ok(`${seen.events.length} events, the last: '${seen.events[seen.events.length - 1].message}'`);
  await comeLate();
  console.log('foxglove_check: passed');
  process.exit(0);
}

main().catch((e) => fail(e.stack || e.message));
