// Browser end-to-end tests of the clinician's page: Debian's chromium driven
// by playwright-core, against the real screener-server on loopback (started
// and stopped here), with a bundle the caller trained. Prints one line per
// check and "N passed, N failed"; exits 1 on any failure. A browser that
// cannot start is a failure, never a skip.
//
// Usage: node run.mjs --server BIN --bundle DIR --db FILE --web-root DIR
//                     --artifacts DIR [--chromium PATH]
// Artifacts: a PNG of every view, the downloaded export, and
// web-measures.json (submit-to-next-question latency, first-load bytes).
import { spawn, execFileSync } from "node:child_process";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { createServer } from "node:net";
import { createRequire } from "node:module";
import { join } from "node:path";
import { chromium } from "playwright-core";

const require = createRequire(import.meta.url);
const opt = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []),
);
for (const k of ["server", "bundle", "db", "web-root", "artifacts"])
  if (!opt[k]) throw new Error(`--${k} is required`);
mkdirSync(opt.artifacts, { recursive: true });

let passed = 0;
let failed = 0;
function check(name, ok, detail = "") {
  if (ok) passed += 1;
  else failed += 1;
  console.log(`${ok ? "ok" : "FAIL"}: ${name}${ok || !detail ? "" : ` (${detail})`}`);
}

