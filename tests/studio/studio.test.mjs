// The studio in a real browser: Debian's Chromium, driven by playwright-core, against the
// ship-cosim binary. A user picks B6-1, plays it at x10, breaks the steering gear with the
// sliders at t = 20 s and 80 s, switches the compensator on at 120 s, sends one bad
// override, runs to the end, saves the scenario and the CSV, and `ship-cosim run` replays
// the scenario to a byte-identical CSV.
//
// Environment: SHIP_COSIM (the binary; default target/release/ship-cosim),
// STUDIO_EXPERIMENTS (the folder of systems; default experiments/), CHROMIUM (default
// /usr/bin/chromium). Outputs (screenshots, downloads, the replay) go to out/studio/.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { BIN, CHROMIUM, CHROMIUM_OPTIONS, EXPERIMENTS, chromium, root, startServer, stopProcess } from './harness.mjs';

const OUT = join(root, 'out', 'studio');

const SYSTEM = 'b6-1';
const STOP = 300;

// ---- the page --------------------------------------------------------------------------

const simTime = (page) => page.$eval('#progress', (e) => Number(e.dataset.time));
const simState = (page) => page.$eval('#progress', (e) => e.dataset.state);
const points = (page, id) => page.$eval(`#${id}`, (e) => Number(e.dataset.points));

/** Waits until the simulated time reaches `t` (checked on every animation frame). */
async function waitForTime(page, t, timeout = 120_000) {
  await page.waitForFunction(
    (target) => Number(document.querySelector('#progress').dataset.time) >= target,
    t,
    { polling: 'raf', timeout },
  );
  return simTime(page);
}

async function waitForState(page, state, timeout = 60_000) {
  await page.waitForFunction(
    (s) => document.querySelector('#progress').dataset.state === s,
    state,
    { timeout },
  );
}

async function screenshot(page, name) {
  await page.screenshot({ path: join(OUT, name) });
}

/** Clicks a download link and saves what it fetched. */
async function download(page, selector, path) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  await dl.saveAs(path);
  const failure = await dl.failure();
  assert.equal(failure, null, `download of ${selector} failed: ${failure}`);
  return readFileSync(path);
}

// ---- the test --------------------------------------------------------------------------

