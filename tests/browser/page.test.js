// The page's handling of the protocol (view/include/pursuit/view/frames.hpp), frame by frame: a scripted
// server sends exactly the frames of each case and the tests read window.pursuitView and the page itself.
// Run: node --test (in tests/browser).
'use strict';

const assert = require('node:assert/strict');
const fs = require('fs');
const http = require('http');
const path = require('path');
const { test, before, after } = require('node:test');
const { WebSocketServer } = require('ws');
const { launch, openPage } = require('./browser');

const PAGE = path.join(__dirname, '../../view/web/index.html');
const DEADLINE_MS = 5000;

// A server that serves the page and hands each WebSocket to the test; `refuse` answers upgrades with 503.
function scriptedServer() {
  const s = { connections: [], waiters: [], refuse: false, attempts: [] };
  s.http = http.createServer((req, res) => {
    res.writeHead(200, { 'content-type': 'text/html; charset=utf-8' }).end(fs.readFileSync(PAGE));
  });
  const wss = new WebSocketServer({ noServer: true });
  s.http.on('upgrade', (req, socket, head) => {
    s.attempts.push(Date.now());
    if (s.refuse) { socket.end('HTTP/1.1 503 Service Unavailable\r\ncontent-length: 0\r\n\r\n'); return; }
    wss.handleUpgrade(req, socket, head, (ws) => {
      const c = { ws, messages: [], send: (f) => ws.send(JSON.stringify(f)) };
      ws.on('message', (d) => c.messages.push(JSON.parse(String(d))));
      s.connections.push(c);
      s.waiters.splice(0).forEach((w) => w(c));
    });
  });
  s.next = () => new Promise((resolve) => s.waiters.push(resolve));
  return s;
}

// Waits for `f` (run in the page) to return something truthy; fails the test with `what` at the deadline.
async function until(page, what, f, arg) {
  try {
    return await (await page.waitForFunction(f, arg, { timeout: DEADLINE_MS, polling: 20 })).jsonValue();
  } catch (e) {
    throw new Error(`${what}: not within ${DEADLINE_MS} ms`);
  }
}

const RUN = { width: 20, height: 10, obstacles: [25, 3, 172], scenario: 'tiny', seed: '11', coalition: 'agr',
  planner: 'shortest', scenario_digest: '00000000000000ab', run_id: '00000000000000cd' };
const EPOCH = { number: 1, start_tick: 0, decided: true, tsd: 0.5, rounds: 2, deliveries: 3, latency_ms: 4.25 };
const state = (tick, extra = {}) => ({
  type: 'state', episode: 1, tick, task_epoch: 1, digest: '0000000000000001', phase: 'running',
  agents: [[0, 0, tick % 20, 1, 100], [1, 0, 3, 4, -1], [100, 1, 9, 9, -1]], epoch: EPOCH, omega: [[0, 0.5], [1, 0]],
  captures: [], losses: [], omega_point: [tick, 0.25], capture_time: null, ...extra,
});
const snapshot = (extra = {}) => ({
  type: 'snapshot', source: 'dds', where: 'domain 3', controls: false,
  status: { status: 'waiting', text: 'waiting for a world on domain 3' }, run: null, state: null, trails: [],
  captures: [], losses: [], series: { capture_times: [], omega: [] }, paper: { yamam: 80, agr: 120 }, ...extra,
});
const drawnOf = (s) => ({ episode: s.episode, tick: s.tick,
  agents: s.agents.map(([id, role, x, y, group]) => ({ id, role, x, y, group })) });

let browser, server, base;
before(async () => {
  server = scriptedServer();
  await new Promise((r) => server.http.listen(0, '127.0.0.1', r));
  base = `http://127.0.0.1:${server.http.address().port}/`;
  browser = await launch();
});
after(async () => {
  await browser.close();
  server.http.closeAllConnections();
  await new Promise((r) => server.http.close(r));
});

// A fresh page and its connection.
async function connected(frame = snapshot()) {
  const next = server.next();
  const p = await openPage(browser);
  await p.page.goto(base);
  p.conn = await next;
  p.conn.send(frame);
  return p;
}

