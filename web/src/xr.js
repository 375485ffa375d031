/**
 * WebXR: an "Enter VR" button where `navigator.xr` offers immersive-vr. In the session each
 * controller or tracked hand moves our avatar's hand.left / hand.right, and grabs: a
 * controller's select (trigger), or a hand's pinch (thumb tip and index tip within
 * `PINCH_M`), within `GRAB_M` of a particle's surface starts an Interaction on the nearest
 * particle that follows the controller or the pinch point until selectend or unpinch.
 * The model stays where scene.js puts it: about 1 m in front of the origin of 'local-floor',
 * 1 m across. On a server that makes our avatar's hands particle hands, their feedback comes
 * back as `haptics.<playerid>`: each controller pulses while its hand touches, at its strongest
 * glove pressure (a light touch at TOUCH_LEVEL).
 * @module xr
 */
import * as THREE from 'three';
import { Interaction } from './interaction.js';

/** Thumb tip to index tip for a pinch (metres). */
export const PINCH_M = 0.025;
/** A pinch ends past this (a little hysteresis against flicker). */
const UNPINCH_M = 0.035;
/** How near a particle a grab must start (metres in the room). */
export const GRAB_M = 0.05;
/** Each pulse of a controller's vibration while its hand touches (ms). */
const PULSE_MS = 50;
/** The vibration of a touch too light for the glove's first pressure level (of 1). */
const TOUCH_LEVEL = 0.2;

/**
 * One input source's slot (three.js numbers them 0 and 1).
 * @typedef {{
 *   controller: THREE.Group, hand: THREE.XRHandSpace, cursor: THREE.Mesh,
 *   source: XRInputSource|null, pinched: boolean, grab: Interaction|null, pulsed?: number
 * }} Slot
 */

export class XRInput {
  /**
   * @param {import('./scene.js').MoleculeView} view
   * @param {import('./protocol.js').NanoverClient} client
   * @param {import('./avatar.js').Avatars} avatars
   * @param {HTMLElement} buttonParent where the Enter VR button goes
   */
  constructor(view, client, avatars, buttonParent) {
    this.view = view;
    this.client = client;
    this.avatars = avatars;
    this.buttonParent = buttonParent;
    /** @type {XRSession|null} */
    this.session = null;
    /** @type {HTMLButtonElement|null} */
    this.button = null;
    /** How many grabs have started, and how many haptic pulses (for tests). */
    this.grabCount = 0;
    this.pulseCount = 0;
    view.renderer.xr.enabled = true;
    view.renderer.xr.setReferenceSpaceType('local-floor');
    /** @type {Slot[]} */
    this.slots = [0, 1].map((i) => this.makeSlot(i));
    this.saved = null;
  }

  /** Shows the button if immersive VR is there. @returns {Promise<boolean>} */
  async offer() {
    let ok = false;
    try {
      ok = Boolean(await navigator.xr?.isSessionSupported('immersive-vr'));
    } catch {
      ok = false;
    }
    if (!ok) return false;
    this.button = Object.assign(document.createElement('button'), {
      id: 'enter-vr',
      textContent: 'Enter VR',
      onclick: () => (this.session ? this.session.end() : this.start()),
    });
    this.buttonParent.append(this.button);
    return true;
  }

  /** Starts the immersive session (from a click: browsers want a user gesture). */
  async start() {
    const session = await navigator.xr.requestSession('immersive-vr', {
      optionalFeatures: ['local-floor', 'hand-tracking'],
    });
    const cam = this.view.camera;
    this.saved = { position: cam.position.clone(), quaternion: cam.quaternion.clone(), target: this.view.controls.target.clone() };
    this.view.controls.enabled = false;
    session.addEventListener('end', () => this.ended());
    await this.view.renderer.xr.setSession(session);
    this.session = session;
    if (this.button) this.button.textContent = 'Exit VR';
  }

  ended() {
    this.session = null;
    for (const slot of this.slots) {
      this.release(slot);
      slot.cursor.visible = false;
    }
    this.avatars.hands = { left: null, right: null };
    if (this.saved) {
      this.view.camera.position.copy(this.saved.position);
      this.view.camera.quaternion.copy(this.saved.quaternion);
      this.view.controls.target.copy(this.saved.target);
    }
    this.view.controls.enabled = true;
    this.view.resize();
    if (this.button) this.button.textContent = 'Enter VR';
  }

