// End-to-end test of the built page (dist/) in Debian's Chromium, driven by playwright-core.
//
//   node web/e2e.mjs            (after `bash web/build.sh` and `cargo build --release -p measbot-cli`)
//
// Checks: first frame drawn, the plots show their traces, window.measbot.snapshot() equals
// `measbot-cli analyse --format json` for the same state, a shared link is restored, a bad link
// applies its valid parts and names each bad one, set() changes the results and refuses bad
// input, the report and a plot's PNG download (the report opened in Chromium), and a browser
// without WebGL2 gets a message.
// Prints (never asserts) the timings a student feels, in software WebGL (SwiftShader) at 1440×900
// with every panel open: time to first frame; over a sweep of 50 slider changes, set()'s time plus
// the CPU time of the next drawn frame (window.measbot.frameMs); and the wall time of set() plus
// the next three frames minus three idle frames. Against this machine's own limit (issue 18 §4): a
// bare WebGL2 canvas of the same size (web/bare.html) clearing and presenting every frame, and the
// same canvas drawing, egui_glow's way, as many vertices, indices, draw calls and covered pixels as
// measbot's own frame hands WebGL (counted from its WebGL calls during a short drag), beside measbot
// while the spring slider is dragged (one change per frame): the frame intervals, their ratios, and
// change → screen against one bare frame + 8 ms. Saves screenshots at 1440×900,
// 1280×720, 390×844.
import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..');
const dist = path.join(root, 'dist');
const cli = process.env.MEASBOT_CLI || path.join(root, 'target', 'release', 'measbot-cli');
const shots = path.join(here, 'screenshots');
fs.mkdirSync(shots, { recursive: true });

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) { passed++; console.log(`ok    ${name}`); }
  else { failed++; console.log(`FAIL  ${name} ${detail}`); }
}

// --- a static server for dist/ on loopback
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm', '.png': 'image/png', '.css': 'text/css', '.svg': 'image/svg+xml' };
const server = http.createServer((req, res) => {
  const p = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  // the bare WebGL2 canvas (the machine's own frame limit) is served from web/, the rest from dist/
  const file = p === '/bare.html' ? path.join(here, 'bare.html') : path.join(dist, p === '/' ? 'index.html' : p);
  if (!(file.startsWith(dist) || file === path.join(here, 'bare.html')) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise(r => server.listen(0, '127.0.0.1', r));
const origin = `http://127.0.0.1:${server.address().port}`;
const base = `${origin}/index.html${process.env.MEASBOT_QUERY || ""}`;

// --- minimal PNG decoder (8-bit RGB/RGBA, non-interlaced) to look at the pixels
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, ctype = 0; const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos); const type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') { width = data.readUInt32BE(0); height = data.readUInt32BE(4); ctype = data[9]; }
    if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const bpp = ctype === 6 ? 4 : 3; const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * bpp; const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)]; const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= bpp ? out[y * stride + x - bpp] : 0; const b = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = x >= bpp && y > 0 ? out[(y - 1) * stride + x - bpp] : 0;
      let v = src[x];
      if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      out[y * stride + x] = v & 255;
    }
  }
  return { width, height, bpp, data: out };
}
// Bands of rows holding pixels of the live trace colour (LIVE_COLOUR in src/ui/plots.rs,
// rgb(60, 130, 220); within 60 of it summed over R, G, B), split where 5 or more rows have none:
// each band's number of distinct columns and the trace's mean row in its leftmost and rightmost
// tenth. The same search as tests/ui.rs::trace_bands on the software-rendered frame.
const LIVE = [60, 130, 220];
function traceBands(png) {
  const near = (i) => Math.abs(png.data[i] - LIVE[0]) + Math.abs(png.data[i + 1] - LIVE[1]) + Math.abs(png.data[i + 2] - LIVE[2]) < 60;
  const bands = [];
  let cols = null, top = -1, last = -1;
  const close = () => {
    const xs = [...cols.keys()].sort((a, b) => a - b);
    const lo = xs[0], hi = xs[xs.length - 1], tenth = Math.max(1, Math.floor((hi - lo) / 10));
    const mean = (from, to) => {
      let s = 0, n = 0;
      for (const x of xs) if (x >= from && x <= to) { const [a, b] = cols.get(x); s += a; n += b; }
      return s / n;
    };
    bands.push({ top, bottom: last, columns: xs.length, leftRow: mean(lo, lo + tenth), rightRow: mean(hi - tenth, hi) });
  };
  for (let y = 0; y < png.height; y++) {
    const xs = [];
    for (let x = 0; x < png.width; x++) if (near((y * png.width + x) * png.bpp)) xs.push(x);
    if (xs.length === 0) continue;
    if (top < 0) { top = y; cols = new Map(); }
    else if (y - last > 5) { close(); top = y; cols = new Map(); }
    last = y;
    for (const x of xs) { const e = cols.get(x) || [0, 0]; e[0] += y; e[1] += 1; cols.set(x, e); }
  }
  if (top >= 0) close();
  return bands;
}
// The plots carry their traces: two bands (arm position, spring force) that cross most of the plot
// width, and the arm-position trace climbs from left to right as the arm does after the step.
// Fails on a blank page, on plots drawn without data and on a plot drawn upside down.
function tracesDrawn(png) {
  const bands = traceBands(png);
  const wide = bands.filter(b => b.columns >= 0.3 * png.width);
  const arm = wide[0];
  const ok = wide.length >= 2 && arm.rightRow < arm.leftRow - 0.3 * (arm.bottom - arm.top);
  const text = bands.map(b => `rows ${b.top}–${b.bottom}: ${b.columns} columns, left row ${b.leftRow.toFixed(0)}, right row ${b.rightRow.toFixed(0)}`).join('; ');
  return { ok, text: text || 'no trace-coloured pixels' };
}

