// coverwalk plan viewer (experiments/viewer/viewer.js): draws the data that
// `coverwalk view` embedded in #coverwalk-data with three.js (inlined before
// this script), and offers window.coverwalkViewer for scripts and the
// browser tests (tests/viewer/).
//
// Data (experiments/viewer_page.h has the writer's side): typed arrays as
// base64 of their little-endian bytes; node ids of walks index the nodes
// shown (after decimation), -1 = none.
(function() {
'use strict';
const errors = [];
window.addEventListener('error', (e) => errors.push(String(e.message)));

const data = JSON.parse(document.getElementById('coverwalk-data').textContent);

function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

// --- scene ---------------------------------------------------------------
const container = document.getElementById('view');
// No MSAA and a lower resolution while the view moves: software WebGL
// (SwiftShader, as on machines without a GPU) halves its frame rate with
// MSAA, and fill rate is what limits it; a still view is drawn at full
// resolution.
const renderer =
    new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
const fullRatio = window.devicePixelRatio || 1;
const movingRatio = 0.6 * fullRatio;
let lastMove = -1e9;
renderer.setPixelRatio(fullRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.setClearColor(0x10161d);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(
    45, window.innerWidth / window.innerHeight, 0.01, 1e5);
const light = new THREE.DirectionalLight(0xffffff, 0.75);
camera.add(light);
light.position.set(0.3, 0.5, 1.0);
scene.add(camera);
scene.add(new THREE.AmbientLight(0xffffff, 0.45));

const vertices = decode(data.mesh.vertices, Float32Array);
function meshOf(indexB64, material) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(vertices, 3));
  const index = decode(indexB64, Uint32Array);
  geometry.setIndex(new THREE.BufferAttribute(index, 1));
  geometry.computeVertexNormals();
  const mesh = new THREE.Mesh(geometry, material);
  mesh.userData.triangles = index.length / 3;
  scene.add(mesh);
  return mesh;
}
const inspectedMesh =
    meshOf(data.mesh.inspected, new THREE.MeshLambertMaterial({
      color: 0xaab4be,
      side: THREE.DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1
    }));
// Obstacles: transparent, front faces only (half the fill of both sides).
const obstacleMesh = meshOf(data.mesh.obstacle, new THREE.MeshLambertMaterial({
  color: 0x5d7fa3,
  side: THREE.FrontSide,
  transparent: true,
  opacity: 0.3,
  depthWrite: false
}));

// Bounds of everything drawn, for the camera and the marker sizes.
const box = new THREE.Box3();
const nodePositions = decode(data.nodes.positions, Float32Array);
const graphPositions = decode(data.roadmap.positions, Float32Array);
for (const arr of [vertices, nodePositions, graphPositions]) {
  for (let i = 0; i + 2 < arr.length; i += 3) {
    box.expandByPoint(new THREE.Vector3(arr[i], arr[i + 1], arr[i + 2]));
  }
}
const size = box.getSize(new THREE.Vector3()).length() || 1;
const center = box.getCenter(new THREE.Vector3());

// Structure nodes, coloured per walk.
const numNodes = nodePositions.length / 3;
const unobservable = decode(data.nodes.unobservable, Uint8Array);
const nodeGeometry = new THREE.BufferGeometry();
nodeGeometry.setAttribute(
    'position', new THREE.BufferAttribute(nodePositions, 3));
const nodeColors = new Float32Array(numNodes * 3);
nodeGeometry.setAttribute('color', new THREE.BufferAttribute(nodeColors, 3));
const pointSize = Math.max(size / 400, 1e-3);
const nodePoints = new THREE.Points(
    nodeGeometry,
    new THREE.PointsMaterial(
        {size: pointSize, vertexColors: THREE.VertexColors}));
scene.add(nodePoints);

// The nodes observed at the current step.
const litGeometry = new THREE.BufferGeometry();
const litPositions = new Float32Array(Math.max(3, data.max_observations * 3));
litGeometry.setAttribute(
    'position', new THREE.BufferAttribute(litPositions, 3));
litGeometry.setDrawRange(0, 0);
const litPoints = new THREE.Points(
    litGeometry,
    new THREE.PointsMaterial({size: pointSize * 2.2, color: 0xffffff}));
scene.add(litPoints);

// Roadmap edges.
const roadmapGeometry = new THREE.BufferGeometry();
roadmapGeometry.setAttribute(
    'position', new THREE.BufferAttribute(graphPositions, 3));
const roadmapIndex = decode(data.roadmap.edges, Uint32Array);
roadmapGeometry.setIndex(new THREE.BufferAttribute(roadmapIndex, 1));
const roadmapLines = new THREE.LineSegments(
    roadmapGeometry,
    new THREE.LineBasicMaterial(
        {color: 0x4a90d9, transparent: true, opacity: 0.35}));
roadmapLines.visible = false;
scene.add(roadmapLines);

// Depot, vehicle, sonar fan.
const depot = new THREE.Mesh(
    new THREE.SphereBufferGeometry(size / 150, 16, 12),
    new THREE.MeshBasicMaterial({color: 0x3cb44b}));
depot.position.fromArray(data.depot);
scene.add(depot);
const vehicle = new THREE.Mesh(
    new THREE.SphereBufferGeometry(size / 200, 16, 12),
    new THREE.MeshBasicMaterial({color: 0xffe119}));
scene.add(vehicle);
const fanSegments = 24;
const fanPositions = new Float32Array((fanSegments + 1) * 2 * 3);
const fanIndex = [];
for (let i = 0; i < fanSegments; ++i) {
  const a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
  fanIndex.push(a, b, c, b, d, c);
}
const fanGeometry = new THREE.BufferGeometry();
fanGeometry.setAttribute(
    'position', new THREE.BufferAttribute(fanPositions, 3));
fanGeometry.setIndex(fanIndex);
const fan = new THREE.Mesh(fanGeometry, new THREE.MeshBasicMaterial({
  color: 0x42d4f4,
  transparent: true,
  opacity: 0.35,
  side: THREE.DoubleSide,
  depthWrite: false
}));
scene.add(fan);

// Walks: subtour and connecting legs as two line sets.
const walks = data.walks.map((w) => {
  const positions = decode(w.positions, Float32Array);
  const steps = positions.length / 3 - 1;
  const connecting = decode(w.connecting, Uint8Array);
  const legs = [[], []];
  for (let k = 0; k < steps; ++k) legs[connecting[k] ? 1 : 0].push(k, k + 1);
  const lines = legs.map((index, kind) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.setIndex(index);
    const l = new THREE.LineSegments(
        g,
        new THREE.LineBasicMaterial(
            {color: kind ? 0xe0218a : 0xff7f0e, linewidth: 2}));
    l.userData.segments = index.length / 2;
    scene.add(l);
    return l;
  });
  return {
    info: w,
    positions,
    steps,
    lines,
    pitch: decode(w.pitch, Float32Array),
    yaw: decode(w.yaw, Float32Array),
    firstSeen: decode(w.first_seen, Int32Array),
    obsOffsets: decode(w.observation_offsets, Uint32Array),
    obsIds: decode(w.observation_ids, Uint32Array),
  };
});

