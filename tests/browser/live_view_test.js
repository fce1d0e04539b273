#!/usr/bin/env node
// The live view in a real browser. Starts `xfeat track --source images:$XFEAT_SHARED/data/tum_fr2_desk
// --view 127.0.0.1:0 --loop --fps 4` (looping and paced so the page has time: the 20 TUM frames
// last 5 s a round), opens the page in Debian's chromium (headless, driven by puppeteer-core; no
// browser is ever downloaded) and checks what a person would look at:
//   - the canvas shows the frame: its grey pixels are not blank (spread of values);
//   - trails are drawn where the stream says tracks are: at the head of every track of the record
//     on the canvas the pixel is coloured (the frame is grey, so colour is the overlay), and away
//     from every track it is grey;
//   - the panel's FPS, frame and track counters update;
//   - the server's /stats agrees, and the tracker is still running at the end.
// Saves a screenshot (--screenshot PATH; README's docs/live_view.png is made this way). Fails, never
// skips, when chromium, node_modules or the shared data are missing.
//
//   node tests/browser/live_view_test.js --xfeat build/bin/xfeat [--screenshot build/live_view.png]
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");

function fail(message) {
  console.error(`live_view_test: FAIL: ${message}`);
  process.exit(1);
}

function argument(name, fallback) {
  const i = process.argv.indexOf(name);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}

const root = path.resolve(__dirname, "../..");
const xfeat = path.resolve(argument("--xfeat", path.join(root, "build/bin/xfeat")));
const screenshot = path.resolve(argument("--screenshot", path.join(root, "build/live_view.png")));
const chromium = argument("--chromium", process.env.CHROMIUM || "/usr/bin/chromium");
const shared = process.env.XFEAT_SHARED || path.join(root, "../shared");
const sequence = path.join(shared, "data/tum_fr2_desk");

if (!fs.existsSync(chromium)) fail(`no chromium at ${chromium} (scripts/install-deps.sh installs Debian's)`);
if (!fs.existsSync(xfeat)) fail(`no xfeat program at ${xfeat} (build first, or pass --xfeat)`);
if (!fs.existsSync(sequence)) fail(`shared data missing: ${sequence} (set XFEAT_SHARED)`);
let puppeteer;
try {
  puppeteer = require("puppeteer-core");
} catch (e) {
  fail("puppeteer-core is not installed: run `npm ci` in tests/browser (make test-browser does)");
}

const sleep = ms => new Promise(resolve => setTimeout(resolve, ms));

async function waitFor(what, predicate, timeoutMs) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const value = await predicate();
    if (value) return value;
    if (Date.now() > end) fail(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await sleep(200);
  }
}

// Starts the tracker and resolves with the view's URL once it prints it.
function startTracker() {
  const args = ["track", "--source", `images:${sequence}`, "--view", "127.0.0.1:0", "--loop", "--fps", "4",
                "--out", "/dev/null", "--quiet"];
  const child = spawn(xfeat, args, { stdio: ["ignore", "ignore", "pipe"] });
  let stderr = "";
  const url = new Promise((resolve, reject) => {
    child.stderr.on("data", chunk => {
      stderr += chunk;
      const m = /live view at (http:\/\/\S+)/.exec(stderr);
      if (m) resolve(m[1]);
    });
    child.on("exit", code => reject(new Error(`xfeat track exited (${code}) before serving:\n${stderr}`)));
  });
  return { child, url, stderr: () => stderr };
}

