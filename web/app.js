// fsw view: the page. It talks to the server over one WebSocket (web/PROTOCOL.md): it sends
// the camera, the transfer function and the settings, and paints the frames that come back.
import {
  TfEditor, clamp, copyPoints, hexToRgb, parseTfFile, rgbToHex,
} from './tf_editor.js';

const MIN_SIZE = 16;
const MAX_SIZE = 4096;
const KEEP = 2000;           // paint times and latencies kept
const DEG_PER_PIXEL = 0.5;   // drag sensitivity (CSS pixels)
const WHEEL_RATE = 0.0015;   // zoom factor exp(-rate * deltaY in pixels)
const MAX_STATUS_LINES = 6;
const RECENT_FRAMES = 200;
const DEFAULT_METHODS = {
  fast: ['classic', 'preintegrated'],
  quality: ['fourier', 'spatial', 'classic', 'preintegrated'],
};

const $ = (id) => document.getElementById(id);

// Errors from the server, in order (read by the browser test).
window.fswErrors = [];

const app = {
  socket: null,
  hello: null,
  ready: false,            // hello received
  state: {
    view: { azimuth: 0, elevation: 0, roll: 0, zoom: 1, width: 512, height: 512 },
    tf: { points: [] },
    settings: {},
  },
  initialView: null,
  // input events: ids and timestamps, until a frame shows them
  inputId: 0,
  pendingInputs: [],
  // per-animation-frame coalescing
  viewDirty: false,
  tfDirty: false,
  frameOpen: false,        // a message went out in this animation frame
  flushPending: false,     // changes wait for the next animation frame
  // painting
  frameCtx: null,
  bitmap: null,            // the painted frame, kept to repaint after a resize
  received: 0,             // frames received (painted or dropped)
  painted: 0,
  last: null,              // header of the painted frame
  paintedBlob: null,
  paintTimes: [],
  latencies: [],
  recentFrames: [],        // the last headers painted, with paintedAt (for the test)
  // the quality frame
  progress: 0,
  progressSeq: 0,
  cancelled: 0,
  lastQualitySeq: 0,
  savePending: false,
  editor: null,
  drag: null,
};

// ---------------------------------------------------------------- utilities

function pushBounded(list, value) {
  list.push(value);
  if (list.length > KEEP) {
    list.splice(0, list.length - KEEP);
  }
}

function clone(value) {
  return value === null || value === undefined ? value : JSON.parse(JSON.stringify(value));
}

// Degrees into (-180, 180].
function wrapAngle(a) {
  const w = ((a + 180) % 360 + 360) % 360 - 180;
  return w === -180 ? 180 : w;
}

function fmt(v, digits = 1) {
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}

function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

function showStatus(text, isError) {
  const box = $('status');
  const line = document.createElement('div');
  line.textContent = text;
  if (isError) {
    line.className = 'error';
  }
  box.appendChild(line);
  while (box.childNodes.length > MAX_STATUS_LINES) {
    box.removeChild(box.firstChild);
  }
  box.scrollTop = box.scrollHeight;
}

// ---------------------------------------------------------------- the socket

