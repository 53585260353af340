// The transfer-function editor: the volume's histogram (log scale) as a background, the
// opacity curve through the control points, the colours as a strip at the bottom.
// Drag a point to move it (x between its neighbours, alpha in [0, 1]); a click on empty
// space adds a point there; right-click or Delete/Backspace removes one (at least 2 stay).

export const MIN_POINTS = 2;
export const MAX_POINTS = 256;

const PAD = 8;           // CSS pixels around the plot
const STRIP = 10;        // height of the colour strip, CSS pixels
const HIT_RADIUS = 8;    // CSS pixels
const POINT_RADIUS = 5;

export function clamp(v, lo, hi) {
  return Math.min(hi, Math.max(lo, v));
}

export function copyPoints(points) {
  return points.map((p) => ({ x: p.x, rgb: [p.rgb[0], p.rgb[1], p.rgb[2]], alpha: p.alpha }));
}

// Piecewise-linear evaluation at s (end values hold outside): [r, g, b, alpha].
export function evaluate(points, s) {
  const n = points.length;
  if (s <= points[0].x) {
    return [...points[0].rgb, points[0].alpha];
  }
  if (s >= points[n - 1].x) {
    return [...points[n - 1].rgb, points[n - 1].alpha];
  }
  let i = 1;
  while (i < n - 1 && points[i].x < s) {
    i++;
  }
  const a = points[i - 1];
  const b = points[i];
  const t = b.x > a.x ? (s - a.x) / (b.x - a.x) : 1;
  const mix = (u, v) => u + (v - u) * t;
  return [mix(a.rgb[0], b.rgb[0]), mix(a.rgb[1], b.rgb[1]), mix(a.rgb[2], b.rgb[2]),
    mix(a.alpha, b.alpha)];
}

export function rgbToHex(rgb) {
  const byte = (v) => Math.round(clamp(v, 0, 1) * 255).toString(16).padStart(2, '0');
  return '#' + byte(rgb[0]) + byte(rgb[1]) + byte(rgb[2]);
}

export function hexToRgb(hex) {
  const v = parseInt(hex.slice(1), 16);
  return [((v >> 16) & 255) / 255, ((v >> 8) & 255) / 255, (v & 255) / 255];
}

export class TfEditor {
  // onChange(points, editing): the points changed (editing: a drag is in progress).
  // onSelect(index): the selected point changed (-1: none).
  constructor(canvas, { onChange, onSelect }) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.onChange = onChange;
    this.onSelect = onSelect;
    this.points = [
      { x: 0, rgb: [0, 0, 0], alpha: 0 },
      { x: 1, rgb: [1, 1, 1], alpha: 1 },
    ];
    this.histogram = null;
    this.selected = -1;
    this.dragging = -1;
    this.dragPointer = null;
    this.bindEvents();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  setHistogram(counts) {
    this.histogram = Array.isArray(counts) && counts.length > 0 ? counts.slice() : null;
    this.draw();
  }

  setPoints(points) {
    this.points = copyPoints(points);
    this.select(Math.min(this.selected, this.points.length - 1));
    this.draw();
  }

  getPoints() {
    return copyPoints(this.points);
  }

  selectedPoint() {
    return this.selected >= 0 ? this.points[this.selected] : null;
  }

  // Sets the colour of the selected point (from the colour input).
  setSelectedColour(rgb, editing) {
    const p = this.selectedPoint();
    if (!p) {
      return;
    }
    p.rgb = rgb.slice(0, 3);
    this.draw();
    this.onChange(this.getPoints(), editing);
  }

  // Page (CSS pixel) coordinates of point i, e.g. for a test to drag it.
  pointPosition(i) {
    const p = this.points[i];
    if (!p) {
      return null;
    }
    const r = this.canvas.getBoundingClientRect();
    return { x: r.left + this.toX(p.x), y: r.top + this.toY(p.alpha) };
  }

  // ---- geometry (CSS pixels within the canvas) ----

  cssSize() {
    return { w: this.canvas.clientWidth, h: this.canvas.clientHeight };
  }

  plotHeight() {
    return Math.max(1, this.cssSize().h - 2 * PAD - STRIP);
  }

  toX(x) {
    return PAD + x * Math.max(1, this.cssSize().w - 2 * PAD);
  }

  toY(alpha) {
    return PAD + (1 - alpha) * this.plotHeight();
  }

  fromX(px) {
    return clamp((px - PAD) / Math.max(1, this.cssSize().w - 2 * PAD), 0, 1);
  }

  fromY(py) {
    return clamp(1 - (py - PAD) / this.plotHeight(), 0, 1);
  }

  eventPos(e) {
    const r = this.canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }

  hitTest(pos) {
    let best = -1;
    let bestDist = HIT_RADIUS;
    this.points.forEach((p, i) => {
      const d = Math.hypot(this.toX(p.x) - pos.x, this.toY(p.alpha) - pos.y);
      if (d <= bestDist) {
        best = i;
        bestDist = d;
      }
    });
    return best;
  }

