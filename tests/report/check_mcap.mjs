// Reads an MCAP file written by swarm_report the way Foxglove does, through @mcap/core's
// INDEXED reader (summary, chunk indexes, message indexes; chunk and summary CRCs verified),
// reads every message back, recomputes the data section CRC, validates every message with ajv
// against the schema embedded for its channel, checks that each embedded foxglove.* schema is
// the official one of the pinned @foxglove/schemas package byte for byte, and compares topics,
// counts and the scene's contents with the recording the file came from. With --dump-cloud
// OUT.json it also writes the /scene/point_cloud points as read back ({voxel_m, frame_id,
// points: [[x, y, z], ...]}; no points without that message) for the caller to check.
// Usage: node check_mcap.mjs FILE.mcap recording.jsonl [--dump-cloud OUT.json]
import { McapIndexedReader } from '@mcap/core';
import { crc32 } from '@foxglove/crc';
import Ajv from 'ajv';
import { readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const foxgloveSchemas = require('@foxglove/schemas/jsonschema');
const schemasVersion = require('@foxglove/schemas/package.json').version;

const [mcapPath, recordingPath, ...flags] = process.argv.slice(2);
const dumpAt = flags.indexOf('--dump-cloud');
const dumpCloud = dumpAt >= 0 ? flags[dumpAt + 1] : undefined;
if (!mcapPath || !recordingPath) {
  console.error('usage: check_mcap.mjs FILE.mcap recording.jsonl');
  process.exit(2);
}
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };

const lines = readFileSync(recordingPath, 'utf8').split('\n').filter((l) => l.length).map((l) => JSON.parse(l));
const header = lines[0];
const ids = header.vehicles.map((v) => v.id);
const summary = lines.find((l) => l.type === 'summary');
const expected = {
  '/scene/bounds': 1, '/scene/obstacles': 1, '/scene/roadmap': 1,
  '/scene/point_cloud': header.obstacles.some((o) => o.point_cloud) ? 1 : 0,
  '/scene/vehicles': 0, '/scene/trajectories': 0, '/tf': 1,
  '/scene/obstacles/observed': lines.filter((l) => l.type === 'obstacle').length,
  '/events': lines.filter((l) => l.type === 'event').length,
};
for (const id of ids) { expected[`/vehicle_${id}/pose`] = 0; expected[`/vehicle_${id}/stats`] = 0; }
const withStates = new Set();
for (const l of lines) {
  if (!ids.includes(l.vehicle)) continue;
  if (l.type === 'state') {
    expected['/scene/vehicles'] += 1; expected['/tf'] += 1;
    expected[`/vehicle_${l.vehicle}/pose`] += 1; expected[`/vehicle_${l.vehicle}/stats`] += 1;
    withStates.add(l.vehicle);
  }
  if (l.type === 'trajectory') expected['/scene/trajectories'] += 1;
}
expected['/swarm/separation'] = withStates.size >= 2 ? 600 : 0;

const bytes = new Uint8Array(readFileSync(mcapPath));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const reader = await McapIndexedReader.Initialize({ readable });

// Index and CRCs: the summary CRC is checked by Initialize, chunk CRCs while reading.
check(reader.chunkIndexes.length > 0, 'no chunk indexes');
check(reader.footer.summaryCrc !== 0, 'footer has no summary CRC');
for (const c of reader.chunkIndexes) {
  check(c.messageIndexOffsets.size > 0 || c.messageStartTime === 0n, `chunk at ${c.chunkStartOffset} has no message indexes`);
}
const dataEndOffset = Number(reader.footer.summaryStart) - 13;
check(bytes[dataEndOffset] === 0x0f, 'no data end record before the summary');
const storedDataCrc = new DataView(bytes.buffer, bytes.byteOffset + dataEndOffset + 9, 4).getUint32(0, true);
check(storedDataCrc !== 0 && storedDataCrc === crc32(bytes.subarray(0, dataEndOffset)),
  `data section CRC ${storedDataCrc} != computed ${crc32(bytes.subarray(0, dataEndOffset))}`);
check(reader.statistics !== undefined, 'no statistics');

// What Foxglove's JSON Schema parser needs of every schema: each object node spells out its
// properties (it walks them) and each property names a type (or oneOf); a bare
// {"type": "object"} made the channel open as "no messages".
function parsable(node, path, problems) {
  if (node.type === 'object') {
    if (node.properties === undefined) problems.push(`${path}: object without properties`);
    for (const [k, v] of Object.entries(node.properties || {})) {
      if (v.type === undefined && v.oneOf === undefined) problems.push(`${path}.${k}: no type`);
      parsable(v, `${path}.${k}`, problems);
    }
  } else if (node.type === 'array' && node.items) {
    parsable(node.items, `${path}[]`, problems);
  }
  return problems;
}

// Embedded schemas: the official ones, verbatim.
const ajv = new Ajv();  // strict mode: a schema with unknown keywords fails to compile
const validators = new Map();
for (const s of reader.schemasById.values()) {
  const text = new TextDecoder().decode(s.data);
  check(s.encoding === 'jsonschema', `${s.name}: schema encoding ${s.encoding}`);
  if (s.name.startsWith('foxglove.')) {
    const official = foxgloveSchemas[s.name.slice('foxglove.'.length)];
    check(official !== undefined, `${s.name} is not a @foxglove/schemas type`);
    if (official) check(text === JSON.stringify(official), `${s.name}: embedded schema (${text.length} bytes) is not the package's (${JSON.stringify(official).length} bytes)`);
  }
  const problems = parsable(JSON.parse(text), s.name, []);
  check(problems.length === 0, `${s.name}: not parsable as Foxglove parses schemas: ${problems.join('; ')}`);
  validators.set(s.id, ajv.compile(JSON.parse(text)));
}

