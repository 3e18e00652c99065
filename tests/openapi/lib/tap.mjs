// tap.mjs -- the test scripts' lines: 'ok N - what' / 'not ok N - what'
// with the reasons indented below, and the 'N passed, M failed' summary
// tests/run.sh adds up.
let n = 0;
let failed = 0;

export function ok(pass, what, reasons = []) {
  n++;
  if (!pass) failed++;
  console.log(`${pass ? "ok" : "not ok"} ${n} - ${what}`);
  if (!pass) for (const r of reasons.slice(0, 12)) console.log(`#   ${r}`);
  if (!pass && reasons.length > 12) console.log(`#   ... and ${reasons.length - 12} more`);
  return pass;
}

// ok() for a list of problems: passes when it is empty.
export const none = (problems, what) => ok(problems.length === 0, what, problems);

export function note(text) {
  console.log(`# ${text}`);
}

export function summary() {
  console.log(`${n - failed} passed, ${failed} failed`);
  return failed === 0 ? 0 : 1;
}
