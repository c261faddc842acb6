// The poegrasp grasp viewer: reads the scene JSON inlined by `poegrasp view` (#poegrasp-scene)
// and shows the cloud, the object mesh, the hand at each ranked grasp (link poses computed by
// the C++ side with forward kinematics), the approach path and query-density samples.
// World frame: z up, metres. Poses are [x, y, z, qw, qx, qy, qz].
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const COLORS = { hand: 0x466ec8, ghost: 0xafbee1, cloud: 0x282828, mesh: 0xcdaa78, path: 0xdc2828, density: 0x2ca02c };

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function setPose(obj, p) {
  obj.position.set(p[0], p[1], p[2]);
  obj.quaternion.set(p[4], p[5], p[6], p[3]);  // three.js takes (x, y, z, w)
}

function pieceGeometry(piece) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(piece.vertices, 3));
  g.setIndex(piece.triangles);
  const flat = g.toNonIndexed();  // flat shading: each face its own normal
  flat.computeVertexNormals();
  return flat;
}

function buildHand(hand, material) {
  const group = new THREE.Group();
  const links = hand.links.map((link) => {
    const g = new THREE.Group();
    g.name = link.name;
    for (const piece of link.pieces) g.add(new THREE.Mesh(pieceGeometry(piece), material));
    group.add(g);
    return g;
  });
  return { group, links };
}

function placeHand(hand, poses) {
  poses.forEach((p, i) => setPose(hand.links[i], p));
}

function fmt(v) {
  return v === null || v === undefined ? 'n/a' : Number(v).toFixed(2);
}