async function main() {
  const tracker = startTracker();
  let browser;
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "xfeat-chromium-"));
  try {
    let timer;
    const url = await Promise.race([tracker.url, new Promise(resolve => {
      timer = setTimeout(() => fail("xfeat did not start serving within 120 s"), 120000);
    })]);
    clearTimeout(timer);
    console.log(`live_view_test: ${url}`);
    browser = await puppeteer.launch({
      executablePath: chromium,
      headless: true,
      userDataDir: profile,
      args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--window-size=900,460"],
    });
    const page = await browser.newPage();
    await page.setViewport({ width: 900, height: 460 });
    const external = [];
    page.on("request", r => { if (!r.url().startsWith(url)) external.push(r.url()); });
    await page.goto(url, { waitUntil: "domcontentloaded" });

    const state = () => page.evaluate(() => {
      const v = window.xfeatView;
      return { records: v.records, stats: v.statsEvents, drawn: v.framesDrawn, frameReady: v.frameReady,
               fps: document.getElementById("fps").textContent, frame: document.getElementById("frame").textContent,
               tracks: document.getElementById("tracks").textContent };
    });
    const first = await waitFor("frames, tracks and stats on the page", async () => {
      const s = await state();
      return s.records >= 2 && s.stats >= 2 && s.frameReady && s.drawn > 0 ? s : null;
    }, 90000);
    // The counters move on.
    const later = await waitFor("the panel's counters to update", async () => {
      const s = await state();
      return s.records > first.records + 2 && s.frame !== first.frame ? s : null;
    }, 60000);
    if (!(parseFloat(later.fps) > 0)) fail(`FPS shows '${later.fps}'`);
    if (!(parseInt(later.tracks, 10) > 0)) fail(`tracks per frame shows '${later.tracks}'`);

    // Freeze the canvas and read it: the frame, and the trails where the record says.
    const check = await page.evaluate(() => {
      const v = window.xfeatView;
      v.paused = true;
      const canvas = document.getElementById("view");
      const pixels = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
      const at = (x, y) => { const i = 4 * (y * canvas.width + x); return [pixels[i], pixels[i + 1], pixels[i + 2]]; };
      const coloured = ([r, g, b]) => Math.max(r, g, b) - Math.min(r, g, b) > 60;
      const g = v.drawnGeometry;
      const inside = ([x, y]) => x >= 0 && y >= 0 && x < canvas.width && y < canvas.height;
      const toCanvas = (x, y) => [Math.round((x - g.x0) / g.sx), Math.round((y - g.y0) / g.sy)];
      const tracks = v.drawnRecord.tracks.map(t => ({ head: toCanvas(t[1], t[2]), prev: toCanvas(t[3], t[4]) }))
        .filter(t => inside(t.head));
      const heads = tracks.map(t => t.head);
      const onTrack = heads.filter(([x, y]) => coloured(at(x, y))).length;
      // Grey away from every track: a trail runs back from its head along the track's motion
      // (head -> prev), at most 12 points, so mark 6 px around that path.
      const near = new Uint8Array(canvas.width * canvas.height);
      const mark = (cx, cy) => {
        for (let dy = -6; dy <= 6; ++dy) for (let dx = -6; dx <= 6; ++dx) {
          const px = Math.round(cx) + dx, py = Math.round(cy) + dy;
          if (inside([px, py])) near[py * canvas.width + px] = 1;
        }
      };
      for (const { head: [x, y], prev: [px, py] } of tracks)
        for (let k = 0; k <= 12; k += 0.5) mark(x + k * (px - x), y + k * (py - y));
      let away = 0, awayGrey = 0, sum = 0, sum2 = 0, n = 0;
      for (let y = 0; y < canvas.height; y += 3)
        for (let x = 0; x < canvas.width; x += 3) {
          const p = at(x, y);
          sum += p[1]; sum2 += p[1] * p[1]; ++n;
          if (!near[y * canvas.width + x]) { ++away; if (!coloured(p)) ++awayGrey; }
        }
      const mean = sum / n;
      return { heads: heads.length, onTrack, away, awayGrey, mean, spread: Math.sqrt(sum2 / n - mean * mean),
               frame: v.drawnRecord.frame };
    });
    console.log(`live_view_test: frame ${check.frame}: ${check.onTrack}/${check.heads} track heads coloured, ` +
                `${check.awayGrey}/${check.away} pixels away from tracks grey, frame mean ${check.mean.toFixed(1)} ` +
                `spread ${check.spread.toFixed(1)}; FPS ${later.fps}, ${later.tracks} tracks`);
    fs.mkdirSync(path.dirname(screenshot), { recursive: true });
    await page.screenshot({ path: screenshot });
    console.log(`live_view_test: screenshot ${screenshot}`);
    if (check.spread < 10 || check.mean < 5 || check.mean > 250) fail("the canvas does not show the frame (blank)");
    if (check.heads < 50) fail(`only ${check.heads} tracks in the drawn record`);
    if (check.onTrack < 0.95 * check.heads) fail("trails are missing where the stream says tracks are");
    if (check.away > 0 && check.awayGrey < 0.9 * check.away) fail("colour where no track is: trails misplaced");
    if (external.length) fail(`the page requested other origins: ${external.join(", ")}`);


    const stats = await (await fetch(url + "stats")).json();
    if (!(stats.frames_tracked > 0 && stats.fps > 0 && stats.view_frames > 0))
      fail(`/stats: ${JSON.stringify(stats)}`);
    if (tracker.child.exitCode !== null) fail(`the tracker stopped:\n${tracker.stderr()}`);
    console.log("live_view_test: PASS");
  } finally {
    if (browser) await browser.close();
    tracker.child.kill("SIGTERM");
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

main().catch(e => fail(e.stack || String(e)));
