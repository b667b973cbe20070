// Bundles the viewer page: src/main.js with three.js into one minified viewer.js, beside
// index.html and viewer.css. The npm packages live in the build tree (--node-modules), so the
// source tree stays clean.
import { createRequire } from 'node:module';
import { copyFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const arg = (name) => {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) throw new Error(`build.mjs: ${name} DIR is required`);
  return process.argv[i + 1];
};
const nodeModules = arg('--node-modules');
const out = arg('--out');
const esbuild = createRequire(join(nodeModules, 'noop.js'))('esbuild');

mkdirSync(out, { recursive: true });
await esbuild.build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  nodePaths: [nodeModules],
  outfile: join(out, 'viewer.js'),
  logLevel: 'warning',
  legalComments: 'linked',
});
for (const f of ['index.html', 'viewer.css']) copyFileSync(join(here, f), join(out, f));
