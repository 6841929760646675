// The viewer of `ctamp view` (docs/viewer.md). Deliberately "dumb": the C++ side computes every
// pose; this file draws primitives (box, cylinder, sphere, capsule, all along their own z
// axis like FCL's) at the poses of the current animation frame, and offers orbit controls,
// play/pause, a time slider, the current action's sequence line and the TCP interval boxes;
// the locations as outlines on their surfaces, a floor grid, and for a rejection the culprit
// with its reason and target.
//
// Input: <script type="application/json" id="ctamp-data"> (format "ctamp-viewer", written by
// src/ctamp/viz/viewer.cc). Output for tests: <div id="status"> reads "ok shapes=N robot=R
// frames=F t=T under_panel=K" after the first render
// (K: robot shapes whose centre the panel covers), or "error: ..." when something failed.
// URL fragment: #t=SECONDS or #u=FRACTION (0..1) sets the time and pauses; &boxes=1 shows the
// TCP interval boxes.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const kColors = {
  robot: 0x9ea3a8,
  hand: 0x4a4f55,
  culprit: 0xe53935,
  culpritTarget: 0xff9800,
  location: 0x263238,
  box: 0x1e88e5,
  boxCurrent: 0xff6f00,
  background: 0xeef1f4,
  grid: 0xc5ccd3,
  gridCentre: 0x9aa5b1,
};
// Fixed bodies, in scene order: the first (the table) wood, the others (rack, tray, ...) each
// their own colour, so that a tray on the table stands out.
const kFixedColors = [0xc19a6b, 0x78909c, 0x6d8b74, 0xb0885a, 0x8d7b9e, 0x9c6b5e];
// Objects: distinct colours that are neither the culprit's red nor the wood of fixed bodies.
const kObjectColors = [0x43a047, 0x1e88e5, 0xfdd835, 0x8e24aa, 0x00acc1, 0xfb8c00, 0x6d4c41];

// The status line is also logged, so that a headless browser's log shows it.
const consoleError = console.error.bind(console);
function setStatus(text) {
  const el = document.getElementById('status');
  if (el) el.textContent = text;
  (text.startsWith('error') ? consoleError : console.log)('ctamp-viewer status: ' + text);
}

function fail(message) {
  setStatus('error: ' + message);
}

// Whatever three.js reports with console.error (shader or WebGL context failures) turns the
// status into an error too.
console.error = (...args) => {
  consoleError(...args);
  fail(args.map(String).join(' '));
};

window.addEventListener('error', (e) => fail(e.message || String(e)));
window.addEventListener('unhandledrejection', (e) => fail(String(e.reason)));

// A three.js geometry for one shape; cylinders and capsules are built along y by three.js and
// turned to lie along z.
function makeGeometry(shape) {
  const s = shape.size;
  switch (shape.type) {
    case 'box':
      return new THREE.BoxGeometry(s[0], s[1], s[2]);
    case 'cylinder':
      return new THREE.CylinderGeometry(s[0], s[0], s[1], 32).rotateX(Math.PI / 2);
    case 'capsule':
      return new THREE.CapsuleGeometry(s[0], s[1], 8, 24).rotateX(Math.PI / 2);
    case 'sphere':
      return new THREE.SphereGeometry(s[0], 24, 16);
    case 'mesh': {
      // A collision mesh: its triangles in the shape frame (x, y, z triples and index triples).
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices, 3));
      g.setIndex(shape.triangles);
      g.computeVertexNormals();
      return g;
    }
    default:
      throw new Error('unknown shape type ' + shape.type + ' of ' + shape.name);
  }
}

function colorOf(shape, index) {
  if (shape.culprit) return kColors.culprit;
  if (shape.culprit_target) return kColors.culpritTarget;
  switch (shape.owner) {
    case 'robot':
      return kColors.robot;
    case 'hand':
      return kColors.hand;
    case 'fixed':
      return kFixedColors[index % kFixedColors.length];
    default:
      return kObjectColors[index % kObjectColors.length];
  }
}

function hex(color) {
  return '#' + color.toString(16).padStart(6, '0');
}

// A location's rectangle as a closed outline 2 mm above its surface (in the location's frame:
// origin at the centre, z up).
function locationOutline(location) {
  const hx = location.size[0] / 2;
  const hy = location.size[1] / 2;
  const z = 0.002;
  const points = [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]].map(
      ([x, y]) => new THREE.Vector3(x, y, z));
  const color = location.culprit_target ? kColors.culprit : kColors.location;
  const line = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(points),
                                  new THREE.LineBasicMaterial({ color }));
  line.name = 'location:' + location.name;
  setPose(line, location.pose, 0);
  return line;
}

// A floor grid in the world's xy plane (z = 0, the robot's base plate), 10 cm cells.
function floorGrid() {
  const grid = new THREE.GridHelper(4, 40, kColors.gridCentre, kColors.grid);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in three.js's xz plane
  grid.position.set(0.8, 0, 0);
  grid.name = 'floor-grid';
  return grid;
}

