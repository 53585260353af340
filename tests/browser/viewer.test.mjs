// The browser test of `fsw view` (issue 18): drives the page in the system's chromium with
// puppeteer-core against a running server and checks what a user would see. Run through
// run.sh, which starts the server; or by hand:
//
//   FSW_URL='http://127.0.0.1:PORT/?token=TOKEN' FSW_OUT_DIR=out node viewer.test.mjs
//
// Environment: FSW_URL (required), FSW_OUT_DIR (default ./out), FSW_FAST (classic |
// preintegrated, default classic), FSW_SIZE (canvas size in device pixels: 512 or 640x480),
// FSW_VOLUME (the volume's path, for the summary), FSW_CHROMIUM (default /usr/bin/chromium),
// FSW_FPS_FLOOR (default 10), FSW_CANCEL_MS (default 100), FSW_HEADFUL=1.
// Exit status 0: every check passed. The measurements go to OUT/viewer-measurements.json.
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import crypto from 'node:crypto';
import puppeteer from 'puppeteer-core';

// ------------------------------------------------------------------ configuration

function parseSize(text) {
  const m = /^(\d+)(?:x(\d+))?$/.exec(text || '512');
  if (!m) {
    throw new Error(`FSW_SIZE is "${text}" (expected 512 or 640x480)`);
  }
  return { w: Number(m[1]), h: Number(m[2] || m[1]) };
}

const config = {
  url: process.env.FSW_URL || process.argv[2],
  outDir: process.env.FSW_OUT_DIR || process.argv[3] || 'out',
  fast: process.env.FSW_FAST || 'classic',
  size: parseSize(process.env.FSW_SIZE),
  volume: process.env.FSW_VOLUME || '',
  chromium: process.env.FSW_CHROMIUM || '/usr/bin/chromium',
  fpsFloor: Number(process.env.FSW_FPS_FLOOR || 10),
  cancelMs: Number(process.env.FSW_CANCEL_MS || 100),
  headful: process.env.FSW_HEADFUL === '1',
  qualityTimeoutMs: 60000,
  dragMs: 2000,
  stepMs: 16,
  cancelAttempts: 5,  // tries; the best counts (a loaded machine hiccups)
  watchdogMs: 10 * 60 * 1000,
};

const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

// ------------------------------------------------------------------ results

const results = [];
const summary = {
  url: null,
  volume: config.volume || null,
  fast: config.fast,
  size: `${config.size.w}x${config.size.h}`,
};

class CheckFailed extends Error {}

function check(condition, message) {
  if (!condition) {
    throw new CheckFailed(message);
  }
}

async function step(name, fn) {
  const t0 = Date.now();
  try {
    const detail = await fn();
    results.push({ step: name, ok: true, ms: Date.now() - t0, detail: detail || undefined });
    console.log(`ok   ${name}${detail ? ': ' + JSON.stringify(detail) : ''}`);
    return true;
  } catch (err) {
    const message = err instanceof CheckFailed ? err.message : (err && err.stack) || String(err);
    results.push({ step: name, ok: false, ms: Date.now() - t0, message });
    console.log(`FAIL ${name}: ${message}`);
    return false;
  }
}

function sleep(ms) {
  return new Promise((resolve) => setTimeout(resolve, ms));
}

function quantile(values, q) {
  if (values.length === 0) {
    return null;
  }
  const s = values.slice().sort((a, b) => a - b);
  const i = Math.min(s.length - 1, Math.max(0, Math.ceil(q * s.length) - 1));
  return s[i];
}

function round(v, digits = 1) {
  return v === null || v === undefined || !Number.isFinite(v) ? null : Number(v.toFixed(digits));
}

// ------------------------------------------------------------------ page helpers

// Waits until fn(arg) is truthy in the page; returns its value. Fails with `what`.
async function waitInPage(page, what, fn, arg, timeout = 10000) {
  try {
    const handle = await page.waitForFunction(fn, { timeout, polling: 10 }, arg);
    return await handle.jsonValue();
  } catch (err) {
    if (err && err.name === 'TimeoutError') {
      throw new CheckFailed(`${what}: not within ${timeout} ms`);
    }
    throw err;
  }
}

