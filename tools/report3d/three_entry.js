// SPDX-License-Identifier: Apache-2.0
// Entry of report/three_bundle.js: the parts of three.js the report's 3D view uses, and
// OrbitControls, as one classic script (the global THREE), so that report/index.html works from
// file:// (browsers refuse ES modules from file:// URLs). Bundled by cmake/ReportAssets.cmake with
// esbuild from the npm packages tools/setup.sh installs; nothing is fetched at view time.
import {
  AmbientLight, BoxGeometry, BufferGeometry, Color, DirectionalLight, Float32BufferAttribute, GridHelper,
  InstancedMesh, LineBasicMaterial, LineSegments, Matrix4, Mesh, MeshLambertMaterial, PerspectiveCamera, Scene,
  Box3, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { PLYLoader } from 'three/examples/jsm/loaders/PLYLoader.js';  // tools/report3d/render_ply.mjs

window.THREE = {
  AmbientLight, BoxGeometry, BufferGeometry, Color, DirectionalLight, Float32BufferAttribute, GridHelper,
  InstancedMesh, LineBasicMaterial, LineSegments, Matrix4, Mesh, MeshLambertMaterial, PerspectiveCamera, Scene,
  Box3, Vector3, WebGLRenderer, OrbitControls, PLYLoader,
};
