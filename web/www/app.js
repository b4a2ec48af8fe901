// Dashboard wiring: one WebSocket to the ground (ws://<host>/ws?token=...), panels, commands.
import { decodeMapFrame } from './map_frame.js';
import { TunnelScene } from './scene.js';
import { Plots } from './plots.js';

const $ = (id) => document.getElementById(id);
const token = new URLSearchParams(location.search).get('token') || '';
const CONFIRM_WINDOW_MS = 5000;  // two-step confirm: arm, then confirm within this

const scene = new TunnelScene($('scene'));
const plots = new Plots($('plot-speed'), $('plot-lateral'));
const ui = { state: 'UNKNOWN', linkOk: false, armedUntil: 0, nextCommandId: Date.now() };
let socket = null;
let reconnectDelayMs = 500;

function fmt(v, digits = 2) { return typeof v === 'number' && isFinite(v) ? v.toFixed(digits) : '-'; }

function logLine(listId, text, cls) {
  const li = document.createElement('li');
  li.textContent = text;
  if (cls) li.className = cls;
  const list = $(listId);
  list.prepend(li);
  while (list.children.length > 100) list.lastChild.remove();
}

function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws?token=${encodeURIComponent(token)}`;
  socket = new WebSocket(url);
  socket.binaryType = 'arraybuffer';
  socket.onopen = () => { reconnectDelayMs = 500; };
  socket.onmessage = (ev) => {
    if (typeof ev.data === 'string') handle(JSON.parse(ev.data));
    else handleMap(ev.data, socket);
  };
  socket.onclose = () => {
    setLink(false, 'ground disconnected');
    setTimeout(connect, reconnectDelayMs);
    reconnectDelayMs = Math.min(reconnectDelayMs * 2, 5000);
  };
}

// Frames inflate asynchronously (DecompressionStream) but must apply in arrival order: a delta
// only makes sense on the map before it, so each waits for the previous one.
let mapChain = Promise.resolve();
const mapStats = { frames: 0, bad: 0 };

function handleMap(buffer, fromSocket) {
  mapChain = mapChain.then(() => decodeMapFrame(buffer)).then((frame) => {
    scene.applyMap(frame);
    mapStats.frames += 1;
    showMapStats(frame.sequence);
  }, (e) => {
    mapStats.bad += 1;
    showMapStats();
    logLine('event-log', `bad map frame: ${e.message}; reconnecting for a full map`, 'error');
    console.error(`bad map frame: ${e.message}`);
    // The map is now out of step with the ground's; a new connection starts with a full frame.
    if (fromSocket === socket) fromSocket.close();
  });
}

function showMapStats(sequence) {
  const el = $('map-voxels');
  el.textContent = `map: ${scene.voxels.count} voxels`;
  el.dataset.voxels = String(scene.voxels.count);
  if (sequence !== undefined) el.dataset.sequence = String(sequence);
  el.dataset.frames = String(mapStats.frames);
  el.dataset.badFrames = String(mapStats.bad);
}

const handlers = {
  hello(m) { $('vehicle-id').textContent = m.vehicle_id; },
  state(m) {
    ui.state = m.mission_state;
    const badge = $('mission-state');
    badge.textContent = m.mission_state;
    badge.dataset.state = m.mission_state;
    $('speed').textContent = fmt(m.speed_mps);
    $('speed-setpoint').textContent = fmt(m.speed_setpoint_mps);
    $('clearance').textContent = fmt(m.clearance_m, 3);
    $('lateral-error').textContent = fmt(m.lateral_error_m, 3);
    $('features').textContent = m.tracked_features;
    $('estimator').textContent = m.estimator_health;
    const measured = m.landmark_observations >= 0;
    $('landmark-obs').textContent = measured ? m.landmark_observations : '-';
    $('reprojection').textContent = measured ? fmt(m.reprojection_rms_px, 2) : '-';
    $('position').textContent = m.p.map((v) => fmt(v)).join(', ');
    scene.setVehicle(m.p, m.q);
    plots.add(m);
    updateButtons();
  },
  trajectory(m) { scene.setLine(m.kind, m.points); },
  markers(m) { scene.setMarkers(m.ids, m.p_world); },
  entrance(m) {
    scene.setEntrance(m.center, m.normal, m.confidence);
    $('entrance-status').textContent = m.status;
    $('entrance-status').classList.toggle('muted', false);
    $('entrance-confidence').textContent = fmt(m.confidence);
  },
  event(m) { logLine('event-log', `${m.from} -> ${m.to}: ${m.text}`, m.level); },
  link(m) {
    setLink(m.vehicle_seen && !m.lost, m.lost ? 'link lost' : `link ok, ${fmt(m.rtt_ms, 1)} ms`);
    $('hb-age').textContent = fmt(m.heartbeat_age_s, 1);
    $('link-age').textContent = fmt(m.heartbeat_age_s, 0);
    $('rtt').textContent = fmt(m.rtt_ms, 1);
    $('map-status').textContent = `seq ${m.map_seq}, ${m.map_voxels} voxels${m.map_need_full ? ', waiting for full' : ''}`;
    $('map-status').dataset.voxels = String(m.map_voxels);  // what the ground holds and sent
    if (m.speed_max_mps > 0) setSpeedRange(m.speed_min_mps, m.speed_max_mps);
  },
  sent(m) { logLine('command-log', `#${m.client_command_id} ${m.kind} sent`, ''); },
  ack(m) { logLine('command-log', `#${m.client_command_id} ${m.kind}: ${m.result} - ${m.reason}`, m.result); },
  error(m) { logLine('command-log', `refused (${m.code}): ${m.message}`, 'error'); },
};

