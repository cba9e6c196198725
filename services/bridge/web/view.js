// pivot view: a Foxglove WebSocket protocol client (foxglove.websocket.v1) of pivot bridge.
// It subscribes to the bridge's JSON channels /pivot/scene (foxglove.SceneUpdate of the
// robot), /pivot/terrain (foxglove.SceneUpdate of the ground around it: heights and friction
// patches, when the plant's terrain has any) and /pivot/view (step, speed, torques, LIP state,
// services, the COM and the stance foot) and draws them. Playing a recording (pivot view FILE.mcap) it also shows a timeline
// (GET/POST /playback on the same server).
import * as THREE from "three";

const $ = (id) => document.getElementById(id);
const host = location.host || "127.0.0.1:8765";

// ---- 3D ----
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2125);
const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
camera.up.set(0, 0, 1);
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
$("scene").appendChild(renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x445544, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(2, -3, 5);
scene.add(sun);
const grid = new THREE.GridHelper(40, 80, 0x556655, 0x3a403a);
grid.rotation.x = Math.PI / 2;
scene.add(grid);
const robot = new THREE.Group();
scene.add(robot);
const materials = new Map();
const material = (c) => {
  const key = `${c.r},${c.g},${c.b},${c.a}`;
  if (!materials.has(key))
    materials.set(key, new THREE.MeshStandardMaterial({ color: new THREE.Color(c.r, c.g, c.b), transparent: c.a < 1, opacity: c.a }));
  return materials.get(key);
};
const box = new THREE.BoxGeometry(1, 1, 1), cyl = new THREE.CylinderGeometry(0.5, 0.5, 1, 24), ball = new THREE.SphereGeometry(0.5, 20, 14);
cyl.rotateX(Math.PI / 2);  // three's cylinders run along y; Foxglove's along z
function place(mesh, p) {
  mesh.position.set(p.pose.position.x, p.pose.position.y, p.pose.position.z);
  const o = p.pose.orientation;
  mesh.quaternion.set(o.x, o.y, o.z, o.w);
  mesh.scale.set(p.size.x, p.size.y, p.size.z);
  mesh.material = material(p.color);
}
function drawScene(update) {
  const e = update.entities[0];
  const want = [...e.cubes.map((p) => [box, p]), ...e.cylinders.map((p) => [cyl, p]), ...e.spheres.map((p) => [ball, p])];
  while (robot.children.length < want.length) robot.add(new THREE.Mesh(box));
  want.forEach(([geometry, p], i) => {
    const m = robot.children[i];
    m.geometry = geometry;
    place(m, p);
  });
  const torso = e.cubes[0].pose.position, foot = e.spheres[0]?.pose.position.z ?? 0;  // the stance foot: the ground's height
  camera.position.set(torso.x + 0.6, torso.y - 3.4, foot + 1.6);
  camera.lookAt(torso.x + 0.3, torso.y, foot + 0.7);
}
// ---- the terrain: its heights around the robot (one triangle list) and friction patches ----
const terrain = new THREE.Group();
scene.add(terrain);
const terrainMaterial = new THREE.MeshStandardMaterial({ color: 0x808c80, flatShading: true, side: THREE.DoubleSide });
let groundHeight = () => 0;  // the terrain's height under (x, y): the marks sit on it
function drawTerrain(update) {
  const e = update.entities[0];
  while (terrain.children.length) {
    const c = terrain.children.pop();
    if (c.geometry !== box) c.geometry.dispose();
  }
  for (const t of e.triangles) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(t.points.flatMap((p) => [p.x, p.y, p.z]), 3));
    g.setIndex(t.indices);
    g.computeVertexNormals();
    terrain.add(new THREE.Mesh(g, terrainMaterial));
    // heights on the window's grid, for the footprints and the COM's projection
    const xs = t.points.map((p) => p.x), ys = t.points.map((p) => p.y);
    const nx = xs.findIndex((x, i) => i > 0 && ys[i] !== ys[0]), x0 = xs[0], y0 = ys[0];
    const dx = nx > 1 ? xs[1] - xs[0] : 1, ny = Math.round(t.points.length / Math.max(nx, 1));
    groundHeight = (x, y) => {
      const i = Math.min(Math.max(Math.round((x - x0) / dx), 0), nx - 1), j = Math.min(Math.max(Math.round((y - y0) / dx), 0), ny - 1);
      return t.points[j * nx + i]?.z ?? 0;
    };
  }
  for (const p of e.cubes) {
    const m = new THREE.Mesh(box);
    place(m, p);
    terrain.add(m);
  }
  document.body.dataset.terrain = `${e.triangles.length} ${e.cubes.length}`;  // height meshes, friction patches (the view test reads it)
  if (!e.triangles.length) groundHeight = () => 0;
  grid.visible = e.triangles.length === 0;  // the grid at z = 0 would cut through sloped ground
}
// ---- footprints and the centre of mass's ground projection ----
// Unlit colours: what is drawn is what the legend says. A footprint per step where its stance
// foot stood; the COM projected straight down, a line up to it, and its trail on the ground.
const marks = new THREE.Group();
scene.add(marks);
const printGeometry = new THREE.CylinderGeometry(0.045, 0.045, 0.004, 24).rotateX(Math.PI / 2);
const printMaterial = { right: new THREE.MeshBasicMaterial({ color: 0xf2a07e }), left: new THREE.MeshBasicMaterial({ color: 0x7fb9e0 }) };
const prints = new Map();  // step -> its footprint
const comMaterial = new THREE.MeshBasicMaterial({ color: 0xffd21f });
const comDot = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, 0.006, 24).rotateX(Math.PI / 2), comMaterial);
const comLine = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xffd21f }));
const kTrail = 3000;
const trailPositions = new Float32Array(kTrail * 3);
const trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xffd21f }));
trail.geometry.setAttribute("position", new THREE.BufferAttribute(trailPositions, 3));
let trailCount = 0;
comLine.frustumCulled = trail.frustumCulled = false;  // their bounds change every frame
marks.add(comDot, comLine, trail);
function drawMarks(v, reset) {
  if (!v.com || !v.stance_foot) return;
  if (reset) {  // back in time (a seek or a reset): the prints of later steps and the trail go
    for (const [k, m] of prints) if (k > v.step) marks.remove(m), prints.delete(k);
    trailCount = 0;
  }
  if (!prints.has(v.step)) {
    const m = new THREE.Mesh(printGeometry, printMaterial[v.stance] ?? printMaterial.right);
    m.position.set(v.stance_foot[0], v.stance_foot[1], (v.stance_foot[2] ?? 0) + 0.002);
    marks.add(m);
    prints.set(v.step, m);
  }
  const [x, y, z] = v.com;
  const h = groundHeight(x, y);
  comDot.position.set(x, y, h + 0.004);
  comLine.geometry.setFromPoints([new THREE.Vector3(x, y, h + 0.004), new THREE.Vector3(x, y, z)]);
  if (trailCount === kTrail) trailPositions.copyWithin(0, 3), --trailCount;
  trailPositions.set([x, y, h + 0.003], trailCount * 3);
  ++trailCount;
  trail.geometry.setDrawRange(0, trailCount);
  trail.geometry.attributes.position.needsUpdate = true;
}

