// surface_view.js -- the two 3D views (three.js r111, WebGL): the surface
// with a checkerboard through the UVs (the classic parameterization
// picture, [G] Figures 1, 3, 6, 7), and the regular remesh ([G] Figures 1,
// 6, 7): the grid's quads, shaded, with their edges drawn as lines (so the
// lines lie on the surface they bound and never sink into it). Both share
// one camera and one orbit target; the input mesh is one BufferGeometry
// built from typed arrays, so a 100k-vertex mesh is one draw call. The model is turned so that its area-weighted mean normal
// (the direction of least area foreshortening) faces the camera.

import * as THREE from './three/build/three.module.js';
import { OrbitControls } from './three/examples/jsm/controls/OrbitControls.js';

const CHECKS = 16; // checker squares per unit of u and of v
const FIELD_MAX_SEGMENTS = 20000;

/** A CHECKS x CHECKS checkerboard; dark squares run from blue at u = 0 to
 * red at u = 1 and light ones from white to pale yellow along v, so the
 * orientation of the map can be read too. */
function checkerTexture() {
  const size = 1024, cell = size / CHECKS;
  const c = document.createElement('canvas');
  c.width = c.height = size;
  const g = c.getContext('2d');
  for (let j = 0; j < CHECKS; j++) {
    for (let i = 0; i < CHECKS; i++) {
      const u = i / (CHECKS - 1), v = j / (CHECKS - 1);
      g.fillStyle = (i + j) % 2
        ? `rgb(${40 + 150 * u},${70 - 30 * u},${150 - 100 * u})`
        : `rgb(255,255,${255 - 70 * v})`;
      g.fillRect(i * cell, size - (j + 1) * cell, cell, cell); // v grows upwards
    }
  }
  const t = new THREE.CanvasTexture(c);
  t.wrapS = t.wrapT = THREE.ClampToEdgeWrapping;
  return t;
}

/** The rotation taking the mesh's area-weighted mean normal to +z. */
function facingRotation(pos, idx) {
  const n = new THREE.Vector3(), a = new THREE.Vector3(), b = new THREE.Vector3(), f = new THREE.Vector3();
  for (let t = 0; t < idx.length; t += 3) {
    const i = 3 * idx[t], j = 3 * idx[t + 1], k = 3 * idx[t + 2];
    a.set(pos[j] - pos[i], pos[j + 1] - pos[i + 1], pos[j + 2] - pos[i + 2]);
    b.set(pos[k] - pos[i], pos[k + 1] - pos[i + 1], pos[k + 2] - pos[i + 2]);
    n.add(f.crossVectors(a, b));
  }
  if (!(n.lengthSq() > 0)) n.set(0, 0, 1);
  return new THREE.Quaternion().setFromUnitVectors(n.normalize(), new THREE.Vector3(0, 0, 1));
}

function makeView(canvas, camera, target) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xfbfbfc, 1);
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.5));
  const light = new THREE.DirectionalLight(0xffffff, 0.6);
  scene.add(light, light.target);
  const model = new THREE.Group();
  scene.add(model);
  const controls = new OrbitControls(camera, canvas);
  controls.enableKeys = false; // ours below: arrows turn, Shift+arrows pan
  controls.target = target; // one target for both views
  return { canvas, renderer, scene, light, model, controls };
}

