// The TubeVote report page (an ES module; loader.js resolves its imports).
// Data: the JSON of #tv-data (MakeReportData, tvReportPage.h).
import * as THREE from 'tv:three';
import { OrbitControls } from 'tv:orbit';

const data = JSON.parse(document.getElementById('tv-data').textContent);
const units = data.units || 'mm';
const $ = (id) => document.getElementById(id);

function decode(base64, Type) {
  if (!base64) return new Type(0);
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Type(bytes.buffer);
}
const positions = decode(data.positions, Float32Array);
const radii = decode(data.radii, Float32Array);
const branches = data.branches || [];
const measurements = data.branchMeasurements || [];

// ---- The colour map (viridis, 9 stops; the browser test has the same table).
const VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
let rmin = Infinity, rmax = -Infinity;
for (const r of radii) { rmin = Math.min(rmin, r); rmax = Math.max(rmax, r); }
if (!(rmax >= rmin)) { rmin = 0; rmax = 1; }
function radiusColor(r) { // RGB in 0..1
  const t = rmax > rmin ? Math.min(1, Math.max(0, (r - rmin) / (rmax - rmin))) : 0.5;
  const x = t * (VIRIDIS.length - 1), k = Math.min(VIRIDIS.length - 2, Math.floor(x)), f = x - k;
  return VIRIDIS[k].map((c, i) => (c + f * (VIRIDIS[k + 1][i] - c)) / 255);
}

