// A Foxglove WebSocket client (npm's @foxglove/ws-protocol, the protocol's reference client)
// against pivot bridge: subscribes to SensorState, GroundTruth and the scene, decodes the CDR
// samples with Foxglove's OMG IDL decoder from the advertised schemas, and checks them
// against GroundTruth. Usage: node client.mjs URL SECONDS OUT.json
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { writeFileSync } from "node:fs";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const [url, seconds, out] = process.argv.slice(2);
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const wanted = new Set(["SensorState", "GroundTruth", "/pivot/scene"]);
const subs = new Map(); // subscription id -> { topic, decode }
const truth = new Map(), sensor = new Map(), scenes = [];
const result = { serverInfo: null, channels: [], counts: {}, errors: [] };

client.on("serverInfo", (i) => (result.serverInfo = i.name));
client.on("status", (s) => result.errors.push(`status ${s.level}: ${s.message}`));
client.on("error", (e) => result.errors.push(`error: ${e.message ?? e}`));
client.on("advertise", (channels) => {
  for (const c of channels) {
    result.channels.push({ topic: c.topic, encoding: c.encoding, schemaName: c.schemaName, schemaEncoding: c.schemaEncoding });
    if (!wanted.has(c.topic)) continue;
    let decode;
    if (c.encoding === "cdr") {
      const reader = new MessageReader(c.schemaName, parseIDL(c.schema));
      decode = (bytes) => reader.readMessage(bytes);
    } else {
      decode = (bytes) => JSON.parse(new TextDecoder().decode(bytes));
    }
    subs.set(client.subscribe(c.id), { topic: c.topic, decode });
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const s = subs.get(subscriptionId);
  if (!s) return;
  result.counts[s.topic] = (result.counts[s.topic] ?? 0) + 1;
  try {
    const m = s.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    if (s.topic === "GroundTruth") truth.set(BigInt(m.stamp_ns), m), truth.size > 20000 && truth.delete(truth.keys().next().value);
    else if (s.topic === "SensorState") sensor.set(BigInt(m.seq), m);
    else scenes.push(m);
  } catch (e) {
    result.errors.push(`decode ${s.topic}: ${e.message}`);
  }
});

setTimeout(() => {
  client.close();
  // SensorState and GroundTruth of the same tick carry the same seq and stamp.
  const truthBySeq = new Map([...truth.values()].map((g) => [BigInt(g.seq), g]));
  let pairs = 0, stampMismatch = 0;
  for (const [seq, s] of sensor) {
    const g = truthBySeq.get(seq);
    if (!g) continue;
    ++pairs;
    if (BigInt(s.stamp_ns) !== BigInt(g.stamp_ns)) ++stampMismatch;
  }
  // The scene's torso cube and stance foot against the GroundTruth of the same stamp.
  let scenePairs = 0, sceneWorst = 0;
  for (const sc of scenes) {
    const e = sc.entities[0];
    const stamp = BigInt(e.timestamp.sec) * 1000000000n + BigInt(e.timestamp.nsec);
    const g = truth.get(stamp);
    if (!g) continue;
    ++scenePairs;
    const c = e.cubes[0].pose.position, p = g.links[0].position, f = e.spheres[0].pose.position, pv = g.pivot_position;
    sceneWorst = Math.max(sceneWorst, Math.abs(c.x - p.x), Math.abs(c.y - p.y), Math.abs(c.z - p.z),
                          Math.abs(f.x - pv.x), Math.abs(f.y - pv.y), Math.abs(f.z - pv.z));
  }
  Object.assign(result, { pairs, stampMismatch, scenePairs, sceneWorst, steps: [...truth.values()].at(-1)?.step_index ?? -1 });
  writeFileSync(out, JSON.stringify(result, null, 1));
  const ok = result.serverInfo && pairs > 100 && stampMismatch === 0 && scenePairs > 10 && sceneWorst < 1e-6 && result.errors.length === 0;
  console.log(`${ok ? "ok" : "FAIL"}: ${JSON.stringify({ counts: result.counts, pairs, stampMismatch, scenePairs, sceneWorst, errors: result.errors.slice(0, 3) })}`);
  process.exit(ok ? 0 : 1);
}, Number(seconds) * 1000);
