// Reads a recording of `pursuit record` with the MCAP and OMG IDL libraries Foxglove's own tools use, so
// that what they would show is checked, not what our reader thinks: one channel per DDS topic and derived
// channel (11), each with its schema; every CDR message decoded with the omgidl schema the file carries,
// every JSON message parsed; the world states written out (episode, tick, phase, agents) for
// tests/view/state_poll.py to compare with the run's trace.
//
// usage: node mcap_check.js --file F.mcap --states OUT.jsonl [--cut]
//   complete (default): McapIndexedReader reads the summary (channels, schemas, statistics), and its
//     statistics must count what McapStreamReader reads from the start.
//   --cut: the file was killed mid-recording: McapStreamReader reads it to its last complete record, and
//     what is left is the beginning of one record.
"use strict";
const fs = require("node:fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const TOPICS = ["pursuit/world/map", "pursuit/world/state", "pursuit/agent/intent", "pursuit/coalition/advert",
  "pursuit/coalition/proposal", "pursuit/coalition/commit", "pursuit/agent/status",
  "/viz/grid", "/viz/scene", "/viz/events", "/viz/metrics"];
const PHASES = ["running", "episode_over", "run_over", "refused"];

function fail(why) {
  console.error(`mcap_check: ${why}`);
  process.exit(1);
}

function args() {
  const out = { cut: false };
  for (let i = 2; i < process.argv.length; ++i) {
    const a = process.argv[i];
    if (a === "--file") out.file = process.argv[++i];
    else if (a === "--states") out.states = process.argv[++i];
    else if (a === "--cut") out.cut = true;
    else fail(`unknown argument ${a}`);
  }
  if (!out.file || !out.states) fail("usage: mcap_check.js --file F.mcap --states OUT.jsonl [--cut]");
  return out;
}

// Every record from the start, as a reader of a live stream sees them; and how many bytes it left.
function streamRecords(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  return { records, done: reader.done(), left: reader.bytesRemaining() };
}

function checkChannels(channels, schemas, where) {
  const topics = [...channels.values()].map((c) => c.topic).sort();
  if (JSON.stringify(topics) !== JSON.stringify([...TOPICS].sort()))
    fail(`${where}: the channels are ${JSON.stringify(topics)}, not the 11 of the run`);
  for (const c of channels.values()) {
    const s = schemas.get(c.schemaId);
    if (!s || s.data.length === 0) fail(`${where}: channel ${c.topic} has no schema`);
    const want = c.topic.startsWith("/viz/") ? ["json", "jsonschema"] : ["cdr", "omgidl"];
    if (c.messageEncoding !== want[0] || s.encoding !== want[1])
      fail(`${where}: channel ${c.topic} is ${c.messageEncoding} with a ${s.encoding} schema, not ${want}`);
  }
}

function decoders(channels, schemas) {
  const out = new Map();
  for (const c of channels.values()) {
    const s = schemas.get(c.schemaId);
    const text = new TextDecoder().decode(s.data);
    if (c.messageEncoding === "cdr") {
      const reader = new MessageReader(s.name, parseIDL(text));
      out.set(c.id, (data) => reader.readMessage(data));
    } else {
      JSON.parse(text);  // the JSON Schema is JSON
      out.set(c.id, (data) => JSON.parse(new TextDecoder().decode(data)));
    }
  }
  return out;
}

function stateLine(s) {
  return JSON.stringify({
    episode: s.episode, tick: s.tick, phase: PHASES[s.phase] ?? String(s.phase),
    agents: Array.from(s.agents, (a) => ({ id: a.agent_id, role: a.role, x: a.x, y: a.y, group: a.group })),
  });
}

async function main() {
  const opts = args();
  const bytes = new Uint8Array(fs.readFileSync(opts.file));
  const { records, done, left } = streamRecords(bytes);
  const channels = new Map(), schemas = new Map();
  for (const r of records) {
    if (r.type === "Channel") channels.set(r.id, r);
    if (r.type === "Schema") schemas.set(r.id, r);
  }
  checkChannels(channels, schemas, "McapStreamReader");
  const decode = decoders(channels, schemas);
  const counts = new Map();
  const states = [];
  for (const r of records.filter((x) => x.type === "Message")) {
    const c = channels.get(r.channelId);
    let value;
    try {
      value = decode.get(r.channelId)(r.data);
    } catch (e) {
      fail(`message ${r.sequence} of ${c.topic} does not decode: ${e.message}`);
    }
    counts.set(c.topic, (counts.get(c.topic) ?? 0) + 1);
    if (c.topic === "pursuit/world/state") states.push(stateLine(value));
  }
  const total = [...counts.values()].reduce((a, b) => a + b, 0);
  if (opts.cut) {
    if (done) fail("the cut file reads as complete");
    // What is left is one record begun: its opcode and length say it goes past the end of the file.
    if (left >= 9) {
      const view = new DataView(bytes.buffer, bytes.byteLength - left);
      const length = view.getBigUint64(1, true);
      if (view.getUint8(0) === 0 || length <= BigInt(left - 9)) fail(`${left} bytes left that are no cut record`);
    }
    console.log(`mcap_check: cut file: ${total} messages read to the last complete record (${left} bytes of a cut one)`);
  } else {
    if (!done || left !== 0) fail(`the file does not end with its footer and magic (${left} bytes left)`);
    const size = BigInt(bytes.byteLength);
    const readable = { size: async () => size, read: async (o, n) => bytes.subarray(Number(o), Number(o + n)) };
    const indexed = await McapIndexedReader.Initialize({ readable });
    checkChannels(indexed.channelsById, indexed.schemasById, "McapIndexedReader");
    const stats = indexed.statistics;
    if (!stats || stats.messageCount !== BigInt(total))
      fail(`the statistics count ${stats?.messageCount} messages, the file has ${total}`);
    for (const [id, n] of stats.channelMessageCounts) {
      const topic = indexed.channelsById.get(id).topic;
      if (n !== BigInt(counts.get(topic) ?? 0)) fail(`the statistics count ${n} on ${topic}, the file has ${counts.get(topic) ?? 0}`);
    }
    console.log(`mcap_check: complete file: summary, statistics and ${total} messages agree`);
  }
  for (const t of TOPICS) console.log(`  ${t}: ${counts.get(t) ?? 0}`);
  fs.writeFileSync(opts.states, states.map((s) => s + "\n").join(""));
}

main().catch((e) => fail(e.stack ?? String(e)));