const rel = (a, b) => Math.abs(a - b) / Math.max(Math.abs(b), 1e-300);
function compareWithCli(snap, args, label) {
  const cliJson = JSON.parse(execFileSync(cli, ['analyse', '--format', 'json', ...args], { maxBuffer: 64 << 20 }).toString());
  let worst = 0, problems = [];
  const num = (a, b, what) => { if (a === null && b === null) return; const r = rel(a, b); worst = Math.max(worst, r); if (!(r < 1e-9)) problems.push(`${what}: ${a} vs ${b}`); };
  if (snap.modes.length !== cliJson.modes.length) problems.push(`modes: ${snap.modes.length} vs ${cliJson.modes.length}`);
  snap.modes.forEach((m, i) => { for (const k of ['frequency_hz', 'damping_ratio', 'damped_frequency_hz']) num(m[k], cliJson.modes[i]?.[k], `modes[${i}].${k}`); });
  for (const k of ['electrical_s', 'mechanical_s']) num(snap.time_constants[k], cliJson.time_constants[k], `time_constants.${k}`);
  snap.limits.forEach((l, i) => {
    const c = cliJson.limits[i];
    if (l.key !== c.key || l.exceeded !== c.exceeded) problems.push(`limits[${i}] ${l.key}/${c.key} ${l.exceeded}/${c.exceeded}`);
    num(l.extreme_value, c.extreme_value, `limits.${l.key}.extreme_value`);
    if (l.first_time_s !== null || c.first_time_s !== null) num(l.first_time_s, c.first_time_s, `limits.${l.key}.first_time_s`);
  });
  for (const [k, v] of Object.entries(cliJson.last)) num(snap.last[k], v, `last.${k}`);
  for (const [k, v] of Object.entries(cliJson.params)) num(snap.params[k], v, `params.${k}`);
  check(`snapshot() equals measbot-cli analyse (${label}); worst relative difference ${worst.toExponential(2)}`, problems.length === 0, problems.slice(0, 5).join('; '));
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--use-angle=swiftshader'],
});
const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
// the size of each texture the page uploads (texImage2D is called rarely: at start and when egui's
// font atlas grows), so that the geometry count below knows the atlas measbot draws from
await page.addInitScript(() => {
  const P = WebGL2RenderingContext.prototype, texImage2D = P.texImage2D, sizes = new WeakMap();
  window.__e2eTextureSizes = sizes;
  P.texImage2D = function (target, level, internalformat, w, h, ...rest) {
    if (target === this.TEXTURE_2D && level === 0 && rest.length >= 4) {
      const t = this.getParameter(this.TEXTURE_BINDING_2D);
      if (t) sizes.set(t, [w, h]);
    }
    return texImage2D.call(this, target, level, internalformat, w, h, ...rest);
  };
});
const errors = [];
page.on('pageerror', e => errors.push(String(e)));
page.on('console', m => { if (m.type() === 'error') errors.push(m.text()); });

async function open(fragment) {
  await page.goto(`${base}#${fragment}`);
  await page.waitForFunction(() => window.measbot && window.measbot.firstFrameMs > 0, null, { timeout: 240_000 });
  // a few more frames
  await page.waitForTimeout(1500);
}
const snapshot = async () => JSON.parse(await page.evaluate(() => window.measbot.snapshot()));