const hook = (page, expr) => page.evaluate(expr);

// Pixel statistics of the view canvas; keeps a copy of the pixels under `name` in the page.
function snapshot(page, name) {
  return page.evaluate((key) => {
    const canvas = document.getElementById('view');
    const ctx = canvas.getContext('2d');
    const data = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    window.__fswTestSnaps = window.__fswTestSnaps || {};
    window.__fswTestSnaps[key] = data;
    const bg = [data[0], data[1], data[2]];
    let other = 0;
    let sum = 0;
    let sum2 = 0;
    const n = data.length / 4;
    for (let i = 0; i < data.length; i += 4) {
      const r = data[i];
      const g = data[i + 1];
      const b = data[i + 2];
      if (Math.max(Math.abs(r - bg[0]), Math.abs(g - bg[1]), Math.abs(b - bg[2])) > 10) {
        other++;
      }
      const y = 0.299 * r + 0.587 * g + 0.114 * b;
      sum += y;
      sum2 += y * y;
    }
    const mean = sum / n;
    return {
      width: canvas.width,
      height: canvas.height,
      background: bg,
      nonBackground: other / n,
      mean,
      variance: sum2 / n - mean * mean,
    };
  }, name);
}

// Mean absolute difference (0..255, over R, G, B) between two snapshots.
function snapshotDiff(page, a, b) {
  return page.evaluate((ka, kb) => {
    const x = window.__fswTestSnaps[ka];
    const y = window.__fswTestSnaps[kb];
    if (!x || !y || x.length !== y.length) {
      return null;
    }
    let sum = 0;
    for (let i = 0; i < x.length; i += 4) {
      sum += Math.abs(x[i] - y[i]) + Math.abs(x[i + 1] - y[i + 1]) + Math.abs(x[i + 2] - y[i + 2]);
    }
    return sum / (3 * (x.length / 4));
  }, a, b);
}

async function screenshot(page, name) {
  const file = path.join(config.outDir, name);
  await page.screenshot({ path: file });
  return file;
}

async function canvasRect(page, id) {
  return page.evaluate((elementId) => {
    const r = document.getElementById(elementId).getBoundingClientRect();
    return { x: r.left, y: r.top, w: r.width, h: r.height };
  }, id);
}

// Sets the viewport so the view canvas is `size` device pixels (deviceScaleFactor 1).
async function fitViewport(page, size) {
  let vw = size.w + 320;
  let vh = size.h + 40;
  for (let i = 0; i < 4; i++) {
    await page.setViewport({ width: vw, height: vh, deviceScaleFactor: 1 });
    await sleep(100);
    const r = await canvasRect(page, 'view');
    const dw = size.w - Math.round(r.w);
    const dh = size.h - Math.round(r.h);
    if (dw === 0 && dh === 0) {
      return;
    }
    vw += dw;
    vh += dh;
  }
  const r = await canvasRect(page, 'view');
  throw new CheckFailed(`canvas is ${r.w}x${r.h} CSS pixels, wanted ${size.w}x${size.h}`);
}

// Sets a settings control the way a user does (value + change event).
async function setControl(page, id, value) {
  await page.evaluate((elementId, v) => {
    const el = document.getElementById(elementId);
    if (el.type === 'checkbox') {
      el.checked = Boolean(v);
    } else {
      el.value = String(v);
      if (el.value !== String(v)) {
        throw new Error(`#${elementId} has no option ${v}`);
      }
    }
    el.dispatchEvent(new Event('change', { bubbles: true }));
  }, id, value);
}

async function lastSeq(page) {
  return hook(page, () => (window.fsw.last ? window.fsw.last.seq : 0));
}

// The newest quality frame of the current state (seq >= minSeq) painted.
function waitForQuality(page, minSeq, timeout) {
  return waitInPage(page, `a quality frame with seq >= ${minSeq}`, (seq) => {
    const last = window.fsw.last;
    return last && last.kind === 'quality' && last.seq >= seq ? last : null;
  }, minSeq, timeout);
}

