// The page's viewer (tools/view/README.md): reads the data block the program wrote and draws it
// with three.js. window.tangentView is what the browser tests read back (objects, links, frame,
// the touching rows) and drive (select, setFrame, setView).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('tangent-data').textContent);
const api = (window.tangentView = { kind: data.kind, ready: false, objects: [], boxes: [], links: [], frame: 0, frames: 0 });

// ---- decoding: float32 / uint32 little-endian arrays in base64
function bytes(b64) {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}
const f32 = (b64) => new Float32Array(bytes(b64).buffer);
const u32 = (b64) => new Uint32Array(bytes(b64).buffer);
const fmt = (v, digits = 3) => (v === null || v === undefined ? '–' : Number(v).toFixed(digits));
const esc = (s) => String(s).replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]);

// a rotation (row-major 3x3) and translation, or a row-major 4x4 / 3x4 array at `offset`, as Matrix4
function pose(R, t) {
  const m = new THREE.Matrix4();
  m.set(R[0], R[1], R[2], t[0], R[3], R[4], R[5], t[1], R[6], R[7], R[8], t[2], 0, 0, 0, 1);
  return m;
}
function matrix4(a, offset = 0) {
  const m = new THREE.Matrix4();
  const e = (r, c) => a[offset + r * 4 + c];
  m.set(e(0, 0), e(0, 1), e(0, 2), e(0, 3), e(1, 0), e(1, 1), e(1, 2), e(1, 3), e(2, 0), e(2, 1), e(2, 2), e(2, 3),
    0, 0, 0, 1);
  return m;
}

// ---- the 3D view
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // the robot base frame: z up
const container = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);  // the same pixels on every screen: screenshots compare
container.appendChild(renderer.domElement);
const world = new THREE.Scene();
world.background = new THREE.Color(0xf4f5f7);
world.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1.5, -2, 3);
world.add(sun);
const camera = new THREE.PerspectiveCamera(40, 1, 0.005, 50);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', render);
const content = new THREE.Box3();  // what the initial view frames

function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  render();
  drawPlots();
}
function render() {
  renderer.render(world, camera);
}
// a fixed view from the front right, above: the same picture every time the page opens
function frameView(azimuth_deg = -55, elevation_deg = 28, zoom = 1) {
  const center = content.getCenter(new THREE.Vector3());
  const radius = Math.max(0.2, content.getSize(new THREE.Vector3()).length() / 2);
  const a = (azimuth_deg * Math.PI) / 180, e = (elevation_deg * Math.PI) / 180;
  const dir = new THREE.Vector3(Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e));
  const distance = (radius / Math.sin((camera.fov * Math.PI) / 360)) * 1.05 / zoom;
  camera.position.copy(center).addScaledVector(dir, distance);
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
  render();
}
api.setView = (azimuth_deg, elevation_deg, zoom) => frameView(azimuth_deg, elevation_deg, zoom);
// the page pixel (client coordinates) a base-frame point is drawn at: where a test clicks
api.screenOf = (point) => {
  const v = new THREE.Vector3(...point).project(camera);
  const rect = renderer.domElement.getBoundingClientRect();
  return [rect.left + ((v.x + 1) / 2) * rect.width, rect.top + ((1 - v.y) / 2) * rect.height];
};

function label(text, position, color = '#1d2330') {
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  ctx.font = '28px DejaVu Sans, Helvetica, sans-serif';
  canvas.width = Math.ceil(ctx.measureText(text).width) + 12;
  canvas.height = 40;
  ctx.font = '28px DejaVu Sans, Helvetica, sans-serif';
  ctx.fillStyle = 'rgba(255,255,255,0.8)';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = color;
  ctx.fillText(text, 6, 29);
  const texture = new THREE.CanvasTexture(canvas);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthTest: false, sizeAttenuation: false }));
  sprite.scale.set((0.035 * canvas.width) / canvas.height, 0.035, 1);
  sprite.position.copy(position);
  sprite.renderOrder = 10;
  return sprite;
}