function setPose(object3d, p, offset) {
  object3d.position.set(p[offset], p[offset + 1], p[offset + 2]);
  // Data quaternions are (w, x, y, z); three.js takes (x, y, z, w).
  object3d.quaternion.set(p[offset + 4], p[offset + 5], p[offset + 6], p[offset + 3]);
}

// Index of the last frame whose time is <= t (frames are sorted by time).
function frameAt(frames, t) {
  let lo = 0;
  let hi = frames.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].t <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

function parseFragment() {
  const params = new URLSearchParams(window.location.hash.replace(/^#/, ''));
  const out = { time: null, fraction: null, boxes: params.get('boxes') === '1' };
  if (params.has('t')) out.time = Number(params.get('t'));
  if (params.has('u')) out.fraction = Number(params.get('u'));
  return out;
}

function wireBox(lo, hi, color) {
  const size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]].map((v) => Math.max(v, 1e-4));
  const edges = new THREE.EdgesGeometry(new THREE.BoxGeometry(size[0], size[1], size[2]));
  const lines = new THREE.LineSegments(edges, new THREE.LineBasicMaterial({ color }));
  lines.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  return lines;
}

function main() {
  const data = JSON.parse(document.getElementById('ctamp-data').textContent);
  if (data.format !== 'ctamp-viewer') throw new Error('not ctamp-viewer data');
  const frames = data.frames;
  if (!frames.length) throw new Error('no frames');
  const duration = data.duration;

  // --- panel ---
  document.getElementById('title').textContent = data.title;
  document.getElementById('outcome').textContent = data.outcome_text;
  document.getElementById('outcome').className = data.outcome === 'solved' ? 'good' : 'bad';
  const linesEl = document.getElementById('lines');
  const lineEls = new Map();
  for (const line of data.lines) {
    const li = document.createElement('li');
    li.textContent = line.text;
    li.title = 'line ' + line.line;
    if (data.culprit && data.culprit.action === line.action) li.classList.add('culprit');
    linesEl.appendChild(li);
    lineEls.set(line.action, li);
  }
  const culpritEl = document.getElementById('culprit');
  if (data.culprit) {
    culpritEl.textContent = data.culprit.explanation;
    if (data.culprit.reason) {
      const reason = document.createElement('div');
      reason.id = 'reason';
      reason.textContent = 'reason: ' + data.culprit.reason;
      culpritEl.appendChild(reason);
    }
    if (data.culprit.target_location) {
      const target = document.createElement('div');
      target.id = 'target';
      target.textContent = 'target location: ' + data.culprit.target_location;
      culpritEl.appendChild(target);
    }
    culpritEl.hidden = false;
  }

  // --- scene ---
  const container = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(container.clientWidth, container.clientHeight);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(kColors.background);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, -1.5, 4);
  scene.add(sun);

  const camera = new THREE.PerspectiveCamera(
      40, container.clientWidth / container.clientHeight, 0.01, 100);
  camera.up.set(0, 0, 1);
  camera.position.fromArray(data.camera.eye);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.fromArray(data.camera.target);
  controls.update();

  // The 3-D view's free part is right of the panel: shift the projection so that the camera's
  // target appears in the middle of that part, and step back so that the scene fits in it.
  const panel = document.getElementById('panel');
  function frameBesidePanel() {
    const width = container.clientWidth;
    const height = container.clientHeight;
    const covered = Math.min(panel.getBoundingClientRect().right, 0.6 * width);
    camera.aspect = width / height;
    camera.setViewOffset(width, height, -covered / 2, 0, width, height);
    camera.updateProjectionMatrix();
    return width / Math.max(width - covered, 1);
  }
  const widen = frameBesidePanel();
  const target = new THREE.Vector3().fromArray(data.camera.target);
  camera.position.sub(target).multiplyScalar(widen).add(target);
  controls.update();

  scene.add(floorGrid());
  for (const location of data.locations || []) scene.add(locationOutline(location));

  const meshes = [];
  const counters = { object: 0, fixed: 0 };
  const legendFixed = [];
  let robotShapes = 0;
  for (const shape of data.shapes) {
    const index = shape.owner in counters ? counters[shape.owner]++ : 0;
    const color = colorOf(shape, index);
    if (shape.owner === 'fixed') legendFixed.push([shape.name, color]);
    const material = new THREE.MeshStandardMaterial({
      color, roughness: 0.7, metalness: shape.owner === 'robot' ? 0.2 : 0.0 });
    const mesh = new THREE.Mesh(makeGeometry(shape), material);
    mesh.name = shape.name;
    if (shape.pose) setPose(mesh, shape.pose, 0);
    if (shape.owner === 'robot' || shape.owner === 'hand') robotShapes++;
    scene.add(mesh);
    meshes.push(mesh);
  }

  // The legend: what each colour means, fixed bodies by name.
  const legend = document.getElementById('legend');
  const entries = [['robot', kColors.robot], ['hand', kColors.hand], ...legendFixed,
                   ['location', kColors.location]];
  if (data.culprit) entries.push(['culprit', kColors.culprit]);
  if (data.culprit && data.culprit.target_object) entries.push(['target', kColors.culpritTarget]);
  for (const [name, color] of entries) {
    const swatch = document.createElement('span');
    swatch.style.background = hex(color);
    legend.appendChild(swatch);
    legend.appendChild(document.createTextNode(name + ' '));
  }

  const boxGroup = new THREE.Group();
  const boxByAction = new Map();
  for (const box of data.tcp_boxes) {
    const lines = wireBox(box.lo, box.hi, kColors.box);
    boxGroup.add(lines);
    boxByAction.set(box.action, lines);
  }
  scene.add(boxGroup);

  // --- time ---
  const playButton = document.getElementById('play');
  const slider = document.getElementById('slider');
  const timeEl = document.getElementById('time');
  const actionEl = document.getElementById('action');
  const boxesCheck = document.getElementById('boxes');
  const fragment = parseFragment();
  boxesCheck.disabled = data.tcp_boxes.length === 0;
  boxesCheck.checked = fragment.boxes && !boxesCheck.disabled;
  document.getElementById('boxes-label').title = data.tcp_boxes_note;

  let time = 0;
  let playing = duration > 0;
  if (fragment.time !== null && Number.isFinite(fragment.time)) {
    time = fragment.time;
    playing = false;
  } else if (fragment.fraction !== null && Number.isFinite(fragment.fraction)) {
    time = fragment.fraction * duration;
    playing = false;
  }
  const pose = new THREE.Object3D();
  const q1 = new THREE.Quaternion();

  function show(t) {
    time = Math.min(Math.max(t, 0), duration);
    const i = frameAt(frames, time);
    const a = frames[i];
    const b = frames[Math.min(i + 1, frames.length - 1)];
    const span = b.t - a.t;
    const w = span > 0 ? (time - a.t) / span : 0;
    for (const [k, shape] of data.shapes.entries()) {
      if (shape.track === undefined) continue;
      const o = 7 * shape.track;
      setPose(meshes[k], a.poses, o);
      if (w > 0) {
        setPose(pose, b.poses, o);
        meshes[k].position.lerp(pose.position, w);
        q1.copy(meshes[k].quaternion).slerp(pose.quaternion, w);
        meshes[k].quaternion.copy(q1);
      }
    }
    const step = a.step;
    const current = step >= 0 ? data.steps[step] : null;
    actionEl.textContent = current ? 'action ' + current.action + ' (line ' + current.line + '): ' +
        current.text : 'initial state';
    for (const [action, li] of lineEls) {
      li.classList.toggle('current', current !== null && current.action === action);
      li.classList.toggle('done', current !== null && action < current.action);
    }
    for (const [action, lines] of boxByAction) {
      lines.material.color.setHex(current && current.action === action ? kColors.boxCurrent
                                                                       : kColors.box);
    }
    boxGroup.visible = boxesCheck.checked;
    slider.value = duration > 0 ? String(Math.round(1000 * time / duration)) : '0';
    timeEl.textContent = time.toFixed(2) + ' / ' + duration.toFixed(2) + ' s';
    playButton.textContent = playing ? 'pause' : 'play';
    renderer.render(scene, camera);
  }

  playButton.addEventListener('click', () => {
    if (!playing && time >= duration) time = 0;
    playing = !playing && duration > 0;
    show(time);
  });
  slider.addEventListener('input', () => {
    playing = false;
    show(duration * Number(slider.value) / 1000);
  });
  boxesCheck.addEventListener('change', () => show(time));
  controls.addEventListener('change', () => renderer.render(scene, camera));
  window.addEventListener('resize', () => {
    frameBesidePanel();
    renderer.setSize(container.clientWidth, container.clientHeight);
    show(time);
  });

  // Robot shapes whose centre the panel covers in this view (0: the panel is off the robot).
  function underPanel() {
    const rect = panel.getBoundingClientRect();
    const view = container.getBoundingClientRect();
    let n = 0;
    const p = new THREE.Vector3();
    for (const [k, shape] of data.shapes.entries()) {
      if (shape.owner !== 'robot' && shape.owner !== 'hand') continue;
      meshes[k].getWorldPosition(p).project(camera);
      const x = view.left + (p.x + 1) / 2 * view.width;
      const y = view.top + (1 - p.y) / 2 * view.height;
      if (x >= rect.left && x <= rect.right && y >= rect.top && y <= rect.bottom) n++;
    }
    return n;
  }

  show(time);
  setStatus('ok shapes=' + data.shapes.length + ' robot=' + robotShapes + ' frames=' +
            frames.length + ' t=' + time.toFixed(3) + ' under_panel=' + underPanel());

  let last = null;
  function tick(now) {
    if (playing) {
      if (last !== null) {
        const next = time + (now - last) / 1000;
        if (next >= duration) playing = false;
        show(next);
      }
      last = now;
    } else {
      last = null;
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);
}

try {
  main();
} catch (e) {
  fail(e && e.message ? e.message : String(e));
  throw e;
}
