// params_form.js -- the form follows the daemon's parameter table: the
// multipart properties of POST /v1/parameterize in GET /v1/openapi.json.
// The page has its own widgets for the mesh, the directions, the scheme,
// β, κ and the grid; a `field` parameter (a field generator), when the
// daemon has one, joins the direction-field box; every other parameter,
// including ones added after this page was written, gets a plain control
// under "More parameters", built from its schema (enum: a list, boolean: a
// check box, number: a number box, otherwise text with the schema's
// pattern). A control left at its default sends nothing.

const OWN_WIDGETS = new Set(['mesh', 'directions', 'params', 'scheme', 'beta', 'clamp_factor', 'grid']);

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  Object.assign(e, props);
  for (const c of children) e.append(c);
  return e;
}

function choicesOf(p) {
  const list = p.json.enum ?? p.form.enum;
  return Array.isArray(list) ? list.filter((v) => v !== '') : null;
}

/** A labelled control for parameter p; returns {node, read}. */
function genericControl(p, label) {
  const id = `p-${p.name}`;
  const help = p.json.description ?? p.form.description ?? '';
  const hint = el('p', { className: 'hint', id: `${id}-help`, textContent: help });
  const def = p.json.default ?? p.form.default;
  let input, read;
  if (p.json.type === 'boolean') {
    input = el('input', { type: 'checkbox', id, checked: def === true || def === 'true' });
    read = () => (input.checked === (def === true || def === 'true') ? undefined : String(input.checked));
    const lab = el('label', { className: 'check', htmlFor: id }, input, ` ${label}`);
    input.setAttribute('aria-describedby', hint.id);
    return { node: el('div', { className: 'param' }, lab, hint), read, input };
  }
  const choices = choicesOf(p);
  if (choices) {
    input = el('select', { id });
    input.append(el('option', { value: '', textContent: def !== undefined ? `(default: ${def})` : '(none)' }));
    for (const c of choices) input.append(el('option', { value: c, textContent: c }));
  } else if (p.json.type === 'number' || p.json.type === 'integer') {
    input = el('input', { type: 'number', id, step: p.json.type === 'integer' ? '1' : 'any' });
    if (p.json.minimum !== undefined) input.min = p.json.minimum;
    if (p.json.maximum !== undefined) input.max = p.json.maximum;
    if (def !== undefined) input.placeholder = String(def);
  } else {
    input = el('input', { type: 'text', id, spellcheck: false, autocomplete: 'off' });
    const pattern = p.form.pattern?.replace(/^\^|\$$/g, '');
    if (pattern && pattern.length <= 40) input.placeholder = pattern; // a long one helps nobody
  }
  read = () => (input.value.trim() === '' ? undefined : input.value.trim());
  input.setAttribute('aria-describedby', hint.id);
  const lab = el('label', { htmlFor: id, textContent: label });
  return { node: el('div', { className: 'param' }, lab, input, hint), read, input };
}

/** The part of a "name: text; name: text" description about one choice
 * (all of it when it is not written that way). */
function schemeHelp(description, choice) {
  const part = description.split(/;\s*/).find((s) => s.startsWith(`${choice}:`));
  return part ? part.slice(choice.length + 1).trim() : description;
}

/**
 * Fills the page's own widgets from the table (choices, defaults, bounds)
 * and builds the others. els: {scheme, schemeHelp, clampFactor, betaNumber,
 * gridBox, fieldSet, more, moreBox}. Returns {has(name), extras():
 * {name: text} of the generic controls that are not at their default,
 * inputs: the generic controls' elements}.
 */
export function buildForm(params, els) {
  const byName = new Map(params.map((p) => [p.name, p]));
  const scheme = byName.get('scheme');
  if (scheme) {
    const def = scheme.json.default ?? scheme.form.default;
    for (const c of choicesOf(scheme) ?? [])
      els.scheme.append(el('option', { value: c, textContent: c, selected: c === def }));
    const help = () => { els.schemeHelp.textContent = schemeHelp(scheme.json.description ?? '', els.scheme.value); };
    els.scheme.addEventListener('change', help);
    help();
  }
  const kappa = byName.get('clamp_factor')?.json;
  if (kappa) {
    if (kappa.maximum !== undefined) els.clampFactor.max = kappa.maximum;
    if (kappa.default !== undefined) els.clampFactor.value = kappa.default;
    els.clampFactor.title = kappa.description ?? '';
  } else {
    els.clampFactor.disabled = true;
  }
  if (!byName.has('grid')) els.gridBox.hidden = true;

  const extras = [];
  for (const p of params) {
    if (OWN_WIDGETS.has(p.name)) continue;
    const isField = p.name === 'field';
    const c = genericControl(p, isField ? 'Generated field' : p.name);
    (isField ? els.fieldSet : els.more).append(c.node);
    extras.push({ name: p.name, read: c.read, input: c.input });
  }
  if (!extras.some((x) => x.name !== 'field')) els.moreBox.hidden = true;
  return {
    has: (name) => byName.has(name),
    inputs: extras.map((x) => x.input),
    extras() {
      const out = {};
      for (const x of extras) {
        const v = x.read();
        if (v !== undefined) out[x.name] = v;
      }
      return out;
    },
  };
}
