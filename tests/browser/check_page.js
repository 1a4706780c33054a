// Checks the live view's page at a URL in a headless browser: the map is drawn within 10 s, the tick
// advances, a page opened late catches up, no console errors or warnings on either page; samples what each
// page drew (window.pursuitView.drawn) every 50 ms into DIR/drawn.jsonl and DIR/late_drawn.jsonl and, with
// --trace, compares every sample with the trace line of its episode and tick. Screenshots DIR/page.png
// and DIR/late.png. Prints one summary line; exits 1 naming the failed checks (2 on bad arguments).
'use strict';

const fs = require('fs');
const path = require('path');
const { launch, openPage } = require('./browser');
const { parseOptions } = require('./options');
const { readTrace, compareDrawn } = require('./trace_compare');

const opts = parseOptions('check_page', {
  url: { kind: 'string', required: true, help: 'the page, e.g. http://127.0.0.1:8090/' },
  out: { kind: 'string', required: true, help: 'the folder for drawn.jsonl and the screenshots' },
  trace: { kind: 'string', help: "the run's trace.jsonl: every drawn state must equal its line" },
  'expect-run-over': { kind: 'flag', help: 'sample until the page says the run is over' },
  seconds: { kind: 'number', default: 10, min: 1, help: 'how long to sample without --expect-run-over' },
  'late-after': { kind: 'int', default: 20, min: 1, help: 'open the second page after this many ticks' },
  timeout: { kind: 'number', default: 120, min: 5, help: 'give up after this many seconds' },
  'expect-waiting': { kind: 'string',
    help: 'first the page must show this status (before any world), screenshot DIR/waiting.png, then ' +
      'create DIR/waiting.seen and give the map 10 s from then' },
});
const SAMPLE_MS = 50, MAP_S = 10, CATCH_UP_S = 5;

const failures = [];
const fail = (check, detail) => failures.push(`${check}: ${detail}`);
const order = (d) => (d ? d.episode * 1e9 + d.tick : -1);  // episodes, then ticks
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// What a page shows; `drawn` as a JSON string so that it is a copy of that instant.
const probe = (page) => page.evaluate(() => {
  const v = window.pursuitView;
  return v ? { drawn: JSON.stringify(v.drawn), framesDrawn: v.framesDrawn, connected: v.connected,
    status: v.status, statusKind: v.statusKind, runInfo: v.runInfo,
    shown: ['episode', 'tick'].map((id) => Number((document.getElementById(id) || {}).textContent)) } : null;
});

async function waitFor(what, seconds, condition) {
  const deadline = Date.now() + seconds * 1000;
  for (;;) {
    const value = await condition();
    if (value) return value;
    if (Date.now() > deadline) return null;
    await sleep(SAMPLE_MS);
  }
}

// One page's samples: written as they come, kept for the comparison with the trace.
class Sampler {
  constructor(file) { this.out = fs.openSync(file, 'w'); this.samples = []; this.last = null; }
  take(p) {
    if (!p || p.drawn === 'null' || p.drawn === this.last) return;
    this.last = p.drawn;
    fs.writeSync(this.out, p.drawn + '\n');
    this.samples.push(JSON.parse(p.drawn));
  }
  close() { fs.closeSync(this.out); }
}

async function run() {
  fs.mkdirSync(opts.out, { recursive: true });
  const browser = await launch();
  try {
    const first = await openPage(browser);
    await first.page.goto(opts.url);
    if (opts['expect-waiting'] && !(await sawWaiting(first.page))) return { browser };
    const started = Date.now();
    const shown = await waitFor('map', MAP_S, async () => {
      const p = await probe(first.page);
      return p && p.runInfo && p.framesDrawn > 0 ? p : null;
    });
    if (!shown) { fail('map-drawn', `no map drawn within ${MAP_S} s`); return { browser }; }
    const mapSeconds = (Date.now() - started) / 1000;
    const result = await sample(browser, first);
    return { browser, first, mapSeconds, ...result };
  } catch (e) {
    fail('browser', e.message.split('\n')[0]);
    return { browser };
  }
}

// The page says it waits (--expect-waiting TEXT) before any world: the screenshot, then DIR/waiting.seen
// for the caller, which starts the world.
async function sawWaiting(page) {
  const text = opts['expect-waiting'];
  const seen = await waitFor('waiting', 30, async () => {
    const p = await probe(page);
    const visible = await page.evaluate((t) => document.body.innerText.includes(t), text);
    return p && p.connected && visible ? p : null;  // shown on the page, not only in its model
  });
  if (!seen) {
    const p = await probe(page);
    fail('waiting', `the page did not show '${text}' within 30 s (it showed '${p ? p.status : 'nothing'}')`);
    return false;
  }
  await page.screenshot({ path: path.join(opts.out, 'waiting.png') });
  fs.writeFileSync(path.join(opts.out, 'waiting.seen'), seen.status + '\n');
  return true;
}

