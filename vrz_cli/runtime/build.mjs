// Builds the vrz runtime page: bundles src/main.js (three.js, @pixiv/three-vrm, three's VRButton and
// OrbitControls) and src/xr-emulate.js (iwer, loaded only with ?xr=emulate) with esbuild from the
// repository's node_modules, and copies index.html and runtime.css, into dist/ beside this file.
//
// Usage: node vrz_cli/runtime/build.mjs [--out DIR]   (run from anywhere; scripts/setup.sh runs it)
// Exit codes: 0 built, 1 a build error (printed on stderr).

import { copyFile, mkdir, rename, rm } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const outIndex = args.indexOf('--out');
const out = path.resolve(outIndex >= 0 ? args[outIndex + 1] : path.join(here, 'dist'));
const src = path.join(here, 'src');
// esbuild resolves packages from the repository's node_modules (two folders up).
const require = createRequire(path.join(here, '..', '..', 'package.json'));
const esbuild = require('esbuild');

// Written to a temporary folder first, then renamed: a failed build never leaves half a runtime.
const temporary = `${out}.tmp-${process.pid}`;
try {
  await rm(temporary, { recursive: true, force: true });
  await mkdir(temporary, { recursive: true });
  await esbuild.build({
    entryPoints: { 'runtime': path.join(src, 'main.js'), 'xr-emulate': path.join(src, 'xr-emulate.js') },
    bundle: true, format: 'esm', target: 'es2020', minify: true, sourcemap: false, legalComments: 'eof',
    outdir: temporary, logLevel: 'silent',
    // main.js imports the emulator at run time, only when asked; it stays a separate file.
    external: ['./xr-emulate.js'],
    nodePaths: [path.join(here, '..', '..', 'node_modules')],
  });
  for (const name of ['index.html', 'runtime.css']) await copyFile(path.join(src, name), path.join(temporary, name));
  await rm(out, { recursive: true, force: true });
  await rename(temporary, out);
  console.log(`built the vrz runtime in ${out}`);
} catch (error) {
  await rm(temporary, { recursive: true, force: true });
  // One line per esbuild error, `file:line:column: what`; else the error's message.
  const lines = error && Array.isArray(error.errors) && error.errors.length
    ? error.errors.map(e => (e.location ? `${e.location.file}:${e.location.line}:${e.location.column}: ` : '') + e.text)
    : [String(error && error.message || error)];
  for (const line of lines) console.error(`build_runtime: ${line}`);
  process.exit(1);
}
