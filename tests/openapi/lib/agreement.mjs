// agreement.mjs -- the request schema and the server agree both ways: for
// every typed parameter and many probe values, in each form a client can
// send it (JSON member, query string, multipart field), the document accepts
// the value exactly when the server does.
//
// "The server accepts" means it answers 200, or refuses for a reason no
// schema can state (a 422 from the mesh's content, a direction count that is
// not the face count, a grid over the daemon's --max-grid, an answer over
// --max-response or a job over --max-memory). Text values (the
// query string, fields) are read as OpenAPI's form style reads them: a text
// is valid when one of its readings -- the string itself, true/false, a
// decimal number -- validates.
import { form, request } from "./http.mjs";

const T = "/v1/parameterize";
const SEMANTIC = new Set(["directions_count", "grid_too_large", "response_too_large", "job_too_large"]);

// Rules between parameters are in their descriptions, not in the schemas
// (output=grid needs a grid, smoothing needs a field): a probe of such a
// parameter carries what it needs.
const NEEDS = {
  output: { grid: "3x3" },
  beta: { grid: "3x3" }, /* a list or auto chooses by the grid */
  smooth: { field: "constant:1,0,0" },
  smooth_weight: { field: "constant:1,0,0" },
};

// Disagreements no schema can remove, reported as notes: a regular
// expression cannot bound a decimal number (a JSON number or a typed text
// number can: they are numbers), so texts that hold numbers are checked for
// their syntax only, and their descriptions give the bounds.
const KNOWN = [
  { name: /^(picture_view|view)$/, value: "1e400,0,0",
    reason: "x,y,z text: a component that overflows a double (1e400) matches the pattern; the server refuses it as not finite" },
  { name: /^beta$/, value: "1e400,0,0",
    reason: "a beta list: an item that overflows a double (1e400) matches the pattern; the server refuses it as not finite" },
  { name: /^field$/, value: "feature:2",
    reason: "feature:Q text: Q outside (0, 1) matches the pattern; the server refuses it (the JSON form's quantile is bounded)" },
];
const known = (name, value) => KNOWN.find((k) => k.name.test(name) && k.value === value);

const ones = (n, v) => Array.from({ length: n }, () => v);
export function jsonProbes(nfaces) {
  return [null, true, false, 0, -1, 0.5, 1, 2, 2.5, 1e300, "", "2", "1", "abc", "2x2", "0x0", "1x5",
    "16x16", "2X3", "007x3", "99999999999x2", "0,1,2,3", "0,2,8,6", "0,1,2", "0,1,2,99999999999",
    "clamped", "uniform", "floater1997", "json", "mesh", "uv", "texture", "beta", "1,0,0", "0,0,0", "1,0",
    "constant:1,0,0", "radial-vertex:4", "curvature-min", "feature:0.5", "feature:2", "bogus",
    { generator: "constant", point: [1, 0, 0] }, { generator: "constant" }, { generator: "radial-vertex", vertex: 4 },
    { generator: "radial-vertex", vertex: 4.5 }, { generator: "feature", quantile: 0.5 }, { generator: "feature", quantile: 2 },
    { generator: "curvature-max", point: "ignored" }, { generator: "bogus" }, { weight: 1 }, { weight: 0 }, { weight: 1, x: 2 },
    16, 64, 64.5, 4096, 100000, [1, 0, 0], [0, 0, 0], [0, -0, 0], [1, 0], [1e-300, 0, 0],
    [], [2, 2], [0, 0], [-1, 5], [2.5, 2],
    [2, 2, 2], ["2", "2"], [2147483647, 2], [0, 2, 8, 6], [0, 1, 2, -1], [0, 1, 2, 2147483648],
    [0, 1, 2, 3.5], {}, ones(nfaces, [1, 0, 0]), ones(nfaces, [1, 0]), [[1, 0, 0]], ones(nfaces, ["a", 0, 0])];
}

export const TEXT_PROBES = ["constant:1,0,0", "constant: 1 , 0,0", "radial:0,0,0", "radial-vertex:4", "radial-vertex:+4",
  "radial-vertex:-1", "radial-vertex:x", "curvature-min", "curvature-max", "curvature-min:1", "feature",
  "feature:0.5", "feature:2", "constant:1,0", "bogus","", "0", "-1", "0.5", ".5", "5.", "1", "2", "2.5", "1e300", "1e400", "1e", " 2", "2 ",
  "16", "64", "64.0", "64.5", "1e2", "4096", "100000", "1,0,0", "0,0,0", "0,-0.0,0e3", "1, 0,0", "1,0", "1,0,0,0",
  ".5,+1,2e-1", "a,b,c", "0x1,0,0", "1e400,0,0", "uv", "texture", "stretch", "auto",
  "0,10,100", "0,,1", "1,-1", "3,", "0x10", "inf", "nan", "abc", "true", "false", "TRUE", "2x2", "0x0", "1x5", "16x16", "2X3", "007x3",
  "99999999999x2", "2147483647x2", "0,1,2,3", "0,2,8,6", "0,1,2", "0,1,2,99999999999", "clamped",
  "uniform", "json", "obj", "mesh", "grid"];

