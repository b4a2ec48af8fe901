// Decodes the ground's binary map frames, 'TFM3' (layout and limits: ground/map_frame.h). The
// bytes come from the network: every size is checked against a limit before anything is
// allocated, and a malformed frame throws an Error naming what is wrong and the limit.
export const MAP_FRAME_MAGIC = 0x334d4654;  // 'TFM3'
export const HEADER_BYTES = 56;
export const MAX_VOXELS = 1 << 22;          // added + removed
export const MAX_BOX_CELLS = 1 << 16;       // per axis
export const MAX_VARINT_BYTES = 7;
export const MAX_FRAME_BYTES = 32 << 20;
const MIN_VOXEL_M = 1e-3;
const MAX_VOXEL_M = 10;

function fail(why) { throw new Error(`map frame: ${why}`); }

function readHeader(buffer) {
  if (!(buffer instanceof ArrayBuffer)) fail('not binary');
  if (buffer.byteLength < HEADER_BYTES) fail(`shorter than its ${HEADER_BYTES}-byte header`);
  if (buffer.byteLength > MAX_FRAME_BYTES) fail(`${buffer.byteLength} bytes, limit ${MAX_FRAME_BYTES}`);
  const v = new DataView(buffer);
  const magic = v.getUint32(0, true);
  if (magic !== MAP_FRAME_MAGIC) fail(`bad magic 0x${magic.toString(16).padStart(8, '0')}, expected 'TFM3'`);
  const h = {
    kind: v.getUint8(4),
    sequence: Number(v.getBigUint64(8, true)),
    voxelSize: v.getFloat32(16, true),
    boxMin: [0, 1, 2].map((a) => v.getInt32(20 + 4 * a, true)),
    boxSize: [0, 1, 2].map((a) => v.getUint32(32 + 4 * a, true)),
    added: v.getUint32(44, true),
    removed: v.getUint32(48, true),
    bodyBytes: v.getUint32(52, true),
  };
  if (h.kind > 1) fail(`unknown kind ${h.kind}`);
  if (v.getUint8(5) || v.getUint8(6) || v.getUint8(7)) fail('reserved header bytes 5-7 are not 0');
  checkCounts(h);
  return h;
}

function checkCounts(h) {
  const voxels = h.added + h.removed;
  if (voxels > MAX_VOXELS) fail(`${voxels} voxels, limit ${MAX_VOXELS}`);
  if (h.kind === 0 && h.removed !== 0) fail('full frame with removed voxels');
  if (voxels === 0) return;
  if (!(h.voxelSize >= MIN_VOXEL_M && h.voxelSize <= MAX_VOXEL_M)) {
    fail(`voxel edge ${h.voxelSize} m outside [0.001, 10] m`);
  }
  for (let a = 0; a < 3; ++a) {
    if (h.boxSize[a] < 1 || h.boxSize[a] > MAX_BOX_CELLS) {
      fail(`box size ${h.boxSize[a]} cells on axis ${a} outside [1, ${MAX_BOX_CELLS}]`);
    }
    if (h.boxMin[a] + h.boxSize[a] - 1 > 0x7fffffff) fail(`box on axis ${a} runs past cell 2^31 - 1`);
  }
  if (h.bodyBytes < voxels || h.bodyBytes > MAX_VARINT_BYTES * voxels) {
    fail(`declared body of ${h.bodyBytes} bytes for ${voxels} voxels (1 to 7 bytes each)`);
  }
}

// Inflates the zlib stream into exactly `expected` bytes, stopping as soon as it would exceed them.
async function inflateExact(bytes, expected) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  const reader = stream.getReader();
  const out = new Uint8Array(expected);
  let filled = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      if (filled + value.length > expected) {
        reader.cancel().catch(() => {});
        fail(`body inflates to more than its declared ${expected} bytes`);
      }
      out.set(value, filled);
      filled += value.length;
    }
  } catch (e) {
    if (e.message.startsWith('map frame:')) throw e;
    fail(`corrupt or truncated zlib stream (${e.message})`);
  }
  if (filled !== expected) fail(`body inflates to ${filled} bytes, declared ${expected}`);
  return out;
}

// `count` gap-coded linear indices from body[pos]: centres into out (x, y, z per voxel).
function readCells(body, pos, count, h, list) {
  const [nx, ny, nz] = h.boxSize;
  const cells = nx * ny * nz;  // < 2^48: exact in a double
  const out = new Float32Array(3 * count);
  const s = h.voxelSize;
  let next = 0;
  for (let k = 0; k < count; ++k) {
    let gap = 0;
    let scale = 1;
    for (let n = 0; ; ++n) {
      if (pos >= body.length) fail(`${list}: body ends inside voxel ${k}`);
      if (n >= MAX_VARINT_BYTES) fail(`${list}: varint over 7 bytes`);
      const byte = body[pos++];
      gap += (byte & 0x7f) * scale;  // multiply, not shift: JS shifts are 32-bit
      scale *= 128;
      if (!(byte & 0x80)) break;
    }
    const index = next + gap;
    if (index >= cells) fail(`${list}: voxel ${k} at index ${index} outside the box of ${cells} cells`);
    next = index + 1;
    const z = index % nz;
    const xy = (index - z) / nz;
    const y = xy % ny;
    const x = (xy - y) / ny;
    out[3 * k] = (h.boxMin[0] + x + 0.5) * s;
    out[3 * k + 1] = (h.boxMin[1] + y + 0.5) * s;
    out[3 * k + 2] = (h.boxMin[2] + z + 0.5) * s;
  }
  return [out, pos];
}

// -> { full, sequence, voxelSize, added: Float32Array xyz, removed: Float32Array xyz }
export async function decodeMapFrame(buffer) {
  const h = readHeader(buffer);
  const body = await inflateExact(new Uint8Array(buffer, HEADER_BYTES), h.bodyBytes);
  const [added, pos] = readCells(body, 0, h.added, h, 'added');
  const [removed, end] = readCells(body, pos, h.removed, h, 'removed');
  if (end !== body.length) fail(`${body.length - end} body bytes unread`);
  return { full: h.kind === 0, sequence: h.sequence, voxelSize: h.voxelSize, added, removed };
}