  // ---- editing ----

  select(i) {
    this.selected = i;
    this.onSelect(i);
    this.draw();
  }

  addPoint(x, alpha) {
    if (this.points.length >= MAX_POINTS) {
      return -1;
    }
    const c = evaluate(this.points, x);
    let i = 0;
    while (i < this.points.length && this.points[i].x <= x) {
      i++;
    }
    this.points.splice(i, 0, { x, rgb: c.slice(0, 3), alpha });
    return i;
  }

  removePoint(i) {
    if (i < 0 || i >= this.points.length || this.points.length <= MIN_POINTS) {
      return false;
    }
    this.points.splice(i, 1);
    if (this.selected === i) {
      this.select(-1);
    } else {
      this.select(this.selected > i ? this.selected - 1 : this.selected);
    }
    this.onChange(this.getPoints(), false);
    return true;
  }

  // Moves point i to (x, alpha), x kept between its neighbours so the points stay sorted.
  movePoint(i, x, alpha) {
    const lo = i > 0 ? this.points[i - 1].x : 0;
    const hi = i < this.points.length - 1 ? this.points[i + 1].x : 1;
    this.points[i].x = clamp(x, lo, hi);
    this.points[i].alpha = clamp(alpha, 0, 1);
  }

  bindEvents() {
    const c = this.canvas;
    c.addEventListener('pointerdown', (e) => this.onPointerDown(e));
    c.addEventListener('pointermove', (e) => this.onPointerMove(e));
    c.addEventListener('pointerup', (e) => this.onPointerUp(e));
    c.addEventListener('pointercancel', (e) => this.onPointerUp(e));
    c.addEventListener('contextmenu', (e) => this.onContextMenu(e));
    c.addEventListener('keydown', (e) => this.onKeyDown(e));
  }

  onPointerDown(e) {
    if (e.button !== 0) {
      return;
    }
    e.preventDefault();
    this.canvas.focus();
    const pos = this.eventPos(e);
    let i = this.hitTest(pos);
    if (i < 0) {
      i = this.addPoint(this.fromX(pos.x), this.fromY(pos.y));
      if (i < 0) {
        return;
      }
      this.onChange(this.getPoints(), true);
    }
    this.select(i);
    this.dragging = i;
    this.dragPointer = e.pointerId;
    this.canvas.setPointerCapture(e.pointerId);
  }

  onPointerMove(e) {
    if (this.dragging < 0 || e.pointerId !== this.dragPointer) {
      return;
    }
    const pos = this.eventPos(e);
    this.movePoint(this.dragging, this.fromX(pos.x), this.fromY(pos.y));
    this.draw();
    this.onSelect(this.dragging);
    this.onChange(this.getPoints(), true);
  }

  onPointerUp(e) {
    if (this.dragging < 0 || e.pointerId !== this.dragPointer) {
      return;
    }
    this.dragging = -1;
    this.dragPointer = null;
    if (this.canvas.hasPointerCapture(e.pointerId)) {
      this.canvas.releasePointerCapture(e.pointerId);
    }
    this.onChange(this.getPoints(), false);
  }

  onContextMenu(e) {
    e.preventDefault();
    const i = this.hitTest(this.eventPos(e));
    if (i >= 0) {
      this.removePoint(i);
    }
  }

  onKeyDown(e) {
    if ((e.key === 'Delete' || e.key === 'Backspace') && this.selected >= 0) {
      e.preventDefault();
      this.removePoint(this.selected);
    }
  }

  // ---- drawing ----

  resize() {
    const dpr = window.devicePixelRatio || 1;
    const { w, h } = this.cssSize();
    this.canvas.width = Math.max(1, Math.round(w * dpr));
    this.canvas.height = Math.max(1, Math.round(h * dpr));
    this.draw();
  }

  draw() {
    const ctx = this.ctx;
    const dpr = this.canvas.width / Math.max(1, this.cssSize().w);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    this.drawHistogram();
    this.drawColourStrip();
    this.drawCurve();
    this.drawPoints();
  }

  drawHistogram() {
    const h = this.histogram;
    if (!h) {
      return;
    }
    const ctx = this.ctx;
    const top = Math.log1p(Math.max(...h));
    if (!(top > 0)) {
      return;
    }
    const width = this.toX(1) - this.toX(0);
    const bin = width / h.length;
    const bottom = this.toY(0);
    ctx.beginPath();
    ctx.moveTo(this.toX(0), bottom);
    h.forEach((count, i) => {
      const y = bottom - (Math.log1p(Math.max(0, count)) / top) * this.plotHeight();
      ctx.lineTo(this.toX(0) + i * bin, y);
      ctx.lineTo(this.toX(0) + (i + 1) * bin, y);
    });
    ctx.lineTo(this.toX(1), bottom);
    ctx.closePath();
    ctx.fillStyle = '#3a3a3a';
    ctx.fill();
  }

