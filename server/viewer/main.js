// main.js -- the viewer page: reads the daemon's parameter table, takes a
// mesh (and a direction field) from the file boxes or a drop, sends them
// with the form's values to POST /v1/parameterize whenever something
// changes, and hands the answer to the views, the β slider and the
// figures. <body data-state> (loading, idle, busy, done, error) and
// data-answers (answers shown so far) let a person or a test see where it
// is.

import { getJson, formParameters, Solver } from './api_client.js';
import { buildForm } from './params_form.js';
import { BetaSlider, formatBeta } from './beta_slider.js';
import { parseMesh, parseDirections } from './mesh_parse.js';
import { UVView } from './uv_view.js';
import { showFigures, showProblem, hideProblem } from './figures.js';

const $ = (id) => document.getElementById(id);
const MESH_EXTENSIONS = /\.(obj|off|json)$/i;
const DEBOUNCE_MS = 150;

const state = { meshFile: null, mesh: null, dirFile: null, dirs: null, answers: 0 };
let form, slider, uvView, surfaces = null, debounce = 0;

/** Shows text over a view's canvas (null: nothing). */
function placeholder(canvasId, text) {
  const p = $(canvasId).nextElementSibling;
  p.hidden = !text;
  if (text) p.textContent = text;
}

function setState(s, text) {
  document.body.dataset.state = s;
  if (text !== undefined) $('status').textContent = text;
}

async function loadSurfaces() {
  try {
    const { SurfaceViews } = await import('./surface_view.js');
    surfaces = new SurfaceViews([$('view-texture'), $('view-grid')]);
  } catch (e) {
    for (const id of ['cap-texture', 'cap-grid']) $(id).append(` — unavailable: ${e.message}`);
  }
}

function fields() {
  const f = { scheme: $('p-scheme').value, beta: String(slider.beta) };
  if (!$('p-clamp_factor').disabled && $('p-clamp_factor').value !== '') f.clamp_factor = $('p-clamp_factor').value;
  if (form.has('grid') && $('grid-rows').value && $('grid-cols').value) f.grid = `${$('grid-rows').value}x${$('grid-cols').value}`;
  return { ...f, ...form.extras() };
}

function solve() {
  clearTimeout(debounce);
  if (!state.meshFile) {
    setState('idle', 'Open a mesh first');
    return;
  }
  const body = new FormData();
  body.append('mesh', state.meshFile, state.meshFile.name);
  if (state.dirFile) body.append('directions', state.dirFile, state.dirFile.name);
  const f = fields();
  for (const [k, v] of Object.entries(f)) body.append(k, v);
  solver.request(body, f);
}

function changed() {
  if (!$('auto').checked || !state.meshFile) return;
  clearTimeout(debounce);
  debounce = setTimeout(solve, DEBOUNCE_MS);
}

const solver = new Solver({
  onBusy(busy, f) {
    if (busy) setState('busy', `Solving: ${f.scheme}, β = ${formatBeta(Number(f.beta))}…`);
  },
  onAnswer(doc, f, ms) {
    hideProblem($('error'));
    $('stats').classList.remove('stale');
    state.answers++;
    document.body.dataset.answers = String(state.answers);
    showAnswer(doc, ms);
    setState('done', `${f.scheme}, β = ${formatBeta(Number(f.beta))}: answered in ${Math.round(ms)} ms`);
  },
  onProblem(problem, f) {
    showProblem($('error'), problem);
    $('stats').classList.add('stale'); // the figures below are of an earlier answer
    setState('error', `${f.scheme}, β = ${formatBeta(Number(f.beta))}: ${problem.title || 'error'}`);
  },
});

function showAnswer(doc, ms) {
  showFigures($('stats'), doc, ms);
  slider.setAnswer(doc.beta_max, doc.beta_eff);
  const m = state.mesh;
  if (!m || !Array.isArray(doc.uv) || doc.uv.length !== m.nv) {
    $('mesh-info').textContent += m ? ' (the answer has another vertex count: views not updated)' : '';
    return;
  }
  const uv = new Float32Array(2 * m.nv);
  doc.uv.forEach((p, i) => { uv[2 * i] = p[0]; uv[2 * i + 1] = p[1]; });
  uvView.setAnswer(uv, doc.corners);
  placeholder('view-uv', null);
  placeholder('view-grid', doc.grid ? null : 'No grid asked: set the grid size');
  if (surfaces) {
    surfaces.setUV(uv);
    surfaces.setGrid(doc.grid ?? null);
  }
  $('grid-legend').textContent = doc.grid
    ? `${doc.grid.rows} × ${doc.grid.cols}; red: v constant, blue: u constant`
    : 'no grid asked';
}

/** A new mesh: nothing shown belongs to it until its answer comes. */
function clearAnswer() {
  $('stats').replaceChildren();
  $('stats').classList.remove('stale');
  hideProblem($('error'));
  placeholder('view-uv', 'The map appears after the first answer');
  placeholder('view-grid', 'The grid appears after the first answer with a grid size');
  if (surfaces) surfaces.setGrid(null);
}