function socketUrl() {
  const token = new URLSearchParams(location.search).get('token') || '';
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}/ws?token=${encodeURIComponent(token)}`;
}

function connect() {
  const ws = new WebSocket(socketUrl());
  ws.binaryType = 'arraybuffer';
  ws.addEventListener('message', (e) => onMessage(e.data));
  ws.addEventListener('close', (e) => {
    app.ready = false;
    showStatus(`connection closed (${e.code}${e.reason ? ': ' + e.reason : ''}); reload the page`, true);
    $('info').textContent = 'disconnected';
  });
  ws.addEventListener('error', () => showStatus('connection error', true));
  app.socket = ws;
}

function send(message) {
  if (!app.ready || app.socket.readyState !== WebSocket.OPEN) {
    return false;
  }
  app.socket.send(JSON.stringify(message));
  return true;
}

function onMessage(data) {
  if (data instanceof ArrayBuffer) {
    onFrame(data);
    return;
  }
  let m;
  try {
    m = JSON.parse(data);
  } catch (err) {
    showStatus('bad message from the server: ' + err.message, true);
    return;
  }
  const handlers = {
    hello: onHello,
    progress: onProgress,
    cancelled: onCancelled,
    error: onError,
  };
  const handler = handlers[m.type];
  if (handler) {
    handler(m);
  }
}

function onHello(m) {
  app.hello = m;
  app.state = {
    view: { ...app.state.view, ...(m.state && m.state.view) },
    tf: { points: copyPoints((m.state && m.state.tf && m.state.tf.points) || []) },
    settings: { ...(m.state && m.state.settings) },
  };
  app.initialView = { ...app.state.view };
  app.ready = true;
  initVolumeInfo(m.volume || {});
  initTfControls(m);
  initSettingsControls(m);
  // The server's first frame has its default size; ask for the canvas's.
  resizeCanvas(true);
  updateInfo();
}

function onError(m) {
  const text = String(m.message);
  window.fswErrors.push(text);
  showStatus(text, true);
}

// ---------------------------------------------------------------- frames

function parseFrame(buffer) {
  const n = new DataView(buffer).getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, n)));
  const type = header.format === 'png' ? 'image/png' : 'image/jpeg';
  const blob = new Blob([new Uint8Array(buffer, 4 + n)], { type });
  return { header, blob };
}

function onFrame(buffer) {
  let frame;
  try {
    frame = parseFrame(buffer);
  } catch (err) {
    showStatus('bad frame: ' + err.message, true);
    return;
  }
  const { header, blob } = frame;
  app.received++;
  if (header.kind === 'quality') {
    onQualityFrame(header, blob);
  }
  const receivedAt = performance.now();
  createImageBitmap(blob)
    .then((bitmap) => paint(header, blob, bitmap, receivedAt))
    .catch((err) => showStatus(`frame ${header.seq}: cannot decode (${err.message})`, true));
}

function onQualityFrame(header, blob) {
  app.lastQualitySeq = header.seq;
  setProgress(1, header.seq);
  if (app.savePending) {
    app.savePending = false;
    download(blob, pngName(header));
  }
}

// Fast and quality frames of one state share its seq: a quality frame may follow the fast
// one of the same seq, never the other way round.
function isStale(header) {
  const last = app.last;
  if (!last) {
    return false;
  }
  if (header.seq !== last.seq) {
    return header.seq < last.seq;
  }
  return last.kind === 'quality' && header.kind !== 'quality';
}

function paint(header, blob, bitmap, receivedAt) {
  if (isStale(header)) {
    bitmap.close();
    return;
  }
  const canvas = $('view');
  app.frameCtx.drawImage(bitmap, 0, 0, canvas.width, canvas.height);
  if (app.bitmap) {
    app.bitmap.close();
  }
  app.bitmap = bitmap;
  const now = performance.now();
  app.painted++;
  app.last = header;
  app.paintedBlob = blob;
  pushBounded(app.paintTimes, now);
  const inputAt = recordLatencies(header.input, now);
  app.recentFrames.push({ ...header, inputAt, receivedAt, paintedAt: now });
  if (app.recentFrames.length > RECENT_FRAMES) {
    app.recentFrames.shift();
  }
  if (header.kind !== 'quality' && header.seq > app.progressSeq) {
    setProgress(0, header.seq);  // the quality frame shown in the bar is out of date
  }
  updateInfo();
}

function repaint() {
  const canvas = $('view');
  if (app.bitmap) {
    app.frameCtx.drawImage(app.bitmap, 0, 0, canvas.width, canvas.height);
  }
}

// The latency of each input event the frame is the first to show; returns the timestamp
// of the newest of them (null: none).
function recordLatencies(input, now) {
  if (input === null || input === undefined) {
    return null;
  }
  const pending = app.pendingInputs;
  let n = 0;
  while (n < pending.length && pending[n].id <= input) {
    pushBounded(app.latencies, now - pending[n].t);
    n++;
  }
  const newest = n > 0 ? pending[n - 1].t : null;
  pending.splice(0, n);
  return newest;
}

// ---------------------------------------------------------------- progress

function setProgress(fraction, seq) {
  app.progress = fraction;
  app.progressSeq = seq;
  const bar = $('progress');
  bar.value = fraction;
  bar.hidden = !(fraction > 0);
}

function onProgress(m) {
  if (app.last && m.seq < app.last.seq) {
    return;  // about a state already replaced
  }
  setProgress(clamp(Number(m.fraction) || 0, 0, 1), m.seq);
}

function onCancelled(m) {
  app.cancelled++;
  if (m.seq === app.progressSeq && app.last && app.last.seq > m.seq) {
    setProgress(0, app.last.seq);
  }
}

// ---------------------------------------------------------------- info line

function paintedFps() {
  const since = performance.now() - 1000;
  let n = 0;
  for (let i = app.paintTimes.length - 1; i >= 0 && app.paintTimes[i] >= since; i--) {
    n++;
  }
  return n;
}

function initVolumeInfo(volume) {
  $('volume-name').textContent = volume.name || '';
  document.title = volume.name ? `fsw view: ${volume.name}` : 'fsw view';
}

function updateInfo() {
  if (!app.hello) {
    return;
  }
  const v = app.hello.volume || {};
  const h = app.last;
  const s = app.state.view;
  const parts = [
    (v.dims || []).join('×'),
    'spacing ' + (v.spacing || []).map((x) => fmt(x, 3)).join(', '),
    h ? `${h.kind} ${h.method} ${h.width}×${h.height}` : 'no frame yet',
    h ? `${fmt(h.renderMs)} ms` : '',
    `${paintedFps()} fps`,
    h && Number.isFinite(h.samples) ? `${h.samples} samples` : '',
    `az ${fmt(s.azimuth)} el ${fmt(s.elevation)} roll ${fmt(s.roll)} zoom ${fmt(s.zoom, 2)}`,
  ];
  $('info').textContent = parts.filter((p) => p).join(' · ');
}

// ---------------------------------------------------------------- input -> messages

function noteInput(e) {
  app.inputId++;
  app.pendingInputs.push({ id: app.inputId, t: e.timeStamp });
  if (app.pendingInputs.length > KEEP) {
    app.pendingInputs.splice(0, app.pendingInputs.length - KEEP);
  }
}

// At most one view and one tf message per animation frame: the first change after a quiet
// frame goes out at once, later ones wait for the next frame (merged into one message).
function scheduleFlush() {
  if (app.frameOpen) {
    app.flushPending = true;
    return;
  }
  flush();
  app.frameOpen = true;
  nextFrame(onAnimationFrame);
}

function onAnimationFrame() {
  app.frameOpen = false;
  if (app.flushPending) {
    app.flushPending = false;
    scheduleFlush();
  }
}

function nextFrame(fn) {
  if (document.hidden) {
    setTimeout(fn, 16);  // no animation frames in a hidden page
  } else {
    requestAnimationFrame(fn);
  }
}

function scheduleView() {
  app.viewDirty = true;
  scheduleFlush();
}

function flush() {
  if (app.viewDirty) {
    app.viewDirty = false;
    send({ type: 'view', ...app.state.view, input: app.inputId });
  }
  if (app.tfDirty) {
    app.tfDirty = false;
    send({ type: 'tf', points: app.state.tf.points, editing: true });
  }
  updateInfo();
}

// ---------------------------------------------------------------- the view canvas

function canvasDeviceSize(entry) {
  const canvas = $('view');
  const box = entry && entry.devicePixelContentBoxSize && entry.devicePixelContentBoxSize[0];
  const dpr = window.devicePixelRatio || 1;
  const w = box ? box.inlineSize : Math.round(canvas.clientWidth * dpr);
  const h = box ? box.blockSize : Math.round(canvas.clientHeight * dpr);
  return { w: clamp(w, MIN_SIZE, MAX_SIZE), h: clamp(h, MIN_SIZE, MAX_SIZE) };
}

// Matches the canvas's pixels to its size on screen and asks for frames of that size.
function resizeCanvas(force, entry) {
  const canvas = $('view');
  const { w, h } = canvasDeviceSize(entry);
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
    repaint();
  }
  const view = app.state.view;
  if (force || view.width !== w || view.height !== h) {
    view.width = w;
    view.height = h;
    scheduleView();
  }
}

function onViewPointerDown(e) {
  if (e.button !== 0) {
    return;
  }
  const canvas = $('view');
  canvas.setPointerCapture(e.pointerId);
  canvas.classList.add('dragging');
  app.drag = { id: e.pointerId, x: e.clientX, y: e.clientY };
}

function onViewPointerMove(e) {
  const drag = app.drag;
  if (!drag || e.pointerId !== drag.id) {
    return;
  }
  const dx = e.clientX - drag.x;
  const dy = e.clientY - drag.y;
  drag.x = e.clientX;
  drag.y = e.clientY;
  if (dx === 0 && dy === 0) {
    return;
  }
  const view = app.state.view;
  if (e.shiftKey) {
    view.roll = wrapAngle(view.roll + dx * DEG_PER_PIXEL);
  } else {
    view.azimuth = wrapAngle(view.azimuth + dx * DEG_PER_PIXEL);
    view.elevation = wrapAngle(view.elevation + dy * DEG_PER_PIXEL);
  }
  noteInput(e);
  scheduleView();
}

function onViewPointerUp(e) {
  if (!app.drag || e.pointerId !== app.drag.id) {
    return;
  }
  app.drag = null;
  const canvas = $('view');
  canvas.classList.remove('dragging');
  if (canvas.hasPointerCapture(e.pointerId)) {
    canvas.releasePointerCapture(e.pointerId);
  }
}

function onViewWheel(e) {
  e.preventDefault();
  const unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1;
  const view = app.state.view;
  view.zoom = clamp(view.zoom * Math.exp(-WHEEL_RATE * e.deltaY * unit), 0.01, 100);
  noteInput(e);
  scheduleView();
}

function resetView(e) {
  if (!app.initialView) {
    return;
  }
  const { azimuth, elevation, roll, zoom } = app.initialView;
  Object.assign(app.state.view, { azimuth, elevation, roll, zoom });
  noteInput(e);
  scheduleView();
}

function initViewCanvas() {
  const canvas = $('view');
  app.frameCtx = canvas.getContext('2d');
  canvas.addEventListener('pointerdown', onViewPointerDown);
  canvas.addEventListener('pointermove', onViewPointerMove);
  canvas.addEventListener('pointerup', onViewPointerUp);
  canvas.addEventListener('pointercancel', onViewPointerUp);
  canvas.addEventListener('wheel', onViewWheel, { passive: false });
  canvas.addEventListener('dblclick', resetView);
  $('reset-view').addEventListener('click', resetView);
  const observer = new ResizeObserver((entries) => resizeCanvas(false, entries[0]));
  try {
    observer.observe(canvas, { box: 'device-pixel-content-box' });
  } catch (err) {
    observer.observe(canvas);
  }
}

// ---------------------------------------------------------------- transfer function

function presetPoints(name) {
  const presets = (app.hello && app.hello.presets) || {};
  const p = presets[name];
  if (Array.isArray(p)) {
    return p;
  }
  return p && Array.isArray(p.points) ? p.points : null;
}

function onTfChange(points, editing) {
  app.state.tf = { points };
  $('tf-preset').value = '';
  if (editing) {
    app.tfDirty = true;
    scheduleFlush();
  } else {
    app.tfDirty = false;
    send({ type: 'tf', points, editing: false });
  }
}

function onTfSelect(i) {
  const p = i >= 0 ? app.editor.points[i] : null;
  const colour = $('tf-colour');
  colour.disabled = !p;
  if (p) {
    colour.value = rgbToHex(p.rgb);
    $('tf-point').textContent = `#${i}: x ${fmt(p.x, 3)} α ${fmt(p.alpha, 3)}`;
  } else {
    $('tf-point').textContent = 'no point selected';
  }
}

