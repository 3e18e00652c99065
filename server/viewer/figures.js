// figures.js -- the numbers of the answer document, one card per member
// object (β_max, β_eff, validity, distortion, solver, timing, mesh, grid
// size), in a known order first, then any member a newer daemon adds.
// Every value cell carries data-key="member.field", and problem+json
// errors show their title, detail, code and status.

const CARDS = [
  ['request', 'Request'],
  ['mesh', 'Mesh'],
  ['beta_max', 'β_max (interior vertices)'],
  ['beta_eff', 'β_eff = min(β, κ β_max)'],
  ['validity', 'Validity'],
  ['distortion', 'Distortion'],
  ['solver', 'Solver'],
  ['timing_ms', 'Timing (ms)'],
  ['grid', 'Remeshed grid'],
];
// Shown elsewhere (the views, the slider) or too long for a card.
const SKIP = new Set(['uv', 'points', 'faces', 'bary', 'histogram', 'values', 'per_vertex', 'ear_faces']);
// Counts that mean trouble when not zero.
const BAD_WHEN_NONZERO = new Set(['validity.flipped', 'validity.degenerate', 'validity.outside', 'validity.ears', 'validity.negative_weights']);

export function formatNumber(x) {
  if (!Number.isFinite(x)) return String(x);
  if (Number.isInteger(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return x.toExponential(2);
  return String(Number(x.toPrecision(4)));
}

function cell(key, value) {
  const td = document.createElement('td');
  td.dataset.key = key;
  if (typeof value === 'number') {
    td.textContent = formatNumber(value);
    if (BAD_WHEN_NONZERO.has(key) && value !== 0) td.className = 'bad';
  } else if (Array.isArray(value)) {
    td.textContent = value.length <= 8 ? value.join(', ') : `${value.length} values`;
  } else {
    td.textContent = value === null ? '—' : String(value);
    td.className = 'text';
  }
  return td;
}

function card(name, title, obj) {
  const section = document.createElement('section');
  section.className = 'card';
  section.dataset.member = name;
  const h = document.createElement('h2');
  h.textContent = title;
  const table = document.createElement('table');
  for (const [k, v] of Object.entries(obj)) {
    if (SKIP.has(k) || (v !== null && typeof v === 'object' && !Array.isArray(v))) continue;
    if (Array.isArray(v) && v.length > 8) continue;
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = k.replace(/_/g, ' ');
    tr.append(th, cell(`${name}.${k}`, v));
    table.append(tr);
  }
  if (obj.ear_faces && obj.ear_faces.length) {
    const tr = document.createElement('tr');
    tr.innerHTML = '<th scope="row">ear faces</th>';
    tr.append(cell(`${name}.ear_faces`, obj.ear_faces));
    table.append(tr);
  }
  section.append(h, table);
  return section;
}

/** Shows doc in box; elapsed: the request's round trip in ms. */
export function showFigures(box, doc, elapsed) {
  const request = {};
  for (const [k, v] of Object.entries(doc))
    if (v === null || typeof v !== 'object' || (Array.isArray(v) && v.length <= 8)) request[k] = v;
  if (elapsed !== undefined) request.round_trip_ms = elapsed;
  const members = { request, ...doc };
  const known = new Set(CARDS.map(([k]) => k));
  const cards = CARDS.filter(([k]) => members[k] && typeof members[k] === 'object').map(([k, t]) => card(k, t, members[k]));
  for (const [k, v] of Object.entries(doc))
    if (!known.has(k) && !SKIP.has(k) && v && typeof v === 'object' && !Array.isArray(v)) cards.push(card(k, k, v));
  box.replaceChildren(...cards);
}

/** problem: an RFC 9457 document (title, detail, code, status). */
export function showProblem(box, problem) {
  const strong = document.createElement('strong');
  strong.textContent = problem.title || 'Error';
  const detail = document.createElement('span');
  detail.className = 'detail';
  detail.textContent = problem.detail || '';
  const code = document.createElement('div');
  code.className = 'code';
  code.textContent = [problem.status && `HTTP ${problem.status}`, problem.code].filter(Boolean).join(' · ');
  box.replaceChildren(strong, detail, code);
  box.hidden = false;
}

export function hideProblem(box) {
  box.hidden = true;
  box.replaceChildren();
}