function handle(m) { (handlers[m.type] || (() => {}))(m); }

function setLink(ok, text) {
  ui.linkOk = ok;
  const badge = $('link-status');
  badge.dataset.ok = String(ok);
  badge.textContent = text;
  $('link-banner').hidden = ok || !text.startsWith('link lost');
  updateButtons();
}

function setSpeedRange(min, max) {
  const slider = $('speed-slider');
  slider.disabled = false;
  $('speed-send').disabled = false;
  $('speed-min').textContent = fmt(min);
  $('speed-max').textContent = fmt(max);
  if (slider.min === String(min) && slider.max === String(max)) return;
  slider.min = min;
  slider.max = max;
  slider.value = Math.min(max, Math.max(min, Number(slider.value)));
  $('speed-value').textContent = fmt(Number(slider.value));
}

function send(kind, value = 0) {
  if (!socket || socket.readyState !== WebSocket.OPEN) {
    logLine('command-log', `${kind}: not connected to the ground`, 'error');
    return;
  }
  const command_id = ++ui.nextCommandId;
  socket.send(JSON.stringify({ token, kind, value, command_id }));
}

function updateButtons() {
  const canConfirm = ui.state === 'AWAIT_OPERATOR' && ui.linkOk;
  const btn = $('confirm-btn');
  btn.disabled = !canConfirm;
  if (!canConfirm) disarm();
  $('confirm-hint').textContent = canConfirm
    ? (btn.classList.contains('armed') ? 'press again within 5 s to confirm' : 'press to arm')
    : 'enabled in AWAIT_OPERATOR';
}

function disarm() {
  ui.armedUntil = 0;
  const btn = $('confirm-btn');
  btn.classList.remove('armed');
  btn.textContent = 'Confirm entrance';
}

$('confirm-btn').addEventListener('click', () => {
  const now = Date.now();
  const btn = $('confirm-btn');
  if (ui.armedUntil > now) {
    disarm();
    send('confirm_entrance');
  } else {
    ui.armedUntil = now + CONFIRM_WINDOW_MS;
    btn.classList.add('armed');
    btn.textContent = 'Press again to confirm';
    setTimeout(() => { if (ui.armedUntil && Date.now() >= ui.armedUntil) { disarm(); updateButtons(); } },
               CONFIRM_WINDOW_MS + 50);
  }
  updateButtons();
});
$('speed-slider').addEventListener('input', (e) => { $('speed-value').textContent = fmt(Number(e.target.value)); });
$('speed-send').addEventListener('click', () => send('set_speed', Number($('speed-slider').value)));
$('hold-btn').addEventListener('click', () => send('hold'));
$('resume-btn').addEventListener('click', () => send('resume'));
$('abort-btn').addEventListener('click', () => send('abort'));
$('follow').addEventListener('change', (e) => { scene.follow = e.target.checked; });
window.addEventListener('keydown', (e) => { if (e.key === 'Escape') send('hold'); });

if (!token) logLine('command-log', 'no ?token= in the address: commands will be refused', 'error');
connect();