function fmt(v, digits = 3) {
  if (v === null || v === undefined) return '';
  if (typeof v !== 'number') return String(v);
  if (!Number.isFinite(v)) return 'nan';
  if (Number.isInteger(v)) return String(v);
  return v.toPrecision(digits).replace(/\.?0+$/, '').replace(/\.?0+e/, 'e');
}
function element(tag, attributes = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

// ---- Header, run record, parameters, timings, warnings.
const run = data.run || {};
const summary = data.summary || {};
$('tv-title').textContent = 'TubeVote report: ' + (run.input || data.folder);
const plural = (n, word) => `${n} ${word}${n === 1 ? '' : 's'}`;
$('tv-subtitle').textContent = `${plural(summary.numberOfBranches ?? branches.length, 'branch').replace('branchs', 'branches')}, ` +
  `${plural(summary.numberOfJunctions ?? 0, 'junction')}, ${plural(summary.numberOfComponents ?? 0, 'component')}, ` +
  `${fmt(summary.totalLength ?? 0, 4)} ${units} of centerline; radius ${fmt(rmin)} .. ${fmt(rmax)} ${units}`;
function fillKeys(table, entries) {
  for (const [k, v] of entries) {
    const tr = element('tr');
    tr.append(element('th', {}, k), element('td', {}, fmt(v, 6)));
    table.append(tr);
  }
}
fillKeys($('tv-run'), [['folder', data.folder], ['run id', run.id], ['TubeVote', run.tubevoteVersion],
  ['input', run.inputPath || run.input], ['input bytes', run.inputBytes], ['input CRC-32', run.inputCRC32],
  ['coordinates', `${data.coordinateSystem}, ${units}`]]);
fillKeys($('tv-parameters'), Object.entries(data.parameters || {}));
const timings = data.timings || [];
fillKeys($('tv-timings'), timings.map((t) => [t.step, fmt(t.seconds, 3) + ' s']).concat(
  timings.length ? [['total', fmt(timings.reduce((s, t) => s + t.seconds, 0), 3) + ' s']] : [['', 'not recorded by this run']]));
const extraction = data.extraction || {};
fillKeys($('tv-extraction'), Object.entries(extraction));
const warnings = [];
const count = (key) => extraction[key] || 0;
if (count('componentsDroppedBySize')) warnings.push(`${count('componentsDroppedBySize')} tiny clusters of centerline voxels dropped (below ${count('minimumComponentSize')} voxels)`);
if (count('componentsDroppedByLength')) warnings.push(`${count('componentsDroppedByLength')} components shorter than ${count('minimumComponentLength')} ${units} dropped`);
if (count('gapsBridged')) warnings.push(`${count('gapsBridged')} gaps bridged`);
if (count('foregroundBridges')) warnings.push(`${count('foregroundBridges')} components joined along the mask`);
if (count('surfaceBridges')) warnings.push(`${count('surfaceBridges')} components joined over the surface`);
if (count('recoveredBranches')) warnings.push(`${count('recoveredBranches')} branches traced from the uncovered surface`);
if ((summary.numberOfComponents || 0) > 1) warnings.push(`${summary.numberOfComponents} components (one tube tree gives one)`);
if (summary.numberOfCycles) warnings.push(`${summary.numberOfCycles} cycles`);
for (const note of data.notes || []) warnings.push(note);
if (data.surface.note) warnings.push('surface: ' + data.surface.note);
const list = $('tv-warnings');
if (!warnings.length) list.append(element('li', { class: 'none' }, 'none'));
for (const w of warnings) list.append(element('li', {}, w));
$('tv-footer').textContent = `Written by TubeVote ${run.tubevoteVersion || ''}. 3-D view: ` +
  `${data.renderer.name} ${data.renderer.version} (${data.renderer.licence} licence, inlined). ` +
  'The page needs no network.';

// ---- Tables (sortable).
function makeTable(table, columns, rows, onRow) {
  const head = element('tr');
  const body = table.tBodies[0];
  let sortKey = null, up = true;
  function fill() {
    body.replaceChildren();
    const order = rows.slice();
    if (sortKey !== null) {
      const c = columns[sortKey];
      order.sort((a, b) => {
        const x = c.value(a), y = c.value(b);
        const d = typeof x === 'number' && typeof y === 'number' ? (Number.isNaN(x) ? 1 : Number.isNaN(y) ? -1 : x - y)
          : String(x).localeCompare(String(y));
        return up ? d : -d;
      });
    }
    for (const row of order) {
      const tr = element('tr', { 'data-id': row.id });
      for (const c of columns) tr.append(element('td', {}, fmt(c.value(row), c.digits || 4)));
      if (onRow) tr.addEventListener('click', () => onRow(row, tr));
      body.append(tr);
    }
  }
  columns.forEach((c, i) => {
    const th = element('th', { title: c.title || c.name }, c.name);
    th.addEventListener('click', () => {
      up = sortKey === i ? !up : true; sortKey = i;
      for (const h of head.children) h.className = '';
      th.className = up ? 'sorted-up' : 'sorted-down';
      fill();
    });
    head.append(th);
  });
  table.tHead.append(head);
  fill();
}
const nanIfNull = (v) => (v === null || v === undefined ? NaN : v);
const branchColumns = [
  { name: 'branch', value: (m) => m.id },
  { name: 'component', value: (m) => m.component },
  { name: `length (${units})`, value: (m) => m.length },
  { name: `mean radius (${units})`, value: (m) => m.meanRadius },
  { name: `min radius (${units})`, value: (m) => m.minimumRadius },
  { name: `max radius (${units})`, value: (m) => m.maximumRadius },
  { name: 'tortuosity', value: (m) => nanIfNull(m.tortuosity), title: 'length / chord' },
  { name: 'angle (deg)', value: (m) => nanIfNull(m.angleToReferenceAxis), title: 'angle of the chord to the reference axis' },
  { name: 'start', value: (m) => m.startType },
  { name: 'end', value: (m) => m.endType },
  { name: 'vertices', value: (m) => m.numberOfVertices },
];
$('tv-branch-count').textContent = `(${measurements.length})`;
makeTable($('tv-branches'), branchColumns, measurements, (m) => selectBranch(m.id, false));
makeTable($('tv-components'), [
  { name: 'component', value: (c) => c.id },
  { name: 'branches', value: (c) => c.numberOfBranches },
  { name: 'junctions', value: (c) => c.numberOfJunctions },
  { name: 'endpoints', value: (c) => c.numberOfEndpoints },
  { name: 'cycles', value: (c) => c.numberOfCycles },
  { name: `length (${units})`, value: (c) => c.totalLength },
  { name: `tube volume (${units}³)`, value: (c) => c.volume },
], data.components || []);

// ---- Plots (SVG).
const SVG = 'http://www.w3.org/2000/svg';
function svgElement(tag, attributes, text) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}
function axes(svg, x0, x1, y0, y1, xLabel, yLabel) {
  const L = 50, R = 410, T = 12, B = 222;
  const sx = (x) => L + ((x - x0) / (x1 - x0 || 1)) * (R - L);
  const sy = (y) => B - ((y - y0) / (y1 - y0 || 1)) * (B - T);
  svg.append(svgElement('path', { d: `M${L},${T}V${B}H${R}`, stroke: '#555', fill: 'none' }));
  for (let k = 0; k <= 4; ++k) {
    const x = x0 + (k / 4) * (x1 - x0), y = y0 + (k / 4) * (y1 - y0);
    svg.append(svgElement('text', { x: sx(x), y: B + 14, 'text-anchor': 'middle' }, fmt(x, 3)));
    svg.append(svgElement('text', { x: L - 4, y: sy(y) + 4, 'text-anchor': 'end' }, fmt(y, 3)));
  }
  svg.append(svgElement('text', { x: (L + R) / 2, y: 252, 'text-anchor': 'middle' }, xLabel));
  svg.append(svgElement('text', { x: 12, y: (T + B) / 2, transform: `rotate(-90 12 ${(T + B) / 2})`, 'text-anchor': 'middle' }, yLabel));
  return { sx, sy };
}
function histogram(svg, values, label) {
  values = values.filter(Number.isFinite);
  if (!values.length) { svg.append(svgElement('text', { x: 210, y: 130, 'text-anchor': 'middle' }, 'no branches')); return; }
  let lo = Math.min(...values), hi = Math.max(...values);
  if (hi === lo) { lo -= 0.5; hi += 0.5; }
  const bins = Math.max(5, Math.min(30, Math.ceil(Math.sqrt(values.length)) + 2));
  const counts = new Array(bins).fill(0);
  for (const v of values) counts[Math.min(bins - 1, Math.floor(((v - lo) / (hi - lo)) * bins))]++;
  const { sx, sy } = axes(svg, lo, hi, 0, Math.max(...counts), label, 'branches');
  counts.forEach((c, k) => {
    const x = sx(lo + (k / bins) * (hi - lo)), w = sx(lo + ((k + 1) / bins) * (hi - lo)) - x;
    svg.append(svgElement('rect', { x, y: sy(c), width: Math.max(1, w - 1), height: sy(0) - sy(c), fill: '#3b518b' }));
  });
}
histogram($('tv-plot-radii'), measurements.map((m) => m.meanRadius), `mean radius (${units})`);
histogram($('tv-plot-lengths'), measurements.map((m) => m.length), `length (${units})`);

