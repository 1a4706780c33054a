// The headless browser of the page checks: Debian's chromium driven by playwright-core, and pages that
// record their console errors and warnings and their uncaught errors.
'use strict';

const { chromium } = require('playwright-core');

const EXECUTABLE = process.env.PURSUIT_CHROMIUM || '/usr/bin/chromium';

async function launch() {
  return chromium.launch({
    executablePath: EXECUTABLE,
    headless: true,
    // As root there is no sandbox; the GPU flags keep headless rendering on the same software path everywhere.
    args: ['--no-sandbox', '--disable-gpu-sandbox', '--disable-dev-shm-usage'],
  });
}

// A page of its own context (viewport in CSS pixels); `problems` collects what the page reported wrong.
async function openPage(browser, viewport = { width: 1280, height: 800 }) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') problems.push(`console ${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  return { page, problems };
}

module.exports = { launch, openPage };
