// The three.js side: one indexed mesh with per-vertex colours (the selected field, the painted
// region tinted), orbit controls, a light that follows the camera, drawing on demand.
import * as THREE from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';

// The server's colours are sRGB bytes; three.js wants linear vertex colours.
const SRGB_TO_LINEAR = new Float32Array(256).map((_, i) => {
  const c = i / 255;
  return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
});
const REGION_TINT = [1.0, 0.78, 0.0];  // linear; mixed half and half with the field's colour

export class MeshScene {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xffffff);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 1.6));
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.camera.add(this.light);
    this.light.position.set(0.3, 0.6, 1);
    this.scene.add(this.camera);
    this.raycaster = new THREE.Raycaster();
    this.pending = null;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  // faces: Uint32Array (3 per face); positions: Float32Array (3 per vertex).
  // camera: {azimuth, elevation, up: 'y' | 'z'} (the server's /api/info).
  setMesh(faces, positions, bboxMin, bboxMax, camera) {
    const n = positions.length / 3;
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setIndex(new THREE.BufferAttribute(faces, 1));
    this.geometry.setAttribute('position', new THREE.BufferAttribute(positions.slice(), 3));
    this.colorAttribute = new THREE.BufferAttribute(new Float32Array(3 * n).fill(0.7), 3);
    this.geometry.setAttribute('color', this.colorAttribute);
    this.geometry.computeVertexNormals();
    // The surface is pushed back a little in depth so that the wireframe's lines lie on it.
    this.material = new THREE.MeshStandardMaterial({vertexColors: true, roughness: 0.75, metalness: 0.0,
                                                    side: THREE.DoubleSide, polygonOffset: true,
                                                    polygonOffsetFactor: 1, polygonOffsetUnits: 1});
    this.mesh = new THREE.Mesh(this.geometry, this.material);
    this.scene.add(this.mesh);
    // The wireframe: the same geometry's edges drawn over the surface (hidden until asked for).
    this.wireframe = new THREE.Mesh(this.geometry, new THREE.MeshBasicMaterial(
        {color: 0x202020, wireframe: true, transparent: true, opacity: 0.45}));
    this.wireframe.visible = false;
    this.scene.add(this.wireframe);
    this.fieldColors = null;
    this.regionMask = new Uint8Array(n);
    // The first view is render's default camera (docs/render.md, "Camera"): `camera.azimuth`
    // about the up axis from +z (y up) or -y (z up), `camera.elevation` above the horizontal.
    const lo = new THREE.Vector3(...bboxMin), hi = new THREE.Vector3(...bboxMax);
    const centre = lo.clone().add(hi).multiplyScalar(0.5), diagonal = hi.distanceTo(lo);
    const az = THREE.MathUtils.degToRad(camera.azimuth), el = THREE.MathUtils.degToRad(camera.elevation);
    const t = [Math.sin(az) * Math.cos(el), Math.sin(el), Math.cos(az) * Math.cos(el)];
    const zUp = camera.up === 'z';
    const direction = zUp ? new THREE.Vector3(t[0], -t[2], t[1]) : new THREE.Vector3(...t);
    this.camera.up.set(0, zUp ? 0 : 1, zUp ? 1 : 0);
    this.camera.near = diagonal / 100;
    this.camera.far = diagonal * 10;
    // At 1.75 diagonals the bounding sphere fits the 35° vertical field of view.
    this.camera.position.copy(centre).addScaledVector(direction, 1.75 * diagonal);
    this.camera.updateProjectionMatrix();
    // OrbitControls takes the camera's up when it is made.
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.target.copy(centre);
    this.controls.update();
    this.requestRender();
  }

  // New positions of the same vertices; resolves once a frame with them has been drawn.
  setPositions(positions) {
    const attribute = this.geometry.getAttribute('position');
    attribute.array.set(positions);
    attribute.needsUpdate = true;
    this.geometry.computeVertexNormals();
    this.geometry.computeBoundingSphere();
    this.geometry.computeBoundingBox();
    return this.requestRender();
  }

  positions() {
    return this.geometry.getAttribute('position').array;
  }

  // sRGB bytes per vertex (3 each), or null for a plain grey surface.
  setFieldColors(bytes) {
    this.fieldColors = bytes;
    this.updateColors();
  }

  setRegion(mask) {
    this.regionMask = mask;
    this.updateColors();
  }

  updateColors() {
    const c = this.colorAttribute.array, f = this.fieldColors, m = this.regionMask;
    for (let i = 0, n = m.length; i < n; ++i) {
      for (let k = 0; k < 3; ++k) {
        const base = f ? SRGB_TO_LINEAR[f[3 * i + k]] : 0.6;
        c[3 * i + k] = m[i] ? 0.5 * base + 0.5 * REGION_TINT[k] : base;
      }
    }
    this.colorAttribute.needsUpdate = true;
    this.requestRender();
  }

  // Painting: the left button paints (brush.js), the right one turns, the wheel zooms.
  setPaintMode(on) {
    this.controls.mouseButtons.LEFT = on ? -1 : THREE.MOUSE.ROTATE;
    this.controls.mouseButtons.RIGHT = on ? THREE.MOUSE.ROTATE : THREE.MOUSE.PAN;
  }

  setWireframe(on) {
    this.wireframe.visible = on;
    this.requestRender();
  }

  // For the browser tests: where the camera looks from (unit vector from the target) and its up.
  view() {
    const d = this.camera.position.clone().sub(this.controls.target).normalize();
    return {direction: d.toArray(), up: this.camera.up.toArray()};
  }

  // The surface point under a pixel of the canvas, or null.
  pick(clientX, clientY) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1,
                                  -((clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hits = this.raycaster.intersectObject(this.mesh, false);
    return hits.length ? hits[0].point : null;
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  // Draws in the next animation frame (one draw for any number of changes); resolves after
  // the frame is drawn and the GL commands have finished.
  requestRender() {
    if (!this.pending) {
      this.pending = new Promise((resolve) => {
        requestAnimationFrame(() => {
          this.pending = null;
          this.renderer.render(this.scene, this.camera);
          this.renderer.getContext().finish();
          resolve(performance.now());
        });
      });
    }
    return this.pending;
  }
}