// A scripted drag: moves in steps every stepMs, from `from` to `to`. Returns page times.
async function scriptedDrag(page, from, to, durationMs, { release = true } = {}) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  const t0 = await hook(page, () => performance.now());
  const start = Date.now();
  const steps = Math.max(1, Math.round(durationMs / config.stepMs));
  for (let i = 1; i <= steps; i++) {
    const f = i / steps;
    await page.mouse.move(from.x + (to.x - from.x) * f, from.y + (to.y - from.y) * f);
    const wait = start + i * config.stepMs - Date.now();
    if (wait > 0) {
      await sleep(wait);
    }
  }
  const t1 = await hook(page, () => performance.now());
  if (release) {
    await page.mouse.up();
  }
  return { t0, t1 };
}

// ------------------------------------------------------------------ the WebSocket upgrade

function upgradeStatus(target, { token, origin, host }) {
  return new Promise((resolve, reject) => {
    const headers = {
      Connection: 'Upgrade',
      Upgrade: 'websocket',
      'Sec-WebSocket-Key': crypto.randomBytes(16).toString('base64'),
      'Sec-WebSocket-Version': '13',
      Host: host || target.host,
    };
    if (origin) {
      headers.Origin = origin;
    }
    const query = token === undefined ? '' : `?token=${encodeURIComponent(token)}`;
    const req = http.request({
      hostname: target.hostname,
      port: target.port,
      path: `/ws${query}`,
      method: 'GET',
      headers,
      agent: false,  // a fresh connection each time (the server closes after a 403)
      timeout: 10000,
    });
    req.on('upgrade', (res, socket) => {
      socket.destroy();
      resolve(res.statusCode);
    });
    req.on('response', (res) => {
      res.resume();
      resolve(res.statusCode);
    });
    req.on('timeout', () => req.destroy(new Error('no answer within 10 s')));
    req.on('error', reject);
    req.end();
  });
}

// ------------------------------------------------------------------ the steps

async function openPage(browser, state) {
  const page = await browser.newPage();
  page.on('pageerror', (err) => state.pageErrors.push(String(err)));
  page.on('console', (msg) => {
    const text = msg.text();
    if (msg.type() === 'error' || /Content Security Policy/i.test(text)) {
      state.consoleErrors.push(text);
    }
  });
  await page.setViewport({ width: config.size.w + 320, height: config.size.h + 40, deviceScaleFactor: 1 });
  const response = await page.goto(config.url, { waitUntil: 'load', timeout: 30000 });
  check(response && response.status() === 200, `GET / answered ${response && response.status()}`);
  state.csp = response.headers()['content-security-policy'] || null;
  await fitViewport(page, { w: config.size.w, h: config.size.h });
  return page;
}

async function firstFrame(page) {
  await waitInPage(page, 'the first frame', () => window.fsw.painted >= 1, null, 30000);
  await setControl(page, 'set-fast', config.fast);
  const want = { ...config.size, fast: config.fast };
  const frame = await waitInPage(page, `a ${want.w}x${want.h} ${want.fast} frame`, (w) => {
    const last = window.fsw.last;
    return last && last.kind === 'fast' && last.method === w.fast && last.width === w.w &&
      last.height === w.h ? last : null;
  }, want, 30000);
  const stats = await snapshot(page, 'first');
  await screenshot(page, '01-first-frame.png');
  const hello = await hook(page, () => window.fsw.hello);
  summary.volumeName = hello.volume && hello.volume.name;
  summary.dims = hello.volume && hello.volume.dims;
  check(stats.width === config.size.w && stats.height === config.size.h,
    `canvas is ${stats.width}x${stats.height}, wanted ${config.size.w}x${config.size.h}`);
  check(stats.nonBackground > 0.01,
    `the first frame is blank: ${(100 * stats.nonBackground).toFixed(2)}% non-background pixels`);
  check(stats.variance > 1, `the first frame is flat: luminance variance ${stats.variance}`);
  return {
    renderMs: round(frame.renderMs), nonBackground: round(stats.nonBackground, 3),
    variance: round(stats.variance),
  };
}

