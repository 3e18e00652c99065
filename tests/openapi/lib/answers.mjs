// answers.mjs -- a representative set of real answers: every route with GET
// and HEAD, result documents with and without a grid, a direction field and
// per-vertex arrays, the other output formats, and every error status a
// client can provoke. Each case says what status (and problem code) it must
// get, so that the document is checked against the answers it is meant to
// describe, and what the body must show (a null grid, a null median...).
import { form, gridObj, raw, request } from "./http.mjs";

const T = "/v1/parameterize";
const json = (v) => ({ headers: { "Content-Type": "application/json" }, body: JSON.stringify(v) });
const obj = (text) => ({ headers: { "Content-Type": "model/obj" }, body: text });

// The cases against the main daemon (--max-body 1M --max-vertices 2000
// --max-grid 64x64). f: the files (tiny, patch, directions, ...).
export function mainCases(f) {
  const get = (path) => ["GET", "HEAD"].map((m) => ({
    what: "the route", status: 200, send: (u) => request(u, m, path),
  }));
  return [
    ...["/livez", "/readyz", "/metrics", "/v1/version", "/v1/openapi.json", "/", "/static/main.js",
      "/static/viewer.css", "/static/icon.svg"].flatMap(get),
    { what: "If-None-Match with the current ETag", status: 304, send: async (u) => {
      const etag = (await request(u, "HEAD", "/static/icon.svg")).headers.etag;
      return request(u, "GET", "/static/icon.svg", { headers: { "If-None-Match": etag } });
    } },
    { what: "a file the viewer does not have", status: 404, code: "not_found", send: (u) => request(u, "GET", "/static/nope.js") },
    { what: "JSON with obj text, no grid, no field", status: 200,
      send: (u) => request(u, "POST", T, json({ obj: f.tiny })),
      body: (d) => [d.grid === null || "grid is not null", d.beta_max.median === null || "median is not null",
        d.distortion.along_field === null || "along_field is not null", !("per_vertex" in d.beta_max) || "per_vertex"] },
    { what: "JSON with a mesh object, grid [3,3], per_vertex", status: 200,
      send: (u) => request(u, "POST", T, json({ mesh: f.tinyJson, grid: [3, 3], per_vertex: true, scheme: "floater" })),
      body: (d) => [d.grid?.rows === 3 || "no 3-row grid", Array.isArray(d.beta_eff.per_vertex) || "no per_vertex"] },
    { what: "multipart patch + directions, beta 30, grid 8x8, per_vertex", status: 200,
      send: (u) => request(u, "POST", T, { body: form({ mesh: { data: f.patch, filename: "patch.obj" },
        directions: { data: f.directions, filename: "directions.txt" }, beta: "30", grid: "8x8", per_vertex: "1" }) }),
      body: (d) => [typeof d.beta_max.median === "number" || "no median", d.beta_max.histogram.length > 0 || "no histogram",
        typeof d.distortion.along_field === "number" || "no along_field", d.beta_max.per_vertex.includes(null) || "no null entry"] },
    { what: "JSON with a generated field, smoothed softly, vectors out, a grid", status: 200,
      send: (u) => request(u, "POST", T, json({ mesh: f.tinyJson, field: { generator: "radial", point: [0.5, 0.5, 0] },
        smooth: { weight: 1 }, output_field: true, grid: [4, 4], beta: 1 })),
      body: (d) => [d.field?.source === "smoothed" || "field not smoothed", d.field?.vectors?.length === d.mesh.faces || "no vectors",
        d.approximation !== null || "no approximation", d.field?.smooth?.weight === 1 || "no weight"] },
    { what: "sparse directions smoothed hard", status: 200,
      send: (u) => request(u, "POST", `${T}?smooth=1`, { body: form({ mesh: { data: f.tiny, filename: "t.obj" },
        directions: "1 0 0\n-\n-\n-\n-\n-\n-\n0 1 0\n" }) }),
      body: (d) => [d.field?.smooth?.hard === true || "not hard", d.field?.smooth?.weight === null || "weight not null",
        d.field?.generator === null || "generator not null"] },
    { what: "output=field: the field used as text", status: 200, ctype: "text/plain",
      send: (u) => request(u, "POST", `${T}?output=field&field=curvature-max`, obj(f.tiny)) },
    { what: "multipart with a params JSON part, anisotropic", status: 200,
      send: (u) => request(u, "POST", T, { body: form({ mesh: { data: f.patch, filename: "patch.obj" },
        params: JSON.stringify({ scheme: "anisotropic", beta: 200, directions: f.directionsJson }) }) }) },
    { what: "raw OBJ with query parameters", status: 200,
      send: (u) => request(u, "POST", `${T}?scheme=uniform&corners=0,2,8,6&grid=2x2`, obj(f.tiny)) },
    { what: "OFF as model/off", status: 200,
      send: (u) => request(u, "POST", T, { headers: { "Content-Type": "model/off" }, body: f.squareOff }) },
    { what: "a JSON mesh as text/plain", status: 200,
      send: (u) => request(u, "POST", T, { headers: { "Content-Type": "text/plain" }, body: JSON.stringify(f.tinyJson) }) },
    { what: "a request document without Content-Type", status: 200,
      send: (u) => request(u, "POST", T, { body: Buffer.from(JSON.stringify({ mesh: f.tinyJson, beta: 1 })) }) },
    { what: "a binary PLY as model/x-ply, answered as PLY (format=ply)", status: 200, ctype: "model/x-ply",
      send: (u) => request(u, "POST", `${T}?format=ply`, { headers: { "Content-Type": "model/x-ply" }, body: f.plyBinary }) },
    { what: "a PLY as application/ply, answered as JSON", status: 200,
      send: (u) => request(u, "POST", T, { headers: { "Content-Type": "application/ply" }, body: f.plyBinary }) },
    { what: "a malformed PLY", status: 400, code: "malformed_ply",
      send: (u) => request(u, "POST", T, { headers: { "Content-Type": "model/x-ply" }, body: "ply\nformat ascii 1.0\nelement vertex x\n" }) },
    { what: "output=mesh: the mesh with UVs as OBJ", status: 200, ctype: "model/obj",
      send: (u) => request(u, "POST", `${T}?output=mesh`, obj(f.tiny)) },
    { what: "Accept: model/obj", status: 200, ctype: "model/obj",
      send: (u) => request(u, "POST", T, { ...obj(f.tiny), headers: { "Content-Type": "model/obj", Accept: "model/obj" } }) },
    { what: "output=grid: the grid as OBJ", status: 200, ctype: "model/obj",
      send: (u) => request(u, "POST", `${T}?output=grid&grid=4x4`, obj(f.tiny)) },
    { what: "Accept: image/svg+xml, the uv picture", status: 200, ctype: "image/svg+xml",
      send: (u) => request(u, "POST", `${T}?output=picture&size=64`, { ...obj(f.tiny), headers: { "Content-Type": "model/obj", Accept: "image/svg+xml" } }) },
    { what: "Accept: image/png, the texture picture", status: 200, ctype: "image/png",
      send: (u) => request(u, "POST", `${T}?picture=texture&picture_size=64&view=0,0,1`, { ...obj(f.tiny), headers: { "Content-Type": "model/obj", Accept: "image/png" } }) },
    { what: "GET on an unknown path", status: 404, code: "not_found", send: (u) => request(u, "GET", "/nowhere") },
    { what: "HEAD on an unknown path", status: 404, send: (u) => request(u, "HEAD", "/v2/parameterize") },
    { what: "GET on the POST route", status: 405, code: "method_not_allowed", send: (u) => request(u, "GET", T) },
    { what: "PUT on a GET route", status: 405, code: "method_not_allowed", send: (u) => request(u, "PUT", "/livez") },
    { what: "malformed JSON", status: 400, code: "malformed_json", send: (u) => request(u, "POST", T, { headers: { "Content-Type": "application/json" }, body: "{\"obj\": " }) },
    { what: "malformed OBJ", status: 400, code: "malformed_obj", send: (u) => request(u, "POST", T, obj(f.malformed)) },
    { what: "malformed OFF", status: 400, code: "malformed_off", send: (u) => request(u, "POST", T, { headers: { "Content-Type": "model/off" }, body: "OFF\n3 1 0\n0 0\n" }) },
    { what: "JSON that is not a mesh", status: 400, code: "malformed_json_mesh", send: (u) => request(u, "POST", T, json({ mesh: { vertices: 1, faces: [] } })) },
    { what: "malformed multipart", status: 400, code: "malformed_multipart",
      send: (u) => request(u, "POST", T, { headers: { "Content-Type": "multipart/form-data; boundary=xyz" }, body: "--xyz\r\nno headers here" }) },
    { what: "malformed directions", status: 400, code: "malformed_directions",
      send: (u) => request(u, "POST", T, { body: form({ mesh: { data: f.tiny, filename: "t.obj" }, directions: "1 2 x\n" }) }) },
    { what: "directions, not one per face", status: 400, code: "directions_count", send: (u) => request(u, "POST", T, json({ obj: f.tiny, directions: [[1, 0, 0]] })) },
    { what: "beta out of range", status: 400, code: "bad_parameter", send: (u) => request(u, "POST", `${T}?beta=-1`, obj(f.tiny)) },
    { what: "an unknown member", status: 400, code: "bad_parameter", send: (u) => request(u, "POST", T, json({ obj: f.tiny, bta: 1 })) },
    { what: "no mesh", status: 400, code: "missing_mesh", send: (u) => request(u, "POST", T, json({ beta: 1 })) },
    { what: "a grid over --max-grid", status: 400, code: "grid_too_large", send: (u) => request(u, "POST", `${T}?grid=100x100`, obj(f.tiny)) },
    { what: "Accept that admits nothing", status: 406, code: "not_acceptable", send: (u) => request(u, "POST", T, { ...obj(f.tiny), headers: { "Content-Type": "model/obj", Accept: "text/csv" } }) },
    { what: "no Content-Length, not chunked", status: 411, code: "length_required",
      send: (u) => raw(u, "POST", T, `POST ${T} HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nConnection: close\r\n\r\n`) },
    { what: "Content-Length over --max-body", status: 413, code: "body_too_large",
      send: (u) => raw(u, "POST", T, `POST ${T} HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: 2000000\r\nConnection: close\r\n\r\n`) },
    { what: "a mesh over --max-vertices", status: 413, code: "too_many_vertices", send: (u) => request(u, "POST", T, obj(gridObj(50))) },
    { what: "a request line over the connection's memory", status: 414,
      send: (u) => raw(u, "GET", "/livez?...", `GET /livez?${"a".repeat(300000)} HTTP/1.1\r\nHost: x\r\n\r\n`) },
    { what: "headers over the connection's memory", status: 431,
      send: (u) => raw(u, "GET", "/livez", `GET /livez HTTP/1.1\r\nHost: x\r\nX-Big: ${"a".repeat(300000)}\r\n\r\n`) },
    { what: "an unsupported Content-Type", status: 415, code: "unsupported_media_type", send: (u) => request(u, "POST", T, { headers: { "Content-Type": "image/png" }, body: f.tiny }) },
    { what: "a face with a vertex out of range", status: 422, code: "index_out_of_range", send: (u) => request(u, "POST", T, obj(f.badIndex)) },
    { what: "a zero-area face", status: 422, code: "zero_area_face", send: (u) => request(u, "POST", T, obj(f.zeroArea)) },
    { what: "a closed surface", status: 422, code: "closed_surface", send: (u) => request(u, "POST", T, obj(f.closed)) },
    { what: "corners off the boundary", status: 422, code: "bad_corners", send: (u) => request(u, "POST", T, json({ obj: f.tiny, corners: [4, 0, 2, 8] })) },
  ];
}

