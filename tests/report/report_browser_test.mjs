// Loads a report.html of ssli (metrics/html_report.h) in headless Chromium
// and checks what a person relies on: the metric tables and the scene
// pictures are there, no resource outside the file is requested, and
// clicking a column header sorts its table (numerically, then reversed).
// Writes a screenshot of the page for a person to look at.
//
//   node report_browser_test.mjs --report=OUT/report.html --screenshot=OUT/report.png
//       [--chromium=/usr/bin/chromium] [--min_pictures=1] [--events]
// Prints "report.html in Chromium: OK (...)" and exits 0, or names the
// failed check and exits 1.
import puppeteer from 'puppeteer-core';
import { pathToFileURL } from 'node:url';

const args = Object.fromEntries(process.argv.slice(2).map((a) => {
  const [k, ...v] = a.replace(/^--/, '').split('=');
  return [k, v.length ? v.join('=') : 'true'];
}));
const report = args.report;
const chromium = args.chromium || '/usr/bin/chromium';
const minPictures = Number(args.min_pictures || '0');
if (!report || !args.screenshot) {
  console.error('usage: node report_browser_test.mjs --report=FILE --screenshot=PNG');
  process.exit(2);
}

function check(condition, what) {
  if (!condition) throw new Error('check failed: ' + what);
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  // As root in a container Chromium needs --no-sandbox; no GPU here.
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
let failed = null;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const url = pathToFileURL(report).href;
  const outside = [];
  page.on('request', (r) => { if (r.url() !== url && !r.url().startsWith('data:')) outside.push(r.url()); });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: 'load' });

  check(errors.length === 0, 'no script error (' + errors.join('; ') + ')');
  check(outside.length === 0, 'no request outside the file (' + outside.join(', ') + ')');
  const counts = await page.evaluate(() => ({
    metrics: document.querySelectorAll('table#metrics tbody tr').length,
    scenes: document.querySelectorAll('table#scenes tbody tr').length,
    worst: document.querySelectorAll('table.worst').length,
    events: document.querySelectorAll('table#cam-events tbody tr').length,
    pictures: document.querySelectorAll('figure[id^=picture-] svg').length,
    drawn: Array.from(document.querySelectorAll('figure[id^=picture-] svg'))
      .filter((s) => s.getBoundingClientRect().width > 100).length,
    brokenLinks: Array.from(document.querySelectorAll('a[href^="#"]'))
      .filter((a) => !document.getElementById(a.getAttribute('href').slice(1))).length,
  }));
  check(counts.metrics > 5, 'table#metrics has rows (' + counts.metrics + ')');
  check(counts.scenes > 0, 'table#scenes has rows');
  check(counts.pictures >= minPictures, `at least ${minPictures} inline pictures (${counts.pictures})`);
  check(counts.drawn === counts.pictures, 'every picture is laid out');
  check(counts.brokenLinks === 0, 'every #link has its target (' + counts.brokenLinks + ' broken)');
  if (args.events) check(counts.events > 0, 'table#cam-events has rows');

  // Sorting: a numeric column of the per-scene table, ascending then descending.
  const sorted = await page.evaluate(() => {
    const table = document.querySelector('table#scenes');
    const headers = Array.from(table.querySelectorAll('thead th'));
    const column = headers.findIndex((h) => h.textContent === 'target_6.minFDE');
    if (column < 0) return { error: 'no target_6.minFDE column' };
    const values = () => Array.from(table.tBodies[0].rows)
      .map((r) => r.cells[column].getAttribute('data-sort'))
      .filter((v) => v !== '').map(Number);
    const before = values();
    headers[column].click();
    const up = values();
    headers[column].click();
    const down = values();
    return { before, up, down, state: headers[column].getAttribute('aria-sort') };
  });
  check(!sorted.error, sorted.error);
  const ascending = (v) => v.every((x, i) => i === 0 || v[i - 1] <= x);
  check(sorted.up.length === sorted.before.length && sorted.up.length > 1,
        'the sorted column keeps its ' + sorted.before.length + ' values');
  check(ascending(sorted.up), 'first click sorts ascending: ' + sorted.up.join(','));
  check(ascending([...sorted.down].reverse()), 'second click sorts descending: ' + sorted.down.join(','));
  check(sorted.state === 'descending', 'the header shows the direction');
  check(JSON.stringify([...sorted.up].sort((a, b) => a - b)) ===
        JSON.stringify([...sorted.before].sort((a, b) => a - b)), 'sorting keeps the rows');

  // A scene link lands on an existing row.
  const linked = await page.evaluate(() => {
    const a = document.querySelector('table.worst a[href^="#row-"]');
    return a ? !!document.getElementById(a.getAttribute('href').slice(1)) : null;
  });
  check(linked !== false, 'a worst-scene link reaches its row');

  await page.screenshot({ path: args.screenshot, fullPage: false });
  console.log(`report.html in Chromium: OK (${counts.metrics} metric rows, ${counts.scenes} scenes, ` +
              `${counts.worst} worst lists, ${counts.events} CAM events, ${counts.pictures} pictures, ` +
              `sorted ${sorted.up.length} values both ways)`);
} catch (e) {
  failed = e;
} finally {
  await browser.close();
}
if (failed) {
  console.error(String(failed.message || failed));
  process.exit(1);
}
