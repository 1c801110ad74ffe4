// The studio's "as fast as possible" mode against a plain `ship-cosim run`, side by side in
// one run: a 10 h (36 000 s) run of B6-2, first as a whole `ship-cosim run` process, then in
// the studio's page in Debian's Chromium (headless, driven by playwright-core), from Play to
// the state `done`. Prints a Markdown table of the wall times, the real-time factors and how
// often the page redrew.
//
//     node scripts/bench_studio.mjs [--repeat 3]
//
// The stop time of 36 000 s is typed into the page's stop-time field before the system is
// picked, as a user would; everything is the page as a user has it: its socket, its drawing.
//
// The CLI run replays experiments/b6-2/scenario.json (f1 = 0.3 at 20 s, f2 = 0.3 at 80 s);
// the studio run has no events (the page loads a system with an empty event list).
//
// Redraws: the ship view's `data-draws` counter (src/studio/web/src/shipview.js), which
// counts the draws that had new data, read before Play and after `done`. The page does not
// expose a count of its own animation frames, so an rAF loop installed here counts the
// browser's animation frames, and those in which the page's simulated time (#progress
// data-time) had changed since the previous one.
//
// Environment: SHIP_COSIM (the binary; default target/release/ship-cosim),
// STUDIO_EXPERIMENTS (the folder of systems; default experiments/), CHROMIUM (default
// /usr/bin/chromium).

import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import { join } from 'node:path';
import {
  BIN, CHROMIUM, CHROMIUM_OPTIONS, EXPERIMENTS, chromium, root, startServer, stopProcess,
} from '../tests/studio/harness.mjs';

const SYSTEM = 'b6-2';
const STOP = 36_000;
const RUN_TIMEOUT_MS = 900_000;

function parseArgs(argv) {
  let repeat = 1;
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const m = a.match(/^--repeat(?:=(.*))?$/);
    if (m) {
      const v = m[1] ?? argv[++i];
      repeat = Number(v);
      if (!Number.isInteger(repeat) || repeat < 1) throw new Error(`--repeat wants a whole number above 0, not ${v}`);
    } else if (a === '--help' || a === '-h') {
      console.log('usage: node scripts/bench_studio.mjs [--repeat N]');
      process.exit(0);
    } else {
      throw new Error(`unknown argument ${a} (usage: node scripts/bench_studio.mjs [--repeat N])`);
    }
  }
  return { repeat };
}

// ---- the CLI -----------------------------------------------------------------------------

/** Runs `ship-cosim run` for B6-2 to STOP as a whole process; resolves with its wall time, s. */
function cliRun(output) {
  const args = ['run', join(EXPERIMENTS, SYSTEM), '--scenario', join(EXPERIMENTS, SYSTEM, 'scenario.json'),
    '--stop', String(STOP), '--output', output];
  return new Promise((resolvePromise, reject) => {
    const started = process.hrtime.bigint();
    const child = spawn(BIN, args, { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    child.stdout.setEncoding('utf8');
    child.stderr.setEncoding('utf8');
    child.stdout.on('data', (c) => { out += c; });
    child.stderr.on('data', (c) => { out += c; });
    child.on('error', (err) => reject(new Error(`cannot start ${BIN}: ${err.message}`)));
    child.on('exit', (code, signal) => {
      const wall = Number(process.hrtime.bigint() - started) / 1e9;
      if (code === 0) resolvePromise(wall);
      else reject(new Error(`ship-cosim run failed (${code ?? signal}):\n${out}`));
    });
  });
}

// ---- the browser -------------------------------------------------------------------------

/** Closes the browser (a BrowserServer, whose process we hold); if it does not close
 * within 10 s, kills its process by pid. */
async function stopBrowser(browserServer, browser) {
  if (browser) await browser.close().catch(() => {});
  if (!browserServer) return;
  const proc = browserServer.process();
  const closed = browserServer.close().then(() => 'closed', () => 'failed');
  const timeout = new Promise((r) => setTimeout(() => r('timeout'), 10_000));
  if ((await Promise.race([closed, timeout])) !== 'closed') await stopProcess(proc);
}

// ---- the page ----------------------------------------------------------------------------

/** One studio run in a fresh page (a new session): Play at "max" to done. */
async function studioRun(browser, url) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 1 });
  const pageErrors = [];
  try {
    const page = await context.newPage();
    page.setDefaultTimeout(30_000);
    page.on('pageerror', (err) => pageErrors.push(err.message));
    await page.goto(url);
    await page.waitForSelector('body[data-session="ready"]');
    await page.fill('#stop-input', String(STOP));
    await page.selectOption('#system-select', SYSTEM);
    await page.waitForSelector(`body[data-system="${SYSTEM}"]`);
    await page.waitForFunction(() => document.querySelector('#progress').dataset.state === 'paused');
    const stop = Number(await page.$eval('#progress', (e) => e.dataset.stop));
    if (stop !== STOP) throw new Error(`the page loaded ${SYSTEM} with stop ${stop} s, not ${STOP} s`);
    const start = Number(await page.$eval('#progress', (e) => e.dataset.time));

    await page.selectOption('#speed-select', 'max');
    // The speed reply (a frame with speed "max") before Play, so that Play runs at max.
    await page.waitForFunction(() => document.querySelector('#speed-select').value === 'max');

    // Instruments: the moment Play is clicked, the moment the state becomes done, the ship
    // view's draws at both, and an rAF loop counting the browser's frames in between.
    await page.evaluate(() => {
      const progress = document.querySelector('#progress');
      const canvas = document.querySelector('#ship-view');
      const b = {
        t0: null, t1: null, draws0: null, drawsAtDone: null,
        raf: 0, rafNew: 0, lastTime: progress.dataset.time,
      };
      window.__bench = b;
      document.querySelector('#btn-play').addEventListener('click', () => {
        b.t0 = performance.now();
        b.draws0 = Number(canvas.dataset.draws || 0);
        b.lastTime = progress.dataset.time;
        const tick = () => {
          if (b.t1 !== null) return;
          b.raf += 1;
          const t = progress.dataset.time;
          if (t !== b.lastTime) {
            b.rafNew += 1;
            b.lastTime = t;
          }
          requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      }, { capture: true, once: true });
      new MutationObserver((_, obs) => {
        if (b.t0 !== null && ['done', 'failed'].includes(progress.dataset.state)) {
          b.t1 = performance.now();
          b.drawsAtDone = Number(canvas.dataset.draws || 0);
          b.state = progress.dataset.state;
          obs.disconnect();
        }
      }).observe(progress, { attributes: true, attributeFilter: ['data-state'] });
    });

    await page.click('#btn-play');
    await page.waitForFunction(() => window.__bench.t1 !== null, null, { timeout: RUN_TIMEOUT_MS, polling: 100 });
    // The done frame is drawn on the next animation frame.
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const b = await page.evaluate(() => ({
      ...window.__bench,
      drawsFinal: Number(document.querySelector('#ship-view').dataset.draws || 0),
      time: Number(document.querySelector('#progress').dataset.time),
      errors: Array.from(document.querySelectorAll('#errors .error-text'), (e) => e.textContent),
    }));
    if (b.state !== 'done') throw new Error(`the run ended ${b.state}: ${b.errors.join('; ')}`);
    if (b.time !== STOP) throw new Error(`the run ended at ${b.time} s, not ${STOP} s`);
    if (pageErrors.length) throw new Error(`script errors in the page: ${pageErrors.join('; ')}`);
    const wall = (b.t1 - b.t0) / 1000;
    return {
      wall,
      simulated: b.time - start,
      draws: b.drawsFinal - b.draws0,
      raf: b.raf,
      rafNew: b.rafNew,
    };
  } finally {
    await context.close().catch(() => {});
  }
}