async function viewCentre(page) {
  const r = await canvasRect(page, 'view');
  return { x: r.x + r.w / 2, y: r.y + r.h / 2 };
}

async function dragRotates(page) {
  const before = await hook(page, () => window.fsw.last);
  await snapshot(page, 'beforeDrag');
  const latencyCount = await hook(page, () => window.fsw.latencies.length);
  const receivedBefore = await hook(page, () => window.fsw.received);
  const c = await viewCentre(page);
  const { t0, t1 } = await scriptedDrag(page, { x: c.x - 150, y: c.y - 30 },
    { x: c.x + 150, y: c.y + 30 }, config.dragMs);
  const inputId = await hook(page, () => window.fsw.inputId);
  const after = await waitInPage(page, 'the frame of the last drag input', (id) => {
    const last = window.fsw.last;
    return last && last.input !== null && last.input >= id ? last : null;
  }, inputId, 10000);
  const paintTimes = await hook(page, () => window.fsw.paintTimes);
  const during = paintTimes.filter((t) => t >= t0 && t <= t1).length;
  const fps = during / ((t1 - t0) / 1000);
  const latencies = (await hook(page, () => window.fsw.latencies)).slice(latencyCount);
  await snapshot(page, 'afterDrag');
  const diff = await snapshotDiff(page, 'beforeDrag', 'afterDrag');
  await screenshot(page, '02-after-drag.png');
  const frames = (await hook(page, () => window.fsw.recentFrames))
    .filter((f) => f.paintedAt >= t0 && f.paintedAt <= t1 && f.kind === 'fast');
  summary.fps = round(fps);
  summary.dragFrames = during;
  summary.latencyMedianMs = round(quantile(latencies, 0.5));
  summary.latencyP95Ms = round(quantile(latencies, 0.95));
  summary.latencySamples = latencies.length;
  summary.fastRenderMsMedian = round(quantile(frames.map((f) => f.renderMs), 0.5));
  summary.fastEncodeMsMedian = round(quantile(frames.map((f) => f.encodeMs), 0.5));
  summary.decodePaintMsMedian = round(quantile(frames.map((f) => f.paintedAt - f.receivedAt), 0.5));
  // the newest input a frame shows: its age when the frame came in, less render and encode
  const shown = frames.filter((f) => f.inputAt !== null);
  summary.dragInputToReceiveMsMedian = round(quantile(shown.map((f) => f.receivedAt - f.inputAt), 0.5));
  summary.dragOtherMsMedian = round(quantile(
    shown.map((f) => f.receivedAt - f.inputAt - f.renderMs - f.encodeMs), 0.5));
  summary.dragFramesReceived = (await hook(page, () => window.fsw.received)) - receivedBefore;
  summary.dragImageDiff = round(diff, 2);
  check(Math.abs(after.azimuth - before.azimuth) > 1,
    `the azimuth did not change: ${before.azimuth} -> ${after.azimuth}`);
  check(diff !== null && diff > 2, `the image did not change: mean abs difference ${diff}`);
  check(fps >= config.fpsFloor, `painted ${fps.toFixed(1)} fps during the drag (floor ${config.fpsFloor})`);
  check(latencies.length > 0, 'no input latency was measured');
  return {
    fps: summary.fps, latencyMedianMs: summary.latencyMedianMs,
    latencyP95Ms: summary.latencyP95Ms, diff: summary.dragImageDiff,
    azimuth: [before.azimuth, after.azimuth],
  };
}

