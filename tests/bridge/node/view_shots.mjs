// Loads pivot view in headless Chromium (cdp.mjs): waits until the page shows a step number,
// takes a screenshot, waits SECONDS, takes another. Writes {steps: [a, b]} to OUT.json and the
// screenshots to SHOT1, SHOT2, and what the page drew of the terrain (`terrain`: "meshes patches", or "").
// Usage: node view_shots.mjs CHROME URL SECONDS SHOT1 SHOT2 OUT.json
import { writeFileSync } from "node:fs";
import { openPage, sleep } from "./cdp.mjs";

const [chrome, url, seconds, shot1, shot2, out] = process.argv.slice(2);
const page = await openPage(chrome, url);
const fail = (why) => { console.log(`FAIL: ${why}`); page.kill(); process.exit(1); };
setTimeout(() => fail("timed out"), 90000);
const step = async () => {
  const n = Number(await page.evaluate("document.getElementById('step')?.textContent ?? ''"));
  return Number.isFinite(n) ? n : null;
};
let a = null;
for (let i = 0; i < 100 && a === null; ++i) { await sleep(200); a = await step(); }
if (a === null) fail("the page never showed a step number");
await sleep(1500);  // a few frames drawn
a = await step();
await page.shoot(shot1);
await sleep(Number(seconds) * 1000);
const b = await step();
await page.shoot(shot2);
const terrain = await page.evaluate("document.body.dataset.terrain ?? ''");  // "meshes patches" once /pivot/terrain came
writeFileSync(out, JSON.stringify({ steps: [a, b], terrain }));
console.log(`steps ${a} -> ${b}`);
page.close();
process.exit(0);