// box edges in the style of how the box was made: points solid, points+silhouette dashed, hull
// red with translucent faces (a hull is a conservative bound, not a fit)
const METHOD_STYLE = {
  points: { dashed: false, color: null, faces: 0.05, label: 'from depth points' },
  'points+silhouette': { dashed: true, color: null, faces: 0.05, label: 'points grown to cover the masks' },
  hull: { dashed: false, color: 0xd62728, faces: 0.18, label: 'visual hull of the masks (no usable depth)' },
  given: { dashed: false, color: 0x555555, faces: 0.08, label: 'given in the constraint set' },
};
function boxObject(b, color) {
  const style = METHOD_STYLE[b.method] || METHOD_STYLE.given;
  const group = new THREE.Group();
  group.matrixAutoUpdate = false;
  group.matrix.copy(pose(b.R, b.center));
  const geometry = new THREE.BoxGeometry(b.size[0], b.size[1], b.size[2]);
  const edgeColor = new THREE.Color(style.color ?? color);
  if (style.color === null) edgeColor.multiplyScalar(0.6);  // darker than the object's points
  const lineMaterial = style.dashed
    ? new THREE.LineDashedMaterial({ color: edgeColor, dashSize: 0.012, gapSize: 0.008 })
    : new THREE.LineBasicMaterial({ color: edgeColor });
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), lineMaterial);
  if (style.dashed) edges.computeLineDistances();
  const faces = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: edgeColor, transparent: true,
    opacity: style.faces, depthWrite: false, side: THREE.DoubleSide }));
  group.add(edges, faces);
  group.userData = { edges, faces, baseColor: edgeColor.clone(), baseOpacity: style.faces };
  return group;
}
function highlight(group, on, color = 0xc0392b) {
  if (!group) return;
  const { edges, faces, baseColor, baseOpacity } = group.userData;
  edges.material.color.set(on ? color : baseColor);
  faces.material.color.set(on ? color : baseColor);
  faces.material.opacity = on ? Math.max(0.25, baseOpacity) : baseOpacity;
}
function planePatch(p, center, size) {
  const n = new THREE.Vector3(...p.normal);
  const mesh = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
    new THREE.MeshStandardMaterial({ color: 0xb9bec8, transparent: true, opacity: 0.55, side: THREE.DoubleSide, depthWrite: false }));
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
  // the plane's point nearest `center`
  const c = new THREE.Vector3(...center);
  mesh.position.copy(c).addScaledVector(n, p.offset - n.dot(c));
  const grid = new THREE.GridHelper(size, Math.round(size / 0.1), 0x8d94a0, 0xa7adb7);
  grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), n);
  grid.position.copy(mesh.position).addScaledVector(n, 0.0005);
  const group = new THREE.Group();
  group.add(mesh, grid);
  group.userData = { patch: mesh, baseColor: new THREE.Color(0xb9bec8) };
  return group;
}
function workspaceBox(w) {
  const size = w.max.map((v, i) => v - w.min[i]);
  const center = w.max.map((v, i) => (v + w.min[i]) / 2);
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(...size)),
    new THREE.LineDashedMaterial({ color: 0x2e7d32, dashSize: 0.03, gapSize: 0.02 }));
  edges.computeLineDistances();
  edges.position.set(...center);
  return edges;
}

const panel = { title: document.getElementById('title'), info: document.getElementById('info'), legend: document.getElementById('legend') };
panel.title.textContent = data.title;
function warningsHtml(list) {
  return list && list.length ? '<h2>warnings</h2>' + list.map((w) => `<div class="warn">${esc(w)}</div>`).join('') : '';
}

// ---- constraint sets (robot and replay pages)
const constraintObjects = {};  // name -> group, for highlighting rows
function addConstraints(c, around) {
  if (!c) return;
  for (const p of c.planes) {
    const g = planePatch(p, around, 1.6);
    world.add(g);
    constraintObjects[p.name] = g;
  }
  for (const b of c.boxes) {
    const g = boxObject(b, 0x6b7280);
    world.add(g);
    constraintObjects[b.name] = g;
    content.expandByPoint(new THREE.Vector3(...b.center));
  }
  if (c.workspace) world.add(workspaceBox(c.workspace));
}

