// The 3-D view: occupied voxels (one InstancedMesh, coloured by height), centre line (red),
// executed trajectory (blue), vehicle pose, markers and the entrance arrow. World frame: z up.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Line2 } from 'three/addons/lines/Line2.js';
import { LineGeometry } from 'three/addons/lines/LineGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';

// Voxels kept in instance slots; removal swaps the last slot into the hole (O(1)).
class VoxelLayer {
  constructor(scene) {
    this.scene = scene;
    this.keys = new Map();      // "x,y,z" (mm) -> slot
    this.slotKeys = [];
    this.positions = [];        // slot -> [x, y, z]
    this.size = 0.04;
    this.capacity = 0;
    this.mesh = null;
    this.zMin = Infinity;
    this.zMax = -Infinity;
    this.dirty = false;
  }

  static key(x, y, z) {
    return `${Math.round(x * 1000)},${Math.round(y * 1000)},${Math.round(z * 1000)}`;
  }

  apply(frame) {
    if (frame.full || Math.abs(frame.voxelSize - this.size) > 1e-6) this.clear(frame.voxelSize);
    const a = frame.added;
    for (let i = 0; i < a.length; i += 3) this.add(a[i], a[i + 1], a[i + 2]);
    const r = frame.removed;
    for (let i = 0; i < r.length; i += 3) this.remove(VoxelLayer.key(r[i], r[i + 1], r[i + 2]));
    this.dirty = true;
  }

  clear(size) {
    this.keys.clear();
    this.slotKeys = [];
    this.positions = [];
    this.zMin = Infinity;
    this.zMax = -Infinity;
    if (size > 0) this.size = size;
    if (this.mesh) { this.scene.remove(this.mesh); this.mesh.geometry.dispose(); this.mesh = null; }
    this.capacity = 0;
  }

  add(x, y, z) {
    const k = VoxelLayer.key(x, y, z);
    if (this.keys.has(k)) return;
    this.keys.set(k, this.positions.length);
    this.slotKeys.push(k);
    this.positions.push([x, y, z]);
    this.zMin = Math.min(this.zMin, z);
    this.zMax = Math.max(this.zMax, z);
  }

  remove(k) {
    const slot = this.keys.get(k);
    if (slot === undefined) return;
    const last = this.positions.length - 1;
    this.positions[slot] = this.positions[last];
    this.slotKeys[slot] = this.slotKeys[last];
    this.keys.set(this.slotKeys[slot], slot);
    this.positions.pop();
    this.slotKeys.pop();
    this.keys.delete(k);
  }

  ensureCapacity(n) {
    if (this.mesh && n <= this.capacity) return;
    let cap = Math.max(1024, this.capacity);
    while (cap < n) cap *= 2;
    if (this.mesh) { this.scene.remove(this.mesh); this.mesh.geometry.dispose(); }
    const s = this.size * 0.95;
    const geometry = new THREE.BoxGeometry(s, s, s);
    const material = new THREE.MeshLambertMaterial({ transparent: true, opacity: 0.85 });
    this.mesh = new THREE.InstancedMesh(geometry, material, cap);
    this.mesh.instanceColor = new THREE.InstancedBufferAttribute(new Float32Array(cap * 3), 3);
    this.mesh.frustumCulled = false;
    this.scene.add(this.mesh);
    this.capacity = cap;
  }

  // Writes matrices and colours straight into the instance buffers, once per animation frame.
  flush() {
    if (!this.dirty) return;
    this.dirty = false;
    const n = this.positions.length;
    this.ensureCapacity(Math.max(n, 1));
    const m = this.mesh.instanceMatrix.array;
    const c = this.mesh.instanceColor.array;
    const span = Math.max(1e-3, this.zMax - this.zMin);
    const colour = new THREE.Color();
    for (let i = 0; i < n; ++i) {
      const [x, y, z] = this.positions[i];
      const o = i * 16;
      m[o] = 1; m[o + 1] = 0; m[o + 2] = 0; m[o + 3] = 0;
      m[o + 4] = 0; m[o + 5] = 1; m[o + 6] = 0; m[o + 7] = 0;
      m[o + 8] = 0; m[o + 9] = 0; m[o + 10] = 1; m[o + 11] = 0;
      m[o + 12] = x; m[o + 13] = y; m[o + 14] = z; m[o + 15] = 1;
      colour.setHSL(0.66 * (1 - (z - this.zMin) / span), 0.8, 0.5);  // blue low, red high
      c[i * 3] = colour.r; c[i * 3 + 1] = colour.g; c[i * 3 + 2] = colour.b;
    }
    this.mesh.count = n;
    this.mesh.instanceMatrix.needsUpdate = true;
    this.mesh.instanceColor.needsUpdate = true;
  }

  get count() { return this.positions.length; }
}

