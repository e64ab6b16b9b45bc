// The report pages as a reader's browser shows them: every page given on
// the command line (the `eom report` of every model, written by .ci/run)
// opened in Debian's chromium, headless, with no network, and checked:
// no console error, no KaTeX error drawn, every formula and every plot
// with a size on screen, nothing fetched beside the page, KaTeX's fonts
// loaded from the page itself, and the same with JavaScript disabled (the
// page must need none). A screenshot of each page's top goes beside it
// (NAME.png). Exit 1 on any failure, naming the page and the check.
//
// Run: node report.mjs target/report/*.html   (needs /usr/bin/chromium)

import { chromium } from 'playwright-core';
import { basename } from 'node:path';
import { pathToFileURL } from 'node:url';

const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const pages = process.argv.slice(2);
if (pages.length === 0) {
  console.error('usage: node report.mjs PAGE.html...');
  process.exit(2);
}

// This machine has no network: nothing may try to reach it (playwright
// gives the browser a fresh user-data-dir of its own for each launch).
const browser = await chromium.launch({
  executablePath: CHROMIUM,
  headless: true,
  args: [
    '--headless',
    '--no-sandbox',
    '--disable-gpu',
    '--disable-quic',
    '--no-first-run',
    '--disable-background-networking',
    '--disable-component-update',
    '--disable-sync',
  ],
});

const failures = [];
const fail = (page, what) => failures.push(`${basename(page)}: ${what}`);

// What the reader sees, measured in the page.
async function measure(tab) {
  return tab.evaluate(() => {
    const box = (e) => {
      const r = e.getBoundingClientRect();
      return r.width > 0 && r.height > 0;
    };
    const formulas = [...document.querySelectorAll('.katex')];
    const plots = [...document.querySelectorAll('figure.plot svg')];
    return {
      formulas: formulas.length,
      emptyFormulas: formulas.filter((e) => !box(e)).map((e) => e.textContent.slice(0, 60)),
      errors: document.querySelectorAll('.katex-error').length,
      plots: plots.length,
      hiddenPlots: plots.filter((e) => !box(e)).length,
      sections: document.querySelectorAll('details.section').length,
      scripts: document.querySelectorAll('script').length,
    };
  });
}

for (const page of pages) {
  const url = pathToFileURL(page).href;
  for (const javaScriptEnabled of [true, false]) {
    const label = javaScriptEnabled ? '' : ' (JavaScript disabled)';
    const context = await browser.newContext({
      javaScriptEnabled,
      viewport: { width: 1100, height: 1500 },
    });
    const tab = await context.newPage();
    tab.on('console', (m) => {
      if (m.type() === 'error') fail(page, `console error${label}: ${m.text()}`);
    });
    tab.on('pageerror', (e) => fail(page, `page error${label}: ${e.message}`));
    tab.on('request', (r) => {
      const u = r.url();
      if (u !== url && !u.startsWith('data:')) fail(page, `fetched ${u}${label}`);
    });
    await tab.goto(url, { waitUntil: 'load' });
    // evaluate() runs in the page even when the page's own scripts may
    // not: playwright's evaluation is not the page's JavaScript.
    await tab.evaluate(() => document.fonts.ready);
    const m = await measure(tab);
    if (m.formulas < 20) fail(page, `only ${m.formulas} formulas${label}`);
    if (m.errors > 0) fail(page, `${m.errors} KaTeX errors${label}`);
    if (m.emptyFormulas.length > 0)
      fail(page, `${m.emptyFormulas.length} formulas with no size${label}: ${m.emptyFormulas[0]}`);
    if (m.hiddenPlots > 0) fail(page, `${m.hiddenPlots} of ${m.plots} plots not visible${label}`);
    if (m.scripts > 0) fail(page, `${m.scripts} script elements${label}`);
    const fonts = await tab.evaluate(() =>
      ['KaTeX_Main', 'KaTeX_Math'].filter((f) => !document.fonts.check(`16px ${f}`)),
    );
    if (fonts.length > 0) fail(page, `fonts not loaded${label}: ${fonts.join(', ')}`);
    if (javaScriptEnabled) {
      await tab.screenshot({ path: page.replace(/\.html$/, '.png') });
      console.log(
        `${basename(page)}: ${m.formulas} formulas, ${m.plots} plots, ${m.sections} sections`,
      );
    }
    await context.close();
  }
}
await browser.close();

if (failures.length > 0) {
  for (const f of failures) console.error(`FAIL ${f}`);
  process.exit(1);
}
console.log(`browser test: ${pages.length} pages passed, with and without JavaScript`);
