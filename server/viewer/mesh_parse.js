// mesh_parse.js -- reads a mesh file for display: OBJ, OFF or JSON
// ({"vertices": [[x,y,z],...], "faces": [[a,b,c],...]}), recognised by
// content as the daemon does (api/obj_reader.c, off_reader.c,
// json_mesh.c). Polygons become the same fans, (0 1 2) (0 2 3) ..., so
// face i here is face i of the daemon's document. The daemon stays the
// judge of what is valid: this reader only needs the geometry, and
// throws an Error naming the line when it cannot get it.

/** @returns {{positions: Float32Array, indices: Uint32Array, nv: number, nf: number}} */
export function parseMesh(text) {
  if (text.charCodeAt(0) === 0xfeff) text = text.slice(1);
  const head = text.trimStart();
  if (head.startsWith('{')) return parseJson(head);
  if (/^[A-Z]*OFF\b/.test(head)) return parseOff(text);
  return parseObj(text);
}

/** One x y z line per face, or a JSON array [[x,y,z], ...] (as the daemon
 * takes them); returns a Float32Array of 3 per face. */
export function parseDirections(text) {
  const out = [];
  if (text.trimStart().startsWith('[')) {
    for (const v of JSON.parse(text)) out.push(+v[0], +v[1], +v[2]);
    return Float32Array.from(out);
  }
  const lines = text.split(/\r\n|\r|\n/);
  for (let i = 0; i < lines.length; i++) {
    const line = stripComment(lines[i]).trim();
    if (!line) continue;
    const f = line.split(/[\s,]+/);
    if (f.length < 3) throw new Error(`directions line ${i + 1}: needs x y z`);
    for (let k = 0; k < 3; k++) out.push(Number(f[k]));
  }
  return Float32Array.from(out);
}

/** Vertices and fan triangles in typed arrays that grow by doubling. */
class Builder {
  constructor() { this.xyz = new Float32Array(3 << 12); this.tri = new Uint32Array(3 << 13); this.nv = 0; this.nt = 0; }
  vertex(x, y, z) {
    if (3 * this.nv + 3 > this.xyz.length) this.xyz = grow(this.xyz);
    this.xyz[3 * this.nv] = x;
    this.xyz[3 * this.nv + 1] = y;
    this.xyz[3 * this.nv + 2] = z;
    this.nv++;
  }
  polygon(ids, n = ids.length) {
    for (let k = 1; k + 1 < n; k++) {
      if (3 * this.nt + 3 > this.tri.length) this.tri = grow(this.tri);
      const a = ids[0], b = ids[k], c = ids[k + 1];
      if (!(a >= 0 && a < this.nv && b >= 0 && b < this.nv && c >= 0 && c < this.nv))
        throw new Error(`face ${this.nt}: a vertex id is out of range`);
      this.tri[3 * this.nt] = a;
      this.tri[3 * this.nt + 1] = b;
      this.tri[3 * this.nt + 2] = c;
      this.nt++;
    }
  }
  finish() {
    if (this.nv === 0 || this.nt === 0) throw new Error('no faces');
    return { positions: this.xyz.slice(0, 3 * this.nv), indices: this.tri.slice(0, 3 * this.nt), nv: this.nv, nf: this.nt };
  }
}

function grow(a) {
  const b = new a.constructor(2 * a.length);
  b.set(a);
  return b;
}

function stripComment(line) {
  const h = line.indexOf('#');
  return h < 0 ? line : line.slice(0, h);
}