function applyPreset(name) {
  const points = presetPoints(name);
  if (points) {
    app.editor.setPoints(points);
    app.state.tf = { points: copyPoints(points) };
  }
  send({ type: 'tf', preset: name, editing: false });
  $('tf-preset').value = points ? name : '';
}

async function loadTf(input) {
  const file = input.files && input.files[0];
  input.value = '';
  if (!file) {
    return;
  }
  try {
    const range = app.hello && app.hello.volume && app.hello.volume.range;
    const tf = parseTfFile(await file.text(), range);
    if (tf.preset) {
      applyPreset(tf.preset);
    } else {
      app.editor.setPoints(tf.points);
      onTfChange(copyPoints(tf.points), false);
    }
    showStatus(`loaded ${file.name}`, false);
  } catch (err) {
    showStatus(`${file.name}: ${err.message}`, true);
  }
}

function saveTf() {
  const text = JSON.stringify({ points: app.state.tf.points }, null, 2) + '\n';
  download(new Blob([text], { type: 'application/json' }), 'transfer-function.json');
}

function initTfControls(hello) {
  app.editor.setHistogram(hello.histogram);
  app.editor.setPoints(app.state.tf.points);
  const select = $('tf-preset');
  const current = JSON.stringify(app.state.tf.points);
  Object.keys(hello.presets || {}).forEach((name) => {
    select.appendChild(new Option(name, name));
    // The server started with a preset (fsw view --tf NAME): show its name.
    if (JSON.stringify(copyPoints(hello.presets[name])) === current) select.value = name;
  });
}

