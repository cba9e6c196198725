// pivot view playing a recording, in headless Chromium (cdp.mjs), driven as a user would with
// the page's own timeline controls: waits for the timeline, pauses (the step and position stay),
// seeks to a quarter of the recording (the position lands there and the view follows), steps two
// ticks on, plays at 2x, and takes a screenshot at each stage. Writes what it saw to OUT.json.
// Usage: node view_playback.mjs CHROME URL SHOT_DIR OUT.json
import { writeFileSync } from "node:fs";
import { join } from "node:path";
import { openPage, sleep } from "./cdp.mjs";

const [chrome, url, shots, out] = process.argv.slice(2);
const page = await openPage(chrome, url);
const fail = (why) => { console.log(`FAIL: ${why}`); page.kill(); process.exit(1); };
setTimeout(() => fail("timed out"), 90000);
const state = () => page.evaluate("fetch('/playback').then((r) => r.json())");
const seen = () => page.evaluate("({ step: document.getElementById('step').textContent, time: document.getElementById('time').textContent, " +
  "timeline: !document.getElementById('timeline').hidden, label: document.getElementById('playpause').textContent })");
const click = (id) => page.evaluate(`document.getElementById('${id}').click()`);
const report = {};

let v = null;
for (let i = 0; i < 100; ++i) {
  await sleep(200);
  v = await seen();
  if (v.timeline && Number.isFinite(Number(v.step))) break;
}
if (!v.timeline || !Number.isFinite(Number(v.step))) fail(`no timeline or no step on the page: ${JSON.stringify(v)}`);
// The bridge has played since it started, and a cold Chromium can take longer to load the page
// than the recording lasts: back to the start with the scrub bar, then play, as a user would.
await page.evaluate("(() => { const s = document.getElementById('scrub'); s.value = 0; s.dispatchEvent(new Event('change')); })()");
await sleep(300);
if ((await state()).paused) await click("playpause");
await sleep(1500);
report.playing = { state: await state(), seen: await seen() };
await page.shoot(join(shots, "playback_playing.png"));

await click("playpause");  // pause
await sleep(500);
const a = { state: await state(), seen: await seen() };
await sleep(1500);
const b = { state: await state(), seen: await seen() };
report.paused = [a, b];

const d = a.state.duration_s;
await page.evaluate(`(() => { const s = document.getElementById('scrub'); s.value = ${d / 4}; s.dispatchEvent(new Event('change')); })()`);
await sleep(1000);
report.seek = { to: d / 4, state: await state(), seen: await seen() };
await page.shoot(join(shots, "playback_seek.png"));

await click("fwd");
await sleep(300);
await click("fwd");
await sleep(800);
report.step = { state: await state(), seen: await seen() };

await page.evaluate("(() => { const r = document.getElementById('rate'); r.value = '2'; r.dispatchEvent(new Event('change')); })()");
await sleep(300);
await click("playpause");  // play
const t0 = (await state()).position_s;
await sleep(1500);
report.fast = { from: t0, state: await state(), seen: await seen() };
await page.shoot(join(shots, "playback.png"));
writeFileSync(out, JSON.stringify(report, null, 1));
console.log(JSON.stringify(report));
page.close();
process.exit(0);