// The longest path: the farthest vertex from the farthest vertex (Dijkstra twice).
const vertexCount = radii.length;
const adjacency = Array.from({ length: vertexCount }, () => []);
const point = (i) => new THREE.Vector3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
for (const [a, b] of data.edges || []) {
  const d = point(a).distanceTo(point(b));
  adjacency[a].push([b, d]); adjacency[b].push([a, d]);
}
function dijkstra(source) {
  const dist = new Float64Array(vertexCount).fill(Infinity), previous = new Int32Array(vertexCount).fill(-1);
  const heap = []; dist[source] = 0;
  const push = (item) => { heap.push(item); let i = heap.length - 1; while (i > 0) { const p = (i - 1) >> 1; if (heap[p][0] <= heap[i][0]) break; [heap[p], heap[i]] = [heap[i], heap[p]]; i = p; } };
  const pop = () => { const top = heap[0], last = heap.pop(); if (heap.length) { heap[0] = last; let i = 0; for (;;) { const l = 2 * i + 1, r = l + 1; let m = i; if (l < heap.length && heap[l][0] < heap[m][0]) m = l; if (r < heap.length && heap[r][0] < heap[m][0]) m = r; if (m === i) break; [heap[m], heap[i]] = [heap[i], heap[m]]; i = m; } } return top; };
  push([0, source]);
  while (heap.length) {
    const [d, u] = pop();
    if (d > dist[u]) continue;
    for (const [v, w] of adjacency[u]) if (d + w < dist[v]) { dist[v] = d + w; previous[v] = u; push([dist[v], v]); }
  }
  let far = source;
  for (let i = 0; i < vertexCount; ++i) if (Number.isFinite(dist[i]) && dist[i] > dist[far]) far = i;
  return { dist, previous, far };
}
function longestPath() {
  let best = { length: -1, path: [] };
  const seen = new Uint8Array(vertexCount);
  for (let s = 0; s < vertexCount; ++s) {
    if (seen[s]) continue;
    const first = dijkstra(s);
    for (let i = 0; i < vertexCount; ++i) if (Number.isFinite(first.dist[i])) seen[i] = 1;
    const second = dijkstra(first.far);
    if (second.dist[second.far] > best.length) {
      const path = [];
      for (let v = second.far; v !== -1; v = second.previous[v]) path.push(v);
      best = { length: second.dist[second.far], path, dist: second.dist };
    }
  }
  return best;
}
{
  const svg = $('tv-plot-profile');
  const best = vertexCount ? longestPath() : { path: [] };
  if (best.path.length < 2) svg.append(svgElement('text', { x: 210, y: 130, 'text-anchor': 'middle' }, 'no path'));
  else {
    const s = best.path.map((v) => best.dist[v]).reverse(), r = best.path.map((v) => radii[v]).reverse();
    const { sx, sy } = axes(svg, 0, best.length, 0, Math.max(...r) * 1.1, `arc length (${units})`, `radius (${units})`);
    svg.append(svgElement('polyline', { points: s.map((x, k) => `${sx(x)},${sy(r[k])}`).join(' '), fill: 'none', stroke: '#21908d', 'stroke-width': 1.5 }));
  }
}

