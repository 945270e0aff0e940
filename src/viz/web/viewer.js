// The packing viewer: one self-contained page (three.js bundled in at build time), reading the
// scene that opapack embeds as window.OPAPACK_SCENE (format: docs/viewer.md). Container frame:
// x along the width, y along the length, z up, metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// Colour of an object: its first property in this order (the riskiest first), grey without any.
const PROPERTY_COLOURS = [
  ['fragile', 0xe6c229, 'fragile'],
  ['sharp', 0xd7263d, 'sharp'],
  ['soft', 0xf49ac1, 'soft'],
  ['medicine', 0x1b998b, 'medicine'],
  ['edible', 0x7cb518, 'edible'],
  ['household_chemical', 0x2e86de, 'household chemical'],
  ['ignition', 0xff7f11, 'ignition'],
  ['flammable', 0x8e44ad, 'flammable'],
];
const NO_PROPERTY_COLOUR = 0x9aa0a6;
const CLOSE_PAIR_COLOUR = 0xff0000;

function report(message) {
  const errors = document.body.dataset.errors ? document.body.dataset.errors + '\n' : '';
  document.body.dataset.errors = errors + message;
}
window.addEventListener('error', (e) => report(String(e.message)));
// three.js reports a failed WebGL context and shader errors on the console: surface them too.
const consoleError = console.error.bind(console);
console.error = (...args) => {
  report(args.map(String).join(' '));
  consoleError(...args);
};

function decode(base64, Type) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Type(bytes.buffer);
}

function colourOf(object) {
  for (const [flag, colour] of PROPERTY_COLOURS) {
    if (object.properties.includes(flag)) return colour;
  }
  return NO_PROPERTY_COLOUR;
}

function matrixOf(pose) {
  const t = pose.translation_m;
  const q = pose.quaternion_wxyz;
  return new THREE.Matrix4().compose(new THREE.Vector3(t[0], t[1], t[2]), new THREE.Quaternion(q[1], q[2], q[3], q[0]),
                                     new THREE.Vector3(1, 1, 1));
}

