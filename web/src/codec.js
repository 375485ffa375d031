/**
 * MessagePack encoding and decoding for NanoVer messages, and views of the binary fields of a
 * frame as typed arrays.
 *
 * msgpackr gives `bin` values as Uint8Array (a Buffer, its subclass, under Node) that usually
 * start at an offset of the message which is not a multiple of 4, so typed views are made on a
 * copy then. The protocol's numbers are little-endian whatever the machine.
 * @module codec
 */
import { Packr, Unpackr } from 'msgpackr';

const packr = new Packr({ useRecords: false, encodeUndefinedAsNil: true });
const unpackr = new Unpackr({ useRecords: false, mapsAsObjects: true, int64AsType: 'number' });

/** @param {object} message @returns {Uint8Array} one MessagePack map */
export function encode(message) {
  return packr.pack(message);
}

/** @param {ArrayBuffer|Uint8Array} bytes one MessagePack value @returns {any} */
export function decode(bytes) {
  return unpackr.unpack(bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes));
}

const littleEndianHost = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/**
 * A typed array of `Type` over little-endian bytes.
 * @template {Float32ArrayConstructor|Uint32ArrayConstructor} T
 * @param {Uint8Array|ArrayLike<number>} bytes a `bin` value (anything else is returned as it is)
 * @param {T} Type Float32Array or Uint32Array
 * @returns {InstanceType<T>}
 */
export function littleEndianArray(bytes, Type) {
  if (bytes instanceof Type) return /** @type {InstanceType<T>} */ (bytes);
  if (!(bytes instanceof Uint8Array)) return /** @type {InstanceType<T>} */ (Type.from(bytes ?? []));
  const size = Type.BYTES_PER_ELEMENT;
  const n = Math.floor(bytes.byteLength / size);
  if (littleEndianHost) {
    const aligned = bytes.byteOffset % size === 0 ? bytes : bytes.slice();
    return /** @type {InstanceType<T>} */ (new Type(aligned.buffer, aligned.byteOffset, n));
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Type(n);
  for (let i = 0; i < n; i++)
    out[i] = Type === Float32Array ? view.getFloat32(i * size, true) : view.getUint32(i * size, true);
  return /** @type {InstanceType<T>} */ (out);
}

/** The frame keys that hold binary arrays, and the element type of each. */
const ARRAY_KEYS = {
  'particle.positions': Float32Array,
  'particle.radii': Float32Array,
  'particle.residues': Uint32Array,
  'bond.pairs': Uint32Array,
  'residue.chains': Uint32Array,
};

/**
 * A frame's values with the binary arrays as typed arrays (float32 and uint32 little-endian;
 * colours and elements stay Uint8Array).
 * @param {Record<string, any>} raw a decoded frame map
 * @returns {Record<string, any>}
 */
export function decodeFrameValues(raw) {
  const out = {};
  for (const [key, value] of Object.entries(raw)) {
    const Type = ARRAY_KEYS[key];
    out[key] = Type && value != null ? littleEndianArray(value, Type) : value;
  }
  return out;
}
