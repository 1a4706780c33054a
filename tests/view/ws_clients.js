// N WebSocket clients on a view's /ws at once (npm's `ws`, from tests/browser/node_modules): each reads the
// frames until the run is over; client 0 leaves after 30 frames, client 1 stops reading for 3 s. Every other
// client must see the run's end, and the first frame of each must be a snapshot.
// usage: node ws_clients.js --url ws://HOST:PORT/ws [--clients N] [--seconds S]
'use strict';
const WebSocket = require('ws');

function option(name, fallback) {
  const i = process.argv.indexOf(name);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}
const url = option('--url');
const count = Number(option('--clients', '20'));
const seconds = Number(option('--seconds', '120'));
if (!url) {
  console.error('ws_clients.js: --url is required');
  process.exit(2);
}

function client(k) {
  return new Promise((resolve) => {
    const c = {k, frames: 0, snapshots: 0, firstType: null, over: false, error: null, left: false};
    const connect = () => {
      const ws = new WebSocket(url);
      ws.on('message', (data) => {
        const frame = JSON.parse(data.toString());
        if (c.firstType === null) c.firstType = frame.type;
        c.frames += 1;
        if (frame.type === 'snapshot') c.snapshots += 1;
        const status = frame.type === 'snapshot' ? frame.status.status : frame.status;
        if ((frame.type === 'state' && frame.phase === 'run_over') || status === 'over') {
          c.over = true;
          ws.close();
        }
        if (k === 0 && c.frames === 30) {
          c.left = true;
          ws.terminate();  // gone mid-stream, without a close handshake
        }
        if (k === 1 && c.frames === 20) {
          ws._socket.pause();
          setTimeout(() => ws._socket.resume(), 3000);
        }
      });
      ws.on('error', (e) => {
        if (c.frames === 0 && !c.over) setTimeout(connect, 100);  // the server not up yet
        else c.error = String(e);
      });
      ws.on('close', () => {
        if (c.over || c.left || c.error) resolve(c);
      });
    };
    connect();
    setTimeout(() => resolve(c), seconds * 1000);
  });
}

Promise.all(Array.from({length: count}, (_, k) => client(k))).then((clients) => {
  const bad = clients.filter((c) => !c.left && (!c.over || c.firstType !== 'snapshot' || c.error));
  for (const c of clients)
    console.log(`client ${c.k}: ${c.frames} frames, ${c.snapshots} snapshots, first ${c.firstType}` +
                `${c.left ? ', left mid-stream' : ''}${c.over ? ', saw the run over' : ''}` +
                `${c.error ? ', error ' + c.error : ''}`);
  if (bad.length > 0) {
    console.error(`ws_clients.js: ${bad.length} clients did not follow the run to its end`);
    process.exit(1);
  }
  console.log(`ws_clients.js: ${count} clients, every one that stayed saw the run to its end`);
  process.exit(0);
});
