/**
 * Avatars: ours published as `avatar.<playerid>` (the camera as the headset, the hands from
 * VR) at most `RATE_HZ` times a second; everyone else's drawn as a cone for the headset and a
 * sphere for each hand, in their colour. Positions are in room metres (the space the model is
 * placed in, see scene.js), rotations quaternions [x, y, z, w].
 * @module avatar
 */
import * as THREE from 'three';

const RATE_HZ = 10;
const KEEPALIVE_MS = 1000;

/** @returns {number[]} a random saturated colour, sRGB RGBA in 0..1 */
function randomColor() {
  const c = new THREE.Color().setHSL(Math.random(), 0.75, 0.6, THREE.SRGBColorSpace);
  const rgb = c.getRGB({ r: 0, g: 0, b: 0 }, THREE.SRGBColorSpace);
  return [rgb.r, rgb.g, rgb.b, 1];
}

/** @typedef {{name: string, position: number[], rotation: number[]}} Component */

export class Avatars {
  /**
   * @param {import('./scene.js').MoleculeView} view
   * @param {import('./protocol.js').NanoverClient} client
   * @param {string} playerId
   * @param {string} name shown to the others
   */
  constructor(view, client, playerId, name) {
    this.view = view;
    this.client = client;
    this.playerId = playerId;
    this.name = name;
    this.color = randomColor();
    /** @type {Record<'left'|'right', {position: number[], rotation: number[]}|null>} set from VR */
    this.hands = { left: null, right: null };
    this.lastSent = -Infinity;
    this.lastBody = '';
    /** @type {Map<string, THREE.Group>} */
    this.others = new Map();
    this.group = new THREE.Group();
    view.scene.add(this.group);
    client.addEventListener('status', (e) => e.detail.status === 'open' && this.publish(true));
    client.addEventListener('state', () => this.showOthers());
  }

  /** @returns {string} our key in the shared state */
  get key() {
    return `avatar.${this.playerId}`;
  }

  /** @returns {Component[]} */
  components() {
    const cam = this.view.camera;
    const p = cam.getWorldPosition(new THREE.Vector3());
    const q = cam.getWorldQuaternion(new THREE.Quaternion());
    const list = [{ name: 'headset', position: p.toArray(), rotation: q.toArray() }];
    for (const side of /** @type {const} */ (['left', 'right'])) {
      const h = this.hands[side];
      if (h) list.push({ name: `hand.${side}`, position: h.position, rotation: h.rotation });
    }
    return list;
  }

  /**
   * Sends our avatar if it moved (at most RATE_HZ a second) or a second went by.
   * @param {boolean} [now] send whatever the time
   */
  publish(now = false) {
    const t = performance.now();
    if (!now && t - this.lastSent < 1000 / RATE_HZ) return;
    const body = {
      playerid: this.playerId,
      name: this.name,
      color: this.color,
      components: this.components().map((c) => ({
        ...c,
        position: c.position.map((x) => Math.round(x * 1e4) / 1e4),
        rotation: c.rotation.map((x) => Math.round(x * 1e4) / 1e4),
      })),
    };
    const text = JSON.stringify(body);
    if (!now && text === this.lastBody && t - this.lastSent < KEEPALIVE_MS) return;
    if (this.client.setState({ [this.key]: body })) {
      this.lastSent = t;
      this.lastBody = text;
    }
  }

  /** Redraws everyone else's avatars from the shared state. */
  showOthers() {
    const seen = new Set();
    for (const [key, a] of this.client.state) {
      if (!key.startsWith('avatar.') || key === this.key || !a) continue;
      seen.add(key);
      let g = this.others.get(key);
      if (!g) {
        g = new THREE.Group();
        this.others.set(key, g);
        this.group.add(g);
      }
      this.pose(g, a);
    }
    for (const [key, g] of this.others)
      if (!seen.has(key)) {
        this.group.remove(g);
        g.traverse((o) => o instanceof THREE.Mesh && (o.geometry.dispose(), o.material.dispose()));
        this.others.delete(key);
      }
  }

  /** @param {THREE.Group} g one user's meshes @param {any} avatar their shared value */
  pose(g, avatar) {
    const components = (Array.isArray(avatar.components) ? avatar.components : []).filter((c) => c && typeof c === 'object');
    const [r, gr, b] = Array.isArray(avatar.color) ? avatar.color : [1, 1, 1];
    const shapes = components.map((c) => (c.name === 'headset' ? 'cone' : 'sphere'));
    if (g.userData.shapes !== shapes.join()) {
      g.traverse((o) => o instanceof THREE.Mesh && (o.geometry.dispose(), o.material.dispose()));
      g.clear();
      for (const shape of shapes) {
        const geometry = shape === 'cone'
          ? new THREE.ConeGeometry(0.06, 0.15, 16).rotateX(-Math.PI / 2) // tip along -z, the view
          : new THREE.SphereGeometry(0.03, 12, 8);
        g.add(new THREE.Mesh(geometry, new THREE.MeshStandardMaterial()));
      }
      g.userData.shapes = shapes.join();
    }
    components.forEach((c, i) => {
      const m = /** @type {THREE.Mesh} */ (g.children[i]);
      /** @type {THREE.MeshStandardMaterial} */ (m.material).color.setRGB(r, gr, b, THREE.SRGBColorSpace);
      if (Array.isArray(c.position) && c.position.length === 3) m.position.fromArray(c.position);
      if (Array.isArray(c.rotation) && c.rotation.length === 4) m.quaternion.fromArray(c.rotation).normalize();
    });
  }
}
