#!/usr/bin/env node
// mesh-to-obj.mjs: convert a {positions, cells} mesh to a Wavefront OBJ file.
//
// Usage:
//   node tools/mesh-to-obj.mjs INPUT OUTPUT.obj [--name NAME] [--source "text"]...
//                              [--weld] [--draco DRACO3D_DIR]
//
// INPUT is one of:
//   - a .json file holding {"positions": [[x,y,z],...], "cells": [[a,b,c],...]}
//   - a CommonJS/ES module file, or a package directory, whose export
//     (or default export) is such an object (the layout of the npm mesh
//     packages such as `bunny`, `teapot`, ...).
//   - a glTF 2.0 model: a .glb or .gltf file, or a module/package whose
//     export (or default export) is a data: URI of a .glb (the layout of
//     `@gsimone/suzanne`). Every triangle primitive of the meshes in the
//     default scene is taken, placed by its node transforms. Primitives
//     compressed with KHR_draco_mesh_compression need --draco with the
//     folder of the npm package `draco3d` (Google's decoder).
// cells are 0-based vertex indices; the OBJ gets 1-based `f` lines, polygons
// of any arity are written as they are. Coordinates are written with at
// most 6 significant digits. No normals or texture coordinates are written.
// --name sets the `o` object name; each --source adds a header comment line
// (provenance, licence, ...). --weld merges vertices with identical
// coordinates (glTF splits vertices along normal and texture seams; without
// normals in the OBJ such splits would show as creases) and drops the faces
// that become degenerate. Statistics go to stderr.
// The mesh is validated (finite coordinates, integer indices in range, at
// least 3 indices per cell); on any problem nothing is written and the exit
// status is 1.

import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

function usage(msg) {
  if (msg) console.error(`mesh-to-obj: ${msg}`);
  console.error('usage: node mesh-to-obj.mjs INPUT_MODULE_JSON_OR_GLTF OUTPUT.obj [--name NAME] [--source "text"]...');
  console.error('                         [--weld] [--draco DRACO3D_PACKAGE_DIR]');
  process.exit(2);
}

function parseArgs(argv) {
  const opts = { positional: [], name: null, sources: [], weld: false, draco: null };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--name' || a === '--source' || a === '--draco') {
      if (i + 1 >= argv.length) usage(`${a} needs a value`);
      const v = argv[++i];
      if (a === '--name') opts.name = v;
      else if (a === '--draco') opts.draco = v;
      else opts.sources.push(v);
    } else if (a === '--weld') {
      opts.weld = true;
    } else if (a === '-h' || a === '--help') {
      usage();
    } else if (a.startsWith('--')) {
      usage(`unknown option ${a}`);
    } else {
      opts.positional.push(a);
    }
  }
  if (opts.positional.length !== 2) usage('need INPUT and OUTPUT');
  return opts;
}

// ---- glTF 2.0 (.glb, .gltf, or a data: URI of a .glb) ----

const GLTF_COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
const GLTF_TYPES = {
  5121: [Uint8Array, 1], 5123: [Uint16Array, 2], 5125: [Uint32Array, 4], 5126: [Float32Array, 4],
};

function decodeDataUri(uri) {
  const comma = uri.indexOf(',');
  if (!uri.startsWith('data:') || comma < 0 || !/;base64$/.test(uri.slice(0, comma))) {
    throw new Error('expected a base64 data: URI');
  }
  return Buffer.from(uri.slice(comma + 1), 'base64');
}

// {json, buffers[]} of a .glb (binary container: JSON chunk, then an optional BIN chunk).
function parseGlb(buf) {
  if (buf.length < 20 || buf.toString('ascii', 0, 4) !== 'glTF') throw new Error('not a .glb file');
  if (buf.readUInt32LE(4) !== 2) throw new Error(`glTF version ${buf.readUInt32LE(4)}, expected 2`);
  let json = null;
  let bin = null;
  for (let at = 12; at + 8 <= buf.length;) {
    const length = buf.readUInt32LE(at);
    const kind = buf.toString('ascii', at + 4, at + 8);
    const body = buf.subarray(at + 8, at + 8 + length);
    if (kind === 'JSON') json = JSON.parse(body.toString('utf8'));
    else if (kind === 'BIN\0') bin = body;
    at += 8 + length;
  }
  if (!json) throw new Error('.glb without a JSON chunk');
  const buffers = (json.buffers || []).map((b, i) => {
    if (b.uri !== undefined) return decodeDataUri(b.uri);
    if (i !== 0 || !bin) throw new Error(`buffer ${i} has no data`);
    return bin;
  });
  return { json, buffers };
}

