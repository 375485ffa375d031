// A NanoVer client for the tests, in Node on ws and msgpackr, written apart from the page's
// (web/src/protocol.js) so the two check each other.
import { createRequire } from 'node:module';

const require = createRequire(new URL('../../web/package.json', import.meta.url));
const WebSocket = require('ws');
const { Packr, Unpackr } = require('msgpackr');

const packr = new Packr({ useRecords: false });
const unpackr = new Unpackr({ useRecords: false, mapsAsObjects: true, int64AsType: 'number' });

/** @param {Uint8Array} b @returns {Float32Array} little-endian float32s */
function float32s(b) {
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  const out = new Float32Array(b.byteLength / 4);
  for (let i = 0; i < out.length; i++) out[i] = view.getFloat32(4 * i, true);
  return out;
}

/** @param {Uint8Array} b @returns {Uint32Array} little-endian uint32s */
function uint32s(b) {
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  const out = new Uint32Array(b.byteLength / 4);
  for (let i = 0; i < out.length; i++) out[i] = view.getUint32(4 * i, true);
  return out;
}

export class TestClient {
  /** @param {string} url */
  static async connect(url) {
    const c = new TestClient(url);
    await new Promise((resolve, reject) => {
      c.ws.once('open', resolve);
      c.ws.once('error', reject);
    });
    return c;
  }

  constructor(url) {
    this.ws = new WebSocket(url);
    this.frame = {};
    /** @type {Float32Array|null} */
    this.positions = null;
    this.state = new Map();
    this.nextId = 1;
    this.pending = new Map();
    this.ws.on('message', (data) => this.receive(unpackr.unpack(data)));
  }

  receive(m) {
    if (m.frame) {
      if (m.frame['frame.index'] === 0) this.frame = {};
      Object.assign(this.frame, m.frame);
      if (m.frame['particle.positions']) this.positions = float32s(m.frame['particle.positions']);
      if (m.frame['particle.residues']) this.frame['particle.residues'] = uint32s(m.frame['particle.residues']);
    }
    if (m.state) {
      for (const [k, v] of Object.entries(m.state.updates ?? {})) this.state.set(k, v);
      for (const k of m.state.removals ?? []) this.state.delete(k);
    }
    if (m.command) {
      const p = this.pending.get(m.command.request?.id);
      if (p) {
        this.pending.delete(m.command.request.id);
        'exception' in m.command ? p.reject(new Error(m.command.exception)) : p.resolve(m.command.response);
      }
    }
  }

  /** @param {number} i @returns {number[]} particle i (nm) */
  position(i) {
    return Array.from(this.positions.subarray(3 * i, 3 * i + 3));
  }

  command(name, args = {}) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.ws.send(packr.pack({ command: { request: { name, arguments: args, id } } }));
    });
  }

  /** Waits until `test()` is true (checked every 50 ms). */
  async until(test, what, timeoutMs = 15000) {
    const end = Date.now() + timeoutMs;
    for (;;) {
      const v = test();
      if (v) return v;
      if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
      await new Promise((r) => setTimeout(r, 50));
    }
  }

  close() {
    this.ws.close();
  }
}
