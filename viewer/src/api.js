// The server's endpoints (docs/view.md). Binary replies are little-endian typed arrays.

async function check(response) {
  if (!response.ok) {
    const text = (await response.text()).trim();
    throw new Error(`${response.status}: ${text || response.statusText}`);
  }
  return response;
}

export async function info() {
  return (await check(await fetch('/api/info'))).json();
}

export async function faces() {
  return new Uint32Array(await (await check(await fetch('/api/faces'))).arrayBuffer());
}

export async function positions() {
  return new Float32Array(await (await check(await fetch('/api/positions'))).arrayBuffer());
}

// A field's colours (sRGB bytes, 3 per vertex) and the value the colour map saturates at.
export async function colors(field) {
  const r = await check(await fetch(`/api/colors?name=${encodeURIComponent(field)}`));
  return {bytes: new Uint8Array(await r.arrayBuffer()), range: Number(r.headers.get('X-Meshemd-Range'))};
}

// POST a JSON body; the reply is new positions (Float32, x y z per vertex) and what the
// server's solve took.
async function postForPositions(path, body) {
  const r = await check(await fetch(path, {
    method: 'POST',
    headers: {'Content-Type': 'application/json'},
    body: JSON.stringify(body ?? {}),
  }));
  return {
    positions: new Float32Array(await r.arrayBuffer()),
    serverSeconds: Number(r.headers.get('X-Meshemd-Seconds')),
    cgIterations: Number(r.headers.get('X-Meshemd-CG-Iterations')),
    noiseKept: Number(r.headers.get('X-Meshemd-Noise-Kept') ?? 1),
    note: r.headers.get('X-Meshemd-Note') ?? '',
  };
}

export const filter = (request) => postForPositions('/api/filter', request);
export const denoise = (preset) => postForPositions('/api/denoise', {preset});
export const reset = () => postForPositions('/api/reset', {});