async function qualityFrame(page) {
  const seq = await lastSeq(page);
  const t0 = Date.now();
  const frame = await waitForQuality(page, seq, config.qualityTimeoutMs);
  const waitedMs = Date.now() - t0;
  const bar = await page.evaluate(() => {
    const el = document.getElementById('progress');
    return { value: el.value, hidden: el.hidden };
  });
  const progress = await hook(page, () => window.fsw.progress);
  await screenshot(page, '03-quality-frame.png');
  summary.qualityMethod = frame.method;
  summary.qualityRenderMs = round(frame.renderMs);
  summary.qualityWaitMs = waitedMs;
  check(frame.format === 'png', `the quality frame is ${frame.format}, expected png`);
  check(progress === 1, `progress is ${progress} after the quality frame, expected 1`);
  check(bar.value === 1 && !bar.hidden, `the progress bar shows ${JSON.stringify(bar)}`);
  return { method: frame.method, renderMs: summary.qualityRenderMs, waitedMs };
}

// "save PNG" while a quality frame is shown: its PNG bytes are downloaded.
async function savePng(page, browser) {
  const dir = path.join(config.outDir, 'downloads');
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  const cdp = await browser.target().createCDPSession();
  await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: dir });
  const last = await hook(page, () => window.fsw.last);
  check(last && last.kind === 'quality', `the painted frame is ${last && last.kind}, not quality`);
  await page.click('#save-png');
  const deadline = Date.now() + 10000;
  let file = null;
  while (!file && Date.now() < deadline) {
    await sleep(100);
    file = fs.readdirSync(dir).find((f) => f.endsWith('.png'));
  }
  check(file, 'no PNG was downloaded within 10 s');
  const bytes = fs.readFileSync(path.join(dir, file));
  check(bytes.subarray(0, 8).equals(Buffer.from([137, 80, 78, 71, 13, 10, 26, 10])),
    `${file} is not a PNG`);
  return { file, bytes: bytes.length };
}

// One try: wait for a quality frame in the making, move the mouse, time the fast frame.
async function cancelOnce(page) {
  await waitInPage(page, 'a quality frame in progress', () => {
    const f = window.fsw;
    return f.last && f.progressSeq === f.last.seq && f.progress > 0 && f.progress < 1;
  }, null, 30000);
  const before = await hook(page, () => ({
    latencies: window.fsw.latencies.length, cancelled: window.fsw.cancelled,
    painted: window.fsw.painted,
  }));
  const c = await viewCentre(page);
  await page.mouse.move(c.x, c.y);
  await page.mouse.down();
  await page.mouse.move(c.x + 6, c.y + 2);
  const id = await hook(page, () => window.fsw.inputId);
  await waitInPage(page, 'a frame after the new input', (n) => window.fsw.latencies.length > n,
    before.latencies, 10000);
  // a few more moves, as a user would, then let go
  for (let i = 1; i <= 5; i++) {
    await page.mouse.move(c.x + 6 + 4 * i, c.y + 2);
    await sleep(config.stepMs);
  }
  await page.mouse.up();
  const latency = (await hook(page, () => window.fsw.latencies))[before.latencies];
  const frames = await hook(page, () => window.fsw.recentFrames);
  const first = frames.find((f) => f.input !== null && f.input >= id);
  let cancelled = false;
  try {
    await waitInPage(page, 'a cancelled message', (n) => window.fsw.cancelled > n,
      before.cancelled, 2000);
    cancelled = true;
  } catch (err) {
    cancelled = false;
  }
  const result = { latencyMs: round(latency), kind: first && first.kind, cancelled };
  if (first && Number.isFinite(latency)) {
    // where the time went: the server's render and encode, the page's decode and paint,
    // and the rest (sending, waiting for the render to start, delivery)
    const toReceived = first.receivedAt - (first.paintedAt - latency);
    Object.assign(result, {
      renderMs: round(first.renderMs), encodeMs: round(first.encodeMs),
      decodePaintMs: round(first.paintedAt - first.receivedAt),
      otherMs: round(toReceived - first.renderMs - first.encodeMs),
    });
  }
  return result;
}