// --- state ---------------------------------------------------------------
const state = {
  walk: walks.length ? walks.length - 1 : -1,
  step: 0,
  playing: false,
  visible: {
    mesh: true,
    obstacles: true,
    nodes: true,
    roadmap: false,
    walk: true,
    fan: true
  }
};

// viridis, 5 stops
const ramp = [
  [0.267, 0.005, 0.329], [0.231, 0.322, 0.545], [0.129, 0.569, 0.549],
  [0.369, 0.788, 0.384], [0.992, 0.906, 0.145]
];
function rampColor(t, out, o) {
  const x = Math.min(Math.max(t, 0), 1) * (ramp.length - 1);
  const i = Math.min(Math.floor(x), ramp.length - 2), f = x - i;
  for (let c = 0; c < 3; ++c)
    out[o + c] = ramp[i][c] * (1 - f) + ramp[i + 1][c] * f;
}

function colourNodes() {
  const w = walks[state.walk];
  for (let i = 0; i < numNodes; ++i) {
    const o = 3 * i;
    if (unobservable[i]) {
      nodeColors[o] = 1.0;
      nodeColors[o + 1] = 0.125;
      nodeColors[o + 2] = 0.125;
    } else if (!w || w.firstSeen[i] < 0) {
      nodeColors[o] = 0.42;
      nodeColors[o + 1] = 0.455;
      nodeColors[o + 2] = 0.5;
    } else {
      rampColor(w.firstSeen[i] / Math.max(1, w.steps - 1), nodeColors, o);
    }
  }
  nodeGeometry.attributes.color.needsUpdate = true;
}

