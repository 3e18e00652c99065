// beta_slider.js -- β on a log-scale range input, drawn over the
// histogram of κ·β_max of the last answer. The clamped scheme uses
// β_eff = min(β, κ β_max) per vertex [G §3.2], [N]: a vertex is clamped
// when β > κ β_max, so with the bins scaled by κ, every bar left of the
// thumb is clamped vertices (drawn orange), every bar right of it is not.
// Position 0 is β = 0 (Floater's weights); positions 1..STEPS+1 are
// 10^LOG_LO .. 10^LOG_HI, DECADE_STEPS per decade. The number box beside
// it takes any β >= 0 exactly.

const LOG_LO = -2;
const LOG_HI = 5;
const DECADE_STEPS = 20;
const STEPS = (LOG_HI - LOG_LO) * DECADE_STEPS;
const THUMB = 14; // px: the thumb's width in viewer.css; its centre travels THUMB/2 .. width-THUMB/2
const BARS_TOP = 2, BARS_BOTTOM = 36, TICKS_Y = 50, LABELS_Y = 62;

export function formatBeta(b) {
  return b === 0 ? '0' : String(Number(b.toPrecision(3)));
}

function posToBeta(pos) {
  return pos <= 0 ? 0 : 10 ** (LOG_LO + (pos - 1) / DECADE_STEPS);
}

/** The fractional position of β (clamped to the range's ends). */
function betaToPos(b) {
  if (!(b > 0)) return 0;
  const p = 1 + (Math.log10(b) - LOG_LO) * DECADE_STEPS;
  return Math.min(Math.max(p, 1), STEPS + 1);
}

export class BetaSlider {
  constructor({ range, number, canvas, note, onChange }) {
    Object.assign(this, { range, number, canvas, note, onChange });
    this.beta = 0;
    this.kappa = 0.9;
    this.betaMax = null;
    this.betaEff = null;
    this.clamps = true;
    range.min = '0';
    range.max = String(STEPS + 1);
    range.step = '1';
    range.addEventListener('input', () => {
      this.beta = Number(formatBeta(posToBeta(Number(range.value))));
      this.number.value = formatBeta(this.beta);
      this.refresh();
      this.onChange(this.beta);
    });
    number.addEventListener('change', () => {
      const b = Number(number.value);
      if (!(b >= 0) || !Number.isFinite(b)) return;
      this.set(b);
      this.onChange(this.beta);
    });
    new ResizeObserver(() => this.draw()).observe(canvas);
    this.set(0);
  }

  set(beta) {
    this.beta = beta;
    this.number.value = formatBeta(beta);
    this.range.value = String(Math.round(betaToPos(beta)));
    this.refresh();
  }

  /** Only the clamped scheme clamps; the others use β as it is. */
  setScheme(name) {
    this.clamps = name === 'clamped';
    this.refresh();
  }

  setKappa(k) {
    if (k > 0 && k <= 1) this.kappa = k;
    this.refresh();
  }

  /** betaMax, betaEff: the document's members (either may be missing). */
  setAnswer(betaMax, betaEff) {
    this.betaMax = betaMax && Array.isArray(betaMax.histogram) ? betaMax : null;
    this.betaEff = betaEff ?? null;
    this.refresh();
  }

  refresh() {
    this.range.setAttribute('aria-valuetext', `β = ${formatBeta(this.beta)}`);
    this.note.textContent = this.describe();
    this.draw();
  }

  describe() {
    const m = this.betaMax;
    if (!m) return 'The κ·β_max histogram appears after an answer with a direction field.';
    const k = this.kappa;
    if (!this.clamps)
      return `This scheme uses β as it is (β_eff = β); the bars show κ·β_max, where clamped would clamp (from β = ${formatBeta(k * m.min)}).`;
    const total = m.count + (m.unbounded ?? 0);
    let s = `Clamping starts at β = κ · min β_max = ${formatBeta(k * m.min)}; orange bars clamp at this β.`;
    if (this.betaEff && this.betaEff.clamped !== undefined) s += ` Last answer: ${this.betaEff.clamped} of ${total} interior vertices clamped`;
    if (m.unbounded) s += `, ${m.unbounded} never clamp (β_max unbounded)`;
    return `${s}.`;
  }

  xOfPos(pos, w) {
    return THUMB / 2 + (pos / (STEPS + 1)) * (w - THUMB);
  }

  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (!w || !h) return;
    c.width = Math.round(w * dpr);
    c.height = Math.round(h * dpr);
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    this.drawBars(g, w);
    this.drawTicks(g, w);
  }

  drawBars(g, w) {
    const m = this.betaMax;
    if (!m) return;
    const k = this.kappa;
    const xb = (b) => this.xOfPos(betaToPos(b), w);
    const maxCount = Math.max(1, ...m.histogram.map((b) => b.count));
    const xBeta = xb(this.beta);
    let lower = m.min;
    for (const bin of m.histogram) {
      const x0 = xb(k * lower), x1 = Math.max(xb(k * bin.upper), x0 + 2);
      const hgt = bin.count ? Math.max(1, (BARS_BOTTOM - BARS_TOP) * (bin.count / maxCount)) : 0;
      const y = BARS_BOTTOM - hgt;
      const split = this.clamps ? Math.min(Math.max(xBeta, x0), x1) : x0;
      g.fillStyle = '#e07b39'; // clamped
      g.fillRect(x0, y, split - x0, hgt);
      g.fillStyle = '#8fa9d6';
      g.fillRect(split, y, x1 - split, hgt);
      lower = bin.upper;
    }
    g.fillStyle = '#1d2430';
    g.fillRect(xb(k * m.min) - 0.5, BARS_TOP, 1, BARS_BOTTOM - BARS_TOP);
  }

  drawTicks(g, w) {
    g.fillStyle = '#5b6575';
    g.strokeStyle = '#8d97a8';
    g.font = '10px system-ui, sans-serif';
    g.textAlign = 'center';
    const label = (d) => (d < 0 ? String(10 ** d) : d < 3 ? String(10 ** d) : `${10 ** (d - 3)}k`);
    g.beginPath();
    for (let d = LOG_LO; d <= LOG_HI; d++) {
      const x = this.xOfPos(1 + (d - LOG_LO) * DECADE_STEPS, w);
      g.moveTo(x + 0.5, TICKS_Y);
      g.lineTo(x + 0.5, TICKS_Y + 3);
      g.fillText(label(d), Math.min(Math.max(x, 11), w - 13), LABELS_Y);
    }
    g.stroke();
  }
}
