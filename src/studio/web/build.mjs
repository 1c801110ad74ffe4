// Builds the page into dist/: index.html, app.js and app.css (uPlot's CSS included).
// The output is committed, because the ship-cosim binary embeds dist/ and cargo must not
// need Node. The build is deterministic: no timestamps, no source maps, no absolute paths.

import { build } from 'esbuild';
import { copyFile, mkdir, rm } from 'node:fs/promises';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
// `--outdir DIR` builds elsewhere (scripts/studio-web.sh --check compares that with dist/).
const flag = process.argv.indexOf('--outdir');
const dist = flag >= 0 ? resolve(process.argv[flag + 1]) : join(here, 'dist');

await rm(dist, { recursive: true, force: true });
await mkdir(dist, { recursive: true });

await build({
  absWorkingDir: here,
  entryPoints: ['src/main.js'],
  outfile: join(dist, 'app.js'),
  bundle: true,
  format: 'iife',
  platform: 'browser',
  target: ['chrome110', 'firefox110', 'safari16'],
  minify: true,
  sourcemap: false,
  // Licence comments of the bundled libraries stay, gathered at the end of each file.
  legalComments: 'eof',
  banner: { js: '/* ship-cosim studio; bundles uPlot (MIT licence, (c) Leon Sorokin) */', css: '/* ship-cosim studio; includes uPlot\'s stylesheet (MIT licence, (c) Leon Sorokin) */' },
  charset: 'utf8',
  logLevel: 'warning',
});

await copyFile(join(here, 'index.html'), join(dist, 'index.html'));
