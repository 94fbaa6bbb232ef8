// The ground station's web map in a real browser (Debian's Chromium,
// headless, driven by puppeteer-core): uavtrack_server on an ephemeral
// loopback port, a session, uavtrack_ground_station --http 127.0.0.1:0
// --csv, and a replay of the fixture log. One page follows the replay live,
// a second opens after it (from the snapshot); both must show the station's
// CSV rows of the last frame (ids, positions and speeds to the two decimals
// shown, ages to one), one track shape per confirmed track and the sensor,
// and the session's counters; the map zooms by button and wheel and fits
// again, and shows a STALE mark once frames stop. A second case: a station
// with --http_token answers 401 without the token, and a network address
// without one is refused at the start. Screenshots at 1280x800 and 390x844
// (and the STALE mark at 1280x800) go to OUT_DIR.
//   . tests/fixtures/npm_env.sh && node web_map_browser_test.cjs SERVER SESSION REPLAY STATION SOURCE_DIR OUT_DIR
'use strict';

const { test, after } = require('node:test');
const assert = require('node:assert/strict');
const { spawn, spawnSync } = require('node:child_process');
const fs = require('node:fs');
const http = require('node:http');
const os = require('node:os');
const path = require('node:path');
const puppeteer = require('puppeteer-core');

const [SERVER, SESSION, REPLAY, STATION, SOURCE_DIR, OUT_DIR] = process.argv.slice(2);
const LOG = path.join(SOURCE_DIR, 'tests/fixtures/ros/source_log');
const WORK = fs.mkdtempSync(path.join(os.tmpdir(), 'uavtrack_web_map_'));
const TOKEN = 'test-token-0123456789';
// A failure guard, not a synchronisation: every wait below ends on a
// condition, and this only bounds how long a broken run takes to fail.
const LIMIT_MS = 20000;

const children = [];
let browser = null;
after(async () => {
  if (browser !== null) await browser.close();
  for (const child of children) if (child.exitCode === null) child.kill('SIGKILL');
  fs.rmSync(WORK, { recursive: true, force: true });
});

// A child process whose stdout is read line by line.
function start(program, args) {
  const child = spawn(program, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  children.push(child);
  child.lines = [];
  child.waiters = [];
  child.stderrText = '';
  let partial = '';
  child.stdout.on('data', (chunk) => {
    partial += chunk.toString();
    let newline;
    while ((newline = partial.indexOf('\n')) >= 0) {
      child.lines.push(partial.slice(0, newline));
      partial = partial.slice(newline + 1);
    }
    for (const wake of child.waiters.splice(0)) wake();
  });
  child.stderr.on('data', (chunk) => { child.stderrText += chunk.toString(); });
  child.exited = new Promise((resolve) => child.on('exit', (code) => {
    for (const wake of child.waiters.splice(0)) wake();
    resolve(code);
  }));
  return child;
}

// The first stdout line matching `pattern` (its match).
async function lineOf(child, pattern) {
  const deadline = Date.now() + LIMIT_MS;
  for (;;) {
    for (const line of child.lines) {
      const m = line.match(pattern);
      if (m) return m;
    }
    if (child.exitCode !== null || Date.now() > deadline) {
      throw new Error(`no line ${pattern} from ${child.spawnfile}; stdout: ${child.lines.join('\n')}; stderr: ${child.stderrText}`);
    }
    await new Promise((resolve) => {
      child.waiters.push(resolve);
      setTimeout(resolve, 1000);
    });
  }
}

function run(program, args) {
  const result = spawnSync(program, args, { encoding: 'utf8', timeout: LIMIT_MS * 3 });
  assert.equal(result.status, 0, `${program} ${args.join(' ')}: ${result.stdout}${result.stderr}`);
  return result;
}

function get(url, headers = {}) {
  return new Promise((resolve, reject) => {
    http.get(url, { headers }, (res) => {
      let body = '';
      res.on('data', (c) => { body += c; });
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body }));
    }).on('error', reject);
  });
}

// The tools' track CSV (t_ns,track_id,x,y,z,vx,vy,vz,status), every row.
function readTrackCsv(file) {
  const [header, ...lines] = fs.readFileSync(file, 'utf8').trim().split('\n');
  assert.equal(header, 't_ns,track_id,x,y,z,vx,vy,vz,status');
  return lines.map((line) => {
    const f = line.split(',');
    return { tNs: BigInt(f[0]), id: Number(f[1]), p: f.slice(2, 5).map(Number), v: f.slice(5, 8).map(Number), status: f[8] };
  });
}

async function openBrowser() {
  const userDataDir = fs.mkdtempSync(path.join(WORK, 'chromium-'));
  return puppeteer.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    userDataDir,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
}

