// Drives the `evgrid view` page in headless chromium (cdp.mjs).
//   check:   the test. Counts what the page draws against the run's own files (read here, not
//            through evgrid), flips the truth switch, the slider and a band and checks that the
//            picture changes, opens a stop's images, walks, and saves screenshots.
//   measure: load time and frames per second for docs/performance.md.
// node drive_viewer.mjs check|measure --url URL [--run RUN] [--chromium PATH]
//                       [--screenshots DIR] [--seconds 5] [--width 960 --height 640]
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { Browser } from './cdp.mjs';

const mode = process.argv[2];
const option = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const url = option('url');
const chromium = option('chromium', '/usr/bin/chromium');
const width = Number(option('width', 960));
const height = Number(option('height', 640));

let failures = 0;
const expect = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
};

// An evgrid grid file (docs/grid-format.md): spec and cells.
function readGrid(path) {
  const b = readFileSync(path);
  if (b.toString('latin1', 0, 8) !== 'EVGGRID1') throw new Error(`${path}: not a grid`);
  const type = b.readUInt32LE(12);
  const dims = [b.readInt32LE(16), b.readInt32LE(20), b.readInt32LE(24)];
  const cellSize = b.readDoubleLE(32);
  const origin = [b.readDoubleLE(40), b.readDoubleLE(48), b.readDoubleLE(56)];
  const count = dims[0] * dims[1] * dims[2];
  const bytes = b.subarray(80);
  const cells = type === 2
    ? new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + 4 * count))
    : new Uint8Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + count));
  return { dims, cellSize, origin, cells };
}

// What the page should draw, from the run's files: per mode, the heights of the drawn cells.
function expectedCells(run) {
  const grid = readGrid(join(run, 'map.evg'));
  const truth = readGrid(join(run, 'dataset', 'truth', 'occupancy.evg'));
  const dataset = JSON.parse(readFileSync(join(run, 'dataset', 'dataset.json'), 'utf8'));
  const [nx, ny] = grid.dims;
  const heights = { colour: [], truth: [] };
  for (let n = 0; n < grid.cells.length; ++n) {
    const occupied = grid.cells[n] > 0.5;
    const t = truth.cells[n];
    const missedOrFalseFree = !occupied && (t & 1) && (t & 2);
    if (!occupied && !missedOrFalseFree) continue;
    const k = Math.floor(n / (nx * ny));
    const h = grid.origin[2] + (k + 0.5) * grid.cellSize - dataset.floor_z;
    heights.truth.push(h);
    if (occupied) heights.colour.push(h);
  }
  const stops = new Set(dataset.views.filter((v) => v.kind === 'ground').map((v) => v.stop));
  return { heights, stops: stops.size };
}

const within = (hs, lo, hi) => hs.filter((h) => h >= lo && h < hi).length;

async function pixels(browser) {
  const p = await browser.evaluate('evgViewer.pixels()');
  return Buffer.from(p.rgba, 'base64');
}

// Share of pixels that differ by more than 24 grey levels in some channel.
function changed(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4)
    if (Math.abs(a[i] - b[i]) > 24 || Math.abs(a[i + 1] - b[i + 1]) > 24 ||
        Math.abs(a[i + 2] - b[i + 2]) > 24) ++n;
  return n / (a.length / 4);
}

async function load(browser) {
  await browser.navigate(url);
  const state = await browser.waitFor(
    "document.body && ['1', 'error'].includes(document.body.dataset.ready) && document.body.dataset.ready");
  if (state !== '1') throw new Error(`the page failed: ${await browser.evaluate('evgViewer.error')}`);
}