function initTfEditor() {
  app.editor = new TfEditor($('tf-canvas'), { onChange: onTfChange, onSelect: onTfSelect });
  onTfSelect(-1);
  const colour = $('tf-colour');
  colour.addEventListener('input', () => app.editor.setSelectedColour(hexToRgb(colour.value), true));
  colour.addEventListener('change', () => app.editor.setSelectedColour(hexToRgb(colour.value), false));
  $('tf-preset').addEventListener('change', (e) => {
    if (e.target.value) {
      applyPreset(e.target.value);
    }
  });
  $('tf-load').addEventListener('change', (e) => loadTf(e.target));
  $('tf-save').addEventListener('click', saveTf);
}

// ---------------------------------------------------------------- settings

function fillSelect(select, options) {
  select.replaceChildren(...options.map(([value, label]) => new Option(label, value)));
}

function sendSettings(change) {
  Object.assign(app.state.settings, change);
  send({ type: 'settings', ...change });
  updateDeviceRow();
}

function updateDeviceRow() {
  const devices = (app.hello && app.hello.devices) || [];
  $('device-row').hidden = app.state.settings.backend !== 'opencl' || devices.length === 0;
}

function initSettingsControls(hello) {
  const methods = { ...DEFAULT_METHODS, ...(hello.methods || {}) };
  const devices = hello.devices || [];
  const s = app.state.settings;
  fillSelect($('set-fast'), methods.fast.map((m) => [m, m]));
  fillSelect($('set-quality'), methods.quality.map((m) => [m, m]));
  fillSelect($('set-backend'), [['cpu', 'cpu'], ...(devices.length ? [['opencl', 'opencl']] : [])]);
  fillSelect($('set-device'), devices.map((d) => [String(d.index), `${d.index}: ${d.name} (${d.type})`]));
  const values = {
    'set-fast': s.fast, 'set-quality': s.quality, 'set-backend': s.backend,
    'set-device': s.device, 'set-fourier-zoom': s.fourierZoom, 'set-window': s.window,
    'set-classify': s.classify, 'set-step': s.step,
  };
  Object.entries(values).forEach(([id, v]) => {
    if (v !== undefined) {
      $(id).value = String(v);
    }
  });
  $('set-shading').checked = Boolean(s.shading);
  $('set-refine').checked = s.refine !== false;
  updateDeviceRow();
}

