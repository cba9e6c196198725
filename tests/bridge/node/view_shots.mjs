// Loads pivot view in headless Chromium through the DevTools protocol (npm's ws): waits until
// the page shows a step number, takes a screenshot, waits SECONDS, takes another. Writes
// {steps: [a, b]} to OUT.json and the screenshots to SHOT1, SHOT2.
// Usage: node view_shots.mjs CHROME URL SECONDS SHOT1 SHOT2 OUT.json
import { spawn } from "node:child_process";
import { mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import WebSocket from "ws";

const [chrome, url, seconds, shot1, shot2, out] = process.argv.slice(2);
const profile = mkdtempSync(join(tmpdir(), "pivot-view-"));
const browser = spawn(chrome, ["--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
  "--window-size=1400,800", "--remote-debugging-port=0", `--user-data-dir=${profile}`, "about:blank"], { stdio: ["ignore", "ignore", "pipe"] });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const fail = (why) => { console.log(`FAIL: ${why}`); browser.kill("SIGKILL"); process.exit(1); };
setTimeout(() => fail("timed out"), 90000);

const endpoint = await new Promise((resolve) => {
  let err = "";
  browser.stderr.on("data", (d) => {
    err += d;
    const m = err.match(/DevTools listening on (ws:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
});
const port = new URL(endpoint).port;
const targets = await (await fetch(`http://127.0.0.1:${port}/json/list`)).json();
const page = targets.find((t) => t.type === "page");
const ws = new WebSocket(page.webSocketDebuggerUrl);
await new Promise((r) => ws.on("open", r));
let id = 0;
const pending = new Map();
ws.on("message", (m) => {
  const msg = JSON.parse(m);
  if (msg.id && pending.has(msg.id)) pending.get(msg.id)(msg), pending.delete(msg.id);
});
const call = (method, params = {}) => new Promise((resolve) => {
  pending.set(++id, resolve);
  ws.send(JSON.stringify({ id, method, params }));
});
const step = async () => {
  const r = await call("Runtime.evaluate", { expression: "document.getElementById('step')?.textContent ?? ''" });
  const n = Number(r.result?.result?.value);
  return Number.isFinite(n) ? n : null;
};
const shoot = async (file) => {
  const r = await call("Page.captureScreenshot", { format: "png" });
  writeFileSync(file, Buffer.from(r.result.data, "base64"));
};
await call("Page.enable");
await call("Emulation.setDeviceMetricsOverride", { width: 1400, height: 800, deviceScaleFactor: 1, mobile: false });
await call("Page.navigate", { url });
let a = null;
for (let i = 0; i < 100 && a === null; ++i) { await sleep(200); a = await step(); }
if (a === null) fail("the page never showed a step number");
await sleep(1500);  // a few frames drawn
a = await step();
await shoot(shot1);
await sleep(Number(seconds) * 1000);
const b = await step();
await shoot(shot2);
writeFileSync(out, JSON.stringify({ steps: [a, b] }));
console.log(`steps ${a} -> ${b}`);
browser.kill("SIGTERM");
process.exit(0);