function parseGltfFile(file) {
  const json = JSON.parse(fs.readFileSync(file, 'utf8'));
  const buffers = (json.buffers || []).map((b) => (b.uri.startsWith('data:')
    ? decodeDataUri(b.uri) : fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(b.uri)))));
  return { json, buffers };
}

function bufferViewBytes(gltf, index) {
  const view = gltf.json.bufferViews[index];
  const buf = gltf.buffers[view.buffer];
  const start = view.byteOffset || 0;
  return { bytes: buf.subarray(start, start + view.byteLength), stride: view.byteStride || 0 };
}

// An accessor as an array of tuples (numbers for SCALAR); sparse accessors are not supported.
function readAccessor(gltf, index) {
  const acc = gltf.json.accessors[index];
  if (acc.sparse) throw new Error(`accessor ${index}: sparse accessors are not supported`);
  const n = GLTF_COMPONENTS[acc.type];
  const [Type, size] = GLTF_TYPES[acc.componentType] || [];
  if (!n || !Type) throw new Error(`accessor ${index}: unsupported ${acc.type}/${acc.componentType}`);
  if (acc.bufferView === undefined) throw new Error(`accessor ${index}: no buffer view`);
  const { bytes, stride } = bufferViewBytes(gltf, acc.bufferView);
  const step = stride || n * size;
  const base = acc.byteOffset || 0;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const get = { 5121: (o) => view.getUint8(o), 5123: (o) => view.getUint16(o, true),
    5125: (o) => view.getUint32(o, true), 5126: (o) => view.getFloat32(o, true) }[acc.componentType];
  const out = [];
  for (let i = 0; i < acc.count; i++) {
    const t = [];
    for (let k = 0; k < n; k++) t.push(get(base + i * step + k * size));
    out.push(n === 1 ? t[0] : t);
  }
  return out;
}

async function loadDraco(dir) {
  if (!dir) throw new Error('the model is Draco-compressed: give --draco with the draco3d package folder');
  const draco3d = createRequire(import.meta.url)(path.resolve(dir));
  return draco3d.createDecoderModule({});
}

// {positions, cells} of one KHR_draco_mesh_compression primitive.
function decodeDracoPrimitive(gltf, ext, M) {
  const { bytes } = bufferViewBytes(gltf, ext.bufferView);
  const decoder = new M.Decoder();
  const buffer = new M.DecoderBuffer();
  const mesh = new M.Mesh();
  try {
    buffer.Init(new Int8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength), bytes.byteLength);
    if (decoder.GetEncodedGeometryType(buffer) !== M.TRIANGULAR_MESH) throw new Error('Draco data is not a triangle mesh');
    const status = decoder.DecodeBufferToMesh(buffer, mesh);
    if (!status.ok()) throw new Error(`Draco: ${status.error_msg()}`);
    if (ext.attributes.POSITION === undefined) throw new Error('Draco primitive without POSITION');
    const attribute = decoder.GetAttributeByUniqueId(mesh, ext.attributes.POSITION);
    const values = new M.DracoFloat32Array();
    decoder.GetAttributeFloatForAllPoints(mesh, attribute, values);
    const positions = [];
    for (let i = 0; i < mesh.num_points(); i++) {
      positions.push([values.GetValue(3 * i), values.GetValue(3 * i + 1), values.GetValue(3 * i + 2)]);
    }
    M.destroy(values);
    const face = new M.DracoInt32Array();
    const cells = [];
    for (let f = 0; f < mesh.num_faces(); f++) {
      decoder.GetFaceFromMesh(mesh, f, face);
      cells.push([face.GetValue(0), face.GetValue(1), face.GetValue(2)]);
    }
    M.destroy(face);
    return { positions, cells };
  } finally {
    M.destroy(mesh);
    M.destroy(buffer);
    M.destroy(decoder);
  }
}

// Column-major 4x4 matrices, as glTF stores them.
function matMul(a, b) {
  const r = new Array(16).fill(0);
  for (let c = 0; c < 4; c++) for (let row = 0; row < 4; row++) {
    for (let k = 0; k < 4; k++) r[c * 4 + row] += a[k * 4 + row] * b[c * 4 + k];
  }
  return r;
}

