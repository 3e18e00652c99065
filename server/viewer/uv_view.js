// uv_view.js -- the UV layout on a 2D canvas ([G] Figure 5): the unit
// square, every edge of the map, flipped triangles filled red, degenerate
// ones orange, the boundary in blue and the four corners as dots. A
// triangle is flipped when its signed UV area has the opposite sign of the
// whole map's (so a mirrored map is not all red). The paths are built once
// per answer in UV coordinates and redrawn under a transform for zoom and
// pan, so a 100k-vertex map stays interactive.

const AREA_BINS = 13; // log2 of the area ratio in [-3, 3], half a unit each

/** Each undirected edge once, and whether it is on the boundary (used by
 * one triangle): keys a*nv+b (a < b, exact in a double below 2^53) sorted,
 * then runs counted. */
function uniqueEdges(indices, nv) {
  const keys = new Float64Array(indices.length);
  for (let t = 0; t < indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = indices[t + k], b = indices[t + ((k + 1) % 3)];
      keys[t + k] = a < b ? a * nv + b : b * nv + a;
    }
  }
  keys.sort();
  const edges = new Uint32Array(2 * keys.length), boundary = new Uint8Array(keys.length);
  let e = 0;
  for (let i = 0; i < keys.length;) {
    let j = i + 1;
    while (j < keys.length && keys[j] === keys[i]) j++;
    edges[2 * e] = Math.floor(keys[i] / nv);
    edges[2 * e + 1] = keys[i] % nv;
    boundary[e++] = j - i === 1 ? 1 : 0;
    i = j;
  }
  return { edges: edges.subarray(0, 2 * e), boundary: boundary.subarray(0, e) };
}

function areaColour(bin) {
  const x = (bin - (AREA_BINS - 1) / 2) / ((AREA_BINS - 1) / 2); // -1 (shrunk) .. 1 (grown)
  const s = Math.abs(x);
  return x < 0
    ? `rgb(${255 - 170 * s},${255 - 110 * s},255)`
    : `rgb(255,${255 - 150 * s},${255 - 170 * s})`;
}

export class UVView {
  constructor(canvas, legend) {
    this.canvas = canvas;
    this.legend = legend;
    this.mode = 'none';
    this.paths = null;
    this.resetView();
    new ResizeObserver(() => this.draw()).observe(canvas);
    this.bindPointer();
    canvas.addEventListener('keydown', (e) => this.onKey(e));
  }

  setMesh(mesh) {
    this.mesh = mesh;
    this.topology = uniqueEdges(mesh.indices, mesh.nv);
    this.uv = null;
    this.bbox = null;
    this.clearAnswer();
  }

  /** uv: Float32Array, 2 per vertex; corners: 4 vertex ids (or null). */
  setAnswer(uv, corners) {
    this.uv = uv;
    this.corners = corners || [];
    this.build();
    this.resetView();
    this.draw();
  }

  clearAnswer() {
    this.paths = null;
    this.legend.textContent = 'flipped triangles red, degenerate orange, boundary blue';
    this.legend.classList.remove('bad');
    this.draw();
  }

  setMode(mode) {
    this.mode = mode;
    if (this.uv) this.build();
    this.draw();
  }

  build() {
    const { indices, positions: p } = this.mesh, uv = this.uv;
    const nf = indices.length / 3;
    const areas = new Float64Array(nf);
    let total = 0, total3 = 0;
    for (let f = 0; f < nf; f++) {
      const a = indices[3 * f], b = indices[3 * f + 1], c = indices[3 * f + 2];
      areas[f] = (uv[2 * b] - uv[2 * a]) * (uv[2 * c + 1] - uv[2 * a + 1]) - (uv[2 * c] - uv[2 * a]) * (uv[2 * b + 1] - uv[2 * a + 1]);
      total += areas[f];
    }
    const sign = total < 0 ? -1 : 1, tiny = 1e-12 * Math.abs(total);
    const flipped = new Path2D(), degenerate = new Path2D();
    const bins = this.mode === 'area' ? Array.from({ length: AREA_BINS }, () => new Path2D()) : null;
    const area3 = bins ? new Float64Array(nf) : null;
    if (bins) {
      for (let f = 0; f < nf; f++) {
        const [a, b, c] = [3 * indices[3 * f], 3 * indices[3 * f + 1], 3 * indices[3 * f + 2]];
        const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
        const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
        area3[f] = Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
        total3 += area3[f];
      }
    }
    let nflipped = 0, ndegenerate = 0;
    const tri = (path, f) => {
      const a = indices[3 * f], b = indices[3 * f + 1], c = indices[3 * f + 2];
      path.moveTo(uv[2 * a], uv[2 * a + 1]);
      path.lineTo(uv[2 * b], uv[2 * b + 1]);
      path.lineTo(uv[2 * c], uv[2 * c + 1]);
      path.closePath();
    };
    for (let f = 0; f < nf; f++) {
      const s = sign * areas[f];
      if (Math.abs(s) <= tiny) { tri(degenerate, f); ndegenerate++; } else if (s < 0) { tri(flipped, f); nflipped++; }
      if (bins && area3[f] > 0) {
        const r = (Math.abs(areas[f]) / Math.abs(total)) / (area3[f] / total3);
        const bin = Math.round(Math.min(Math.max(Math.log2(r), -3), 3) * 2) + (AREA_BINS - 1) / 2;
        tri(bins[bin], f);
      }
    }
    const edges = new Path2D(), boundary = new Path2D();
    const { edges: e, boundary: isB } = this.topology;
    for (let k = 0; k < isB.length; k++) {
      const path = isB[k] ? boundary : edges;
      path.moveTo(uv[2 * e[2 * k]], uv[2 * e[2 * k] + 1]);
      path.lineTo(uv[2 * e[2 * k + 1]], uv[2 * e[2 * k + 1] + 1]);
    }
    this.paths = { flipped, degenerate, bins, edges, boundary, density: Math.sqrt(isB.length) };
    this.bbox = this.boundsOf(uv);
    this.legend.textContent = `${nf} triangles, ${nflipped} flipped (red)${ndegenerate ? `, ${ndegenerate} degenerate (orange)` : ''}`;
    this.legend.classList.toggle('bad', nflipped > 0);
  }