// ---- robots: link meshes and translucent spheres, each link a group placed by its pose
const linkGroups = [];
function addRobot(robot, poseOf) {
  const palette = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac];
  const sphereGeometry = new THREE.SphereGeometry(1, 24, 16);
  robot.links.forEach((link, i) => {
    const group = new THREE.Group();
    group.matrixAutoUpdate = false;
    group.matrix.copy(poseOf(i));
    group.userData = { link, spheres: [] };
    const positions = f32(link.positions);
    const indices = u32(link.indices);
    link.triangles = indices.length / 3;  // decoded once, shown on hover
    if (positions.length) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      geometry.setIndex(new THREE.BufferAttribute(indices, 1));
      geometry.computeVertexNormals();
      const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0xd7dae0, roughness: 0.75, metalness: 0.05 }));
      mesh.userData.link = link;
      group.add(mesh);
    }
    const color = palette[i % palette.length];
    link.spheres.forEach((s, k) => {
      const sphere = new THREE.Mesh(sphereGeometry, new THREE.MeshStandardMaterial({ color, transparent: true, opacity: 0.3,
        depthWrite: false, roughness: 0.6 }));
      sphere.position.set(s[0], s[1], s[2]);
      sphere.scale.setScalar(s[3]);
      sphere.userData = { link, sphere: k, color };
      group.add(sphere);
      group.userData.spheres.push(sphere);
    });
    world.add(group);
    linkGroups.push(group);
    group.updateMatrixWorld(true);
    content.expandByObject(group);
  });
  api.links = robot.links.map((l) => l.name);
  // a point on the link: its first sphere's centre (else the link origin), in the base frame
  api.linkPoint = (name) => {
    const g = linkGroups.find((x) => x.userData.link.name === name);
    if (!g) return null;
    const s = g.userData.link.spheres[0];
    return new THREE.Vector3(...(s ? s.slice(0, 3) : [0, 0, 0])).applyMatrix4(g.matrix).toArray();
  };
  api.linkPose = (name) => {
    const g = linkGroups.find((x) => x.userData.link.name === name);
    return g ? Array.from(g.matrix.elements) : null;
  };
}
function linkHtml(link) {
  const s = link.stats;
  let html = `<h2>link</h2><table><tr><td>name</td><td>${esc(link.name)}</td></tr><tr><td>spheres</td><td>${link.spheres.length}</td></tr>`;
  html += `<tr><td>triangles</td><td>${link.triangles}</td></tr>`;
  if (s) {
    html += `<tr><td>coverage</td><td>${fmt(100 * s.coverage, 2)} % of surface samples</td></tr>`;
    html += `<tr><td>largest gap</td><td>${fmt(1000 * s.max_gap_m, 2)} mm</td></tr>`;
    html += `<tr><td>excess</td><td>${fmt(s.excess, 2)} × the mesh volume</td></tr>`;
  }
  return html + '</table>';
}

// ---- picking: click (scene objects) and hover (links)
const raycaster = new THREE.Raycaster();
raycaster.params.Points.threshold = 0.006;
function pick(event, candidates) {
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  return raycaster.intersectObjects(candidates, true)[0] || null;
}