function frameAt(yaw, pitch) {
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch),
        sp = Math.sin(pitch);
  return {
    f: new THREE.Vector3(cp * cy, cp * sy, sp),
    l: new THREE.Vector3(-sy, cy, 0)
  };
}

// Vehicle at parameter s in [0, steps] along the walk (fractional while
// playing): on leg k = ceil(s) - 1, the arc's yaw and its head's pitch.
function placeVehicle(s) {
  const w = walks[state.walk];
  if (!w || w.steps === 0) {
    vehicle.visible = fan.visible = false;
    return;
  }
  const k = Math.min(Math.max(Math.ceil(s) - 1, 0), w.steps - 1);
  const t = Math.min(Math.max(s - k, 0), 1);
  const p = new THREE.Vector3();
  for (let c = 0; c < 3; ++c) {
    p.setComponent(
        c, w.positions[3 * k + c] * (1 - t) + w.positions[3 * (k + 1) + c] * t);
  }
  vehicle.position.copy(p);
  const {f, l} = frameAt(w.yaw[k], w.pitch[k + 1]);
  const half = data.sonar.field_of_view_deg * Math.PI / 360;
  for (let i = 0; i <= fanSegments; ++i) {
    const a = -half + (2 * half * i) / fanSegments;
    const dir =
        f.clone().multiplyScalar(Math.cos(a)).addScaledVector(l, Math.sin(a));
    const near = p.clone().addScaledVector(dir, data.sonar.min_range);
    const far = p.clone().addScaledVector(dir, data.sonar.max_range);
    near.toArray(fanPositions, 6 * i);
    far.toArray(fanPositions, 6 * i + 3);
  }
  fanGeometry.attributes.position.needsUpdate = true;
  fanGeometry.computeBoundingSphere();
  vehicle.visible = fan.visible = state.visible.fan;
}

function lightStep(k) {
  const w = walks[state.walk];
  let n = 0;
  if (w && k >= 1) {
    const begin = w.obsOffsets[k - 1], end = w.obsOffsets[k];
    for (let j = begin; j < end; ++j) {
      const id = w.obsIds[j];
      litPositions[3 * n] = nodePositions[3 * id];
      litPositions[3 * n + 1] = nodePositions[3 * id + 1];
      litPositions[3 * n + 2] = nodePositions[3 * id + 2];
      ++n;
    }
  }
  litGeometry.setDrawRange(0, n);
  litGeometry.attributes.position.needsUpdate = true;
  litGeometry.computeBoundingSphere();
  state.lit = n;
}

