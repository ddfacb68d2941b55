// meshemd view's page: the mesh with a field's colours, a slider per IMF gain, presets, a brush
// for a region, denoising, download. State lives on the server (docs/view.md); the page asks
// for new positions and draws them. window.meshemdViewer is for the browser tests.
import * as api from './api.js';
import {Brush} from './brush.js';
import {MeshScene} from './scene.js';

const $ = (id) => document.getElementById(id);
const status = $('status');
const state = {info: null, gains: [], roundTrips: [], timings: [], lastError: null, busy: false, colorCache: new Map()};

function showStatus(text, isError = false) {
  status.textContent = text;
  status.classList.toggle('error', isError);
}

const scene = new MeshScene($('view'));
const brush = new Brush(scene, scene.renderer.domElement, {
  radius: () => Number($('brush-radius').value) * state.info.mean_edge_length,
  onChange: (mask) => {
    scene.setRegion(mask);
    const count = mask.reduce((a, b) => a + b, 0);
    $('region-count').textContent = count ? `region: ${count} vertices painted` : 'no region: the gains act everywhere';
  },
  onStroke: () => requestFilter(),
});

// ---- filter requests: at most one in flight; the latest slider state is sent next -----------
let inFlight = null, pendingRequest = null;

function filterRequest() {
  const request = {gains: state.gains.slice()};
  const region = brush.vertices();
  if (region.length)
    request.region = {vertices: region, blend_width: Number($('blend-width').value),
                      outside_gains: new Array(state.info.levels).fill(1)};
  return request;
}

function requestFilter() {
  pendingRequest = filterRequest();
  if (!inFlight) inFlight = pump().finally(() => { inFlight = null; });
  return inFlight;
}

async function pump() {
  while (pendingRequest) {
    const request = pendingRequest;
    pendingRequest = null;
    const t0 = performance.now();
    try {
      const reply = await api.filter(request);
      const t1 = performance.now();
      const drawn = scene.setPositions(reply.positions);
      const t2 = performance.now();
      const t3 = await drawn;
      const ms = t3 - t0;
      state.roundTrips.push(ms);
      // request + solve + reply; positions and normals; waiting for the frame and drawing it
      state.timings.push({total: ms, fetch: t1 - t0, update: t2 - t1, draw: t3 - t2,
                          solve: 1000 * reply.serverSeconds});
      state.lastError = null;
      showStatus(`filter: ${ms.toFixed(0)} ms round trip (solve ${(1000 * reply.serverSeconds).toFixed(0)} ms, ` +
                 `${reply.cgIterations} CG steps)`);
    } catch (e) {
      state.lastError = e.message;
      showStatus(`filter refused: ${e.message}`, true);
    }
  }
}

// ---- controls ----------------------------------------------------------------------------
function buildGains(levels) {
  const box = $('gains');
  box.textContent = '';
  state.gains = new Array(levels).fill(1);
  for (let k = 0; k < levels; ++k) {
    const label = document.createElement('label');
    label.className = 'slider';
    label.textContent = `IMF ${k + 1}`;
    const input = Object.assign(document.createElement('input'),
                                {type: 'range', min: 0, max: 3, step: 0.05, value: 1, id: `gain-${k + 1}`});
    const out = Object.assign(document.createElement('output'), {id: `gain-${k + 1}-value`, value: '1.00'});
    input.addEventListener('input', () => {
      state.gains[k] = Number(input.value);
      out.value = state.gains[k].toFixed(2);
      requestFilter();
    });
    label.append(input, out);
    box.append(label);
  }
}

function setGains(gains) {
  gains.forEach((g, k) => {
    state.gains[k] = g;
    $(`gain-${k + 1}`).value = g;
    $(`gain-${k + 1}-value`).value = g.toFixed(2);
  });
}

function buildPresets(presets) {
  const box = $('presets');
  for (const p of presets) {
    const b = Object.assign(document.createElement('button'), {textContent: p.name, title: p.gains.join(', ')});
    b.addEventListener('click', () => { setGains(p.gains); requestFilter(); });
    box.append(b);
  }
  const one = Object.assign(document.createElement('button'), {textContent: 'all 1', title: 'the input surface'});
  one.addEventListener('click', () => { setGains(state.gains.map(() => 1)); requestFilter(); });
  box.append(one);
}

// The legend: the colour map's samples (/api/info) from -range to +range of the field shown.
function showLegend(name, range) {
  const legend = $('legend');
  legend.hidden = name === 'none';
  if (legend.hidden) return;
  const stops = state.info.colormap.map(([r, g, b], k, all) => `rgb(${r},${g},${b}) ${(100 * k / (all.length - 1)).toFixed(1)}%`);
  $('legend-bar').style.background = `linear-gradient(to right, ${stops.join(', ')})`;
  $('legend-name').textContent = name;
  const text = (x) => (Math.abs(x) >= 1e4 || (x !== 0 && Math.abs(x) < 1e-2) ? x.toExponential(2) : x.toPrecision(3));
  $('legend-low').textContent = text(-range);
  $('legend-high').textContent = text(range);
}

