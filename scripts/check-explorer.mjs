// Drives `spheredrive explore` in headless Chromium over the DevTools protocol (Node's own
// WebSocket and fetch, no package): starts the explorer on a free port, loads the page, moves
// the first slider, waits for the redraw, and checks that the displayed peak slip equals
// `spheredrive simulate` of the saved problem file (1e-12 relative), that the polar figure
// changed, and that the console stayed silent. Writes a screenshot of the page after the move.
//   node --experimental-websocket scripts/check-explorer.mjs BIN PROBLEM SCREENSHOT.png
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, writeFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [bin, problem, shot] = process.argv.slice(2);
if (!bin || !problem || !shot) { console.error("usage: check-explorer.mjs BIN PROBLEM SCREENSHOT.png"); process.exit(2); }
const children = [];
const profile = mkdtempSync(join(tmpdir(), "explore-chromium-"));
function finish(code, message) {
  if (message) console.error(`check-explorer: ${message}`);
  for (const c of children) c.kill("SIGTERM");
  try { rmSync(profile, { recursive: true, force: true, maxRetries: 5 }); } catch { /* chromium still closing */ }
  process.exit(code);
}
setTimeout(() => finish(1, "timed out after 60 s"), 60000).unref();

/// The first line of a child's stream that matches `re`.
function line(stream, re) {
  return new Promise((resolve) => {
    let text = "";
    stream.on("data", (d) => { text += d; const m = text.match(re); if (m) resolve(m[1]); });
  });
}

const server = spawn(bin, ["explore", problem, "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
children.push(server);
const url = await line(server.stdout, /(http:\/\/127\.0\.0\.1:\d+\/)/);

const browser = spawn("chromium", ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync", `--user-data-dir=${profile}`,
  "--remote-debugging-port=0", "--window-size=1300,1500", "about:blank"], { stdio: ["ignore", "ignore", "pipe"] });
children.push(browser);
const wsUrl = await line(browser.stderr, /DevTools listening on (ws:\/\/\S+)/);

const ws = new WebSocket(wsUrl);
await new Promise((r) => ws.addEventListener("open", r));
let nextId = 1;
const waiting = new Map();
const errors = [];
ws.addEventListener("message", (ev) => {
  const m = JSON.parse(ev.data);
  if (m.id && waiting.has(m.id)) { waiting.get(m.id)(m); waiting.delete(m.id); return; }
  if (m.method === "Runtime.consoleAPICalled") errors.push(`console.${m.params.type}: ${m.params.args.map((a) => a.value).join(" ")}`);
  if (m.method === "Runtime.exceptionThrown") errors.push(`exception: ${m.params.exceptionDetails.text}`);
  if (m.method === "Log.entryAdded" && ["error", "warning"].includes(m.params.entry.level)) errors.push(`log: ${m.params.entry.text}`);
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  ws.send(JSON.stringify({ id, method, params, sessionId }));
  return new Promise((resolve, reject) => waiting.set(id, (m) => (m.error ? reject(new Error(`${method}: ${m.error.message}`)) : resolve(m.result))));
}
const { targetId } = await send("Target.createTarget", { url: "about:blank" });
const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
const page = (method, params) => send(method, params, sessionId);
await page("Runtime.enable");
await page("Log.enable");
await page("Page.enable");
const evaluate = async (expr) => (await page("Runtime.evaluate", { expression: expr, returnByValue: true, awaitPromise: true })).result.value;
async function until(expr, what) {
  for (let k = 0; k < 200; k++) {
    if (await evaluate(expr)) return;
    await new Promise((r) => setTimeout(r, 50));
  }
  finish(1, `gave up waiting for ${what}`);
}

await page("Page.navigate", { url });
await until("document.body && document.body.dataset.updates === '1'", "the first drawing");
const polarBefore = await evaluate("document.getElementById('polar').innerHTML");
// Move the first slider to a quarter of its range, as a user's drag ends there.
await evaluate(`(() => { const r = document.getElementById('slider-0');
  r.value = Number(r.min) + 0.27 * (Number(r.max) - Number(r.min)); r.dispatchEvent(new Event('input')); })()`);
await until("document.body.dataset.updates === '2'", "the redraw after the move");
const shown = Number(await evaluate("document.getElementById('peak-slip').dataset.value"));
const polarAfter = await evaluate("document.getElementById('polar').innerHTML");
const png = await page("Page.captureScreenshot", { format: "png", captureBeyondViewport: true });
writeFileSync(shot, Buffer.from(png.data, "base64"));

const saved = join(profile, "saved.yaml");
writeFileSync(saved, await (await fetch(url + "api/problem.yaml")).text());
const simulated = JSON.parse(execFileSync(bin, ["simulate", saved, "--json"], { encoding: "utf8" })).summary.peak_slip;
const fails = [];
if (!(Math.abs(shown - simulated) <= 1e-12 * Math.max(1, Math.abs(simulated)))) fails.push(`the page shows peak slip ${shown}, simulate of the saved file gives ${simulated}`);
if (polarBefore === polarAfter || !polarAfter.includes("<svg")) fails.push("the polar figure did not change after the move");
if (errors.length) fails.push(`console: ${errors.join(" | ")}`);
if (fails.length) finish(1, fails.join("; "));
console.log(`check-explorer: ${url} redrew after a slider move; peak slip ${shown} = simulate of the saved file; polar figure changed; console silent; screenshot ${shot}`);
finish(0);