function bindSettingsControls() {
  const onSelect = (id, key, parse = (v) => v) => {
    $(id).addEventListener('change', (e) => sendSettings({ [key]: parse(e.target.value) }));
  };
  onSelect('set-fast', 'fast');
  onSelect('set-quality', 'quality');
  onSelect('set-device', 'device', Number);
  onSelect('set-fourier-zoom', 'fourierZoom', Number);
  onSelect('set-window', 'window');
  onSelect('set-classify', 'classify');
  $('set-backend').addEventListener('change', (e) => {
    const change = { backend: e.target.value };
    if (change.backend === 'opencl') {
      change.device = Number($('set-device').value) || 0;
    }
    sendSettings(change);
  });
  $('set-step').addEventListener('change', (e) => {
    const step = clamp(Number(e.target.value) || 1, 0.05, 4);
    e.target.value = String(step);
    sendSettings({ step });
  });
  $('set-shading').addEventListener('change', (e) => sendSettings({ shading: e.target.checked }));
  $('set-refine').addEventListener('change', (e) => sendSettings({ refine: e.target.checked }));
}

// ---------------------------------------------------------------- save PNG

function pngName(header) {
  const name = ((app.hello && app.hello.volume && app.hello.volume.name) || 'fsw')
    .replace(/\.[^.]*$/, '').replace(/[^A-Za-z0-9_-]+/g, '_');
  return `${name}-${header.method}-az${fmt(header.azimuth, 0)}-el${fmt(header.elevation, 0)}.png`;
}

function savePng() {
  if (app.last && app.last.kind === 'quality' && app.paintedBlob) {
    download(app.paintedBlob, pngName(app.last));
    return;
  }
  app.savePending = send({ type: 'refine' });
  if (app.savePending) {
    showStatus('rendering the quality frame for the PNG…', false);
  }
}

// ---------------------------------------------------------------- the test hook

function exposeHook() {
  const hook = {
    get painted() { return app.painted; },
    get received() { return app.received; },
    get last() { return clone(app.last); },
    get progress() { return app.progress; },
    get progressSeq() { return app.progressSeq; },
    get cancelled() { return app.cancelled; },
    get lastQualitySeq() { return app.lastQualitySeq; },
    get paintTimes() { return app.paintTimes.slice(); },
    get latencies() { return app.latencies.slice(); },
    get inputId() { return app.inputId; },
    get recentFrames() { return clone(app.recentFrames); },
    get socket() { return app.socket; },
    get state() { return clone(app.state); },
    get hello() { return clone(app.hello); },
    // page coordinates (CSS pixels) of transfer-function point i
    tfPointPosition(i) { return app.editor.pointPosition(i); },
  };
  Object.defineProperty(window, 'fsw', { value: Object.freeze(hook), writable: false });
}

// ---------------------------------------------------------------- start

function main() {
  exposeHook();
  initViewCanvas();
  initTfEditor();
  bindSettingsControls();
  $('save-png').addEventListener('click', savePng);
  setInterval(updateInfo, 500);  // the fps decays when no frames come
  connect();
}

main();