export class SurfaceViews {
  /** canvases: [texture view, grid view]. Throws when WebGL is missing. */
  constructor(canvases) {
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.target = new THREE.Vector3();
    this.views = canvases.map((c) => makeView(c, this.camera, this.target));
    this.checker = checkerTexture();
    this.plain = new THREE.MeshLambertMaterial({ color: 0xc9ced6, side: THREE.DoubleSide });
    this.textured = new THREE.MeshLambertMaterial({
      map: this.checker, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    this.under = new THREE.MeshLambertMaterial({
      color: 0xe4e7ec, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    this.frame = 0;
    for (const v of this.views) {
      v.controls.addEventListener('change', () => this.requestRender());
      v.canvas.addEventListener('keydown', (e) => this.onKey(e));
      new ResizeObserver(() => this.requestRender()).observe(v.canvas);
    }
  }

  /** mesh: {positions, indices, nv}; replaces everything shown. */
  setMesh(mesh) {
    this.disposeModel();
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
    g.setAttribute('uv', new THREE.BufferAttribute(new Float32Array(2 * mesh.nv), 2));
    g.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
    g.computeVertexNormals();
    g.computeBoundingSphere();
    this.geometry = g;
    this.mesh = mesh;
    this.surface = [new THREE.Mesh(g, this.plain), new THREE.Mesh(g, this.under)];
    const q = facingRotation(mesh.positions, mesh.indices);
    const c = g.boundingSphere.center.clone().applyQuaternion(q).negate();
    this.views.forEach((v, i) => {
      v.model.quaternion.copy(q);
      v.model.position.copy(c);
      v.model.add(this.surface[i]);
    });
    this.radius = g.boundingSphere.radius || 1;
    this.resetCamera();
  }

  /** uv: Float32Array of 2 per vertex, or null to show the plain surface. */
  setUV(uv) {
    if (!this.geometry) return;
    if (uv) {
      this.geometry.attributes.uv.array.set(uv);
      this.geometry.attributes.uv.needsUpdate = true;
    }
    this.surface[0].material = uv ? this.textured : this.plain;
    this.requestRender();
  }

  /** grid: the document's {rows, cols, points} (row-major), or null: the
   * input surface, plain, stands in for it. */
  setGrid(grid) {
    const ok = grid && grid.rows > 1 && grid.cols > 1;
    this.replace('gridSurface', 1, ok ? new THREE.Mesh(gridGeometry(grid), this.under) : null);
    this.replace('gridLines', 1, ok ? gridLines(grid) : null);
    if (this.surface) this.surface[1].visible = !ok;
    this.requestRender();
  }

  /** dirs: Float32Array of 3 per face, or null. */
  setField(dirs) {
    const ok = dirs && this.mesh && dirs.length === 3 * this.mesh.indices.length / 3;
    this.replace('fieldLines', 0, ok ? fieldLines(this.mesh, dirs) : null);
  }

  replace(key, view, object) {
    if (this[key]) {
      this[key].parent?.remove(this[key]);
      this[key].geometry.dispose();
    }
    this[key] = object;
    if (object) this.views[view].model.add(object);
    this.requestRender();
  }

  disposeModel() {
    this.replace('gridSurface', 1, null);
    this.replace('gridLines', 1, null);
    this.replace('fieldLines', 0, null);
    if (this.surface) this.surface.forEach((s) => s.parent.remove(s));
    if (this.geometry) this.geometry.dispose();
    this.geometry = null;
  }

  resetCamera() {
    this.target.set(0, 0, 0);
    const d = this.radius / Math.sin((this.camera.fov / 2) * (Math.PI / 180)) * 1.05;
    this.camera.position.set(0, 0, d);
    this.camera.near = d / 100;
    this.camera.far = d * 10;
    this.camera.up.set(0, 1, 0);
    this.camera.lookAt(this.target);
    this.camera.updateProjectionMatrix();
    this.views.forEach((v) => v.controls.update());
    this.requestRender();
  }

  onKey(e) {
    const turn = 0.08, step = 0.06;
    const offset = this.camera.position.clone().sub(this.target);
    const pan = (dx, dy) => {
      const right = new THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 1);
      const move = right.multiplyScalar(dx * offset.length() * step).add(up.multiplyScalar(dy * offset.length() * step));
      this.target.add(move);
      this.camera.position.add(move);
    };
    const rotate = (dTheta, dPhi) => {
      const s = new THREE.Spherical().setFromVector3(offset);
      s.theta += dTheta;
      s.phi = Math.min(Math.max(s.phi + dPhi, 0.01), Math.PI - 0.01);
      this.camera.position.copy(this.target).add(offset.setFromSpherical(s));
    };
    const zoom = (f) => this.camera.position.copy(this.target).add(offset.multiplyScalar(f));
    const dx = { ArrowLeft: -1, ArrowRight: 1 }[e.key] ?? 0;
    const dy = { ArrowUp: 1, ArrowDown: -1 }[e.key] ?? 0;
    if (dx || dy) e.shiftKey ? pan(-dx, -dy) : rotate(-dx * turn, -dy * turn);
    else if (e.key === '+' || e.key === '=') zoom(0.85);
    else if (e.key === '-' || e.key === '_') zoom(1 / 0.85);
    else if (e.key === '0' || e.key === 'Home') return this.resetCamera(), e.preventDefault();
    else return;
    e.preventDefault();
    this.camera.lookAt(this.target);
    this.views.forEach((v) => v.controls.update());
    this.requestRender();
  }

  requestRender() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      this.render();
    });
  }