  boundsOf(uv) {
    let x0 = 0, y0 = 0, x1 = 1, y1 = 1;
    for (let i = 0; i < uv.length; i += 2) {
      if (!Number.isFinite(uv[i] + uv[i + 1])) continue;
      x0 = Math.min(x0, uv[i]); x1 = Math.max(x1, uv[i]);
      y0 = Math.min(y0, uv[i + 1]); y1 = Math.max(y1, uv[i + 1]);
    }
    return { x0, y0, x1, y1 };
  }

  resetView() {
    this.zoom = 1;
    this.pan = [0, 0];
  }

  /** The transform from UV to canvas pixels (v up). */
  transform(w, h) {
    const b = this.bbox ?? { x0: 0, y0: 0, x1: 1, y1: 1 };
    const span = Math.max(b.x1 - b.x0, b.y1 - b.y0);
    const s = (Math.min(w, h) - 24) / span * this.zoom;
    const cx = (b.x0 + b.x1) / 2, cy = (b.y0 + b.y1) / 2;
    return { s, ox: w / 2 - s * cx + this.pan[0], oy: h / 2 + s * cy + this.pan[1] };
  }

  draw() {
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (!w || !h) return;
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#fbfbfc';
    g.fillRect(0, 0, w, h);
    const t = this.transform(w, h);
    g.setTransform(dpr * t.s, 0, 0, -dpr * t.s, dpr * t.ox, dpr * t.oy);
    const px = 1 / t.s; // one CSS pixel in UV units
    g.fillStyle = '#ffffff';
    g.fillRect(0, 0, 1, 1);
    if (this.paths) this.drawMap(g, px);
    g.strokeStyle = '#5b6575';
    g.lineWidth = px;
    g.strokeRect(0, 0, 1, 1);
    if (this.paths) this.drawCorners(g, px);
  }

  drawMap(g, px) {
    const P = this.paths;
    if (P.bins) P.bins.forEach((path, i) => { g.fillStyle = areaColour(i); g.fill(path); });
    g.fillStyle = '#e53935';
    g.fill(P.flipped);
    g.fillStyle = '#fb8c00';
    g.fill(P.degenerate);
    g.strokeStyle = `rgba(29,36,48,${Math.min(0.8, Math.max(0.25, (60 / P.density) * this.zoom))})`;
    g.lineWidth = 0.7 * px;
    g.stroke(P.edges);
    g.strokeStyle = '#e53935';
    g.lineWidth = 1.2 * px;
    g.stroke(P.flipped);
    g.strokeStyle = '#1f5fbf';
    g.lineWidth = 2 * px;
    g.stroke(P.boundary);
  }

  drawCorners(g, px) {
    g.fillStyle = '#1d2430';
    for (const v of this.corners) {
      g.beginPath();
      g.arc(this.uv[2 * v], this.uv[2 * v + 1], 4 * px, 0, 2 * Math.PI);
      g.fill();
    }
  }

  onKey(e) {
    const step = 40;
    const moves = { ArrowLeft: [step, 0], ArrowRight: [-step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
    if (moves[e.key]) {
      this.pan[0] += moves[e.key][0];
      this.pan[1] += moves[e.key][1];
    } else if (e.key === '+' || e.key === '=') this.zoomAt(1.25);
    else if (e.key === '-' || e.key === '_') this.zoomAt(0.8);
    else if (e.key === '0' || e.key === 'Home') this.resetView();
    else return;
    e.preventDefault();
    this.draw();
  }

  /** Zooms by f keeping the canvas point (x, y) (default: the centre) still. */
  zoomAt(f, x, y) {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    x = x ?? w / 2;
    y = y ?? h / 2;
    const z = Math.min(Math.max(this.zoom * f, 0.2), 500);
    f = z / this.zoom;
    // the point under (x, y) stays: pan' = (x - w/2) - f (x - w/2 - pan)
    this.pan[0] = (x - w / 2) - f * (x - w / 2 - this.pan[0]);
    this.pan[1] = (y - h / 2) - f * (y - h / 2 - this.pan[1]);
    this.zoom = z;
  }

  bindPointer() {
    const c = this.canvas;
    let drag = null;
    c.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; c.setPointerCapture(e.pointerId); });
    c.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.pan[0] += e.clientX - drag[0];
      this.pan[1] += e.clientY - drag[1];
      drag = [e.clientX, e.clientY];
      this.draw();
    });
    c.addEventListener('pointerup', () => { drag = null; });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const r = c.getBoundingClientRect();
      this.zoomAt(e.deltaY < 0 ? 1.15 : 1 / 1.15, e.clientX - r.left, e.clientY - r.top);
      this.draw();
    }, { passive: false });
  }
}
