// The dashboard's map frame decoder (web/www/map_frame.js) on hostile input, in Node (the same
// DecompressionStream as the browser). Frames are built here with CompressionStream('deflate'), the
// zlib format the ground writes; the e2e test decodes the ground's own frames in Chromium.
//   node map_frame_js.test.mjs <repo root>
import assert from 'node:assert/strict';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const root = process.argv[2];
const { decodeMapFrame, HEADER_BYTES, MAX_VOXELS } =
  await import(pathToFileURL(path.join(root, 'web/www/map_frame.js')).href);

async function deflate(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new CompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// Header of a delta frame, 0.04 m voxels, box at cell (-3, -2, 0) of 4x4x4 cells, then body.
async function frame(body, { added, removed = 0, kind = 1, declared = body.length } = {}) {
  const packed = await deflate(Uint8Array.from(body));
  const buffer = new ArrayBuffer(HEADER_BYTES + packed.length);
  const v = new DataView(buffer);
  v.setUint32(0, 0x334d4654, true);
  v.setUint8(4, kind);
  v.setBigUint64(8, 42n, true);
  v.setFloat32(16, 0.04, true);
  [-3, -2, 0].forEach((c, a) => v.setInt32(20 + 4 * a, c, true));
  [4, 4, 4].forEach((n, a) => v.setUint32(32 + 4 * a, n, true));
  v.setUint32(44, added, true);
  v.setUint32(48, removed, true);
  v.setUint32(52, declared, true);
  new Uint8Array(buffer).set(packed, HEADER_BYTES);
  return buffer;
}

async function refused(buffer, message) {
  await assert.rejects(decodeMapFrame(buffer), (e) => {
    assert.equal(e.message, message);
    return true;
  });
}

let passed = 0;
async function test(name, fn) {
  await fn();
  passed += 1;
  console.log(`ok ${name}`);
}

await test('decodes cells to centres in box order', async () => {
  // Index 0 = cell (-3, -2, 0); index 1 (gap 0) = (-3, -2, 1); index 16 + 4 + 1 = (-2, -1, 1).
  const f = await decodeMapFrame(await frame([0, 0, 19, 5], { added: 3, removed: 1 }));
  assert.equal(f.full, false);
  assert.equal(f.sequence, 42);
  const near = (a, b) => a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) < 1e-6, `${a} vs ${b}`));
  near(Array.from(f.added), [-0.1, -0.06, 0.02, -0.1, -0.06, 0.06, -0.06, -0.02, 0.06]);
  near(Array.from(f.removed), [-0.1, -0.02, 0.06]);  // removed restarts at 0: index 5 = (-3, -1, 1)
});

await test('refuses malformed headers, naming the limit', async () => {
  await refused(new ArrayBuffer(55), 'map frame: shorter than its 56-byte header');
  const old = await frame([0], { added: 1 });
  new DataView(old).setUint32(0, 0x324d4654, true);
  await refused(old, "map frame: bad magic 0x324d4654, expected 'TFM3'");
  await refused(await frame([0], { added: MAX_VOXELS, removed: 1 }),
                'map frame: 4194305 voxels, limit 4194304');
  await refused(await frame([0], { added: 1, removed: 1, kind: 0 }),
                'map frame: full frame with removed voxels');
  await refused(await frame([0], { added: 1, declared: 8 }),
                'map frame: declared body of 8 bytes for 1 voxels (1 to 7 bytes each)');
  const wide = await frame([0], { added: 1 });
  new DataView(wide).setUint32(36, 65537, true);
  await refused(wide, 'map frame: box size 65537 cells on axis 1 outside [1, 65536]');
  const nan = await frame([0], { added: 1 });
  new DataView(nan).setFloat32(16, NaN, true);
  await refused(nan, 'map frame: voxel edge NaN m outside [0.001, 10] m');
});

await test('refuses hostile bodies', async () => {
  // A bomb: 1 MB of zeros declared as 4 bytes stops at the first chunk past 4 bytes.
  await refused(await frame(new Uint8Array(1 << 20), { added: 4, declared: 4 }),
                'map frame: body inflates to more than its declared 4 bytes');
  await refused(await frame([64], { added: 1 }),
                'map frame: added: voxel 0 at index 64 outside the box of 64 cells');
  await refused(await frame([63, 0], { added: 2 }),
                'map frame: added: voxel 1 at index 64 outside the box of 64 cells');
  await refused(await frame([1, 2, 3], { added: 2 }), 'map frame: 1 body bytes unread');
  await refused(await frame([1, 0x82], { added: 1, removed: 1 }),
                'map frame: removed: body ends inside voxel 0');
  await refused(await frame(new Array(8).fill(0x80), { added: 2 }),
                'map frame: added: varint over 7 bytes');
  const truncated = await frame([0, 0, 0], { added: 3 });
  await assert.rejects(decodeMapFrame(truncated.slice(0, truncated.byteLength - 3)),
                       /map frame: (corrupt or truncated zlib stream|body inflates to 0 bytes)/);
  // Bytes after the stream's end are the DecompressionStream's to judge (Node 20 ignores them,
  // the C++ decoder refuses them): they can carry no voxel, the counts and the body decide.
});

console.log(`map_frame_js: ${passed} passed, 0 failed`);
