// Decodes the ground's binary map frames (layout: ground/map_frame.h). Little-endian.
export const MAP_FRAME_MAGIC = 0x324d4654;
export const HEADER_BYTES = 52;

export function decodeMapFrame(buffer) {
  const view = new DataView(buffer);
  if (buffer.byteLength < HEADER_BYTES || view.getUint32(0, true) !== MAP_FRAME_MAGIC) {
    throw new Error('not a map frame');
  }
  const added = view.getUint32(44, true);
  const removed = view.getUint32(48, true);
  if (buffer.byteLength !== HEADER_BYTES + (added + removed) * 12) {
    throw new Error('map frame size does not match its counts');
  }
  return {
    full: view.getUint8(4) === 0,
    sequence: Number(view.getBigUint64(8, true)),
    voxelSize: view.getFloat32(16, true),
    added: new Float32Array(buffer, HEADER_BYTES, added * 3),
    removed: new Float32Array(buffer, HEADER_BYTES + added * 12, removed * 3),
  };
}
