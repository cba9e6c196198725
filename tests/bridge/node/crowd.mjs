// N Foxglove WebSocket clients (npm's @foxglove/ws-protocol) against pivot bridge, each
// subscribed to every advertised channel, counting what arrives; the bridge test's crowd.
// Usage: node crowd.mjs URL CLIENTS SECONDS OUT.json
import wsProtocol from "@foxglove/ws-protocol";
import { writeFileSync } from "node:fs";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, clientsArg, seconds, out] = process.argv.slice(2);
const n = Number(clientsArg);
const results = [];
for (let k = 0; k < n; ++k) {
  const r = { channels: 0, subscribed: 0, messages: 0, bytes: 0, errors: [], closed: false };
  results.push(r);
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  client.on("advertise", (channels) => {
    r.channels += channels.length;
    for (const c of channels) {
      client.subscribe(c.id);
      ++r.subscribed;
    }
  });
  client.on("message", ({ data }) => {
    ++r.messages;
    r.bytes += data.byteLength;
  });
  client.on("error", (e) => r.errors.push(String(e.message ?? e)));
  client.on("close", () => (r.closed = true));
  setTimeout(() => client.close(), Number(seconds) * 1000);
}
setTimeout(() => {
  writeFileSync(out, JSON.stringify({ clients: n, results }, null, 1));
  process.exit(0);
}, Number(seconds) * 1000 + 500);