// ---- The colour bar.
$('tv-colorbar-title').textContent = `radius (${units})`;
$('tv-colorbar-ramp').style.background = 'linear-gradient(to top, ' +
  VIRIDIS.map((c, k) => `rgb(${c.join(',')}) ${(100 * k) / (VIRIDIS.length - 1)}%`).join(', ') + ')';
for (let k = 0; k <= 4; ++k) {
  const span = element('span', {}, fmt(rmin + (k / 4) * (rmax - rmin), 3));
  span.style.top = `${100 - 25 * k}%`;
  $('tv-colorbar-labels').append(span);
}

// ---- The 3-D view.
const canvas = $('tv-canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(canvas.clientWidth, canvas.clientHeight, false);
const scene = new THREE.Scene();
scene.background = new THREE.Color(1, 1, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x606060, 1.6));
const light = new THREE.DirectionalLight(0xffffff, 1.6);
scene.add(light);

const box = new THREE.Box3();
for (let i = 0; i < vertexCount; ++i) box.expandByPoint(point(i));
const surface = data.surface;
let surfaceObject = null;
if (surface.kind !== 'missing') {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(decode(surface.positions, Float32Array), 3));
  if (surface.kind === 'triangles') {
    geometry.setIndex(new THREE.BufferAttribute(decode(surface.triangles, Uint32Array), 1));
    geometry.computeVertexNormals();
    surfaceObject = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
      color: 0xb8b8c0, transparent: true, opacity: 0.25, depthWrite: false, side: THREE.DoubleSide }));
  } else {
    surfaceObject = new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0x888899, size: 2, sizeAttenuation: false, transparent: true, opacity: 0.5 }));
  }
  surfaceObject.renderOrder = 1; // after the opaque tubes
  geometry.computeBoundingBox();
  box.union(geometry.boundingBox);
  scene.add(surfaceObject);
  $('tv-surface-note').textContent = `Surface: ${surface.source} (${surface.inputCells} ${surface.kind === 'points' ? 'points' : 'triangles'}` +
    (surface.displayCells < surface.inputCells ? `, shown decimated to ${surface.displayCells}` : '') + ').';
} else {
  $('tv-surface-note').textContent = 'The surface is not shown: ' + (surface.note || 'no input surface') + '.';
}
const size = box.getSize(new THREE.Vector3()).length() || 1;
const center = box.getCenter(new THREE.Vector3());

