// The page's NanoVer client (web/src/protocol.js, codec.js) in Node, without a browser or a
// server: frames merged, binary fields as little-endian typed arrays, state, commands.
//   node --test tests/web/protocol.test.mjs
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { decode, encode, littleEndianArray } from '../../web/src/codec.js';
import { NanoverClient, serverUrlFor } from '../../web/src/protocol.js';

/** Little-endian bytes of float32s, at an odd offset of a bigger buffer (as in a message). */
function f32bytes(values) {
  const b = new Uint8Array(1 + 4 * values.length).subarray(1);
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  values.forEach((v, i) => view.setFloat32(4 * i, v, true));
  return b;
}
function u32bytes(values) {
  const b = new Uint8Array(3 + 4 * values.length).subarray(3);
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  values.forEach((v, i) => view.setUint32(4 * i, v, true));
  return b;
}

/** A client whose socket records what it sends. */
function offlineClient() {
  const c = new NanoverClient('ws://unused/', { reconnectMs: 0 });
  const sent = [];
  c.socket = { readyState: 1, send: (bytes) => sent.push(decode(bytes)), close() {} };
  c.status = 'open';
  return { c, sent };
}

test('binary fields decode as little-endian typed arrays wherever they start', () => {
  assert.deepEqual(Array.from(littleEndianArray(f32bytes([1.5, -2, 3.25]), Float32Array)), [1.5, -2, 3.25]);
  assert.deepEqual(Array.from(littleEndianArray(u32bytes([0, 7, 4294967295]), Uint32Array)), [0, 7, 4294967295]);
});

test('a message round trip keeps bin as Uint8Array', () => {
  const m = decode(encode({ frame: { 'particle.colors': new Uint8Array([1, 2, 3, 255]) } }));
  assert.ok(m.frame['particle.colors'] instanceof Uint8Array);
  assert.deepEqual(Array.from(m.frame['particle.colors']), [1, 2, 3, 255]);
});

test('frames: index 0 replaces, later ones merge', () => {
  const { c } = offlineClient();
  const events = [];
  c.addEventListener('frame', (e) => events.push(e.detail.reset));
  c.receive(encode({ frame: {
    'frame.index': 0, 'particle.count': 2, 'particle.positions': f32bytes([0, 1, 2, 3, 4, 5]),
    'particle.radii': f32bytes([0.5, 0.25]), 'bond.pairs': u32bytes([0, 1]), 'system.simulation.counter': 10,
  } }));
  assert.ok(c.frame['particle.positions'] instanceof Float32Array);
  assert.deepEqual(Array.from(c.frame['bond.pairs']), [0, 1]);
  c.receive(encode({ frame: { 'frame.index': 5, 'particle.positions': f32bytes([9, 1, 2, 3, 4, 5]), 'system.simulation.counter': 20 } }));
  assert.equal(c.frame['particle.positions'][0], 9);
  assert.equal(c.frame['particle.count'], 2, 'kept from the first frame');
  assert.equal(c.frame['system.simulation.counter'], 20);
  assert.equal(c.frameCount, 2);
  c.receive(encode({ frame: { 'frame.index': 0, 'particle.count': 1, 'particle.positions': f32bytes([1, 1, 1]) } }));
  assert.equal(c.frame['bond.pairs'], undefined, 'a reset drops what was there');
  assert.equal(c.frameCount, 1);
  assert.deepEqual(events, [true, false, true]);
});

test('state: updates and removals', () => {
  const { c } = offlineClient();
  c.receive(encode({ state: { updates: { 'avatar.a': { name: 'a' }, 'interaction.x': { particles: [1] } }, removals: [] } }));
  c.receive(encode({ state: { updates: {}, removals: ['interaction.x'] } }));
  assert.deepEqual([...c.state.keys()], ['avatar.a']);
});

test('commands: ids, responses and exceptions', async () => {
  const { c, sent } = offlineClient();
  const a = c.command('tsg/parameters');
  const b = c.command('tsg/set', { table: 'object', object: 'mt', key: 'k_pp', value: -1 });
  assert.equal(sent.length, 2);
  const [ra, rb] = sent.map((m) => m.command.request);
  assert.notEqual(ra.id, rb.id);
  assert.deepEqual(rb.arguments, { table: 'object', object: 'mt', key: 'k_pp', value: -1 });
  c.receive(encode({ command: { request: rb, exception: 'k_pp must be > 0' } }));
  c.receive(encode({ command: { request: ra, response: { paused: true } } }));
  assert.deepEqual(await a, { paused: true });
  await assert.rejects(b, /k_pp must be > 0/);
});

test('the server address comes from the page, with its token', () => {
  assert.equal(serverUrlFor(new URL('http://127.0.0.1:38801/')), 'ws://127.0.0.1:38801/');
  assert.equal(serverUrlFor(new URL('https://host:9/x/index.html?token=a%20b&name=z')), 'wss://host:9/?token=a%20b');
});