async function cancellation(page, initialSettings) {
  await setControl(page, 'set-quality', 'fourier');
  // A slow quality frame by its step and zoom; unshaded, so that the fast frame measured
  // after the input is the ordinary one (a shaded slice frame took 2.4-4.9x longer here).
  await setControl(page, 'set-step', 0.2);
  await setControl(page, 'set-fourier-zoom', 4);
  await setControl(page, 'set-shading', false);
  await setControl(page, 'set-refine', true);
  const attempts = [];
  try {
    for (let i = 0; i < config.cancelAttempts; i++) {
      const a = await cancelOnce(page);
      attempts.push(a);
      if (a.kind === 'fast' && a.latencyMs <= config.cancelMs && a.cancelled) {
        break;
      }
    }
  } finally {
    summary.cancelAttempts = attempts;
    await restoreSettings(page, initialSettings);
  }
  const good = attempts.filter((a) => a.kind === 'fast' && a.cancelled);
  const best = good.length ? Math.min(...good.map((a) => a.latencyMs)) : null;
  summary.cancelMs = best;
  check(good.length > 0, `no try saw a cancelled quality frame and a fast frame: ${JSON.stringify(attempts)}`);
  check(best <= config.cancelMs,
    `the first fast frame after input during refinement took ${best} ms (limit ${config.cancelMs}): ${JSON.stringify(attempts)}`);
  return { latencyMs: best, attempts };
}

async function restoreSettings(page, s) {
  await setControl(page, 'set-quality', s.quality);
  await setControl(page, 'set-step', s.step);
  await setControl(page, 'set-fourier-zoom', s.fourierZoom);
  await setControl(page, 'set-shading', s.shading);
  await setControl(page, 'set-refine', s.refine);
}

// The point to drag: the interior one of highest alpha (or the last one).
function pickTfPoint(points) {
  let best = -1;
  for (let i = 1; i < points.length - 1; i++) {
    if (best < 0 || points[i].alpha > points[best].alpha) {
      best = i;
    }
  }
  return best < 0 || points[best].alpha <= 0 ? points.length - 1 : best;
}

async function tfEdit(page) {
  // settle first: the image of the current state, refined
  await waitForQuality(page, await lastSeq(page), config.qualityTimeoutMs).catch(() => null);
  const seq0 = await lastSeq(page);
  await snapshot(page, 'beforeTf');
  const points = (await hook(page, () => window.fsw.state)).tf.points;
  const i = pickTfPoint(points);
  await page.$eval('#tf-canvas', (el) => el.scrollIntoView({ block: 'center' }));
  const from = await page.evaluate((k) => window.fsw.tfPointPosition(k), i);
  const rect = await canvasRect(page, 'tf-canvas');
  const dy = (points[i].alpha > 0.5 ? 0.6 : -0.6) * (rect.h - 26);
  await scriptedDrag(page, from, { x: from.x, y: from.y + dy }, 400);
  const after = (await hook(page, () => window.fsw.state)).tf.points;
  check(after.length === points.length, `the drag added or removed points: ${points.length} -> ${after.length}`);
  check(Math.abs(after[i].alpha - points[i].alpha) > 0.2,
    `point ${i}'s alpha did not follow the drag: ${points[i].alpha} -> ${after[i].alpha}`);
  await waitInPage(page, 'a frame of the new transfer function', (s) => window.fsw.last.seq > s,
    seq0, 10000);
  await waitForQuality(page, await lastSeq(page), config.qualityTimeoutMs).catch(() => null);
  await snapshot(page, 'afterTf');
  const diff = await snapshotDiff(page, 'beforeTf', 'afterTf');
  await screenshot(page, '04-after-tf-edit.png');
  summary.tfImageDiff = round(diff, 2);
  check(diff !== null && diff > 0.5, `the image did not change: mean abs difference ${diff}`);
  return { point: i, alpha: [round(points[i].alpha, 3), round(after[i].alpha, 3)], diff: summary.tfImageDiff };
}

