// A Foxglove WebSocket client (@foxglove/ws-protocol) for the tests of the rigtwin live view:
// subscribes to every channel the server advertises, prints "ready" once it has subscribed to
// at least MIN_CHANNELS of them, keeps every message (JSON) by topic, and after the final
// criteria report writes them to OUT_FILE and exits.
// usage: node client.js PORT MIN_CHANNELS OUT_FILE [TIMEOUT_S]
const fs = require("fs");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [port, minChannels, outFile, timeoutS] = process.argv.slice(2);
// foxglove-sdk 0.30 speaks the protocol under the subprotocol name foxglove.sdk.v1
const ws = new WebSocket(`ws://127.0.0.1:${port}`, ["foxglove.sdk.v1"]);
const client = new FoxgloveClient({ ws });
const topics = new Map(); // subscription id -> topic
const received = {};
let serverName = null;

function finish(code, why) {
  fs.writeFileSync(outFile, JSON.stringify({ server: serverName, why, topics: received }));
  process.exit(code);
}

client.on("serverInfo", (info) => { serverName = info.name; });
client.on("advertise", (channels) => {
  for (const channel of channels) {
    if (channel.encoding !== "json") continue;
    topics.set(client.subscribe(channel.id), channel.topic);
  }
  if (topics.size >= Number(minChannels)) console.log("ready");
});
client.on("message", ({ subscriptionId, data }) => {
  const topic = topics.get(subscriptionId);
  const msg = JSON.parse(new TextDecoder().decode(data));
  (received[topic] = received[topic] || []).push(msg);
  if (topic.endsWith("/rig/criteria") && msg.final) setTimeout(() => finish(0, "final criteria"), 500);
});
client.on("error", (err) => finish(1, `error: ${err}`));
client.on("close", () => finish(1, "the server closed the connection"));
process.on("SIGTERM", () => finish(3, "terminated"));
setTimeout(() => finish(2, "timed out"), Number(timeoutS || 60) * 1000);