function nodeMatrix(node) {
  if (node.matrix) return node.matrix;
  const [tx, ty, tz] = node.translation || [0, 0, 0];
  const [x, y, z, w] = node.rotation || [0, 0, 0, 1];
  const [sx, sy, sz] = node.scale || [1, 1, 1];
  return [
    (1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx, 0,
    2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy, 0,
    2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, 0,
    tx, ty, tz, 1,
  ];
}

async function gltfToMesh(gltf) {
  const { json } = gltf;
  const positions = [];
  const cells = [];
  let draco = null;
  const roots = json.scenes ? json.scenes[json.scene || 0].nodes : (json.nodes || []).map((_, i) => i);
  const visit = async (index, parent) => {
    const node = json.nodes[index];
    const m = matMul(parent, nodeMatrix(node));
    if (node.mesh !== undefined) {
      for (const prim of json.meshes[node.mesh].primitives) {
        if ((prim.mode ?? 4) !== 4) throw new Error(`mesh ${node.mesh}: only triangle primitives are supported`);
        let part;
        const ext = prim.extensions && prim.extensions.KHR_draco_mesh_compression;
        if (ext) {
          draco = draco || await loadDraco(gltf.draco);
          part = decodeDracoPrimitive(gltf, ext, draco);
        } else {
          const p = readAccessor(gltf, prim.attributes.POSITION);
          const idx = prim.indices !== undefined ? readAccessor(gltf, prim.indices) : p.map((_, i) => i);
          const c = [];
          for (let i = 0; i + 2 < idx.length; i += 3) c.push([idx[i], idx[i + 1], idx[i + 2]]);
          part = { positions: p, cells: c };
        }
        const base = positions.length;
        for (const [x, y, z] of part.positions) {
          positions.push([0, 1, 2].map((r) => m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r]));
        }
        // A mirroring transform turns the winding over; keep faces counter-clockwise.
        const det = m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
          m[8] * (m[1] * m[6] - m[5] * m[2]);
        for (const c of part.cells) cells.push((det < 0 ? [c[0], c[2], c[1]] : c).map((k) => k + base));
      }
    }
    for (const child of node.children || []) await visit(child, m);
  };
  const identity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  for (const r of roots) await visit(r, identity);
  if (!cells.length) throw new Error('the glTF model has no triangles');
  return { positions, cells };
}

// Merges vertices with identical coordinates; drops faces left with a repeated vertex.
function weld({ positions, cells }) {
  const index = new Map();
  const remap = [];
  const welded = [];
  for (const p of positions) {
    const key = p.join(' ');
    if (!index.has(key)) { index.set(key, welded.length); welded.push(p); }
    remap.push(index.get(key));
  }
  const out = [];
  let dropped = 0;
  for (const c of cells) {
    const r = c.map((k) => remap[k]);
    if (new Set(r).size === r.length) out.push(r); else dropped++;
  }
  console.error(`mesh-to-obj: welded ${positions.length} vertices into ${welded.length}, ` +
    `dropped ${dropped} degenerate faces`);
  return { positions: welded, cells: out };
}

async function loadMesh(input, opts = {}) {
  const abs = path.resolve(input);
  if (!fs.existsSync(abs)) throw new Error(`no such file or directory: ${input}`);
  if (abs.endsWith('.glb')) return gltfToMesh({ ...parseGlb(fs.readFileSync(abs)), draco: opts.draco });
  if (abs.endsWith('.gltf')) return gltfToMesh({ ...parseGltfFile(abs), draco: opts.draco });
  let mod;
  if (abs.endsWith('.json')) {
    mod = JSON.parse(fs.readFileSync(abs, 'utf8'));
  } else if (abs.endsWith('.mjs')) {
    mod = await import(pathToFileURL(abs).href);
  } else {
    // .js/.cjs file or package directory: require() resolves "main".
    // An ES-only package fails here; fall back to import().
    try {
      mod = createRequire(import.meta.url)(abs);
    } catch (e) {
      if (e.code !== 'ERR_REQUIRE_ESM') throw e;
      mod = await import(pathToFileURL(abs).href);
    }
  }
  if (mod && !mod.positions && mod.default) mod = mod.default;
  if (typeof mod === 'string' && mod.startsWith('data:')) {
    return gltfToMesh({ ...parseGlb(decodeDataUri(mod)), draco: opts.draco });
  }
  if (!mod || !Array.isArray(mod.positions) || !Array.isArray(mod.cells)) {
    throw new Error(`${input} does not export {positions, cells} arrays`);
  }
  return { positions: mod.positions, cells: mod.cells };
}