function resize() {
  const el = $("scene");
  renderer.setSize(el.clientWidth, el.clientHeight, false);
  camera.aspect = el.clientWidth / Math.max(el.clientHeight, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", resize);
resize();
(function frame() {
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
})();

// ---- plots ----
const torqueHistory = [], phase = [];  // torqueHistory: {t: sim time [s], u: torques} of the last kTorqueSeconds
const kTorqueSeconds = 3;
const colors = ["#e8743b", "#f2b134", "#b6d957", "#19a979", "#5899da", "#945ecf"];
// The legend: one coloured name per joint, above the strip (never over the data).
function drawTorqueLegend(names) {
  const el = $("torque-legend");
  if (el.dataset.names === names.join()) return;
  el.dataset.names = names.join();
  el.innerHTML = names.map((n, j) => `<span style="color:${colors[j]}">━ ${n.replace(/_/g, " ")}</span>`).join(" ");
}
function drawTorques(limit) {
  const c = $("torques").getContext("2d"), w = c.canvas.width, h = c.canvas.height;
  const left = 34, bottom = 16, pw = w - left - 4, ph = h - bottom - 4;
  c.clearRect(0, 0, w, h);
  if (!torqueHistory.length) return;
  const now = torqueHistory[torqueHistory.length - 1].t;
  const x = (t) => left + (1 - (now - t) / kTorqueSeconds) * pw;
  const y = (u) => 4 + ph / 2 - (u / (limit * 1.15)) * (ph / 2);
  c.font = "10px sans-serif";
  c.fillStyle = "#aab";
  c.strokeStyle = "#333";
  for (const u of [limit, 0, -limit]) {  // torque axis: the limits and zero
    c.fillText(`${u}`, 2, y(u) + 3);
    if (u === 0) { c.beginPath(); c.moveTo(left, y(0)); c.lineTo(w - 4, y(0)); c.stroke(); }
  }
  for (let s = 0; s <= kTorqueSeconds; ++s) {  // time axis: seconds before now
    const xs = x(now - s);
    c.beginPath(); c.moveTo(xs, 4); c.lineTo(xs, 4 + ph); c.stroke();
    c.fillText(s ? `−${s} s` : "now", xs - (s ? 10 : 20), h - 4);
  }
  c.strokeStyle = "#a44";
  c.setLineDash([4, 4]);
  for (const u of [limit, -limit]) {
    c.beginPath(); c.moveTo(left, y(u)); c.lineTo(w - 4, y(u)); c.stroke();
  }
  c.setLineDash([]);
  for (let j = 0; j < 6; ++j) {
    c.strokeStyle = colors[j];
    c.beginPath();
    torqueHistory.forEach((p, i) => (i ? c.lineTo : c.moveTo).call(c, x(p.t), y(p.u[j])));
    c.stroke();
  }
}
function drawPhase() {
  const c = $("phase").getContext("2d"), w = c.canvas.width, h = c.canvas.height;
  c.clearRect(0, 0, w, h);
  const half = w / 2;
  const panels = [["x_c", "Ly_per_m", "#5899da", "x_c", "L_y/m"], ["y_c", "Lx_per_m", "#e8743b", "y_c", "L_x/m"]];
  panels.forEach(([xk, yk, color, xlabel, ylabel], k) => {
    // Axes through zero, scaled to the largest value seen so far.
    let xr = 1e-3, yr = 1e-3;
    for (const s of phase) {
      xr = Math.max(xr, Math.abs(s[xk]) * 1.1);
      yr = Math.max(yr, Math.abs(s[yk]) * 1.1);
    }
    const ox = k * half;
    c.strokeStyle = "#444";
    c.strokeRect(ox + 4, 4, half - 8, h - 8);
    c.beginPath(); c.moveTo(ox + half / 2, 4); c.lineTo(ox + half / 2, h - 4); c.moveTo(ox + 4, h / 2); c.lineTo(ox + half - 4, h / 2); c.stroke();
    c.fillStyle = color;
    for (const s of phase) c.fillRect(ox + half / 2 + (s[xk] / xr) * (half / 2 - 8), h / 2 - (s[yk] / yr) * (h / 2 - 8), 1.5, 1.5);
    c.fillStyle = "#aab";
    c.fillText(`→ ${xlabel} ±${xr.toFixed(2)} m  ↑ ${ylabel} ±${yr.toFixed(2)} m²/s`, ox + 10, 16);
  });
}
function drawView(v) {
  $("step").textContent = v.step;
  $("speed").textContent = v.speed.toFixed(2);
  $("time").textContent = v.sim_time.toFixed(1);
  $("stance").textContent = v.stance;
  $("late").textContent = v.late_command_ticks ?? "–";
  $("fallen").textContent = v.fallen ? `FALLEN: ${v.fall_reason}` : "";
  const back = torqueHistory.length && v.sim_time < torqueHistory[torqueHistory.length - 1].t;  // a reset, or a seek back
  if (back) torqueHistory.length = 0, phase.length = 0;
  drawMarks(v, back);
  torqueHistory.push({t: v.sim_time, u: v.torque});
  while (torqueHistory.length && torqueHistory[0].t < v.sim_time - kTorqueSeconds) torqueHistory.shift();
  if (v.torque_joints) drawTorqueLegend(v.torque_joints);
  phase.push(v);
  if (phase.length > 20000) phase.shift();
  drawTorques(v.torque_limit);
  drawPhase();
  $("source").textContent = v.command_source || "–";
  $("switches").textContent = v.source_switches ?? 0;
  $("damping").textContent = v.damping_ticks ?? 0;
  if (v.estopped) $("fallen").textContent = "E-STOP engaged";
  $("restarts").textContent = v.services.reduce((n, s) => n + (s.restarts || 0) + (s.helper_restarts || 0), 0);
  const esc = (t) => String(t).replace(/&/g, "&amp;").replace(/</g, "&lt;");
  const rows = v.services.map((s) => {
    const restarted = s.restarts ? ` class="restarted" title="last restart ${s.since_restart_s.toFixed(0)} s ago"` : "";
    const error = s.last_error ? `<tr class="error"><td colspan="8">${esc(s.last_error)}</td></tr>` : "";
    return `<tr${s.name === v.command_source ? ' class="owner" title="drives the joints"' : ""}><td>${esc(s.name)}</td>` +
      `<td class="${esc(s.state)}">${esc(s.state)}</td><td>${s.pid}</td><td${restarted}>${s.restarts}${s.helper_restarts ? ` <span title="its own helper (the plant's command relay) started again">+${s.helper_restarts}</span>` : ""}</td>` +
      `<td>${s.loop_rate_hz.toFixed(0)}</td><td>${s.source_switches}</td><td>${s.rejected}</td><td>${s.inputs_lost}</td></tr>` + error;
  });
  $("services").innerHTML = "<tr><th>service</th><th>state</th><th>pid</th><th title='restarts seen: a new pid under the name'>restart</th>" +
    "<th title='loop rate'>Hz</th><th title='command source switches'>switch</th><th title='inputs rejected'>rej</th>" +
    "<th title='input samples never received'>lost</th></tr>" + rows.join("");
}

// ---- Foxglove WebSocket protocol ----
function connect() {
  const token = new URLSearchParams(location.search).get("token");  // the bridge's access token (its start line)
  const ws = new WebSocket(`ws://${host}/${token ? "?token=" + encodeURIComponent(token) : ""}`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  const handlers = new Map();
  let nextSub = 0;
  ws.onopen = () => ($("conn").textContent = `connected to ${host}`);
  ws.onclose = () => {
    $("conn").textContent = "disconnected; retrying…";
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    if (typeof ev.data === "string") {
      const m = JSON.parse(ev.data);
      if (m.op === "serverInfo") {
        const sec = (m.metadata && m.metadata.dds_security) || "";
        $("insecure").textContent = sec.startsWith("off") ? "INSECURE: DDS Security off" : "";
        return;
      }
      if (m.op !== "advertise") return;
      const subs = [];
      for (const ch of m.channels) {
        const draw = { "/pivot/scene": drawScene, "/pivot/view": drawView, "/pivot/terrain": drawTerrain }[ch.topic] ?? null;
        if (!draw) continue;
        const id = nextSub++;
        handlers.set(id, draw);
        subs.push({ id, channelId: ch.id });
      }
      if (subs.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
      return;
    }
    const d = new DataView(ev.data);
    if (d.getUint8(0) !== 1) return;
    const draw = handlers.get(d.getUint32(1, true));
    if (draw) draw(JSON.parse(new TextDecoder().decode(new Uint8Array(ev.data, 13))));
  };
}
connect();

// ---- the timeline of a played recording (pivot view FILE.mcap: GET/POST /playback) ----
// Live, /playback answers 404 and the timeline stays hidden.
let timeline = null, dragging = false;
async function playback(command) {
  const r = await fetch("/playback", command ? { method: "POST", body: command } : {});
  const s = await r.json();
  if (!r.ok) throw new Error(s.error || r.statusText);
  return s;
}
function showTimeline(s) {
  timeline = s;
  $("timeline").hidden = false;
  $("scrub").max = s.duration_s;
  if (!dragging) $("scrub").value = s.position_s;
  $("pos").textContent = `${s.position_s.toFixed(3)} / ${s.duration_s.toFixed(1)} s`;
  $("playpause").textContent = s.paused ? "play" : "pause";
}
const command = (c) => playback(c).then(showTimeline).catch((e) => ($("pos").textContent = e.message));
async function pollTimeline() {
  try {
    showTimeline(await playback());
  } catch {
    return;  // live: no timeline
  }
  setTimeout(pollTimeline, 200);
}
$("playpause").onclick = () => command(timeline && timeline.paused ? "play" : "pause");
$("back").onclick = () => command("step -1");
$("fwd").onclick = () => command("step 1");
$("rate").onchange = () => command(`speed ${$("rate").value}`);
$("scrub").oninput = () => (dragging = true);
$("scrub").onchange = () => { dragging = false; command(`seek ${$("scrub").value}`); };
window.addEventListener("keydown", (e) => {
  if (!timeline) return;
  if (e.key === " ") command(timeline.paused ? "play" : "pause"), e.preventDefault();
  if (e.key === "ArrowLeft") command("step -1");
  if (e.key === "ArrowRight") command("step 1");
});
pollTimeline();
