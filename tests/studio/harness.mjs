// What the studio's browser test and its benchmark (scripts/bench_studio.mjs) share: where the
// binary, the systems and Chromium are, playwright-core, and starting and stopping the server.
// Not a test file itself (node --test runs `*.test.mjs`).
//
// Environment: SHIP_COSIM (the binary; default target/release/ship-cosim),
// STUDIO_EXPERIMENTS (the folder of systems; default experiments/), CHROMIUM (default
// /usr/bin/chromium).

import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
// playwright-core is a dependency of the page's package (one lockfile for both).
const requireWeb = createRequire(join(root, 'src', 'studio', 'web', 'package.json'));
export const { chromium } = requireWeb('playwright-core');

export const BIN = process.env.SHIP_COSIM || join(root, 'target', 'release', 'ship-cosim');
export const EXPERIMENTS = process.env.STUDIO_EXPERIMENTS || join(root, 'experiments');
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

// Headless, as root (no sandbox), and quiet on a machine without the internet: without the
// background-networking flags Chromium keeps trying hosts it cannot reach.
export const CHROMIUM_OPTIONS = {
  executablePath: CHROMIUM,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
};

/** Ends a process we started, by its pid: SIGTERM, then SIGKILL after 5 s. */
export async function stopProcess(child) {
  if (!child || child.pid === undefined || child.exitCode !== null || child.signalCode !== null) return;
  const exited = new Promise((r) => child.once('exit', r));
  try { process.kill(child.pid, 'SIGTERM'); } catch { return; }
  const timeout = new Promise((r) => setTimeout(() => r('timeout'), 5000));
  if ((await Promise.race([exited, timeout])) === 'timeout') {
    try { process.kill(child.pid, 'SIGKILL'); } catch { /* gone */ }
    await exited;
  }
}

/** Starts `ship-cosim studio` on a free port; resolves with its URL and process. */
export function startServer() {
  return new Promise((resolvePromise, reject) => {
    const child = spawn(BIN, ['studio', EXPERIMENTS, '--port', '0'], { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    let settled = false;
    const settle = (fn, value) => {
      if (settled) return;
      settled = true;
      clearTimeout(timer);
      fn(value);
    };
    const timer = setTimeout(() => {
      if (settled) return;
      stopProcess(child).catch(() => {});
      settle(reject, new Error(`the server printed no URL within 60 s\nstdout: ${stdout}\nstderr: ${stderr}`));
    }, 60_000);
    child.stdout.setEncoding('utf8');
    child.stderr.setEncoding('utf8');
    child.stdout.on('data', (chunk) => {
      stdout += chunk;
      const m = stdout.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) settle(resolvePromise, { child, url: m[0] });
    });
    child.stderr.on('data', (chunk) => { stderr += chunk; });
    child.on('error', (err) => settle(reject, new Error(`cannot start ${BIN}: ${err.message}`)));
    child.on('exit', (code, signal) => {
      settle(reject, new Error(`the server exited (${code ?? signal}) before printing its URL\nstdout: ${stdout}\nstderr: ${stderr}`));
    });
  });
}
