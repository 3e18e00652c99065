// contract.mjs -- the OpenAPI document as a checker of real answers: for a
// (method, path, status, headers, body) it finds the response object the
// document declares, checks the declared headers and the Content-Type, and
// validates the body against the media type's schema with ajv (JSON Schema
// 2020-12, the dialect of OpenAPI 3.1).
//
// Strict mode (what the response checks use): every object schema that lists
// its properties and says nothing of others gets unevaluatedProperties:
// false, so a member the service sends but the document does not describe
// fails. The document itself stays open to additions, as clients expect.
import Ajv2020 from "ajv/dist/2020.js";
import addFormats from "ajv-formats";

const DOC_ID = "urn:anisoparam:openapi";
const COMPONENT_SCHEMA = "#/components/schemas/";

// Answers to a path or method the document does not list, by status: they
// are described once under components.responses (OpenAPI has no place for
// "any other path").
const UNLISTED = {
  400: "BadRequest",
  404: "NotFound",
  405: "MethodNotAllowed",
  414: "UriTooLong",
  431: "HeaderFieldsTooLarge",
  505: "HttpVersionNotSupported",
};

const clone = (x) => JSON.parse(JSON.stringify(x));

function mapSchemas(node, fn) {
  if (Array.isArray(node)) return node.map((x) => mapSchemas(x, fn));
  if (node === null || typeof node !== "object") return node;
  const out = {};
  for (const [k, v] of Object.entries(node)) out[k] = mapSchemas(v, fn);
  return fn(out);
}

function rewriteRefs(schema) {
  return mapSchemas(schema, (s) => {
    if (typeof s.$ref === "string" && s.$ref.startsWith(COMPONENT_SCHEMA))
      s.$ref = `${DOC_ID}#/$defs/${s.$ref.slice(COMPONENT_SCHEMA.length)}`;
    return s;
  });
}

function closeObjects(schema) {
  return mapSchemas(schema, (s) => {
    const open = !("additionalProperties" in s) && !("unevaluatedProperties" in s);
    if (s.properties && typeof s.properties === "object" && open) s.unevaluatedProperties = false;
    return s;
  });
}

export const mediaType = (value) => (value || "").split(";")[0].trim().toLowerCase();
const isJson = (mt) => mt === "application/json" || mt.endsWith("+json");

export class Contract {
  constructor(doc, { strict = true } = {}) {
    this.doc = doc;
    this.ajv = new Ajv2020({
      strict: true,
      strictRequired: false, // oneOf: [{required: [mesh]}, {required: [obj]}] names members of the parent
      allErrors: true,
      allowUnionTypes: true, // "type": ["number", "null"]
    });
    addFormats(this.ajv);
    let defs = rewriteRefs(clone(doc.components?.schemas ?? {}));
    if (strict) defs = closeObjects(defs);
    this.strict = strict;
    this.ajv.addSchema({ $id: DOC_ID, $defs: defs });
    this.cache = new Map();
  }

  // A validate function for a schema of the document (refs resolved).
  validator(schema) {
    const key = JSON.stringify(schema);
    if (!this.cache.has(key)) {
      let s = rewriteRefs(clone(schema));
      if (this.strict) s = closeObjects(s);
      this.cache.set(key, this.ajv.compile(s));
    }
    return this.cache.get(key);
  }

  // The errors of value against schema, as short strings ([] when valid).
  errors(schema, value) {
    const v = this.validator(schema);
    if (v(value)) return [];
    return v.errors.slice(0, 5).map((e) => `${e.instancePath || "/"} ${e.message}` +
      (e.params?.unevaluatedProperty ? ` (${e.params.unevaluatedProperty})` : "") +
      (e.params?.allowedValues ? ` ${JSON.stringify(e.params.allowedValues)}` : ""));
  }