  drawColourStrip() {
    const ctx = this.ctx;
    const x0 = this.toX(0);
    const x1 = this.toX(1);
    const grad = ctx.createLinearGradient(x0, 0, x1, 0);
    this.points.forEach((p) => grad.addColorStop(clamp(p.x, 0, 1), rgbToHex(p.rgb)));
    ctx.fillStyle = grad;
    ctx.fillRect(x0, this.toY(0) + 2, x1 - x0, STRIP - 2);
  }

  drawCurve() {
    const ctx = this.ctx;
    const pts = this.points;
    ctx.beginPath();
    ctx.moveTo(this.toX(0), this.toY(pts[0].alpha));
    pts.forEach((p) => ctx.lineTo(this.toX(p.x), this.toY(p.alpha)));
    ctx.lineTo(this.toX(1), this.toY(pts[pts.length - 1].alpha));
    ctx.strokeStyle = '#e0e0e0';
    ctx.lineWidth = 1.5;
    ctx.stroke();
  }

  drawPoints() {
    const ctx = this.ctx;
    this.points.forEach((p, i) => {
      ctx.beginPath();
      ctx.arc(this.toX(p.x), this.toY(p.alpha), POINT_RADIUS, 0, 2 * Math.PI);
      ctx.fillStyle = rgbToHex(p.rgb);
      ctx.fill();
      ctx.lineWidth = i === this.selected ? 2.5 : 1;
      ctx.strokeStyle = i === this.selected ? '#4a9eff' : '#ffffff';
      ctx.stroke();
    });
  }
}

// Parses a TF file in the library's format ({"points": [...]}, optional "units" /
// "range", or {"preset": name}). Data units are mapped with the volume's range and cut
// to [0, 1]. Returns {points} or {preset}; throws Error with a readable message.
export function parseTfFile(text, range) {
  let doc;
  try {
    doc = JSON.parse(text);
  } catch (err) {
    throw new Error('not JSON: ' + err.message);
  }
  if (!doc || typeof doc !== 'object' || Array.isArray(doc)) {
    throw new Error('expected a JSON object');
  }
  if (typeof doc.preset === 'string') {
    return { preset: doc.preset };
  }
  if (!Array.isArray(doc.points) || doc.points.length < 1) {
    throw new Error('expected "points": [{"x", "rgb", "alpha"}, ...]');
  }
  const dataUnits = doc.units === 'data' || Array.isArray(doc.range);
  let points = doc.points.map((p, i) => parsePoint(p, i, dataUnits));
  if (dataUnits) {
    points = toNormalized(points, range);
  }
  points.sort((a, b) => a.x - b.x);
  if (points.length === 1) {
    points = [{ ...copyPoints(points)[0], x: 0 }, { ...copyPoints(points)[0], x: 1 }];
  }
  if (points.length > MAX_POINTS) {
    throw new Error(`${points.length} points (at most ${MAX_POINTS})`);
  }
  return { points };
}

function parsePoint(p, i, dataUnits) {
  const ok01 = (v) => typeof v === 'number' && Number.isFinite(v) && v >= 0 && v <= 1;
  if (!p || typeof p !== 'object') {
    throw new Error(`points[${i}] is not an object`);
  }
  if (typeof p.x !== 'number' || !Number.isFinite(p.x) || (!dataUnits && !ok01(p.x))) {
    throw new Error(`points[${i}].x is ${JSON.stringify(p.x)} (expected a number in [0, 1])`);
  }
  if (!Array.isArray(p.rgb) || p.rgb.length !== 3 || !p.rgb.every(ok01)) {
    throw new Error(`points[${i}].rgb is ${JSON.stringify(p.rgb)} (expected 3 numbers in [0, 1])`);
  }
  if (!ok01(p.alpha)) {
    throw new Error(`points[${i}].alpha is ${JSON.stringify(p.alpha)} (expected a number in [0, 1])`);
  }
  return { x: p.x, rgb: p.rgb.slice(), alpha: p.alpha };
}

// Data units -> [0, 1] with the volume's range; points outside are cut away, with the
// function's values at 0 and 1 kept as end points.
function toNormalized(points, range) {
  const lo = range && Number.isFinite(range[0]) ? range[0] : 0;
  const hi = range && Number.isFinite(range[1]) && range[1] > lo ? range[1] : lo + 1;
  const mapped = points.map((p) => ({ ...p, x: (p.x - lo) / (hi - lo) }))
    .sort((a, b) => a.x - b.x);
  const inside = mapped.filter((p) => p.x >= 0 && p.x <= 1);
  if (mapped[0].x < 0 && (inside.length === 0 || inside[0].x > 0)) {
    const c = evaluate(mapped, 0);
    inside.unshift({ x: 0, rgb: c.slice(0, 3), alpha: c[3] });
  }
  if (mapped[mapped.length - 1].x > 1 && (inside.length === 0 || inside[inside.length - 1].x < 1)) {
    const c = evaluate(mapped, 1);
    inside.push({ x: 1, rgb: c.slice(0, 3), alpha: c[3] });
  }
  if (inside.length === 0) {
    throw new Error('no point of the function lies in the volume\'s range');
  }
  return inside;
}
