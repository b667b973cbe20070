// The grid's cells as points: one point per cell, sized on screen like the cell (so walls
// read as surfaces), coloured by the grid's projected colour, by height, or by truth verdict.
//
// Speed on 500,000+ cells: a software WebGL (headless Chromium's SwiftShader) pays about a
// microsecond per point and about as much as a few hundred points a draw call, so the cells
// are split into chunks of 64^3 cells, each with five levels of detail (cells, 2^3 ... 16^3
// blocks); every frame draws only the chunks in view, each
// at the coarsest level whose blocks still cover about DETAIL_PX pixels, coarser still when a
// frame would exceed the point budget (frame_budget.js sets it). The height cut
// happens in the vertex shader, so the switch and the slider re-upload nothing.
import * as THREE from 'three';

const FLAG_OCCUPIED = 0x80;
const FLAG_COLOURED = 0x40;
const VERDICT_MASK = 0x07;
const CHUNK = 64;       // cells per chunk edge
const LEVELS = 5;       // blocks of 1, 2, 4, 8, 16 cells per edge
const DETAIL_PX = 5.0;  // a level is fine enough while its blocks cover at most this many pixels
const POINT_BUDGET = 60000;  // points a frame, above which the levels coarsen (the default)

const vertexShader = /* glsl */ `
attribute vec4 rgbFlags;  // 0..255 each: colour, then the flag byte
uniform vec3 origin;
uniform float blockSize;
uniform float floorZ;
uniform float cutMin;
uniform float cutMax;
uniform float truthMode;
uniform float pointScale;
uniform vec3 palette[8];
uniform float heightTop;
varying vec3 vColour;

vec3 heightColour(float h) {
  float t = clamp(h / heightTop, 0.0, 1.0);
  return mix(mix(vec3(0.15, 0.35, 0.85), vec3(0.2, 0.8, 0.4), smoothstep(0.0, 0.5, t)),
             vec3(0.95, 0.75, 0.2), smoothstep(0.5, 1.0, t));
}

void main() {
  vec3 centre = origin + (position + 0.5) * blockSize;
  float h = centre.z - floorZ;
  if (h < cutMin || h >= cutMax) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: not drawn
    gl_PointSize = 0.0;
    return;
  }
  float flags = rgbFlags.w;
  float verdict = mod(flags, 8.0);
  float coloured = mod(floor(flags / 64.0), 2.0);
  if (truthMode > 0.5) vColour = palette[int(verdict + 0.5)];
  else vColour = coloured > 0.5 ? rgbFlags.rgb / 255.0 : heightColour(h);
  vec4 mv = modelViewMatrix * vec4(centre, 1.0);
  gl_Position = projectionMatrix * mv;
  gl_PointSize = clamp(blockSize * pointScale / max(-mv.z, 1e-3), 1.5, 96.0);
}`;

const fragmentShader = /* glsl */ `
varying vec3 vColour;
void main() { gl_FragColor = vec4(vColour, 1.0); }`;

// Merges the cells `list` (indices into the file's arrays) into blocks of 2^level cells:
// the block's index, its mean grid colour, coloured if any cell is, and the most severe verdict
// (the lowest code, as in the score's plan view). Appends them to out.
function appendBlocks(list, level, ijk, rgb, flags, out) {
  if (level === 0) {
    for (const c of list) out.push(ijk[3 * c], ijk[3 * c + 1], ijk[3 * c + 2],
                                   rgb[3 * c], rgb[3 * c + 1], rgb[3 * c + 2], flags[c], 1);
    return;
  }
  const blocks = new Map();
  for (const c of list) {
    const i = ijk[3 * c] >> level, j = ijk[3 * c + 1] >> level, k = ijk[3 * c + 2] >> level;
    const key = i + 4096 * (j + 4096 * k);
    let b = blocks.get(key);
    if (!b) blocks.set(key, b = [i, j, k, 0, 0, 0, 0, 0, FLAG_OCCUPIED | VERDICT_MASK, 0]);
    const f = flags[c];
    if (f & FLAG_COLOURED) {
      b[3] += rgb[3 * c]; b[4] += rgb[3 * c + 1]; b[5] += rgb[3 * c + 2]; ++b[6];
    }
    b[7] |= f & (FLAG_OCCUPIED | FLAG_COLOURED);
    b[8] = Math.min(b[8] & VERDICT_MASK, f & VERDICT_MASK);
    ++b[9];
  }
  for (const b of blocks.values()) {
    const n = Math.max(b[6], 1);
    out.push(b[0], b[1], b[2], b[3] / n, b[4] / n, b[5] / n, b[7] | b[8], b[9]);
  }
}