// ---- the scene page
function sceneView() {
  const objects = data.objects;
  const groups = {};
  const pickable = [];
  for (const o of objects) {
    const color = new THREE.Color(...o.color);
    const group = new THREE.Group();
    const positions = f32(o.points);
    if (positions.length) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      const points = new THREE.Points(geometry, new THREE.PointsMaterial({ color, size: 0.003, sizeAttenuation: true }));
      points.userData.object = o;
      group.add(points);
      pickable.push(points);
      geometry.computeBoundingBox();
      content.union(geometry.boundingBox);
    }
    if (o.box) {
      const box = boxObject(o.box, color);
      box.userData.faces.userData.object = o;
      pickable.push(box.userData.faces);
      group.add(box);
      group.userData.box = box;
    }
    world.add(group);
    groups[o.name] = group;
  }
  if (data.table) world.add(planePatch(data.table, data.table.center, data.table.size));
  if (data.constraints && data.constraints.workspace) world.add(workspaceBox(data.constraints.workspace));
  for (const cam of data.cameras) {
    const T = cam.T, K = cam.K;
    const origin = new THREE.Vector3(T[3], T[7], T[11]);
    const d = 0.12;
    const corner = (u, v) => {
      const x = ((u - K[2]) / K[0]) * d, y = ((v - K[5]) / K[4]) * d;
      return new THREE.Vector3(T[0] * x + T[1] * y + T[2] * d + T[3], T[4] * x + T[5] * y + T[6] * d + T[7], T[8] * x + T[9] * y + T[10] * d + T[11]);
    };
    const c = [corner(0, 0), corner(cam.width, 0), corner(cam.width, cam.height), corner(0, cam.height)];
    const pts = [];
    for (let i = 0; i < 4; ++i) pts.push(origin, c[i], c[i], c[(i + 1) % 4]);
    world.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0x1f3b73 })));
    world.add(label(cam.name, origin, '#1f3b73'));
  }
  // the legend: objects (click to select) and box styles
  let legend = '<h2>objects</h2>';
  for (const o of objects) {
    const rgb = o.color.map((v) => Math.round(255 * v)).join(',');
    legend += `<div class="item" data-name="${esc(o.name)}"><span class="swatch" style="background:rgb(${rgb})"></span>${esc(o.name)} <span style="color:#5b6474">(${esc(o.role)}${o.box ? ', ' + esc(o.box.method) : ', no box'})</span></div>`;
  }
  legend += '<h2>boxes</h2>';
  for (const [method, s] of Object.entries(METHOD_STYLE))
    if (method !== 'given') legend += `<div>${s.dashed ? '┄┄' : '──'} <b style="color:${s.color ? '#d62728' : 'inherit'}">${method}</b>: ${s.label}</div>`;
  legend += warningsHtml(data.warnings);
  panel.legend.innerHTML = legend;
  panel.info.innerHTML = '<div>Click an object (or its name) for its summary row.</div>';
  let selected = null;
  api.select = (name) => {
    const o = objects.find((x) => x.name === name);
    if (!o) return false;
    if (selected) highlight(groups[selected].userData.box, false);
    selected = name;
    highlight(groups[name].userData.box, true, 0x1565c0);
    for (const el of panel.legend.querySelectorAll('.item')) el.classList.toggle('selected', el.dataset.name === name);
    const s = o.summary;
    let html = `<h2>${esc(o.name)}</h2><table><tr><td>id</td><td>${o.id}</td></tr><tr><td>role</td><td>${esc(o.role)}</td></tr>`;
    html += `<tr><td>points</td><td>${s.points} (${s.raw_points} fused)</td></tr><tr><td>views</td><td>${s.views} of ${s.cameras_seeing} seeing it</td></tr>`;
    html += `<tr><td>mask pixels</td><td>${s.mask_pixels}</td></tr><tr><td>valid depth</td><td>${fmt(100 * s.valid_depth_share, 1)} %</td></tr>`;
    html += `<tr><td>consistent depth</td><td>${fmt(100 * s.consistent_depth_share, 1)} %</td></tr>`;
    if (s.method) {
      html += `<tr><td>box</td><td>${esc(s.method)}</td></tr><tr><td>size</td><td>${s.size_m.map((v) => fmt(1000 * v, 1)).join(' × ')} mm</td></tr>`;
      html += `<tr><td>completed</td><td>${s.completed ? 'down to the table' : 'no'}</td></tr><tr><td>silhouette growth</td><td>${fmt(1000 * s.silhouette_growth_m, 1)} mm</td></tr>`;
    } else {
      html += `<tr><td>box</td><td>none (${esc(o.role)})</td></tr>`;
    }
    html += `<tr><td>margin</td><td>${fmt(1000 * s.margin, 1)} mm</td></tr></table>` + warningsHtml(s.warnings);
    panel.info.innerHTML = html;
    api.selected = name;
    render();
    return true;
  };
  panel.legend.addEventListener('click', (e) => {
    const item = e.target.closest('.item');
    if (item) api.select(item.dataset.name);
  });
  renderer.domElement.addEventListener('click', (e) => {
    const hit = pick(e, pickable);
    if (hit) api.select(hit.object.userData.object.name);
  });
  api.objects = objects.map((o) => o.name);
  api.boxCenter = (name) => {
    const o = objects.find((x) => x.name === name);
    return o && o.box ? o.box.center : null;
  };
  api.boxes = objects.filter((o) => o.box).map((o) => ({ name: o.name, method: o.box.method }));
  api.cameras = data.cameras.map((c) => c.name);
}