test('a snapshot without a run: the status shown, nothing drawn', async () => {
  const { page, problems } = await connected();
  await until(page, 'the status', () => window.pursuitView.status === 'waiting for a world on domain 3');
  const v = await page.evaluate(() => window.pursuitView);
  assert.equal(v.connected, true);
  assert.equal(v.runInfo, null);
  assert.equal(v.drawn, null);
  assert.equal(v.framesDrawn, 0);
  await until(page, 'the status shown',
    () => document.getElementById('statusText').textContent === 'waiting for a world on domain 3');
  assert.equal(await page.isVisible('#banner'), false);
  assert.deepEqual(problems, []);
  await page.context().close();
});

test('a run frame draws the map; a state draws exactly its agents; the panel shows them', async () => {
  const { page, conn, problems } = await connected();
  conn.send({ type: 'run', ...RUN });
  await until(page, 'the map', () => window.pursuitView.runInfo && window.pursuitView.framesDrawn > 0);
  const info = await page.evaluate(() => window.pursuitView.runInfo);
  assert.equal(info.width, 20);
  assert.equal(info.obstacles, 3);  // run lengths 25 free, 3 obstacles, 172 free
  assert.equal(info.coalition, 'agr');
  const s = state(5);
  conn.send(s);
  await until(page, 'the state drawn', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 5);
  assert.deepEqual(await page.evaluate(() => window.pursuitView.drawn), drawnOf(s));
  await until(page, 'the panel', () => document.getElementById('tick').textContent === '5');
  assert.equal(await page.textContent('#latency'), '4.3 ms');
  assert.equal(await page.textContent('#tsd'), '0.500');
  await until(page, 'the coalition', () => document.querySelectorAll('#teams .team').length === 2);
  assert.match(await page.textContent('#teams'), /evader 100\s*0\s*0\.50.*spare\s*1\s*0\.00/s);
  assert.deepEqual(problems, []);
  await page.context().close();
});

test('a burst of states costs one draw or two, and the last one is what is drawn', async () => {
  const { page, conn, problems } = await connected(snapshot({ run: RUN, state: state(1) }));
  await until(page, 'the snapshot drawn', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 1);
  const before = await page.evaluate(() => window.pursuitView.framesDrawn);
  const last = state(60);
  for (let t = 2; t < 60; ++t) conn.send(state(t));
  conn.send(last);
  await until(page, 'the last state', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 60);
  const v = await page.evaluate(() => window.pursuitView);
  assert.deepEqual(v.drawn, drawnOf(last));
  assert.ok(v.framesDrawn - before <= 3, `59 states took ${v.framesDrawn - before} draws`);
  assert.ok(v.framesReceived >= 60);
  assert.deepEqual(problems, []);
  await page.context().close();
});

test('trails of at most 8 positions, the series of the plots, and a new episode resetting Ω and trails', async () => {
  const { page, conn, problems } = await connected(snapshot({
    run: RUN, state: state(2), trails: [[0, [[0, 1], [1, 1], [2, 1]]], [100, [[9, 9]]]],
    series: { capture_times: [[1, 40], [2, 35]], omega: [[1, 0.2], [2, 0.3]] },
  }));
  await until(page, 'the snapshot drawn', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 2);
  let m = await page.evaluate(() => window.pursuitView.inspect());
  assert.deepEqual(m.trails, { 0: 3, 100: 1 });
  assert.equal(m.omega.length, 2);
  for (let t = 3; t <= 12; ++t) conn.send(state(t));
  await until(page, 'tick 12', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 12);
  m = await page.evaluate(() => window.pursuitView.inspect());
  assert.deepEqual(m.trails, { 0: 8, 1: 8, 100: 8 });
  assert.deepEqual(m.omega.map((p) => p[0]), [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]);
  conn.send(state(13, { phase: 'episode_over', capture_time: [3, 13], omega_point: [13, 0.5] }));
  conn.send(state(0, { episode: 2, omega_point: [0, 0.1] }));
  await until(page, 'episode 2', () => window.pursuitView.drawn && window.pursuitView.drawn.episode === 2);
  m = await page.evaluate(() => window.pursuitView.inspect());
  assert.deepEqual(m.captureTimes, [[1, 40], [2, 35], [3, 13]]);
  assert.deepEqual(m.omega, [[0, 0.1]]);
  assert.deepEqual(m.trails, { 0: 1, 1: 1, 100: 1 });
  assert.deepEqual(problems, []);
  await page.context().close();
});

