// The page of `meshemd view` in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core): a real mesh of ~52k vertices is loaded; a gain slider is moved with the
// keyboard and the positions the page drew are compared with `meshemd filter` for the same
// gains; a region is painted with the mouse and compared with `meshemd filter
// --region-vertices`; a bad request gets 400 and the session stays; a screenshot is not blank;
// the download is the mesh shown; a non-loopback --host and a port in use are refused; the first
// view is render's camera, the legend names the field, the wireframe lies over the surface, an
// oversized body gets 413 with a line, Denoise resets the controls; SIGTERM stops the server.
// Prints the round trip (request -> solve -> redraw) median. Usage: viewer.test.mjs DATA TMP
import {spawn, spawnSync} from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {fileURLToPath} from 'node:url';
import zlib from 'node:zlib';

const here = path.dirname(fileURLToPath(import.meta.url));
const {chromium} = await import(path.join(here, '../../viewer/node_modules/playwright-core/index.mjs'));
const [dataDir, tmpArg] = process.argv.slice(2);
const meshemd = process.env.MESHEMD;
if (!dataDir || !tmpArg || !meshemd) {
  console.error('usage: MESHEMD=meshemd viewer.test.mjs DATA_DIR TMP_DIR');
  process.exit(2);
}
fs.rmSync(tmpArg, {recursive: true, force: true});
fs.mkdirSync(tmpArg, {recursive: true});
const tmp = (name) => path.join(tmpArg, name);
const started = Date.now();
let failures = 0, checks = 0;
function check(ok, what) {
  ++checks;
  if (ok) {
    console.log(`ok: ${what}`);
  } else {
    ++failures;
    console.log(`FAILED: ${what}`);
  }
}
function run(args) {
  const r = spawnSync(meshemd, args, {encoding: 'utf8'});
  if (r.status !== 0) throw new Error(`meshemd ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return r;
}
const median = (a) => {
  const s = [...a].sort((x, y) => x - y);
  return s.length ? (s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2) : NaN;
};

// OFF as the tool writes it (text, 17 digits): positions and faces.
function readOff(file) {
  const t = fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.trim() && !l.startsWith('#'));
  if (t[0].trim() !== 'OFF') throw new Error(`${file}: not OFF`);
  const [nv, nf] = t[1].trim().split(/\s+/).map(Number);
  const V = new Float64Array(3 * nv);
  for (let i = 0; i < nv; ++i) t[2 + i].trim().split(/\s+/).slice(0, 3).forEach((x, k) => { V[3 * i + k] = Number(x); });
  return {V, nv, nf};
}
function maxRelativeDifference(a, b, reference) {
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity], d = 0;
  for (let i = 0; i < reference.length; ++i) {
    lo[i % 3] = Math.min(lo[i % 3], reference[i]);
    hi[i % 3] = Math.max(hi[i % 3], reference[i]);
    d = Math.max(d, Math.abs(a[i] - b[i]));
  }
  return d / Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// A PNG of 8-bit RGB or RGBA, non-interlaced (what Chromium's screenshots are): its pixels.
function decodePng(buffer) {
  let at = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < buffer.length) {
    const length = buffer.readUInt32BE(at), type = buffer.toString('latin1', at + 4, at + 8);
    const data = buffer.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('PNG: only 8-bit non-interlaced');
      channels = {2: 3, 6: 4}[data[9]];
      if (!channels) throw new Error(`PNG: colour type ${data[9]}`);
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    at += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat)), stride = width * channels;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)], row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? out[y * stride + x - channels] : 0, b = y ? out[(y - 1) * stride + x] : 0;
      const c = x >= channels && y ? out[(y - 1) * stride + x - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const predictor = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      out[y * stride + x] = (row[x] + predictor) & 255;
    }
  }
  return {width, height, channels, pixels: out};
}

// ---- the mesh: mannequin-devil Loop-subdivided once (51,841 vertices) ----------------------
const mesh = tmp('mannequin_52k.off');
run(['subdivide', path.join(dataDir, 'mannequin-devil.off'), '-o', mesh, '--scheme', 'loop', '--times', '1', '-q']);

// ---- a non-loopback address is refused before any work ------------------------------------
{
  const r = spawnSync(meshemd, ['view', mesh, '--host', '0.0.0.0', '--port', '0'], {encoding: 'utf8', timeout: 20000});
  check(r.status === 1 && /not a loopback address/.test(r.stderr) && r.stderr.trim().split('\n').length === 1,
        `--host 0.0.0.0 refused with one line (exit ${r.status}: ${r.stderr.trim()})`);
}

// ---- the server --------------------------------------------------------------------------
const server = spawn(meshemd, ['view', mesh, '--port', '0', '--json', '-q'], {stdio: ['ignore', 'pipe', 'pipe']});
let serverErr = '';
server.stderr.on('data', (d) => { serverErr += d; });
process.on('exit', () => { if (server.exitCode === null && server.signalCode === null) server.kill('SIGKILL'); });
const exited = new Promise((resolve) => server.on('exit', (code, signal) => resolve({code, signal})));
const line = await new Promise((resolve, reject) => {
  let out = '';
  const timer = setTimeout(() => reject(new Error(`no URL from meshemd view after 60 s: ${serverErr}`)), 60000);
  server.stdout.on('data', (d) => {
    out += d;
    if (out.includes('\n')) { clearTimeout(timer); resolve(out.split('\n')[0]); }
  });
  server.on('exit', (code) => reject(new Error(`meshemd view exited (${code}): ${serverErr}`)));
});
const {url, vertices} = JSON.parse(line);
check(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(url) && serverErr.includes(`meshemd view: ${url}`),
      `--port 0 --json gives the URL ${url} (stderr too)`);

// ---- a second server on the port in use is refused (not a second listener) -----------------
{
  const port = new URL(url).port;
  const r = spawnSync(meshemd, ['view', mesh, '--port', port], {encoding: 'utf8', timeout: 120000});
  check(r.status === 1 && /--port \d+: the port is in use/.test(r.stderr) && r.stderr.trim().split('\n').length === 1,
        `a second view on port ${port} refused with one line (exit ${r.status}: ${r.stderr.trim()})`);
}

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'meshemd-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  viewport: {width: 1100, height: 720},
  acceptDownloads: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const page = context.pages()[0] ?? await context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));
  await page.goto(url);
  await page.evaluate(() => window.meshemdViewer.ready);
  const info = await page.evaluate(() => window.meshemdViewer.info());
  check(info.vertices === vertices && info.levels === 3, `page loaded ${info.vertices} vertices, ${info.levels} IMFs`);
  check(requests.every((u) => u.startsWith(url)), 'every request of the page goes to the local server (no CDN)');

  // ---- the first view is render's default camera -------------------------------------------
  {
    const {azimuth, elevation, up} = info.camera;
    const rad = Math.PI / 180, t = [Math.sin(azimuth * rad) * Math.cos(elevation * rad), Math.sin(elevation * rad),
                                     Math.cos(azimuth * rad) * Math.cos(elevation * rad)];
    const want = up === 'z' ? [t[0], -t[2], t[1]] : t, wantUp = up === 'z' ? [0, 0, 1] : [0, 1, 0];
    const view = await page.evaluate(() => window.meshemdViewer.view());
    const off = Math.max(...view.direction.map((x, k) => Math.abs(x - want[k])), ...view.up.map((x, k) => Math.abs(x - wantUp[k])));
    check(off < 1e-6, `first view from azimuth ${azimuth}, elevation ${elevation}, ${up} up, as render's (${off.toExponential(1)})`);
  }

  // ---- the colour legend names the field and its range --------------------------------------
  {
    const legend = await page.evaluate(() => ({hidden: document.querySelector('#legend').hidden,
                                               name: document.querySelector('#legend-name').textContent,
                                               low: document.querySelector('#legend-low').textContent,
                                               high: document.querySelector('#legend-high').textContent,
                                               bar: document.querySelector('#legend-bar').style.background}));
    check(!legend.hidden && legend.name === info.fields[0] && Number(legend.low) === -Number(legend.high) &&
          Number(legend.high) > 0 && /linear-gradient/.test(legend.bar),
          `legend shows ${legend.name} from ${legend.low} to ${legend.high}`);
    await page.selectOption('#field', 'none');
    check(await page.evaluate(() => document.querySelector('#legend').hidden), 'no legend without a field');
    await page.selectOption('#field', info.fields[0]);
  }

  // ---- a slider moved with the keyboard: one request per step, coalesced --------------------
  await page.focus('#gain-2');
  for (let i = 0; i < 30; ++i) await page.keyboard.press('ArrowRight');  // 1 -> 2.5 in steps of 0.05
  await page.evaluate(() => window.meshemdViewer.idle());
  const gains = await page.evaluate(() => window.meshemdViewer.gains());
  check(JSON.stringify(gains) === JSON.stringify([1, 2.5, 1]), `slider moved: gains ${gains}`);
  const shown = await page.evaluate(() => window.meshemdViewer.positions());
  run(['filter', mesh, '--gains', gains.join(','), '-o', tmp('cli_filter.off'), '-q']);
  const cli = readOff(tmp('cli_filter.off'));
  const input = readOff(mesh);
  const d = maxRelativeDifference(shown, cli.V, cli.V);
  check(shown.length === 3 * vertices && d < 1e-5,
        `drawn positions = meshemd filter --gains ${gains} (max difference ${d.toExponential(2)} of the diagonal)`);
  check(maxRelativeDifference(cli.V, input.V, input.V) > 1e-4, 'the filter moved the surface');

  // Round trips one step at a time (each waits for its redraw), for the figure.
  const before = (await page.evaluate(() => window.meshemdViewer.roundTrips())).length;
  for (let i = 0; i < 20; ++i) {
    await page.keyboard.press(i % 2 ? 'ArrowRight' : 'ArrowLeft');
    await page.evaluate(() => window.meshemdViewer.idle());
  }
  const timings = (await page.evaluate(() => window.meshemdViewer.timings())).slice(before);
  const trips = timings.map((t) => t.total);
  const part = (k) => median(timings.map((t) => t[k])).toFixed(1);
  console.log(`viewer_browser: round trip request -> solve -> redraw, ${vertices} vertices: median ` +
              `${median(trips).toFixed(1)} ms over ${trips.length} gain changes (min ${Math.min(...trips).toFixed(1)}, ` +
              `max ${Math.max(...trips).toFixed(1)}); medians of the parts: request to reply ${part('fetch')} ms ` +
              `(of which the server's solve ${part('solve')} ms), positions and normals ${part('update')} ms, ` +
              `frame and draw ${part('draw')} ms`);
  check(trips.length === 20, `20 gain changes, 20 round trips (${trips.length})`);

  // ---- a bad request: 400 with one line, and the session as it was --------------------------
  const bad = await page.evaluate(async () => {
    const r = await fetch('/api/filter', {method: 'POST', headers: {'Content-Type': 'application/json'},
                                           body: JSON.stringify({gains: [1, 2]})});
    const after = new Float32Array(await (await fetch('/api/positions')).arrayBuffer());
    const shown = window.meshemdViewer.positions();
    return {status: r.status, text: await r.text(), same: after.every((x, i) => x === shown[i])};
  });
  check(bad.status === 400 && bad.text.trim().split('\n').length === 1 && bad.same,
        `a wrong gain count gets 400 (${bad.text.trim()}) and the session keeps its surface`);

  // ---- paint a region with the mouse -------------------------------------------------------
  await page.click('#brush');
  const box = await page.locator('#view canvas').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height * 0.45;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 8; ++i) await page.mouse.move(cx + 4 * i, cy + 2 * i, {steps: 2});
  await page.mouse.up();
  await page.waitForTimeout(50);
  await page.evaluate(() => window.meshemdViewer.idle());
  const region = await page.evaluate(() => window.meshemdViewer.region());
  const regionShown = await page.evaluate(() => window.meshemdViewer.positions());
  check(region.length > 0 && region.length < vertices, `painted a region of ${region.length} vertices`);
  const t = (await page.evaluate(() => window.meshemdViewer.timings())).at(-1);
  console.log(`viewer_browser: the region's request: ${t.total.toFixed(1)} ms (request to reply ${t.fetch.toFixed(1)}, ` +
              `solve ${t.solve.toFixed(1)}, positions and normals ${t.update.toFixed(1)}, frame and draw ${t.draw.toFixed(1)})`);
  fs.writeFileSync(tmp('region.txt'), region.join('\n') + '\n');
  run(['filter', mesh, '--gains', gains.join(','), '--region-vertices', tmp('region.txt'), '--blend-width', '5',
       '-o', tmp('cli_region.off'), '-q']);
  const cliRegion = readOff(tmp('cli_region.off'));
  const dr = maxRelativeDifference(regionShown, cliRegion.V, cliRegion.V);
  check(dr < 1e-5, `region drawn = meshemd filter --region-vertices (max difference ${dr.toExponential(2)})`);
  check(await page.evaluate(() => window.meshemdViewer.lastError()) === null, 'no request of the page failed');

  // ---- download of the mesh shown ----------------------------------------------------------
  await page.selectOption('#format', 'off');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
  await download.saveAs(tmp('download.off'));
  const dl = readOff(tmp('download.off'));
  const dd = maxRelativeDifference(dl.V, regionShown, cliRegion.V);
  check(dl.nv === vertices && dd < 1e-6, `download is the mesh shown (${download.suggestedFilename()}, ${dd.toExponential(2)})`);

  // ---- the screenshot is a picture of the mesh ---------------------------------------------
  // IMF 1's colours, and a gain change away and back so that the status line shows a round trip.
  await page.selectOption('#field', 'imf1');
  await page.focus('#gain-2');
  for (const key of ['ArrowRight', 'ArrowLeft']) {
    await page.keyboard.press(key);
    await page.evaluate(() => window.meshemdViewer.idle());
  }
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const png = await page.screenshot({path: tmp('viewer.png')});
  const img = decodePng(png);
  const x0 = Math.round(box.x), y0 = Math.round(box.y), x1 = Math.round(box.x + box.width), y1 = Math.round(box.y + box.height);
  const colours = new Set();
  let covered = 0, total = 0;
  for (let y = y0; y < y1; ++y) {
    for (let x = x0; x < x1; ++x, ++total) {
      const at = (y * img.width + x) * img.channels;
      const [r, g, b] = [img.pixels[at], img.pixels[at + 1], img.pixels[at + 2]];
      if (r < 250 || g < 250 || b < 250) ++covered;
      colours.add((r << 16) | (g << 8) | b);
    }
  }
  check(covered > 0.05 * total && colours.size > 200,
        `screenshot not blank: ${(100 * covered / total).toFixed(1)} % of the canvas covered, ${colours.size} colours ` +
        `(${tmp('viewer.png')})`);

  // ---- the wireframe is drawn over the surface, which stays -----------------------------------
  {
    const shot = async () => {
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const im = decodePng(await page.screenshot());
      let coveredPixels = 0, dark = 0;
      for (let y = y0; y < y1; ++y)
        for (let x = x0; x < x1; ++x) {
          const at = (y * im.width + x) * im.channels;
          const [r, g, b] = [im.pixels[at], im.pixels[at + 1], im.pixels[at + 2]];
          if (r < 250 || g < 250 || b < 250) ++coveredPixels;
          if (r + g + b < 240) ++dark;
        }
      return {coveredPixels, dark};
    };
    const plain = await shot();
    await page.check('#wireframe');
    const wire = await shot();
    await page.uncheck('#wireframe');
    check(wire.coveredPixels > 0.95 * plain.coveredPixels && wire.dark > plain.dark + 0.01 * plain.coveredPixels,
          `wireframe over the surface: ${wire.coveredPixels} covered pixels (${plain.coveredPixels} without), ` +
          `${wire.dark} dark (${plain.dark})`);
  }

  // ---- a body above the limit: 413 with a line saying so -------------------------------------
  {
    const big = await page.evaluate(async () => {
      const r = await fetch('/api/filter', {method: 'POST', headers: {'Content-Type': 'application/json'},
                                             body: '{"gains": [' + '1,'.repeat(9e6) + '1]}'});
      return {status: r.status, text: await r.text()};
    });
    check(big.status === 413 && /larger than \d+ bytes/.test(big.text) && big.text.trim().split('\n').length === 1,
          `a 18 MB body gets 413: ${big.text.trim()}`);
  }

  // ---- denoising with a preset ---------------------------------------------------------------
  await page.click('#denoise button:text("scan")');
  await page.waitForFunction(() => !document.querySelector('#reset').disabled, null, {timeout: 60000});
  const status = await page.textContent('#status');
  const denoised = await page.evaluate(() => window.meshemdViewer.positions());
  check(/denoise \(scan\): [\d.]+ s/.test(status) && !/--/.test(status), `denoise preset scan: "${status}"`);
  // The controls show the surface drawn: no gain applied, no region painted.
  const after = await page.evaluate(() => ({gains: window.meshemdViewer.gains(), region: window.meshemdViewer.region(),
                                            slider: document.querySelector('#gain-2').value,
                                            count: document.querySelector('#region-count').textContent}));
  check(after.gains.every((g) => g === 1) && after.region.length === 0 && after.slider === '1' &&
        /no region/.test(after.count), `after Denoise the gains are ${after.gains} and no region is painted`);
  // The mesh is clean: the noise bound and the detail gate give (nearly) all of the move back, as
  // meshemd denoise does.
  run(['denoise', mesh, '--preset', 'scan', '-o', tmp('cli_denoise.off'), '-q']);
  const dn = maxRelativeDifference(denoised, readOff(tmp('cli_denoise.off')).V, input.V);
  check(/is held to [\d.e+-]+ \(\d+ % of its move/.test(status) && dn < 1e-5,
        `denoised positions = meshemd denoise --preset scan (${dn.toExponential(2)}), the bound said on the page`);
  // The one error expected: the browser's note of the deliberate 400 above.
  const unexpected = pageErrors.filter((e) => !/status of 4(00|13)/.test(e));
  check(unexpected.length === 0 && pageErrors.length - unexpected.length <= 2,
        `no other error in the page's console (${pageErrors.join('; ')})`);
} finally {
  await context.close();
  fs.rmSync(profile, {recursive: true, force: true});
}

// ---- SIGTERM: a clean stop --------------------------------------------------------------
server.kill('SIGTERM');
const end = await Promise.race([exited, new Promise((r) => setTimeout(() => r({code: 'timeout'}), 10000))]);
if (end.code === 'timeout') server.kill('SIGKILL');
check(end.code === 0 && serverErr.includes('meshemd view: stopped'), `SIGTERM stops the server (exit ${end.code})`);

console.log(`viewer_browser: ${checks - failures} passed, ${failures} failed (${((Date.now() - started) / 1000).toFixed(1)} s)`);
process.exit(failures ? 1 : 0);