  resolve(obj) {
    for (let n = 0; obj && obj.$ref && n < 8; n++) {
      const parts = obj.$ref.replace(/^#\//, "").split("/");
      obj = parts.reduce((o, p) => o?.[p.replace(/~1/g, "/").replace(/~0/g, "~")], this.doc);
    }
    return obj;
  }

  // The path item a request path falls under: the path itself, or a
  // templated one ("/static/{asset}", whose parameter may span segments, as
  // routes.h documents a tree of files), with its parameters' values.
  findPath(pathname) {
    if (this.doc.paths[pathname]) return { key: pathname, values: {} };
    for (const key of Object.keys(this.doc.paths)) {
      const names = [];
      const re = key.replace(/[.*+?^$()|[\]\\]/g, "\\$&").replace(/\{([^}]+)\}/g, (_, n) => {
        names.push(n);
        return "(.+)";
      });
      const m = names.length ? new RegExp(`^${re}$`).exec(pathname) : null;
      if (m) return { key, values: Object.fromEntries(names.map((n, i) => [n, decodeURIComponent(m[i + 1])])) };
    }
    return { key: pathname, values: {} };
  }

  // The response object for an answer, or {error}. `where` names it.
  findResponse(method, path, status) {
    const { key, values } = this.findPath(path.split("?")[0]);
    const pathname = key;
    const item = this.doc.paths[pathname];
    const op = item?.[method.toLowerCase()];
    if (op && status < 400) {
      // a path parameter of a success is one the document admits
      for (const p of (op.parameters ?? []).map((x) => this.resolve(x)).filter((x) => x.in === "path")) {
        const errs = this.errors(p.schema ?? {}, values[p.name]);
        if (errs.length) return { error: `path parameter ${p.name} = ${values[p.name]}: ${errs.join("; ")}` };
      }
    }
    if (op) {
      const r = op.responses[String(status)] ?? op.responses[`${String(status)[0]}XX`];
      if (!r) return { error: `status ${status} is not documented for ${method} ${pathname}` };
      return { where: `${method} ${pathname} ${status}`, response: this.resolve(r), op, pathname };
    }
    const expected = item ? [400, 405, 414, 431, 505] : [400, 404, 414, 431, 505];
    if (!expected.includes(status))
      return { error: `${method} ${pathname} is not in the document: expected ${expected.join("/")}, got ${status}` };
    const name = UNLISTED[status];
    return { where: `components.responses.${name}`, response: this.resolve(this.doc.components.responses[name]) };
  }

  checkHeaders(response, headers) {
    const errs = [];
    for (const [name, h0] of Object.entries(response.headers ?? {})) {
      const h = this.resolve(h0);
      const value = headers[name.toLowerCase()];
      if (value === undefined) {
        if (h.required) errs.push(`required header ${name} is missing`);
        continue;
      }
      const typed = h.schema?.type === "integer" || h.schema?.type === "number"
        ? (/^-?[0-9]+(\.[0-9]+)?$/.test(value) ? Number(value) : value) : value;
      for (const e of this.errors(h.schema ?? {}, typed)) errs.push(`header ${name}: ${e}`);
    }
    return errs;
  }

  // The media type object of the answer's Content-Type, or {error}. For
  // HEAD, the content is the one GET declares for the same status.
  findContent(found, method, status, ctype) {
    let content = found.response.content;
    if (method === "HEAD" && found.op) {
      const get = this.doc.paths[found.pathname]?.get;
      content = this.resolve(get?.responses?.[String(status)])?.content;
    }
    const mt = mediaType(ctype);
    if (!content) {
      if (ctype) return { error: `Content-Type ${ctype}, but the document declares no body` };
      return {};
    }
    const media = content[mt];
    if (!media) return { error: `Content-Type '${ctype ?? ""}' is not one of ${Object.keys(content).join(", ")}` };
    return { media, mt };
  }

  // Every way the answer disagrees with the document ([] when it agrees).
  check({ method, path, status, headers = {}, body, bodyOmitted = false }) {
    const found = this.findResponse(method, path, status);
    if (found.error) return [found.error];
    const errs = this.checkHeaders(found.response, headers);
    const c = this.findContent(found, method, status, headers["content-type"]);
    if (c.error) return [...errs, c.error];
    if (!c.media || method === "HEAD" || bodyOmitted) return errs;
    let value = body;
    if (isJson(c.mt)) {
      try {
        value = JSON.parse(body);
      } catch (e) {
        return [...errs, `the ${c.mt} body does not parse: ${e.message}`];
      }
    }
    for (const e of this.errors(c.media.schema ?? {}, value)) errs.push(`${found.where}: ${e}`);
    return errs;
  }
}
