/**
 * The three.js scene: particles as one InstancedMesh of spheres, bonds as LineSegments, both
 * inside `model`, a group that maps nanometres (simulation space) to metres in the room: where
 * the shared `scene` pose says (NanoVer's key, which our server sets: the same for every user,
 * and how the server puts our avatar's hands into the simulation), or else with the first
 * frame's largest extent `MODEL_SIZE_M`, centred at `ANCHOR` (about 1 m in front of someone
 * standing at the origin, for VR). The desktop camera orbits `ANCHOR`.
 * @module scene
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

/** Where the model's centre stands in the room (metres; y up, -z ahead). */
export const ANCHOR = new THREE.Vector3(0, 1.4, -1.0);
/** The size of the model's largest extent in the room (metres). */
export const MODEL_SIZE_M = 1.0;
const BACKGROUND = 0x101418;

export class MoleculeView {
  /** @param {HTMLElement} container the element the canvas fills */
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(BACKGROUND);
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(BACKGROUND);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x334455, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(50, 1, 0.01, 100);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(ANCHOR);
    this.controls.enableDamping = false;

    /** nm → room metres; particles and bonds live in here */
    this.model = new THREE.Group();
    this.scene.add(this.model);
    /** @type {THREE.InstancedMesh|null} */
    this.particles = null;
    /** @type {THREE.LineSegments|null} */
    this.bonds = null;
    this.count = 0;
    /** @type {Float32Array} the latest positions (nm, x y z per particle) */
    this.positions = new Float32Array(0);
    this.radii = new Float32Array(0);
    /** The model's bounding sphere in the room (metres), from the last fit. */
    this.modelRadius = MODEL_SIZE_M / 2;
    /** @type {number[]|null} the shared `scene` pose, when there is one */
    this.pose = null;