export class Cells {
  // scene: scene.json; bytes: ArrayBuffer of cells.bin.
  constructor(scene, bytes) {
    const c = scene.cells;
    const n = c.count;
    if (bytes.byteLength !== 10 * n)
      throw new Error(`cells.bin holds ${bytes.byteLength} bytes, scene.json says ${n} cells`);
    this.count = n;
    this.occupied = c.occupied;
    this.hasTruth = c.has_truth;
    this.grid = scene.grid;
    this.floorZ = scene.floor_z;
    const ijk = new Uint16Array(bytes, c.ijk_offset, 3 * n);
    const rgb = new Uint8Array(bytes, c.rgb_offset, 3 * n);
    const flags = new Uint8Array(bytes, c.flags_offset, n);
    const [nx, ny, nz] = this.grid.dims;
    const s = this.grid.cell_size;
    const [ox, oy, oz] = this.grid.origin;

    // Per layer counts of the two drawn sets, so that the cells passing a height cut cost one
    // pass over the layers rather than over the cells.
    this.layerCounts = { colour: new Uint32Array(nz), truth: new Uint32Array(nz) };
    this.perVerdict = new Uint32Array(8);
    for (let i = 0; i < n; ++i) {
      const k = ijk[3 * i + 2];
      this.layerCounts.truth[k]++;
      if (flags[i] & FLAG_OCCUPIED) this.layerCounts.colour[k]++;
      this.perVerdict[flags[i] & VERDICT_MASK]++;
    }

    // The box of the cells themselves (a grid is often larger than what it saw): the first view.
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < 3 * n; i += 3)
      for (let a = 0; a < 3; ++a) {
        lo[a] = Math.min(lo[a], ijk[i + a]);
        hi[a] = Math.max(hi[a], ijk[i + a] + 1);
      }
    this.bounds = n === 0 ? null : new THREE.Box3(
      new THREE.Vector3(ox + lo[0] * s, oy + lo[1] * s, oz + lo[2] * s),
      new THREE.Vector3(ox + hi[0] * s, oy + hi[1] * s, oz + hi[2] * s));

    // Cells by chunk; the file's order (occupied first) survives within each chunk.
    const cx = Math.ceil(nx / CHUNK), cy = Math.ceil(ny / CHUNK);
    const chunkOf = (i) => Math.floor(ijk[3 * i] / CHUNK) +
        cx * (Math.floor(ijk[3 * i + 1] / CHUNK) + cy * Math.floor(ijk[3 * i + 2] / CHUNK));
    const byChunk = new Map();
    for (let i = 0; i < n; ++i) {
      const key = chunkOf(i);
      let list = byChunk.get(key);
      if (!list) byChunk.set(key, list = []);
      list.push(i);
    }

    const shared = {
      origin: { value: new THREE.Vector3(ox, oy, oz) },
      floorZ: { value: this.floorZ },
      cutMin: { value: -1e9 },
      cutMax: { value: 1e9 },
      truthMode: { value: 0 },
      pointScale: { value: 600 },
      palette: { value: Array.from({ length: 8 }, () => new THREE.Color(0.5, 0.5, 0.5)) },
      heightTop: { value: Math.min(Math.max(oz + nz * s - this.floorZ, s), 2.5) },
    };
    for (const v of scene.verdicts)
      shared.palette.value[v.code] = new THREE.Color(v.rgb[0] / 255, v.rgb[1] / 255, v.rgb[2] / 255);
    this.uniforms = shared;
    this.materials = [];
    for (let level = 0; level < LEVELS; ++level)
      this.materials.push(new THREE.ShaderMaterial({
        vertexShader, fragmentShader,
        uniforms: { ...shared, blockSize: { value: s * (1 << level) } },
      }));