function main() {
  const sceneEl = document.getElementById('poegrasp-scene');
  const data = JSON.parse(sceneEl.textContent);
  const root = document.getElementById('poegrasp-view');

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(root.clientWidth, root.clientHeight);
  renderer.setClearColor(0xffffff, 1);
  root.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(-1, -0.6, 2);
  scene.add(sun);

  const camera = new THREE.PerspectiveCamera(40, root.clientWidth / root.clientHeight, 0.005, 50);
  camera.up.set(0, 0, 1);

  // Cloud.
  const cloudGeom = new THREE.BufferGeometry();
  cloudGeom.setAttribute('position', new THREE.Float32BufferAttribute(data.cloud.points, 3));
  const cloud = new THREE.Points(cloudGeom, new THREE.PointsMaterial({ color: COLORS.cloud, size: 0.002 }));
  scene.add(cloud);

  // Mesh.
  let mesh = null;
  if (data.mesh) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(data.mesh.vertices, 3));
    g.setIndex(data.mesh.triangles);
    g.computeVertexNormals();
    mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: COLORS.mesh, transparent: true, opacity: 0.8, side: THREE.DoubleSide }));
    scene.add(mesh);
  }

  // Table: a grid at z = 0.
  const grid = new THREE.GridHelper(1.0, 20, 0xbbbbbb, 0xdddddd);
  grid.rotation.x = Math.PI / 2;
  scene.add(grid);

  // Hands: the grasp, and a ghost at the pre-grasp.
  const hand = buildHand(data.hand, new THREE.MeshLambertMaterial({ color: COLORS.hand }));
  const ghost = buildHand(data.hand, new THREE.MeshLambertMaterial({ color: COLORS.ghost, transparent: true, opacity: 0.45, depthWrite: false }));
  scene.add(hand.group, ghost.group);

  const pathMaterial = new THREE.LineBasicMaterial({ color: COLORS.path });
  let pathLine = null;

  // Density samples: a short segment along each sampled link pose's z axis, and its origin.
  const densityGroup = new THREE.Group();
  scene.add(densityGroup);

  // Frame the scene.
  const box = new THREE.Box3();
  box.expandByObject(cloud);
  if (mesh) box.expandByObject(mesh);
  if (box.isEmpty()) box.set(new THREE.Vector3(-0.1, -0.1, 0), new THREE.Vector3(0.1, 0.1, 0.2));
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() * 0.5, 0.05) * 2.2;
  camera.position.copy(centre).add(new THREE.Vector3(-1, -1, 0.9).normalize().multiplyScalar(radius / Math.sin((40 * Math.PI) / 360)));
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  // Panel.
  const panel = el('div', { id: 'poegrasp-panel', style: 'position:absolute;top:8px;left:8px;background:rgba(255,255,255,0.92);border:1px solid #ccc;border-radius:6px;padding:8px 10px;max-width:360px' });
  panel.append(el('div', { style: 'font-weight:600;margin-bottom:4px' }, data.title || 'poegrasp grasps'));
  const info = el('div', { id: 'poegrasp-info' });
  panel.append(info);
  const buttons = el('div', { style: 'margin-top:6px' });
  const prevB = el('button', { id: 'poegrasp-prev', title: 'previous grasp (left arrow)' }, '\u25c0 prev');
  const nextB = el('button', { id: 'poegrasp-next', title: 'next grasp (right arrow)' }, 'next \u25b6');
  const playB = el('button', { id: 'poegrasp-play', title: 'play the approach (space)' }, 'play approach');
  buttons.append(prevB, nextB, playB);
  panel.append(buttons);
  const toggles = el('div', { style: 'margin-top:6px' });
  function toggle(name, obj, on) {
    const label = el('label', { style: 'margin-right:8px' });
    const box = el('input', { type: 'checkbox', id: 'poegrasp-toggle-' + name });
    box.checked = on;
    box.addEventListener('change', () => { obj.visible = box.checked; });
    obj.visible = on;
    label.append(box, document.createTextNode(' ' + name));
    toggles.append(label);
  }
  toggle('cloud', cloud, true);
  if (mesh) toggle('mesh', mesh, true);
  toggle('ghost', ghost.group, true);
  toggle('densities', densityGroup, false);
  panel.append(toggles);
  panel.append(el('div', { style: 'margin-top:4px;color:#666;font-size:11px' }, 'drag: orbit, wheel: zoom, right-drag: pan; \u2190/\u2192 grasps, space: approach'));
  document.body.append(panel);

  const state = { index: 0, playing: false, t0: 0 };
  const count = data.grasps.length;

  function showDensities(type) {
    densityGroup.clear();
    const pts = [];
    const segs = [];
    const v = new THREE.Vector3(), z = new THREE.Vector3();
    const q = new THREE.Quaternion();
    for (const d of data.densities) {
      if (d.type !== type) continue;
      for (const p of d.poses) {
        v.set(p[0], p[1], p[2]);
        q.set(p[4], p[5], p[6], p[3]);
        z.set(0, 0, 0.008).applyQuaternion(q).add(v);
        pts.push(v.x, v.y, v.z);
        segs.push(v.x, v.y, v.z, z.x, z.y, z.z);
      }
    }
    const pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    densityGroup.add(new THREE.Points(pg, new THREE.PointsMaterial({ color: COLORS.density, size: 0.003 })));
    const lg = new THREE.BufferGeometry();
    lg.setAttribute('position', new THREE.Float32BufferAttribute(segs, 3));
    densityGroup.add(new THREE.LineSegments(lg, new THREE.LineBasicMaterial({ color: COLORS.density })));
  }

  function show(i) {
    if (count === 0) {
      info.textContent = 'no grasps in the file';
      hand.group.visible = ghost.group.visible = false;
      return;
    }
    state.index = ((i % count) + count) % count;
    state.playing = false;
    const g = data.grasps[state.index];
    placeHand(hand, g.links);
    if (g.approach.length > 0) placeHand(ghost, g.approach[0].links);
    if (pathLine) scene.remove(pathLine);
    const pts = g.approach.map((w) => new THREE.Vector3(w.wrist[0], w.wrist[1], w.wrist[2]));
    pathLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), pathMaterial);
    scene.add(pathLine);
    showDensities(g.type);
    const t = g.terms;
    info.innerHTML = '';
    info.append(el('div', { id: 'poegrasp-grasp' }, `grasp ${g.rank} of ${count}: ${g.type}`));
    const table = el('table', { style: 'border-collapse:collapse;font-size:12px' });
    const rows = [
      ['log ||L|| (Eq. 26)', t.log_normalised],
      ['log L (Eq. 23)', t.log_likelihood],
      ['contact log L_Q', t.log_contact],
      ['configuration log L_C', t.log_configuration],
      ['collision log L_W', t.log_collision],
    ];
    for (const [k, v] of rows) {
      const tr = el('tr');
      tr.append(el('td', { style: 'padding-right:10px' }, k), el('td', { style: 'text-align:right' }, fmt(v)));
      table.append(tr);
    }
    info.append(table);
    if (g.table_collision) info.append(el('div', { style: 'color:#c00' }, 'collides with the table'));
  }

  function play() {
    const g = data.grasps[state.index];
    if (!g || g.approach.length < 2) return;
    state.playing = true;
    state.t0 = performance.now();
  }

  // Interpolates link poses between waypoints (positions linearly, rotations by slerp).
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function animateApproach(now) {
    const g = data.grasps[state.index];
    const n = g.approach.length;
    const seconds = 0.8 * (n - 1);
    const u = Math.min(1, (now - state.t0) / 1000 / seconds) * (n - 1);
    const k = Math.min(n - 2, Math.floor(u));
    const f = u - k;
    const A = g.approach[k].links, B = g.approach[k + 1].links;
    A.forEach((a, i) => {
      const b = B[i];
      hand.links[i].position.set(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]));
      qa.set(a[4], a[5], a[6], a[3]);
      qb.set(b[4], b[5], b[6], b[3]);
      hand.links[i].quaternion.slerpQuaternions(qa, qb, f);
    });
    if (u >= n - 1) { state.playing = false; placeHand(hand, g.links); }
  }

  prevB.addEventListener('click', () => show(state.index - 1));
  nextB.addEventListener('click', () => show(state.index + 1));
  playB.addEventListener('click', play);
  window.addEventListener('keydown', (e) => {
    if (e.key === 'ArrowRight' || e.key === 'n') show(state.index + 1);
    else if (e.key === 'ArrowLeft' || e.key === 'p') show(state.index - 1);
    else if (e.key === ' ') { e.preventDefault(); play(); }
  });
  window.addEventListener('resize', () => {
    camera.aspect = root.clientWidth / root.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(root.clientWidth, root.clientHeight);
  });

  let frames = 0;
  renderer.setAnimationLoop((now) => {
    if (state.playing) animateApproach(now);
    controls.update();
    renderer.render(scene, camera);
    frames += 1;
  });

  show(0);
  // For scripts and tests: step through grasps without synthesising events.
  window.poegraspViewer = {
    show, play,
    next: () => show(state.index + 1),
    prev: () => show(state.index - 1),
    state: () => ({ index: state.index, rank: count ? data.grasps[state.index].rank : 0, count, playing: state.playing, frames }),
  };
}

main();
