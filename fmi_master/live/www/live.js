// adas-cosim live view: draws /net.json once, then every frame of the WebSocket /ws (docs/live.md has the format).
'use strict';
const canvas = document.getElementById('map');
const ctx = canvas.getContext('2d');
const $ = (id) => document.getElementById(id);

let net = null;          // the road map: {bounds, lanes, junctions}
let frame = null;        // the newest frame
let scale = 6;           // pixels per metre
let centre = [0, 0];     // world point at the canvas centre
let fps = 0, frameTimes = [];
let ws = null;
// What the page has drawn, for tests and the browser console (scripts/live_browser_test.py reads it).
window.live = { frames: 0, fps: 0, lanes: 0, vehicles: 0, ego: false, state: 'connecting', lights: 0, signalsLit: 0,
                vecus: {} };  // + drive below

const typeColours = { car: '#4f9de8', passenger: '#4f9de8', truck: '#c98a3c', trailer: '#c98a3c', bus: '#e5c13a',
                      coach: '#e5c13a', motorcycle: '#b36ae0', bicycle: '#59c96b', delivery: '#e0704f' };
function colourOf(type) {
  for (const k in typeColours) if (type.toLowerCase().includes(k)) return typeColours[k];
  let h = 0; for (const c of type) h = (h * 31 + c.charCodeAt(0)) % 360;
  return `hsl(${h},55%,60%)`;
}

// A signal by variable name, from the first component that has it ("vp.steer_adas" before "adas.steer_adas").
function sig(name, comps) {
  if (!frame) return undefined;
  const s = frame.signals;
  for (const c of comps || []) if ((c + '.' + name) in s) return s[c + '.' + name];
  for (const k in s) if (k.endsWith('.' + name)) return s[k];
  return undefined;
}

// ---- drawing --------------------------------------------------------------------------------------------------
function toScreen(x, y) { return [canvas.width / 2 + (x - centre[0]) * scale, canvas.height / 2 - (y - centre[1]) * scale]; }
function polyline(s) { ctx.beginPath(); for (let i = 0; i < s.length; i += 2) { const [px, py] = toScreen(s[i], s[i + 1]); if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py); } }

function drawNet() {
  if (!net) return;
  ctx.lineCap = 'butt'; ctx.lineJoin = 'round';
  ctx.fillStyle = '#55585c';
  for (const j of net.junctions) { if (j.s.length < 6) continue; polyline(j.s); ctx.closePath(); ctx.fill(); }
  for (const l of net.lanes) { polyline(l.s); ctx.strokeStyle = '#dcdcdc'; ctx.lineWidth = l.w * scale; ctx.stroke(); }
  for (const l of net.lanes) { polyline(l.s); ctx.strokeStyle = '#55585c'; ctx.lineWidth = Math.max(1, (l.w - 0.25) * scale); ctx.stroke(); }
  ctx.strokeStyle = '#999'; ctx.lineWidth = 1; ctx.setLineDash([6, 8]);
  for (const l of net.lanes) { polyline(l.s); ctx.stroke(); }
  ctx.setLineDash([]);
  window.live.lanes = net.lanes.length;
}

// A box of length len and width w whose front centre is (x, y), heading yaw (rad, CCW from east).
function drawBox(x, y, yaw, len, w, fill, stroke) {
  const [px, py] = toScreen(x, y);
  ctx.save(); ctx.translate(px, py); ctx.rotate(-yaw);
  ctx.fillStyle = fill; ctx.fillRect(-len * scale, -w / 2 * scale, len * scale, w * scale);
  if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 2; ctx.strokeRect(-len * scale, -w / 2 * scale, len * scale, w * scale); }
  ctx.restore();
}

// Every traffic light's state (frame.tls: "id,state;…", one state character per link index) as a bar across each
// signalled lane's stop line (net.signals).
const lightColours = { r: '#ff4136', y: '#ffdc00', Y: '#ffdc00', g: '#2ecc40', G: '#2ecc40', s: '#2ecc40', u: '#ff851b',
                       o: '#ffdc00', O: '#0074d9' };
