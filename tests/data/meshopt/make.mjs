// Writes vectors.txt: meshopt streams from the reference encoder (npm `meshoptimizer` 1.3.0)
// and the bytes its reference decoder (the WebAssembly build of the C++ decoder) gives back.
// Run in a directory where `npm install meshoptimizer@1.3.0` was done:
//   node make.mjs > vectors.txt
// One case a line: name mode filter count stride stream-hex expected-hex.
import { MeshoptEncoder as E, MeshoptDecoder as D } from 'meshoptimizer';

await E.ready;
await D.ready;

const hex = (a) => Buffer.from(a.buffer, a.byteOffset, a.byteLength).toString('hex');
const bytes = (typed) => new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);

function emit(name, mode, filter, count, stride, stream) {
	const out = new Uint8Array(count * stride);
	D.decodeGltfBuffer(out, count, stride, stream, mode, filter);
	console.log([name, mode, filter, count, stride, hex(stream), hex(out)].join(' '));
}

// A smooth curve of positions (three floats) and a second, noisier attribute.
function curve(n, width) {
	const f = new Float32Array(n * width);
	for (let i = 0; i < n; i++)
		for (let k = 0; k < width; k++) f[i * width + k] = Math.sin(i * 0.05 * (k + 1)) * (k + 1) + ((i * 7919 + k * 104729) % 13) / 64;
	return f;
}

// Vertex codec, both versions, one block and two (stride 16: 256 elements a block).
for (const version of [0, 1]) {
	const v = bytes(curve(100, 3));
	emit(`attributes_v${version}`, 'ATTRIBUTES', 'NONE', 100, 12, E.encodeVertexBufferLevel(v, 100, 12, 2, version));
	const w = bytes(curve(300, 4));
	emit(`attributes_blocks_v${version}`, 'ATTRIBUTES', 'NONE', 300, 16, E.encodeVertexBufferLevel(w, 300, 16, 3, version));
}
// Small integers (u16 pairs, u8 runs) so that v1's channel and control modes are used.
{
	const n = 300;
	const a = new Uint16Array(n * 4);
	for (let i = 0; i < n; i++) {
		a[i * 4] = 1000 + i * 3;
		a[i * 4 + 1] = 40000 - i * 5;
		a[i * 4 + 2] = i & 1 ? 7 : 9;
		a[i * 4 + 3] = 0;
	}
	for (const version of [0, 1])
		emit(`attributes_ints_v${version}`, 'ATTRIBUTES', 'NONE', n, 8, E.encodeVertexBufferLevel(bytes(a), n, 8, 3, version));
}

// A grid of triangles, 16- and 32-bit indices, and as an index sequence.
{
	const side = 12;
	const idx = [];
	for (let y = 0; y < side - 1; y++)
		for (let x = 0; x < side - 1; x++) {
			const i = y * side + x;
			idx.push(i, i + 1, i + side, i + 1, i + side + 1, i + side);
		}
	// A few triangles that reuse nothing, so free indices are coded too.
	idx.push(140, 3, 77, 5, 143, 60, 0, 1, 2);
	// Reordered in place for the vertex cache, as gltfpack does before encoding.
	const i32 = new Uint32Array(idx);
	E.reorderMesh(i32, true, false);
	const i16 = new Uint16Array(i32);
	emit('triangles_u16', 'TRIANGLES', 'NONE', i16.length, 2, E.encodeIndexBuffer(bytes(i16), i16.length, 2));
	emit('triangles_u32', 'TRIANGLES', 'NONE', i32.length, 4, E.encodeIndexBuffer(bytes(i32), i32.length, 4));
	const lines = new Uint32Array([0, 1, 1, 2, 2, 3, 100, 101, 5000, 4999, 7, 70000, 3]);
	emit('indices_u32', 'INDICES', 'NONE', lines.length, 4, E.encodeIndexSequence(bytes(lines), lines.length, 4));
	const l16 = new Uint16Array([9, 8, 7, 6, 5, 60000, 1, 2]);
	emit('indices_u16', 'INDICES', 'NONE', l16.length, 2, E.encodeIndexSequence(bytes(l16), l16.length, 2));
}

// Filters, each on data it is made for.
{
	const n = 64;
	const normals = new Float32Array(n * 4);
	const quats = new Float32Array(n * 4);
	const colors = new Float32Array(n * 4);
	for (let i = 0; i < n; i++) {
		const t = i * 0.37, p = i * 0.11 - 3;
		normals.set([Math.cos(t) * Math.cos(p), Math.sin(p), Math.sin(t) * Math.cos(p), i & 1 ? 1 : -1], i * 4);
		const h = Math.sin(t) * 0.5, ax = [Math.cos(p), Math.sin(p) * 0.6, 0.8].map((c) => c / Math.hypot(Math.cos(p), Math.sin(p) * 0.6, 0.8));
		quats.set([ax[0] * Math.sin(h), ax[1] * Math.sin(h), ax[2] * Math.sin(h), Math.cos(h)], i * 4);
		colors.set([(i % 8) / 7, (i % 5) / 4, 1 - i / n, (i % 3) / 2], i * 4);
	}
	const enc = (filtered, stride, filter, version = 0) =>
		emit(`filter_${filter.toLowerCase()}_${stride}`, 'ATTRIBUTES', filter, n, stride, E.encodeVertexBufferLevel(filtered, n, stride, 2, version));
	enc(E.encodeFilterOct(normals, n, 4, 8), 4, 'OCTAHEDRAL');
	enc(E.encodeFilterOct(normals, n, 8, 12), 8, 'OCTAHEDRAL');
	enc(E.encodeFilterQuat(quats, n, 8, 12), 8, 'QUATERNION');
	const values = curve(n, 3).map((v, i) => v * 10 ** ((i % 7) - 3));
	enc(E.encodeFilterExp(values, n, 12, 15), 12, 'EXPONENTIAL');
	enc(E.encodeFilterColor(colors, n, 4, 8), 4, 'COLOR', 1);
	enc(E.encodeFilterColor(colors, n, 8, 12), 8, 'COLOR', 1);
}