const slider = document.getElementById('slider');
const stepLabel = document.getElementById('step');
function setStep(k, fractional) {
  const w = walks[state.walk];
  const steps = w ? w.steps : 0;
  k = Math.min(Math.max(Math.round(k), 0), steps);
  state.step = k;
  slider.value = String(k);
  placeVehicle(fractional === undefined ? k : fractional);
  lightStep(k);
  let length = 0;
  if (w) {
    for (let j = 0; j < k; ++j) {
      const dx = w.positions[3 * j + 3] - w.positions[3 * j];
      const dy = w.positions[3 * j + 4] - w.positions[3 * j + 1];
      const dz = w.positions[3 * j + 5] - w.positions[3 * j + 2];
      length += Math.sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  stepLabel.textContent = 'step ' + k + ' / ' + steps + ' · ' +
      length.toFixed(1) + ' m · ' + state.lit + ' nodes observed';
}

function applyVisibility() {
  const v = state.visible;
  inspectedMesh.visible = v.mesh;
  obstacleMesh.visible = v.obstacles;
  nodePoints.visible = v.nodes;
  litPoints.visible = v.nodes && v.walk;
  roadmapLines.visible = v.roadmap;
  walks.forEach((w, i) => w.lines.forEach((l) => {
    l.visible = v.walk && i === state.walk;
  }));
  vehicle.visible = fan.visible = v.fan && state.walk >= 0;
  for (const name of Object.keys(v)) {
    const box = document.getElementById('show-' + name);
    if (box) box.checked = v[name];
  }
}

function selectWalk(mode) {
  const i = walks.findIndex((w) => w.info.mode === mode);
  if (i < 0) throw new Error('no walk "' + mode + '" in this plan');
  state.walk = i;
  slider.max = String(walks[i].steps);
  for (const input of document.querySelectorAll('input[name=walk]')) {
    input.checked = input.value === mode;
  }
  colourNodes();
  applyVisibility();
  setStep(Math.min(state.step, walks[i].steps));
}

// --- panels ----------------------------------------------------------------
function fmt(x, digits) {
  return (x === null || x === undefined || Number.isNaN(x)) ?
      '–' :
      Number(x).toFixed(digits);
}
const walksDiv = document.getElementById('walks');
for (const w of walks) {
  const label = document.createElement('label');
  label.className = 'walk';
  const gap =
      w.info.gap === null ? '' : ', gap ' + fmt(100 * w.info.gap, 2) + '%';
  label.innerHTML = '<input type="radio" name="walk" value="' + w.info.mode +
      '"> ' + w.info.mode + ': ' + fmt(w.info.cost, 1) + ' m' + gap + ' <kbd>' +
      w.info.mode[0] + '</kbd>';
  label.querySelector('input').addEventListener(
      'change', () => selectWalk(w.info.mode));
  walksDiv.appendChild(label);
}
if (!walks.length) walksDiv.textContent = 'no walk in this plan';

const summaryDiv = document.getElementById('summary');
{
  const rows = data.figures.map(
      ([k, v]) => '<tr><td>' + k + '</td><td>' + v + '</td></tr>');
  const notes = data.notes.map((n) => '<div class="note">' + n + '</div>');
  summaryDiv.innerHTML = '<h1>' + data.title + '</h1><table>' + rows.join('') +
      '</table>' + notes.join('');
}

for (const name of Object.keys(state.visible)) {
  const input = document.getElementById('show-' + name);
  input.addEventListener('change', () => {
    state.visible[name] = input.checked;
    applyVisibility();
  });
}
slider.addEventListener('input', () => setStep(Number(slider.value)));
const playButton = document.getElementById('play');
function setPlaying(on) {
  state.playing = on && state.walk >= 0;
  playButton.textContent = state.playing ? 'pause' : 'play';
  if (state.playing && state.step >= walks[state.walk].steps) setStep(0);
  state.playFrom = performance.now();
  state.playStep = state.step;
}
playButton.addEventListener('click', () => setPlaying(!state.playing));

const controls = new THREE.OrbitControls(camera, renderer.domElement);
controls.screenSpacePanning = true;
controls.addEventListener('change', () => {
  lastMove = performance.now();
});
function resetView() {
  const dir = new THREE.Vector3(1, -1.3, 0.9).normalize();
  camera.up.set(0, 0, 1);
  camera.position.copy(center).addScaledVector(dir, size * 1.1);
  camera.near = size / 1000;
  camera.far = size * 20;
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
}
document.getElementById('reset').addEventListener('click', resetView);

const keyToggles = {
  m: 'mesh',
  o: 'obstacles',
  n: 'nodes',
  g: 'roadmap',
  w: 'walk',
  f: 'fan'
};
window.addEventListener('keydown', (e) => {
  if (e.target && e.target.tagName === 'INPUT' && e.target.type === 'range' &&
      (e.key === 'ArrowLeft' || e.key === 'ArrowRight'))
    return;  // the slider's own
  if (keyToggles[e.key]) {
    const name = keyToggles[e.key];
    state.visible[name] = !state.visible[name];
    applyVisibility();
  } else if (e.key === ' ') {
    setPlaying(!state.playing);
    e.preventDefault();
  } else if (e.key === 'ArrowRight') {
    setStep(state.step + 1);
  } else if (e.key === 'ArrowLeft') {
    setStep(state.step - 1);
  } else if (e.key === 'r') {
    resetView();
  } else if (e.key === 'e' || e.key === 'a') {
    const mode = e.key === 'e' ? 'exact' : 'approx';
    if (walks.some((w) => w.info.mode === mode)) selectWalk(mode);
  }
});
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

// --- loop ------------------------------------------------------------------
const stepsPerSecond = 4;
let frames = 0;
let orbit = null;  // {radiansPerFrame} while measureFps runs
function animate(now) {
  requestAnimationFrame(animate);
  if (state.playing) {
    const s = state.playStep + (now - state.playFrom) / 1000 * stepsPerSecond;
    const w = walks[state.walk];
    if (s >= w.steps) {
      setStep(w.steps);
      setPlaying(false);
    } else {
      setStep(Math.floor(s), s);
    }
  }
  if (orbit) {
    const offset = camera.position.clone().sub(controls.target);
    offset.applyAxisAngle(new THREE.Vector3(0, 0, 1), orbit.radiansPerFrame);
    camera.position.copy(controls.target).add(offset);
    camera.lookAt(controls.target);
    lastMove = now;
  }
  controls.update();
  const moving = now - lastMove < 200 && !(orbit && orbit.fullResolution);
  const ratio = moving ? movingRatio : fullRatio;
  if (renderer.getPixelRatio() !== ratio) {
    renderer.setPixelRatio(ratio);
    renderer.setSize(window.innerWidth, window.innerHeight);
  }
  renderer.render(scene, camera);
  ++frames;
}

resetView();
if (walks.length) selectWalk(walks[walks.length - 1].info.mode);
colourNodes();
applyVisibility();
setStep(0);
requestAnimationFrame(animate);

// --- API for scripts and the browser tests --------------------------------
window.coverwalkViewer = {
  ready: false,
  errors,
  counts() {
    const w = walks[state.walk];
    return {
      inspectedTriangles: inspectedMesh.userData.triangles,
      obstacleTriangles: obstacleMesh.userData.triangles,
      nodes: numNodes,
      unobservable: unobservable.reduce((a, b) => a + b, 0),
      roadmapEdges: roadmapIndex.length / 2,
      walk: w ? w.info.mode : null,
      walkVertices: w ? w.steps + 1 : 0,
      subtourLegs: w ? w.lines[0].userData.segments : 0,
      connectingLegs: w ? w.lines[1].userData.segments : 0,
      step: state.step,
      litNodes: state.lit,
      visible: Object.assign({}, state.visible),
      drawn: {
        mesh: inspectedMesh.visible,
        obstacles: obstacleMesh.visible,
        nodes: nodePoints.visible,
        roadmap: roadmapLines.visible,
        walk: w ? w.lines.some((l) => l.visible) : false,
        fan: fan.visible,
      },
      vehicle: vehicle.position.toArray(),
      pixelRatio: renderer.getPixelRatio(),
      renderedTriangles: renderer.info.render.triangles,
      renderedLines: renderer.info.render.lines,
      renderedPoints: renderer.info.render.points,
      frames,
    };
  },
  setVisible(name, on) {
    if (!(name in state.visible)) throw new Error('no layer "' + name + '"');
    state.visible[name] = !!on;
    applyVisibility();
  },
  toggle(name) {
    this.setVisible(name, !state.visible[name]);
  },
  selectWalk,
  setStep(k) {
    setStep(k);
  },
  play() {
    setPlaying(true);
  },
  pause() {
    setPlaying(false);
  },
  resetView,
  // Frames per second while the camera orbits the structure for `ms`
  // (the browser's own timing: requestAnimationFrame callbacks).
  // With fullResolution, the moving view keeps the full pixel ratio.
  measureFps(ms, fullResolution) {
    return new Promise((resolve) => {
      orbit = {radiansPerFrame: 0.02, fullResolution: !!fullResolution};
      const f0 = frames, t0 = performance.now();
      setTimeout(() => {
        const fps = (frames - f0) * 1000 / (performance.now() - t0);
        orbit = null;
        resolve(fps);
      }, ms);
    });
  },
};
// Ready once the first frame is drawn.
requestAnimationFrame(() => requestAnimationFrame(() => {
                        window.coverwalkViewer.readyMs = performance.now();
                        window.coverwalkViewer.ready = true;
                        document.documentElement.dataset.ready = 'true';
                      }));
})();