async function openMesh(file) {
  state.meshFile = file;
  state.mesh = null;
  clearAnswer();
  try {
    const t0 = performance.now();
    state.mesh = parseMesh(await file.text());
    $('mesh-info').textContent = `${file.name}: ${state.mesh.nv} vertices, ${state.mesh.nf} triangles (read in ${Math.round(performance.now() - t0)} ms)`;
    uvView.setMesh(state.mesh);
    placeholder('view-texture', null);
    if (surfaces) {
      surfaces.setMesh(state.mesh);
      surfaces.setUV(null);
    }
    showField();
  } catch (e) {
    placeholder('view-texture', 'The viewer cannot draw this mesh');
    $('mesh-info').textContent = `${file.name}: the viewer cannot draw it (${e.message}); the daemon will say what it thinks.`;
  }
  solve();
}

async function openDirections(file) {
  state.dirFile = file;
  try {
    state.dirs = parseDirections(await file.text());
    $('directions-info').textContent = `${file.name}: ${state.dirs.length / 3} vectors`;
  } catch (e) {
    state.dirs = null;
    $('directions-info').textContent = `${file.name}: ${e.message}`;
  }
  showField();
  changed();
}

function showField() {
  if (surfaces) surfaces.setField($('show-field').checked ? state.dirs : null);
}

/** Dropped files: a mesh by its extension, anything else as directions. */
function onDrop(files) {
  const list = [...files];
  const mesh = list.find((f) => MESH_EXTENSIONS.test(f.name)) ?? (state.meshFile ? null : list[0]);
  const dirs = list.find((f) => f !== mesh);
  if (dirs) {
    state.dirFile = dirs; // sent with the mesh's first request
    openDirections(dirs);
  }
  if (mesh) openMesh(mesh);
}

function bindDrop() {
  let depth = 0;
  const drop = $('drop');
  window.addEventListener('dragenter', (e) => { e.preventDefault(); depth++; drop.hidden = false; });
  window.addEventListener('dragleave', () => { if (--depth <= 0) { depth = 0; drop.hidden = true; } });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    drop.hidden = true;
    if (e.dataTransfer?.files?.length) onDrop(e.dataTransfer.files);
  });
}

function bindControls() {
  $('mesh-file').addEventListener('change', (e) => e.target.files[0] && openMesh(e.target.files[0]));
  $('directions-file').addEventListener('change', (e) => e.target.files[0] && openDirections(e.target.files[0]));
  $('directions-clear').addEventListener('click', () => {
    Object.assign(state, { dirFile: null, dirs: null });
    $('directions-file').value = '';
    $('directions-info').textContent = 'None.';
    showField();
    changed();
  });
  $('show-field').addEventListener('change', showField);
  $('p-scheme').addEventListener('change', () => slider.setScheme($('p-scheme').value));
  $('p-clamp_factor').addEventListener('input', () => slider.setKappa(Number($('p-clamp_factor').value)));
  for (const id of ['p-scheme', 'p-clamp_factor', 'grid-rows', 'grid-cols']) $(id).addEventListener('change', changed);
  for (const input of form.inputs) input.addEventListener('change', changed);
  $('uv-color').addEventListener('change', (e) => uvView.setMode(e.target.value));
  $('controls').addEventListener('submit', (e) => { e.preventDefault(); solve(); });
}

async function main() {
  const [openapi, version] = await Promise.all([getJson('/v1/openapi.json'), getJson('/v1/version').catch(() => null)]);
  form = buildForm(formParameters(openapi), {
    scheme: $('p-scheme'), schemeHelp: $('p-scheme-help'), clampFactor: $('p-clamp_factor'),
    gridBox: $('grid-rows').closest('div').parentElement, fieldSet: $('field-set'),
    more: $('more-params'), moreBox: $('more'),
  });
  if (version) {
    $('server').textContent = `${version.name} ${version.version}, ${version.workers} workers, up to ${version.max_vertices} vertices`;
    if (Array.isArray(version.max_grid)) { $('grid-rows').max = version.max_grid[0]; $('grid-cols').max = version.max_grid[1]; }
  }
  slider = new BetaSlider({
    range: $('beta-range'), number: $('beta-number'), canvas: $('beta-hist'), note: $('beta-note'), onChange: changed,
  });
  slider.setKappa(Number($('p-clamp_factor').value));
  slider.setScheme($('p-scheme').value);
  uvView = new UVView($('view-uv'), $('uv-legend'));
  await loadSurfaces();
  bindControls();
  bindDrop();
  setState('idle', 'Open a mesh');
}

main().catch((e) => {
  showProblem($('error'), { title: 'The viewer could not start', detail: String(e.message || e) });
  setState('error', 'not started');
});
