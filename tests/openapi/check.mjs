// check.mjs -- the OpenAPI contract of anisoparamd, checked against the
// running service (tests/scripts/openapi.sh runs it; see README "The API
// contract"):
//   1. the document the daemon serves is valid OpenAPI 3.1 for two
//      independent validators (@seriousme/openapi-schema-validator, and
//      Redocly's lint with its recommended rules);
//   2. its generated parts cover the code's tables (a schema for every
//      problem status, no marker left);
//   3. real answers -- a representative set from three daemons, and every
//      answer the C HTTP tests recorded ($AP_HTTP_RECORD) -- match the
//      response the document declares: status, headers, Content-Type and
//      the body's schema (ajv, draft 2020-12, no undocumented members);
//   4. the request schema accepts a parameter value exactly when the server
//      does, in JSON, in the query string and in multipart fields;
//   5. a TypeScript client generated from it (openapi-typescript +
//      openapi-fetch) compiles with tsc --strict and runs against the daemon.
//
//   node tests/openapi/check.mjs BUILD-DIR [RECORD-DIR]
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { Validator } from "@seriousme/openapi-schema-validator";
import { createConfig, lint } from "@redocly/openapi-core";

import { mainCases, queueCases, timeoutCases } from "./lib/answers.mjs";
import { jsonAgreement, textAgreement } from "./lib/agreement.mjs";
import { Contract, mediaType } from "./lib/contract.mjs";
import { startDaemon } from "./lib/daemon.mjs";
import { request } from "./lib/http.mjs";
import { none, note, ok, summary } from "./lib/tap.mjs";

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, "../..");
const BUILD = path.resolve(process.argv[2] ?? "build");
const RECORD = process.argv[3];
const OUT = path.join(BUILD, "openapi");
const DAEMON = path.join(BUILD, "anisoparamd");

// Lint findings accepted, each with its reason (anything else fails).
const ACCEPTED_LINT = {
  "info-license": "the project has not chosen a licence yet (no LICENSE file)",
  "no-unused-components#/components/responses/NotFound":
    "answers of paths the document does not list: OpenAPI has no place to attach them",
  "no-unused-components#/components/responses/MethodNotAllowed":
    "answers of methods a listed path does not support: likewise",
};

const read = (p) => fs.readFileSync(path.join(ROOT, p), "utf8");
function files() {
  const tiny = read("tests/data/http_tiny.obj");
  const tinyJson = {
    vertices: tiny.split("\n").filter((l) => l.startsWith("v ")).map((l) => l.split(/\s+/).slice(1).map(Number)),
    faces: tiny.split("\n").filter((l) => l.startsWith("f ")).map((l) => l.split(/\s+/).slice(1).map((x) => Number(x) - 1)),
  };
  const directions = read("examples/directions.txt");
  return {
    tiny, tinyJson, directions,
    directionsJson: directions.trim().split("\n").map((l) => l.trim().split(/\s+/).map(Number)),
    patch: read("examples/patch.obj"),
    squareOff: read("tests/data/api_square.off"),
    plyBinary: fs.readFileSync(path.join(ROOT, "tests/data/ply_square_binary_le.ply")),
    malformed: read("tests/data/http_malformed.obj"),
    badIndex: read("tests/data/http_bad_index.obj"),
    zeroArea: read("tests/data/http_zero_area.obj"),
    closed: read("tests/data/http_closed.obj"),
  };
}