try {
  const t0 = Date.now();
  await open('');
  const firstFrame = await page.evaluate(() => window.measbot.firstFrameMs);
  console.log(`time to first frame: ${firstFrame.toFixed(0)} ms after navigation start (target ≤ 1500 ms; ${Date.now() - t0} ms wall incl. load)`);
  const hidden = await page.evaluate(() => document.getElementById('loading').hidden && document.getElementById('error').hidden);
  check('loading indicator gone, no error shown', hidden);
  const shot = await page.screenshot({ path: path.join(shots, 'robot-current-step.png') });
  const png = decodePng(shot);
  const traces = tracesDrawn(png);
  check(`the plots show their traces in ${png.width}×${png.height}`, traces.ok, traces.text);

  let snap = await snapshot();
  check('default scenario is robot-current-step', snap.scenario === 'robot-current-step');
  check('a fresh page opens the Lab guide (a new student starts there)', /(^|&)mode=lab(&|$)/.test(snap.fragment), snap.fragment);
  check('snapshot() carries the Task 12 sensitivities the panel shows, the arm spring damping first',
    snap.sensitivity.length > 10 && snap.sensitivity[0].key === 'arm.spring_damping', JSON.stringify(snap.sensitivity.slice(0, 2)));
  compareWithCli(snap, ['--scenario', 'robot-current-step'], 'defaults');

  const link = 'scenario=robot-current-step&arm.spring_stiffness=30000&fidelity.belt=rigid';
  await open(link);
  snap = await snapshot();
  check('shared link restored (parameter and fidelity)', snap.params['arm.spring_stiffness'] === 30000 && snap.fidelity['fidelity.belt'] === 'rigid', JSON.stringify(snap.fidelity));
  compareWithCli(snap, ['--scenario', 'robot-current-step', '--set', 'arm.spring_stiffness=30000', '--set', 'fidelity.belt=rigid'], 'shared link');

  // a link with two good and two bad parts: the good ones apply, the bad ones keep their defaults
  // and the message names each of them (AppState::from_fragment: "link: ignored 2 parts: …")
  const bad = 'scenario=robot-current-step&arm.friction=100&arm.mass=-5&fidelity.belt=rigid&colour=red';
  await open(bad);
  snap = await snapshot();
  check('bad link: its valid parts apply', snap.params['arm.friction'] === 100 && snap.fidelity['fidelity.belt'] === 'rigid',
    `arm.friction=${snap.params['arm.friction']} fidelity.belt=${snap.fidelity['fidelity.belt']}`);
  check('bad link: what it could not apply keeps its default', snap.params['arm.mass'] === 5.5, `arm.mass=${snap.params['arm.mass']}`);
  const linkNotice = Array.isArray(snap.notices) ? snap.notices.find(n => /^link: ignored/.test(n)) : undefined;
  check('bad link: the message names each ignored part',
    typeof linkNotice === 'string' && /ignored 2 parts/.test(linkNotice) && /arm\.mass/.test(linkNotice) && /colour/.test(linkNotice),
    Array.isArray(snap.notices) ? JSON.stringify(snap.notices) : 'snapshot() carries no notices');

  await open('scenario=robot-current-step');
  const before = (await snapshot()).modes[0].damping_ratio;
  const r = await page.evaluate(() => window.measbot.set('arm.friction', 100));
  const after = await snapshot();
  check('set() applies and re-simulates', r.ok === true && after.params['arm.friction'] === 100 && after.modes[0].damping_ratio > before, JSON.stringify(r));
  compareWithCli(after, ['--scenario', 'robot-current-step', '--set', 'arm.friction=100'], 'after set()');
  await page.waitForTimeout(800);
  const hash = await page.evaluate(() => location.hash);
  check('the address bar follows the change once it rests (a reload keeps it)', /arm\.friction=100/.test(hash), hash);
  const refused = await page.evaluate(() => window.measbot.set('arm.mass', -1));
  check('set() refuses a bad value with a message', refused.ok === false && /arm\.mass/.test(refused.error) && /allowed/.test(refused.error), JSON.stringify(refused));
  const unknown = await page.evaluate(() => window.measbot.set('arm.colour', 3));
  check('set() refuses an unknown key', unknown.ok === false && /unknown/.test(unknown.error));

  // what a change costs a student dragging a slider, with every panel open
  await page.evaluate(() => window.measbot.openAllPanels());
  await page.waitForTimeout(1000);
  await page.screenshot({ path: path.join(shots, 'all-panels-open.png') });
  const sweep = await page.evaluate(async () => {
    const frame = () => new Promise(r => requestAnimationFrame(() => r(performance.now())));
    const m = window.measbot;
    const latency = [], setMs = [], frameMs = [], simMs = [];
    for (let i = 0; i < 50; i++) {
      await frame(); await frame();
      const f0 = m.frames;
      const t = performance.now();
      m.set('arm.spring_stiffness', 40000 + 1000 * i);
      const s = performance.now() - t;
      // the frame that draws the change is f0 + 1; its CPU time is reported one frame later
      let waited = 0;
      while (!(m.frameMsOf >= f0 + 1) && waited++ < 120) await frame();
      const f = m.frameMsOf === f0 + 1 ? m.frameMs : NaN;
      setMs.push(s); frameMs.push(f); latency.push(s + f);
      simMs.push(JSON.parse(m.snapshot()).simulate_ms);
    }
    // wall time: set() plus the next three frames, minus three idle frames
    const wall = [];
    for (let i = 0; i < 15; i++) {
      await frame(); await frame();
      let t = await frame();
      await frame(); await frame(); await frame();
      const idle = performance.now() - t;
      await frame();
      t = performance.now();
      m.set('arm.spring_stiffness', 60000 + 1000 * i);
      await frame(); await frame(); await frame();
      wall.push(performance.now() - t - idle);
    }
    return { latency, setMs, frameMs, wall, simMs };
  });
  const stats = (xs) => { const v = xs.filter(Number.isFinite).sort((a, b) => a - b); return { n: v.length, median: v[Math.floor(v.length / 2)], max: v[v.length - 1], min: v[0], mean: v.reduce((a, b) => a + b, 0) / v.length }; };
  const L = stats(sweep.latency), S = stats(sweep.setMs), F = stats(sweep.frameMs), W = stats(sweep.wall), M = stats(sweep.simMs);
  console.log(`slider sweep, 50 changes, every panel open, 1440×900 software WebGL: change → end of next frame (set() + frameMs) median ${L.median.toFixed(1)} ms, max ${L.max.toFixed(1)} ms (target median ≤ 8, max ≤ 16); set() median ${S.median.toFixed(1)} ms (simulation ${M.median.toFixed(1)} ms, the rest analyses), frame CPU median ${F.median.toFixed(1)} ms, max ${F.max.toFixed(1)} ms (${F.n} of 50 frames timed)`);
  console.log(`wall time of set() + next 3 frames − 3 idle frames: median ${W.median.toFixed(1)} ms, max ${W.max.toFixed(1)} ms over ${W.n} changes (at 60 fps at most one frame, ≤ 17 ms)`);
  check('every change of the sweep was drawn and timed', F.n === 50, `${F.n} of 50`);

  // Live speed against this machine's own limit (issue 18 §4), in this same Chromium run: a bare
  // WebGL2 canvas of the same size that clears and presents every frame (web/bare.html); the same
  // canvas drawing measbot's amount of geometry the way egui_glow draws it (bare.html?vertices=…);
  // then measbot with every panel open while the spring slider is dragged, one change per frame.
  // What measbot's frame hands WebGL while dragging: its WebGL calls are wrapped for 24 frames of a
  // drag (then unwrapped) and counted per frame (a frame starts at its clear): draw calls, indices,
  // vertices (egui's vertex is 20 bytes), the pixels its triangles cover, and the atlas it samples.
  const geo = await page.evaluate(async () => {
    const P = WebGL2RenderingContext.prototype;
    const orig = { bufferData: P.bufferData, drawElements: P.drawElements, clear: P.clear, bindTexture: P.bindTexture, uniform2f: P.uniform2f };
    const frames = []; let cur = null, verts = null, idx = null, tex = null, screen = null, bw = 0;
    P.clear = function (...a) { cur = { draws: 0, vertices: 0, indices: 0, area: 0, big: 0, byTex: new Map() }; frames.push(cur); bw = this.drawingBufferWidth; return orig.clear.apply(this, a); };
    P.bindTexture = function (t, x) { if (t === this.TEXTURE_2D) tex = x; return orig.bindTexture.call(this, t, x); };
    P.uniform2f = function (l, x, y) { screen = x; return orig.uniform2f.call(this, l, x, y); };
    P.bufferData = function (target, data, ...rest) {
      if (cur && data && data.buffer) {
        const copy = new Uint8Array(data.buffer, data.byteOffset, data.byteLength).slice();
        if (target === this.ARRAY_BUFFER) { verts = new Float32Array(copy.buffer); cur.vertices += copy.byteLength / 20; }
        else if (target === this.ELEMENT_ARRAY_BUFFER) idx = new Uint32Array(copy.buffer);
      }
      return orig.bufferData.call(this, target, data, ...rest);
    };
    P.drawElements = function (mode, count, type, offset) {
      if (cur && verts && idx && type === this.UNSIGNED_INT) {
        const s2 = screen ? (bw / screen) ** 2 : 1; // points → pixels
        let area = 0, big = 0;
        for (let i = 0; i + 2 < count; i += 3) {
          const a = idx[i] * 5, b = idx[i + 1] * 5, c = idx[i + 2] * 5;
          const A = Math.abs((verts[b] - verts[a]) * (verts[c + 1] - verts[a + 1]) - (verts[c] - verts[a]) * (verts[b + 1] - verts[a + 1])) / 2 * s2;
          area += A; if (A >= 400) big += A;
        }
        cur.draws++; cur.indices += count; cur.area += area; cur.big += big;
        const size = (tex && window.__e2eTextureSizes.get(tex)) || [0, 0];
        const k = size.join('x'); cur.byTex.set(k, (cur.byTex.get(k) || 0) + count);
      }
      return orig.drawElements.call(this, mode, count, type, offset);
    };
    const m = window.measbot;
    const frame = () => new Promise(r => requestAnimationFrame(r));
    try {
      for (let k = 0; k < 24; k++) { m.set('arm.spring_stiffness', 40000 + 250 * k); await frame(); }
      await frame();
    } finally { Object.assign(P, orig); }
    const done = frames.slice(2, -1).filter(f => f.draws > 0);
    const med = (key) => { const v = done.map(f => f[key]).sort((a, b) => a - b); return v[Math.floor(v.length / 2)]; };
    const atlas = done.length ? [...done[0].byTex.entries()].sort((a, b) => b[1] - a[1])[0][0] : '';
    return { n: done.length, draws: med('draws'), vertices: med('vertices'), indices: med('indices'), area: Math.round(med('area')), big: Math.round(med('big')), atlas };
  });
  const geoOk = geo.n >= 10 && geo.vertices > 0 && geo.indices > 0 && /^[1-9][0-9]*x[1-9][0-9]*$/.test(geo.atlas);
  const bareInterval = async (query) => {
    const bare = await browser.newPage({ viewport: { width: 1440, height: 900 } });
    await bare.goto(`${origin}/bare.html${query}`);
    await bare.waitForFunction(() => window.bare && window.bare.frames > 10, null, { timeout: 60_000 });
    const ok = await bare.evaluate(() => window.bare.ok);
    const intervals = await bare.evaluate(() => window.bare.intervals(180));
    const geometry = await bare.evaluate(() => window.bare.geometry || (window.bare.error ? { error: window.bare.error } : null));
    await bare.close();
    return { ok, intervals, geometry };
  };
  const { ok: bareOk, intervals: bareIntervals } = await bareInterval('');
  check('the bare WebGL2 canvas runs (software WebGL2 context created)', bareOk === true);
  // measbot's counts if they were read, else the issue's 20 000 vertices
  const equalQuery = geoOk
    ? `?vertices=${geo.vertices}&indices=${geo.indices}&draws=${geo.draws}&area=${geo.area}&big=${geo.big}&atlas=${geo.atlas}&textured=1`
    : '?vertices=20000&textured=1';
  const equal = await bareInterval(equalQuery);
  const drag = await page.evaluate(async () => {
    const m = window.measbot;
    const frame = () => new Promise(r => requestAnimationFrame(r));
    for (let i = 0; i < 10; i++) await frame();
    // every animation frame: one set() (what a slider drag does: one new value per frame); a
    // change is on the screen once the app has drawn a frame after it: its latency runs from
    // set() to the first animation frame that starts after that frame was painted
    const stamps = [], latency = [], pending = [];
    const changes = 150;
    let k = 0;
    await new Promise(done => {
      const tick = (ts) => {
        const now = performance.now();
        while (pending.length && m.frames > pending[0].f0) latency.push(now - pending.shift().t);
        stamps.push(ts);
        if (k < changes) {
          const f0 = m.frames, t = performance.now();
          m.set('arm.spring_stiffness', 40000 + 250 * (k % 120));
          pending.push({ f0, t });
          k++;
          requestAnimationFrame(tick);
        } else if (pending.length && stamps.length < changes + 60) {
          requestAnimationFrame(tick);
        } else {
          done();
        }
      };
      requestAnimationFrame(tick);
    });
    const intervals = [];
    // the intervals while changes were being made (the first few frames of the drag skipped)
    for (let i = 5; i < Math.min(stamps.length, changes); i++) intervals.push(stamps[i] - stamps[i - 1]);
    return { intervals, latency, undrawn: pending.length };
  });
  const B = stats(bareIntervals), E = stats(equal.intervals), D = stats(drag.intervals), C = stats(drag.latency);
  const ratio = D.median / B.median, ratioEqual = D.median / E.median;
  const g = equal.geometry || {};
  const latencyBudget = B.median + 8;
  const fps = (ms) => (1000 / ms).toFixed(0);
  console.log('live speed against this machine (same Chromium run, 1440×900, software WebGL2):');
  console.log(`  machine load average (1 min) ${os.loadavg()[0].toFixed(2)} on ${os.cpus().length} cores (a shared machine: the three figures below are taken one after the other)`);
  console.log(`  measbot's frame while dragging, counted from its WebGL calls (median of ${geo.n} frames): ${geo.draws} draw calls, ${geo.vertices} vertices, ${geo.indices} indices (${Math.round(geo.indices / 3)} triangles), triangles covering ${geo.area} px² (${(geo.area / (1440 * 900)).toFixed(2)}× the canvas; ${geo.big} px² in triangles ≥ 400 px²), font atlas ${geo.atlas}${geoOk ? '' : ' — not read: the equal-geometry canvas uses 20 000 vertices'}`);
  console.log(`  bare WebGL2 canvas, clear + present: frame interval median ${B.median.toFixed(1)} ms (${fps(B.median)} fps; mean ${B.mean.toFixed(1)} ms), max ${B.max.toFixed(1)} ms over ${B.n} frames`);
  console.log(`  bare WebGL2 canvas drawing measbot's geometry egui_glow's way (${g.draws} draws of ${g.vertices} vertices, ${g.indices} indices: ${g.big} panel quads covering ${g.bigArea} px², ${g.glyphs} glyph quads ${g.glyphSize && g.glyphSize.join('×')} px textured from a ${g.atlas && g.atlas.join('×')} RGBA atlas, ${g.rects} 1-px-feathered rects; ${g.area} px² = ${g.overdraw}× the canvas; premultiplied alpha, egui's shaders, bufferData every frame${g.error ? `; NOT DRAWN: ${g.error}` : ''}): frame interval median ${E.median.toFixed(1)} ms (${fps(E.median)} fps; mean ${E.mean.toFixed(1)} ms), max ${E.max.toFixed(1)} ms over ${E.n} frames`);
  console.log(`  measbot dragging the spring slider (every panel open, one change per frame): frame interval median ${D.median.toFixed(1)} ms (${fps(D.median)} fps; mean ${D.mean.toFixed(1)} ms), max ${D.max.toFixed(1)} ms over ${D.n} frames: ${ratio.toFixed(2)}× the bare clear + present frame (target ≤ 1.25×), ${ratioEqual.toFixed(2)}× the bare frame drawing the same geometry`);
  console.log(`  change → screen (set() to the first frame after the one that drew it): median ${C.median.toFixed(1)} ms, max ${C.max.toFixed(1)} ms over ${C.n} changes; one bare frame + 8 ms = ${latencyBudget.toFixed(1)} ms (target: median ≤ that), ${(C.median - B.median).toFixed(1)} ms beyond one bare frame`);
  console.log(`  change → screen against the equal-geometry bare frame: ${(C.median / E.median).toFixed(2)}× it, ${(C.median - E.median).toFixed(1)} ms beyond it (one such frame + 8 ms = ${(E.median + 8).toFixed(1)} ms)`);
  check('every change of the drag reached the screen', drag.undrawn === 0 && C.n === 150, `${C.n} of 150 drawn`);
  // a gross regression bound only (the targets above are printed, not asserted: the machine is shared)
  check(`dragging stays within 6× the bare frame (${ratio.toFixed(2)}×)`, ratio < 6);
  // a moving mouse over the plots: the frames it causes
  const box = await page.evaluate(() => ({ w: innerWidth, h: innerHeight }));
  const f0 = await page.evaluate(() => window.measbot.frames);
  const hoverStart = Date.now();
  for (let i = 0; i < 30; i++) await page.mouse.move(box.w * 0.5 + 4 * i, box.h * 0.75);
  const hoverWall = Date.now() - hoverStart;
  const hoverFrames = (await page.evaluate(() => window.measbot.frames)) - f0;
  const lastHoverMs = await page.evaluate(() => window.measbot.frameMs);
  console.log(`hover: 30 mouse moves over a plot took ${hoverWall} ms wall, ${hoverFrames} frames, last frame CPU ${lastHoverMs.toFixed(1)} ms`);
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(shots, 'after-set.png') });
  for (const [w, h] of [[1280, 720], [390, 844]]) {
    await page.setViewportSize({ width: w, height: h });
    await page.waitForTimeout(800);
    await page.screenshot({ path: path.join(shots, `viewport-${w}x${h}.png`) });
  }
  await page.setViewportSize({ width: 1440, height: 900 });

  // figures and report: a mark from the link and one by the scripting API (the plots' "report"
  // boxes), the report downloaded and opened in Chromium (figures inline as SVG with their axis
  // labels, the changed parameter), and a plot's PNG drawn by the browser from its SVG
  await open('scenario=robot-current-step&arm.mass=6.5&report=plot:spring.force');
  const marked = await page.evaluate(() => window.measbot.markForReport('plot:motor.speed'));
  const [reportDl] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.evaluate(() => window.measbot.saveReport())]);
  const reportFile = path.join(shots, 'report.html');
  await reportDl.saveAs(reportFile);
  const reportPage = await browser.newPage({ viewport: { width: 1000, height: 900 } });
  await reportPage.goto(`file://${reportFile}`);
  const rep = await reportPage.evaluate(() => ({
    svgs: document.querySelectorAll('figure > svg').length,
    labels: [...document.querySelectorAll('svg text')].map(t => t.textContent),
    text: document.body.innerText,
  }));
  // a picture for people (the checks below read the page): a long report can exceed what one
  // full-page capture of software Chromium takes, then the first screen is kept instead
  await reportPage.screenshot({ path: path.join(shots, 'report.png'), fullPage: true }).catch(async e => {
    console.log(`note  report.png: the full-page capture failed (${String(e.message).split('\n')[0]}); the first screen instead`);
    await reportPage.screenshot({ path: path.join(shots, 'report.png') });
  });
  await reportPage.close();
  check('the report downloads and opens: the two marked figures as SVG with their axis labels, the changed parameter, the modes',
    marked === 'marked' && reportDl.suggestedFilename() === 'measbot-report-robot-current-step.html' && rep.svgs === 2 &&
    ['time [s]', 'spring.force [N]', 'motor.speed [rad/s]'].every(l => rep.labels.includes(l)) && /arm\.mass/.test(rep.text) && /f_n \[Hz\]/.test(rep.text),
    JSON.stringify({ marked, name: reportDl.suggestedFilename(), svgs: rep.svgs, labels: rep.labels.slice(0, 6) }));
  const [pngDl] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.evaluate(() => window.measbot.exportFigure('plot:arm.position', 'png'))]);
  const pngBuf = fs.readFileSync(await pngDl.path());
  const fig = decodePng(pngBuf);
  const colours = new Set();
  for (let i = 0; i < fig.data.length; i += fig.bpp * 7) colours.add((fig.data[i] << 16) | (fig.data[i + 1] << 8) | fig.data[i + 2]);
  check('a plot exports as PNG: PNG signature, twice the figure size, not one colour',
    pngBuf.subarray(0, 8).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a])) && fig.width === 1600 && fig.height === 840 && colours.size > 20,
    `${pngDl.suggestedFilename()}: ${fig.width}×${fig.height}, ${colours.size} colours sampled`);

  // the workbench: the robot as a Modelica file (measbot-cli's export of robot-current-step,
  // 10 s at 1 ms), opened, checked, composed and simulated in the page; a 50-component file
  // opened; a parameter changed as the field does; the autosave survives a reload
  const robotMo = execFileSync(cli, ['export', '--scenario', 'robot-current-step', '--format', 'modelica'], { encoding: 'utf8' });
  const chain = (n) => {
    const lines = ['package Chain', '  model Chain50', '    Modelica.Mechanics.Translational.Components.Fixed fixed;'];
    const eqs = [];
    let prev = 'fixed.flange';
    for (let k = 1; k <= n; k++) {
      lines.push(`    Modelica.Mechanics.Translational.Components.Spring spring${k}(c = ${1000 * k});`);
      lines.push(`    Modelica.Mechanics.Translational.Components.Mass mass${k}(m = ${0.1 * k});`);
      eqs.push(`    connect(${prev}, spring${k}.flange_a);`, `    connect(spring${k}.flange_b, mass${k}.flange_a);`);
      prev = `mass${k}.flange_b`;
    }
    lines.push('    Modelica.Mechanics.Translational.Sources.ConstantForce force(f_constant = 10);');
    eqs.push(`    connect(${prev}, force.flange);`);
    return [...lines, '  equation', ...eqs, '  annotation(experiment(StopTime = 1, Interval = 0.001));', '  end Chain50;', 'end Chain;', ''].join('\n');
  };
  const wbResult = await page.evaluate(async ({ robotMo, chainMo }) => {
    const m = window.measbot;
    const frame = () => new Promise(r => requestAnimationFrame(() => r()));
    JSON.parse(m.setMode('workbench'));
    await frame(); await frame();
    const robot = JSON.parse(m.openModel(robotMo));
    const updates = [];
    let last = robot;
    for (let i = 0; i < 20; i++) {
      last = JSON.parse(m.setModelParam('arm', 'm', 5.0 + 0.05 * i));
      updates.push(last.update_ms);
    }
    const chainOpens = [];
    let chainSnap = null;
    for (let i = 0; i < 5; i++) {
      chainSnap = JSON.parse(m.openModel(chainMo));
      chainOpens.push(chainSnap.open_ms);
    }
    const back = JSON.parse(m.openModel(robotMo));
    await frame(); await frame();
    return { robot, last, updates, chainOpens, chainSnap, back };
  }, { robotMo, chainMo: chain(24) });
  check('the workbench opens the exported robot, checks it and simulates it',
    wbResult.robot.ok === true && wbResult.robot.components.length >= 20 && wbResult.robot.states.length === 8,
    JSON.stringify(wbResult.robot).slice(0, 300));
  check('a changed arm mass in the workbench re-simulates', wbResult.last.ok === true && wbResult.last.revision > wbResult.robot.revision, JSON.stringify(wbResult.last).slice(0, 200));
  check('a 50-component file opens and checks', wbResult.chainSnap.ok === true && wbResult.chainSnap.components.length === 50,
    JSON.stringify(wbResult.chainSnap).slice(0, 300));
  const U = stats(wbResult.updates), O = stats(wbResult.chainOpens);
  console.log(`workbench: the user-built robot (${wbResult.robot.components.length} components, 10 s at 1 ms): check + compose + simulate after a parameter change median ${U.median.toFixed(1)} ms, max ${U.max.toFixed(1)} ms over ${U.n} changes (target ≤ 5 ms); first open ${wbResult.robot.open_ms.toFixed(1)} ms + ${wbResult.robot.update_ms.toFixed(1)} ms`);
  console.log(`workbench: opening a 50-component file (text → checked document) median ${O.median.toFixed(1)} ms, max ${O.max.toFixed(1)} ms over ${O.n} opens (target ≤ 50 ms); its check + simulation ${wbResult.chainSnap.update_ms.toFixed(1)} ms`);
  await page.waitForTimeout(1200);
  await page.screenshot({ path: path.join(shots, 'workbench-robot.png') });

  // a reload keeps the workbench: the autosave in the browser and the mode in the link
  await page.waitForTimeout(1000);
  await page.reload();
  await page.waitForFunction(() => window.measbot && window.measbot.frames > 2, null, { timeout: 60000 });
  const restored = JSON.parse(await page.evaluate(() => window.measbot.workbench()));
  check('a reload brings the workbench model back (autosave)', restored.components.length === wbResult.back.components.length && restored.class === wbResult.back.class,
    JSON.stringify(restored).slice(0, 200));
  // the Text view as a student uses it: click "Text view", click into the editor, type an
  // equation; the model re-checks and re-simulates as the text changes (τ = L/R → 2·L/R)
  const studentRl = fs.readFileSync(path.join(root, 'crates/measbot-sim/src/compile/testdata/student_rl.mo'), 'utf8');
  const equation = 'v = R*i + L*der(i);';
  const at = studentRl.indexOf(equation);
  const textResult = await (async () => {
    const frames = (n) => page.evaluate((n) => new Promise(r => { let k = 0; const f = () => (++k >= n ? r() : requestAnimationFrame(f)); requestAnimationFrame(f); }), n);
    const opened = JSON.parse(await page.evaluate((t) => window.measbot.openModel(t), studentRl));
    await frames(3);
    const rect = async (name) => JSON.parse(await page.evaluate((n) => window.measbot.widgetRect(n), name));
    const button = await rect('Text view');
    await page.mouse.click(button.x + button.w / 2, button.y + button.h / 2);
    await frames(3);
    const editor = await rect('Modelica text');
    await page.mouse.click(editor.x + 40, editor.y + 12);
    await frames(2);
    // replace the whole text: everything before the equation pasted, the equation typed key by
    // key (with the factor 2), the rest pasted
    await page.keyboard.press('Control+A');
    await frames(1);
    // pasted as the browser pastes (a paste event with the clipboard's text: newlines kept)
    const paste = (text) => page.evaluate((t) => {
      const data = new DataTransfer();
      data.setData('text/plain', t);
      (document.activeElement || document).dispatchEvent(new ClipboardEvent('paste', { clipboardData: data, bubbles: true, cancelable: true }));
    }, text);
    await paste(studentRl.slice(0, at));
    await frames(1);
    const typed = 'v = R*i + 2*L*der(i);';
    const t0 = Date.now();
    await page.keyboard.type(typed, { delay: 15 });
    const typingMs = Date.now() - t0;
    await frames(1);
    await paste(studentRl.slice(at + equation.length));
    await frames(4);
    const after = JSON.parse(await page.evaluate(() => window.measbot.workbench()));
    return { opened, after, typingMs, editor, button, typed };
  })();
  const tauL = 3.39e-3 / 1.15;
  const tauOf = (snap) => (snap.time_constants_s || [])[0];
  check('the student RL file opens from text: τ = L/R', textResult.opened.ok === true && Math.abs(tauOf(textResult.opened) - tauL) < 1e-9,
    JSON.stringify(textResult.opened).slice(0, 300));
  check('typing an equation in the Text view changes the run (τ = 2·L/R)', textResult.after.ok === true && Math.abs(tauOf(textResult.after) - 2 * tauL) < 1e-9,
    JSON.stringify(textResult.after).slice(0, 300));
  console.log(`text view: typed "${textResult.typed}" (${textResult.typed.length} keys, each re-parsed, re-checked and re-simulated) in ${textResult.typingMs} ms with 15 ms between keys; last check + simulation ${textResult.after.update_ms.toFixed(1)} ms`);
  await page.screenshot({ path: path.join(shots, 'workbench-text-view.png') });
  check('no page errors', errors.length === 0, errors.slice(0, 3).join(' | '));

  // a browser without WebGL2: the page says so instead of staying blank
  const noGl = await browser.newPage({ viewport: { width: 900, height: 600 } });
  await noGl.addInitScript(() => {
    const getContext = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
      return /webgl/i.test(kind) ? null : getContext.call(this, kind, ...rest);
    };
  });
  await noGl.goto(base);
  await noGl.waitForFunction(() => !document.getElementById('error').hidden, null, { timeout: 120_000 });
  const msg = await noGl.evaluate(() => document.getElementById('error').textContent);
  const loadingGone = await noGl.evaluate(() => document.getElementById('loading').hidden);
  check('without WebGL2 the page says why', /WebGL2/.test(msg) && loadingGone, msg);
  await noGl.screenshot({ path: path.join(shots, 'no-webgl2.png') });
  await noGl.close();
} catch (e) {
  check('e2e run', false, e.stack || String(e));
} finally {
  await browser.close();
  server.close();
}
console.log(`\n${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
