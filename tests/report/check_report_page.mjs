// Opens a rendered report.html in headless Chromium (no network) and checks that it loads
// without console errors, the 3D canvas draws, the time slider moves the vehicles, the 3D view
// has its axes with metre ticks, ground grid and all 12 bounds edges, the colour legends name
// every vehicle in its marker's colour, and (with --expect-cloud) point-cloud obstacles are drawn.
// With --expect-reference N the table "Knot vectors: ours vs <source>" lists N vehicles, each
// matched; without it the table is absent.
// Usage: node check_report_page.mjs REPORT_HTML SCREENSHOT_PNG [--expect-cloud] [--expect-reference N]
import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [html, screenshot, ...flags] = process.argv.slice(2);
const expectCloud = flags.includes('--expect-cloud');
const refAt = flags.indexOf('--expect-reference');
const expectReference = refAt >= 0 ? Number(flags[refAt + 1]) : 0;
if (!html || !screenshot) {
  console.error('usage: check_report_page.mjs REPORT_HTML SCREENSHOT_PNG');
  process.exit(2);
}
const profile = mkdtempSync(join(tmpdir(), 'swarm-report-chromium-'));
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };

const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1280, height: 900 },
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  timeout: 60000,
});
try {
  const page = await context.newPage();
  await page.route(/^(?!file:)/, (route) => { failures.push('network request ' + route.request().url()); route.abort(); });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(html).href, { waitUntil: 'load', timeout: 60000 });
  await page.waitForFunction(() => window.swarmReport !== undefined, null, { timeout: 30000 });

  const inked = await page.evaluate(() => {
    const c = document.getElementById('view3d');
    const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 3; i < px.length; i += 4) if (px[i] > 0) ++n;
    return n / (px.length / 4);
  });
  check(inked > 0.01, `3D canvas looks blank (${(inked * 100).toFixed(2)}% drawn)`);

  const moved = await page.evaluate(() => {
    const [a, b] = window.swarmReport.timeRange;
    window.swarmReport.setTime(a);
    const start = window.swarmReport.positions();
    window.swarmReport.setTime((a + b) / 2);
    const mid = window.swarmReport.positions();
    return { n: start.length, moved: start.filter((p, i) => Math.hypot(p.x - mid[i].x, p.y - mid[i].y, p.z - mid[i].z) > 0.5).length };
  });
  check(moved.n > 0, 'no vehicle markers');
  check(moved.moved === moved.n, `only ${moved.moved}/${moved.n} vehicles moved between slider positions`);

  const slider = await page.$('#time');
  const before = await page.evaluate(() => window.swarmReport.positions());
  await slider.fill('250');
  const after = await page.evaluate(() => window.swarmReport.positions());
  check(JSON.stringify(before) !== JSON.stringify(after), 'moving the slider input did not move the markers');

  const tables = await page.evaluate(() => ({
    vehicles: document.querySelectorAll('#vehicles tr').length,
    knots: document.querySelectorAll('#knots table').length,
    plots: document.querySelectorAll('#xyz-plots canvas').length,
  }));
  check(tables.vehicles === moved.n + 1, `vehicle table has ${tables.vehicles} rows`);
  check(tables.knots === moved.n, `knot tables: ${tables.knots}`);
  check(tables.plots === 6, `x/y/z plots: ${tables.plots}`);

  const reference = await page.evaluate(() => {
    const section = document.getElementById('reference-section');
    return {
      shown: !section.hidden && section.offsetHeight > 0,
      title: document.getElementById('reference-title').textContent,
      marks: [...document.querySelectorAll('#reference-knots td[data-vehicle]')].map((td) => td.textContent),
      mismatchedKnots: document.querySelectorAll('#reference-knots td.mismatch:not([data-vehicle])').length,
    };
  });
  if (expectReference > 0) {
    check(reference.shown, 'reference knot table not shown');
    check(/^Knot vectors: ours vs \S/.test(reference.title), `reference table title: ${reference.title}`);
    check(reference.marks.length === expectReference && reference.marks.every((m) => m === '✓'),
      `reference match marks: ${JSON.stringify(reference.marks)}, expected ${expectReference} × ✓`);
    check(reference.mismatchedKnots === 0, `${reference.mismatchedKnots} knots differ from the reference`);
  } else {
    check(!reference.shown && reference.marks.length === 0, 'reference knot table shown without reference_knots');
  }

  const scene = await page.evaluate(() => window.swarmReport.scene());
  check(scene.boundsEdges === 12, `bounds box drew ${scene.boundsEdges} edges, expected 12`);
  check(scene.axes.length === 3 && scene.axes.every((a) => a.ticks.length >= 2),
    `axes: ${JSON.stringify(scene.axes)}`);
  check(scene.gridLines >= 4, `ground grid drew ${scene.gridLines} lines`);
  if (expectCloud) {
    check(scene.cloudPoints > 100, `point cloud drew ${scene.cloudPoints} points`);
    // Each observed and scripted obstacle is drawn while it exists.
    const timed = await page.evaluate(() => {
      const [a, b] = window.swarmReport.timeRange;
      return window.swarmReport.timedObstacles().map((o) => {
        const until = o.until === null ? b : Math.min(o.until, b);
        window.swarmReport.setTime(Math.max(a, (o.from + until) / 2));
        const during = window.swarmReport.scene().timedDrawn;
        return { source: o.source, during };
      });
    });
    check(timed.some((o) => o.source === 'observed') && timed.some((o) => o.source === 'scripted'),
      `timed obstacles: ${JSON.stringify(timed)}`);
    check(timed.every((o) => o.during >= 1), `a timed obstacle is not drawn while it exists: ${JSON.stringify(timed)}`);
    await page.evaluate(() => window.swarmReport.setTime(window.swarmReport.timeRange[1]));
  }
  const legend = await page.evaluate(() => ['legend-3d', 'legend-xyz'].map((id) =>
    [...document.querySelectorAll('#' + id + ' .legend-entry')].map((e) => ({
      id: Number(e.dataset.vehicle), text: e.textContent,
      color: getComputedStyle(e.querySelector('.legend')).backgroundColor,
    }))));
  const markerColors = await page.evaluate(() => window.swarmReport.positions().map((m) => {
    const probe = document.createElement('span');
    probe.style.background = m.color;
    document.body.appendChild(probe);
    const c = getComputedStyle(probe).backgroundColor;
    probe.remove();
    return { id: m.id, color: c };
  }));
  for (const entries of legend) {
    check(entries.length === moved.n, `legend has ${entries.length} entries for ${moved.n} vehicles`);
    for (const m of markerColors) {
      const e = entries.find((x) => x.id === m.id);
      check(e && e.text.includes(String(m.id)) && e.color === m.color,
        `legend entry of vehicle ${m.id} missing or not in its marker's colour (${e && e.color} vs ${m.color})`);
    }
  }
  await page.screenshot({ path: screenshot, fullPage: false });
  check(errors.length === 0, 'console errors: ' + errors.join(' | '));
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
if (failures.length) {
  console.error('FAIL\n  ' + failures.join('\n  '));
  process.exit(1);
}
console.log('report page OK');
