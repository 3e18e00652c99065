// api_client.js -- the daemon's API as the viewer uses it: the OpenAPI
// document (which parameters the form takes), the version, and
// POST /v1/parameterize as multipart/form-data, the body `curl -F` sends.

export async function getJson(path) {
  const r = await fetch(path, { headers: { Accept: 'application/json' } });
  if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
  return r.json();
}

/** A schema of the document with its $ref followed, and null dropped from
 * its type and enum (in a request, null only means "not given"). */
function plainSchema(openapi, schema) {
  let s = schema ?? {};
  for (let n = 0; typeof s.$ref === 'string' && n < 8; n++)
    s = s.$ref.replace(/^#\//, '').split('/').reduce((o, k) => o?.[k], openapi) ?? {};
  if (Array.isArray(s.type)) s = { ...s, type: s.type.find((t) => t !== 'null') };
  if (Array.isArray(s.enum)) s = { ...s, enum: s.enum.filter((v) => v !== null) };
  return s;
}

/** The multipart properties of POST /v1/parameterize, each with the JSON
 * request schema of the same name beside it (types, bounds), in the
 * server's order: [{name, form, json}]. A property that refers to another
 * (a second name of a parameter) is left out. */
export function formParameters(openapi) {
  const post = openapi?.paths?.['/v1/parameterize']?.post;
  const form = plainSchema(openapi, post?.requestBody?.content?.['multipart/form-data']?.schema).properties ?? {};
  const json = plainSchema(openapi, { $ref: '#/components/schemas/Request' }).properties ?? {};
  return Object.keys(form)
    .filter((name) => !String(form[name]?.$ref ?? '').includes('/properties/'))
    .map((name) => ({ name, form: plainSchema(openapi, form[name]), json: plainSchema(openapi, json[name]) }));
}

/** A problem+json document, or one made from a response that is not. */
async function problemOf(r) {
  const type = r.headers.get('Content-Type') || '';
  const text = await r.text();
  if (type.includes('json')) {
    try {
      return JSON.parse(text);
    } catch (e) { /* fall through */ }
  }
  return { title: `HTTP ${r.status} ${r.statusText}`, status: r.status, detail: text.slice(0, 500) };
}

/**
 * Sends one request at a time: while one runs, only the newest of the
 * requests asked for since waits, so a slider dragged across fifty values
 * costs at most two solves, and the answer shown is always the one of the
 * last values. onAnswer(doc, sent) and onProblem(problem, sent) receive
 * what was sent (a plain object of the form's text fields).
 */
export class Solver {
  constructor({ onAnswer, onProblem, onBusy }) {
    this.onAnswer = onAnswer;
    this.onProblem = onProblem;
    this.onBusy = onBusy;
    this.running = false;
    this.pending = null;
  }

  /** form: a FormData; fields: its text members, for display. */
  request(form, fields) {
    this.pending = { form, fields };
    if (!this.running) this.pump();
  }

  async pump() {
    this.running = true;
    while (this.pending) {
      const { form, fields } = this.pending;
      this.pending = null;
      this.onBusy(true, fields);
      const t0 = performance.now();
      try {
        const r = await fetch('/v1/parameterize', { method: 'POST', body: form, headers: { Accept: 'application/json' } });
        if (r.ok) {
          const doc = await r.json();
          if (!this.pending) this.onAnswer(doc, fields, performance.now() - t0);
        } else {
          const problem = await problemOf(r);
          if (!this.pending) this.onProblem(problem, fields);
        }
      } catch (e) {
        if (!this.pending) this.onProblem({ title: 'The daemon did not answer', detail: String(e.message || e) }, fields);
      }
    }
    this.running = false;
    this.onBusy(false);
  }
}