async function check(browser) {
  const run = option('run');
  const shots = option('screenshots');
  mkdirSync(shots, { recursive: true });
  const shoot = async (name) => writeFileSync(join(shots, name), await browser.screenshot());
  const want = expectedCells(run);
  // The page script goes out as it is: httplib would brotli-compress it on every request
  // (1.5 s for the bundle, most of a load).
  const script = await fetch(new URL('viewer.js', url), { headers: { 'Accept-Encoding': 'br, gzip' } });
  await script.arrayBuffer();
  expect(script.ok && !script.headers.get('content-encoding'),
         `the page script is served uncompressed (${script.headers.get('content-type')}, ` +
         `encoding ${script.headers.get('content-encoding') ?? 'none'})`);
  await load(browser);
  expect(true, `the page says it is ready after ${Math.round(await browser.evaluate('evgViewer.loadMs'))} ms`);

  // Full detail, everything in view: every cell of the mode's set is one point drawn.
  await browser.evaluate("evgViewer.setDetail('full')");
  const colourPixels = await pixels(browser);
  const drawn = await browser.evaluate('evgViewer.drawnPoints()');
  const chunks = await browser.evaluate('evgViewer.chunks');
  expect(drawn.chunks === chunks, `the first view holds all ${chunks} chunks of cells (${drawn.chunks} in view)`);
  expect(drawn.points === want.heights.colour.length && drawn.points > 0,
         `colour mode draws the grid's ${want.heights.colour.length} occupied cells (page: ${drawn.points})`);
  await shoot('viewer-colour.png');
  await browser.evaluate("document.getElementById('mode-truth').click()");  // the switch
  const truthPixels = await pixels(browser);
  const drawnTruth = (await browser.evaluate('evgViewer.drawnPoints()')).points;
  expect(drawnTruth === want.heights.truth.length,
         `truth mode adds the missed and false free cells: ${want.heights.truth.length} (page: ${drawnTruth})`);
  const keyItems = await browser.evaluate(
    "document.getElementById('key').hidden ? 0 : document.querySelectorAll('#key li').length");
  expect(keyItems === 5, `the key shows the five drawn verdicts (page: ${keyItems})`);
  const truthChange = changed(colourPixels, truthPixels);
  expect(truthChange > 0.01, `the truth switch changes ${(100 * truthChange).toFixed(1)}% of the pixels`);
  await shoot('viewer-truth.png');

  await browser.evaluate('evgViewer.setSlider(0.5)');
  const visible = await browser.evaluate('evgViewer.visibleCells()');
  const cut = await browser.evaluate('evgViewer.cut()');
  expect(cut.max === 0.5, `the slider cuts at 0.5 m (page: ${cut.max})`);
  const wantVisible = within(want.heights.truth, -Infinity, 0.5);
  expect(visible === wantVisible && visible < drawnTruth,
         `the slider at 0.5 m leaves the ${wantVisible} cells below it (page: ${visible})`);
  const cutPixels = await pixels(browser);
  const cutChange = changed(truthPixels, cutPixels);
  expect(cutChange > 0.01, `the slider changes ${(100 * cutChange).toFixed(1)}% of the pixels`);
  await shoot('viewer-truth-cut.png');

  await browser.evaluate("document.querySelector('button[data-band=knee]').click()");
  const knee = await browser.evaluate('evgViewer.visibleCells()');
  const wantKnee = within(want.heights.truth, 0.15, 0.8);
  expect(knee === wantKnee, `the knee band keeps its ${wantKnee} cells (page: ${knee})`);
  await browser.evaluate("evgViewer.setBand('all')");
  await browser.evaluate("evgViewer.setMode('colour')");
  await browser.evaluate("evgViewer.setDetail('auto')");
  await pixels(browser);
  const coarse = await browser.evaluate('evgViewer.drawnPoints()');
  expect(coarse.points > 0 && coarse.points <= drawn.points,
         `levels of detail draw ${coarse.points} points for the ${drawn.points} cells (per level ${coarse.levels})`);
  // A point budget (what the page sets while the view moves) bounds the points drawn; with
  // the smallest the coarsest level still draws something.
  const budgeted = await browser.evaluate(`(() => {
    const { cells, camera } = evgViewer.internals;
    const saved = cells.pointBudget;
    const out = [];
    for (const budget of [Math.floor(${coarse.points} / 3), 1]) {
      cells.pointBudget = budget;
      cells.update(camera);
      out.push({ budget, points: cells.drawnPoints().points, levels: cells.drawnPoints().levels });
    }
    cells.pointBudget = saved;
    return out;
  })()`);
  expect(budgeted[0].points > 0 && budgeted[0].points <= budgeted[0].budget,
         `a budget of ${budgeted[0].budget} points draws ${budgeted[0].points} (per level ${budgeted[0].levels})`);
  expect(budgeted[1].points > 0 && budgeted[1].points < budgeted[0].points,
         `a budget of 1 point draws the coarsest level: ${budgeted[1].points} points (per level ${budgeted[1].levels})`);
  // Frame-rate runs one after another end (a walk's first frame can carry a timestamp from
  // before its start: it once looked up a stop before the first and never finished).
  for (const how of ['orbit', 'walk', 'orbit', 'walk']) {
    // unref: a pending limit must not keep node alive once the checks are done.
    const limit = new Promise((resolve) => setTimeout(() => resolve({ timedOut: true }), 30000).unref());
    const fps = await Promise.race([browser.evaluate(`evgViewer.measureFps(0.3, '${how}')`), limit]);
    expect(!fps.timedOut && fps.frames > 0, `the ${how} measurement ends (${fps.frames} frames)`);
  }

  const stops = await browser.evaluate('evgViewer.stops');
  expect(stops === want.stops && stops > 0, `the page marks the run's ${want.stops} stops (page: ${stops})`);
  // Click a stop where it is drawn (picking by ray; the first one no panel covers), then wait
  // for its images to load.
  const target = await browser.evaluate(`(() => {
    for (let i = 0; i < evgViewer.stops; ++i) {
      const p = evgViewer.stopOnScreen(i);
      const hit = document.elementFromPoint(p.x, p.y);
      if (hit && hit.tagName === 'CANVAS') return { i, x: p.x, y: p.y };
    }
    return null;
  })()`);
  expect(target !== null, 'some stop is drawn where no panel covers it');
  const at = target || { i: 0, x: 0, y: 0 };
  for (const type of ['mouseMoved', 'mousePressed', 'mouseReleased'])
    await browser.send('Input.dispatchMouseEvent',
                       { type, x: at.x, y: at.y, button: 'left', buttons: type === 'mousePressed' ? 1 : 0, clickCount: 1 });
  const selected = await browser.evaluate('evgViewer.selectedStop()');
  expect(selected === at.i, `clicking stop ${at.i} at (${Math.round(at.x)}, ${Math.round(at.y)}) selects it (selected: ${selected})`);
  const images = await browser.evaluate(`(async () => {
    const imgs = [...document.querySelectorAll('#stop-images img')];
    await Promise.all(imgs.map((i) => i.decode().catch(() => null)));
    return document.getElementById('stop-panel').hidden ? [] : imgs.map((i) => i.naturalWidth);
  })()`);
  expect(images.length > 0 && images.every((w) => w > 0),
         `the stop's ${images.length} view images load from the server (widths ${[...new Set(images)]})`);
  await shoot('viewer-stop.png');
  await browser.evaluate('evgViewer.selectStop(-1)');

  const orbitPixels = await pixels(browser);
  await browser.evaluate("evgViewer.setNavigation('walk')");
  const walkPixels = await pixels(browser);
  const walkChange = changed(orbitPixels, walkPixels);
  expect(walkChange > 0.05, `walking changes the view (${(100 * walkChange).toFixed(1)}% of the pixels)`);
  await shoot('viewer-walk.png');
}

