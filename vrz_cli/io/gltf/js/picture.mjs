// Renders pictures of GLBs in headless Chromium with three.js (driven by vrz_cli/io/gltf/pictures.py).
//
// Usage: node picture.mjs <puppeteer-core package dir> <chromium executable> <page URL> <jobs.json>
// jobs.json: [{url, out, times: [fractions of the clip], clip, framing: "figure"|"face", focus, title,
//              width, height}, ...]. Prints one JSON line: the per-job report (clips, frames).
// Exit codes: 0 all written, 1 a page or render error (printed on stderr).

import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';

const [packageDir, chromium, pageUrl, jobsFile] = process.argv.slice(2);
const require = createRequire(path.join(packageDir, 'package.json'));
const puppeteer = require(packageDir);
const jobs = JSON.parse(await readFile(jobsFile, 'utf8'));
const browser = await puppeteer.launch({
  executablePath: chromium, headless: true,
  args: ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox',
         '--ignore-gpu-blocklist', '--disable-dev-shm-usage'],
});
let failed = false;
try {
  const page = await browser.newPage();
  page.on('pageerror', error => { failed = true; console.error(`page error: ${error.message}`); });
  await page.goto(pageUrl);
  await page.waitForFunction('window.ready === true', {timeout: 60000});
  const reports = [];
  for (const job of jobs) {
    const views = 2;
    await page.setViewport({width: job.width * job.times.length, height: job.height * views});
    const info = await page.evaluate(j => window.render(j), job);
    await page.screenshot({path: job.out});
    reports.push(info);
  }
  console.log(JSON.stringify(reports));
} catch (error) {
  failed = true;
  console.error(String(error && error.message || error));
} finally {
  await browser.close();
}
process.exit(failed ? 1 : 0);