// Samples the first page until the run is over (or --seconds), opening the late page on the way.
async function sample(browser, first) {
  const mine = new Sampler(path.join(opts.out, 'drawn.jsonl'));
  const late = new Sampler(path.join(opts.out, 'late_drawn.jsonl'));
  const deadline = Date.now() + (opts['expect-run-over'] ? opts.timeout : opts.seconds) * 1000;
  let second = null, caughtUp = null, lateOpened = 0, over = false;
  const shown = [];  // the episode and tick the panel showed, as order() numbers
  while (Date.now() < deadline) {
    const [p, q] = await Promise.all([probe(first.page), second ? probe(second.page) : null]);
    mine.take(p);
    if (p && p.shown.every(Number.isInteger)) shown.push(p.shown[0] * 1e9 + p.shown[1]);
    late.take(q);
    if (p && p.statusKind === 'over') over = true;
    // Late: after some ticks, or once the run is over (then it must catch up with the final state).
    if (!second && mine.samples.length && (over || ticksSeen(mine) >= opts['late-after'])) {
      second = await openPage(browser);
      await second.page.goto(opts.url);
      lateOpened = Date.now();
      caughtUp = { target: order(JSON.parse(p.drawn)), seconds: null };
    }
    if (second && caughtUp.seconds === null && q && order(JSON.parse(q.drawn)) >= caughtUp.target)
      caughtUp.seconds = (Date.now() - lateOpened) / 1000;
    if (over && caughtUp.seconds !== null) break;
    await sleep(SAMPLE_MS);
  }
  mine.close();
  late.close();
  if (opts['expect-run-over'] && !over) fail('run-over', `the page did not show the run over within ${opts.timeout} s`);
  return { mine, late, second, caughtUp, over, shown };
}

// Distinct ticks seen so far (a new episode counts on).
function ticksSeen(s) {
  if (s.samples.length < 2) return 0;
  return order(s.samples[s.samples.length - 1]) - order(s.samples[0]) > 1e8 ? Infinity
    : s.samples[s.samples.length - 1].tick - s.samples[0].tick;
}

async function judge(r) {
  const { mine, late, second, caughtUp } = r;
  if (!mine.samples.length) fail('tick-advances', 'nothing was drawn with a state');
  else if (order(mine.samples[mine.samples.length - 1]) <= order(mine.samples[0]))
    fail('tick-advances', `the drawn tick stayed at episode ${mine.samples[0].episode} tick ${mine.samples[0].tick}`);
  if (r.shown.length < 2 || r.shown[r.shown.length - 1] <= r.shown[0])
    fail('tick-advances', `the panel's episode and tick did not advance (${r.shown.length} readings)`);
  if (!second) fail('late-page', `never opened: the run did not advance ${opts['late-after']} ticks`);
  else if (caughtUp.seconds === null || caughtUp.seconds > CATCH_UP_S) {
    const got = late.samples.length ? late.samples[late.samples.length - 1] : null;
    fail('late-page', `did not reach the first page's tick within ${CATCH_UP_S} s (it drew ` +
      `${got ? `episode ${got.episode} tick ${got.tick}` : 'nothing'})`);
  }
  await r.first.page.screenshot({ path: path.join(opts.out, 'page.png') });
  if (second) await second.page.screenshot({ path: path.join(opts.out, 'late.png') });
  for (const [name, p] of [['page', r.first], ['late page', second]])
    if (p && p.problems.length) fail('console', `${name}: ${p.problems.length} problem(s), the first: ${p.problems[0]}`);
  if (!opts.trace) return null;
  return compareWithTrace(mine.samples.concat(late.samples), r.over);
}

// The trace may be complete only once the run ends: read it at the end, again until every sampled tick
// has its line (or a few seconds pass).
async function compareWithTrace(samples, over) {
  let trace = null;
  const complete = await waitFor('trace', over ? 2 : CATCH_UP_S, async () => {
    trace = readTrace(opts.trace);
    return trace.ok && samples.every((s) => trace.lines.has(`${s.episode}:${s.tick}`));
  });
  if (!trace.ok) { fail('trace', trace.error); return 0; }
  const result = compareDrawn(samples, trace.lines);
  if (!complete) fail('trace', `${result.missing} sampled state(s) have no trace line, the first: ${result.firstMissing}`);
  if (result.mismatch) fail('trace', result.mismatch);
  return result.compared;
}

async function main() {
  const watchdog = setTimeout(() => {
    process.stdout.write(`check_page: FAILED timeout: still running after ${opts.timeout + 30} s\n`);
    process.exit(1);
  }, (opts.timeout + 30) * 1000);
  const r = await run();
  let compared = null;
  if (r.mine) compared = await judge(r);
  await r.browser.close();
  clearTimeout(watchdog);
  if (failures.length) {
    process.stdout.write(`check_page: FAILED ${failures.join('; ')}\n`);
    process.exit(1);
  }
  const a = r.mine.samples[0], b = r.mine.samples[r.mine.samples.length - 1];
  process.stdout.write(`check_page: ok — map drawn in ${r.mapSeconds.toFixed(1)} s; drew episode ${a.episode} ` +
    `tick ${a.tick} → episode ${b.episode} tick ${b.tick}${r.over ? ' (run over)' : ''}; ` +
    `${r.mine.samples.length} + ${r.late.samples.length} (late) states sampled; late page caught up in ` +
    `${r.caughtUp.seconds.toFixed(1)} s; ${compared === null ? 'no trace given' : `${compared} states compared with the trace`}; ` +
    'no console errors\n');
}

main().catch((e) => {
  process.stdout.write(`check_page: FAILED ${e.message.split('\n')[0]}\n`);
  process.exit(1);
});
