// The replay page's code (docs/replay.md). tools/replay.py inlines it into replay.html after Debian's three.js and
// the runs' data. World frame as the plant's: x forward, y left, z up, ground at z = 0. Every link is posed from
// the recorded trunk pose (x, y, z; roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll)) and joint angles,
// through the URDF's chain (origin xyz and rpy, then the joint's rotation about its axis by q).
// window.replay is the page's interface for people (the console) and for the tests (tests/replay).
(function () {
  "use strict";
  const marks = { start: performance.now() };  // ms since the page's navigation: where opening it goes
  const DATA = JSON.parse(document.getElementById("replay-data").textContent);
  marks.parsed = performance.now();
  const LEGS = ["RF", "RH", "LF", "LH"];
  const SPEEDS = [0.25, 0.5, 1, 2, 4];
  const RUN_COLOURS = [0x3b6ea5, 0x2a9d8f, 0x8e5ba8, 0x4a9a4a, 0x777777];  // trunks (none like the obstacle's)
  const LEG_COLOURS = { RF: "#1f77b4", RH: "#ff7f0e", LF: "#2ca02c", LH: "#d62728" };  // report.py's
  const EVENT_COLOURS = { drop: "#8e44ad", leg_lost: "#c0392b", leg_rejoined: "#27ae60", fault_due: "#e67e22",
                          restart_due: "#16a085", fall: "#000000" };
  const SWING = new THREE.Color(0x9fb3c8), LOW_LOAD = new THREE.Color(0xf1c40f), HIGH_LOAD = new THREE.Color(0xc0392b);
  const LOST = new THREE.Color(0x555555);
  const OBSTACLE_COLOUR = 0xb5651d;
  const TRAIL_S = 2.0;       // s of foot trail
  const SIDE_SPACING = 0.9;  // m between runs side by side (along -y)
  const Y_AXIS = new THREE.Vector3(0, 1, 0);

  // ------------------------------------------------------------------ the recorded state at a time

  // The index i with t[i] <= time < t[i + 1] (clamped) and the fraction a towards i + 1.
  function locate(ts, time) {
    const n = ts.length;
    if (time <= ts[0] || n < 2) return [0, 0];
    if (time >= ts[n - 1]) return [n - 1, 0];
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= time) lo = mid; else hi = mid;
    }
    return [lo, (time - ts[lo]) / (ts[lo + 1] - ts[lo])];
  }
  const lerp = (v, i, a) => (a === 0 || i + 1 >= v.length) ? v[i] : v[i] + a * (v[i + 1] - v[i]);

  // Trunk pose, joint angles, contact, load and liveness of run r at `time` (continuous values interpolated,
  // flags from the sample at or before it).
  function stateAt(r, time) {
    const [i, a] = locate(r.t, time);
    const tr = r.trunk, s = { i: i, trunk: {}, legs: {} };
    for (const k of ["x", "y", "z", "roll", "pitch", "yaw"]) s.trunk[k] = lerp(tr[k], i, a);
    for (const leg of LEGS) {
      const L = r.legs[leg];
      s.legs[leg] = { q: L.q.map(v => lerp(v, i, a)), contact: L.contact[i] === 1,
                      grf: L.grf ? lerp(L.grf, i, a) : null, alive: L.alive ? L.alive[i] === 1 : true };
    }
    return s;
  }

  // ------------------------------------------------------------------ kinematics (the URDF's chain)

  function originMatrix(j) {
    const m = new THREE.Matrix4().makeRotationFromEuler(new THREE.Euler(j.rpy[0], j.rpy[1], j.rpy[2], "ZYX"));
    return m.setPosition(new THREE.Vector3(j.xyz[0], j.xyz[1], j.xyz[2]));
  }

  function Kinematics(robot) {
    this.legs = {};
    for (const leg of LEGS) {
      const L = robot.legs[leg];
      this.legs[leg] = {
        chain: L.chain.map(j => ({ origin: originMatrix(j), q: j.q,
                                   axis: new THREE.Vector3(j.axis[0], j.axis[1], j.axis[2]).normalize(),
                                   turns: j.type === "revolute" || j.type === "continuous" })),
        foot: new THREE.Vector3(L.foot.xyz[0], L.foot.xyz[1], L.foot.xyz[2]),
      };
    }
    this.m = new THREE.Matrix4();
    this.r = new THREE.Matrix4();
    this.e = new THREE.Euler(0, 0, 0, "ZYX");
  }
  // The trunk's frame in the world.
  Kinematics.prototype.trunk = function (tr, out) {
    this.e.set(tr.roll, tr.pitch, tr.yaw, "ZYX");
    return out.makeRotationFromEuler(this.e).setPosition(new THREE.Vector3(tr.x, tr.y, tr.z));
  };
  // One leg's points in the world: each joint's origin in chain order, then the foot sphere's centre (the plant's
  // foot point, telemetry L_foot_x/y/z). `pts` is an array of Vector3 of length chain + 1, filled in place.
  Kinematics.prototype.leg = function (leg, trunkM, q, pts) {
    const L = this.legs[leg], m = this.m.copy(trunkM);
    for (let k = 0; k < L.chain.length; ++k) {
      const j = L.chain[k];
      m.multiply(j.origin);
      pts[k].setFromMatrixPosition(m);
      if (j.turns && j.q !== null) m.multiply(this.r.makeRotationAxis(j.axis, q[j.q]));
      // A prismatic joint (a sprung foot) is drawn at rest: the telemetry does not record its travel.
    }
    return pts[L.chain.length].copy(L.foot).applyMatrix4(m);
  };

  // ------------------------------------------------------------------ one run: data, kinematics, meshes

  // Room for one leg's points (Kinematics.leg): its joints' origins and the foot.
  const legPoints = (robot, leg) => robot.legs[leg].chain.map(() => new THREE.Vector3()).concat([new THREE.Vector3()]);

  function Run(data, k) {
    this.d = data;
    this.k = k;
    this.kin = new Kinematics(data.robot);
    this.t0 = data.t[0];
    this.t1 = data.t[data.t.length - 1];
    this.offset = 0;  // y offset of its drawing (side by side)
    this.trunkM = new THREE.Matrix4();
    this.dir = new THREE.Vector3();
    this.pts = {};
    for (const leg of LEGS)
      this.pts[leg] = legPoints(data.robot, leg);
    // Every sample's feet, once: the trails.
    const n = data.t.length;
    this.feet = {};
    for (const leg of LEGS) this.feet[leg] = new Float32Array(3 * n);
    const m = new THREE.Matrix4();
    for (let i = 0; i < n; ++i) {
      const s = stateAt(data, data.t[i]);
      this.kin.trunk(s.trunk, m);
      for (const leg of LEGS) {
        const p = this.kin.leg(leg, m, s.legs[leg].q, this.pts[leg]);
        this.feet[leg].set([p.x, p.y, p.z], 3 * i);
      }
    }
  }
  // World feet of this run at `time`: {RF: [x, y, z], ...} (its own frame, without the side-by-side offset).
  Run.prototype.footPositions = function (time) {
    const s = stateAt(this.d, time), m = new THREE.Matrix4(), out = {};
    this.kin.trunk(s.trunk, m);
    for (const leg of LEGS) {
      const pts = legPoints(this.d.robot, leg);
      out[leg] = this.kin.leg(leg, m, s.legs[leg].q, pts).toArray();
    }
    return out;
  };

  function trunkBox(robot) {
    // The box around the trunk's contact spheres (the URDF gives the trunk no visual shape); without spheres,
    // around the hips.
    const box = new THREE.Box3();
    for (const s of robot.trunk_spheres)
      box.union(new THREE.Box3().setFromCenterAndSize(new THREE.Vector3(...s.xyz),
                                                      new THREE.Vector3(2 * s.r, 2 * s.r, 2 * s.r)));
    if (box.isEmpty())
      for (const leg of LEGS) box.expandByPoint(new THREE.Vector3(...robot.legs[leg].chain[0].xyz));
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.2, -0.08, -0.05), new THREE.Vector3(0.2, 0.08, 0.05));
    return box;
  }

  Run.prototype.build = function (scene) {
    const colour = RUN_COLOURS[this.k % RUN_COLOURS.length], d = this.d;
    this.group = new THREE.Group();
    scene.add(this.group);
    const box = trunkBox(d.robot), size = box.getSize(new THREE.Vector3());
    const trunkGeo = new THREE.BoxBufferGeometry(size.x, size.y, size.z);
    trunkGeo.translate(...box.getCenter(new THREE.Vector3()).toArray());
    this.trunk = new THREE.Mesh(trunkGeo, new THREE.MeshLambertMaterial({ color: colour }));
    this.trunk.castShadow = true;
    this.trunk.matrixAutoUpdate = false;
    const nose = new THREE.Mesh(new THREE.BoxBufferGeometry(0.03, size.y * 0.6, size.z * 0.3),
                                new THREE.MeshLambertMaterial({ color: 0xffffff }));
    nose.position.set(box.max.x + 0.012, 0, size.z * 0.15);  // marks the front
    this.trunk.add(nose);
    this.group.add(this.trunk);
    const limb = new THREE.CylinderBufferGeometry(1, 1, 1, 12), ball = new THREE.SphereBufferGeometry(1, 16, 12);
    const limbMat = new THREE.MeshLambertMaterial({ color: 0x3a3a3a });
    this.limbMat = limbMat;
    this.lostMat = new THREE.MeshLambertMaterial({ color: 0xb03a2e });  // a lost leg's
    this.segments = {};
    this.joints = {};
    this.footMesh = {};
    this.trails = {};
    for (const leg of LEGS) {
      const n = this.pts[leg].length;
      this.segments[leg] = [];
      for (let k = 0; k + 1 < n; ++k) {
        const s = new THREE.Mesh(limb, limbMat);
        s.castShadow = true;
        this.segments[leg].push(s);
        this.group.add(s);
      }
      this.joints[leg] = [];
      for (let k = 0; k + 1 < n; ++k) {
        const j = new THREE.Mesh(ball, limbMat);
        j.scale.setScalar(0.022);
        this.joints[leg].push(j);
        this.group.add(j);
      }
      const foot = new THREE.Mesh(ball, new THREE.MeshLambertMaterial({ color: SWING.clone() }));
      foot.scale.setScalar(d.robot.legs[leg].foot.r);
      foot.castShadow = true;
      this.footMesh[leg] = foot;
      this.group.add(foot);
      const geo = new THREE.BufferGeometry();
      geo.setAttribute("position", new THREE.BufferAttribute(this.feet[leg], 3));
      geo.setDrawRange(0, 0);
      const trail = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: LEG_COLOURS[leg] }));
      trail.frustumCulled = false;
      this.trails[leg] = trail;
      this.group.add(trail);
    }
  };

  // Poses the meshes at `time`; returns the trunk's world position (with the offset).
  Run.prototype.pose = function (time, trails) {
    const s = stateAt(this.d, time), full = this.d.grf_full_scale;
    this.kin.trunk(s.trunk, this.trunkM);
    this.trunk.matrix.copy(this.trunkM);
    this.trunk.matrixWorldNeedsUpdate = true;
    const nTrail = Math.round(TRAIL_S * this.d.rate_hz);
    for (const leg of LEGS) {
      const L = s.legs[leg], pts = this.pts[leg];
      this.kin.leg(leg, this.trunkM, L.q, pts);
      const segs = this.segments[leg];
      for (let k = 0; k < segs.length; ++k) {
        const a = pts[k], b = pts[k + 1], seg = segs[k], len = a.distanceTo(b);
        this.joints[leg][k].position.copy(a);
        seg.visible = len > 1e-6;
        if (!seg.visible) continue;
        seg.position.copy(a).add(b).multiplyScalar(0.5);
        seg.quaternion.setFromUnitVectors(Y_AXIS, this.dir.copy(b).sub(a).normalize());
        seg.scale.set(k === 0 ? 0.012 : 0.017, len, k === 0 ? 0.012 : 0.017);
        seg.material = L.alive ? this.limbMat : this.lostMat;
      }
      const foot = this.footMesh[leg];
      foot.position.copy(pts[pts.length - 1]);
      const c = foot.material.color;
      if (!L.alive) c.copy(LOST);
      else if (!L.contact) c.copy(SWING);
      else if (L.grf === null) c.copy(HIGH_LOAD);
      else c.copy(LOW_LOAD).lerp(HIGH_LOAD, Math.max(0, Math.min(1, L.grf / full)));
      const start = Math.max(0, s.i - nTrail);
      this.trails[leg].visible = trails;
      this.trails[leg].geometry.setDrawRange(start, s.i - start + 1);
    }
    return new THREE.Vector3(s.trunk.x, s.trunk.y + this.offset, s.trunk.z);
  };

  // ------------------------------------------------------------------ the page

  const runs = DATA.runs.map((d, k) => new Run(d, k));
  marks.kinematics = performance.now();
  const T0 = Math.min(...runs.map(r => r.t0)), T1 = Math.max(...runs.map(r => r.t1));
  const el = id => document.getElementById(id);
  const view = el("view"), slider = el("slider"), clock = el("clock"), playButton = el("play");
  let time = T0, playing = false, speed = 1, cameraMode = "follow", layout = "side", trails = true, dirty = true;
  let renderer = null, scene, camera, controls, sun;
  const frameMs = [], poseMs = [];  // per drawn frame: all of it, and the kinematics and meshes' part
  let readyResolve;
  const whenReady = new Promise(res => { readyResolve = res; });

  function fmt(v, d) { return v === null || v === undefined ? "-" : Number(v).toFixed(d); }

  function header() {
    el("title").textContent = DATA.title;
    const parts = runs.map(r => `${r.d.name}${r.d.scenario ? " (" + r.d.scenario + ")" : ""}: ` +
                                `${fmt(r.t1 - r.t0, 1)} s at ${fmt(r.d.rate_hz, 0)} Hz, drop at ${fmt(r.d.drop, 2)} s`);
    el("subtitle").textContent = parts.join("; ");
    const sw = c => `<span class="sw" style="background:${c}"></span>`;
    let html = "";
    if (runs.length > 1)
      html += runs.map(r => sw("#" + new THREE.Color(RUN_COLOURS[r.k % RUN_COLOURS.length]).getHexString()) + r.d.name)
                  .join("") + "<br>";
    html += "feet:" + sw("#" + SWING.getHexString()) + "swing" + sw("#" + LOW_LOAD.getHexString()) + "stance, light" +
            sw("#" + HIGH_LOAD.getHexString()) + `stance, ${fmt(runs[0].d.grf_full_scale, 0)} N or more` +
            sw("#" + LOST.getHexString()) + "leg lost";
    el("legend").innerHTML = html;
    el("layout-box").style.display = runs.length > 1 ? "" : "none";
    const sel = el("speed");
    for (const s of SPEEDS) sel.add(new Option(s + "x", String(s), s === 1, s === 1));
    slider.min = T0;
    slider.max = T1;
    slider.step = 1 / Math.max(...runs.map(r => r.d.rate_hz));
  }

  function extent() {  // every run's trunk path and obstacle, with the offsets
    const box = new THREE.Box3();
    for (const r of runs) {
      const tr = r.d.trunk;
      for (let i = 0; i < r.d.t.length; i += 10)
        box.expandByPoint(new THREE.Vector3(tr.x[i], tr.y[i] + r.offset, tr.z[i]));
      box.expandByPoint(new THREE.Vector3(tr.x[tr.x.length - 1], tr.y[tr.y.length - 1] + r.offset, 0));
    }
    box.expandByScalar(0.5);
    return box;
  }

  // Boxes of the runs' obstacles with their offsets. Side by side, each run's box is drawn across its own lane
  // only (its offset +- half the spacing), so that a run without one is not seen beside another's; equal boxes of
  // neighbouring lanes merge into one.
  function obstacles() {
    const out = [], lanes = layout === "side" && runs.length > 1;
    for (const r of runs) {
      if (!r.d.obstacle) continue;
      const [a, b] = r.d.obstacle, box = new THREE.Box3(new THREE.Vector3(a[0], a[1] + r.offset, a[2]),
                                                        new THREE.Vector3(b[0], b[1] + r.offset, b[2]));
      if (lanes) {
        box.min.y = Math.max(box.min.y, r.offset - SIDE_SPACING / 2);
        box.max.y = Math.min(box.max.y, r.offset + SIDE_SPACING / 2);
      }
      const same = out.find(o => o.min.x === box.min.x && o.max.x === box.max.x && o.max.z === box.max.z &&
                                 o.min.y <= box.max.y && box.min.y <= o.max.y);
      if (same) same.union(box); else out.push(box);
    }
    return out;
  }

  // A renderer on the CPU (SwiftShader, llvmpipe: headless browsers, machines without a GPU) makes an antialiased
  // context in about 0.7 s, and draws shadows at half the frame rate: the page does without both there.
  function softwareGL() {
    const gl = document.createElement("canvas").getContext("webgl", { antialias: false });  // a cheap one
    const info = gl && gl.getExtension("WEBGL_debug_renderer_info");
    const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : "";
    const lose = gl && gl.getExtension("WEBGL_lose_context");
    if (lose) lose.loseContext();
    return /swiftshader|llvmpipe|software/i.test(name);
  }

  function buildScene() {
    const software = softwareGL();
    renderer = new THREE.WebGLRenderer({ antialias: !software });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.shadowMap.enabled = !software;
    view.insertBefore(renderer.domElement, view.firstChild);
    scene = new THREE.Scene();
    scene.background = new THREE.Color(0xdde5ec);
    camera = new THREE.PerspectiveCamera(40, 1, 0.02, 300);
    camera.up.set(0, 0, 1);
    const sky = new THREE.HemisphereLight(0xffffff, 0x8d8d80, 0.75);
    sky.position.set(0, 0, 1);  // the sky is up (+z)
    scene.add(sky);
    sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    Object.assign(sun.shadow.camera, { left: -1.5, right: 1.5, top: 1.5, bottom: -1.5, near: 0.1, far: 20 });
    scene.add(sun, sun.target);
    runs.forEach((r, k) => { r.offset = 0; r.build(scene); });
    setLayout(layout);
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.addEventListener("change", () => { dirty = true; });
    camera.position.set(-0.9, -1.9, 0.9);
    controls.target.set(0, 0, 0.3);
    controls.update();
    new ResizeObserver(resize).observe(view);
    resize();
  }

  let terrain = null;
  function buildTerrain() {
    if (terrain) scene.remove(terrain);
    terrain = new THREE.Group();
    const ext = extent(), c = ext.getCenter(new THREE.Vector3()), size = ext.getSize(new THREE.Vector3());
    const side = Math.ceil(Math.max(size.x, size.y) + 6);
    const ground = new THREE.Mesh(new THREE.PlaneBufferGeometry(side, side),
                                  new THREE.MeshLambertMaterial({ color: 0xe4e6df }));
    ground.position.set(Math.round(c.x), Math.round(c.y), 0);
    ground.receiveShadow = true;
    const grid = new THREE.GridHelper(side, side * 2, 0x9a9f92, 0xc4c8bd);  // 0.5 m squares
    grid.rotation.x = Math.PI / 2;
    grid.position.set(Math.round(c.x), Math.round(c.y), 0.0005);
    terrain.add(ground, grid);
    for (const box of obstacles()) {
      const s = box.getSize(new THREE.Vector3());
      const mesh = new THREE.Mesh(new THREE.BoxBufferGeometry(s.x, s.y, s.z),
                                  new THREE.MeshLambertMaterial({ color: OBSTACLE_COLOUR }));
      mesh.position.copy(box.getCenter(new THREE.Vector3()));
      mesh.receiveShadow = true;
      mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(mesh.geometry),
                                      new THREE.LineBasicMaterial({ color: 0x5a3210 })));
      terrain.add(mesh);
    }
    scene.add(terrain);
  }

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    drawTimeline(true);
    dirty = true;
  }

  function setLayout(mode) {
    layout = mode;
    runs.forEach((r, k) => { r.offset = mode === "side" ? -k * SIDE_SPACING : 0; r.group.position.y = r.offset; });
    el("layout").value = mode;
    buildTerrain();
    dirty = true;
  }

  function update() {
    const start = performance.now();
    const centre = new THREE.Vector3();
    for (const r of runs) centre.add(r.pose(Math.min(Math.max(time, r.t0), r.t1), trails));
    centre.divideScalar(runs.length);
    poseMs.push(performance.now() - start);
    if (poseMs.length > 240) poseMs.shift();
    if (cameraMode === "follow") {
      const target = new THREE.Vector3(centre.x, centre.y, 0.3), delta = target.clone().sub(controls.target);
      camera.position.add(delta);
      controls.target.copy(target);
      controls.update();
    }
    sun.position.set(centre.x + 1.5, centre.y - 1.0, 4);
    sun.target.position.set(centre.x, centre.y, 0);
    renderer.render(scene, camera);
    frameMs.push(performance.now() - start);
    if (frameMs.length > 240) frameMs.shift();
    slider.value = time;
    clock.textContent = `t ${fmt(time, 2)} s / ${fmt(T1, 2)} s`;
    drawTimeline(false);
  }

  // ---- the timeline: events on top, then each run's gait diagram (stance black), the playhead red.
  const tl = el("timeline"), LABEL_W = 78, EVENT_H = 30, ROW_H = 11, AXIS_H = 16;
  let tlStatic = null;
  const tx = t => LABEL_W + (t - T0) / Math.max(1e-9, T1 - T0) * (tl.clientWidth - LABEL_W - 10);
  function drawTimeline(full) {
    const dpr = window.devicePixelRatio || 1, w = tl.clientWidth, h = EVENT_H + runs.length * (4 * ROW_H + 6) + AXIS_H;
    if (full || !tlStatic) {
      tl.style.height = h + "px";
      tl.width = Math.round(w * dpr);
      tl.height = Math.round(h * dpr);
      tlStatic = document.createElement("canvas");
      tlStatic.width = tl.width;
      tlStatic.height = tl.height;
      const g = tlStatic.getContext("2d");
      g.scale(dpr, dpr);
      g.fillStyle = "#ffffff";
      g.fillRect(0, 0, w, h);
      g.font = "10px sans-serif";
      g.textBaseline = "middle";
      let y = EVENT_H;
      for (const r of runs) {
        LEGS.forEach((leg, row) => {
          const y0 = y + row * ROW_H;
          g.fillStyle = "#333";
          g.fillText((runs.length > 1 ? r.d.name.slice(0, 8) + " " : "") + leg, 4, y0 + ROW_H / 2);
          g.fillStyle = "#000";
          for (const [s, dur] of r.d.stance[leg])
            g.fillRect(tx(s), y0 + 1, Math.max(1, tx(s + dur) - tx(s)), ROW_H - 2);
        });
        y += 4 * ROW_H + 6;
      }
      g.strokeStyle = "#888";
      g.fillStyle = "#444";
      const step = [1, 2, 5, 10, 20, 50, 100].find(s => (T1 - T0) / s <= 15) || 200;
      for (let t = Math.ceil(T0 / step) * step; t <= T1; t += step) {
        g.beginPath(); g.moveTo(tx(t), h - AXIS_H); g.lineTo(tx(t), h - AXIS_H + 4); g.stroke();
        g.fillText(t + " s", tx(t) - 8, h - AXIS_H + 10);
      }
      runs.forEach((r, k) => r.d.events.forEach((e, n) => {
        const c = EVENT_COLOURS[e.kind] || "#7f8c8d";
        g.strokeStyle = c;
        g.fillStyle = c;
        g.beginPath(); g.moveTo(tx(e.t), 2 + 9 * (n % 2)); g.lineTo(tx(e.t), h - AXIS_H); g.stroke();
        g.fillText(e.kind + (e.kind.startsWith("leg") || e.kind.endsWith("due") ? " " + e.detail : ""),
                   tx(e.t) + 3, 6 + 9 * (n % 2) + 12 * (runs.length > 1 ? k % 2 : 0));
      }));
    }
    const g = tl.getContext("2d");
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.drawImage(tlStatic, 0, 0);
    g.scale(dpr, dpr);
    g.strokeStyle = "#e00";
    g.lineWidth = 2;
    g.beginPath(); g.moveTo(tx(time), 0); g.lineTo(tx(time), h - AXIS_H); g.stroke();
  }

  function setTime(t) {
    time = Math.min(Math.max(Number(t), T0), T1);
    dirty = true;
  }
  function setPlaying(on) {
    playing = on;
    if (on && time >= T1) time = T0;
    playButton.textContent = on ? "Pause" : "Play";
  }
  function setCamera(mode) {
    cameraMode = mode;
    el("camera").value = mode;
    dirty = true;
  }
  // A fixed camera that sees every run's whole path and the obstacle, from the right side (-y) and above.
  function overview() {
    setCamera("free");
    const box = extent();
    for (const o of obstacles())  // the part of the box along the paths
      box.union(new THREE.Box3(o.min.clone().setY(Math.max(o.min.y, box.min.y)),
                               o.max.clone().setY(Math.min(o.max.y, box.max.y))));
    const c = box.getCenter(new THREE.Vector3()), s = box.getSize(new THREE.Vector3());
    const tan = Math.tan(THREE.Math.degToRad(camera.fov / 2));
    const r = 1.1 * Math.max(0.5 * s.x / (tan * camera.aspect), 0.5 * Math.max(s.y, 1.0) / tan);
    controls.target.set(c.x, c.y, 0.15);
    camera.position.set(c.x - 0.15 * r, c.y - 0.9 * r, 0.45 * r);
    controls.update();
    dirty = true;
  }

  let last = null, scrubbing = false;
  function frame(now) {
    if (playing && last !== null) {
      time = Math.min(T1, time + (now - last) / 1000 * speed);
      if (time >= T1) setPlaying(false);
      dirty = true;
    }
    last = now;
    if (dirty) {
      dirty = false;
      update();
      for (const f of afterRender.splice(0)) f();
    }
    requestAnimationFrame(frame);
  }
  const afterRender = [];
  const rendered = () => new Promise(res => { dirty = true; afterRender.push(res); });

  function wire() {
    playButton.addEventListener("click", () => setPlaying(!playing));
    el("speed").addEventListener("change", e => { speed = Number(e.target.value); });
    slider.addEventListener("input", () => setTime(slider.value));
    el("camera").addEventListener("change", e => setCamera(e.target.value));
    el("trails").addEventListener("change", e => { trails = e.target.checked; dirty = true; });
    el("layout").addEventListener("change", e => setLayout(e.target.value));
    const scrub = e => setTime(T0 + (e.offsetX - LABEL_W) / (tl.clientWidth - LABEL_W - 10) * (T1 - T0));
    tl.addEventListener("pointerdown", e => { scrubbing = true; tl.setPointerCapture(e.pointerId); scrub(e); });
    tl.addEventListener("pointermove", e => { if (scrubbing) scrub(e); });
    tl.addEventListener("pointerup", () => { scrubbing = false; });
    window.addEventListener("keydown", e => {
      if (e.target.tagName === "SELECT") return;
      const dt = 1 / Math.max(...runs.map(r => r.d.rate_hz));
      if (e.key === " ") { setPlaying(!playing); e.preventDefault(); }
      else if (e.key === "ArrowRight") setTime(time + dt);
      else if (e.key === "ArrowLeft") setTime(time - dt);
    });
  }

  window.replay = {
    ready: false,
    whenReady: whenReady,
    start: T0,
    end: T1,
    runs: runs.map(r => r.d.name),
    time: () => time,
    setTime: t => { setTime(t); return rendered(); },      // resolves once drawn
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => playing,
    setSpeed: s => { speed = Number(s); el("speed").value = String(s); },
    setCamera: m => { setCamera(m); return rendered(); },
    setLayout: m => { setLayout(m); return rendered(); },
    overview: () => { overview(); return rendered(); },
    sampleTimes: (k = 0) => runs[k].d.t.slice(),
    footPositions: (t, k = 0) => runs[k].footPositions(t),
    // Page pixels (CSS) of a world point of run k (its side-by-side offset added): for tests of screenshots.
    project: (p, k = 0) => {
      const v = new THREE.Vector3(p[0], p[1] + runs[k].offset, p[2]).project(camera);
      const rect = renderer.domElement.getBoundingClientRect();
      return [rect.left + (v.x + 1) / 2 * rect.width, rect.top + (1 - v.y) / 2 * rect.height];
    },
    obstacles: () => obstacles().map(b => [b.min.toArray(), b.max.toArray()]),
    events: (k = 0) => runs[k].d.events.slice(),
    // Plays n frames from time t; resolves with the mean interval between them (ms) and stats().
    measure: (t, n) => new Promise(res => {
      setTime(t);
      setPlaying(true);
      const stamps = [];
      const tick = now => {
        stamps.push(now);
        if (stamps.length <= n) return requestAnimationFrame(tick);
        setPlaying(false);
        res(Object.assign({ intervalMs: (stamps[n] - stamps[0]) / n }, window.replay.stats()));
      };
      requestAnimationFrame(tick);
    }),
    setTrails: on => { trails = Boolean(on); el("trails").checked = trails; return rendered(); },
    viewRect: () => {
      const b = renderer.domElement.getBoundingClientRect();
      return [b.left, b.top, b.width, b.height];
    },
    // The page-pixel box [x0, y0, x1, y1] of run k's robot (trunk box corners, joints, feet) at time t.
    robotBox: (t, k = 0) => {
      const r = runs[k], s = stateAt(r.d, t), m = r.kin.trunk(s.trunk, new THREE.Matrix4()), pts = [];
      const b = trunkBox(r.d.robot);
      for (const x of [b.min.x, b.max.x]) for (const y of [b.min.y, b.max.y]) for (const z of [b.min.z, b.max.z])
        pts.push(new THREE.Vector3(x, y, z).applyMatrix4(m));
      for (const leg of LEGS) {
        const p = legPoints(r.d.robot, leg);
        r.kin.leg(leg, m, s.legs[leg].q, p);
        pts.push(...p.map(v => v.clone()));
      }
      const px = pts.map(v => window.replay.project(v.toArray(), k));
      return [Math.min(...px.map(p => p[0])), Math.min(...px.map(p => p[1])), Math.max(...px.map(p => p[0])),
              Math.max(...px.map(p => p[1]))];
    },
    stats: () => {
      const mean = a => a.reduce((x, y) => x + y, 0) / Math.max(1, a.length);
      return { marks: marks, frameMs: mean(frameMs), poseMs: mean(poseMs), frames: frameMs.length,
               samples: runs.map(r => r.d.t.length) };
    },
  };

  try {
    header();
    buildScene();
    wire();
    marks.scene = performance.now();
    requestAnimationFrame(frame);
    rendered().then(() => {
      window.replay.ready = true;
      marks.firstFrame = performance.now();
      document.body.dataset.ready = "1";
      readyResolve(true);
    });
  } catch (e) {
    const m = el("message");
    m.style.display = "block";
    m.textContent = "The 3-D view could not start: " + e.message;
    console.error("replay: " + e.message);
    drawTimeline(true);
  }
})();