// A smaller window: frames of the canvas's new size (clamped to >= 16), then back.
async function resizeFollows(page) {
  const sizes = [{ w: 300, h: 200 }, { w: 8, h: 8 }, config.size];
  const got = [];
  for (const size of sizes) {
    await fitViewport(page, size).catch(() => {});  // 8x8 cannot be reached exactly
    const r = await canvasRect(page, 'view');
    const want = { w: Math.max(16, Math.round(r.w)), h: Math.max(16, Math.round(r.h)) };
    const frame = await waitInPage(page, `a ${want.w}x${want.h} frame`, (w) => {
      const last = window.fsw.last;
      const c = document.getElementById('view');
      return last && last.width === w.w && last.height === w.h && c.width === w.w &&
        c.height === w.h ? last : null;
    }, want, 10000);
    got.push(`${frame.width}x${frame.height}`);
  }
  return { sizes: got };
}

async function socketRefusals() {
  const target = new URL(config.url);
  const token = target.searchParams.get('token');
  const own = `http://${target.host}`;
  const cases = [
    { name: 'no token', want: 403, opts: { origin: own } },
    { name: 'wrong token', want: 403, opts: { token: token.replace(/.$/, (ch) => (ch === '0' ? '1' : '0')), origin: own } },
    { name: 'foreign Origin', want: 403, opts: { token, origin: 'http://evil.example' } },
    { name: 'foreign Host (DNS rebinding)', want: 403,
      opts: { token, origin: `http://evil.example:${target.port}`, host: `evil.example:${target.port}` } },
    { name: 'right token and Origin', want: 101, opts: { token, origin: own } },
  ];
  const got = {};
  const status = (opts) => upgradeStatus(target, opts).catch((err) => `error: ${err.message}`);
  for (const c of cases) {
    got[c.name] = await status(c.opts);
  }
  // Reported, not asserted: a client that sends no Origin (not a browser).
  got['no Origin (not asserted)'] = await status({ token });
  summary.upgrade = got;
  const wrong = cases.filter((c) => got[c.name] !== c.want)
    .map((c) => `${c.name}: ${got[c.name]} (expected ${c.want})`);
  check(wrong.length === 0, wrong.join('; '));
  return got;
}

function badMessages() {
  const points = [];
  for (let i = 0; i < 300; i++) {
    points.push({ x: i / 299, rgb: [1, 1, 1], alpha: i / 299 });
  }
  return [
    ['not JSON', '{not json'],
    ['azimuth "nan"', '{"type":"view","azimuth":"nan"}'],
    ['azimuth 1e999 (Inf)', '{"type":"view","azimuth":1e999}'],
    ['image 100000x100000', '{"type":"view","width":100000,"height":100000}'],
    ['zoom 0', '{"type":"view","zoom":0}'],
    ['unknown type', '{"type":"explode"}'],
    ['unknown field', '{"type":"view","azimut":10}'],
    ['fast method fourier', '{"type":"settings","fast":"fourier"}'],
    ['tf with 300 points', JSON.stringify({ type: 'tf', points })],
    ['tf unsorted', JSON.stringify({ type: 'tf', points: [points[10], points[5]] })],
    ['not an object', '[1,2,3]'],
  ];
}

async function malformedMessages(page) {
  const failures = [];
  let azimuth = (await hook(page, () => window.fsw.state)).view.azimuth;
  for (const [name, text] of badMessages()) {
    const errors = await hook(page, () => window.fswErrors.length);
    await page.evaluate((t) => window.fsw.socket.send(t), text);
    try {
      await waitInPage(page, `an error for ${name}`, (n) => window.fswErrors.length > n, errors, 5000);
    } catch (err) {
      failures.push(`${name}: no error message`);
    }
    azimuth = azimuth >= 170 ? -170 : azimuth + 7;
    const seq = await lastSeq(page);
    await page.evaluate((a) => window.fsw.socket.send(JSON.stringify({ type: 'view', azimuth: a })),
      azimuth);
    try {
      await waitInPage(page, `a frame after ${name}`, (w) => {
        const last = window.fsw.last;
        return last && last.seq > w.seq && Math.abs(last.azimuth - w.azimuth) < 1e-6;
      }, { seq, azimuth }, 10000);
    } catch (err) {
      failures.push(`${name}: no new frame for the next good message`);
    }
    const open = await page.evaluate(() => window.fsw.socket.readyState === WebSocket.OPEN);
    if (!open) {
      failures.push(`${name}: the socket closed`);
      break;
    }
  }
  // the page's own view again
  await page.evaluate(() => window.fsw.socket.send(JSON.stringify({ type: 'view', ...window.fsw.state.view })));
  const errors = await hook(page, () => window.fswErrors.slice(-3));
  check(failures.length === 0, failures.join('; '));
  return { messages: badMessages().length, lastErrors: errors };
}

