// node mikktspace_reference.cjs IN OUT: MikkTSpace tangents of unindexed triangles with the npm
// package `mikktspace` (the reference mikktspace.c, compiled to WebAssembly).
// IN: uint32 corner count n, then n×3 float32 positions, n×3 normals, n×2 texcoords.
// OUT: n×4 float32 tangents (xyz, w as the reference gives it).
const fs = require('fs');
const { generateTangents } = require('mikktspace');
const [input, output] = process.argv.slice(2);
const bytes = fs.readFileSync(input);
const n = bytes.readUInt32LE(0);
const floats = new Float32Array(bytes.buffer, bytes.byteOffset + 4, n * 8);
const positions = floats.slice(0, n * 3);
const normals = floats.slice(n * 3, n * 6);
const uvs = floats.slice(n * 6, n * 8);
const tangents = generateTangents(positions, normals, uvs);
fs.writeFileSync(output, Buffer.from(tangents.buffer, tangents.byteOffset, tangents.byteLength));
