/**
 * A NanoVer client over one WebSocket: frames merged into the current one, the shared state
 * (avatars, interactions) kept as a map, and commands answered through promises.
 *
 * Events (CustomEvent, `detail` as shown):
 * - `status`: `{status: 'connecting'|'open'|'closed'}`
 * - `frame`: `{frame, reset, changed}`: the merged frame, whether this one replaced what was there
 *   (`frame.index` 0), and the keys the message carried
 * - `state`: `{updates, removals}` as received
 * @module protocol
 */
import { decode, decodeFrameValues, encode } from './codec.js';

/** WebSocket.OPEN (a constant, so this module loads where WebSocket is not global: Node 20). */
const OPEN = 1;

/**
 * The server's WebSocket address for a page: the same host and port, with the page's `token`
 * query parameter passed on.
 * @param {Location|URL} location
 * @returns {string}
 */
export function serverUrlFor(location) {
  const url = new URL(location.href);
  const scheme = url.protocol === 'https:' ? 'wss:' : 'ws:';
  const token = url.searchParams.get('token');
  return `${scheme}//${url.host}/` + (token ? `?token=${encodeURIComponent(token)}` : '');
}

export class NanoverClient extends EventTarget {
  /**
   * @param {string} url `ws://host:port/` (with `?token=...` when the server needs one)
   * @param {{reconnectMs?: number}} [options] wait before reconnecting after a close (0: never)
   */
  constructor(url, { reconnectMs = 2000 } = {}) {
    super();
    this.url = url;
    this.reconnectMs = reconnectMs;
    /** @type {Record<string, any>} the current frame, merged */
    this.frame = {};
    /** How many frames arrived since the last reset. */
    this.frameCount = 0;
    /** @type {Map<string, any>} the shared state */
    this.state = new Map();
    /** @type {'connecting'|'open'|'closed'} */
    this.status = 'closed';
    /** @type {WebSocket|null} */
    this.socket = null;
    this.nextId = 1;
    /** @type {Map<number, {resolve: Function, reject: Function}>} */
    this.pending = new Map();
    this.closedByUs = false;
  }

  /** Opens the connection (and again after each close while `reconnectMs` > 0). */
  connect() {
    this.closedByUs = false;
    this.setStatus('connecting');
    const socket = new WebSocket(this.url);
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    socket.onopen = () => this.setStatus('open');
    socket.onmessage = (e) => this.receive(e.data);
    socket.onclose = () => {
      if (this.socket !== socket) return;
      this.socket = null;
      for (const { reject } of this.pending.values()) reject(new Error('disconnected'));
      this.pending.clear();
      this.state.clear();
      this.setStatus('closed');
      if (!this.closedByUs && this.reconnectMs > 0) setTimeout(() => this.connect(), this.reconnectMs);
    };
  }

  /** Closes the connection for good. */
  close() {
    this.closedByUs = true;
    this.socket?.close();
  }

  /** @param {'connecting'|'open'|'closed'} status */
  setStatus(status) {
    this.status = status;
    this.dispatchEvent(new CustomEvent('status', { detail: { status } }));
  }

  /** @param {ArrayBuffer} data one binary message */
  receive(data) {
    if (typeof data === 'string') return;
    const message = decode(new Uint8Array(data));
    if (message?.frame) this.mergeFrame(message.frame);
    if (message?.state) this.mergeState(message.state);
    if (message?.command) this.answer(message.command);
  }

  /** @param {Record<string, any>} raw */
  mergeFrame(raw) {
    const values = decodeFrameValues(raw);
    const reset = values['frame.index'] === 0;
    if (reset) {
      this.frame = values;
      this.frameCount = 0;
    } else {
      Object.assign(this.frame, values);
    }
    this.frameCount++;
    this.dispatchEvent(new CustomEvent('frame', { detail: { frame: this.frame, reset, changed: Object.keys(values) } }));
  }

  /** @param {{updates?: Record<string, any>, removals?: string[]}} change */
  mergeState({ updates = {}, removals = [] }) {
    for (const [key, value] of Object.entries(updates)) this.state.set(key, value);
    for (const key of removals) this.state.delete(key);
    this.dispatchEvent(new CustomEvent('state', { detail: { updates, removals } }));
  }

  /** @param {{request: {id?: number}, response?: any, exception?: string}} reply */
  answer(reply) {
    const waiting = this.pending.get(reply.request?.id);
    if (!waiting) return;
    this.pending.delete(reply.request.id);
    if ('exception' in reply) waiting.reject(new Error(String(reply.exception)));
    else waiting.resolve(reply.response);
  }

  /** @param {object} message @returns {boolean} whether it was sent */
  send(message) {
    if (this.socket?.readyState !== OPEN) return false;
    this.socket.send(encode(message));
    return true;
  }

  /**
   * Sets and removes shared keys (our copy follows when the server relays them back).
   * @param {Record<string, any>} updates
   * @param {string[]} [removals]
   */
  setState(updates, removals = []) {
    return this.send({ state: { updates, removals } });
  }

  /** @param {string[]} keys */
  removeState(keys) {
    return this.setState({}, keys);
  }

  /**
   * Runs a command on the server.
   * @param {string} name e.g. `playback/pause`, `tsg/set`
   * @param {Record<string, any>} [args]
   * @returns {Promise<any>} its response; rejected with the server's exception text
   */
  command(name, args = {}) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      if (!this.send({ command: { request: { name, arguments: args, id } } }))
        return reject(new Error('not connected'));
      this.pending.set(id, { resolve, reject });
    });
  }
}
