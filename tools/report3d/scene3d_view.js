// SPDX-License-Identifier: Apache-2.0
// The report's 3D view (docs/report.md): reads window.OBSCURA_SCENE3D (scene3d_data.js, written by
// src/pipeline/plot_scene3d.cc) and draws, with three.js (three_bundle.js, the global THREE):
//  - the people of the selected frame as cells coloured by label (U grey), surface cells only;
//  - the reliable occluder (p(O) > 0.5 and R > 0.8, eq. 12) as translucent red cells;
//  - each camera as a frustum (centre and image corners), the volume as a white box, the ground
//    as a 1 m grid. World z is up. Drag: turn; wheel: zoom; right drag: pan; the slider: frame.
// A classic script (no ES module), so that the report works from file://.
(function () {
  'use strict';
  const data = window.OBSCURA_SCENE3D;
  const root = document.getElementById('scene3d');
  if (!root || !data) return;
  const status = document.getElementById('scene3d-status');
  const canvasHolder = document.getElementById('scene3d-canvas');
  const slider = document.getElementById('scene3d-frame');
  const frameLabel = document.getElementById('scene3d-frame-label');
  const play = document.getElementById('scene3d-play');

  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    status.textContent = '3D view unavailable: this browser has no WebGL (' + e.message + ').';
    return;
  }
  const width = canvasHolder.clientWidth || 800, height = canvasHolder.clientHeight || 480;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height);
  renderer.setClearColor(0x181818);
  canvasHolder.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(3, 2, 6);
  scene.add(sun);

  const vmin = data.volume.min_m, vmax = data.volume.max_m;
  const center = new THREE.Vector3((vmin[0] + vmax[0]) / 2, (vmin[1] + vmax[1]) / 2, (vmin[2] + vmax[2]) / 2);
  const extent = Math.max(vmax[0] - vmin[0], vmax[1] - vmin[1], vmax[2] - vmin[2]);

  function lines(points, color) {  // points: [x, y, z, x, y, z, ...] pairs of segment ends
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: color }));
  }

  // Ground grid (1 m) in the z = 0 plane, and the volume's box.
  const gridSize = Math.ceil(extent * 2.5);
  const grid = new THREE.GridHelper(gridSize, gridSize, 0x555555, 0x333333);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(center.x, center.y, 0);
  scene.add(grid);
  const b = [vmin, vmax];
  const box = [];
  for (let a = 0; a < 3; ++a)
    for (let i = 0; i < 2; ++i)
      for (let j = 0; j < 2; ++j) {
        const p = [0, 0, 0], q = [0, 0, 0];
        const u = (a + 1) % 3, v = (a + 2) % 3;
        p[a] = vmin[a]; q[a] = vmax[a];
        p[u] = q[u] = b[i][u];
        p[v] = q[v] = b[j][v];
        box.push(...p, ...q);
      }
  scene.add(lines(box, 0xbbbbbb));

  // Cameras: centre to the four image corners, and the image rectangle.
  const frusta = [];
  let far = extent;
  for (const cam of data.cameras) {
    const [c, p0, p1, p2, p3] = cam.frustum;
    const corners = [p0, p1, p2, p3];
    for (let i = 0; i < 4; ++i) frusta.push(...c, ...corners[i], ...corners[i], ...corners[(i + 1) % 4]);
    far = Math.max(far, Math.hypot(c[0] - center.x, c[1] - center.y, c[2] - center.z));
  }
  scene.add(lines(frusta, 0x66ccff));

  // Cells as instanced cubes.
  const cube = new THREE.BoxGeometry(1, 1, 1);
  const m = new THREE.Matrix4();
  function cellMesh(capacity, material) {
    const mesh = new THREE.InstancedMesh(cube, material, Math.max(1, capacity));
    mesh.count = 0;
    scene.add(mesh);
    return mesh;
  }

  if (data.occluder && data.occluder.cells.length) {
    const res = data.occluder.resolution_m, cells = data.occluder.cells, n = cells.length / 3;
    const mesh = cellMesh(n, new THREE.MeshLambertMaterial({ color: 0xd03020, transparent: true, opacity: 0.55 }));
    for (let i = 0; i < n; ++i) {
      m.makeScale(res, res, res);
      m.setPosition(cells[3 * i] * res, cells[3 * i + 1] * res, cells[3 * i + 2] * res);
      mesh.setMatrixAt(i, m);
    }
    mesh.count = n;
    mesh.instanceMatrix.needsUpdate = true;
  }

  const colors = {};
  for (const k in data.label_colors) colors[k] = new THREE.Color(data.label_colors[k]);
  const fallback = new THREE.Color('#808080');
  let capacity = 1;
  for (const f of data.frames) capacity = Math.max(capacity, f.labels.length);
  const people = cellMesh(capacity, new THREE.MeshLambertMaterial({ color: 0xffffff }));
  const cellSize = data.cell_size_m;

  function showFrame(index) {
    const f = data.frames[index];
    if (!f) return;
    const n = f.labels.length;
    for (let i = 0; i < n; ++i) {
      m.makeScale(cellSize, cellSize, cellSize);
      m.setPosition(f.cells[3 * i] * cellSize, f.cells[3 * i + 1] * cellSize, f.cells[3 * i + 2] * cellSize);
      people.setMatrixAt(i, m);
      people.setColorAt(i, colors[String(f.labels[i])] || fallback);
    }
    people.count = n;
    people.instanceMatrix.needsUpdate = true;
    if (people.instanceColor) people.instanceColor.needsUpdate = true;
    frameLabel.textContent = 'frame ' + f.frame + ' (' + (index + 1) + ' of ' + data.frames.length + '), ' + n +
                             ' surface cells';
  }

  const camera = new THREE.PerspectiveCamera(45, width / height, 0.05, far * 10);
  camera.up.set(0, 0, 1);
  // A view from a high corner, the whole rig in sight.
  camera.position.set(center.x + far * 0.9, center.y - far * 1.2, center.z + far * 0.9);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();
  function render() { renderer.render(scene, camera); }
  controls.addEventListener('change', render);

  slider.min = 0;
  slider.max = Math.max(0, data.frames.length - 1);
  slider.value = 0;
  slider.addEventListener('input', () => { showFrame(Number(slider.value)); render(); });
  let timer = null;
  play.addEventListener('click', () => {
    if (timer) { clearInterval(timer); timer = null; play.textContent = 'play'; return; }
    play.textContent = 'pause';
    timer = setInterval(() => {
      slider.value = (Number(slider.value) + 1) % data.frames.length;
      showFrame(Number(slider.value));
      render();
    }, 150);
  });
  showFrame(0);
  render();
  status.textContent = '';
  root.dataset.ready = 'true';  // the browser test waits for this
})();