async function validators(docPath) {
  const v = new Validator();
  const res = await v.validate(docPath);
  none(res.valid ? [] : (res.errors ?? []).map((e) => JSON.stringify(e)),
    `@seriousme/openapi-schema-validator: valid OpenAPI ${v.version}`);
  const config = await createConfig({ extends: ["recommended"] });
  const found = await lint({ ref: docPath, config });
  const shown = found.map((p) => ({ p, key: p.ruleId + (p.ruleId === "no-unused-components" ? p.location?.[0]?.pointer : "") }));
  for (const { p, key } of shown.filter((x) => ACCEPTED_LINT[x.key]))
    note(`redocly ${p.severity} ${p.ruleId} (accepted: ${ACCEPTED_LINT[key]})`);
  none(shown.filter((x) => !ACCEPTED_LINT[x.key]).map(({ p }) =>
    `${p.severity} ${p.ruleId}: ${p.message} at ${p.location?.[0]?.pointer}`),
  `@redocly/openapi-core lint (recommended): no errors, no warnings but the ${Object.keys(ACCEPTED_LINT).length} accepted`);
}

// The generated parts cover the code's tables.
function coverage(doc, text) {
  ok(!text.includes("$generated:"), "no $generated: marker is left in the served document");
  const schemas = doc.components.schemas;
  const all = schemas.Problem.properties.code.enum;
  const perStatus = Object.keys(schemas).filter((k) => /^Problem\d{3}$/.test(k));
  const covered = new Set(perStatus.flatMap((k) => schemas[k].properties.code.enum));
  none(all.filter((c) => !covered.has(c)).map((c) => `code ${c} has no ProblemNNN schema for its status`),
    `each of the ${all.length} problem codes is in the ProblemNNN schema of its status (${perStatus.length} statuses)`);
  const used = JSON.stringify({ paths: doc.paths, responses: doc.components.responses });
  none(perStatus.filter((k) => !used.includes(`"#/components/schemas/${k}"`)).map((k) => `${k} is the body of no response`),
    "every ProblemNNN schema is the body of a documented response");
}

function checkCase(contract, c, answer) {
  const problems = contract.check(answer);
  if (answer.status !== c.status) problems.unshift(`status ${answer.status}, expected ${c.status}: ${answer.body.slice(0, 200)}`);
  if (c.code) {
    let code;
    try { code = JSON.parse(answer.body).code; } catch { code = "(no JSON)"; }
    if (code !== c.code) problems.unshift(`code ${code}, expected ${c.code}`);
  }
  if (c.ctype && mediaType(answer.headers["content-type"]) !== c.ctype) problems.unshift(`Content-Type ${answer.headers["content-type"]}`);
  if (c.body && answer.status === 200) problems.push(...c.body(JSON.parse(answer.body)).filter((x) => x !== true));
  const ctype = mediaType(answer.headers["content-type"]) || "no body type";
  none(problems, `${answer.method} ${answer.path.split("?")[0]}, ${c.what}: ${answer.status} ${ctype} as documented`);
}

// Every answer the C HTTP tests recorded, grouped by operation and status.
function recorded(contract, dir) {
  const names = fs.existsSync(dir) ? fs.readdirSync(dir).filter((n) => n.endsWith(".json")) : [];
  if (!names.length) return note(`no recorded answers in ${dir}`);
  const groups = new Map();
  for (const n of names) {
    const r = JSON.parse(fs.readFileSync(path.join(dir, n), "utf8"));
    const key = `${r.method} ${r.path.split("?")[0]} ${r.status} ${mediaType(r.headers["content-type"]) || "-"}`;
    const g = groups.get(key) ?? { n: 0, problems: [] };
    g.n++;
    for (const p of contract.check({ ...r, bodyOmitted: !!r.body_omitted })) g.problems.push(`${n}: ${p}`);
    groups.set(key, g);
  }
  for (const [key, g] of [...groups].sort())
    none(g.problems, `recorded: ${g.n} answer${g.n > 1 ? "s" : ""} of ${key} as documented`);
}