async function showField(name) {
  if (name !== 'none' && !state.colorCache.has(name)) state.colorCache.set(name, await api.colors(name));
  const colors = name === 'none' ? null : state.colorCache.get(name);
  scene.setFieldColors(colors ? colors.bytes : null);
  showLegend(name, colors ? colors.range : 0);
}

// The controls as the surface now shown is: no gain applied, no region (after Denoise, Reset).
function resetControls() {
  setGains(state.gains.map(() => 1));
  brush.reset(state.info.vertices);
}

function setBusy(busy) {
  state.busy = busy;
  for (const b of document.querySelectorAll('#panel button, #panel input, #panel select')) b.disabled = busy;
}

async function positionsRequest(label, call) {
  setBusy(true);
  showStatus(`${label}...`);
  const t0 = performance.now();
  try {
    await inFlight;
    const reply = await call();
    const t1 = await scene.setPositions(reply.positions);
    resetControls();
    // The noise bound held the denoising back (a clean mesh: nearly all of it).
    // The library's note where the result is not the method's own (the noise bound held it back,
    // or the noise could not be measured).
    const held = reply.note ? ` (${reply.note})` : '';
    showStatus(`${label}: ${((t1 - t0) / 1000).toFixed(2)} s${held}`);
    state.lastError = null;
  } catch (e) {
    state.lastError = e.message;
    showStatus(`${label} failed: ${e.message}`, true);
  } finally {
    setBusy(false);
  }
}

function buildDenoise(presets) {
  for (const p of presets) {
    const b = Object.assign(document.createElement('button'), {textContent: p,
                            title: `meshemd denoise --preset ${p} on the input; the gains then filter the input again`});
    b.addEventListener('click', () => positionsRequest(`denoise (${p})`, () => api.denoise(p)));
    $('denoise').append(b);
  }
  $('reset').addEventListener('click', () => positionsRequest('reset', api.reset));
}

function bindControls(info) {
  const field = $('field');
  for (const name of [...info.fields, 'none']) field.append(new Option(name, name));
  field.addEventListener('change', () => showField(field.value));
  $('wireframe').addEventListener('change', (e) => scene.setWireframe(e.target.checked));
  const format = $('format');
  for (const f of info.download_formats) format.append(new Option(f.toUpperCase(), f));
  format.addEventListener('change', () => { $('download').href = `/api/download?format=${format.value}`; });
  const brushButton = $('brush');
  brushButton.addEventListener('click', () => {
    brush.active = !brush.active;
    brushButton.setAttribute('aria-pressed', String(brush.active));
    scene.setPaintMode(brush.active);
    $('view').classList.toggle('painting', brush.active);
  });
  $('clear-region').addEventListener('click', () => { brush.reset(info.vertices); requestFilter(); });
  // The blend starts at the session's (view --blend-width, else the library's default).
  const blend = $('blend-width');
  blend.max = String(Math.max(Number(blend.max), Math.ceil(info.blend_width)));
  blend.value = String(info.blend_width);
  for (const [id, unit] of [['brush-radius', ''], ['blend-width', '']]) {
    const input = $(id), out = $(`${id}-value`);
    out.value = input.value + unit;
    input.addEventListener('input', () => { out.value = input.value + unit; });
  }
  $('blend-width').addEventListener('change', () => { if (brush.vertices().length) requestFilter(); });
  $('outside-gains').textContent = new Array(info.levels).fill(1).join(', ');
}

async function start() {
  const info = await api.info();
  state.info = info;
  $('mesh-name').textContent = `${info.name}: ${info.vertices.toLocaleString('en')} vertices, ${info.levels} IMFs`;
  document.title = `meshemd view: ${info.name}`;
  const [faces, positions] = await Promise.all([api.faces(), api.positions()]);
  scene.setMesh(faces, positions, info.bbox_min, info.bbox_max, info.camera);
  buildGains(info.levels);
  buildPresets(info.presets);
  buildDenoise(info.denoise_presets);
  bindControls(info);
  brush.reset(info.vertices);
  await showField(info.fields[0]);
  await scene.requestRender();
  showStatus(`ready: drag to turn, scroll to zoom; ${info.stop_reason || ''}`.trim());
}

// For the browser tests (tests/browser/viewer.test.mjs).
const ready = start();
ready.catch((e) => showStatus(`could not load the mesh: ${e.message}`, true));
window.meshemdViewer = {
  ready,
  info: () => state.info,
  gains: () => state.gains.slice(),
  positions: () => Array.from(scene.positions()),
  region: () => brush.vertices(),
  view: () => scene.view(),
  roundTrips: () => state.roundTrips.slice(),
  timings: () => state.timings.slice(),
  lastError: () => state.lastError,
  // Resolves when no filter request is in flight or waiting.
  idle: async () => { while (inFlight || pendingRequest) await (inFlight ?? Promise.resolve()); },
};