function drawLights() {
  const text = frame && frame.tls;
  if (!text || !net || !net.signals) return;
  const states = {};
  for (const rec of text.split(';')) { const c = rec.indexOf(','); if (c > 0) states[rec.slice(0, c)] = rec.slice(c + 1); }
  let lit = 0;
  ctx.lineCap = 'butt'; ctx.lineWidth = Math.max(2, 0.8 * scale);
  for (const g of net.signals) {
    const st = states[g.tl]; if (!st || g.i >= st.length) continue;
    const colour = lightColours[st[g.i]]; if (!colour) continue;
    ++lit;
    const h = 0.45 * g.len, nx = -Math.sin(g.a), ny = Math.cos(g.a);
    const a = toScreen(g.x - h * nx, g.y - h * ny), b = toScreen(g.x + h * nx, g.y + h * ny);
    ctx.strokeStyle = colour; ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
  }
  window.live.lights = Object.keys(states).length;
  window.live.signalsLit = lit;
}

function drawVehicles() {
  const text = frame && frame.vehicles;
  const seen = new Set();
  let drawn = 0;
  if (text) for (const rec of text.split(';')) {
    const f = rec.split(','); if (f.length < 5) continue;
    ++drawn;
    const c = colourOf(f[0]); seen.add(f[0]);
    drawBox(+f[1], +f[2], +f[3], +f[4] || 4.5, (+f[4] || 4.5) > 7 ? 2.5 : 1.8, c);
  }
  window.live.vehicles = drawn;
  $('legend').innerHTML = [...seen].sort().map((t) => `<span><i style="background:${colourOf(t)}"></i>${t}</span>`).join('') +
    '<span><i style="background:#ff4d4d"></i>ego</span>';
}

