// evgrid view: loads data/scene.json and data/cells.bin (written by `evgrid view`, format in
// docs/viewer.md) and draws the map, the truth verdicts and the rig's traverse with three.js.
// window.evgViewer is the page's state and handles for tests and measurements.
import * as THREE from 'three';
import { Cells } from './cells.js';
import { Navigation } from './controls.js';
import { FrameBudget, TARGET_FPS } from './frame_budget.js';
import { Stops } from './stops.js';
import { $, drawKey, hideStop, markBand, setupBands, showScores, showStop } from './ui.js';

const api = { ready: false, error: null };
const REFINE_AFTER_MS = 250;  // a view at rest this long is drawn again at the still budget
window.evgViewer = api;

async function fetchOk(url, kind) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return kind === 'json' ? response.json() : response.arrayBuffer();
}

async function start() {
  const t0 = performance.now();
  // The data travel while the WebGL context starts (a software GL takes seconds for that).
  const scenePromise = fetchOk('data/scene.json', 'json');
  const cellsPromise = scenePromise.then((sc) => (sc.cells ? fetchOk(`data/${sc.cells.file}`) : null));
  const scoresPromise = scenePromise.then((sc) => (sc.scores ? fetchOk(`data/${sc.scores}`, 'json') : null));
  scenePromise.catch(() => {});
  cellsPromise.catch(() => {});
  scoresPromise.catch(() => {});

  const renderer = new THREE.WebGLRenderer({ antialias: false, powerPreference: 'high-performance' });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(window.innerWidth, window.innerHeight);
  $('scene').append(renderer.domElement);
  const tContext = performance.now();
  const [scene, bytes, scores] = await Promise.all([scenePromise, cellsPromise, scoresPromise]);
  const tFetched = performance.now();
  const world = new THREE.Scene();
  world.background = new THREE.Color(0x1c2026);
  const camera = new THREE.PerspectiveCamera(60, window.innerWidth / window.innerHeight, 0.02, 500);
  camera.up.set(0, 0, 1);

  const cells = scene.cells ? new Cells(scene, bytes) : null;
  const tCells = performance.now();
  if (cells) world.add(cells.group);
  const stops = new Stops(scene);
  world.add(stops.group);

  let dirty = true;
  const requestRender = () => { dirty = true; };
  const nav = new Navigation(camera, renderer.domElement, requestRender);
  const grid = scene.grid;
  const s = grid.cell_size;
  const lo = new THREE.Vector3(...grid.origin);
  const hi = lo.clone().add(new THREE.Vector3(grid.dims[0] * s, grid.dims[1] * s, grid.dims[2] * s));
  // The first view frames the cells (else the stops, else the grid), seen from the south-west
  // and above, far enough for their bounding sphere to fit the view.
  const frame = cells && cells.bounds ? cells.bounds.clone() : new THREE.Box3(lo, hi);
  if (!(cells && cells.bounds) && scene.stops.length)
    frame.setFromPoints(scene.stops.map((st) => new THREE.Vector3(...st.position))).expandByScalar(1);
  const sphere = frame.getBoundingSphere(new THREE.Sphere());
  const centre = sphere.center.clone();
  const homeDistance = sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov) / 2) * 0.9;
  const homeView = () => nav.setOrbit(centre, centre.clone().add(
      new THREE.Vector3(-0.3, -0.6, 0.75).normalize().multiplyScalar(homeDistance)));
  homeView();
  const eyeHeight = scene.camera_height_m ?? 1.5;
  const walk = (stopIndex) => {
    const stop = scene.stops[stopIndex];
    const [x, y] = stop ? stop.position : [centre.x, centre.y];
    const yaw = stop && stop.views.length ? stop.views[0].yaw_rad : 0;
    nav.setWalk(x, y, scene.floor_z + eyeHeight, yaw);
  };

  const resize = () => {
    renderer.setSize(window.innerWidth, window.innerHeight);
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    const h = renderer.getDrawingBufferSize(new THREE.Vector2()).y;
    if (cells) cells.setPointScale(h / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2)));
    requestRender();
  };
  window.addEventListener('resize', resize);
  resize();

  // Panel wiring.
  const topHeight = hi.z - scene.floor_z;
  const slider = $('cut');
  slider.max = topHeight.toFixed(2);
  slider.step = '0.01';  // [m]
  slider.value = slider.max;
  const status = () => {
    if (!cells) { $('status').textContent = `${scene.stops.length} stops, no grid`; return; }
    $('status').textContent = `${cells.visibleCells().toLocaleString('en')} of ` +
        `${cells.drawnCells().toLocaleString('en')} cells drawn, ${scene.stops.length} stops`;
  };
  const setCut = (min, max) => {
    if (cells) cells.setCut(min, max);
    $('cut-value').textContent = Number.isFinite(max) ? `${max.toFixed(2)} m` : 'the top';
    status();
    requestRender();
  };
  slider.addEventListener('input', () => {
    markBand('');
    const v = Number(slider.value);
    setCut(-Infinity, v >= topHeight - 1e-9 ? Infinity : v);
  });
  const setBand = (name) => {
    const band = scene.bands.find((b) => b.name === name);
    markBand(name);
    if (band) { slider.value = band.max_m; setCut(band.min_m, band.max_m); }
    else { slider.value = slider.max; setCut(-Infinity, Infinity); }
  };
  setupBands(scene, setBand);
  setCut(-Infinity, Infinity);
  const setMode = (mode) => {
    if (!cells) return;
    cells.setMode(mode);
    document.querySelector(`input[name=mode][value=${mode}]`).checked = true;
    $('key').hidden = mode !== 'truth';
    $('colour-hint').hidden = mode === 'truth';
    status();
    requestRender();
  };
  for (const input of document.querySelectorAll('input[name=mode]'))
    input.addEventListener('change', () => setMode(input.value));
  if (!cells || !cells.hasTruth) {
    $('mode-truth').disabled = true;
    $('mode-truth').parentElement.title = 'this run has no truth (dataset/truth/occupancy.evg)';
  } else {
    drawKey(scene, cells.perVerdict);
  }
  const setNavigation = (mode) => {
    $('nav-orbit').classList.toggle('on', mode === 'orbit');
    $('nav-walk').classList.toggle('on', mode === 'walk');
    $('nav-hint').textContent = mode === 'walk'
      ? 'drag: look, W A S D or arrows: move, shift: faster.'
      : 'drag: turn, right drag: pan, wheel: zoom. Click a stop for its images.';
    stops.lowerTo(mode === 'walk' ? scene.floor_z : null);
    if (mode === 'walk') walk(Math.max(stops.selected, 0)); else homeView();
  };
  $('nav-orbit').addEventListener('click', () => setNavigation('orbit'));
  $('nav-walk').addEventListener('click', () => setNavigation('walk'));
  showScores(scores);
  $('title').textContent = `evgrid view: ${scene.name || scene.run}`;

  // Clicking (not dragging) a stop opens its images.
  let down = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const r = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1,
                                  -((e.clientY - r.top) / r.height) * 2 + 1);
    selectStop(stops.pick(ndc, camera));
  });
  const selectStop = (index) => {
    stops.select(index);
    requestRender();
    if (index < 0) { hideStop(); return []; }
    return showStop(scene.stops[index]);
  };
  $('stop-close').addEventListener('click', () => selectStop(-1));

  // Drawing: on demand, and every frame while the view moves (a drag, walking keys held) at
  // the point budget that holds the frame rate; a still frame refines it once the view rests.
  const budget = new FrameBudget(cells);
  let last = performance.now();
  let lastMove = -Infinity, refined = true;
  const draw = () => {
    if (cells) cells.update(camera);
    renderer.render(world, camera);
    dirty = false;
  };
  const drawStill = () => { budget.stillFrame(); draw(); };
  const loop = (now) => {
    const dt = Math.min((now - last) / 1000, 0.1);
    last = now;
    if (nav.update(dt)) dirty = true;
    if (!api.measuring) {
      if (dirty) {
        budget.moveFrame(now);
        draw();
        lastMove = now;
        refined = false;
      } else if (!refined && now - lastMove > REFINE_AFTER_MS) {
        drawStill();
        refined = true;
      }
    }
    requestAnimationFrame(loop);
  };
  drawStill();
  renderer.getContext().finish();
  const tReady = performance.now();
  requestAnimationFrame(loop);

  Object.assign(api, {
    ready: true,
    loadMs: tReady,  // since the page began to load: script, fetch, parse, upload, first frame
    timings: { scriptStartMs: t0, contextMs: tContext - t0,
               dataMs: tFetched - t0, cellsMs: tCells - tFetched,
               firstFrameMs: tReady - tCells },
    internals: { cells, renderer, world, camera },
    cellsInFile: cells ? cells.count : 0,
    occupiedInFile: cells ? cells.occupied : 0,
    stops: scene.stops.length,
    mode: () => (cells ? cells.mode : null),
    drawnCells: () => (cells ? cells.drawnCells() : 0),
    drawnPoints: () => (cells ? cells.drawnPoints() : { points: 0, chunks: 0, levels: [] }),
    chunks: cells ? cells.chunks.length : 0,
    setDetail: (detail) => { if (cells) cells.setDetail(detail); requestRender(); },
    visibleCells: () => (cells ? cells.visibleCells() : 0),
    setMode,
    setBand,
    cut: () => (cells ? { ...cells.cut } : null),
    setSlider: (h) => { slider.value = h; slider.dispatchEvent(new Event('input')); },
    setNavigation,
    selectStop,
    selectedStop: () => stops.selected,
    // Where stop i appears on the page [CSS px], for clicking it.
    stopOnScreen: (i) => {
      // The camera's matrices follow its pose only when a frame is drawn; a call between a
      // move and the next frame (a busy machine) must not see the last frame's view.
      camera.updateMatrixWorld();
      const p = stops.markers[i].getWorldPosition(new THREE.Vector3()).project(camera);
      const r = renderer.domElement.getBoundingClientRect();
      return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
    },
    // The canvas as RGBA bytes (base64), drawn afresh.
    pixels: () => {
      drawStill();
      const gl = renderer.getContext();
      const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
      const buffer = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buffer);
      let text = '';
      for (let i = 0; i < buffer.length; i += 0x8000)
        text += String.fromCharCode.apply(null, buffer.subarray(i, i + 0x8000));
      return { width: w, height: h, rgba: btoa(text) };
    },
    // Frames per second while the camera moves, drawing every animation frame: 'orbit' circles
    // the map from above, 'walk' goes along the rig's path at eye height. The browser holds
    // back animation frames while its GPU side is busy, so frames per second include the
    // drawing; meanScriptMs is the page's own work per frame (choosing chunks, issuing draws).
    // fixedBudget: a fixed point budget, or null for the adaptive one the page moves with.
    measureFps: (seconds = 5, how = 'orbit', fixedBudget = null) => new Promise((resolve) => {
      api.measuring = true;
      const measureBudget = new FrameBudget(cells);
      measureBudget.fix(fixedBudget);
      const gl = renderer.getContext();
      const pixel = new Uint8Array(4);
      const path = scene.stops.map((st) => new THREE.Vector3(st.position[0], st.position[1],
                                                             scene.floor_z + eyeHeight));
      const walking = how === 'walk' && path.length > 1;
      const start = performance.now();
      let frames = 0, busy = 0, points = 0;
      const place = (now) => {
        // An animation frame's timestamp is when its frame began, which can precede `start`.
        const t = Math.max(0, (now - start) / 1000);
        if (!walking) {
          const angle = t * 0.6, r = 0.6 * homeDistance;
          camera.position.set(centre.x + r * Math.cos(angle), centre.y + r * Math.sin(angle),
                              centre.z + 0.8 * homeDistance);
          camera.lookAt(centre);
          return;
        }
        // One path segment a second, looking along it.
        const segment = Math.floor(t) % (path.length - 1), f = t - Math.floor(t);
        const a = path[segment], b = path[segment + 1];
        camera.position.copy(a).lerp(b, f);
        camera.lookAt(b.clone().add(b.clone().sub(a)));
      };
      const step = (now) => {
        place(now);
        measureBudget.moveFrame(now);
        const t = performance.now();
        if (cells) cells.update(camera);
        renderer.render(world, camera);
        busy += performance.now() - t;
        if (cells) points += cells.drawnPoints().points;
        ++frames;
        if (now - start < seconds * 1000) { requestAnimationFrame(step); return; }
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);  // the last frame drawn
        const end = performance.now();
        api.measuring = false;
        homeView();
        resolve({ how: walking ? 'walk' : 'orbit', budget: fixedBudget ?? `adaptive, ${TARGET_FPS} fps`,
                  frames, seconds: (end - start) / 1000,
                  fps: frames / ((end - start) / 1000), meanScriptMs: busy / frames,
                  meanPoints: Math.round(points / frames) });
      };
      requestAnimationFrame(step);
    }),
  });
  status();
  document.body.dataset.ready = '1';
}

start().catch((e) => {
  api.error = String(e && e.message ? e.message : e);
  $('status').textContent = `error: ${api.error}`;
  document.body.dataset.ready = 'error';
});