async function freePort() {
  return new Promise((resolve) => {
    const s = createServer();
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

// --- The server ------------------------------------------------------------------------------

function startServer(port) {
  const args = ["--bundle", opt.bundle, "--db", opt.db, "--listen", `127.0.0.1:${port}`, "--threads", "2", "--web-root", opt["web-root"]];
  const proc = spawn(opt.server, args, { stdio: ["ignore", "pipe", "pipe"] });
  let log = "";
  proc.stderr.on("data", (d) => (log += d));
  return new Promise((resolve, reject) => {
    proc.stdout.once("data", (d) => (String(d).startsWith("listening") ? resolve({ proc, log: () => log }) : reject(new Error(String(d)))));
    proc.once("exit", (code) => reject(new Error(`server exited ${code}: ${log}`)));
  });
}

async function stopServer(s) {
  const done = new Promise((r) => s.proc.once("exit", r));
  s.proc.kill("SIGTERM");
  await done;
}

function createToken() {
  const out = execFileSync(opt.server, ["token", "create", "--db", opt.db, "--role", "clinician", "--label", "web-e2e"], { encoding: "utf8" });
  return out.trim().split(/\s+/).at(-1);
}

// --- Page helpers -------------------------------------------------------------------------

const axeSource = readFileSync(require.resolve("axe-core/axe.min.js"), "utf8");

async function axeCheck(page, view) {
  await page.evaluate(axeSource);
  const result = await page.evaluate(() => globalThis.axe.run(document, { resultTypes: ["violations"] }));
  const bad = result.violations.filter((v) => v.impact === "serious" || v.impact === "critical");
  check(`axe: no serious or critical violation on ${view}`, bad.length === 0, bad.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(" ")).join(", ")}`).join("; "));
}

async function shot(page, name) {
  await page.screenshot({ path: join(opt.artifacts, `${name}.png`), fullPage: true });
}

async function visible(page, selector, timeout = 5000) {
  try {
    await page.locator(selector).waitFor({ state: "visible", timeout });
    return true;
  } catch {
    return false;
  }
}

async function signIn(page, token) {
  await page.fill("#token", token);
  await page.press("#token", "Enter");
}

function percentile(xs, q) {
  const s = [...xs].sort((a, b) => a - b);
  return s.length === 0 ? NaN : s[Math.min(s.length - 1, Math.floor(q * s.length))];
}

// --- The checks --------------------------------------------------------------------------

async function firstLoad(page, origin) {
  let bytes = 0;
  const headers = {};
  page.on("response", async (r) => {
    try {
      bytes += (await r.body()).length;
    } catch {
      // a redirect or an aborted response has no body
    }
    headers[new URL(r.url()).pathname] = r.headers();
  });
  await page.goto(origin + "/");
  await page.waitForLoadState("networkidle");
  page.removeAllListeners("response");
  const h = headers["/"] ?? {};
  check("the page carries a strict CSP", /default-src 'self'/.test(h["content-security-policy"] ?? "") && !/unsafe-inline/.test(h["content-security-policy"] ?? ""));
  check("the page carries nosniff and a referrer policy", h["x-content-type-options"] === "nosniff" && h["referrer-policy"] === "no-referrer");
  const asset = Object.entries(headers).find(([p]) => p.startsWith("/assets/app."));
  check("hashed assets are cached as immutable", asset !== undefined && /immutable/.test(asset[1]["cache-control"] ?? ""));
  check("first load under 150 kB", bytes < 150_000, `${bytes} bytes`);
  return bytes;
}

async function wrongToken(page) {
  await signIn(page, "scr_not-a-token");
  await page.waitForFunction(() => document.getElementById("signin-error").textContent !== "");
  check("a wrong token is refused with a sentence", /not valid/.test(await page.textContent("#signin-error")));
  check("a wrong token stays on the sign-in view", await page.isVisible("#view-signin"));
  await shot(page, "signin-wrong-token");
}

async function simulatedScreening(page) {
  await page.check('input[name="mode"][value="simulated"]');
  await page.fill("#participant", "sim-1");
  await page.fill("#budget", "5");
  await page.click("#start-form button[type=submit]");
  check("a simulated screening starts", await visible(page, "#view-interview"));
  await shot(page, "interview-simulated");
  await page.click("#run-all");
  check("a simulated screening runs to its summary", await visible(page, "#view-summary", 20000));
  const rows = await page.locator("#transcript tbody tr").count();
  check("the summary lists the greeting and 5 questions", rows === 6, `${rows} rows`);
  await shot(page, "summary-simulated");
  await axeCheck(page, "the summary");
}

const kAnswers = [
  "I am fine thanks, a bit tired today",
  "we went walking by the river with my daughter last sunday",
  "I used to work as a teacher for thirty years",
  "um I don't remember the name of the the place",
  "my wife and I like gardening, tomatoes mostly",
];

async function startLive(page, ref, budget) {
  await page.click("#back").catch(() => {});
  await page.goto(page.url().replace(/#.*$/, "") + "#/");
  await visible(page, "#view-home");
  await page.check('input[name="mode"][value="live"]');
  await page.fill("#participant", ref);
  await page.fill("#budget", String(budget));
  await page.click("#start-form button[type=submit]");
  return visible(page, "#view-interview");
}

// Answers the question shown; a slot left as a placeholder is filled in as a
// clinician would.
async function answer(page, text) {
  const before = await page.textContent("#iv-progress");
  const asked = await page.inputValue("#asked");
  if (/\[[a-z_]+\]/.test(asked)) await page.fill("#asked", asked.replace(/\[[a-z_]+\]/g, "the garden"));
  await page.evaluate(() => (document.getElementById("turn-error").textContent = ""));
  await page.fill("#answer", text);
  await page.press("#answer", "Enter");
  await page.waitForFunction((b) => document.getElementById("iv-progress").textContent !== b || !document.getElementById("view-summary").hidden || document.getElementById("turn-error").textContent !== "", before, { timeout: 10000 });
}

async function liveScreening(page) {
  check("a live screening starts", await startLive(page, "live-1", 35));
  await axeCheck(page, "the interview");
  await answer(page, kAnswers[0]);
  check("Enter sends the answer and clears the box", (await page.inputValue("#answer")) === "");
  await page.fill("#answer", "line one");
  await page.press("#answer", "Shift+Enter");
  await page.type("#answer", "line two");
  check("Shift+Enter starts a new line", (await page.inputValue("#answer")) === "line one\nline two");
  await page.fill("#answer", "");
  await page.click("#pick-open");
  await page.fill("#pick-search", "pet");
  await shot(page, "picker");
  const picked = await page.inputValue("#pick-list");
  check("the catalogue can be searched", picked.startsWith("pets."), picked);
  await page.click("#pick-use");
  check("a picked question is shown as the clinician's", (await page.textContent("#iv-chooser")).includes("Chosen by you"));
  await answer(page, "we had a dog called rex");
  for (let i = 1; i < kAnswers.length; ++i) await answer(page, kAnswers[i]);
  check("P(MCI) is shown with a chart", /P\(MCI\) \d\.\d\d/.test(await page.textContent("#pred-text")) && (await page.locator("#pred-chart svg circle").count()) >= 5);
  const predText = await page.textContent("#pred-text");
  check("P(MCI) comes with its uncertainty (the outlook) in words and on the chart",
    /likely \(80%\) end between \d\.\d\d and \d\.\d\d/.test(predText) && (await page.locator("#pred-chart svg polygon.outlook").count()) === 1, predText);
  await shot(page, "interview-live");
  return picked;
}

async function restartMidSession(page, server, port) {
  const asked = await page.inputValue("#asked");
  if (/\[[a-z_]+\]/.test(asked)) await page.fill("#asked", asked.replace(/\[[a-z_]+\]/g, "the garden"));
  await page.fill("#answer", "this answer must survive a server restart");
  await page.evaluate(() => (document.getElementById("turn-error").textContent = ""));
  await stopServer(server.current);
  await page.press("#answer", "Enter");
  await page.waitForFunction(() => document.getElementById("turn-error").textContent !== "");
  check("a stopped server is explained in a sentence", /cannot be reached/.test(await page.textContent("#turn-error")));
  check("the typed answer stays in the box", (await page.inputValue("#answer")) === "this answer must survive a server restart");
  await shot(page, "interview-server-down");
  server.current = await startServer(port);
  await page.reload();
  await visible(page, "#view-interview");
  check("the draft survives a reload", (await page.inputValue("#answer")) === "this answer must survive a server restart");
  const before = await page.textContent("#iv-progress");
  await page.press("#answer", "Enter");
  await page.waitForFunction((b) => document.getElementById("iv-progress").textContent !== b, before, { timeout: 10000 }).catch(() => {});
  check("the retry succeeds after the restart", (await page.textContent("#iv-progress")) !== before && (await page.inputValue("#answer")) === "");
}

async function answerToTheEnd(page) {
  for (let i = 0; await page.isVisible("#view-interview"); ++i) await answer(page, kAnswers[i % kAnswers.length]);
}

// A fresh scripted live session of 35 questions: the time from "submit" to
// the next question shown, for every turn.
async function latency(page) {
  check("the latency session starts", await startLive(page, "latency-35", 35));
  await page.evaluate(() => (globalThis.screenerTimings.length = 0));
  await answerToTheEnd(page);
  const ms = await page.evaluate(() => [...globalThis.screenerTimings]);
  const p50 = percentile(ms, 0.5);
  const p95 = percentile(ms, 0.95);
  check("the latency session asked 35 questions after the greeting", ms.length === 35, `${ms.length} timed turns`);
  check("submit-to-next-question p95 under 100 ms", p95 < 100, `p50 ${p50.toFixed(1)} ms, p95 ${p95.toFixed(1)} ms over ${ms.length}`);
  return { turns: ms.length, p50_ms: p50, p95_ms: p95 };
}

async function summaryAndExport(page, picked) {
  check("the live screening ends in its summary", await page.isVisible("#view-summary"));
  await shot(page, "summary-live");
  const chooser = await page.locator("#transcript tbody tr td:nth-child(3)").allTextContents();
  check("the transcript says who chose each question", chooser.includes("clinician") && chooser.includes("system"));
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#export")]);
  const file = join(opt.artifacts, "export.jsonl");
  await download.saveAs(file);
  const lines = readFileSync(file, "utf8").trim().split("\n").map((l) => JSON.parse(l));
  const rows = await page.locator("#transcript tbody tr").count();
  check("the export has two lines a turn", lines.length === 2 * rows, `${lines.length} lines, ${rows} turns`);
  check("the export records the clinician's choice", lines.some((l) => l.question_id === picked && l.chosen_by === "clinician"));
}

async function keyboardOnly(page) {
  await page.click("#back");
  await visible(page, "#view-home");
  await page.click("#signout");
  await visible(page, "#view-signin");
  await page.focus("#token");
  await page.keyboard.type(globalThis.token);
  await page.keyboard.press("Enter");
  check("keyboard: sign in", await visible(page, "#view-home"));
  await page.focus("#participant");
  await page.keyboard.type("keyboard-1");
  await page.keyboard.press("Enter");
  check("keyboard: start a screening with Enter", await visible(page, "#view-interview"));
  await page.keyboard.type("hello, I am well");
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => /turn 2/.test(document.getElementById("iv-progress").textContent));
  check("keyboard: answer with Enter", true);
  await page.keyboard.press("Tab");
  const focused = await page.evaluate(() => document.activeElement?.id ?? "");
  check("keyboard: Tab moves focus to a control", focused !== "" && focused !== "answer", focused);
  const outline = await page.evaluate(() => getComputedStyle(document.activeElement).outlineStyle);
  check("keyboard: focus is visible", outline !== "none", outline);
}

async function zoomAndTablet(browser, origin, token) {
  for (const [name, viewport] of [["tablet", { width: 768, height: 1024 }], ["zoom-200", { width: 640, height: 450 }]]) {
    const ctx = await browser.newContext({ viewport });
    const page = await ctx.newPage();
    await page.goto(origin + "/");
    await signIn(page, token);
    await visible(page, "#view-home");
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(`${name}: no horizontal scrolling`, overflow <= 0, `${overflow}px`);
    await shot(page, `home-${name}`);
    await ctx.close();
  }
}

async function main() {
  const port = await freePort();
  const origin = `http://127.0.0.1:${port}`;
  const token = createToken();
  globalThis.token = token;
  const server = { current: await startServer(port) };
  let browser;
  try {
    browser = await chromium.launch({
      executablePath: opt.chromium ?? "/usr/bin/chromium",
      args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--no-first-run", "--disable-sync", "--disable-domain-reliability"],
    });
  } catch (e) {
    check("chromium starts", false, String(e).split("\n")[0]);
    await stopServer(server.current);
    throw e;
  }
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true });
  const page = await ctx.newPage();
  const foreign = [];
  const cspErrors = [];
  page.on("request", (r) => {
    const u = r.url();
    if (!u.startsWith(origin) && !u.startsWith("data:") && !u.startsWith("blob:")) foreign.push(u);
  });
  page.on("console", (m) => /Content Security Policy|Refused to/.test(m.text()) && cspErrors.push(m.text()));
  const measures = {};
  try {
    measures.first_load_bytes = await firstLoad(page, origin);
    await shot(page, "signin");
    await axeCheck(page, "sign-in");
    await wrongToken(page);
    await signIn(page, token);
    check("the right token signs in", await visible(page, "#view-home"));
    check("the model card says the training data is synthetic", /synthetic conversations/.test(await page.textContent("#model-facts")));
    await shot(page, "home");
    await axeCheck(page, "home");
    await simulatedScreening(page);
    const picked = await liveScreening(page);
    await restartMidSession(page, server, port);
    await answerToTheEnd(page);
    await summaryAndExport(page, picked);
    measures.latency = await latency(page);
    await keyboardOnly(page);
    await zoomAndTablet(browser, origin, token);
    check("no request to any host but the server", foreign.length === 0, foreign.slice(0, 3).join(", "));
    check("no Content-Security-Policy violation", cspErrors.length === 0, cspErrors.slice(0, 2).join(" | "));
    check("the server log never holds the token", !server.current.log().includes(token));
  } catch (e) {
    check("the browser run completed", false, String(e).split("\n")[0]);
    await shot(page, "failure").catch(() => {});
  } finally {
    await browser.close();
    await stopServer(server.current).catch(() => {});
  }
  writeFileSync(join(opt.artifacts, "web-measures.json"), JSON.stringify(measures, null, 2) + "\n");
  console.log(`web measures: ${JSON.stringify(measures)}`);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

await main();
