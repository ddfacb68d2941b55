// Painting a region: vertices within a radius of the surface point under the pointer, on the
// surface as shown. The painted set is sent as vertex ids (the server blends the gains over
// the edge distance from it).

export class Brush {
  constructor(scene, canvas, {radius, onChange, onStroke}) {
    this.scene = scene;
    this.radius = radius;  // () => radius in mesh units
    this.onChange = onChange;
    this.onStroke = onStroke;
    this.active = false;
    this.painting = false;
    this.mask = null;
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('pointercancel', (e) => this.up(e));
  }

  reset(vertexCount) {
    this.mask = new Uint8Array(vertexCount);
    this.onChange(this.mask);
  }

  vertices() {
    const ids = [];
    for (let i = 0; i < this.mask.length; ++i) if (this.mask[i]) ids.push(i);
    return ids;
  }

  paintAt(clientX, clientY) {
    const p = this.scene.pick(clientX, clientY);
    if (!p) return false;
    const r2 = this.radius() ** 2, x = this.scene.positions();
    let changed = false;
    for (let i = 0, n = this.mask.length; i < n; ++i) {
      if (this.mask[i]) continue;
      const dx = x[3 * i] - p.x, dy = x[3 * i + 1] - p.y, dz = x[3 * i + 2] - p.z;
      if (dx * dx + dy * dy + dz * dz <= r2) {
        this.mask[i] = 1;
        changed = true;
      }
    }
    if (changed) this.onChange(this.mask);
    return changed;
  }

  down(e) {
    if (!this.active || e.button !== 0) return;
    this.painting = true;
    this.changed = this.paintAt(e.clientX, e.clientY);
    e.target.setPointerCapture?.(e.pointerId);
  }

  move(e) {
    if (!this.painting) return;
    // One pick per frame at most: a raycast costs a pass over the faces.
    this.last = e;
    if (this.scheduled) return;
    this.scheduled = true;
    requestAnimationFrame(() => {
      this.scheduled = false;
      if (this.painting && this.last) this.changed = this.paintAt(this.last.clientX, this.last.clientY) || this.changed;
    });
  }

  up() {
    if (!this.painting) return;
    this.painting = false;
    if (this.last) this.changed = this.paintAt(this.last.clientX, this.last.clientY) || this.changed;
    this.last = null;
    if (this.changed) this.onStroke();
  }
}