  /** @param {number} i @returns {Slot} */
  makeSlot(i) {
    const xr = this.view.renderer.xr;
    const controller = xr.getController(i);
    const hand = xr.getHand(i);
    const cursor = new THREE.Mesh(new THREE.SphereGeometry(0.008, 12, 8), new THREE.MeshBasicMaterial({ color: 0xffffff }));
    cursor.visible = false;
    this.view.scene.add(controller, hand, cursor);
    /** @type {Slot} */
    const slot = { controller, hand, cursor, source: null, pinched: false, grab: null };
    controller.addEventListener('connected', (e) => (slot.source = e.data));
    controller.addEventListener('disconnected', () => {
      this.release(slot);
      const side = slot.source?.handedness;
      if (side === 'left' || side === 'right') this.avatars.hands[side] = null;
      slot.source = null;
      slot.pinched = false;
      cursor.visible = false;
    });
    // Hands grab by our own pinch test below, not the browser's select.
    controller.addEventListener('selectstart', () => slot.source && !slot.source.hand && this.grab(slot, this.point(slot)));
    controller.addEventListener('selectend', () => slot.source && !slot.source.hand && this.release(slot));
    return slot;
  }

  /**
   * Where a slot grabs: the controller's aim origin, or midway between thumb and index tips.
   * @param {Slot} slot
   * @returns {THREE.Vector3|null} room metres
   */
  point(slot) {
    if (slot.source?.hand) {
      const thumb = slot.hand.joints['thumb-tip'];
      const index = slot.hand.joints['index-finger-tip'];
      if (!thumb?.visible || !index?.visible) return null;
      return thumb.getWorldPosition(new THREE.Vector3()).add(index.getWorldPosition(new THREE.Vector3())).multiplyScalar(0.5);
    }
    return slot.controller.visible ? slot.controller.getWorldPosition(new THREE.Vector3()) : null;
  }

  /** @param {Slot} slot @param {THREE.Vector3|null} at */
  grab(slot, at) {
    if (!at || slot.grab) return;
    const near = this.view.nearestParticle(at);
    if (near.index < 0 || near.distance > GRAB_M) return;
    slot.grab = new Interaction(this.client, this.avatars.playerId, [near.index], this.view.toSimulation(at));
    this.grabCount++;
  }

  /** @param {Slot} slot */
  release(slot) {
    slot.grab?.end();
    slot.grab = null;
  }

  /**
   * Our hands' feedback from the server: while any of a hand's six sites feels a force, its
   * controller vibrates at the strongest glove pressure (0-255 as a fraction), at least
   * TOUCH_LEVEL, a pulse every PULSE_MS.
   */
  feel() {
    const haptics = this.client.state.get(`haptics.${this.avatars.playerId}`);
    const now = performance.now();
    for (const slot of this.slots) {
      const side = slot.source?.handedness;
      const hand = haptics?.[`hand.${side}`];
      const most = (/** @type {unknown} */ a) => (Array.isArray(a) ? Math.max(0, ...a.filter(Number.isFinite)) : 0);
      const level = most(hand?.force_n) > 0 ? Math.max(most(hand?.pressure) / 255, TOUCH_LEVEL) : 0;
      const actuator = slot.source?.gamepad?.hapticActuators?.[0];
      if (level <= 0 || !actuator || now - (slot.pulsed ?? -Infinity) < PULSE_MS) continue;
      actuator.pulse(Math.min(level, 1), PULSE_MS);
      slot.pulsed = now;
      this.pulseCount++;
    }
  }

  /** Each frame in the session: pinches, grabs following, our avatar's hands and their feedback. */
  update() {
    if (!this.view.renderer.xr.isPresenting) return;
    this.feel();
    this.view.scene.updateMatrixWorld();
    for (const slot of this.slots) {
      const side = slot.source?.handedness;
      if (!slot.source || (side !== 'left' && side !== 'right')) continue;
      if (slot.source.hand) {
        const thumb = slot.hand.joints['thumb-tip'];
        const index = slot.hand.joints['index-finger-tip'];
        if (thumb?.visible && index?.visible) {
          const d = thumb.getWorldPosition(new THREE.Vector3()).distanceTo(index.getWorldPosition(new THREE.Vector3()));
          if (!slot.pinched && d < PINCH_M) {
            slot.pinched = true;
            this.grab(slot, this.point(slot));
          } else if (slot.pinched && d > UNPINCH_M) {
            slot.pinched = false;
            this.release(slot);
          }
        }
      }
      const at = this.point(slot);
      slot.cursor.visible = at !== null;
      if (at) slot.cursor.position.copy(at);
      /** @type {THREE.MeshBasicMaterial} */ (slot.cursor.material).color.set(slot.grab ? 0xffcc33 : 0xffffff);
      if (slot.grab && at) slot.grab.moveTo(this.view.toSimulation(at));
      const pose = slot.source.hand ? slot.hand.joints.wrist : slot.controller;
      this.avatars.hands[side] = pose?.visible !== false && pose
        ? {
            position: pose.getWorldPosition(new THREE.Vector3()).toArray(),
            rotation: pose.getWorldQuaternion(new THREE.Quaternion()).toArray(),
          }
        : null;
    }
  }
}