function typescriptClient(docPath, base) {
  const ts = path.join(OUT, "ts");
  fs.rmSync(ts, { recursive: true, force: true });
  fs.mkdirSync(ts, { recursive: true });
  const bin = (pkg, file) => path.join(HERE, "node_modules", pkg, file);
  const run = (args) => {
    try {
      return { out: execFileSync(process.execPath, args, { cwd: ts, encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] }) };
    } catch (e) {
      return { error: `${e.stdout ?? ""}${e.stderr ?? ""}`.trim() || e.message };
    }
  };
  // --default-non-nullable false: a request member with a default stays optional.
  const gen = run([bin("openapi-typescript", "bin/cli.js"), docPath, "--default-non-nullable", "false",
    "-o", path.join(ts, "anisoparam.d.ts")]);
  if (!ok(!gen.error, "openapi-typescript generates the client's types from the served document", [gen.error])) return;
  fs.copyFileSync(path.join(HERE, "client/parameterize.ts"), path.join(ts, "parameterize.ts"));
  fs.writeFileSync(path.join(ts, "package.json"), '{"type": "module"}\n');
  fs.writeFileSync(path.join(ts, "tsconfig.json"), JSON.stringify({
    extends: path.join(HERE, "client/tsconfig.json"), files: ["parameterize.ts"], compilerOptions: { outDir: "js" } }));
  fs.symlinkSync(path.join(HERE, "node_modules"), path.join(ts, "node_modules"));
  const tsc = run([bin("typescript", "bin/tsc"), "-p", "tsconfig.json"]);
  if (!ok(!tsc.error, "the generated client compiles with tsc --strict (and its @ts-expect-error lines fail as they must)", [tsc.error])) return;
  const res = run([path.join(ts, "js/parameterize.js"), base, path.join(ROOT, "examples/patch.obj"), path.join(ROOT, "examples/directions.txt")]);
  let out = {};
  try { out = JSON.parse(res.out ?? "{}"); } catch { /* reported below */ }
  none([res.error, typeof out.median === "number" && out.median > 0 ? null : `median ${out.median}`,
    out.rows === 16 && out.cols === 16 ? null : `grid ${out.rows}x${out.cols}`,
    out.vertices === 299 ? null : `vertices ${out.vertices}`].filter(Boolean),
  `the compiled client posts examples/patch.obj + directions.txt and reads beta_max.median = ${out.median} and grid.rows = ${out.rows}`);
}

async function main() {
  fs.mkdirSync(OUT, { recursive: true });
  const daemons = [];
  const start = async (args) => {
    const d = await startDaemon(DAEMON, args);
    daemons.push(d);
    return d.url;
  };
  try {
    const main = await start(["--workers", "2", "--max-body", "1M", "--max-vertices", "2000", "--max-grid", "64x64"]);
    const served = await request(main, "GET", "/v1/openapi.json");
    const docPath = path.join(OUT, "openapi.json");
    fs.writeFileSync(docPath, served.body);
    const doc = JSON.parse(served.body);
    await validators(docPath);
    coverage(doc, served.body);

    const contract = new Contract(doc, { strict: true });
    const f = files();
    for (const c of mainCases(f)) checkCase(contract, c, await c.send(main));
    const queue = await start(["--workers", "1", "--queue", "1"]);
    for (const c of await queueCases(queue, f)) checkCase(contract, c, c.answer);
    const slow = await start(["--workers", "1", "--job-timeout", "0.05"]);
    for (const c of await timeoutCases(slow)) checkCase(contract, c, c.answer);

    const open = new Contract(doc, { strict: false });
    const jnotes = [];
    const j = await jsonAgreement(main, open, f.tiny, f.tinyJson, f.tinyJson.faces.length, jnotes);
    for (const n of jnotes) note(n);
    none(j.problems, `the JSON request schema and the server agree on ${j.count} documents`);
    for (const where of ["query", "form"]) {
      const notes = [];
      const t = await textAgreement(main, open, f.tiny, where, notes);
      for (const n of notes) note(n);
      none(t.problems, `the ${where} parameter schemas and the server agree on ${t.count} values`);
    }
    if (RECORD) recorded(contract, RECORD);
    typescriptClient(docPath, main);
  } catch (e) {
    ok(false, "the checks ran to the end", [e.stack ?? String(e)]);
  } finally {
    for (const d of daemons) await d.stop();
  }
  process.exitCode = summary();
}

await main();