function drawEgo() {
  const x = sig('x', ['vehicle']), y = sig('y', ['vehicle']), yaw = sig('yaw', ['vehicle']);
  window.live.ego = x !== undefined && y !== undefined;
  if (!window.live.ego) return;
  const h = yaw || 0;
  // Ego: x, y is the centre of gravity; draw a 4.5 m x 1.8 m box around it.
  drawBox(x + 2.25 * Math.cos(h), y + 2.25 * Math.sin(h), h, 4.5, 1.8, '#ff4d4d', '#fff');
  // Lane boundaries as the lane sensor sees them: lines along the lane direction at lane_d_left / lane_d_right.
  const road = h + (sig('veh_road_angle', ['vehicle']) || 0);
  const dl = sig('lane_d_left', ['vehicle']), dr = sig('lane_d_right', ['vehicle']);
  const ux = Math.cos(road), uy = Math.sin(road), nx = -uy, ny = ux;
  ctx.lineWidth = 3;
  for (const [d, side] of [[dl, 1], [dr, -1]]) {
    if (d === undefined || d < 0) continue;
    const ox = x + side * d * nx, oy = y + side * d * ny;
    const a = toScreen(ox - 8 * ux, oy - 8 * uy), b = toScreen(ox + 25 * ux, oy + 25 * uy);
    ctx.strokeStyle = side > 0 ? '#ffd23f' : '#3fe0ff';
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
  }
  // The next traffic light on the ego's route, tls_dist ahead along the lane.
  const tls = sig('tls_state', ['traffic']), td = sig('tls_dist', ['traffic']);
  if (tls > 0 && td >= 0) {
    const [px, py] = toScreen(x + td * ux, y + td * uy);
    ctx.fillStyle = ['', '#2ecc40', '#ffdc00', '#ff4136'][tls] || '#888';
    ctx.strokeStyle = '#000'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(px, py, Math.max(5, 1.5 * scale), 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  }
  if ($('follow').checked) centre = [x, y];
}

function draw() {
  canvas.width = canvas.clientWidth; canvas.height = canvas.clientHeight;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  if (frame && $('follow').checked) { const x = sig('x', ['vehicle']), y = sig('y', ['vehicle']); if (x !== undefined) centre = [x, y]; }
  drawNet();
  if (frame) { drawLights(); drawVehicles(); drawEgo(); }
  requestAnimationFrame(draw);
}

// ---- the panel -------------------------------------------------------------------------------------------------
const fmt = (v, d = 1) => (v === undefined || v === null ? '–' : (+v).toFixed(d));
const rows = [
  ['sim time', () => fmt(frame.t, 2) + ' / ' + fmt(frame.stop, 0) + ' s'],
  // rtf is wall per simulated time, as in summary.json; "× real time" is its inverse, the pacer's speed.
  ['real-time factor', () => fmt(frame.rtf, 3) + (frame.rtf > 0 ? ` (${fmt(1 / frame.rtf, 1)}× real time` : ' (') +
    (frame.speed > 0 ? `, target ×${frame.speed})` : ', unpaced)')],
  ['frames', () => `${frame.frame} · ${fmt(fps, 1)} fps`],
  ['speed', () => fmt(sig('speed', ['vehicle']) * 3.6, 1) + ' km/h'],
  ['speed limit', () => fmt(sig('speed_limit', ['traffic']) * 3.6, 0) + ' km/h'],
  ['engine', () => fmt(sig('engine_rpm', ['vehicle']), 0) + ' rpm'],
  ['gear', () => { const g = sig('gear', ['vehicle']); return g === undefined ? '–' : g < 0 ? 'R' : g === 0 ? 'N' : String(g); }],
  ['clutch', () => { const c = sig('clutch_released', ['vehicle']); return c === undefined ? '–' : c ? 'engaged' : 'shifting'; }],
  ['throttle / brake', () => fmt(sig('throttle', ['driver']), 2) + ' / ' + fmt(sig('brake', ['driver']), 2)],
  ['LKA steer', () => fmt((sig('steer_adas', ['vp', 'adas']) || 0) * 180 / Math.PI, 2) + '°' +
                      (sig('adas_steer_active', ['vp', 'adas']) ? ' (active)' : '')],
  ['LKA mode', () => ['off', 'keep centre', 'avoid departure'][sig('lka_mode', ['driver'])] || '–'],
  ['lane left / right', () => fmt(sig('lane_d_left', ['vehicle']), 2) + ' / ' + fmt(sig('lane_d_right', ['vehicle']), 2) + ' m'],
  ['traffic light', () => { const s = sig('tls_state', ['traffic']); return (['none', 'green', 'yellow', 'red'][s] || '–') +
                                     (s > 0 ? ' in ' + fmt(sig('tls_dist', ['traffic']), 0) + ' m' : ''); }],
  ['leader gap', () => { const g = sig('leader_gap', ['traffic']); return g === undefined ? '–' : g < 0 ? 'none' : fmt(g, 1) + ' m'; }],
  ['vehicles', () => fmt(sig('vehicles', ['traffic']), 0)],
];
function updatePanel() {
  if (!frame) return;
  $('system').textContent = frame.system || 'adas-cosim';
  $('state').textContent = frame.state + (frame.error ? ': ' + frame.error : '');
  $('clock').textContent = 't = ' + fmt(frame.t, 2) + ' s';
  let html = rows.map(([k, f]) => `<tr><td>${k}</td><td class="v">${f()}</td></tr>`).join('');
  // Per-vECU load: vp.fmu's ecuN_mips / ecuN_idle locals (-1: no such vECU or not measured yet), or any other
  // …mips… / …idle… signal.
  const vecus = {};
  for (const k of Object.keys(frame.signals).sort()) {
    const m = /^(.*)_(mips|idle)$/i.exec(k), v = frame.signals[k];
    if (m && v >= 0) (vecus[m[1]] = vecus[m[1]] || {})[m[2].toLowerCase()] = v;
    else if (!m && /mips|idle/i.test(k)) html += `<tr><td>${k}</td><td class="v">${fmt(v, 1)}</td></tr>`;
  }
  for (const [name, l] of Object.entries(vecus))
    html += `<tr><td>${name}</td><td class="v">${fmt(l.mips, 1)} MIPS · idle ${l.idle === undefined ? '–' : fmt(100 * l.idle, 0) + ' %'}</td></tr>`;
  window.live.vecus = vecus;
  $('signals').innerHTML = html;
  $('all').textContent = Object.keys(frame.signals).sort().map((k) => k.padEnd(34) + ' ' + fmt(frame.signals[k], 3)).join('\n');
  $('pause').textContent = frame.state === 'paused' ? 'Resume' : 'Pause';
  for (const b of document.querySelectorAll('button[data-speed]')) b.classList.toggle('on', +b.dataset.speed === frame.speed);
}

// ---- connection and controls -----------------------------------------------------------------------------------
function send(msg) { if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(msg)); }
// adas-cosim run --live-token prints the page's URL with ?token=…; the data and the WebSocket need it too.
const token = new URLSearchParams(location.search).get('token');
const query = token ? `?token=${encodeURIComponent(token)}` : '';
let opened = false;
function connect() {
  ws = new WebSocket(`ws://${location.host}/ws${query}`);
  ws.onmessage = (e) => {
    frame = JSON.parse(e.data);
    const now = performance.now(); frameTimes.push(now);
    while (frameTimes.length && now - frameTimes[0] > 1000) frameTimes.shift();
    fps = frameTimes.length;
    Object.assign(window.live, { frames: window.live.frames + 1, fps, state: frame.state, t: frame.t, rtf: frame.rtf });
    $('drive_box').hidden = !frame.driving;
    updatePanel();
  };
  ws.onerror = () => console.log('live: WebSocket error');
  ws.onopen = () => { opened = true; console.log('live: WebSocket open'); };
  ws.onclose = () => {
    $('state').textContent = !opened ? 'not connected (run over, or refused: open the URL adas-cosim printed)'
      : frame && frame.state !== 'running' ? frame.state + ' (disconnected)' : 'disconnected';
  };
}
// ---- interactive driving (adas-cosim run ... --live --live-drive) ------------------------------------------------
// Keys held ramp the controls; the gear shifts automatically by engine speed. Sent every 40 ms while driving.
const held = new Set();
const drive = { throttle: 0, brake: 0, steer: 0, lka_mode: 1, lane_select: 0, gear: 1 };
window.live.drive = drive;
let lastShift = 0;
const ramp = (v, target, rate, dt) => (v < target ? Math.min(target, v + rate * dt) : Math.max(target, v - rate * dt));
function driveTick() {
  if (!$('drive').checked || !frame || !frame.driving) return;
  const dt = 0.04;
  const up = held.has('ArrowUp') || held.has('w'), down = held.has('ArrowDown') || held.has('s');
  const left = held.has('ArrowLeft') || held.has('a'), right = held.has('ArrowRight') || held.has('d');
  drive.throttle = ramp(drive.throttle, up ? 1 : 0, up ? 1.5 : 3, dt);
  drive.brake = ramp(drive.brake, down ? 1 : 0, down ? 2 : 4, dt);
  drive.steer = ramp(drive.steer, left ? 0.3 : right ? -0.3 : 0, left || right ? 0.4 : 0.8, dt);
  const rpm = sig('engine_rpm', ['vehicle']) || 0, now = performance.now();
  if (now - lastShift > 1000) {
    if (rpm > 3000 && drive.gear < 6) { drive.gear++; lastShift = now; }
    else if (rpm < 1300 && drive.gear > 1) { drive.gear--; lastShift = now; }
  }
  send({ cmd: 'drive', ...drive });
}
setInterval(driveTick, 40);
window.addEventListener('keydown', (e) => {
  if (!$('drive').checked) return;
  const k = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  if (k.startsWith('Arrow')) e.preventDefault();
  if (k === 'k' && !e.repeat) drive.lka_mode = (drive.lka_mode + 1) % 3;
  if (k === 'l' && !e.repeat) drive.lane_select = 1 - drive.lane_select;
  held.add(k);
});
window.addEventListener('keyup', (e) => { held.delete(e.key.length === 1 ? e.key.toLowerCase() : e.key); });
window.addEventListener('blur', () => held.clear());

