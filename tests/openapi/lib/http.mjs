// http.mjs -- requests as the checks need them, each answer as
// {method, path, status, headers (lower-case names), body (text)}: fetch for
// what a client sends, a raw socket for what fetch will not (no
// Content-Length, a lying one, oversized request lines and headers).
import net from "node:net";

export async function request(base, method, path, { headers = {}, body } = {}) {
  const res = await fetch(base + path, { method, headers, body });
  const text = await res.text();
  return {
    method,
    path,
    status: res.status,
    headers: Object.fromEntries([...res.headers].map(([k, v]) => [k.toLowerCase(), v])),
    body: text,
  };
}

// Sends the bytes of a whole request and reads the answer until the server
// closes or `ms` pass; parses it like request() does.
export function raw(base, method, path, bytes, ms = 5000) {
  const url = new URL(base);
  return new Promise((resolve, reject) => {
    const chunks = [];
    const sock = net.connect(Number(url.port), url.hostname, () => sock.end(bytes));
    sock.setTimeout(ms, () => sock.destroy());
    sock.on("data", (d) => chunks.push(d));
    sock.on("error", () => {}); // a reset after the answer: keep what came
    sock.on("close", () => {
      const text = Buffer.concat(chunks).toString("utf8");
      const split = text.indexOf("\r\n\r\n");
      const head = (split < 0 ? text : text.slice(0, split)).split("\r\n");
      const m = /^HTTP\/1\.[01] (\d{3})/.exec(head[0] ?? "");
      if (!m) return reject(new Error(`no HTTP answer to ${method} ${path}: ${text.slice(0, 200)}`));
      const headers = {};
      for (const line of head.slice(1)) {
        const i = line.indexOf(":");
        if (i > 0) headers[line.slice(0, i).trim().toLowerCase()] = line.slice(i + 1).trim();
      }
      resolve({ method, path, status: Number(m[1]), headers, body: split < 0 ? "" : text.slice(split + 4) });
    });
  });
}

// A multipart/form-data body from {name: string | {data, filename}}.
export function form(fields) {
  const f = new FormData();
  for (const [name, v] of Object.entries(fields)) {
    if (typeof v === "string") f.append(name, v);
    else f.append(name, new Blob([v.data]), v.filename);
  }
  return f;
}

// An n x n vertex height-field grid as OBJ text (2 (n-1)^2 triangles):
// the slow job of the queue and timeout checks.
export function gridObj(n) {
  const lines = [];
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const x = i / (n - 1), y = j / (n - 1);
      lines.push(`v ${x.toFixed(6)} ${y.toFixed(6)} ${(0.05 * Math.sin(6 * x) * Math.cos(5 * y)).toFixed(6)}`);
    }
  for (let j = 0; j < n - 1; j++)
    for (let i = 0; i < n - 1; i++) {
      const a = j * n + i + 1, b = a + 1, c = a + n, d = c + 1;
      lines.push(`f ${a} ${b} ${d}`, `f ${a} ${d} ${c}`);
    }
  return lines.join("\n") + "\n";
}
