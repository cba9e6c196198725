// A Foxglove client that publishes through pivot bridge --allow-publish: advertises a
// SimControl channel and sends SIM_PAUSE, then SIM_RESUME after SECONDS, encoded with
// Foxglove's OMG IDL writer from the repository's IDL. Usage: node publish.mjs URL SECONDS IDL_DIR
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageWriter } from "@foxglove/omgidl-serialization";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, seconds, idlDir] = process.argv.slice(2);
const idl = ["Common.idl", "SimControl.idl"].map((f) => readFileSync(join(idlDir, f), "utf8").replace(/^#include.*$/gm, "")).join("\n");
const writer = new MessageWriter("pivot::msg::SimControl", parseIDL(idl), { kind: 0x01 });  // CDR little endian (XCDR1)
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const statuses = [];
client.on("status", (s) => statuses.push(s.message));
client.on("serverInfo", async (info) => {
  if (!info.capabilities.includes("clientPublish")) {
    console.log("FAIL: the bridge does not offer clientPublish");
    process.exit(1);
  }
  const ch = client.advertise({ topic: "SimControl", encoding: "cdr", schemaName: "pivot::msg::SimControl" });
  const send = (seq, command) => client.sendMessage(ch, writer.writeMessage({
    seq, command, initial_state: "", push_force: { x: 0, y: 0, z: 0 }, push_duration: 0, push_body: 0, clock_mode: 0 }));
  await new Promise((r) => setTimeout(r, 500));
  send(1, 1);  // SIM_PAUSE
  console.log("sent SIM_PAUSE");
  await new Promise((r) => setTimeout(r, Number(seconds) * 1000));
  send(2, 2);  // SIM_RESUME
  console.log("sent SIM_RESUME");
  await new Promise((r) => setTimeout(r, 500));
  client.close();
  console.log(statuses.length ? `FAIL: ${statuses.join("; ")}` : "ok");
  process.exit(statuses.length ? 1 : 0);
});
setTimeout(() => { console.log("FAIL: no serverInfo"); process.exit(1); }, 15000);