// ---- the table ---------------------------------------------------------------------------

const fmt = (x, digits) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(digits) : '–');
const fmtInt = (x) => (typeof x === 'number' && Number.isFinite(x) ? Math.round(x).toLocaleString('en-US') : '–');

function printTable(rows) {
  const cpus = os.cpus();
  console.log(`\nB6-2 to t = ${STOP} s; machine: ${cpus[0]?.model ?? 'unknown CPU'}, ${cpus.length} cores (${os.platform()} ${os.release()}), Node ${process.version}, ${CHROMIUM}\n`);
  console.log('| run | wall time (s) | real-time factor | page redraws per second (ship view `data-draws`) | browser animation frames per second | animation frames with a new time per second |');
  console.log('|---|---:|---:|---:|---:|---:|');
  for (const r of rows) {
    console.log(`| ${r.name} | ${fmt(r.wall, 3)} | ${fmtInt(r.rtf)} | ${fmt(r.drawsPerS, 1)} | ${fmt(r.rafPerS, 1)} | ${fmt(r.rafNewPerS, 1)} |`);
  }
}

// ---- main --------------------------------------------------------------------------------

async function main() {
  const { repeat } = parseArgs(process.argv.slice(2));
  if (!existsSync(BIN)) throw new Error(`no ship-cosim binary at ${BIN} (build it with cargo build --release, or set SHIP_COSIM)`);
  if (!existsSync(CHROMIUM)) throw new Error(`no Chromium at ${CHROMIUM} (apt-get install chromium, or set CHROMIUM)`);

  const tmp = mkdtempSync(join(os.tmpdir(), 'bench-studio-'));
  let server;
  let browserServer;
  let browser;
  // Each step on its own, so that one failing never leaves the others running.
  const cleanup = async () => {
    try { await stopBrowser(browserServer, browser); } catch (err) { console.error(`closing the browser: ${err}`); }
    browserServer = undefined;
    browser = undefined;
    try { await stopProcess(server?.child); } catch (err) { console.error(`stopping the server: ${err}`); }
    server = undefined;
    rmSync(tmp, { recursive: true, force: true });
  };
  const onSignal = (sig) => {
    cleanup().finally(() => process.exit(sig === 'SIGINT' ? 130 : 143));
  };
  process.once('SIGINT', onSignal);
  process.once('SIGTERM', onSignal);

  const rows = [];
  try {
    server = await startServer();
    // A browser server, so that its process (and pid) is ours to end.
    browserServer = await chromium.launchServer(CHROMIUM_OPTIONS);
    browser = await chromium.connect(browserServer.wsEndpoint());
    for (let k = 1; k <= repeat; k++) {
      process.stderr.write(`repeat ${k}/${repeat}: ship-cosim run ... `);
      const cliWall = await cliRun(join(tmp, 'cli.csv'));
      process.stderr.write(`${cliWall.toFixed(3)} s; studio ... `);
      rows.push({ name: `CLI #${k}`, wall: cliWall, rtf: STOP / cliWall });
      const s = await studioRun(browser, server.url);
      process.stderr.write(`${s.wall.toFixed(3)} s\n`);
      rows.push({
        name: `studio #${k}`,
        wall: s.wall,
        rtf: s.simulated / s.wall,
        drawsPerS: s.draws / s.wall,
        rafPerS: s.raf / s.wall,
        rafNewPerS: s.rafNew / s.wall,
      });
    }
  } finally {
    await cleanup();
  }
  printTable(rows);
}

main().then(
  () => process.exit(0),
  (err) => {
    console.error(err?.stack || String(err));
    process.exit(1);
  },
);
