// The frame rate the page actually renders: window.pursuitView.framesDrawn over --seconds (10) in a
// headless browser at 1280×800, once the map is drawn. Prints JSON {fps, framesDrawn, seconds, ...}:
// also the frames received per second (the page draws at most once per animation frame, and only when
// something changed, so fps ≤ min(display rate, states per second)) and the mean time of one draw.
'use strict';

const { launch, openPage } = require('./browser');
const { parseOptions } = require('./options');

const opts = parseOptions('fps', {
  url: { kind: 'string', required: true, help: 'the page, e.g. http://127.0.0.1:8090/' },
  seconds: { kind: 'number', default: 10, min: 1, max: 600, help: 'how long to count' },
  width: { kind: 'int', default: 1280, min: 200, help: 'viewport width' },
  height: { kind: 'int', default: 800, min: 200, help: 'viewport height' },
});

const counters = (page) => page.evaluate(() => {
  const v = window.pursuitView;
  return v ? { drawn: v.framesDrawn, received: v.framesReceived, ready: !!v.runInfo && v.framesDrawn > 0,
    drawMs: v.drawMs } : { ready: false };
});

async function main() {
  const browser = await launch();
  const watchdog = setTimeout(() => { process.stderr.write('fps: no result in time\n'); process.exit(1); },
    (opts.seconds + 60) * 1000);
  try {
    const { page, problems } = await openPage(browser, { width: opts.width, height: opts.height });
    await page.goto(opts.url);
    await page.waitForFunction(() => window.pursuitView && window.pursuitView.runInfo &&
      window.pursuitView.framesDrawn > 0, null, { timeout: 10000, polling: 50 });
    const a = await counters(page), t0 = Date.now();
    await page.waitForTimeout(opts.seconds * 1000);  // the measurement's window, not a wait for a condition
    const b = await counters(page), seconds = (Date.now() - t0) / 1000;
    const framesDrawn = b.drawn - a.drawn;
    process.stdout.write(JSON.stringify({
      fps: +(framesDrawn / seconds).toFixed(1), framesDrawn, seconds: +seconds.toFixed(2),
      framesReceivedPerSecond: +((b.received - a.received) / seconds).toFixed(1), drawMs: +b.drawMs.toFixed(2),
      viewport: `${opts.width}x${opts.height}`, problems: problems.length,
    }) + '\n');
  } finally {
    clearTimeout(watchdog);
    await browser.close();
  }
}

main().catch((e) => {
  process.stderr.write(`fps: ${e.message.split('\n')[0]}\n`);
  process.exit(1);
});