// Tubes: one mesh per branch, rings of 10 around each vertex, coloured by radius.
const SIDES = 10, tubeScale = 0.5, minimumTube = 0.003 * size;
const branchMeshes = [];
function tubeGeometry(ids) {
  const n = ids.length, pos = new Float32Array(n * SIDES * 3), col = new Float32Array(n * SIDES * 3), index = [];
  let normal = null;
  for (let k = 0; k < n; ++k) {
    const p = point(ids[k]);
    const t = point(ids[Math.min(n - 1, k + 1)]).sub(point(ids[Math.max(0, k - 1)])).normalize();
    if (!normal) { // any vector across the first tangent
      normal = Math.abs(t.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
    }
    normal = normal.clone().sub(t.clone().multiplyScalar(normal.dot(t))).normalize(); // parallel transport
    const binormal = new THREE.Vector3().crossVectors(t, normal);
    const radius = Math.max(minimumTube, tubeScale * radii[ids[k]]);
    // three.js works in linear RGB and writes sRGB: the map's sRGB colours, linearised.
    const c = new THREE.Color().setRGB(...radiusColor(radii[ids[k]]), THREE.SRGBColorSpace).toArray();
    for (let j = 0; j < SIDES; ++j) {
      const a = (2 * Math.PI * j) / SIDES, q = (k * SIDES + j) * 3;
      const offset = normal.clone().multiplyScalar(Math.cos(a)).add(binormal.clone().multiplyScalar(Math.sin(a)));
      pos[q] = p.x + radius * offset.x; pos[q + 1] = p.y + radius * offset.y; pos[q + 2] = p.z + radius * offset.z;
      col[q] = c[0]; col[q + 1] = c[1]; col[q + 2] = c[2];
      if (k + 1 < n) {
        const a0 = k * SIDES + j, a1 = k * SIDES + ((j + 1) % SIDES), b0 = a0 + SIDES, b1 = a1 + SIDES;
        index.push(a0, b0, a1, a1, b0, b1);
      }
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  g.setIndex(index);
  g.computeVertexNormals();
  return g;
}
const shaded = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide });
const flat = new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide });
branches.forEach((ids, b) => {
  if (ids.length < 2) return;
  const mesh = new THREE.Mesh(tubeGeometry(ids), shaded);
  mesh.userData.branch = measurements[b] ? measurements[b].id : b;
  branchMeshes.push(mesh);
  scene.add(mesh);
});
const highlight = new THREE.MeshBasicMaterial({ color: 0xff3030 });

const camera = new THREE.PerspectiveCamera(30, canvas.clientWidth / canvas.clientHeight, size / 1000, size * 20);
// View across the thinnest extent of the box (the tree's plane faces us).
const extent = box.getSize(new THREE.Vector3());
const across = extent.x <= extent.y && extent.x <= extent.z ? new THREE.Vector3(1, 0, 0)
  : extent.y <= extent.z ? new THREE.Vector3(0, -1, 0) : new THREE.Vector3(0, 0, 1);
camera.up.set(0, 0, 1);
if (across.z !== 0) camera.up.set(0, 1, 0);
camera.position.copy(center).add(across.multiplyScalar(1.9 * size));
camera.lookAt(center);
const controls = new OrbitControls(camera, canvas);
controls.target.copy(center);
controls.update();
function render() {
  light.position.copy(camera.position);
  renderer.render(scene, camera);
}
controls.addEventListener('change', render);

