// Opens a generated report in headless Chromium (Debian's, driven by playwright-core) and
// checks that every listed plot rendered with data, that nothing was logged as an error and
// that no network request was made (the file must be self-contained), that the table of
// contents links every section, and that the bar charts named in BARS drew the number of bars
// given (one per car and category in a comparison). Saves a screenshot.
//   node browser_test.js NODE_MODULES REPORT.html SCREENSHOT.png ID[,ID...] [ID=BARS[,ID=BARS...]]
'use strict';
const path = require('path');
const fs = require('fs');
const os = require('os');

const [nodeModules, report, screenshot, expectList, barList] = process.argv.slice(2);
if (!expectList) {
  console.error('usage: node browser_test.js NODE_MODULES REPORT.html SCREENSHOT.png ID[,ID...]');
  process.exit(2);
}
let chromium;
try {
  ({ chromium } = require(path.resolve(nodeModules, 'playwright-core')));
} catch (e) {
  console.error(`playwright-core not found under ${nodeModules}: run scripts/setup.sh (${e.message})`);
  process.exit(1);
}
const executablePath = process.env.HEVSIM_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(executablePath)) {
  console.error(`Chromium not found at ${executablePath}: run scripts/setup.sh (Debian package chromium)`);
  process.exit(1);
}
if (!fs.existsSync(report)) {
  console.error(`report not found: ${report}`);
  process.exit(1);
}

(async () => {
  const failures = [];
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'hevsim-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync'],
    viewport: { width: 1280, height: 900 },
  });
  try {
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') failures.push(`console error: ${m.text()}`); });
    page.on('pageerror', (e) => failures.push(`page error: ${e.message}`));
    page.on('request', (r) => {
      const u = r.url();
      if (!u.startsWith('file:') && !u.startsWith('data:') && !u.startsWith('blob:')) failures.push(`network request: ${u}`);
    });
    const t0 = Date.now();
    await page.goto('file://' + path.resolve(report), { waitUntil: 'load' });
    await page.waitForSelector('body[data-rendered]', { timeout: 120000 });  // generous: the machines are shared
    const listed = await page.evaluate(() => window.HEVSIM_PLOTS || []);
    const expected = expectList.split(',');
    for (const id of expected) if (!listed.includes(id)) failures.push(`plot ${id} is not in the report`);
    const states = await page.evaluate((ids) => ids.map((id) => {
      const el = document.getElementById(id);
      if (!el) return { id, ok: false, why: 'no element' };
      const svg = el.querySelector('.main-svg');
      const lengths = (el.data || []).map((t) => {
        if (t.type === 'sankey') return (t.link && t.link.value) ? t.link.value.length : 0;
        if (t.z) return t.z.length;
        return Math.max(t.x ? t.x.length : 0, t.y ? t.y.length : 0);
      });
      const points = lengths.reduce((a, b) => a + b, 0);
      const box = el.getBoundingClientRect();
      return { id, ok: !!svg && points > 0 && box.height > 50, why: `svg ${!!svg}, traces ${lengths.length}, points ${points}, height ${box.height}` };
    }), listed);
    for (const s of states) {
      console.log(`${s.ok ? 'ok  ' : 'FAIL'} ${s.id}: ${s.why}`);
      if (!s.ok) failures.push(`plot ${s.id} not rendered with data (${s.why})`);
    }
    // The table of contents: one link per section, each to an existing section.
    const toc = await page.evaluate(() => {
      const sections = Array.from(document.querySelectorAll('section')).map((s) => s.id);
      const links = Array.from(document.querySelectorAll('nav.toc a')).map((a) => a.getAttribute('href'));
      return { sections, links };
    });
    if (toc.sections.length === 0) failures.push('no sections');
    for (const id of toc.sections) {
      if (!id) failures.push('a section without an id (the contents cannot link it)');
      else if (!toc.links.includes('#' + id)) failures.push(`the contents do not link section ${id}`);
    }
    for (const href of toc.links)
      if (!toc.sections.includes(href.replace(/^#/, ''))) failures.push(`the contents link ${href}, which is no section`);
    console.log(`contents: ${toc.links.length} links, ${toc.sections.length} sections`);
    // Bar charts: the bars drawn (a bar with no value draws an empty path).
    for (const spec of (barList ? barList.split(',') : [])) {
      const [id, n] = spec.split('=');
      const drawn = await page.evaluate((id) => {
        const el = document.getElementById(id);
        if (!el) return -1;
        return Array.from(el.querySelectorAll('.barlayer .point path')).filter((p) => {
          const d = p.getAttribute('d') || '';
          return d !== '' && d !== 'M0,0Z';
        }).length;
      }, id);
      console.log(`${drawn === Number(n) ? 'ok  ' : 'FAIL'} ${id}: ${drawn} bars, expected ${n}`);
      if (drawn !== Number(n)) failures.push(`bar chart ${id}: ${drawn} bars drawn, expected ${n}`);
    }
    fs.mkdirSync(path.dirname(path.resolve(screenshot)), { recursive: true });
    await page.screenshot({ path: screenshot, fullPage: true });
    console.log(`${listed.length} plots rendered in ${Date.now() - t0} ms; screenshot ${path.resolve(screenshot)}`);
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
  if (failures.length) {
    for (const f of failures) console.error(f);
    process.exit(1);
  }
  console.log('browser test passed');
})().catch((e) => { console.error(e); process.exit(1); });