async function measure(browser) {
  const seconds = Number(option('seconds', 5));
  const t0 = Date.now();
  await load(browser);
  const result = {
    loadMs: await browser.evaluate('evgViewer.loadMs'),
    loadWallMs: Date.now() - t0,
    timings: await browser.evaluate('evgViewer.timings'),
    cells: await browser.evaluate('evgViewer.drawnCells()'),
    chunks: await browser.evaluate('evgViewer.chunks'),
    renderer: await browser.evaluate(`(() => { const gl = document.createElement('canvas').getContext('webgl2');
      const e = gl.getExtension('WEBGL_debug_renderer_info');
      return e ? gl.getParameter(e.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER); })()`),
  };
  // Each run prints as it ends (a slow machine shows what it has).
  const run = async (name, setup, how, points = null) => {
    if (setup) await browser.evaluate(setup);
    // A frame that never ends (the software GL starved of CPU) is reported, not waited for.
    const limit = new Promise((resolve) => setTimeout(() => resolve({ timedOut: true }),
                                                      seconds * 1000 + 60000).unref());
    result[name] = await Promise.race(
      [browser.evaluate(`evgViewer.measureFps(${seconds}, '${how}', ${points})`), limit]);
    if (result[name].timedOut) throw new Error(`${name}: no frame for a minute`);
    console.error(`${name}: ${JSON.stringify(result[name])}`);
  };
  // The page's own adaptive point budget, then the fixed 60,000 points it had before.
  await run('orbit', null, 'orbit');
  await run('walk', null, 'walk');
  await run('fixedOrbit', null, 'orbit', 60000);
  await run('fixedWalk', null, 'walk', 60000);
  await run('truthOrbit', "evgViewer.setMode('truth')", 'orbit');
  result.truthCells = await browser.evaluate('evgViewer.drawnCells()');
  await run('truthWalk', null, 'walk');
  await run('fullDetailOrbit', "evgViewer.setMode('colour'); evgViewer.setDetail('full')", 'orbit');
  // The same page drawing no cells: what the browser and machine allow at all, as a control.
  await run('noCellsOrbit', 'evgViewer.internals.cells.group.visible = false', 'orbit');
  console.log(JSON.stringify(result, null, 1));
}

const browser = await Browser.launch(chromium, { width, height });
try {
  if (mode === 'check') await check(browser);
  else if (mode === 'measure') await measure(browser);
  else throw new Error('usage: drive_viewer.mjs check|measure --url URL ...');
} catch (e) {
  console.log(`FAIL ${e.message}`);
  ++failures;
} finally {
  await browser.close();
}
if (failures) {
  console.log(`${failures} check(s) failed`);
  process.exit(1);
}
