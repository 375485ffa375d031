/**
 * One user's pull on particles: the shared key `interaction.<uuid>` set while it lasts (its
 * position sent at most `RATE_HZ` times a second, the latest always) and removed at the end.
 * @module interaction
 */
import { randomId } from './ids.js';

const RATE_HZ = 30;

export class Interaction {
  /**
   * @param {import('./protocol.js').NanoverClient} client
   * @param {string} playerId the owner (our avatar's id)
   * @param {number[]} particles indices
   * @param {number[]} position where to pull them (nm, simulation space)
   */
  constructor(client, playerId, particles, position) {
    this.client = client;
    this.key = `interaction.${randomId()}`;
    this.body = {
      position,
      particles,
      interaction_type: 'spring',
      scale: 1000,
      max_force: 1e6,
      'owner.id': playerId,
    };
    this.lastSent = 0;
    /** @type {ReturnType<typeof setTimeout>|null} */
    this.timer = null;
    this.ended = false;
    this.publish();
  }

  /** @param {number[]} position the new target (nm) */
  moveTo(position) {
    if (this.ended) return;
    this.body.position = position;
    const wait = this.lastSent + 1000 / RATE_HZ - performance.now();
    if (wait <= 0) this.publish();
    else if (!this.timer) this.timer = setTimeout(() => this.publish(), wait);
  }

  publish() {
    this.timer = null;
    if (this.ended) return;
    this.lastSent = performance.now();
    this.client.setState({ [this.key]: this.body });
  }

  /** Releases the particles. */
  end() {
    if (this.ended) return;
    this.ended = true;
    if (this.timer) clearTimeout(this.timer);
    this.client.removeState([this.key]);
  }
}
