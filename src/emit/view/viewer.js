// The asmc build viewer: reads the page's data (`asmc-data`, written by src/emit/view.rs)
// and plays the plan. Everything is in the cell frame, metres, +z up.
'use strict';
(function () {
  const T = window.THREE;
  const scriptStarted = performance.now();
  const data = JSON.parse(document.getElementById('asmc-data').textContent);
  const statusElement = document.getElementById('asmc-status');
  const options = new URLSearchParams(location.hash.replace(/^#/, ''));

  // ---- Meshes: 16-bit positions over each mesh's bounds, base64-packed.
  function bytes(text) {
    const binary = atob(text);
    const out = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
    return out;
  }
  const geometries = data.meshes.map(function (m) {
    const q = new Uint16Array(bytes(m.positions).buffer);
    const positions = new Float32Array(q.length);
    for (let i = 0; i < q.length; i++) {
      const axis = i % 3;
      positions[i] = m.min[axis] + (q[i] / 65535) * m.size[axis];
    }
    const g = new T.BufferGeometry();
    g.setAttribute('position', new T.BufferAttribute(positions, 3));
    const raw = bytes(m.indices).buffer;
    g.setIndex(new T.BufferAttribute(m.wide ? new Uint32Array(raw) : new Uint16Array(raw), 1));
    g.computeBoundingSphere();
    return g;
  });

  const materials = new Map();
  function material(colour, opacity) {
    const key = colour + '/' + (opacity || 1);
    if (!materials.has(key)) {
      const m = new T.MeshLambertMaterial({ color: new T.Color(colour), flatShading: true, side: T.DoubleSide });
      if (opacity && opacity < 1) { m.transparent = true; m.opacity = opacity; m.depthWrite = false; }
      materials.set(key, m);
    }
    return materials.get(key);
  }
  const highlight = new T.MeshLambertMaterial({ color: 0xffd23f, emissive: 0x6b4f00, flatShading: true, side: T.DoubleSide });
  const blockedMaterial = new T.MeshLambertMaterial({ color: 0xe53935, emissive: 0x400000, flatShading: true, side: T.DoubleSide, transparent: true, opacity: 0.75 });
  const ghostMaterial = new T.MeshLambertMaterial({ color: 0x9aa3ad, flatShading: true, side: T.DoubleSide, transparent: true, opacity: 0.18, depthWrite: false });

  function fixed(object, array) {
    object.matrixAutoUpdate = false;
    if (array) object.matrix.fromArray(array);
    return object;
  }
  function mesh(index, mat, array) {
    return fixed(new T.Mesh(geometries[index], mat), array);
  }

  // ---- The scene.
  const scene = new T.Scene();
  scene.background = new T.Color(0xf2f3f5);
  scene.add(new T.HemisphereLight(0xffffff, 0x8d8f94, 1.6));
  const sun = new T.DirectionalLight(0xffffff, 1.8);
  sun.position.set(0.6, -0.8, 1.5);
  scene.add(sun);

  for (const solid of data.cell) scene.add(mesh(solid.mesh, material(solid.colour, 0.85), solid.matrix));
  // The feeder, where parts are picked up: a thin square.
  const feeder = fixed(new T.Mesh(new T.BoxGeometry(0.05, 0.05, 0.001), material('#4caf50', 0.6)), data.feeder);
  scene.add(feeder);
  if (data.turnover) scene.add(fixed(new T.Mesh(new T.CylinderGeometry(0.04, 0.04, 0.002, 32).rotateX(Math.PI / 2), material('#4361b0', 0.5)), data.turnover));

  // ---- The robot: a group per link, posed by forward kinematics.
  const robot = data.robot;
  const robotBase = fixed(new T.Group(), robot ? robot.base : null);
  scene.add(robotBase);
  const linkGroups = [];
  const linkPoses = [];
  if (robot) {
    for (const link of robot.links) {
      const group = fixed(new T.Group());
      for (const [m, pose] of link.solids) group.add(mesh(m, material('#e36f1e'), pose));
      robotBase.add(group);
      linkGroups.push(group);
      linkPoses.push(new T.Matrix4());
    }
  }
  const jointOrigins = robot ? robot.joints.map(function (j) { return new T.Matrix4().fromArray(j.origin); }) : [];
  const motion = new T.Matrix4();
  const axis = new T.Vector3();
  function forwardKinematics(q, out) {
    for (const pose of out) pose.identity();
    robot.joints.forEach(function (j, k) {
      const value = j.drive ? j.drive[1] * q[j.drive[0]] + j.drive[2] : 0;
      out[j.child].multiplyMatrices(out[j.parent], jointOrigins[k]);
      if (j.kind === 'revolute') {
        axis.fromArray(j.axis);
        out[j.child].multiply(motion.makeRotationAxis(axis, value));
      } else if (j.kind === 'prismatic') {
        out[j.child].multiply(motion.makeTranslation(j.axis[0] * value, j.axis[1] * value, j.axis[2] * value));
      }
    });
  }
  function setRobot(q) {
    if (!robot) return;
    forwardKinematics(q, linkPoses);
    linkPoses.forEach(function (pose, i) { linkGroups[i].matrix.copy(pose); });
    robotBase.updateMatrixWorld(true);
  }
  // World pose of the flange at q (a fresh matrix).
  const scratch = robot ? robot.links.map(function () { return new T.Matrix4(); }) : [];
  function flangeAt(q) {
    forwardKinematics(q, scratch);
    return new T.Matrix4().multiplyMatrices(robotBase.matrix, scratch[robot.flange]);
  }

  // ---- The tools, on the flange.
  const tools = data.tools.map(function (tool) {
    const group = fixed(new T.Group());
    group.visible = false;
    group.userData.solids = tool.meshes.map(function (m) {
      const solid = mesh(m, material('#5b6470'));
      group.add(solid);
      return solid;
    });
    if (robot) linkGroups[robot.flange].add(group);
    return group;
  });
  function setTool(action, closed, fallback) {
    tools.forEach(function (t) { t.visible = false; });
    if (!action || action.tool === null || action.tool === undefined || !robot) return;
    const tool = tools[action.tool];
    tool.visible = true;
    const state = data.tool_states[closed ? action.closed : action.open];
    tool.userData.solids.forEach(function (solid, i) {
      if (state[i]) solid.matrix.fromArray(state[i]);
      solid.material = fallback ? material('#d2551b') : material('#5b6470');
    });
  }

  // ---- The assemblies: a group per built assembly, a mesh per part.
  const groups = data.assemblies.map(function () { return fixed(new T.Group()); });
  const itemObjects = data.assemblies.map(function (assembly, a) {
    return assembly.items.map(function (item) {
      if (item.mesh !== null && item.mesh !== undefined) {
        const m = mesh(item.mesh, material(item.colour), item.matrix);
        m.userData.base = m.material;
        groups[a].add(m);
        return m;
      }
      return groups[item.assembly];
    });
  });
  groups.forEach(function (g) { scene.add(g); });

  // When each item is placed, each assembly's frames, who places each subassembly.
  const placedBy = data.assemblies.map(function (a) { return a.items.map(function () { return Infinity; }); });
  const frames = data.assemblies.map(function () { return []; });
  const parentOf = data.assemblies.map(function () { return null; });
  data.actions.forEach(function (action, k) {
    frames[action.assembly].push([k, action.frame]);
    if (action.item !== null && action.item !== undefined) {
      placedBy[action.assembly][action.item] = k;
      const item = data.assemblies[action.assembly].items[action.item];
      if (item.assembly !== null && item.assembly !== undefined) parentOf[item.assembly] = { assembly: action.assembly, item: action.item, action: k };
    }
  });
  data.assemblies.forEach(function (assembly, a) {
    assembly.items.forEach(function (item) {
      if (item.assembly !== null && item.assembly !== undefined && !parentOf[item.assembly]) parentOf[item.assembly] = { assembly: a, item: -1, action: -1, matrix: item.matrix };
    });
  });
  const failure = data.failure;
  const built = new Set(failure ? failure.built.map(function (p) { return p[0] + '/' + p[1]; }) : []);
  const blocked = new Set(failure ? failure.blocked.map(function (p) { return p[0] + '/' + p[1]; }) : []);

  // ---- Time: each action lasts its trajectory, or a moment without one.
  const durations = data.actions.map(function (a) {
    if (a.trajectory && a.trajectory.times.length) return Math.max(0.2, a.trajectory.times[a.trajectory.times.length - 1]);
    return a.kind === 'turn_over' ? 1.0 : 0.6;
  });
  const starts = [];
  let total = 0;
  for (const d of durations) { starts.push(total); total += d; }

  function configurationAt(trajectory, t) {
    const n = robot.variables.length;
    const times = trajectory.times;
    let i = 0;
    while (i + 1 < times.length && times[i + 1] < t) i++;
    const j = Math.min(i + 1, times.length - 1);
    const span = times[j] - times[i];
    const f = span > 0 ? Math.min(1, Math.max(0, (t - times[i]) / span)) : 0;
    const q = [];
    for (let v = 0; v < n; v++) q.push(trajectory.positions[i * n + v] * (1 - f) + trajectory.positions[j * n + v] * f);
    return q;
  }
  function pointConfiguration(trajectory, p) {
    const n = robot.variables.length;
    return trajectory.positions.slice(p * n, p * n + n);
  }
  // The robot's configuration at the end of action k (or home before any).
  function restingConfiguration(k) {
    for (let i = k; i >= 0; i--) {
      const t = data.actions[i].trajectory;
      if (t && t.times.length) return pointConfiguration(t, t.times.length - 1);
    }
    return robot ? robot.home : [];
  }

  const worldOf = new T.Matrix4();
  const inverse = new T.Matrix4();
  const position = new T.Vector3(), position2 = new T.Vector3(), scale = new T.Vector3(), scale2 = new T.Vector3();
  const rotation = new T.Quaternion(), rotation2 = new T.Quaternion();

  function frameOf(a, k) {
    const list = frames[a];
    let frame = list.length ? list[0][1] : data.assemblies[a].rest;
    for (const [index, f] of list) if (index <= k) frame = f;
    return frame;
  }

  // Each built assembly's centre in its own frame, subassemblies included.
  function boxOf(a) {
    const box = new T.Box3();
    data.assemblies[a].items.forEach(function (item) {
      const placed = new T.Matrix4().fromArray(item.matrix);
      if (item.mesh !== null && item.mesh !== undefined) {
        const g = geometries[item.mesh];
        if (!g.boundingBox) g.computeBoundingBox();
        box.union(g.boundingBox.clone().applyMatrix4(placed));
      } else if (item.assembly !== null && item.assembly !== undefined) {
        const inner = boxOf(item.assembly);
        if (!inner.isEmpty()) box.union(inner.applyMatrix4(placed));
      }
    });
    return box;
  }
  const centres = data.assemblies.map(function (_, a) {
    const box = boxOf(a);
    return box.isEmpty() ? new T.Vector3() : box.getCenter(new T.Vector3());
  });
  const target = new T.Vector3();
  // Off once the user moves the view; a double click turns it on again.
  let follow = false;
  let camera = null;

  let shown = { action: -1, time: 0 };
  // What tests read: the page's own account of what it shows.
  const status = { ready: false, parts: data.counts.parts, actions: data.actions.length, turnovers: data.counts.turnovers, fallbacks: data.counts.fallbacks, triangles: data.counts.triangles, failed: !!failure };
  function report(values) {
    Object.assign(status, values, { action: shown.action, errors: window.asmcErrors.length });
    statusElement.textContent = JSON.stringify(status);
  }
  // Shows the build at time `time` (seconds) of action `k`.
  function show(k, time) {
    shown = { action: k, time: time };
    const action = data.actions[k];
    const t = action ? time : 0;
    // Frames of the assemblies, and a turnover turning smoothly.
    groups.forEach(function (g, a) {
      const frame = frameOf(a, k);
      if (frame) g.matrix.fromArray(frame);
      if (action && action.kind === 'turn_over' && action.assembly === a && t < durations[k]) {
        const before = frameOf(a, k - 1);
        if (before) {
          const f = t / durations[k];
          const s = f * f * (3 - 2 * f);
          new T.Matrix4().fromArray(before).decompose(position, rotation, scale);
          new T.Matrix4().fromArray(action.frame).decompose(position2, rotation2, scale2);
          position.lerp(position2, s);
          rotation.slerp(rotation2, s);
          g.matrix.compose(position, rotation, scale);
        }
      }
      const parent = parentOf[a];
      const attached = parent && (parent.action < k || (parent.action === k && t >= placeTime(action)) || (failure && parent.action === -1));
      const want = attached ? groups[parent.assembly] : scene;
      if (g.parent !== want) want.add(g);
      if (attached) g.matrix.fromArray(data.assemblies[parent.assembly].items[parent.item] ? data.assemblies[parent.assembly].items[parent.item].matrix : parent.matrix);
    });
    let visible = 0;
    itemObjects.forEach(function (objects, a) {
      objects.forEach(function (object, i) {
        const isPart = data.assemblies[a].items[i].mesh !== null && data.assemblies[a].items[i].mesh !== undefined;
        let on;
        if (failure && !data.actions.length) on = built.has(a + '/' + i) || blocked.has(a + '/' + i);
        else on = placedBy[a][i] <= k || blocked.has(a + '/' + i);
        if (isPart) {
          object.visible = on;
          object.material = blocked.has(a + '/' + i) ? blockedMaterial : object.userData.base;
          if (on) visible++;
        } else if (!failure) {
          // A subassembly stays visible while it is being built, from its first action.
          object.visible = on || frames[data.assemblies[a].items[i].assembly].some(function (f) { return f[0] <= k; });
        }
      });
    });
    // The action's item: highlighted, carried by the gripper until its place.
    let closed = false;
    if (action && action.item !== null && action.item !== undefined) {
      const object = itemObjects[action.assembly][action.item];
      const item = data.assemblies[action.assembly].items[action.item];
      object.traverse(function (o) { if (o.isMesh && o.userData.base) o.material = highlight; });
      if (action.trajectory && robot) {
        const traj = action.trajectory;
        const closeTime = traj.times[traj.close], openTime = traj.times[traj.open];
        closed = t >= closeTime && t < openTime;
        if (t < openTime) {
          const { groupWorld, handT, pickFlange } = carryOf(k, action, item);
          const flange = t < closeTime ? pickFlange : flangeAt(configurationAt(traj, t));
          worldOf.multiplyMatrices(flange, handT);
          if (item.assembly !== null && item.assembly !== undefined) {
            const g = groups[item.assembly];
            if (g.parent !== scene) scene.add(g);
            g.matrix.copy(worldOf);
          } else {
            inverse.copy(groupWorld).invert();
            object.matrix.multiplyMatrices(inverse, worldOf);
          }
        } else if (item.mesh !== null && item.mesh !== undefined) {
          object.matrix.fromArray(item.matrix);
        }
      }
    }
    // Parts placed earlier are back where they belong.
    itemObjects.forEach(function (objects, a) {
      objects.forEach(function (object, i) {
        const item = data.assemblies[a].items[i];
        if (item.mesh !== null && item.mesh !== undefined && !(action && action.assembly === a && action.item === i)) object.matrix.fromArray(item.matrix);
      });
    });
    if (robot) setRobot(action && action.trajectory ? configurationAt(action.trajectory, t) : restingConfiguration(k));
    setTool(action && action.kind !== 'turn_over' ? action : null, closed, action && action.fallback);
    scene.updateMatrixWorld(true);
    if (follow) {
      // The camera follows the assembly being built: a subassembly on its own fixture too.
      const a = action ? action.assembly : 0;
      target.copy(centres[a]).applyMatrix4(groups[a].matrixWorld);
      placeCamera();
    }
    panel(k);
    report({ visible_parts: visible });
  }
  // Per action, where its item ends in the world and so where it sits in the hand: the
  // same on every frame of the action, so worked out once.
  const carries = new Map();
  function carryOf(k, action, item) {
    let carry = carries.get(k);
    if (!carry) {
      const traj = action.trajectory;
      const groupWorld = new T.Matrix4().fromArray(action.frame);
      const final = new T.Matrix4().multiplyMatrices(groupWorld, new T.Matrix4().fromArray(item.matrix));
      const handT = new T.Matrix4().copy(flangeAt(pointConfiguration(traj, traj.open))).invert().multiply(final);
      carry = { groupWorld: groupWorld, handT: handT, pickFlange: flangeAt(pointConfiguration(traj, traj.close)) };
      carries.set(k, carry);
    }
    return carry;
  }
  function placeTime(action) {
    if (!action || !action.trajectory) return 0;
    return action.trajectory.times[action.trajectory.open];
  }

  // ---- The panel.
  const title = document.getElementById('title');
  title.textContent = data.title + ' · ' + data.counts.parts + ' parts, ' + data.counts.actions + ' actions';
  function text(tag, content, cls) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    e.textContent = content;
    return e;
  }
  function panel(k) {
    const box = document.getElementById('action');
    box.replaceChildren();
    const action = data.actions[k];
    if (!action) {
      box.appendChild(text('p', failure ? 'No plan: the build stops where shown.' : 'Before the first action.'));
      return;
    }
    const head = text('p', 'Action ' + (k + 1) + ' of ' + data.actions.length + ' ');
    if (action.kind === 'turn_over') head.appendChild(text('span', 'turn over', 'badge turn'));
    if (action.fallback) head.appendChild(text('span', 'fallback grasp', 'badge'));
    box.appendChild(head);
    const list = document.createElement('dl');
    function row(name, value) {
      if (value === null || value === undefined || value === '') return;
      list.appendChild(text('dt', name));
      list.appendChild(text('dd', String(value)));
    }
    const assembly = data.assemblies[action.assembly];
    row(action.kind === 'subassembly' ? 'subassembly' : action.kind === 'turn_over' ? 'turns' : 'part', action.kind === 'turn_over' ? (action.part || assembly.name) : action.part);
    row('type', action.part_type);
    row('grasp', action.grasp ? action.grasp + (action.fallback ? ' (fallback)' : '') : '');
    row('step', action.step + (action.step_name ? ' “' + action.step_name + '”' : ''));
    row('in', assembly.path ? assembly.name + ' (' + assembly.path.replace(/\.$/, '') + ')' : assembly.name);
    row('lies', action.orientation);
    row('source', action.file + ':' + action.line);
    box.appendChild(list);
  }
  const errors = data.diagnostics.filter(function (d) { return d.severity === 'error'; });
  if (failure || errors.length) {
    const box = document.getElementById('failure');
    box.hidden = false;
    box.appendChild(text('p', failure
      ? (data.actions.length
        ? 'The build stops: the actions up to the step no order builds, and the parts the errors name in red.'
        : 'The build cannot be planned. Shown: the steps before the first one an error names, and the parts the errors name in red.')
      : 'The plan has errors: see below.'));
    const list = document.createElement('ul');
    for (const d of data.diagnostics) {
      const item = document.createElement('li');
      item.appendChild(text('code', d.severity + '[' + d.code + ']'));
      item.appendChild(document.createTextNode(' ' + d.message + ' (' + d.file + ':' + d.line + ')'));
      if (d.help) item.appendChild(text('div', 'help: ' + d.help, 'hint'));
      list.appendChild(item);
    }
    box.appendChild(list);
  }

  const sceneBuilt = performance.now();
  // ---- The view: a camera orbiting the assembly.
  const container = document.getElementById('view');
  const renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  container.appendChild(renderer.domElement);
  camera = new T.PerspectiveCamera(40, 1, 0.002, 50);
  camera.up.set(0, 0, 1);
  // Frame the finished assembly, with the robot's base and the feeder in view.
  show(data.actions.length - 1, Infinity);
  const bounds = new T.Box3();
  groups.forEach(function (g) { bounds.expandByObject(g); });
  if (bounds.isEmpty()) bounds.setFromObject(scene);
  // The finished assembly fills the view: a brick is a brick, not a speck on the table.
  target.copy(bounds.getCenter(new T.Vector3()));
  const radius = Math.max(0.06, bounds.getSize(new T.Vector3()).length() * 0.9);
  // `#zoom=F`: F times closer (below 1, further) than the assembly's own size calls for.
  const zoom = Math.min(20, Math.max(0.02, Number(options.get('zoom') || 1)));
  const orbit = { azimuth: -Math.PI / 3, elevation: 0.55, distance: radius / Math.sin(Math.PI * 20 / 180) / zoom };
  function placeCamera() {
    const c = Math.cos(orbit.elevation);
    camera.position.set(target.x + orbit.distance * c * Math.cos(orbit.azimuth), target.y + orbit.distance * c * Math.sin(orbit.azimuth), target.z + orbit.distance * Math.sin(orbit.elevation));
    camera.lookAt(target);
  }
  function resize() {
    const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestRender();
  }
  let drag = null;
  renderer.domElement.addEventListener('pointerdown', function (e) { drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey }; renderer.domElement.setPointerCapture(e.pointerId); });
  renderer.domElement.addEventListener('pointerup', function () { drag = null; });
  renderer.domElement.addEventListener('contextmenu', function (e) { e.preventDefault(); });
  renderer.domElement.addEventListener('dblclick', function () { follow = true; show(shown.action, shown.time); requestRender(); });
  renderer.domElement.addEventListener('pointermove', function (e) {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      follow = false;
      const scaleBy = orbit.distance / container.clientHeight;
      const right = new T.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
      const up = new T.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
      target.addScaledVector(right, -dx * scaleBy).addScaledVector(up, dy * scaleBy);
    } else {
      orbit.azimuth -= dx * 0.008;
      orbit.elevation = Math.min(1.55, Math.max(-1.2, orbit.elevation + dy * 0.008));
    }
    placeCamera();
    requestRender();
  });
  renderer.domElement.addEventListener('wheel', function (e) {
    e.preventDefault();
    orbit.distance *= Math.exp(e.deltaY * 0.001);
    placeCamera();
    requestRender();
  }, { passive: false });

  // ---- The timeline.
  const scrub = document.getElementById('scrub');
  const clock = document.getElementById('clock');
  const playButton = document.getElementById('play');
  const speed = document.getElementById('speed');
  let now = total; // seconds into the build
  let playing = false;
  function actionAt(time) {
    let k = 0;
    while (k + 1 < starts.length && starts[k + 1] <= time) k++;
    return k;
  }
  function seek(time) {
    now = Math.min(total, Math.max(0, time));
    const k = data.actions.length ? actionAt(Math.min(now, total - 1e-9)) : -1;
    show(k, k >= 0 ? (now >= total ? Infinity : now - starts[k]) : 0);
    scrub.value = total > 0 ? Math.round((now / total) * 1000) : 1000;
    clock.textContent = (k + 1) + ' / ' + data.actions.length + ' · ' + now.toFixed(1) + ' s of ' + total.toFixed(1) + ' s';
    requestRender();
  }
  function toAction(k) {
    k = Math.min(data.actions.length - 1, Math.max(-1, k));
    if (k < 0) { seek(0); show(-1, 0); requestRender(); return; }
    seek(starts[k] + durations[k] - 1e-6);
    show(k, Infinity);
    requestRender();
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? 'pause' : 'play';
    if (on && now >= total) seek(0);
    last = null;
    requestRender();
  }
  document.getElementById('first').onclick = function () { setPlaying(false); seek(0); };
  document.getElementById('last').onclick = function () { setPlaying(false); seek(total); };
  document.getElementById('back').onclick = function () { setPlaying(false); toAction(shown.action - (shown.time === Infinity ? 1 : 1)); };
  document.getElementById('forward').onclick = function () { setPlaying(false); toAction(shown.time === Infinity ? shown.action + 1 : shown.action); };
  playButton.onclick = function () { setPlaying(!playing); };
  scrub.oninput = function () { setPlaying(false); seek((scrub.value / 1000) * total); };
  window.addEventListener('keydown', function (e) {
    if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === 'ArrowRight') document.getElementById('forward').onclick();
    else if (e.key === 'ArrowLeft') document.getElementById('back').onclick();
  });

  // ---- Drawing, on demand, and measured.
  let pending = false, last = null, firstFrame = true;
  // `#measure=N`: play N frames from the start and report the mean time to draw one.
  let measuring = Number(options.get('measure') || 0);
  const frameTimes = [];
  function requestRender() {
    if (!pending) { pending = true; requestAnimationFrame(frame); }
  }
  function frame(stamp) {
    pending = false;
    const started = performance.now();
    if (playing) {
      if (last !== null) seek(now + ((stamp - last) / 1000) * Number(speed.value));
      last = stamp;
      if (now >= total) setPlaying(false);
    }
    renderer.render(scene, camera);
    if (firstFrame) {
      firstFrame = false;
      renderer.getContext().finish();
      // Milliseconds since the page began to load: three.js and the data read, the scene
      // built, the first frame drawn.
      report({ ready: true, script_ms: Math.round(scriptStarted), scene_ms: Math.round(sceneBuilt), first_frame_ms: Math.round(performance.now()) });
    }
    if (measuring) {
      renderer.getContext().finish();
      frameTimes.push(performance.now() - started);
      if (frameTimes.length >= measuring) {
        const sorted = frameTimes.slice().sort(function (a, b) { return a - b; });
        report({ frame_ms: +(frameTimes.reduce(function (a, b) { return a + b; }, 0) / frameTimes.length).toFixed(2), frame_ms_p95: +sorted[Math.floor(sorted.length * 0.95)].toFixed(2), frames_measured: frameTimes.length });
        measuring = 0;
        setPlaying(false);
      }
    }
    if (playing || measuring) requestRender();
  }
  window.addEventListener('resize', resize);
  placeCamera();
  follow = true;
  resize();
  // `#action=K`: the end of action K (from 0, as the plan numbers them); `&at=F`: the
  // fraction F of its way through instead.
  if (options.has('action') && options.has('at')) {
    const k = Math.min(data.actions.length - 1, Math.max(0, Number(options.get('action'))));
    seek(starts[k] + durations[k] * Math.min(0.999, Math.max(0, Number(options.get('at')))));
  } else if (options.has('action')) toAction(Number(options.get('action')));
  else seek(total);
  if (measuring) { seek(0); setPlaying(true); }
  // The first frame now, not at the next animation frame: the page is ready when it opens.
  frame(performance.now());
  report({});
})();