// Every message, read back through the indexes, valid against its channel's schema.
const counts = {};
const firstOn = {};
let invalid = 0;
let total = 0;
let lastLogTime = -1n;
for await (const m of reader.readMessages()) {
  const ch = reader.channelsById.get(m.channelId);
  counts[ch.topic] = (counts[ch.topic] || 0) + 1;
  check(m.logTime >= lastLogTime, `${ch.topic}: messages not in log time order`);
  lastLogTime = m.logTime;
  const msg = JSON.parse(new TextDecoder().decode(m.data));
  if (!(ch.topic in firstOn)) firstOn[ch.topic] = msg;
  const validate = validators.get(ch.schemaId);
  if (!validate(msg)) {
    if (invalid++ < 5) failures.push(`${ch.topic}: invalid message: ${ajv.errorsText(validate.errors)}`);
  }
  ++total;
}
check(invalid === 0, `${invalid} messages invalid against their schema`);

const topics = [...new Set([...reader.channelsById.values()].map((c) => c.topic))].sort();
const scriptedTopic = '/scene/obstacles/scripted';
check(JSON.stringify(topics) === JSON.stringify([...Object.keys(expected), scriptedTopic].sort()),
  `channels ${topics} != ${[...Object.keys(expected), scriptedTopic].sort()}`);
for (const [topic, n] of Object.entries(expected)) {
  check((counts[topic] || 0) === n, `${topic}: ${counts[topic] || 0} messages, expected ${n}`);
}
const scripted = header.scripted_obstacles || [];
const epoch = summary?.report?.launch_epoch_s;
if (scripted.length && epoch) check((counts[scriptedTopic] || 0) >= scripted.length, `${scriptedTopic}: ${counts[scriptedTopic] || 0} messages for ${scripted.length} scripted obstacles`);
check(Number(reader.statistics.messageCount) === total, `statistics message count ${reader.statistics.messageCount} != ${total} read`);
for (const [id, n] of reader.statistics.channelMessageCounts) {
  const topic = reader.channelsById.get(id).topic;
  check(Number(n) === (counts[topic] || 0), `statistics: ${topic} ${n} != ${counts[topic] || 0} read`);
}
for (const c of reader.channelsById.values()) check(c.messageEncoding === 'json', `${c.topic}: encoding ${c.messageEncoding}`);
check(expected['/scene/vehicles'] > 0, 'recording has no states');

// The scene: a complete bounds box, the roadmap on its own, the root transform.
const boundsLine = firstOn['/scene/bounds']?.entities[0].lines[0];
const edges = new Set();
for (let i = 0; boundsLine && i + 1 < boundsLine.points.length; i += 2) {
  const key = [boundsLine.points[i], boundsLine.points[i + 1]].map((p) => `${p.x},${p.y},${p.z}`).sort().join('|');
  edges.add(key);
}
check(boundsLine?.type === 2 && edges.size === 12, `bounds box draws ${edges.size} distinct edges, expected 12`);
const road = firstOn['/scene/roadmap']?.entities[0].lines[0];
check(road && road.points.length === header.roadmap.nodes.length && road.indices.length === 2 * header.roadmap.edges.length,
  'roadmap line list does not hold every node and edge');
const tf = firstOn['/tf'];
check(tf?.parent_frame_id === 'map' && tf?.child_frame_id === 'world', 'first /tf is not map -> world');
const cloud = firstOn['/scene/point_cloud'];
if (cloud) check(cloud.point_stride === 12 && Buffer.from(cloud.data, 'base64').length % 12 === 0 && cloud.data.length > 0, 'point cloud data is not x,y,z float32');

// Metadata: what the run was.
const meta = [];
for await (const m of reader.readMetadata({ name: 'swarm_run' })) meta.push(m);
check(meta.length === 1, `${meta.length} swarm_run metadata records`);
const md = meta[0]?.metadata;
check(md && md.get('scenario') === header.scenario && Number(md.get('time_scale')) === header.time_scale &&
  md.get('roadmap_digest') === String(header.roadmap_digest) && (md.get('git_version') || '').length > 0 &&
  md.get('foxglove_schemas') === schemasVersion,
  'metadata swarm_run lacks scenario, time scale, roadmap digest, git version or schema version');

if (dumpCloud) {
  const points = [];
  if (cloud) {
    const raw = Buffer.from(cloud.data, 'base64');
    for (let i = 0; i + 12 <= raw.length; i += 12) {
      points.push([raw.readFloatLE(i), raw.readFloatLE(i + 4), raw.readFloatLE(i + 8)]);
    }
  }
  writeFileSync(dumpCloud, JSON.stringify({
    voxel_m: Number(md?.get('point_cloud_voxel_m')), frame_id: cloud?.frame_id ?? null, points,
  }));
}

if (failures.length) {
  console.error('FAIL\n  ' + failures.join('\n  '));
  process.exit(1);
}
console.log(`mcap OK: ${reader.channelsById.size} channels, ${total} messages in ${reader.chunkIndexes.length} chunks, ` +
  `all valid against the official schemas, CRCs verified`);
