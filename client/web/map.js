// The ground station's web map: reads the station's Server-Sent Events
// (/api/events: a snapshot, then frames, counters, heartbeats; the format is
// docs/formats.md#web-map-snapshot-and-events) and draws every session's
// sensors and tracks top-down in G (x right, y up, metres) as SVG, with a
// table of the tracks and the session's counters beside or below the map.
'use strict';

(function () {
  const SVG_NS = 'http://www.w3.org/2000/svg';
  const STALE_AFTER_S = 2;   // a session with no frame for longer is marked STALE
  const YOUNG_S = 2;         // tracks seen for less than this are drawn faint
  const SIGMAS = 3;          // the covariance ellipse: 3 sigma, 98.9 % of a 2-D Gaussian
  const VELOCITY_S = 1;      // the arrow shows where the track is in this many seconds
  const TRAIL_BANDS = 5;     // the trail is drawn in bands of age, older fainter

  const svg = document.getElementById('map');
  const sessionsBox = document.getElementById('sessions');
  const mapStatus = document.getElementById('map-status');
  const connection = document.getElementById('connection');
  const notice = document.getElementById('notice');
  const fitButton = document.getElementById('fit');

  const model = { trailS: 30, sessions: new Map(), connected: false };
  // The map's view: the G point at the centre and pixels per metre; `auto`
  // keeps everything in view until the user pans or zooms.
  const view = { cx: 0, cy: 0, scale: 10, auto: true };

  // The legend starts open where there is room for it.
  if (window.matchMedia('(max-width: 760px)').matches) document.getElementById('legend').open = false;

  // A token given as ?token= has been turned into a cookie by the station:
  // take it off the address bar and the history.
  if (new URLSearchParams(location.search).has('token')) history.replaceState(null, '', location.pathname);

  // --- the model -------------------------------------------------------------

  function newSession(id) {
    return {
      id, epoch: null, tNs: null, tRel: 0, ended: false, since: null, sinceAt: 0, sensors: [], tracks: [],
      trails: new Map(), stats: null, stationDropped: 0,
    };
  }

  function sessionOf(id) {
    if (!model.sessions.has(id)) model.sessions.set(id, newSession(id));
    return model.sessions.get(id);
  }

  // Seconds of scan time since the session's first known frame: int64
  // nanoseconds come as strings and are subtracted exactly, as BigInt.
  function relativeSeconds(session, tNs) {
    const t = BigInt(tNs);
    if (session.epoch === null) session.epoch = t;
    return Number(t - session.epoch) / 1e9;
  }

  function takeSnapshot(snapshot) {
    model.trailS = snapshot.trail_s;
    document.getElementById('trail-seconds').textContent = String(snapshot.trail_s);
    model.sessions = new Map();
    const now = performance.now();
    for (const s of snapshot.sessions) {
      const session = sessionOf(s.session);
      session.ended = s.ended;
      session.stats = s.stats;
      session.since = s.since_frame_s;
      session.sinceAt = now;
      if (s.t_ns !== null) {
        session.tNs = s.t_ns;
        session.tRel = relativeSeconds(session, s.t_ns);
      }
      session.sensors = s.sensors;
      session.tracks = s.tracks;
      session.stationDropped = s.station_dropped;
      for (const trail of s.trails) {
        session.trails.set(trail.id, trail.points.map(([ago, x, y]) => [session.tRel - ago, x, y]));
      }
    }
  }

  function takeFrame(frame) {
    const session = sessionOf(frame.session);
    if (session.tNs !== null && BigInt(frame.t_ns) <= BigInt(session.tNs)) return;  // seen in the snapshot
    session.tNs = frame.t_ns;
    session.tRel = relativeSeconds(session, frame.t_ns);
    session.sensors = frame.sensors;
    session.tracks = frame.tracks;
    session.stationDropped = frame.station_dropped;
    session.since = 0;
    session.sinceAt = performance.now();
    const live = new Set();
    for (const t of frame.tracks) {
      live.add(t.id);
      if (!session.trails.has(t.id)) session.trails.set(t.id, []);
      session.trails.get(t.id).push([session.tRel, t.position[0], t.position[1]]);
    }
    const oldest = session.tRel - model.trailS;
    for (const [id, points] of session.trails) {
      let cut = 0;
      while (cut < points.length && points[cut][0] < oldest) cut++;
      if (cut > 0) points.splice(0, cut);
      if (points.length === 0 && !live.has(id)) session.trails.delete(id);
    }
  }

  function takeHeartbeat(beat) {
    const now = performance.now();
    for (const s of beat.sessions) {
      const session = sessionOf(s.session);
      session.since = s.since_frame_s;
      session.sinceAt = now;
      session.ended = s.ended;
    }
  }

  // Wall-clock seconds since the session's latest frame, now: the latest
  // heartbeat's figure plus the time since it came (and so still growing
  // when the station is gone).
  function sinceFrame(session) {
    if (session.since === null) return null;
    return session.since + (performance.now() - session.sinceAt) / 1000;
  }

  function isStale(session) {
    const since = sinceFrame(session);
    return !session.ended && since !== null && since > STALE_AFTER_S;
  }

  // --- the events --------------------------------------------------------------

  let source = null;
  let retryTimer = null;

  function setConnection(state, text) {
    connection.dataset.state = state;
    connection.textContent = text;
  }

  function say(text) {
    notice.textContent = text;
    notice.hidden = text === '';
  }

  function on(kind, handler) {
    source.addEventListener(kind, (e) => {
      handler(JSON.parse(e.data));
      scheduleRender();
    });
  }

  // EventSource reconnects by itself after a dropped connection (the station
  // asks for 2 s); a refused one (401, 503) closes it, and it is opened anew.
  function connect() {
    clearTimeout(retryTimer);
    source = new EventSource('/api/events');
    source.onopen = () => {
      model.connected = true;
      setConnection('live', 'live');
    };
    source.onerror = () => {
      model.connected = false;
      if (source.readyState === EventSource.CLOSED) {
        setConnection('refused', 'no connection: retrying');
        retryTimer = setTimeout(connect, 3000);
      } else {
        setConnection('reconnecting', 'reconnecting');
      }
      scheduleRender();
    };
    on('snapshot', takeSnapshot);
    on('frame', takeFrame);
    on('stats', (m) => { sessionOf(m.session).stats = m.stats; });
    on('ended', (m) => { sessionOf(m.session).ended = true; });
    on('heartbeat', takeHeartbeat);
    on('dropped', (m) => {
      say(`This page fell behind and missed ${m.events} updates; it was sent the whole map again.`);
    });
  }

  // --- the view ------------------------------------------------------------------

  function size() {
    const box = svg.getBoundingClientRect();
    return { w: Math.max(box.width, 1), h: Math.max(box.height, 1) };
  }

  function toScreen(x, y, w, h) {
    return [w / 2 + (x - view.cx) * view.scale, h / 2 - (y - view.cy) * view.scale];
  }

  function toWorld(px, py) {
    const { w, h } = size();
    return [view.cx + (px - w / 2) / view.scale, view.cy - (py - h / 2) / view.scale];
  }

  // Everything worth seeing: sensors, tracks, trails.
  function extent() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const add = (x, y) => { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); };
    for (const s of model.sessions.values()) {
      for (const sensor of s.sensors) add(sensor.position[0], sensor.position[1]);
      for (const t of s.tracks) add(t.position[0], t.position[1]);
      for (const points of s.trails.values()) for (const p of points) add(p[1], p[2]);
    }
    return x0 === Infinity ? null : { x0, y0, x1, y1 };
  }

  function fit() {
    const e = extent();
    if (e === null) return;
    const { w, h } = size();
    const margin = 48;
    const spanX = Math.max(e.x1 - e.x0, 10), spanY = Math.max(e.y1 - e.y0, 10);
    view.scale = Math.min((w - 2 * margin) / spanX, (h - 2 * margin) / spanY);
    view.scale = Math.max(view.scale, 0.01);
    view.cx = (e.x0 + e.x1) / 2;
    view.cy = (e.y0 + e.y1) / 2;
  }

  // In follow mode, fit again only when something left the view or the
  // content shrank to a corner of it, so the map does not jitter every frame.
  function follow() {
    const e = extent();
    if (e === null) return;
    const { w, h } = size();
    const [ax, ay] = toScreen(e.x0, e.y1, w, h);
    const [bx, by] = toScreen(e.x1, e.y0, w, h);
    const inside = ax >= 24 && ay >= 24 && bx <= w - 24 && by <= h - 24;
    const small = (bx - ax) < w * 0.3 && (by - ay) < h * 0.3;
    if (!inside || small) fit();
  }

  function setAuto(auto) {
    view.auto = auto;
    fitButton.setAttribute('aria-pressed', auto ? 'true' : 'false');
  }

  function zoomAt(px, py, factor) {
    const [wx, wy] = toWorld(px, py);
    const { w, h } = size();
    view.scale = Math.min(Math.max(view.scale * factor, 0.01), 5000);
    view.cx = wx - (px - w / 2) / view.scale;
    view.cy = wy + (py - h / 2) / view.scale;
    setAuto(false);
    scheduleRender();
  }

  function local(e) {
    const box = svg.getBoundingClientRect();
    return [e.clientX - box.left, e.clientY - box.top];
  }

  // Drag pans; two fingers pinch-zoom about their midpoint and pan with it.
  const pointers = new Map();
  function pinch() {
    const [a, b] = [...pointers.values()];
    return { d: Math.hypot(a[0] - b[0], a[1] - b[1]), mx: (a[0] + b[0]) / 2, my: (a[1] + b[1]) / 2 };
  }
  svg.addEventListener('pointerdown', (e) => {
    svg.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, local(e));
    svg.classList.add('dragging');
  });
  svg.addEventListener('pointermove', (e) => {
    if (!pointers.has(e.pointerId)) return;
    const before = pointers.size === 2 ? pinch() : null;
    const [ox, oy] = pointers.get(e.pointerId);
    const [nx, ny] = local(e);
    pointers.set(e.pointerId, [nx, ny]);
    if (before !== null) {
      const after = pinch();
      view.cx -= (after.mx - before.mx) / view.scale;
      view.cy += (after.my - before.my) / view.scale;
      if (before.d > 0) zoomAt(after.mx, after.my, after.d / before.d);
    } else if (pointers.size === 1) {
      view.cx -= (nx - ox) / view.scale;
      view.cy += (ny - oy) / view.scale;
      setAuto(false);
      scheduleRender();
    }
  });
  const release = (e) => {
    pointers.delete(e.pointerId);
    if (pointers.size === 0) svg.classList.remove('dragging');
  };
  svg.addEventListener('pointerup', release);
  svg.addEventListener('pointercancel', release);
  svg.addEventListener('wheel', (e) => {
    e.preventDefault();
    const [px, py] = local(e);
    zoomAt(px, py, Math.exp(-e.deltaY * 0.0015));
  }, { passive: false });
  const zoomCentre = (factor) => {
    const { w, h } = size();
    zoomAt(w / 2, h / 2, factor);
  };
  document.getElementById('zoom-in').addEventListener('click', () => zoomCentre(1.5));
  document.getElementById('zoom-out').addEventListener('click', () => zoomCentre(1 / 1.5));
  fitButton.addEventListener('click', () => { setAuto(true); fit(); scheduleRender(); });
  window.addEventListener('resize', () => { if (view.auto) fit(); scheduleRender(); });

  // --- drawing the map -----------------------------------------------------------------

  function el(name, attrs, parent, text) {
    const node = document.createElementNS(SVG_NS, name);
    for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
    if (text !== undefined) node.textContent = text;
    if (parent) parent.appendChild(node);
    return node;
  }

  // Grid lines every 1, 2 or 5 x 10^k m, about 90 px apart, with their
  // values along the top and left edges (the legend sits bottom left).
  function drawGrid(g, w, h) {
    const raw = 90 / view.scale;
    const power = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
    const [wx0, wy1] = toWorld(0, 0);
    const [wx1, wy0] = toWorld(w, h);
    const digits = Math.max(0, -Math.floor(Math.log10(step)));
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
      const [sx] = toScreen(x, 0, w, h);
      el('line', { x1: sx, y1: 0, x2: sx, y2: h, class: Math.abs(x) < step / 2 ? 'axis' : '' }, g);
      el('text', { x: sx + 3, y: 13 }, g, x.toFixed(digits));
    }
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) {
      const [, sy] = toScreen(0, y, w, h);
      el('line', { x1: 0, y1: sy, x2: w, y2: sy, class: Math.abs(y) < step / 2 ? 'axis' : '' }, g);
      el('text', { x: 3, y: sy - 3 }, g, y.toFixed(digits));
    }
  }

  // The trail in bands of age, the newest darkest, so that its direction
  // shows; a gone track's trail is dashed grey.
  function drawTrail(g, session, id, points, status, w, h) {
    if (points.length < 2) return;
    const ink = status === null ? 'dormant-ink' : `${status}-ink`;
    let band = -1, run = [];
    const flush = () => {
      if (run.length < 2) return;
      const opacity = (0.85 - 0.65 * (band / (TRAIL_BANDS - 1))) * (status === null ? 0.5 : 1);
      el('polyline', {
        points: run.map(([sx, sy]) => `${sx.toFixed(1)},${sy.toFixed(1)}`).join(' '),
        class: `trail ${ink}${status === null ? ' gone' : ''}`, 'stroke-opacity': opacity.toFixed(2),
        'data-track': id, 'data-session': session.id,
      }, g);
    };
    for (const [t, x, y] of points) {
      const age = session.tRel - t;
      const b = Math.min(TRAIL_BANDS - 1, Math.max(0, Math.floor(age / model.trailS * TRAIL_BANDS)));
      const p = toScreen(x, y, w, h);
      if (b !== band) {
        if (run.length > 0) {
          const last = run[run.length - 1];
          flush();
          run = [last];
        }
        band = b;
      }
      run.push(p);
    }
    flush();
  }

  // The 3-sigma ellipse of the xy covariance [a b; b c]: eigenvalues and the
  // major axis' angle in closed form.
  function drawEllipse(g, t, ink, w, h) {
    if (t.cov_xy === null) return;
    const [a, b, c] = t.cov_xy;
    const mean = (a + c) / 2, r = Math.hypot((a - c) / 2, b);
    const l1 = Math.max(mean + r, 0), l2 = Math.max(mean - r, 0);
    const angle = 0.5 * Math.atan2(2 * b, a - c);
    const [sx, sy] = toScreen(t.position[0], t.position[1], w, h);
    const rx = Math.max(SIGMAS * Math.sqrt(l1) * view.scale, 1), ry = Math.max(SIGMAS * Math.sqrt(l2) * view.scale, 1);
    el('ellipse', {
      cx: sx.toFixed(1), cy: sy.toFixed(1), rx: rx.toFixed(1), ry: ry.toFixed(1), class: `ellipse ${ink}`,
      transform: `rotate(${(-angle * 180 / Math.PI).toFixed(2)} ${sx.toFixed(1)} ${sy.toFixed(1)})`,
    }, g);
  }

  function drawVelocity(g, t, ink, w, h) {
    const [vx, vy] = t.velocity;
    if (Math.hypot(vx, vy) < 0.05) return;
    const [sx, sy] = toScreen(t.position[0], t.position[1], w, h);
    const [ex, ey] = toScreen(t.position[0] + vx * VELOCITY_S, t.position[1] + vy * VELOCITY_S, w, h);
    const len = Math.hypot(ex - sx, ey - sy);
    if (len < 4) return;
    el('line', { x1: sx, y1: sy, x2: ex, y2: ey, class: `velocity ${ink}` }, g);
    const ux = (ex - sx) / len, uy = (ey - sy) / len, head = Math.min(9, len / 2);
    const p1 = [ex - ux * head - uy * head * 0.5, ey - uy * head + ux * head * 0.5];
    const p2 = [ex - ux * head + uy * head * 0.5, ey - uy * head - ux * head * 0.5];
    el('polygon', { points: `${ex},${ey} ${p1.join(',')} ${p2.join(',')}`, class: `velocity ${ink}` }, g);
  }

  // Where a label of `chars` characters goes beside the point (sx, sy):
  // the first of above right, below right, above left, below left that is
  // in view and clear of the labels `placed` so far (12 px text, about 7 px
  // a character).
  function labelSpot(placed, sx, sy, chars, w, h) {
    const width = chars * 7 + 2;
    const spots = [[9, -8, 'start'], [9, 17, 'start'], [-9, -8, 'end'], [-9, 17, 'end']].map(([dx, dy, anchor]) => {
      const x = sx + dx, y = sy + dy;
      const x0 = anchor === 'start' ? x : x - width;
      return { x, y, anchor, box: [x0, y - 11, x0 + width, y + 3] };
    });
    const inView = (b) => b[0] >= 0 && b[1] >= 0 && b[2] <= w && b[3] <= h;
    const clear = (b) => placed.every((p) => b[2] < p[0] || b[0] > p[2] || b[3] < p[1] || b[1] > p[3]);
    const spot = spots.find((c) => inView(c.box) && clear(c.box)) ?? spots.find((c) => inView(c.box)) ?? spots[0];
    placed.push(spot.box);
    return spot;
  }

  function drawTrack(g, session, t, w, h, placed) {
    const ink = `${t.status}-ink`;
    const young = t.age_s < YOUNG_S;
    const group = el('g', {
      class: `track ${t.status}${young ? ' young' : ''}`, 'data-track': t.id, 'data-session': session.id,
    }, g);
    drawEllipse(group, t, ink, w, h);
    const [qx, qy] = toScreen(t.start[0], t.start[1], w, h);
    el('rect', { x: qx - 4, y: qy - 4, width: 8, height: 8, class: `start ${ink}` }, group);
    drawVelocity(group, t, ink, w, h);
    const [sx, sy] = toScreen(t.position[0], t.position[1], w, h);
    el('circle', { cx: sx, cy: sy, r: 6, class: 'dot' }, group);
    // The id, and the age of a confirmed or dormant track.
    const age = t.status === 'tentative' ? '' : ` ${t.age_s.toFixed(1)} s`;
    const spot = labelSpot(placed, sx, sy, String(t.id).length + age.length, w, h);
    const label = el('text', { x: spot.x, y: spot.y, class: `label ${ink}`, 'text-anchor': spot.anchor }, group,
      String(t.id));
    if (age !== '') el('tspan', { class: 'age' }, label, age);
  }

  // The sensor: a wedge pointing along its x axis (its yaw in G).
  function drawSensor(g, session, sensor, w, h) {
    const [sx, sy] = toScreen(sensor.position[0], sensor.position[1], w, h);
    const deg = -sensor.yaw_rad * 180 / Math.PI;
    const group = el('g', { class: 'sensor', 'data-session': session.id, 'data-sensor': sensor.sensor_id }, g);
    const transform = `translate(${sx} ${sy}) rotate(${deg.toFixed(2)})`;
    el('path', { d: 'M 13 0 L -8 -8 L -4 0 L -8 8 Z', transform }, group);
    const name = sensor.sensor_id === '' ? 'sensor' : sensor.sensor_id;
    el('text', { x: sx + 12, y: sy + 18 }, group, name);
  }

  function drawMap() {
    const { w, h } = size();
    svg.setAttribute('viewBox', `0 0 ${w} ${h}`);
    if (view.auto) follow();
    svg.dataset.scale = String(view.scale);  // pixels per metre, for tests and curious users
    svg.replaceChildren();
    drawGrid(el('g', { class: 'grid' }, svg), w, h);
    const trails = el('g', { class: 'trails' }, svg);
    const tracks = el('g', { class: 'tracks' }, svg);
    const sensors = el('g', { class: 'sensors' }, svg);
    const placed = [];
    for (const session of model.sessions.values()) {
      const statusOf = new Map(session.tracks.map((t) => [t.id, t.status]));
      for (const [id, points] of session.trails) drawTrail(trails, session, id, points, statusOf.get(id) ?? null, w, h);
      // Confirmed tracks' labels are placed first, so they get the best spots.
      const rank = (t) => (t.status === 'confirmed' ? 0 : 1);
      const order = [...session.tracks].sort((a, b) => rank(a) - rank(b));
      for (const t of order) drawTrack(tracks, session, t, w, h, placed);
      for (const sensor of session.sensors) drawSensor(sensors, session, sensor, w, h);
    }
  }

  // --- the sessions' panel -----------------------------------------------------------

  function html(tag, className, text) {
    const node = document.createElement(tag);
    if (className) node.className = className;
    if (text !== undefined) node.textContent = text;
    return node;
  }

  function statsList(session) {
    const list = html('dl', 'stats');
    const s = session.stats;
    const rows = s === null ? [['counters', 'not yet', 'the server has not answered GetStats yet']] : [
      ['scans', s.scans, 'scans the session accepted'],
      ['frames', s.frames, 'scans processed'],
      ['detections', s.detections, 'detections in all frames'],
      ['rejected', s.rejected_scans, 'scans the session or the server refused'],
      ['late', s.late_scans, 'scans refused as late for the re-order window'],
      ['dropped', s.frames_dropped_for_subscribers, 'frames the server dropped for slow subscribers, all of them'],
      ['p50', `${(s.processing_us_p50 / 1000).toFixed(2)} ms`, 'server time per scan, median of the latest 1,024'],
      ['p99', `${(s.processing_us_p99 / 1000).toFixed(2)} ms`, 'server time per scan, 99th percentile'],
      ['subscribers', s.subscribers, 'open track subscriptions'],
      ['tracks', s.live_tracks, 'tracks in the latest frame, any status'],
    ];
    rows.push(['lost here', session.stationDropped, 'frames the server dropped for this station']);
    for (const [name, value, meaning] of rows) {
      const pair = html('div');
      pair.title = meaning;
      pair.append(html('dt', '', name), html('dd', '', String(value)));
      list.append(pair);
    }
    return list;
  }

  function trackTable(session) {
    if (session.tracks.length === 0) return html('p', 'no-tracks', 'No live tracks.');
    const table = html('table', 'tracks');
    table.append(html('caption', '', 'x, y, z in m (G), speed in m/s, age in s since first seen'));
    const head = html('tr');
    for (const [name, cls] of [['id', 'left'], ['status', 'left'], ['x', ''], ['y', ''], ['z', ''],
      ['speed', ''], ['age', '']]) {
      head.append(html('th', cls, name));
    }
    const thead = html('thead');
    thead.append(head);
    table.append(thead);
    const body = html('tbody');
    for (const t of [...session.tracks].sort((a, b) => a.id - b.id)) {
      const row = html('tr', `${t.status}${t.age_s < YOUNG_S ? ' young' : ''}`);
      row.dataset.track = String(t.id);
      const speed = Math.hypot(t.velocity[0], t.velocity[1], t.velocity[2]);
      row.append(html('td', 'id left', String(t.id)), html('td', 'status left', t.status),
        html('td', 'x', t.position[0].toFixed(2)), html('td', 'y', t.position[1].toFixed(2)),
        html('td', 'z', t.position[2].toFixed(2)), html('td', 'speed', speed.toFixed(2)),
        html('td', 'age', t.age_s.toFixed(1)));
      row.addEventListener('click', () => {
        view.cx = t.position[0];
        view.cy = t.position[1];
        setAuto(false);
        scheduleRender();
      });
      body.append(row);
    }
    table.append(body);
    return table;
  }

  function sessionPanel(session) {
    const box = html('article', 'session');
    box.dataset.session = session.id;
    const header = html('header');
    header.append(html('h2', '', session.id));
    if (session.ended) header.append(html('span', 'badge ended', 'ENDED'));
    if (isStale(session)) header.append(html('span', 'badge stale', `STALE ${sinceFrame(session).toFixed(1)} s`));
    box.append(header);
    const frame = html('p', 'frame', 'frame t_ns ');
    frame.append(html('span', 't-ns', session.tNs === null ? 'none yet' : session.tNs));
    const confirmed = session.tracks.filter((t) => t.status === 'confirmed').length;
    frame.append(` \u00b7 ${confirmed} confirmed of ${session.tracks.length} tracks`);
    box.append(frame, statsList(session), trackTable(session));
    return box;
  }

  function drawPanel() {
    if (model.sessions.size === 0) return;
    sessionsBox.replaceChildren(...[...model.sessions.values()].map(sessionPanel));
  }

  function drawStatus() {
    const marks = [];
    if (!model.connected) marks.push(['mark off', 'NOT CONNECTED to the station']);
    for (const s of model.sessions.values()) {
      if (isStale(s)) marks.push(['mark stale', `STALE: no frame for ${sinceFrame(s).toFixed(1)} s (${s.id})`]);
    }
    mapStatus.replaceChildren(...marks.map(([cls, text]) => html('span', cls, text)));
  }

  let pending = false;
  function scheduleRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      drawMap();
      drawPanel();
      drawStatus();
    });
  }

  // Staleness grows between heartbeats: look again four times a second.
  setInterval(scheduleRender, 250);
  connect();
  scheduleRender();
})();
