// Build step: writes the official Foxglove JSON Schemas from the installed npm package
// @foxglove/schemas (pinned in tests/report/package.json) to OUT_DIR/<name>.json, verbatim as
// the package defines them (JSON.stringify of its jsonschema export), plus OUT_DIR/version.txt.
// Usage: node export_foxglove_schemas.cjs PACKAGE_DIR PIN_PACKAGE_JSON OUT_DIR Name...
'use strict';
const fs = require('node:fs');
const path = require('node:path');

const [pkgDir, pinFile, outDir, ...names] = process.argv.slice(2);
const fail = (why) => {
  console.error(`swarm_report: ${why}`);
  process.exit(1);
};
if (!pkgDir || !pinFile || !outDir || names.length === 0)
  fail('usage: export_foxglove_schemas.cjs PACKAGE_DIR PIN_PACKAGE_JSON OUT_DIR Name...');
const pinned = JSON.parse(fs.readFileSync(pinFile, 'utf8')).dependencies['@foxglove/schemas'];
const installedFile = path.join(pkgDir, 'package.json');
if (!fs.existsSync(installedFile))
  fail(`the official Foxglove schemas are missing: no npm package @foxglove/schemas at ${pkgDir}. ` +
    `The MCAP export embeds them from that package: run scripts/setup.sh (or "npm ci" in tests/report).`);
const installed = JSON.parse(fs.readFileSync(installedFile, 'utf8')).version;
if (installed !== pinned)
  fail(`@foxglove/schemas ${installed} is installed at ${pkgDir} but ${pinFile} pins ${pinned}: ` +
    `run scripts/setup.sh (or "npm ci" in tests/report).`);
const schemas = require(path.join(path.resolve(pkgDir), 'jsonschema'));
fs.mkdirSync(outDir, { recursive: true });
for (const name of names) {
  if (!schemas[name] || schemas[name].title !== `foxglove.${name}`)
    fail(`@foxglove/schemas ${installed} has no JSON Schema foxglove.${name}`);
  fs.writeFileSync(path.join(outDir, `${name}.json`), JSON.stringify(schemas[name]));
}
fs.writeFileSync(path.join(outDir, 'version.txt'), installed);
