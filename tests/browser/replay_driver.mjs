// Drives headless Chromium over the DevTools protocol through a replay page: opens it from disk at
// the first instant, seeks to each further instant with #t=, reads back #cdpr-state (data-t,
// data-pose), records every console error, exception and log error, and saves a screenshot per
// instant. The protocol runs over a pipe (--remote-debugging-pipe: NUL-separated JSON on fds 3
// and 4), so it needs no npm package, no WebSocket and no port: Debian's nodejs 18 will do.
//
//   node replay_driver.mjs CHROMIUM PAGE.html OUT.json SHOT_PREFIX T1 [T2 …]
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const [chromiumPath, pagePath, outPath, shotPrefix, ...instants] = process.argv.slice(2);
if (!instants.length) {
  console.error('usage: replay_driver.mjs CHROMIUM PAGE.html OUT.json SHOT_PREFIX T1 [T2 ...]');
  process.exit(2);
}
const profile = mkdtempSync(join(tmpdir(), 'cdpr-replay-'));
const browser = spawn(chromiumPath, [
  '--headless', '--no-sandbox', '--remote-debugging-pipe', `--user-data-dir=${profile}`,
  '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--window-size=1280,860',
  '--no-first-run', '--no-default-browser-check', '--disable-extensions', '--mute-audio',
  // Offline: every host name fails to resolve, so any network use would show as an error.
  '--host-resolver-rules=MAP * ~NOTFOUND', 'about:blank'],
  { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let chromiumLog = '';
browser.stderr.on('data', (chunk) => { chromiumLog = (chromiumLog + chunk).slice(-4000); });
browser.on('exit', (code) => fail('chromium exited early (' + code + '): ' + chromiumLog));
const killTimer = setTimeout(() => fail('timed out'), 150000);

// Ends Chromium and waits until it has exited: SIGTERM, up to 20 s (a loaded 2-core machine can
// be slow to shut it down), then SIGKILL and wait for the exit itself. Only then may its profile
// folder go: removing it while Chromium still writes there races (ENOTEMPTY on Default/).
async function stopBrowser() {
  if (browser.exitCode !== null || browser.signalCode !== null) return;
  const exited = new Promise((ok) => browser.once('exit', ok));
  browser.kill('SIGTERM');
  let timer;
  const late = new Promise((ok) => { timer = setTimeout(() => ok('late'), 20000); });
  const outcome = await Promise.race([exited, late]);
  clearTimeout(timer);  // else it alone keeps node running for 20 s
  if (outcome === 'late') {
    browser.kill('SIGKILL');
    await exited;
  }
}

// Removes the profile, retrying: Chromium's helper processes (GPU, renderer, crashpad) can outlive
// the browser process for a moment and still write there. A folder that will not go is a warning
// (a leftover temporary folder), not a failure of the page under test.
async function removeProfile() {
  for (let attempt = 1; ; ++attempt) {
    try {
      rmSync(profile, { recursive: true, force: true, maxRetries: 10, retryDelay: 100 });
      return;
    } catch (error) {
      if (attempt >= 10) {
        console.error('replay_driver: warning: could not remove ' + profile + ': ' + error.message);
        return;
      }
      await new Promise((ok) => setTimeout(ok, 500));
    }
  }
}

let failing = false;
// Never resolves: the process exits once Chromium is stopped and its profile removed, so a caller
// that awaits it (`await fail(...)`) goes no further.
async function fail(message) {
  if (failing) return new Promise(() => {});
  failing = true;
  console.error('replay_driver: ' + message);
  browser.removeAllListeners('exit');
  await stopBrowser();
  await removeProfile();
  process.exit(1);
}

let nextId = 1;
let session = undefined;  // the page's session, once attached
const pending = new Map();
const problems = [];  // console errors, exceptions, log errors
const waiters = [];
function onMessage(msg) {
  if (msg.id && pending.has(msg.id)) {
    const { ok, ko } = pending.get(msg.id);
    pending.delete(msg.id);
    if (msg.error) ko(new Error(JSON.stringify(msg.error))); else ok(msg.result);
    return;
  }
  if (msg.method === 'Runtime.consoleAPICalled' && (msg.params.type === 'error' || msg.params.type === 'assert'))
    problems.push('console.' + msg.params.type + ': ' + msg.params.args.map((a) => a.value ?? a.description).join(' '));
  if (msg.method === 'Runtime.exceptionThrown')
    problems.push('exception: ' + (msg.params.exceptionDetails.exception?.description ?? msg.params.exceptionDetails.text));
  if (msg.method === 'Log.entryAdded' && msg.params.entry.level === 'error')
    problems.push('log: ' + msg.params.entry.text + ' ' + (msg.params.entry.url ?? ''));
  for (const w of waiters.splice(0)) w(msg);
}
let received = '';
browser.stdio[4].on('data', (chunk) => {
  received += chunk.toString('utf8');
  let end;
  while ((end = received.indexOf('\0')) >= 0) {
    const text = received.slice(0, end);
    received = received.slice(end + 1);
    onMessage(JSON.parse(text));
  }
});
function send(method, params = {}, toBrowser = false) {
  const id = nextId++;
  const msg = { id, method, params };
  if (!toBrowser) msg.sessionId = session;
  browser.stdio[3].write(JSON.stringify(msg) + '\0');
  return new Promise((ok, ko) => pending.set(id, { ok, ko }));
}
const { targetInfos } = await send('Target.getTargets', {}, true);
const pageTarget = targetInfos.find((t) => t.type === 'page');
if (!pageTarget) await fail('no page target');
session = (await send('Target.attachToTarget', { targetId: pageTarget.targetId, flatten: true }, true)).sessionId;
async function evaluate(expression) {
  const r = await send('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true });
  if (r.exceptionDetails) throw new Error('evaluate: ' + r.exceptionDetails.text);
  return r.result.value;
}
const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));
//! Waits until #cdpr-state shows the instant asked (the page clamps it into the run).
async function waitForState(asked) {
  for (let i = 0; i < 200; ++i) {
    const s = await evaluate(`(() => { const e = document.getElementById('cdpr-state');
      return e ? { t: e.getAttribute('data-t'), pose: e.getAttribute('data-pose') } : null; })()`);
    if (s && s.t !== '' && s.pose !== '') {
      const shown = Number(s.t);
      if (Math.abs(shown - asked) < 1e-9 || i > 20) return { asked, t: shown, pose: JSON.parse(s.pose) };
    }
    await sleep(25);
  }
  return fail('#cdpr-state never showed t = ' + asked);
}
// Two animation frames: the WebGL view has drawn what the state says.
const framesDrawn = `new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(() => ok(true))))`;

await send('Runtime.enable');
await send('Log.enable');
await send('Page.enable');
const url = pathToFileURL(resolve(pagePath)).href;
const loaded = new Promise((ok) => waiters.push(function wait(msg) {
  if (msg.method === 'Page.loadEventFired') ok(); else waiters.push(wait);
}));
await send('Page.navigate', { url: url + '#t=' + instants[0] });
await loaded;
const states = [];
for (let i = 0; i < instants.length; ++i) {
  if (i > 0) await evaluate(`location.hash = '#t=${instants[i]}'; true`);
  states.push(await waitForState(Number(instants[i])));
  await evaluate(framesDrawn);
  const shot = await send('Page.captureScreenshot', { format: 'png' });
  const file = `${shotPrefix}${i}.png`;
  writeFileSync(file, Buffer.from(shot.data, 'base64'));
  states[i].screenshot = file;
}
const page = await evaluate(`({ title: document.getElementById('title').textContent,
  documentTitle: document.title, images: document.querySelectorAll('img').length,
  runs: Array.from(document.querySelectorAll('#runs label')).map((l) => l.textContent),
  webgl: document.querySelector('#view canvas') !== null })`);
await sleep(200);  // late errors (a failing frame) still count
writeFileSync(outPath, JSON.stringify({ states, problems, page }, null, 1));
clearTimeout(killTimer);
browser.removeAllListeners('exit');
await stopBrowser();
await removeProfile();