// ------------------------------------------------------------------ main

async function run() {
  check(config.url, 'FSW_URL is not set (run through run.sh)');
  check(['classic', 'preintegrated'].includes(config.fast), `FSW_FAST is "${config.fast}"`);
  fs.mkdirSync(config.outDir, { recursive: true });
  summary.url = config.url.replace(/token=[^&]*/, 'token=…');
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'fsw-chromium-'));
  const state = { pageErrors: [], consoleErrors: [], csp: null };
  const browser = await puppeteer.launch({
    executablePath: config.chromium,
    headless: !config.headful,
    userDataDir,
    args: CHROMIUM_ARGS,
    defaultViewport: null,
  });
  try {
    summary.browser = await browser.version();
    let page = null;
    const opened = await step('open the page', async () => {
      page = await openPage(browser, state);
      return { csp: state.csp };
    });
    const first = opened && await step('first frame painted and not blank', () => firstFrame(page));
    if (first) {
      const initialSettings = (await hook(page, () => window.fsw.state)).settings;
      await step('drag rotates (image, azimuth, fps)', () => dragRotates(page));
      await step('quality frame after the drag (png, progress 100%)', () => qualityFrame(page));
      await step('save PNG downloads the quality frame', () => savePng(page, browser));
      await step(`input during refinement paints a fast frame within ${config.cancelMs} ms`,
        () => cancellation(page, initialSettings));
      await step('dragging a transfer-function point changes the image', () => tfEdit(page));
      await step('malformed messages get errors, the next good one renders', () => malformedMessages(page));
      await step('frames follow the canvas size', () => resizeFollows(page));
    }
    await step('WebSocket upgrade: 403 without token / foreign Origin or Host, 101 with both right',
      () => socketRefusals());
    await step('no page errors and no CSP violations', () => {
      summary.consoleErrors = state.consoleErrors;
      const csp = state.consoleErrors.filter((t) => /Content Security Policy|Refused to/i.test(t));
      check(state.pageErrors.length === 0, `page errors: ${state.pageErrors.join(' | ')}`);
      check(csp.length === 0, `CSP violations: ${csp.join(' | ')}`);
      return { consoleErrors: state.consoleErrors.length };
    });
    if (page) {
      summary.serverErrors = await hook(page, () => window.fswErrors.length).catch(() => null);
    }
  } finally {
    await browser.close().catch(() => {});
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
}

async function main() {
  const watchdog = setTimeout(() => {
    console.log(`FAIL the test did not finish within ${config.watchdogMs / 1000} s`);
    process.exit(1);
  }, config.watchdogMs);
  try {
    await run();
  } catch (err) {
    results.push({ step: 'setup', ok: false, message: (err && err.stack) || String(err) });
    console.log(`FAIL setup: ${(err && err.stack) || err}`);
  }
  clearTimeout(watchdog);
  const failed = results.filter((r) => !r.ok);
  summary.passed = failed.length === 0;
  summary.results = results;
  const text = JSON.stringify(summary, null, 2);
  try {
    fs.mkdirSync(config.outDir, { recursive: true });
    fs.writeFileSync(path.join(config.outDir, 'viewer-measurements.json'), text + '\n');
  } catch (err) {
    console.log(`cannot write the summary: ${err.message}`);
  }
  console.log(text);
  console.log(failed.length === 0 ? 'PASS' : `FAILED: ${failed.map((r) => r.step).join('; ')}`);
  process.exit(failed.length === 0 ? 0 : 1);
}

main();