    this.fitCamera();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  /** Matches the canvas to its container. */
  resize() {
    const { clientWidth: w, clientHeight: h } = this.container;
    if (w === 0 || h === 0 || this.renderer.xr.isPresenting) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /** Puts the desktop camera in front of the model, far enough to see all of it. */
  fitCamera() {
    const radius = this.modelRadius * 1.05;
    const vfov = THREE.MathUtils.degToRad(this.camera.fov);
    const hfov = 2 * Math.atan(Math.tan(vfov / 2) * Math.max(this.camera.aspect, 0.1));
    const distance = radius / Math.sin(Math.min(vfov, hfov) / 2);
    this.camera.position.copy(ANCHOR).add(new THREE.Vector3(0, 0, distance));
    this.controls.target.copy(ANCHOR);
    this.controls.update();
  }

  /**
   * Shows a frame: a reset (index 0) rebuilds the particles and bonds and refits the model;
   * other frames move them.
   * @param {Record<string, any>} frame the merged frame
   * @param {boolean} reset
   */
  setFrame(frame, reset) {
    const positions = frame['particle.positions'];
    const count = frame['particle.count'] ?? (positions ? positions.length / 3 : 0);
    const first = !this.particles || count !== this.count;
    if (reset || first) this.build(frame, count);
    if (!positions || positions.length < count * 3) return;
    this.positions.set(positions.subarray(0, count * 3));
    const m = this.particles.instanceMatrix.array;
    for (let i = 0; i < count; i++) {
      const r = this.radii[i];
      const o = i * 16;
      m[o] = r; m[o + 5] = r; m[o + 10] = r; m[o + 15] = 1;
      m[o + 12] = this.positions[3 * i];
      m[o + 13] = this.positions[3 * i + 1];
      m[o + 14] = this.positions[3 * i + 2];
    }
    this.particles.instanceMatrix.needsUpdate = true;
    this.particles.boundingSphere = null; // raycasts recompute it
    if (this.bonds) this.bonds.geometry.attributes.position.needsUpdate = true;
    if (reset || first) this.fitModel();
    if (first && !this.renderer.xr.isPresenting) this.fitCamera();
  }

  /** @param {Record<string, any>} frame @param {number} count */
  build(frame, count) {
    for (const o of [this.particles, this.bonds]) {
      if (!o) continue;
      this.model.remove(o);
      o.geometry.dispose();
      o.material.dispose();
    }
    this.count = count;
    this.positions = new Float32Array(count * 3);
    const radii = frame['particle.radii'];
    this.radii = new Float32Array(count).fill(0.5);
    if (radii) this.radii.set(radii.subarray(0, count));

    // Fewer triangles per sphere for big scenes (headsets and software rendering are vertex-bound).
    const [around, up] = count > 5000 ? [6, 4] : count > 1000 ? [8, 6] : [16, 12];
    const sphere = new THREE.SphereGeometry(1, around, up);
    const material = new THREE.MeshLambertMaterial();
    this.particles = new THREE.InstancedMesh(sphere, material, Math.max(count, 1));
    this.particles.count = count;
    this.particles.frustumCulled = false;
    const colors = frame['particle.colors'];
    const c = new THREE.Color();
    for (let i = 0; i < count; i++) {
      if (colors && colors.length >= 4 * (i + 1))
        c.setRGB(colors[4 * i] / 255, colors[4 * i + 1] / 255, colors[4 * i + 2] / 255, THREE.SRGBColorSpace);
      else c.set(0xcccccc);
      this.particles.setColorAt(i, c);
    }
    this.model.add(this.particles);

    const pairs = frame['bond.pairs'];
    this.bonds = null;
    if (pairs && pairs.length >= 2) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(this.positions, 3).setUsage(THREE.DynamicDrawUsage));
      geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(pairs), 1));
      this.bonds = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0x8899aa }));
      this.bonds.frustumCulled = false;
      this.model.add(this.bonds);
    }
  }

  /**
   * Places the model where the shared `scene` pose says: [px, py, pz, qx, qy, qz, qw, sx, sy,
   * sz], the room position (metres), rotation and metres per nm of the simulation's origin.
   * @param {unknown} pose ignored unless 10 finite numbers with positive scales
   */
  setPose(pose) {
    if (!Array.isArray(pose) || pose.length !== 10 || !pose.every(Number.isFinite)) return;
    if (!(pose[7] > 0 && pose[8] > 0 && pose[9] > 0)) return;
    this.pose = pose.slice();
    this.fitModel();
  }

  /** The particles' bounding box (nm). */
  bounds() {
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    for (let i = 0; i < this.count; i++) box.expandByPoint(v.fromArray(this.positions, 3 * i));
    return box;
  }

  /** Places `model` by the shared pose, or scales it so the particles fill MODEL_SIZE_M around ANCHOR. */
  fitModel() {
    const box = this.bounds();
    const size = box.getSize(new THREE.Vector3());
    if (this.pose) {
      this.model.position.fromArray(this.pose, 0);
      this.model.quaternion.fromArray(this.pose, 3).normalize();
      this.model.scale.fromArray(this.pose, 7);
      if (!box.isEmpty()) this.modelRadius = (size.length() / 2) * this.model.scale.x;
    } else {
      if (box.isEmpty()) return;
      const extent = Math.max(size.x, size.y, size.z, 1e-6);
      const s = MODEL_SIZE_M / extent;
      const centre = box.getCenter(new THREE.Vector3());
      this.modelRadius = (size.length() / 2) * s;
      this.model.scale.setScalar(s);
      this.model.position.copy(ANCHOR).addScaledVector(centre, -s);
    }
    this.model.updateMatrixWorld(true);
  }

  /** Metres in the room per nanometre. */
  get metresPerNm() {
    return this.model.scale.x;
  }

  /**
   * @param {number} i particle index
   * @param {THREE.Vector3} [target]
   * @returns {THREE.Vector3} its centre in the room (metres)
   */
  worldPosition(i, target = new THREE.Vector3()) {
    return this.model.localToWorld(target.fromArray(this.positions, 3 * i));
  }

  /**
   * @param {THREE.Vector3} world a point in the room (metres)
   * @returns {number[]} the same point in simulation space (nm)
   */
  toSimulation(world) {
    return this.model.worldToLocal(world.clone()).toArray();
  }

  /**
   * The particle nearest a point in the room.
   * @param {THREE.Vector3} world
   * @returns {{index: number, distance: number}} distance from its surface in metres (-1 if none)
   */
  nearestParticle(world) {
    const p = this.model.worldToLocal(world.clone());
    let best = -1;
    let bestD = Infinity;
    for (let i = 0; i < this.count; i++) {
      const dx = this.positions[3 * i] - p.x;
      const dy = this.positions[3 * i + 1] - p.y;
      const dz = this.positions[3 * i + 2] - p.z;
      const d = Math.sqrt(dx * dx + dy * dy + dz * dz) - this.radii[i];
      if (d < bestD) (bestD = d), (best = i);
    }
    return { index: best, distance: best < 0 ? -1 : Math.max(bestD, 0) * this.metresPerNm };
  }

  /**
   * Where particle i appears on the page (CSS pixels from the viewport's top left).
   * @param {number} i
   * @returns {{x: number, y: number}}
   */
  screenPosition(i) {
    this.camera.updateMatrixWorld();
    const ndc = this.worldPosition(i).project(this.camera);
    const rect = this.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + ((ndc.x + 1) / 2) * rect.width, y: rect.top + ((1 - ndc.y) / 2) * rect.height };
  }
}