test('studio: B6-1 broken by hand in the browser, replayed bit for bit', { timeout: 600_000 }, async (t) => {
  assert.ok(existsSync(BIN), `no ship-cosim binary at ${BIN} (set SHIP_COSIM)`);
  assert.ok(existsSync(CHROMIUM), `no Chromium at ${CHROMIUM} (apt-get install chromium)`);
  rmSync(OUT, { recursive: true, force: true });
  mkdirSync(OUT, { recursive: true });

  let server;
  let browser;
  const pageErrors = [];
  const cspViolations = [];
  try {
    server = await startServer();
    browser = await chromium.launch(CHROMIUM_OPTIONS);
    const context = await browser.newContext({
      viewport: { width: 1400, height: 1000 },
      deviceScaleFactor: 1,
      acceptDownloads: true,
    });
    const page = await context.newPage();
    page.setDefaultTimeout(30_000);
    page.on('pageerror', (err) => pageErrors.push(err.message));
    page.on('console', (msg) => {
      if (msg.type() === 'error' && /Content Security Policy/i.test(msg.text())) cspViolations.push(msg.text());
    });

    await t.test('the page loads and lists the systems', async () => {
      await page.goto(server.url);
      await page.waitForSelector('body[data-session="ready"]');
      const names = await page.$$eval('#system-select option', (os) => os.map((o) => o.value));
      assert.ok(names.includes(SYSTEM), `systems offered: ${names.join(', ')}`);
    });

    await t.test('picking B6-1 loads it, paused at its start', async () => {
      await page.selectOption('#system-select', SYSTEM);
      await page.waitForSelector(`body[data-system="${SYSTEM}"]`);
      await waitForState(page, 'paused');
      const components = await page.$$eval('#system-components details', (ds) => ds.map((d) => d.dataset.component));
      assert.deepEqual([...components].sort(), ['gear', 'rcs', 'ship']);
      assert.equal(Number(await page.$eval('#progress', (e) => e.dataset.stop)), STOP);
      assert.equal(await page.isDisabled('#btn-play'), false);
      assert.equal(await page.isDisabled('#btn-pause'), true);
      // The fourth plot shows what the user picks: the yaw rate and the speed.
      const options = await page.$$eval('#watch-select option', (os) => os.map((o) => o.value));
      const wanted = options.filter((o) => o === 'ship.r' || o === 'ship.U');
      assert.ok(wanted.length > 0, `watchable: ${options.join(', ')}`);
      await page.selectOption('#watch-select', wanted);
    });

    await t.test('x10 and Play', async () => {
      await page.selectOption('#speed-select', '10');
      await page.click('#btn-play');
      await waitForState(page, 'playing');
      assert.equal(await page.isDisabled('#btn-play'), true);
      assert.equal(await page.isDisabled('#btn-pause'), false);
    });

    let shipBefore;
    let pointsBefore;
    await t.test('f1 = 0.3 at about t = 20 s, with the slider', async () => {
      const at = await waitForTime(page, 20);
      assert.ok(at < 25, `the readout jumped to ${at} s`);
      await page.locator('#slider-f1').fill('0.3');
      await page.waitForFunction(() => Number(document.querySelector('#events').dataset.count) >= 1);
      shipBefore = await page.$eval('#ship-view', (c) => c.toDataURL());
      pointsBefore = {
        heading: await points(page, 'plot-heading'),
        rudder: await points(page, 'plot-rudder'),
        residual: await points(page, 'plot-residual'),
        watch: await points(page, 'plot-watch'),
        ship: await points(page, 'ship-view'),
      };
      await waitForTime(page, 30);
      await screenshot(page, 'studio-playing.png');
    });

    await t.test('the plots and the ship view follow the run', async () => {
      await waitForTime(page, 60);
      const shipAfter = await page.$eval('#ship-view', (c) => c.toDataURL());
      assert.notEqual(shipAfter, shipBefore, 'the ship view did not change between t = 20 s and 60 s');
      for (const [key, id] of Object.entries({ heading: 'plot-heading', rudder: 'plot-rudder', residual: 'plot-residual', watch: 'plot-watch', ship: 'ship-view' })) {
        const now = await points(page, id);
        assert.ok(now > pointsBefore[key], `${id}: ${pointsBefore[key]} points at t = 20 s, ${now} at 60 s`);
      }
      // The heading plot's first series is drawn in degrees: B6-1 turns to 30 deg.
      const heading = await page.$eval('#ship-readout', (e) => e.textContent);
      assert.match(heading, /heading \d+(\.\d)?°/);
    });

    await t.test('f2 = 0.3 at about t = 80 s, with the slider', async () => {
      const at = await waitForTime(page, 80);
      assert.ok(at < 85, `the readout jumped to ${at} s`);
      await page.locator('#slider-f2').fill('0.3');
      await page.waitForFunction(() => Number(document.querySelector('#events').dataset.count) >= 2);
    });

    await t.test('the compensator on with C1 at about t = 120 s', async () => {
      const at = await waitForTime(page, 120);
      assert.ok(at < 125, `the readout jumped to ${at} s`);
      await page.selectOption('#compensator-select', '1');
      await page.check('#compensator-on');
      await page.waitForFunction(() => Number(document.querySelector('#events').dataset.count) >= 4);
    });

    await t.test('a bad override shows an error and the run goes on', async () => {
      const eventsBefore = Number(await page.$eval('#events', (e) => e.dataset.count));
      const errorsBefore = Number(await page.$eval('#errors', (e) => e.dataset.count));
      await page.fill('#override-variable', 'gear.no_such_variable');
      await page.fill('#override-value', '1');
      await page.click('#override-apply');
      await page.waitForFunction((n) => Number(document.querySelector('#errors').dataset.count) > n, errorsBefore);
      const text = await page.$eval('#errors .error:last-child .error-text', (e) => e.textContent);
      assert.match(text, /no_such_variable/, `the error says: ${text}`);
      assert.ok(await page.isVisible('#errors .error:last-child'), 'the error is not visible');
      const t0 = await simTime(page);
      await waitForTime(page, t0 + 5);
      assert.equal(await simState(page), 'playing');
      assert.equal(Number(await page.$eval('#events', (e) => e.dataset.count)), eventsBefore, 'the bad set became an event');
      await waitForTime(page, 150);
      await screenshot(page, 'studio-after-faults.png');
      // Dismissed, it goes away.
      await page.click('#errors .error:last-child .dismiss');
      assert.equal(Number(await page.$eval('#errors', (e) => e.dataset.count)), errorsBefore);
    });

    await t.test('as fast as possible to the stop time', async () => {
      await page.selectOption('#speed-select', 'max');
      await waitForState(page, 'done', 180_000);
      assert.equal(await simTime(page), STOP);
      assert.equal(await page.isDisabled('#btn-play'), true);
      assert.equal(await page.isDisabled('#btn-reset'), false);
      // For the picture: the system's components and connections open, as a user would.
      await page.click('#system-details summary');
      // Let the last frame be drawn before the picture for the README.
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      await screenshot(page, 'studio-done.png');
    });

    await t.test('the saved scenario and CSV replay bit for bit with ship-cosim run', async () => {
      const scenarioPath = join(OUT, 'scenario.json');
      const csvPath = join(OUT, 'results.csv');
      const replayPath = join(OUT, 'replay.csv');
      const scenario = JSON.parse((await download(page, '#save-scenario', scenarioPath)).toString('utf8'));
      const studioCsv = await download(page, '#download-csv', csvPath);

      const events = scenario.events.map((e) => `${e.model}.${e.variable}=${e.value}`);
      assert.deepEqual(events, ['gear.f1=0.3', 'gear.f2=0.3', 'rcs.compensator=1', 'rcs.compensator_on=true']);
      const times = scenario.events.map((e) => e.time);
      assert.ok(times[0] >= 20 && times[0] < 25, `f1 at ${times[0]} s`);
      assert.ok(times[1] >= 80 && times[1] < 85, `f2 at ${times[1]} s`);
      assert.ok(times[3] >= 120 && times[3] < 125, `compensator at ${times[3]} s`);

      const run = spawnSync(BIN, ['run', join(EXPERIMENTS, SYSTEM), '--scenario', scenarioPath, '--output', replayPath], {
        cwd: root,
        encoding: 'utf8',
      });
      assert.equal(run.status, 0, `ship-cosim run failed:\n${run.stdout}\n${run.stderr}`);
      const replay = readFileSync(replayPath);
      if (!replay.equals(studioCsv)) {
        const a = studioCsv.toString('utf8').split('\n');
        const b = replay.toString('utf8').split('\n');
        const i = a.findIndex((line, k) => line !== b[k]);
        assert.fail(`the replay differs from the studio's CSV (${a.length} and ${b.length} lines), first at line ${i + 1}:\nstudio: ${a[i]}\nreplay: ${b[i]}`);
      }
    });

    await t.test('no script errors and no CSP violations', () => {
      assert.deepEqual(pageErrors, []);
      assert.deepEqual(cspViolations, []);
    });
  } finally {
    if (browser) await browser.close().catch(() => {});
    if (server) await stopProcess(server.child);
  }
});