test('a new run forgets the old one: the new map, nothing drawn on it', async () => {
  const { page, conn, problems } = await connected(snapshot({ run: RUN, state: state(3) }));
  await until(page, 'the snapshot drawn', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 3);
  conn.send({ type: 'run', ...RUN, width: 30, run_id: '00000000000000ef', obstacles: [300] });
  await until(page, 'the new map', () => window.pursuitView.runInfo.width === 30 && window.pursuitView.drawn === null);
  await until(page, 'no tick shown', () => document.getElementById('tick').textContent === '—');
  conn.send({ type: 'status', status: 'over', text: 'run over' });
  await until(page, 'the status', () => window.pursuitView.status === 'run over');
  await until(page, 'the status shown', () => document.getElementById('statusText').className === 'over');
  assert.equal(await page.textContent('#statusText'), 'run over');
  assert.deepEqual(problems, []);
  await page.context().close();
});

test('a closed connection: the banner, a reconnection within 2 s, and the snapshot taken again', async () => {
  const { page, conn } = await connected(snapshot({ run: RUN, state: state(7) }));
  await until(page, 'the snapshot drawn', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 7);
  const next = server.next();
  const closed = Date.now();
  conn.ws.terminate();
  await until(page, 'disconnected', () => !window.pursuitView.connected);
  assert.equal(await page.isVisible('#banner'), true);
  assert.equal(await page.textContent('#banner'), 'disconnected — reconnecting');
  const again = await next;
  assert.ok(Date.now() - closed < 2500, `reconnected after ${Date.now() - closed} ms`);
  const s = state(77, { episode: 2 });
  again.send(snapshot({ run: RUN, state: s, status: { status: 'running', text: 'running' } }));
  await until(page, 'the new snapshot drawn', () => window.pursuitView.drawn && window.pursuitView.drawn.tick === 77);
  assert.deepEqual(await page.evaluate(() => window.pursuitView.drawn), drawnOf(s));
  assert.equal(await page.isVisible('#banner'), false);
  assert.equal(await page.evaluate(() => window.pursuitView.connected), true);
  await page.context().close();
});

test('while the server refuses, the page retries with a backoff of at most 2 s', async () => {
  const { page, conn } = await connected();
  server.refuse = true;
  server.attempts = [];
  conn.ws.terminate();
  await until(page, 'disconnected', () => !window.pursuitView.connected);
  const deadline = Date.now() + 9000;
  while (server.attempts.length < 6 && Date.now() < deadline) await new Promise((r) => setTimeout(r, 50));
  server.refuse = false;
  const gaps = server.attempts.slice(1).map((t, i) => t - server.attempts[i]);
  assert.ok(server.attempts.length >= 6, `only ${server.attempts.length} attempts in 9 s`);
  assert.ok(Math.max(...gaps) <= 2300, `gaps ${gaps.join(', ')} ms`);
  const next = server.next();
  (await next).send(snapshot());
  await until(page, 'connected again', () => window.pursuitView.connected);
  await page.context().close();
});

test('replay controls: shown only when the snapshot says so, each sends its op', async () => {
  const live = await connected(snapshot({ run: RUN }));
  await until(live.page, 'the map', () => window.pursuitView.runInfo !== null);
  assert.equal(await live.page.isVisible('#controls'), false);
  await live.page.context().close();
  const { page, conn, problems } = await connected(snapshot({ run: RUN, source: 'replay', controls: true }));
  await until(page, 'the controls', () => !document.getElementById('controls').hidden);
  await page.click('#pause');
  await page.click('#play');
  await page.click('#step');
  await page.selectOption('#speed', '2');
  const deadline = Date.now() + DEADLINE_MS;
  while (conn.messages.length < 4 && Date.now() < deadline) await new Promise((r) => setTimeout(r, 20));
  assert.deepEqual(conn.messages, [{ op: 'pause' }, { op: 'play' }, { op: 'step' }, { op: 'speed', value: 2 }]);
  await until(page, 'the mode shown', () => document.getElementById('mode').textContent === 'replay');
  assert.deepEqual(problems, []);
  await page.context().close();
});
