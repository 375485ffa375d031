/**
 * Dragging a particle with the mouse (or a touch): a press on a particle starts an
 * Interaction that pulls it towards the point under the pointer in the plane through the
 * particle facing the camera; the release ends it. Orbiting is off meanwhile.
 * @module drag
 */
import * as THREE from 'three';
import { Interaction } from './interaction.js';

export class ParticleDrag {
  /**
   * @param {import('./scene.js').MoleculeView} view
   * @param {import('./protocol.js').NanoverClient} client
   * @param {() => string} playerId
   */
  constructor(view, client, playerId) {
    this.view = view;
    this.client = client;
    this.playerId = playerId;
    this.raycaster = new THREE.Raycaster();
    this.plane = new THREE.Plane();
    /** @type {Interaction|null} */
    this.active = null;
    /** @type {number|null} */
    this.pointerId = null;
    const el = view.renderer.domElement;
    // Capture: before OrbitControls' own pointerdown on the same element.
    el.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    el.addEventListener('pointermove', (e) => this.move(e));
    el.addEventListener('pointerup', (e) => this.up(e));
    el.addEventListener('pointercancel', (e) => this.up(e));
  }

  /** @param {PointerEvent} e @returns {THREE.Ray} the ray under the pointer */
  ray(e) {
    const rect = this.view.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, 1 - ((e.clientY - rect.top) / rect.height) * 2);
    this.raycaster.setFromCamera(ndc, this.view.camera);
    return this.raycaster.ray;
  }

  /** @param {PointerEvent} e */
  down(e) {
    if (e.button !== 0 || this.active || !this.view.particles || this.view.renderer.xr.isPresenting) return;
    this.ray(e);
    const hit = this.raycaster.intersectObject(this.view.particles, false)[0];
    if (!hit || hit.instanceId === undefined) return;
    const centre = this.view.worldPosition(hit.instanceId);
    const normal = this.view.camera.getWorldDirection(new THREE.Vector3());
    this.plane.setFromNormalAndCoplanarPoint(normal, centre);
    this.view.controls.enabled = false;
    this.pointerId = e.pointerId;
    this.view.renderer.domElement.setPointerCapture?.(e.pointerId);
    this.active = new Interaction(this.client, this.playerId(), [hit.instanceId], this.view.toSimulation(centre));
    e.preventDefault();
    e.stopImmediatePropagation();
  }

  /** @param {PointerEvent} e */
  move(e) {
    if (!this.active || e.pointerId !== this.pointerId) return;
    const point = this.ray(e).intersectPlane(this.plane, new THREE.Vector3());
    if (point) this.active.moveTo(this.view.toSimulation(point));
  }

  /** @param {PointerEvent} e */
  up(e) {
    if (!this.active || e.pointerId !== this.pointerId) return;
    this.active.end();
    this.active = null;
    this.pointerId = null;
    this.view.controls.enabled = true;
  }

  /** Whether a particle is being dragged. */
  get dragging() {
    return this.active !== null;
  }
}