// Polls GET /metrics until the gauge `name` reads `value` (10 s at most).
async function gaugeReaches(u, name, value) {
  const line = new RegExp(`^${name} (\\d+)$`, "m");
  for (const until = Date.now() + 10000; Date.now() < until; ) {
    const m = line.exec((await request(u, "GET", "/metrics")).body);
    if (m && Number(m[1]) === value) return true;
    await new Promise((r) => setTimeout(r, 5));
  }
  return false;
}

// A full queue (--workers 1 --queue 1): a long job holds the worker (beta=auto
// with a grid on 48k vertices: seconds), a second one waits in the queue,
// each sent once the daemon's gauges show the one before in place; then
// /readyz is 503 and a POST is 503 queue_full, and both jobs answer 200.
// Returns [{what, status, code, answer}].
export async function queueCases(u, f) {
  const slow = gridObj(220), long = `${T}?beta=auto&grid=48x48`;
  const first = request(u, "POST", long, obj(slow));
  await gaugeReaches(u, "anisoparam_workers_busy", 1);
  const second = request(u, "POST", T, obj(slow));
  await gaugeReaches(u, "anisoparam_queue_depth", 1);
  const out = [];
  out.push({ what: "GET /readyz with a full queue", status: 503, answer: await request(u, "GET", "/readyz") });
  out.push({ what: "HEAD /readyz with a full queue", status: 503, answer: await request(u, "HEAD", "/readyz") });
  out.push({ what: "POST with a full queue", status: 503, code: "queue_full", answer: await request(u, "POST", T, obj(f.tiny)) });
  for (const [i, a] of (await Promise.all([first, second])).entries())
    out.push({ what: `slow job ${i + 1} (48k vertices)`, status: 200, answer: a });
  return out;
}

// --job-timeout 0.05: a slow job answers 504 timeout.
export async function timeoutCases(u) {
  return [{ what: "a job past --job-timeout", status: 504, code: "timeout",
    answer: await request(u, "POST", T, obj(gridObj(220))) }];
}