/** A scanner over the text by character codes: no line array, no regex. */
class Scanner {
  constructor(text) { this.t = text; this.i = 0; this.line = 1; }
  blank(c) { return c === 32 || c === 9 || c === 11 || c === 12; }
  eol(c) { return c === 10 || c === 13 || Number.isNaN(c); }
  /** The next token on this line, or null at its end (or a comment). */
  token() {
    const t = this.t;
    let i = this.i;
    while (this.blank(t.charCodeAt(i))) i++;
    const s = i;
    for (let c = t.charCodeAt(i); !this.blank(c) && !this.eol(c) && c !== 35; c = t.charCodeAt(++i));
    this.i = i;
    return i > s ? t.slice(s, i) : null;
  }
  /** The next number on this line (decimal, with an exponent or not), NaN
   * if the token is not one; other spellings (inf, nan, hex) go to Number. */
  number() {
    const t = this.t;
    let i = this.i;
    while (this.blank(t.charCodeAt(i))) i++;
    const s = i;
    let c = t.charCodeAt(i), neg = false, m = 0, digits = 0, scale = 0;
    if (c === 45 || c === 43) { neg = c === 45; c = t.charCodeAt(++i); }
    for (; c >= 48 && c <= 57; c = t.charCodeAt(++i), digits++) m = m * 10 + (c - 48);
    if (c === 46) for (c = t.charCodeAt(++i); c >= 48 && c <= 57; c = t.charCodeAt(++i), digits++, scale--) m = m * 10 + (c - 48);
    if ((c === 101 || c === 69) && digits) {
      let e = 0, eneg = false;
      c = t.charCodeAt(++i);
      if (c === 45 || c === 43) { eneg = c === 45; c = t.charCodeAt(++i); }
      for (; c >= 48 && c <= 57; c = t.charCodeAt(++i)) e = e * 10 + (c - 48);
      scale += eneg ? -e : e;
    }
    if (!digits || !(this.blank(c) || this.eol(c) || c === 35) || digits > 15) {
      this.i = s;
      const tok = this.token();
      return tok === null ? NaN : Number(tok);
    }
    this.i = i;
    const x = scale < 0 ? m / 10 ** -scale : m * 10 ** scale;
    return neg ? -x : x;
  }

  /** Skips the rest of the line and its end; false at the end of the text. */
  nextLine() {
    const t = this.t;
    let i = this.i;
    while (i < t.length && t.charCodeAt(i) !== 10 && t.charCodeAt(i) !== 13) i++;
    if (t.charCodeAt(i) === 13 && t.charCodeAt(i + 1) === 10) i++;
    this.i = i + 1;
    this.line++;
    return this.i < t.length;
  }
}

function parseObj(text) {
  const b = new Builder();
  const sc = new Scanner(text);
  const ids = [];
  if (!text.length) return b.finish();
  do {
    const c0 = text.charCodeAt(sc.i), c1 = text.charCodeAt(sc.i + 1);
    if (c0 === 118 /* v */ && sc.blank(c1)) {
      sc.i++;
      const x = sc.number(), y = sc.number(), z = sc.number();
      if (!Number.isFinite(x + y + z)) throw new Error(`line ${sc.line}: a vertex needs 3 numbers`);
      b.vertex(x, y, z);
    } else if (c0 === 102 /* f */ && sc.blank(c1)) {
      sc.i++;
      let n = 0;
      for (let tok = sc.token(); tok !== null; tok = sc.token()) {
        const a = parseInt(tok, 10); // "a", "a/t", "a//n", "a/t/n": a
        if (!Number.isInteger(a) || a === 0) throw new Error(`line ${sc.line}: bad face corner '${tok}'`);
        ids[n++] = a > 0 ? a - 1 : b.nv + a;
      }
      if (n < 3) throw new Error(`line ${sc.line}: a face needs 3 corners`);
      b.polygon(ids, n);
    }
  } while (sc.nextLine());
  return b.finish();
}

function parseOff(text) {
  const lines = text.split(/\r\n|\r|\n/);
  let i = 0;
  const next = () => {
    for (; i < lines.length; i++) {
      const t = stripComment(lines[i]).trim();
      if (t) { i++; return t.split(/\s+/); }
    }
    throw new Error('OFF: the file ends early');
  };
  let f = next();
  f.shift(); // the OFF keyword; the counts may follow on the same line
  if (f.length < 2) f = next();
  const nv = parseInt(f[0], 10), nf = parseInt(f[1], 10);
  if (!(nv >= 0 && nf >= 0)) throw new Error('OFF: bad counts');
  const b = new Builder();
  for (let v = 0; v < nv; v++) {
    const g = next();
    b.vertex(+g[0], +g[1], +g[2]);
  }
  for (let k = 0; k < nf; k++) {
    const g = next();
    const n = parseInt(g[0], 10);
    if (!(n >= 3) || g.length < n + 1) throw new Error(`OFF line ${i}: bad face`);
    b.polygon(g.slice(1, n + 1).map((s) => parseInt(s, 10)));
  }
  return b.finish();
}

function parseJson(text) {
  let doc = JSON.parse(text);
  if (doc && doc.mesh && typeof doc.mesh === 'object') doc = doc.mesh; // a request document
  if (!doc || !Array.isArray(doc.vertices) || !Array.isArray(doc.faces)) throw new Error('JSON: needs "vertices" and "faces"');
  const b = new Builder();
  for (const v of doc.vertices) b.vertex(+v[0], +v[1], +v[2]);
  for (const face of doc.faces) b.polygon(face);
  return b.finish();
}
