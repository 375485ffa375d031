/**
 * The browser client: connects to the server that served the page, shows its frames, and
 * wires dragging, the panel, avatars and VR together. `window.tsg` holds hooks for tests
 * and the console; `document.body.dataset.frameIndex` follows the latest frame.
 * @module main
 */
import './style.css';
import { Avatars } from './avatar.js';
import { ParticleDrag } from './drag.js';
import { randomId } from './ids.js';
import { Panel } from './panel.js';
import { NanoverClient, serverUrlFor } from './protocol.js';
import { MoleculeView } from './scene.js';
import { XRInput } from './xr.js';

const playerId = randomId();
const params = new URL(location.href).searchParams;
const name = params.get('name') || `browser ${playerId.slice(0, 4)}`;

const client = new NanoverClient(serverUrlFor(location));
const view = new MoleculeView(/** @type {HTMLElement} */ (document.getElementById('view')));
const avatars = new Avatars(view, client, playerId, name);
const drag = new ParticleDrag(view, client, () => playerId);
const panel = new Panel(/** @type {HTMLElement} */ (document.getElementById('panel')), client, () => playerId);
const xr = new XRInput(view, client, avatars, /** @type {HTMLElement} */ (document.getElementById('panel')));

let pose = null; // the shared `scene` pose last applied
client.addEventListener('state', () => {
  if (client.state.get('scene') === pose) return;
  pose = client.state.get('scene');
  view.setPose(pose);
});

client.addEventListener('frame', (e) => {
  const { frame, reset } = e.detail;
  view.setFrame(frame, reset);
  document.body.dataset.frameIndex = String(frame['frame.index']);
});

view.renderer.setAnimationLoop(() => {
  xr.update();
  if (!view.renderer.xr.isPresenting) view.controls.update();
  avatars.publish();
  view.renderer.render(view.scene, view.camera);
});

client.connect();
xr.offer();

/** Hooks for tests and the console. */
window.tsg = {
  client,
  view,
  panel,
  xr,
  drag,
  playerId,
  get frameCount() {
    return client.frameCount;
  },
  /** @param {number} i @returns {{x: number, y: number}} page pixels of particle i */
  screenPosition: (i) => view.screenPosition(i),
  /** @param {number} i @returns {number[]} particle i's centre in the room (metres) */
  worldPosition: (i) => view.worldPosition(i).toArray(),
  /** @param {number} i @returns {number[]} particle i's position (nm) */
  position: (i) => Array.from(view.positions.subarray(3 * i, 3 * i + 3)),
};
