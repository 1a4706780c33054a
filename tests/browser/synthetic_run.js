// A synthetic run for the page: a grid with obstacles, pursuers that chase the evaders of their group,
// captures, task epochs, a lost agent, episodes and the run's end, and the frames of the page's protocol
// (view/include/pursuit/view/frames.hpp) built from them. Not the game of world/: only its shape on the
// wire, at any size, so the page can be developed and measured without a DDS run.
'use strict';

const TRAIL = 8;  // positions kept per agent (RunModel::kTrail)
const STEPS = [[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]];

// A small seeded generator (mulberry32), so a seed replays the same run.
function randomOf(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const hex16 = (n) => n.toString(16).padStart(16, '0');

// Obstacle rectangles until about `fraction` of the cells are taken; row-major, 1 = obstacle.
function makeObstacles(width, height, fraction, random) {
  const cells = new Uint8Array(width * height);
  const target = Math.floor(width * height * fraction);
  const side = Math.max(2, Math.floor(Math.min(width, height) / 12));
  let taken = 0;
  for (let guard = 0; taken < target && guard < 100000; ++guard) {
    const wall = random() < 0.4;
    const w = wall ? 1 + Math.floor(random() * side * 3) : 1 + Math.floor(random() * side);
    const h = wall ? 1 : 1 + Math.floor(random() * side);
    const [rw, rh] = random() < 0.5 ? [w, h] : [h, w];
    const x0 = Math.floor(random() * (width - rw)), y0 = Math.floor(random() * (height - rh));
    for (let y = y0; y < y0 + rh; ++y)
      for (let x = x0; x < x0 + rw; ++x)
        if (!cells[y * width + x]) { cells[y * width + x] = 1; ++taken; }
  }
  return cells;
}

// Run lengths over the row-major cells, starting with free cells: free, obstacle, free, ...
function runLengths(cells) {
  const runs = [];
  let value = 0, length = 0;
  for (const c of cells) {
    if (c === value) { ++length; continue; }
    runs.push(length);
    value = c;
    length = 1;
  }
  runs.push(length);
  return runs;
}

class SyntheticRun {
  // options: width, height, agents, evaders, seed, episodeTicks, loseAt (a tick of the run, 0: none)
  constructor(options) {
    this.o = options;
    this.random = randomOf(options.seed);
    this.cells = makeObstacles(options.width, options.height, 0.05, this.random);
    this.evaderIds = [];
    const pursuers = options.agents - options.evaders;
    const base = 100 * Math.ceil((pursuers + 1) / 100);
    for (let i = 0; i < options.evaders; ++i) this.evaderIds.push(base + i);
    this.pursuerIds = Array.from({ length: pursuers }, (_, i) => i);
    this.lost = new Set();
    this.losses = [];
    this.captureTimes = [];
    this.runTicks = 0;
    this.episode = 0;
    this.epochNumber = 0;
    this.over = false;
  }

  runInfo() {
    const o = this.o;
    return {
      width: o.width, height: o.height, obstacles: runLengths(this.cells), scenario: o.scenario,
      seed: String(o.seed), coalition: 'yamam', planner: 'qlearning',
      scenario_digest: hex16(0x9e3779b97f4a7c15n ^ BigInt(o.width * 65536 + o.height)),
      run_id: hex16(BigInt(o.seed) * 0x100000001b3n & 0xffffffffffffffffn),
    };
  }

  free(x, y) {
    const { width, height } = this.o;
    return x >= 0 && y >= 0 && x < width && y < height && !this.cells[y * width + x];
  }

  // A new episode: every agent not lost on a free cell of its own, tick 0, a new task epoch.
  beginEpisode() {
    ++this.episode;
    this.tick = 0;
    this.phase = 'running';
    this.captures = [];
    this.omegaSeries = [];
    this.trails = new Map();
    this.agents = new Map();
    const taken = new Set();
    const place = (id, role) => {
      for (;;) {
        const x = Math.floor(this.random() * this.o.width), y = Math.floor(this.random() * this.o.height);
        if (!this.free(x, y) || taken.has(y * this.o.width + x)) continue;
        taken.add(y * this.o.width + x);
        this.agents.set(id, { id, role, x, y, group: -1, omega: 0 });
        return;
      }
    };
    for (const id of this.pursuerIds) if (!this.lost.has(id)) place(id, 0);
    for (const id of this.evaderIds) place(id, 1);
    this.beginEpoch();
  }

  evaders() { return [...this.agents.values()].filter((a) => a.role === 1); }
  pursuers() { return [...this.agents.values()].filter((a) => a.role === 0); }

  // A task epoch: each evader on the grid gets its nearest free pursuers, the others are spare.
  beginEpoch() {
    ++this.epochNumber;
    const evaders = this.evaders();
    const pursuers = this.pursuers();
    for (const p of pursuers) p.group = -1;
    const required = Math.max(2, Math.min(4, Math.floor(pursuers.length / Math.max(1, evaders.length))));
    let tsd = 0;
    for (const e of evaders) {
      const near = pursuers.filter((p) => p.group === -1)
        .sort((a, b) => dist(a, e) - dist(b, e)).slice(0, required);
      for (const p of near) { p.group = e.id; tsd += 1 / (1 + dist(p, e)); }
    }
    this.epoch = {
      number: this.epochNumber, start_tick: this.tick, decided: false, tsd: round(tsd, 4),
      rounds: 1 + Math.floor(this.random() * 3), deliveries: pursuers.length, latency_ms: null,
    };
  }

  occupied() { return new Set([...this.agents.values()].map((a) => a.y * this.o.width + a.x)); }

  // One agent's step: toward `target` (the free neighbour nearest to it) or a random one.
  step(agent, target, occupied) {
    let options = STEPS.map(([dx, dy]) => [agent.x + dx, agent.y + dy])
      .filter(([x, y]) => this.free(x, y) && !occupied.has(y * this.o.width + x));
    if (target) options.sort((a, b) => dist({ x: a[0], y: a[1] }, target) - dist({ x: b[0], y: b[1] }, target));
    else options = options.sort(() => this.random() - 0.5);
    if (!options.length || (!target && this.random() < 0.3)) return;
    const chosen = target && this.random() < 0.15 ? options[Math.floor(this.random() * options.length)] : options[0];
    occupied.delete(agent.y * this.o.width + agent.x);
    [agent.x, agent.y] = chosen;
    occupied.add(agent.y * this.o.width + agent.x);
  }

  // An evader next to two pursuers or more is captured: it leaves the grid, its pursuers re-form.
  capture() {
    let captured = false;
    for (const e of this.evaders()) {
      const near = this.pursuers().filter((p) => dist(p, e) === 1).length;
      if (near < 2) continue;
      this.agents.delete(e.id);
      this.captures.push([e.id, e.x, e.y, this.tick]);
      captured = true;
    }
    return captured;
  }

  // Plays one tick of the run and returns the state frame to send, or null once the run is over.
  advance(ticksOfRun) {
    if (this.over) return null;
    if (this.episode === 0 || this.phase === 'episode_over') {
      if (this.episode > 0 && this.runTicks >= ticksOfRun) return this.endRun();
      this.beginEpisode();
      return this.stateFrame(null);
    }
    this.playTick();
    const over = this.evaders().length === 0 || this.tick >= this.o.episodeTicks || this.runTicks >= ticksOfRun;
    let captureTime = null;
    if (over) {
      this.phase = 'episode_over';
      captureTime = [this.episode, this.tick];
      this.captureTimes.push(captureTime);
    }
    return this.stateFrame(captureTime);
  }

  playTick() {
    ++this.tick;
    ++this.runTicks;
    const occupied = this.occupied();
    for (const a of this.agents.values()) {
      const target = a.role === 0 && a.group >= 0 ? this.agents.get(a.group) : null;
      if (a.role === 1 && this.random() < 0.5) continue;
      this.step(a, target, occupied);
      if (a.role === 0) a.omega = target ? round(1 / (1 + dist(a, target) / 8), 3) : 0;
    }
    if (this.o.loseAt > 0 && this.runTicks === this.o.loseAt && this.agents.has(1)) {
      this.agents.delete(1);
      this.lost.add(1);
      this.losses.push([1, this.episode, this.tick]);
    }
    const captured = this.capture();
    if (captured || this.tick - this.epoch.start_tick >= 60) this.beginEpoch();
    else if (!this.epoch.decided && this.tick - this.epoch.start_tick >= 2) {
      this.epoch.decided = true;
      this.epoch.latency_ms = round(2 + this.random() * 10, 2);
    }
  }

  endRun() {
    this.over = true;
    this.phase = 'run_over';
    return this.stateFrame(null);
  }

  // The state frame of the current tick; also keeps the trails and the Ω series a snapshot sends.
  stateFrame(captureTime) {
    const agents = [...this.agents.values()].sort((a, b) => a.id - b.id);
    const pursuers = agents.filter((a) => a.role === 0);
    const mean = pursuers.length ? pursuers.reduce((s, p) => s + p.omega, 0) / pursuers.length : 0;
    const omegaPoint = this.phase === 'run_over' ? null : [this.tick, round(mean, 4)];
    if (omegaPoint) this.omegaSeries.push(omegaPoint);
    for (const id of [...this.trails.keys()]) if (!this.agents.has(id)) this.trails.delete(id);
    for (const a of agents) {
      const trail = this.trails.get(a.id) || [];
      trail.push([a.x, a.y]);
      if (trail.length > TRAIL) trail.shift();
      this.trails.set(a.id, trail);
    }
    this.state = {
      episode: this.episode, tick: this.tick, task_epoch: this.epoch.number,
      digest: hex16(BigInt(this.episode) * 0x1000193n + BigInt(this.tick)), phase: this.phase,
      agents: agents.map((a) => [a.id, a.role, a.x, a.y, a.role === 0 ? a.group : -1]),
      epoch: { ...this.epoch }, omega: pursuers.map((p) => [p.id, p.omega]),
    };
    this.meanOmega = round(mean, 4);
    return { type: 'state', ...this.state, captures: this.captures.slice(), losses: this.losses.slice(),
      omega_point: omegaPoint, capture_time: captureTime };
  }

  // The snapshot's parts that come from the run (the server adds source, where, controls, status, paper).
  snapshotParts() {
    if (!this.state) {
      return { state: null, trails: [], captures: [], losses: [], series: { capture_times: [], omega: [] } };
    }
    return {
      state: this.state, trails: [...this.trails.entries()], captures: this.captures.slice(),
      losses: this.losses.slice(),
      series: { capture_times: this.captureTimes.slice(), omega: this.omegaSeries.slice() },
    };
  }

  // The trace line of the latest state, as the world's trace.jsonl has it.
  traceLine() {
    const s = this.state;
    return JSON.stringify({ episode: s.episode, tick: s.tick, task_epoch: s.task_epoch, omega: this.meanOmega,
      reward: 0, evader_utility: 0, agents: s.agents });
  }
}

function dist(a, b) { return Math.abs(a.x - b.x) + Math.abs(a.y - b.y); }
function round(v, digits) { const f = 10 ** digits; return Math.round(v * f) / f; }

module.exports = { SyntheticRun, runLengths, randomOf };