// Picking.
let selected = null;
const pickHint = $('tv-pick').textContent;
function selectBranch(id, scroll) {
  for (const m of branchMeshes) m.material = m.userData.branch === id ? highlight : shaded;
  for (const tr of document.querySelectorAll('#tv-branches tr.selected')) tr.classList.remove('selected');
  const row = document.querySelector(`#tv-branches tbody tr[data-id="${id}"]`);
  const m = measurements.find((x) => x.id === id);
  if (row) { row.classList.add('selected'); if (scroll) row.scrollIntoView({ block: 'nearest' }); }
  $('tv-pick').textContent = id === null ? pickHint : m ? `branch ${m.id}: length ${fmt(m.length)} ${units}, mean radius ${fmt(m.meanRadius)} ${units}` +
    ` (${fmt(m.minimumRadius)} .. ${fmt(m.maximumRadius)}), tortuosity ${fmt(nanIfNull(m.tortuosity))}` : '';
  selected = id;
  render();
}
const raycaster = new THREE.Raycaster();
let downAt = null;
canvas.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
function pickAt(clientX, clientY, scroll = true) {
  const r = canvas.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1), camera);
  const hit = raycaster.intersectObjects(branchMeshes)[0];
  if (hit) selectBranch(hit.object.userData.branch, scroll);
}
canvas.addEventListener('pointerup', (e) => {
  if (!downAt || Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4) return; // a drag
  pickAt(e.clientX, e.clientY);
});

// ---- Draw, then the self-check the browser test reads: one frame with
// flat (unlit) tubes and no surface, pixels read where graph vertices project.
render();
function selfCheck() {
  if (surfaceObject) surfaceObject.visible = false;
  for (const m of branchMeshes) m.material = flat;
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const matrix = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
  const step = Math.max(1, Math.floor(vertexCount / 400));
  const pixels = new Uint8Array(4 * w * h); // one read: no stall per pixel
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  const samples = [];
  for (let i = 0; i < vertexCount; i += step) {
    const q = point(i).applyMatrix4(matrix);
    const x = Math.round(((q.x + 1) / 2) * w - 0.5), y = Math.round(((q.y + 1) / 2) * h - 0.5);
    if (x < 0 || y < 0 || x >= w || y >= h) continue;
    const o = 4 * (y * w + x);
    samples.push([i, x, y, pixels[o], pixels[o + 1], pixels[o + 2]]);
  }
  const corner = Array.from(pixels.slice(4 * (w + 1), 4 * (w + 1) + 3));
  if (surfaceObject) surfaceObject.visible = true;
  for (const m of branchMeshes) m.material = m.userData.branch === selected ? highlight : shaded;
  render();
  return { buffer: [w, h], matrix: matrix.elements, samples, corner };
}
const check = selfCheck();

// A click on the middle of the longest branch (pickAt, as the canvas's
// pointerup calls it): the branch the ray hits, the table row selected and
// the tube highlighted, then the selection cleared.
function pickCheck() {
  let longest = -1;
  branches.forEach((ids, b) => { if (ids.length >= 2 && (longest < 0 || ids.length > branches[longest].length)) longest = b; });
  if (longest < 0) return null;
  const expected = measurements[longest] ? measurements[longest].id : longest;
  const middle = point(branches[longest][branches[longest].length >> 1]).project(camera);
  const r = canvas.getBoundingClientRect();
  pickAt(r.left + ((middle.x + 1) / 2) * r.width, r.top + ((1 - middle.y) / 2) * r.height, false); // the page stays where it is
  const row = document.querySelector('#tv-branches tbody tr.selected');
  const lit = branchMeshes.filter((m) => m.material === highlight).map((m) => m.userData.branch);
  const result = { expected, picked: selected, row: row ? Number(row.dataset.id) : null, highlighted: lit };
  selectBranch(null, false);
  return result;
}
const pick = pickCheck();
const test = $('tv-test');
test.textContent = JSON.stringify({
  state: 'ready',
  branchRows: document.querySelectorAll('#tv-branches tbody tr').length,
  componentRows: document.querySelectorAll('#tv-components tbody tr').length,
  surface: surface.kind, displayCells: surface.displayCells || 0,
  radiusRange: [rmin, rmax], viridis: VIRIDIS, check, pick, scrollY: window.scrollY, errors: window.tvErrors,
});
$('tv-status').dataset.state = window.tvErrors.length ? 'error' : 'ready';
if (!window.tvErrors.length) $('tv-status').textContent = '';
