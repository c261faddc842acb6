// Drives headless chromium over the DevTools protocol on a pipe (--remote-debugging-pipe: no
// port, no extra npm package), loads the viewer page, checks the console, presses the right
// arrow key, checks the page moved to grasp 2, and checks the screenshot is not blank.
// Usage: node browser_test.mjs CHROMIUM PAGE.html SCREENSHOT.png PROFILE_DIR
import { spawn } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { inflateSync } from 'node:zlib';

const [chromium, page, shotPath, profile] = process.argv.slice(2);
mkdirSync(profile, { recursive: true });
const args = ['--headless', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
  '--disable-default-apps', '--disable-extensions', `--user-data-dir=${resolve(profile)}`, '--remote-debugging-pipe',
  '--window-size=1024,768', 'about:blank'];
const proc = spawn(chromium, args, { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let stderr = '';
proc.stderr.on('data', (d) => { stderr += d; });
const toBrowser = proc.stdio[3], fromBrowser = proc.stdio[4];

let nextId = 1;
const pending = new Map();
const listeners = [];
let buffer = Buffer.alloc(0);
fromBrowser.on('data', (chunk) => {
  buffer = Buffer.concat([buffer, chunk]);
  let z;
  while ((z = buffer.indexOf(0)) >= 0) {
    const msg = JSON.parse(buffer.subarray(0, z).toString('utf8'));
    buffer = buffer.subarray(z + 1);
    if (msg.id && pending.has(msg.id)) {
      const { ok, fail } = pending.get(msg.id);
      pending.delete(msg.id);
      if (msg.error) fail(new Error(JSON.stringify(msg.error))); else ok(msg.result);
    } else {
      for (const l of listeners) l(msg);
    }
  }
});
function send(method, params = {}, sessionId = undefined) {
  const id = nextId++;
  const m = { id, method, params };
  if (sessionId) m.sessionId = sessionId;
  toBrowser.write(JSON.stringify(m) + '\0');
  return new Promise((ok, fail) => pending.set(id, { ok, fail }));
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A minimal PNG reader (8-bit RGB/RGBA, non-interlaced), enough for chromium's screenshots.
function decodePng(buf) {
  let pos = 8, w = 0, h = 0, ch = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') { w = data.readUInt32BE(0); h = data.readUInt32BE(4); ch = { 2: 3, 6: 4 }[data[9]]; if (data[8] !== 8 || !ch) throw new Error('unsupported PNG'); }
    if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = w * ch, out = Buffer.alloc(w * h * ch);
  for (let y = 0; y < h; y++) {
    const f = raw[y * (stride + 1)];
    for (let i = 0; i < stride; i++) {
      const x = raw[y * (stride + 1) + 1 + i];
      const a = i >= ch ? out[y * stride + i - ch] : 0, b = y > 0 ? out[(y - 1) * stride + i] : 0;
      const c = i >= ch && y > 0 ? out[(y - 1) * stride + i - ch] : 0;
      let p = 0;
      if (f === 1) p = a; else if (f === 2) p = b; else if (f === 3) p = (a + b) >> 1;
      else if (f === 4) { const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c); p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      out[y * stride + i] = (x + p) & 255;
    }
  }
  return { w, h, ch, px: out };
}

async function run() {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const errors = [];
  listeners.push((m) => {
    if (m.sessionId !== sessionId) return;
    if (m.method === 'Runtime.consoleAPICalled' && (m.params.type === 'error' || m.params.type === 'assert'))
      errors.push('console.' + m.params.type + ': ' + m.params.args.map((a) => a.value ?? a.description).join(' '));
    if (m.method === 'Runtime.exceptionThrown') errors.push('exception: ' + (m.params.exceptionDetails.exception?.description || m.params.exceptionDetails.text));
    if (m.method === 'Log.entryAdded' && m.params.entry.level === 'error') errors.push('log: ' + m.params.entry.text);
  });
  await send('Runtime.enable', {}, sessionId);
  await send('Log.enable', {}, sessionId);
  await send('Page.enable', {}, sessionId);
  await send('Emulation.setDeviceMetricsOverride', { width: 1024, height: 768, deviceScaleFactor: 1, mobile: false }, sessionId);
  await send('Page.navigate', { url: 'file://' + resolve(page) }, sessionId);
  const evaluate = async (expr) => (await send('Runtime.evaluate', { expression: expr, returnByValue: true }, sessionId)).result.value;
  let state = null;
  for (let i = 0; i < 100 && !(state && state.frames > 2); i++) {
    await sleep(100);
    state = await evaluate('window.poegraspViewer ? window.poegraspViewer.state() : null');
  }
  if (!state) throw new Error('the viewer did not start (window.poegraspViewer missing)');
  if (state.count < 2 || state.rank !== 1) throw new Error('unexpected first state ' + JSON.stringify(state));
  // Step with a real key press, as a user would.
  for (const type of ['keyDown', 'keyUp'])
    await send('Input.dispatchKeyEvent', { type, key: 'ArrowRight', code: 'ArrowRight', windowsVirtualKeyCode: 39 }, sessionId);
  await sleep(300);
  state = await evaluate('window.poegraspViewer.state()');
  if (state.rank !== 2) throw new Error('the right arrow did not step to grasp 2: ' + JSON.stringify(state));
  const label = await evaluate("document.getElementById('poegrasp-grasp').textContent");
  if (!/grasp 2 of 2: side/.test(label)) throw new Error('panel shows "' + label + '"');
  const { data } = await send('Page.captureScreenshot', { format: 'png' }, sessionId);
  const png = Buffer.from(data, 'base64');
  writeFileSync(shotPath, png);
  const img = decodePng(png);
  const colours = new Set();
  let nonWhite = 0, handLike = 0;
  for (let i = 0; i < img.w * img.h; i++) {
    const r = img.px[i * img.ch], g = img.px[i * img.ch + 1], b = img.px[i * img.ch + 2];
    colours.add((r << 16) | (g << 8) | b);
    if (r < 245 || g < 245 || b < 245) nonWhite++;
    if (b > r + 40 && b > g + 20) handLike++;  // the blue hand, shaded
  }
  const frac = nonWhite / (img.w * img.h);
  console.log(`screenshot ${img.w}x${img.h}: ${colours.size} colours, ${(100 * frac).toFixed(1)}% non-white, ${handLike} hand-blue pixels -> ${shotPath}`);
  if (errors.length) throw new Error('console errors:\n  ' + errors.join('\n  '));
  if (colours.size < 50 || frac < 0.02 || handLike < 500) throw new Error('the screenshot looks blank (no 3D scene drawn)');
}

const timer = setTimeout(() => { console.error('viz_browser: timed out\n' + stderr.slice(-2000)); proc.kill('SIGKILL'); process.exit(1); }, 120000);
run().then(
  async () => { console.log('viz_browser: 1 passed, 0 failed'); clearTimeout(timer); await send('Browser.close').catch(() => {}); proc.kill(); process.exit(0); },
  (e) => { console.error('viz_browser: FAILED: ' + e.message); clearTimeout(timer); proc.kill('SIGKILL'); process.exit(1); });