function element(tag, attributes = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function hex(colour) {
  return '#' + colour.toString(16).padStart(6, '0');
}

function buildLegend(panel) {
  const legend = element('div', { id: 'legend' });
  legend.appendChild(element('h3', {}, 'Colour: first property'));
  const entries = [...PROPERTY_COLOURS.map(([, colour, label]) => [colour, label]), [NO_PROPERTY_COLOUR, 'none of these']];
  entries.push([CLOSE_PAIR_COLOUR, 'avoidance pair within d_close (outlined)']);
  for (const [colour, label] of entries) {
    const row = element('div', { class: 'legend-row' });
    const chip = element('span', { class: 'chip' });
    chip.style.background = hex(colour);
    row.append(chip, element('span', {}, label));
    legend.appendChild(row);
  }
  panel.appendChild(legend);
}

function formatMetric(value) {
  if (value === null || value === undefined) return 'n/a';
  if (typeof value === 'boolean') return value ? 'yes' : 'no';
  if (typeof value === 'number') return Number.isInteger(value) ? String(value) : value.toFixed(3);
  return String(value);
}

function buildMetrics(panel, scene) {
  const table = element('table', { id: 'metrics' });
  const caption = element('caption', {}, `${scene.method}: ${scene.objects.length} objects placed`);
  table.appendChild(caption);
  for (const [name, value] of Object.entries(scene.metrics)) {
    const row = element('tr');
    row.append(element('th', {}, name), element('td', {}, formatMetric(value)));
    table.appendChild(row);
  }
  panel.appendChild(table);
}

function main() {
  const scene = window.OPAPACK_SCENE;
  if (!scene) throw new Error('no scene embedded in the page');
  document.title = scene.title;
  document.getElementById('title').textContent = scene.title;
  const panel = document.getElementById('panel');
  buildMetrics(panel, scene);
  buildLegend(panel);

  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setClearColor(0xffffff);
  view.appendChild(renderer.domElement);

  const world = new THREE.Scene();
  world.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  const [W, L, H] = scene.container.size_m;
  sun.position.set(W * 2, -L * 1.5, H * 4);
  world.add(sun);

  // Each container (several stand side by side along x): its edges and a translucent floor.
  const offsets = scene.container.box_offsets_x_m || [0];
  for (const x0 of offsets) {
    const box = new THREE.BoxGeometry(W, L, H);
    box.translate(x0 + W / 2, L / 2, H / 2);
    world.add(new THREE.LineSegments(new THREE.EdgesGeometry(box), new THREE.LineBasicMaterial({ color: 0x333333 })));
    const floor = new THREE.Mesh(new THREE.PlaneGeometry(W, L),
                                 new THREE.MeshBasicMaterial({ color: 0xdddddd, transparent: true, opacity: 0.5 }));
    floor.position.set(x0 + W / 2, L / 2, 0);
    world.add(floor);
  }
  const span = offsets[offsets.length - 1] + W, extra = Math.max(0, span - W);

  const geometries = scene.meshes.map((m) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(m.positions, Float32Array), 3));
    g.setIndex(new THREE.BufferAttribute(decode(m.indices, Uint32Array), 1));
    g.computeVertexNormals();
    return g;
  });
  const closeIndices = new Set(scene.close_pairs.flatMap((p) => [p[0], p[1]]));
  const hasSettled = scene.objects.some((o) => o.settled_pose);
  const meshes = scene.objects.map((o, i) => {
    const mesh = new THREE.Mesh(geometries[o.mesh], new THREE.MeshStandardMaterial({
      color: colourOf(o), roughness: 0.7, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
    mesh.matrixAutoUpdate = false;
    mesh.userData.index = i;
    const outline = new THREE.LineSegments(new THREE.EdgesGeometry(geometries[o.mesh], 30),
                                           new THREE.LineBasicMaterial({ color: closeIndices.has(i) ? CLOSE_PAIR_COLOUR : 0x222222 }));
    mesh.add(outline);
    world.add(mesh);
    return mesh;
  });
  const pairLines = scene.close_pairs.map(([a, b]) => {
    const line = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: CLOSE_PAIR_COLOUR }));
    line.userData.pair = [a, b];
    world.add(line);
    return line;
  });

  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
  camera.up.set(0, 0, 1);
  camera.position.set(span / 2 + W * 1.4, -L * 1.3 - extra * 0.85, H * 2.6 + extra * 0.45);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(span / 2, L / 2, H / 3);
  controls.update();

  const slider = document.getElementById('step');
  const stepLabel = document.getElementById('step-label');
  const play = document.getElementById('play');
  const settledBox = document.getElementById('settled');
  slider.max = String(scene.objects.length);
  slider.value = slider.max;
  settledBox.disabled = !hasSettled;
  settledBox.checked = hasSettled;
  document.getElementById('settled-label').title = hasSettled ? '' : 'packed without physics: there is no settled pose';

  function render() {
    renderer.render(world, camera);
  }

  function update() {
    const shown = Number(slider.value);
    const settled = settledBox.checked;
    meshes.forEach((mesh, i) => {
      const o = scene.objects[i];
      const pose = settled && o.settled_pose ? o.settled_pose : o.planned_pose;
      mesh.matrix.copy(matrixOf(pose));
      mesh.visible = i < shown && (!settled || o.inside);
    });
    for (const line of pairLines) {
      const [a, b] = line.userData.pair;
      line.visible = meshes[a].visible && meshes[b].visible;
      const centre = (m) => new THREE.Box3().setFromObject(m).getCenter(new THREE.Vector3());
      if (line.visible) line.geometry.setFromPoints([centre(meshes[a]), centre(meshes[b])]);
    }
    stepLabel.textContent = `${shown} / ${scene.objects.length}`;
    render();
  }

  let timer = null;
  play.addEventListener('click', () => {
    if (timer) {
      clearInterval(timer);
      timer = null;
      play.textContent = 'Play';
      return;
    }
    if (Number(slider.value) >= scene.objects.length) slider.value = '0';
    play.textContent = 'Pause';
    timer = setInterval(() => {
      slider.value = String(Number(slider.value) + 1);
      update();
      if (Number(slider.value) >= scene.objects.length) play.click();
    }, 400);
  });
  slider.addEventListener('input', update);
  settledBox.addEventListener('change', update);
  controls.addEventListener('change', render);

  // Hover: the object under the pointer, with its properties and load.
  const tooltip = document.getElementById('tooltip');
  const raycaster = new THREE.Raycaster();
  const pointer = new THREE.Vector2();
  renderer.domElement.addEventListener('pointermove', (event) => {
    const rect = renderer.domElement.getBoundingClientRect();
    pointer.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const hit = raycaster.intersectObjects(meshes.filter((m) => m.visible), false)[0];
    if (!hit) {
      tooltip.hidden = true;
      return;
    }
    const o = scene.objects[hit.object.userData.index];
    tooltip.hidden = false;
    tooltip.style.left = `${event.clientX - rect.left + 12}px`;
    tooltip.style.top = `${event.clientY - rect.top + 12}px`;
    const partners = scene.close_pairs.filter((p) => p.includes(hit.object.userData.index))
                       .map((p) => scene.objects[p[0] === hit.object.userData.index ? p[1] : p[0]].name);
    tooltip.textContent = [
      `${o.name} (${o.id}), placed ${hit.object.userData.index + 1}`,
      `properties: ${o.properties.length ? o.properties.join(', ') : 'none'}`,
      `weight ${o.weight_kg.toFixed(3)} kg, load ${o.load_kg.toFixed(3)} kg`,
      ...(partners.length ? [`too close to: ${partners.join(', ')}`] : []),
    ].join('\n');
  });

  function resize() {
    const width = view.clientWidth, height = view.clientHeight;
    renderer.setSize(width, height);
    camera.aspect = width / Math.max(height, 1);
    camera.updateProjectionMatrix();
    render();
  }
  window.addEventListener('resize', resize);
  resize();
  update();
  document.body.dataset.ready = '1';
}

try {
  main();
} catch (e) {
  report(String(e && e.message ? e.message : e));
  throw e;
}
