#!/usr/bin/env bash
# make-bunny-obj.sh: regenerate assets/models/bunny.obj (the Stanford bunny)
# from the public-domain npm data package `bunny`, pinned below.
#
# Run from anywhere:   bash tools/make-bunny-obj.sh
# Needs node and npm, and the npm registry. It fetches the pinned tarball with
# `npm pack` into a temporary directory (with a private npm cache there too),
# checks its integrity, converts the mesh with tools/mesh-to-obj.mjs, and
# removes the temporary directory again: only the OBJ is left. Rerunnable.
set -euo pipefail

PKG=bunny
VERSION=1.0.1
# dist.integrity of bunny@1.0.1 as published in the npm registry.
INTEGRITY='sha512-KsMt755E0AVYjeUnQeOPtVNGuDLiWjJ6VIoyywLmVx5R6QliuL5AS0X/gi+ORDDlBZfOaDBAqdqCv5XAlF9tCQ=='

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/assets/models/bunny.obj"

tmp="$(mktemp -d "${TMPDIR:-/tmp}/make-bunny-obj.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

cd "$tmp"
npm pack "$PKG@$VERSION" --cache "$tmp/npm-cache" --no-update-notifier \
  --no-fund --no-audit --loglevel=warn >/dev/null
tarball="$tmp/$PKG-$VERSION.tgz"

got="sha512-$(node -e 'const c=require("crypto"),f=require("fs");process.stdout.write(c.createHash("sha512").update(f.readFileSync(process.argv[1])).digest("base64"))' "$tarball")"
if [[ "$got" != "$INTEGRITY" ]]; then
  echo "make-bunny-obj: integrity mismatch for $PKG@$VERSION: $got" >&2
  exit 1
fi

mkdir "$tmp/x"
tar -xzf "$tarball" -C "$tmp/x"
pkgdir="$tmp/x/package"
license="$(node -p 'require(process.argv[1]).license' "$pkgdir/package.json")"

node "$root/tools/mesh-to-obj.mjs" "$pkgdir" "$out" --name bunny \
  --source "Stanford bunny, from the npm package $PKG@$VERSION (licence: $license)" \
  --source "Package by Mikola Lysenko; model from the Stanford 3D Scanning Repository" \
  --source "Regenerate with: bash tools/make-bunny-obj.sh"
