#!/usr/bin/env node
// mesh-to-obj.mjs: convert a {positions, cells} mesh to a Wavefront OBJ file.
//
// Usage:
//   node tools/mesh-to-obj.mjs INPUT OUTPUT.obj [--name NAME] [--source "text"]...
//
// INPUT is one of:
//   - a .json file holding {"positions": [[x,y,z],...], "cells": [[a,b,c],...]}
//   - a CommonJS/ES module file, or a package directory, whose export
//     (or default export) is such an object (the layout of the npm mesh
//     packages such as `bunny`, `teapot`, ...).
// cells are 0-based vertex indices; the OBJ gets 1-based `f` lines, polygons
// of any arity are written as they are. Coordinates are written with at
// most 6 significant digits. No normals or texture coordinates are written.
// --name sets the `o` object name; each --source adds a header comment line
// (provenance, licence, ...). Statistics go to stderr.
// The mesh is validated (finite coordinates, integer indices in range, at
// least 3 indices per cell); on any problem nothing is written and the exit
// status is 1.

import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

function usage(msg) {
  if (msg) console.error(`mesh-to-obj: ${msg}`);
  console.error('usage: node mesh-to-obj.mjs INPUT_MODULE_OR_JSON OUTPUT.obj [--name NAME] [--source "text"]...');
  process.exit(2);
}

function parseArgs(argv) {
  const opts = { positional: [], name: null, sources: [] };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--name' || a === '--source') {
      if (i + 1 >= argv.length) usage(`${a} needs a value`);
      const v = argv[++i];
      if (a === '--name') opts.name = v; else opts.sources.push(v);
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

async function loadMesh(input) {
  const abs = path.resolve(input);
  if (!fs.existsSync(abs)) throw new Error(`no such file or directory: ${input}`);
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
  const mesh = await loadMesh(input);
  const errors = validate(mesh);
  if (errors.length) {
    errors.slice(0, 20).forEach((e) => console.error(`mesh-to-obj: ${e}`));
    if (errors.length > 20) console.error(`mesh-to-obj: ... ${errors.length - 20} more`);
    process.exit(1);
  }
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