// ---- the robot page
function robotView() {
  const robot = data.robot;
  addRobot(robot, (i) => matrix4(robot.poses[i]));
  const table = new THREE.GridHelper(2, 20, 0x9aa1ad, 0xc4c9d1);
  table.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1));
  world.add(table);
  world.add(new THREE.AxesHelper(0.2));
  let legend = `<h2>${esc(robot.name)}</h2><div>${robot.spheres_total} spheres on ${robot.links.filter((l) => l.spheres.length).length} links, tolerance ${fmt(1000 * robot.tolerance_m, 1)} mm</div>`;
  legend += `<div>q = [${robot.q.map((v) => fmt(v, 3)).join(', ')}]</div><h2>links</h2>`;
  for (const l of robot.links)
    legend += `<div class="item" data-name="${esc(l.name)}">${esc(l.name)}: ${l.spheres.length} spheres${l.stats ? `, ${fmt(100 * l.stats.coverage, 1)} % covered, excess ${fmt(l.stats.excess, 2)}` : ''}</div>`;
  panel.legend.innerHTML = legend + warningsHtml(data.warnings);
  panel.info.innerHTML = '<div>Hover a link for its coverage.</div>';
  const showLink = (name) => {
    const l = robot.links.find((x) => x.name === name);
    if (!l) return false;
    panel.info.innerHTML = linkHtml(l);
    for (const g of linkGroups)
      for (const s of g.userData.spheres) s.material.opacity = g.userData.link.name === name ? 0.55 : 0.3;
    for (const el of panel.legend.querySelectorAll('.item')) el.classList.toggle('selected', el.dataset.name === name);
    api.hovered = name;
    render();
    return true;
  };
  api.select = showLink;
  renderer.domElement.addEventListener('pointermove', (e) => {
    const hit = pick(e, linkGroups);
    if (hit && hit.object.userData.link && hit.object.userData.link.name !== api.hovered) showLink(hit.object.userData.link.name);
  });
  panel.legend.addEventListener('mouseover', (e) => {
    const item = e.target.closest('.item');
    if (item) showLink(item.dataset.name);
  });
}