// The readings of a text in a form-style parameter.
function readings(text) {
  const r = [text];
  if (text === "true" || text === "false") r.push(text === "true");
  if (/^[-+]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][-+]?[0-9]+)?$/.test(text)) r.push(Number(text));
  return r;
}

async function verdict(answerPromise) {
  const a = await answerPromise;
  let code = "";
  try {
    code = JSON.parse(a.body).code ?? "";
  } catch { /* a 200 in another format */ }
  return { status: a.status, code, accepted: a.status === 200 || a.status === 422 || (a.status === 400 && SEMANTIC.has(code)) };
}

// Runs tasks (functions returning promises) a few at a time.
async function pool(tasks, width = 4) {
  const out = new Array(tasks.length);
  let next = 0;
  await Promise.all(Array.from({ length: width }, async () => {
    while (next < tasks.length) {
      const i = next++;
      out[i] = await tasks[i]();
    }
  }));
  return out;
}

// Properties worth probing: those with a type beyond free text.
const typed = (schema) => !(schema.type === "string" && !schema.pattern && !schema.enum);

function disagreement(where, value, schemaOk, v) {
  return `${where} = ${JSON.stringify(value)}: the document ${schemaOk ? "accepts" : "refuses"} it, ` +
    `the server answers ${v.status}${v.code ? " " + v.code : ""}`;
}

// The JSON document: each typed member, plus whole documents.
export async function jsonAgreement(base, contract, tiny, tinyJson, nfaces, notes = []) {
  const req = contract.doc.components.schemas.Request;
  const props = Object.entries(contract.doc.components.schemas.Request.properties).filter(([, s]) => typed(s));
  const cases = [];
  // A direction array of the wrong length is refused for its length first
  // (directions_count, beyond any schema): only the right length probes items.
  const probes = (name) => jsonProbes(nfaces).filter((v) => name !== "directions" || !Array.isArray(v) || v.length === nfaces || v.length === 1);
  for (const [name] of props) for (const v of probes(name)) cases.push([name, { obj: tiny, ...NEEDS[name], [name]: v }]);
  const docs = [{}, { obj: tiny, mesh: tinyJson }, { obj: tiny, size: 64 }, { obj: tiny, size: 64, picture_size: 64 }, { mesh: null }, { obj: null }, { obj: 5 }, { obj: tiny, nope: 1 },
    { mesh: { ...tinyJson, colour: "red" } }, { mesh: { vertices: tinyJson.vertices, faces: [[0, 1]] } },
    { mesh: { vertices: [[0, 0]], faces: [[0, 0, 0]] } }, { mesh: { vertices: [[0, 0, "a"]], faces: [] } },
    { mesh: { vertices: tinyJson.vertices, faces: [[0, 1, -1], ...tinyJson.faces.slice(1)] } },
    { mesh: { vertices: tinyJson.vertices, faces: [[0, 1, 4.5]] } },
    { mesh: { vertices: tinyJson.vertices, faces: [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]] } }];
  for (const d of docs) cases.push(["document", d]);
  const results = await pool(cases.map(([, body]) => () =>
    verdict(request(base, "POST", T, { headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) }))));
  const problems = [];
  cases.forEach(([name, body], i) => {
    const schemaOk = contract.errors(req, body).length === 0;
    if (schemaOk === results[i].accepted) return;
    const k = name !== "document" && known(name, body[name]);
    if (k) notes.push(`known: JSON ${name} = ${JSON.stringify(body[name])}: ${k.reason}`);
    else problems.push(disagreement(name === "document" ? "the document" : name, name === "document" ? body : body[name], schemaOk, results[i]));
  });
  return { problems, count: cases.length };
}

// A text parameter: the query string (in: query) or a multipart field.
export async function textAgreement(base, contract, tiny, where, notes = []) {
  const post = contract.doc.paths[T].post;
  const entries = where === "query"
    ? post.parameters.map((p) => [p.name, p.schema])
    : Object.entries(contract.doc.components.schemas.Form.properties);
  const cases = [];
  for (const [name, schema] of entries.filter(([, s]) => typed(s)))
    for (const text of TEXT_PROBES) cases.push([name, schema, text]);
  const send = ([name, , text]) => () => {
    const needs = NEEDS[name] ?? {};
    if (where === "query") {
      const q = new URLSearchParams({ ...needs, [name]: text }).toString().replace(/\+/g, "%20");
      return verdict(request(base, "POST", `${T}?${q}`, { headers: { "Content-Type": "model/obj" }, body: tiny }));
    }
    return verdict(request(base, "POST", T, { body: form({ mesh: { data: tiny, filename: "t.obj" }, ...needs, [name]: text }) }));
  };
  const results = await pool(cases.map(send));
  const problems = [];
  cases.forEach(([name, schema, text], i) => {
    const schemaOk = readings(text).some((v) => contract.errors(schema, v).length === 0);
    if (schemaOk === results[i].accepted) return;
    const k = known(name, text);
    if (k) notes.push(`known: ${where} ${name} = ${JSON.stringify(text)}: ${k.reason}`);
    else problems.push(disagreement(`${where} ${name}`, text, schemaOk, results[i]));
  });
  return { problems, count: cases.length };
}