$('pause').onclick = () => send({ cmd: frame && frame.state === 'paused' ? 'resume' : 'pause' });
for (const b of document.querySelectorAll('button[data-speed]')) b.onclick = () => send({ cmd: 'speed', value: +b.dataset.speed });
$('zoom_in').onclick = () => { scale *= 1.5; };
$('zoom_out').onclick = () => { scale /= 1.5; };
canvas.addEventListener('wheel', (e) => { e.preventDefault(); scale *= e.deltaY < 0 ? 1.2 : 1 / 1.2; }, { passive: false });
let drag = null;
canvas.addEventListener('mousedown', (e) => { drag = [e.clientX, e.clientY]; $('follow').checked = false; });
window.addEventListener('mouseup', () => { drag = null; });
window.addEventListener('mousemove', (e) => { if (!drag) return; centre = [centre[0] - (e.clientX - drag[0]) / scale, centre[1] + (e.clientY - drag[1]) / scale]; drag = [e.clientX, e.clientY]; });
window.addEventListener('keydown', (e) => { if (e.key === ' ') { e.preventDefault(); $('pause').click(); } });

fetch('net.json' + query).then((r) => r.json()).then((n) => {
  net = n;
  if (!frame) { const b = n.bounds; centre = [(b[0] + b[2]) / 2, (b[1] + b[3]) / 2]; }
}).finally(connect);
requestAnimationFrame(draw);
