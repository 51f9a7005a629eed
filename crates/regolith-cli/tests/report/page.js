// Opens a report page in headless Chromium and prints one JSON line:
// {"errors": [console errors and uncaught exceptions], "value": <what EXPR returned>}.
// Usage: node page.js CHROMIUM PAGE.html EXPR
// EXPR is the body of an async function run in the page once `regolithReport` is ready.
const puppeteer = require('puppeteer-core');

(async () => {
  const [chromium, file, expr] = process.argv.slice(2);
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
  });
  const errors = [];
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 900 });
    page.on('console', (m) => m.type() === 'error' && errors.push('console: ' + m.text()));
    page.on('pageerror', (e) => errors.push('exception: ' + e.message));
    page.on('requestfailed', (r) => errors.push('request failed: ' + r.url()));
    await page.goto('file://' + file, { waitUntil: 'load', timeout: 60000 });
    await page.waitForFunction('window.regolithReport !== undefined', { timeout: 30000 });
    const value = await page.evaluate('(async () => {' + expr + '})()');
    console.log(JSON.stringify({ errors: errors, value: value === undefined ? null : value }));
  } finally {
    await browser.close();
  }
})().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