async function newPage(width, height, mobile) {
  const page = await browser.newPage();
  page.problems = [];
  page.on('pageerror', (e) => page.problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') page.problems.push(`console: ${m.text()}`); });
  await page.setViewport({ width, height, deviceScaleFactor: 1, isMobile: mobile, hasTouch: mobile });
  return page;
}

// What the page shows of one session: its frame time, its table, its map.
function shown(page, session) {
  return page.evaluate((id) => {
    const box = [...document.querySelectorAll('#sessions .session')].find((b) => b.dataset.session === id);
    const rows = [...box.querySelectorAll('table.tracks tbody tr')].map((tr) => {
      const cell = (c) => tr.querySelector(`td.${c}`).textContent;
      return { id: Number(tr.dataset.track), status: cell('status'), x: cell('x'), y: cell('y'), z: cell('z'), speed: cell('speed'), age: cell('age') };
    });
    const onMap = (selector) => [...document.querySelectorAll(`#map ${selector}`)].filter((g) => g.dataset.session === id);
    return {
      tNs: box.querySelector('.t-ns').textContent,
      rows,
      sensors: onMap('g.sensor').length,
      confirmedShapes: onMap('g.track.confirmed').map((g) => Number(g.dataset.track)).sort((a, b) => a - b),
      trails: onMap('polyline.trail').length,
      // A trail is a line: filled, its polygon would cover the map.
      filledTrails: onMap('polyline.trail').filter((t) => getComputedStyle(t).fill !== 'none').length,
      stats: Object.fromEntries([...box.querySelectorAll('.stats div')].map((d) => [d.querySelector('dt').textContent, d.querySelector('dd').textContent])),
      stale: box.querySelector('.badge.stale') !== null,
      mapStale: document.querySelector('#map-status .mark.stale') !== null,
    };
  }, session);
}

async function waitFor(page, fn, arg) {
  try {
    await page.waitForFunction(fn, { timeout: LIMIT_MS, polling: 100 }, arg);
  } catch (e) {
    throw new Error(`${e.message} waiting for ${fn}; the page said: ${page.problems.join('; ')}`);
  }
}

const showsFrame = (tNs) => [...document.querySelectorAll('#sessions .t-ns')].some((e) => e.textContent === tNs);

let server, address, ticket, sessionId;

test('the map shows what the station took, live and from the snapshot', async () => {
  server = start(SERVER, ['--address=127.0.0.1:0', '--shutdown_grace=1s']);
  address = `127.0.0.1:${(await lineOf(server, /^listening on port (\d+)/))[1]}`;
  ticket = path.join(WORK, 'ticket');
  run(SESSION, ['--server', address, '--create', ticket]);
  const csv = path.join(WORK, 'station.csv');
  const station = start(STATION, [`--server=${address}`, `--ticket=${ticket}`, '--table=off', `--csv=${csv}`,
    '--http=127.0.0.1:0']);
  const url = (await lineOf(station, /^web map at (http:\/\/127\.0\.0\.1:\d+\/)$/))[1];
  sessionId = (await lineOf(station, /^subscribed to session (\S+)$/))[1];

  browser = await openBrowser();
  const live = await newPage(1280, 800, false);
  await live.goto(url);
  await waitFor(live, () => document.getElementById('connection').dataset.state === 'live');

  run(REPLAY, ['--server', address, '--ticket', ticket, '--log', LOG, '--speed', '0', '--keep_session']);
  const scans = fs.readFileSync(path.join(LOG, 'scans.csv'), 'utf8').trim().split('\n').slice(1);
  const lastTns = scans[scans.length - 1].split(',')[1];
  await waitFor(live, showsFrame, lastTns);
  // The counters come about once a second (GetStats): wait for the last.
  await waitFor(live, (n) => [...document.querySelectorAll('.stats div')].some(
    (d) => d.querySelector('dt').textContent === 'frames' && d.querySelector('dd').textContent === n), String(scans.length));
  const fromEvents = await shown(live, sessionId);

  const late = await newPage(390, 844, true);
  await late.goto(url);
  await waitFor(late, showsFrame, lastTns);
  const fromSnapshot = await shown(late, sessionId);
  fs.mkdirSync(OUT_DIR, { recursive: true });
  await late.screenshot({ path: path.join(OUT_DIR, 'web_map_390x844.png') });
  // A page in a background tab draws nothing (requestAnimationFrame waits).
  await live.bringToFront();
  await live.screenshot({ path: path.join(OUT_DIR, 'web_map_1280x800.png') });

  // Fit, zoom with the button and the wheel, then fit again (no frame
  // comes any more: the same view).
  await live.click('#fit');
  const fitted = await live.$eval('#map', (m) => Number(m.dataset.scale));
  await live.click('#zoom-in');
  await waitFor(live, (s) => Math.abs(Number(document.getElementById('map').dataset.scale) / s - 1.5) < 1e-9, fitted);
  assert.equal(await live.$eval('#fit', (b) => b.getAttribute('aria-pressed')), 'false', 'zooming leaves follow mode');
  const box = await (await live.$('#map')).boundingBox();
  await live.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await live.mouse.wheel({ deltaY: -200 });
  await waitFor(live, (s) => Number(document.getElementById('map').dataset.scale) > 1.5 * s * 1.01, fitted);
  await live.click('#fit');
  await waitFor(live, (s) => Math.abs(Number(document.getElementById('map').dataset.scale) / s - 1) < 1e-9, fitted);

  // No frame comes after the replay: the page marks the session STALE.
  await waitFor(live, () => document.querySelector('#sessions .badge.stale') !== null);
  const stale = await shown(live, sessionId);
  assert.ok(stale.mapStale, 'the map shows the STALE mark too');
  await live.screenshot({ path: path.join(OUT_DIR, 'web_map_stale_1280x800.png') });

  // What the pages said while the station ran (once it stops, their
  // reconnection attempts are refused, as they should be).
  const problems = [...live.problems, ...late.problems];
  station.kill('SIGTERM');
  assert.equal(await station.exited, 0, station.stderrText);
  const rows = readTrackCsv(csv);
  const last = BigInt(lastTns);
  const firstSeen = new Map();
  for (const r of rows) if (!firstSeen.has(r.id)) firstSeen.set(r.id, r.tNs);
  const expected = rows.filter((r) => r.tNs === last && r.status === 'confirmed').map((r) => ({
    id: r.id, status: 'confirmed', x: r.p[0].toFixed(2), y: r.p[1].toFixed(2), z: r.p[2].toFixed(2),
    speed: Math.hypot(...r.v).toFixed(2), age: (Number(last - firstSeen.get(r.id)) / 1e9).toFixed(1),
  })).sort((a, b) => a.id - b.id);
  assert.ok(expected.length > 0, 'the fixture log has confirmed tracks at its last frame');

  for (const [name, page] of [['live page', fromEvents], ['late page', fromSnapshot]]) {
    assert.equal(page.tNs, lastTns, name);
    assert.deepEqual(page.rows.filter((r) => r.status === 'confirmed'), expected, `${name}: confirmed tracks`);
    assert.equal(page.sensors, 1, `${name}: one sensor mark`);
    assert.deepEqual(page.confirmedShapes, expected.map((r) => r.id), `${name}: one shape per confirmed track`);
    assert.ok(page.trails >= expected.length, `${name}: trails drawn`);
    assert.equal(page.filledTrails, 0, `${name}: trails are lines, not filled shapes`);
  }
  assert.deepEqual(fromSnapshot.rows, fromEvents.rows, 'the snapshot shows what the events built');
  assert.equal(fromEvents.stats.frames, String(scans.length));
  assert.equal(fromEvents.stats.scans, String(scans.length));
  assert.deepEqual(problems, []);
  await live.close();
  await late.close();
});

test('a token guards every request, and a network address needs one', async () => {
  const station = start(STATION, [`--server=${address}`, `--ticket=${ticket}`, '--table=off', '--http=127.0.0.1:0',
    `--http_token=${TOKEN}`]);
  const url = (await lineOf(station, /^web map at (http:\/\/127\.0\.0\.1:\d+\/)$/))[1];
  for (const p of ['', 'map.js', 'api/snapshot', 'api/events']) {
    const refused = await get(url + p);
    assert.equal(refused.status, 401, `/${p} without the token`);
  }
  assert.equal((await get(`${url}?token=${TOKEN}x`)).status, 401, 'a wrong token');
  assert.equal((await get(`${url}api/snapshot`, { Authorization: `Bearer ${TOKEN}` })).status, 200);

  // In the browser: the token in the address once, then its cookie for the
  // script and the event stream; the address bar loses it.
  const page = await newPage(800, 600, false);
  await page.goto(`${url}?token=${TOKEN}`);
  await waitFor(page, () => document.querySelector('#sessions .t-ns') !== null &&
    document.querySelector('#sessions .t-ns').textContent !== 'none yet');
  assert.equal(await page.evaluate(() => location.search), '');
  assert.deepEqual(page.problems, []);
  await page.close();
  station.kill('SIGTERM');
  assert.equal(await station.exited, 0, station.stderrText);

  const open = spawnSync(STATION, [`--server=${address}`, `--ticket=${ticket}`, '--http=0.0.0.0:0'], { encoding: 'utf8', timeout: LIMIT_MS });
  assert.equal(open.status, 1);
  assert.match(open.stderr, /--http_token/);

  run(SESSION, ['--server', address, '--close', ticket]);
  server.kill('SIGTERM');
  assert.equal(await server.exited, 0, server.stderrText);
});