export class TunnelScene {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x111418);
    this.camera = new THREE.PerspectiveCamera(55, 1, 0.05, 500);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(-3, -3, 3);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(1, 0, 1);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 0.9);
    sun.position.set(-2, -4, 8);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(40, 40, 0x334155, 0x1f2937);
    grid.rotation.x = Math.PI / 2;  // into the x-y plane
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.5));

    this.voxels = new VoxelLayer(this.scene);
    this.lines = {};
    this.vehicle = this.makeVehicle();
    this.scene.add(this.vehicle);
    this.markers = new THREE.Group();
    this.scene.add(this.markers);
    this.entrance = null;
    this.follow = true;
    // Render on demand (new data, camera moves), not every animation frame: with a whole
    // tunnel's map a continuous loop would keep a software-rendered or weak GPU busy for nothing.
    this.renderQueued = false;
    this.controls.addEventListener('change', () => this.requestRender());
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
  }

  requestRender() {
    if (this.renderQueued) return;
    this.renderQueued = true;
    requestAnimationFrame(() => { this.renderQueued = false; this.render(); });
  }

  makeVehicle() {
    const g = new THREE.Group();
    const body = new THREE.Mesh(new THREE.BoxGeometry(0.2, 0.2, 0.05),
                                new THREE.MeshLambertMaterial({ color: 0xf8fafc }));
    g.add(body);
    const arm = new THREE.MeshLambertMaterial({ color: 0x94a3b8 });
    for (const [x, y] of [[1, 1], [1, -1], [-1, 1], [-1, -1]]) {
      const rotor = new THREE.Mesh(new THREE.CylinderGeometry(0.064, 0.064, 0.01, 20), arm);
      rotor.rotation.x = Math.PI / 2;
      rotor.position.set(0.14 * x, 0.14 * y, 0.03);
      g.add(rotor);
    }
    g.add(new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.3, 0x22c55e));
    g.visible = false;
    return g;
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    for (const l of Object.values(this.lines)) l.material.resolution.set(w, h);
    this.requestRender();
  }

  applyMap(frame) { this.voxels.apply(frame); this.requestRender(); }

  setLine(kind, flat) {
    const colour = kind === 'centre_line' ? 0xef4444 : 0x3b82f6;
    if (this.lines[kind]) { this.scene.remove(this.lines[kind]); this.lines[kind].geometry.dispose(); }
    if (flat.length < 6) return;
    const geometry = new LineGeometry();
    geometry.setPositions(flat);
    const material = new LineMaterial({ color: colour, linewidth: kind === 'centre_line' ? 3 : 4 });
    material.resolution.set(this.container.clientWidth, this.container.clientHeight);
    const line = new Line2(geometry, material);
    line.computeLineDistances();
    this.lines[kind] = line;
    this.scene.add(line);
    this.requestRender();
  }

  setVehicle(p, q) {
    // A hovering vehicle sends the same pose 20 times a second: redraw only when it moved.
    const moved = !this.vehicle.visible ||
      this.vehicle.position.distanceToSquared(new THREE.Vector3(p[0], p[1], p[2])) > 1e-6 ||
      Math.abs(this.vehicle.quaternion.w - q[0]) > 1e-4 || Math.abs(this.vehicle.quaternion.z - q[3]) > 1e-4;
    if (!moved) return;
    this.vehicle.visible = true;
    this.vehicle.position.set(p[0], p[1], p[2]);
    this.vehicle.quaternion.set(q[1], q[2], q[3], q[0]);  // wire order w,x,y,z
    if (this.follow) {
      const target = new THREE.Vector3(p[0], p[1], p[2]);
      const offset = this.camera.position.clone().sub(this.controls.target);
      this.controls.target.copy(target);
      this.camera.position.copy(target).add(offset);
      this.controls.update();
    }
    this.requestRender();
  }

  setMarkers(ids, flat) {
    this.markers.clear();
    const material = new THREE.MeshLambertMaterial({ color: 0xfacc15 });
    for (let i = 0; i < ids.length; ++i) {
      const m = new THREE.Mesh(new THREE.BoxGeometry(0.02, 0.12, 0.12), material);
      m.position.set(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
      this.markers.add(m);
    }
    this.requestRender();
  }

  setEntrance(center, normal, confidence) {
    if (this.entrance) this.scene.remove(this.entrance);
    const dir = new THREE.Vector3(normal[0], normal[1], normal[2]).normalize();
    const colour = confidence > 0.9 ? 0x22c55e : 0xf59e0b;
    this.entrance = new THREE.ArrowHelper(dir, new THREE.Vector3(...center).addScaledVector(dir, -0.6),
                                          0.6, colour, 0.15, 0.1);
    this.scene.add(this.entrance);
    this.requestRender();
  }

  render() {
    this.voxels.flush();
    this.renderer.render(this.scene, this.camera);
  }
}
