// Test fixture: copies a real recording and adds what corridor5 lacks, so the export of every
// obstacle kind is checked on real flight data: a 40,000-point point-cloud wall in the header,
// a dynamic and a static scripted obstacle, two obstacle messages (seen, then withdrawn) and a
// vehicle_lost event. Deterministic (no randomness).
// Usage: node make_obstacle_recording.mjs IN.jsonl OUT.jsonl
import { readFileSync, writeFileSync } from 'node:fs';

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error('usage: make_obstacle_recording.mjs IN.jsonl OUT.jsonl');
  process.exit(2);
}
const lines = readFileSync(input, 'utf8').split('\n').filter((l) => l.length).map((l) => JSON.parse(l));
const header = lines[0];
const [mn, mx] = [header.bounds.min, header.bounds.max];
const mid = (k) => (mn[k] + mx[k]) / 2;
const points = [];
for (let i = 0; i < 200; ++i) {
  for (let j = 0; j < 200; ++j) points.push([mx[0] - 0.5, mn[1] + (i / 199) * (mx[1] - mn[1]), mn[2] + (j / 199) * (mx[2] - mn[2])]);
}
header.obstacles.push({ point_cloud: { points } });
header.scripted_obstacles = [
  { id: 900, kind: 'dynamic', shape: { sphere: { center: [mid(0), mid(1), mid(2)], radius_m: 0.5 } },
    velocity_mps: [0.5, 0, 0], appear_at_s: 1, vanish_at_s: 6 },
  { id: 901, kind: 'static', shape: { box: { min: [mid(0), mn[1], mn[2]], max: [mid(0) + 0.5, mn[1] + 0.5, mn[2] + 1] } },
    velocity_mps: [0, 0, 0], appear_at_s: 2, vanish_at_s: 0 },
];
const t = header.start_time_s;
const seen = { type: 'obstacle', recv_time_s: t + 1, id: 77, kind: 'dynamic', shape: 0, position: [mid(0), mid(1), mid(2)],
  size: [0.4, 0, 0], velocity: [0.2, 0, 0], observed_time_s: t + 1, lifetime_s: 0, withdrawn: false };
const gone = { ...seen, recv_time_s: t + 3, observed_time_s: t + 3, velocity: [0, 0, 0], withdrawn: true };
const lost = { type: 'event', recv_time_s: t + 2, what: 'vehicle_lost', vehicle: header.vehicles[0].id };
writeFileSync(output, [header, seen, lost, gone, ...lines.slice(1)].map((l) => JSON.stringify(l)).join('\n') + '\n');
