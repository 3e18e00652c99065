// daemon.mjs -- the real anisoparamd on an ephemeral loopback port, as the
// C HTTP tests start it: --bind 127.0.0.1 --port 0, its "listening on URL"
// line read from stderr, stopped with SIGTERM.
import { spawn } from "node:child_process";

export function startDaemon(bin, args = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(bin, ["--bind", "127.0.0.1", "--port", "0", ...args], {
      stdio: ["ignore", "ignore", "pipe"],
    });
    let log = "";
    let started = false;
    const timer = setTimeout(() => {
      child.kill("SIGKILL");
      reject(new Error(`${bin} reported no port in 10 s:\n${log}`));
    }, 10000);
    child.on("error", (e) => {
      clearTimeout(timer);
      reject(e);
    });
    child.stderr.on("data", (d) => {
      log += d;
      const m = /listening on (http:\/\/[^\s]+)/.exec(log);
      if (m && !started) {
        started = true;
        clearTimeout(timer);
        resolve({
          url: m[1],
          stop() {
            return new Promise((done) => {
              if (child.exitCode !== null) return done(child.exitCode);
              child.on("exit", (code) => done(code));
              child.kill("SIGTERM");
              setTimeout(() => child.kill("SIGKILL"), 10000).unref();
            });
          },
        });
      }
    });
  });
}