    // Each chunk's buffer: for each level, its colour-mode points then its truth-mode points;
    // at level 0 the truth-mode points are the colour-mode ones followed by the truth's extra
    // cells, so the two ranges overlap.
    this.group = new THREE.Group();
    this.chunks = [];
    for (const list of byChunk.values()) {
      const occupiedList = list.filter((i) => flags[i] & FLAG_OCCUPIED);
      const out = [];
      const ranges = [];
      appendBlocks(list, 0, ijk, rgb, flags, out);
      ranges.push({ colour: [0, occupiedList.length], truth: [0, list.length] });
      for (let level = 1; level < LEVELS; ++level) {
        const start = out.length / 8;
        appendBlocks(occupiedList, level, ijk, rgb, flags, out);
        const mid = out.length / 8;
        appendBlocks(list, level, ijk, rgb, flags, out);
        ranges.push({ colour: [start, mid - start], truth: [mid, out.length / 8 - mid] });
      }
      const points = out.length / 8;
      const positions = new Float32Array(3 * points);
      const colourFlags = new Uint8Array(4 * points);
      for (let p = 0; p < points; ++p) {
        for (let a = 0; a < 3; ++a) positions[3 * p + a] = out[8 * p + a];
        for (let a = 0; a < 4; ++a) colourFlags[4 * p + a] = Math.round(out[8 * p + 3 + a]);
      }
      // Vertex formats of 4 bytes (float32, 4 x uint8): ANGLE converts three-component 8- and
      // 16-bit attributes on the CPU at every draw.
      const position = new THREE.BufferAttribute(positions, 3);
      const rgbFlags = new THREE.BufferAttribute(colourFlags, 4);
      const first = list[0];
      const ci = Math.floor(ijk[3 * first] / CHUNK), cj = Math.floor(ijk[3 * first + 1] / CHUNK),
            ck = Math.floor(ijk[3 * first + 2] / CHUNK);
      const lo = new THREE.Vector3(ox + ci * CHUNK * s, oy + cj * CHUNK * s, oz + ck * CHUNK * s);
      const hi = lo.clone().addScalar(CHUNK * s);
      const sphere = new THREE.Box3(lo, hi).getBoundingSphere(new THREE.Sphere());
      const objects = this.materials.map((material) => {
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', position);
        geometry.setAttribute('rgbFlags', rgbFlags);
        geometry.boundingSphere = sphere;  // indices are no world positions: bounds are given
        const object = new THREE.Points(geometry, material);
        object.frustumCulled = false;  // update() culls per chunk and counts what it draws
        object.visible = false;
        this.group.add(object);
        return object;
      });
      this.chunks.push({ sphere, ranges, objects, cells: list.length,
                         occupiedCells: occupiedList.length });
    }
    this.cut = { min: -Infinity, max: Infinity };
    this.detail = 'auto';
    this.pointBudget = POINT_BUDGET;
    this.drawn = { points: 0, chunks: 0, levels: new Array(LEVELS).fill(0) };
    this.frustum = new THREE.Frustum();
    this.setMode('colour');
  }

  // 'colour': the cells called occupied; 'truth': those plus the missed and false free cells.
  setMode(mode) {
    if (mode === 'truth' && !this.hasTruth) throw new Error('this run has no truth');
    this.mode = mode;
    this.uniforms.truthMode.value = mode === 'truth' ? 1 : 0;
  }

  // 'auto': levels of detail by distance; 'full': every cell (for tests and close looks).
  setDetail(detail) { this.detail = detail; }

  // Heights above the floor [m]: cells (blocks) whose centre lies in [min, max) are drawn.
  setCut(min, max) {
    this.cut = { min, max };
    this.uniforms.cutMin.value = Number.isFinite(min) ? min : -1e9;
    this.uniforms.cutMax.value = Number.isFinite(max) ? max : 1e9;
  }

  // Chooses what to draw from this camera: chunks in view, each at the coarsest level whose
  // blocks still cover at most DETAIL_PX pixels; when that comes to more than the point
  // budget (this.pointBudget), the pixel bound grows until it fits (or the coarsest level is
  // reached).
  update(camera) {
    camera.updateMatrixWorld();
    this.frustum.setFromProjectionMatrix(
      new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse));
    const s = this.grid.cell_size;
    const scale = this.uniforms.pointScale.value;
    const inView = [];
    for (const chunk of this.chunks) {
      for (const object of chunk.objects) object.visible = false;
      if (!this.frustum.intersectsSphere(chunk.sphere)) continue;
      const distance = Math.max(
        camera.position.distanceTo(chunk.sphere.center) - chunk.sphere.radius, 1e-3);
      inView.push({ chunk, distance, cellPx: (s * scale) / distance });
    }
    // Nearest chunks first: their points hide much of what lies behind, and a software
    // renderer's early depth test then skips those fragments' shading.
    inView.sort((a, b) => a.distance - b.distance);
    // minLevel: the finest level any chunk may take, raised when the pixel bound alone cannot
    // meet the budget (the chunk around the camera is always near, however coarse the bound).
    const levelFor = (cellPx, boundPx, minLevel) => {
      let level = minLevel;
      while (level + 1 < LEVELS && cellPx * (1 << (level + 1)) <= boundPx) ++level;
      return level;
    };
    const pointsAt = (boundPx, minLevel) => inView.reduce((sum, { chunk, cellPx }) =>
      sum + chunk.ranges[levelFor(cellPx, boundPx, minLevel)][this.mode][1], 0);
    let boundPx = DETAIL_PX, minLevel = 0;
    if (this.detail === 'full') boundPx = 0;
    else {
      for (let tries = 0; tries < 12 && pointsAt(boundPx, 0) > this.pointBudget; ++tries)
        boundPx *= 1.5;
      while (minLevel + 1 < LEVELS && pointsAt(boundPx, minLevel) > this.pointBudget) ++minLevel;
    }
    const drawn = { points: 0, chunks: inView.length, levels: new Array(LEVELS).fill(0) };
    inView.forEach(({ chunk, cellPx }, order) => {
      const level = levelFor(cellPx, boundPx, minLevel);
      const object = chunk.objects[level];
      object.renderOrder = order;
      const [start, count] = chunk.ranges[level][this.mode];
      object.visible = true;
      object.geometry.setDrawRange(start, count);
      drawn.points += count;
      drawn.levels[level] += count;
    });
    this.drawn = drawn;
  }

  // Cells of the mode's set (what full detail would draw with everything in view).
  drawnCells() {
    return this.mode === 'truth' ? this.count : this.occupied;
  }

  // Points the last update() drew, and of how many chunks in view.
  drawnPoints() { return this.drawn; }

  // Cells of the mode's set that pass the height cut.
  visibleCells() {
    const counts = this.layerCounts[this.mode];
    const { origin, cell_size: s } = this.grid;
    let total = 0;
    for (let k = 0; k < counts.length; ++k) {
      const h = origin[2] + (k + 0.5) * s - this.floorZ;
      if (h >= this.cut.min && h < this.cut.max) total += counts[k];
    }
    return total;
  }

  // pixelsPerMetreAtUnitDepth: drawing-buffer height / (2 tan(fov / 2)).
  setPointScale(pixelsPerMetreAtUnitDepth) {
    this.uniforms.pointScale.value = pixelsPerMetreAtUnitDepth;
  }
}