  render() {
    for (const v of this.views) {
      const w = v.canvas.clientWidth, h = v.canvas.clientHeight;
      if (!w || !h) continue;
      const size = v.renderer.getSize(new THREE.Vector2());
      if (size.x !== w || size.y !== h) v.renderer.setSize(w, h, false);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
      v.light.position.copy(this.camera.position);
      v.light.target.position.copy(this.target);
      v.renderer.render(v.scene, this.camera);
    }
  }
}

/** The remesh: rows x cols samples as quads (two triangles each). */
function gridGeometry({ rows, cols, points }) {
  const pos = new Float32Array(3 * rows * cols);
  points.forEach((p, k) => pos.set(p, 3 * k));
  const idx = new Uint32Array(6 * (rows - 1) * (cols - 1));
  let t = 0;
  for (let j = 0; j + 1 < rows; j++) {
    for (let i = 0; i + 1 < cols; i++) {
      const a = j * cols + i, b = a + 1, c = a + cols + 1, d = a + cols;
      idx.set([a, b, c, a, c, d], t);
      t += 6;
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setIndex(new THREE.BufferAttribute(idx, 1));
  g.computeVertexNormals();
  return g;
}

/** Lines of constant v (red) and of constant u (blue) through the grid's
 * samples: rows x cols points, row j column i at j*cols + i. */
function gridLines(grid) {
  const { rows, cols, points } = grid;
  const n = rows * (cols - 1) + cols * (rows - 1);
  const pos = new Float32Array(6 * n), col = new Float32Array(6 * n);
  let s = 0;
  const seg = (a, b, r, g, bl) => {
    const p = points[a], q = points[b];
    pos.set([p[0], p[1], p[2], q[0], q[1], q[2]], 6 * s);
    col.set([r, g, bl, r, g, bl], 6 * s);
    s++;
  };
  for (let j = 0; j < rows; j++) for (let i = 0; i + 1 < cols; i++) seg(j * cols + i, j * cols + i + 1, 0.78, 0.16, 0.16);
  for (let i = 0; i < cols; i++) for (let j = 0; j + 1 < rows; j++) seg(j * cols + i, (j + 1) * cols + i, 0.12, 0.37, 0.75);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
}

/** A segment along each face's direction through its centroid, scaled so
 * the longest is 0.9 of the mean edge length (lengths matter: β_max scales
 * as 1/|h|^2); at most FIELD_MAX_SEGMENTS faces, evenly strided. */
function fieldLines(mesh, dirs) {
  const { positions: p, indices: t } = mesh;
  const nf = t.length / 3, stride = Math.max(1, Math.ceil(nf / FIELD_MAX_SEGMENTS));
  let edge = 0, hmax = 0;
  for (let f = 0; f < nf; f += stride) {
    const a = 3 * t[3 * f], b = 3 * t[3 * f + 1];
    edge += Math.hypot(p[a] - p[b], p[a + 1] - p[b + 1], p[a + 2] - p[b + 2]);
    hmax = Math.max(hmax, Math.hypot(dirs[3 * f], dirs[3 * f + 1], dirs[3 * f + 2]));
  }
  const count = Math.ceil(nf / stride);
  const scale = hmax > 0 ? (0.9 * edge) / count / hmax : 0;
  const pos = new Float32Array(6 * count);
  for (let f = 0, s = 0; f < nf; f += stride, s++) {
    for (let k = 0; k < 3; k++) {
      const c = (p[3 * t[3 * f] + k] + p[3 * t[3 * f + 1] + k] + p[3 * t[3 * f + 2] + k]) / 3;
      const h = 0.5 * scale * dirs[3 * f + k];
      pos[6 * s + k] = c - h;
      pos[6 * s + 3 + k] = c + h;
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x111111 }));
}
