// N pages of a view in one headless Chromium (npm's playwright-core, from tests/browser/node_modules), open
// until the run they follow is over: prints JSON {pages, fps: [per page], drawn: [frames per page], seconds}.
// A page's frame rate is the canvas redraws it made (window.pursuitView.framesDrawn) over the time from its
// first drawn state to the run's end.
// usage: node view_pages.js --url URL [--pages N] [--seconds S]
'use strict';
const {chromium} = require('playwright-core');

function option(name, fallback) {
  const i = process.argv.indexOf(name);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}
const url = option('--url');
const count = Number(option('--pages', '5'));
const seconds = Number(option('--seconds', '300'));

async function follow(page) {
  await page.goto(url);
  const deadline = Date.now() + seconds * 1000;
  let first = null;
  let start = 0;
  for (;;) {
    const v = await page.evaluate(() => window.pursuitView &&
        {drawn: window.pursuitView.framesDrawn, status: window.pursuitView.status,
         state: window.pursuitView.drawn});
    if (v && v.state && first === null) {
      first = v.drawn;
      start = Date.now();
    }
    if (v && first !== null && /over/.test(v.status))
      return {fps: (v.drawn - first) / ((Date.now() - start) / 1000), drawn: v.drawn - first,
              seconds: (Date.now() - start) / 1000};
    if (Date.now() > deadline) throw new Error(`the run was not over after ${seconds} s`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

(async () => {
  const browser = await chromium.launch({executablePath: '/usr/bin/chromium', args: ['--no-sandbox']});
  const pages = [];
  for (let k = 0; k < count; ++k) {
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    page.on('pageerror', (e) => console.error(`page ${k}: ${e}`));
    pages.push(page);
  }
  const results = await Promise.all(pages.map(follow));
  console.log(JSON.stringify({pages: count, fps: results.map((r) => r.fps), drawn: results.map((r) => r.drawn),
                              seconds: Math.max(...results.map((r) => r.seconds))}));
  await browser.close();
})().catch((e) => {
  console.error(`view_pages.js: ${e.message}`);
  process.exit(1);
});
