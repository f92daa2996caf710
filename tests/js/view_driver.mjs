// Drives a `dasmat view` page in headless Chromium (the Debian package) for tests/tests/view.rs:
//
//   node tests/js/view_driver.mjs PAGE.html PLAN.json OUT_DIR
//
// PLAN: { "chromium": "/usr/bin/chromium", "steps": [{ "t": 5.0, "screenshot": true }, …],
//         "pick": [run indices to step through; default [0]], "camera": "chase" }
// Prints one JSON line: load times, the page's state after loading, and per step the
// instruments' values (window.dasmatView) and the screenshot file (OUT_DIR/step-N.png).
import { chromium } from "playwright-core";
import { readFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const [page_, planFile, outDir] = process.argv.slice(2);
const plan = JSON.parse(readFileSync(planFile, "utf8"));
const browser = await chromium.launch({
  executablePath: plan.chromium || "/usr/bin/chromium",
  headless: true,
  args: [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
  ],
});
const result = { console: [], requests: [] };
try {
  const context = await browser.newContext({ viewport: { width: 1280, height: 1400 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.on("console", (m) => { if (m.type() === "error" || m.type() === "warning") result.console.push(m.type() + ": " + m.text()); });
  page.on("pageerror", (e) => result.console.push("pageerror: " + e.message));
  // Everything the page asks for besides itself (it must ask for nothing).
  page.on("request", (r) => { const u = r.url(); if (!u.startsWith("file:") && !u.startsWith("blob:") && !u.startsWith("data:")) result.requests.push(u); });
  const start = Date.now();
  await page.goto(pathToFileURL(resolve(page_)).href, { waitUntil: "load", timeout: 120000 });
  result.loadEventMs = Date.now() - start;
  await page.waitForFunction(() => window.dasmatView && (window.dasmatView.ready || window.dasmatView.error), null, { timeout: 120000 });
  result.readyMs = Date.now() - start;
  result.state = await page.evaluate(() => {
    const v = window.dasmatView;
    const r = document.getElementById("pfd").getBoundingClientRect();
    const c = document.getElementById("scene").getBoundingClientRect();
    return { error: v.error, ready: v.ready, loadMs: v.loadMs, samples: v.samples, drawn: v.drawn, webgl: v.webgl,
      runs: v.runs, signals: v.signals, adi: v.adi, pfd: { x: r.x, y: r.y, w: r.width, h: r.height },
      scene: { x: c.x, y: c.y, w: c.width, h: c.height },
      plots: document.querySelectorAll(".plot").length };
  });
  if (plan.camera) await page.evaluate((m) => window.dasmatView.camera(m), plan.camera);
  result.steps = [];
  let n = 0;
  for (const run of plan.pick || [0]) {
    await page.evaluate((i) => window.dasmatView.pick(i), run);
    for (const s of plan.steps) {
      const inst = await page.evaluate((t) => window.dasmatView.setTime(t), s.t);
      const scene = await page.evaluate(() => window.dasmatView.scene);
      const step = { run, t: s.t, instruments: inst, scene };
      if (s.screenshot) {
        step.screenshot = join(outDir, `step-${n}.png`);
        await page.screenshot({ path: step.screenshot });
      }
      result.steps.push(step);
      n++;
    }
  }
  if (plan.play) {
    // Play for a moment at a speed: the time must advance.
    const t0 = await page.evaluate((sp) => { const v = window.dasmatView; v.setTime(v.runs ? 0 : 0); v.setSpeed(sp); v.play(); return v.t; }, plan.play);
    await page.waitForTimeout(800);
    result.played = await page.evaluate(() => { const v = window.dasmatView; v.pause(); return { t: v.t, playing: v.playing }; });
    result.played.t0 = t0;
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(result));