// ---- the replay page
const STATUS_COLOR = { ok: '#59a14f', scaled: '#edc948', infeasible: '#f28e2b', invalid: '#7f7f7f', stale: '#b07aa1' };
let plot = null;
function replayView() {
  const robot = data.robot, r = data.replay;
  const t = f32(r.t), poses = f32(r.poses), a = f32(r.dq_policy), dq = f32(r.dq_safe), kmax = f32(r.k_max);
  const frames = t.length, L = robot.links.length, n = r.dof;
  const ks = r.rows.map((row) => f32(row.k));
  addRobot(robot, (i) => matrix4(poses, i * 12));
  addConstraints(data.constraints, [0.4, 0, 0]);
  world.add(new THREE.AxesHelper(0.15));
  document.getElementById('timeline').hidden = false;
  const slider = document.getElementById('slider');
  slider.max = String(frames - 1);
  const timeLabel = document.getElementById('time');
  const playButton = document.getElementById('play');
  panel.legend.innerHTML = `<div>${r.steps} steps${r.stride > 1 ? `, every ${r.stride}th shown` : ''}; ${r.rows_touched} of ${r.rows_total} rows touch (k &gt; −τ, τ = ${r.tau}) at some step, the ${r.rows.length} closest plotted</div>` +
    '<h2>status</h2>' + Object.entries(STATUS_COLOR).map(([s, c]) => `<span class="swatch" style="background:${c}"></span>${s} `).join('') +
    warningsHtml(data.warnings);
  const touchingAt = (f) => r.rows.map((row, i) => ({ row, k: ks[i][f] })).filter((x) => x.k > -r.tau).sort((x, y) => y.k - x.k);
  let lit = [];
  api.frames = frames;
  api.setFrame = (f) => {
    f = Math.max(0, Math.min(frames - 1, Math.round(f)));
    api.frame = f;
    slider.value = String(f);
    linkGroups.forEach((g, i) => g.matrix.copy(matrix4(poses, (f * L + i) * 12)));
    // unlight, then light the touching rows' spheres and objects
    for (const x of lit) x();
    lit = [];
    const touching = touchingAt(f);
    for (const { row } of touching) {
      for (const [linkName, k] of [[row.link, row.sphere], [row.other_link, row.other_sphere]]) {
        const g = linkGroups.find((x) => x.userData.link.name === linkName);
        const s = g && k >= 0 ? g.userData.spheres[k] : null;
        if (s) {
          s.material.color.set(0xd62728);
          s.material.opacity = 0.75;
          lit.push(() => { s.material.color.set(s.userData.color); s.material.opacity = 0.3; });
        }
      }
      const o = constraintObjects[row.object];
      if (o && o.userData.edges) {
        highlight(o, true);
        lit.push(() => highlight(o, false));
      } else if (o && o.userData.patch) {
        o.userData.patch.material.color.set(0xe7a1a1);
        lit.push(() => o.userData.patch.material.color.copy(o.userData.baseColor));
      }
    }
    api.touching = touching.map((x) => x.row.name);
    const status = r.status[f] || '–';
    timeLabel.innerHTML = `t = ${fmt(t[f], 3)} s · step ${f * r.stride} · <b style="color:${STATUS_COLOR[status] || '#1d2330'}">${esc(status)}</b> · k_max ${fmt(1000 * kmax[f], 2)} mm`;
    panel.info.innerHTML = '<h2>touching now</h2>' + (touching.length
      ? touching.slice(0, 16).map((x) => `<div class="touch">${fmt(1000 * x.k, 2)} ${x.row.type === 'joint_limit' ? 'mrad' : 'mm'} · ${esc(x.row.name)}</div>`).join('')
      : '<div>none</div>');
    render();
    drawPlots();
  };
  slider.addEventListener('input', () => api.setFrame(Number(slider.value)));
  let playing = false, last = 0;
  const tick = (now) => {
    if (!playing) return;
    const elapsed = (now - last) / 1000;
    if (elapsed > 0) {
      // real time: the frame whose t is the current one plus the wall time since the last draw
      let f = api.frame;
      const target = t[f] + elapsed;
      while (f < frames - 1 && t[f + 1] <= target) ++f;
      if (f === frames - 1) {
        playing = false;
        playButton.textContent = '▶ play';
      }
      if (f !== api.frame) {
        last = now;
        api.setFrame(f);
      }
    }
    requestAnimationFrame(tick);
  };
  api.play = (on) => {
    playing = on;
    playButton.textContent = on ? '❚❚ pause' : '▶ play';
    if (on) {
      if (api.frame >= frames - 1) api.setFrame(0);
      last = performance.now();
      requestAnimationFrame(tick);
    }
  };
  playButton.addEventListener('click', () => api.play(!playing));

  // the plots: joint velocities (policy dashed, safe solid), the touching rows' k, the status band
  const canvas = document.getElementById('plot');
  const colors = ['#4e79a7', '#f28e2b', '#59a14f', '#e15759', '#76b7b2', '#b07aa1', '#9c755f', '#ff9da7'];
  plot = () => {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (!w || !h) return;
    canvas.width = w;
    canvas.height = h;
    const ctx = canvas.getContext('2d');
    ctx.clearRect(0, 0, w, h);
    ctx.font = '11px DejaVu Sans, Helvetica, sans-serif';
    const left = 56, right = 8, band = 14;
    const x = (f) => left + ((w - left - right) * f) / Math.max(1, frames - 1);
    const panels = [{ top: 2, height: (h - band - 14) * 0.5 }, { top: 2 + (h - band - 14) * 0.5 + 6, height: (h - band - 14) * 0.5 - 6 }];
    const series = (p, get, count, lo, hi, style) => {
      const y = (v) => p.top + p.height - ((v - lo) / (hi - lo || 1)) * p.height;
      for (let j = 0; j < count; ++j) {
        ctx.beginPath();
        ctx.strokeStyle = style.color(j);
        ctx.setLineDash(style.dash || []);
        ctx.lineWidth = style.width || 1;
        for (let f = 0; f < frames; ++f) (f ? ctx.lineTo : ctx.moveTo).call(ctx, x(f), y(get(j, f)));
        ctx.stroke();
      }
      ctx.setLineDash([]);
      return y;
    };
    const frameAxes = (p, lo, hi, title, unit) => {
      ctx.strokeStyle = '#d8dce3';
      ctx.strokeRect(left, p.top, w - left - right, p.height);
      ctx.fillStyle = '#5b6474';
      ctx.fillText(title, left + 4, p.top + 11);
      ctx.fillText(`${fmt(hi, 2)} ${unit}`, 2, p.top + 9);
      ctx.fillText(`${fmt(lo, 2)} ${unit}`, 2, p.top + p.height);
    };
    // joint velocities
    let lo = 0, hi = 0;
    for (let i = 0; i < frames * n; ++i) {
      lo = Math.min(lo, a[i], dq[i]);
      hi = Math.max(hi, a[i], dq[i]);
    }
    frameAxes(panels[0], lo, hi, 'joint velocity: policy (dashed) and safe (solid)', 'rad/s');
    if (r.has_policy) series(panels[0], (j, f) => a[f * n + j], n, lo, hi, { color: (j) => colors[j % colors.length], dash: [4, 3] });
    if (r.has_safe) series(panels[0], (j, f) => dq[f * n + j], n, lo, hi, { color: (j) => colors[j % colors.length], width: 1.5 });
    // constraint values of the touching rows (mm), 0 = the boundary
    lo = -0.05;
    hi = 0.005;
    for (const k of ks) for (let f = 0; f < frames; ++f) hi = Math.max(hi, k[f]);
    frameAxes(panels[1], lo * 1000, hi * 1000, `k of the ${r.rows_touched ? 'touching' : 'closest'} rows (0: on the boundary; joint limits in mrad)`, 'mm');
    const clip = (v) => Math.max(lo, Math.min(hi, v));
    const y = series(panels[1], (j, f) => clip(ks[j][f]), ks.length, lo, hi, { color: (j) => colors[j % colors.length] });
    ctx.strokeStyle = '#c0392b';
    ctx.beginPath();
    ctx.moveTo(left, y(0));
    ctx.lineTo(w - right, y(0));
    ctx.stroke();
    // status band
    const top = h - band - 2;
    for (let f = 0; f < frames; ++f) {
      ctx.fillStyle = STATUS_COLOR[r.status[f]] || '#d8dce3';
      ctx.fillRect(x(f), top, Math.max(1, x(f + 1) - x(f)), band);
    }
    ctx.fillStyle = '#5b6474';
    ctx.fillText('status', 2, top + 11);
    // the current step
    ctx.strokeStyle = '#1d2330';
    ctx.beginPath();
    ctx.moveTo(x(api.frame), 0);
    ctx.lineTo(x(api.frame), h);
    ctx.stroke();
  };
  canvas.addEventListener('click', (e) => {
    const rect = canvas.getBoundingClientRect();
    api.setFrame(((e.clientX - rect.left - 56) / (rect.width - 64)) * (frames - 1));
  });
  api.setFrame(0);
}
function drawPlots() {
  if (plot) plot();
}

try {
  if (data.kind === 'scene') sceneView();
  else if (data.kind === 'robot') robotView();
  else if (data.kind === 'replay') replayView();
  else throw new Error(`unknown page kind ${data.kind}`);
  window.addEventListener('resize', resize);
  resize();
  frameView();
  api.ready = true;
} catch (error) {
  console.error(error);
  panel.info.innerHTML = `<div class="warn">${esc(error.message)}</div>`;
  throw error;
}
