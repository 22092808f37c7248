// SPDX-License-Identifier: Apache-2.0
// Renders PLY meshes (`obscura reconstruct --meshes`: frames/NNNNNN/object_<k>.ply) to a PNG with the
// report's three.js bundle in headless Chromium: what MeshLab or ParaView show, made by the project
// (docs/viewing.md's picture). World z is up; one colour per file, in the report's label palette.
// Usage: node render_ply.mjs THREE_BUNDLE.js OUT.png A.ply [B.ply ...]
import { chromium } from 'playwright-core';
import fs from 'node:fs';

const [bundle, out, ...plys] = process.argv.slice(2);
if (!bundle || !out || plys.length === 0) {
  console.error('usage: node render_ply.mjs THREE_BUNDLE.js OUT.png A.ply [B.ply ...]');
  process.exit(2);
}
const palette = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b'];
const meshes = plys.map((p, i) => ({ b64: fs.readFileSync(p).toString('base64'), color: palette[i % palette.length] }));
const page_js = `
const meshes = ${JSON.stringify(meshes)};
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setSize(800, 600);
renderer.setClearColor(0xf4f4f4);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.add(new THREE.AmbientLight(0xffffff, 0.5));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(2, -3, 4);
scene.add(sun);
const box = new THREE.Box3();
const loader = new THREE.PLYLoader();
for (const m of meshes) {
  const bin = Uint8Array.from(atob(m.b64), (c) => c.charCodeAt(0));
  const geometry = loader.parse(bin.buffer);
  geometry.computeVertexNormals();
  const mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: m.color }));
  scene.add(mesh);
  geometry.computeBoundingBox();
  box.union(geometry.boundingBox);
}
const c = box.getCenter(new THREE.Vector3()), s = box.getSize(new THREE.Vector3());
const r = Math.max(s.x, s.y, s.z);
const grid = new THREE.GridHelper(4, 20, 0x999999, 0xcccccc);
grid.rotation.x = Math.PI / 2;
grid.position.set(c.x, c.y, 0);
scene.add(grid);
const camera = new THREE.PerspectiveCamera(35, 800 / 600, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(c.x + 1.2 * r, c.y - 1.6 * r, c.z + 0.6 * r);
camera.lookAt(c);
renderer.render(scene, camera);
document.body.dataset.ready = 'true';
`;
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
  page.on('pageerror', (e) => { console.error(e.message); process.exitCode = 1; });
  await page.setContent('<!DOCTYPE html><html><body style="margin:0"></body></html>');
  await page.addScriptTag({ content: fs.readFileSync(bundle, 'utf8') });
  await page.addScriptTag({ content: page_js });
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  await page.locator('canvas').screenshot({ path: out });
  console.log(`wrote ${out}`);
} finally {
  await browser.close();
}