function validate({ positions, cells }) {
  const errors = [];
  positions.forEach((p, i) => {
    if (!Array.isArray(p) || p.length !== 3 || !p.every(Number.isFinite)) {
      errors.push(`vertex ${i}: not 3 finite numbers: ${JSON.stringify(p)}`);
    }
  });
  const n = positions.length;
  cells.forEach((c, i) => {
    if (!Array.isArray(c) || c.length < 3) {
      errors.push(`cell ${i}: fewer than 3 indices: ${JSON.stringify(c)}`);
    } else if (!c.every((k) => Number.isInteger(k) && k >= 0 && k < n)) {
      errors.push(`cell ${i}: index out of range 0..${n - 1}: ${JSON.stringify(c)}`);
    }
  });
  return errors;
}

// At most 6 significant digits, no trailing zeros, no "-0", and plain
// decimal notation (no exponent) for tiny values, for simple OBJ readers.
function fmt(x) {
  const r = Number(x.toPrecision(6));
  let s = String(r);
  if (/e-/.test(s)) {
    const exp = Math.floor(Math.log10(Math.abs(r)));
    s = r.toFixed(Math.min(100, 5 - exp)).replace(/\.?0+$/, '');
  }
  return s === '-0' ? '0' : s;
}

function stats({ positions, cells }) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (const p of positions) {
    for (let k = 0; k < 3; k++) {
      min[k] = Math.min(min[k], p[k]);
      max[k] = Math.max(max[k], p[k]);
    }
  }
  let repeated = 0; // a cell naming the same vertex twice
  let zeroArea = 0; // triangles with (near) zero area
  const used = new Uint8Array(positions.length);
  for (const c of cells) {
    c.forEach((k) => { used[k] = 1; });
    if (new Set(c).size !== c.length) { repeated++; continue; }
    if (c.length === 3) {
      const [a, b, d] = c.map((k) => positions[k]);
      const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
      const v = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
      const cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
      if (Math.hypot(...cr) === 0) zeroArea++;
    }
  }
  const seen = new Set();
  let dupVerts = 0;
  for (const p of positions) {
    const key = p.map(fmt).join(' ');
    if (seen.has(key)) dupVerts++; else seen.add(key);
  }
  const unused = used.reduce((s, u) => s + (u ? 0 : 1), 0);
  return { min, max, repeated, zeroArea, dupVerts, unused };
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const [input, output] = opts.positional;
  const loaded = await loadMesh(input, opts);
  const errors = validate(loaded);
  if (errors.length) {
    errors.slice(0, 20).forEach((e) => console.error(`mesh-to-obj: ${e}`));
    if (errors.length > 20) console.error(`mesh-to-obj: ... ${errors.length - 20} more`);
    process.exit(1);
  }
  const mesh = opts.weld ? weld(loaded) : loaded;
  const st = stats(mesh);
  const lines = [];
  for (const s of opts.sources) for (const l of s.split('\n')) lines.push(`# ${l}`);
  lines.push(`# ${mesh.positions.length} vertices, ${mesh.cells.length} faces`);
  lines.push(`# bounding box min ${st.min.map(fmt).join(' ')} max ${st.max.map(fmt).join(' ')}`);
  lines.push('# written by tools/mesh-to-obj.mjs');
  if (opts.name) lines.push(`o ${opts.name}`);
  for (const p of mesh.positions) lines.push(`v ${p.map(fmt).join(' ')}`);
  for (const c of mesh.cells) lines.push(`f ${c.map((k) => k + 1).join(' ')}`);
  const tmp = `${output}.tmp-${process.pid}`;
  fs.mkdirSync(path.dirname(path.resolve(output)), { recursive: true });
  fs.writeFileSync(tmp, lines.join('\n') + '\n');
  fs.renameSync(tmp, output);
  console.error(`mesh-to-obj: wrote ${output}: ${mesh.positions.length} vertices, ${mesh.cells.length} faces`);
  console.error(`mesh-to-obj: bbox min [${st.min.map(fmt).join(', ')}] max [${st.max.map(fmt).join(', ')}]`);
  console.error(`mesh-to-obj: cells with a repeated index: ${st.repeated}, zero-area triangles: ${st.zeroArea}, ` +
    `duplicate vertices (at 6 digits): ${st.dupVerts}, unused vertices: ${st.unused}`);
}

main().catch((e) => { console.error(`mesh-to-obj: ${e.message}`); process.exit(1); });
