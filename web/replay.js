// The cdpr replay page: a 3D view of one or several recorded runs, a timeline and two live plots.
// Data: the JSON block #cdpr-data written by cdpr::io::replay_html (format "cdpr-replay-1"); world
// frame z up, lengths in m, angles in rad (R = Rz(yaw)·Ry(pitch)·Rx(roll)), tensions in N.
// Every text that comes from an input file is set with textContent, never parsed as HTML.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('cdpr-data').textContent);
  const robot = data.robot;
  const runs = data.runs;
  const numCables = robot.tension_min.length;
  const runColors = ['#4fc3f7', '#ffb74d', '#aed581', '#f06292', '#ba68c8', '#fff176'];
  const stateElement = document.getElementById('cdpr-state');

  // ---- time bounds and sampling -------------------------------------------------------------
  const tStart = Math.min(...runs.map((r) => r.t[0]));
  const tEnd = Math.max(...runs.map((r) => r.t[r.t.length - 1]));

  //! Index k with t[k] <= t < t[k+1] (clamped to the record), by bisection.
  function bracket(times, t) {
    if (t <= times[0]) return 0;
    const last = times.length - 1;
    if (t >= times[last]) return last;
    let lo = 0, hi = last;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  //! Linear interpolation of `width` interleaved channels of `values` at time t.
  function sampleAt(run, values, width, t) {
    const k = bracket(run.t, t);
    const out = new Array(width);
    if (k >= run.t.length - 1 || t <= run.t[k]) {
      for (let c = 0; c < width; ++c) out[c] = values[k * width + c];
      return out;
    }
    const s = (t - run.t[k]) / (run.t[k + 1] - run.t[k]);
    for (let c = 0; c < width; ++c) {
      const a = values[k * width + c], b = values[(k + 1) * width + c];
      out[c] = a + s * (b - a);
    }
    return out;
  }

  // ---- text (all from input files: textContent only) ------------------------------------------
  document.getElementById('title').textContent = 'robot ' + robot.name;
  document.getElementById('subtitle').textContent = 'scenario ' + data.scenario.file;
  document.title = 'cdpr replay: ' + robot.name;
  document.getElementById('tension-source').textContent = data.tension_source;
  const tensionLow = Math.min(...robot.tension_min), tensionHigh = Math.max(...robot.tension_max);
  document.getElementById('tmin').textContent = 'τmin ' + tensionLow.toFixed(0) + ' N';
  document.getElementById('tmax').textContent = 'τmax ' + tensionHigh.toFixed(0) + ' N';
  const stopped = runs.filter((r) => !r.complete);
  document.getElementById('status').textContent = stopped
    .map((r) => r.controller + ' stopped at t = ' + r.stop_time.toFixed(3) + ' s: ' + r.message)
    .join('; ');

  // ---- colours --------------------------------------------------------------------------------
  // A perceptual blue→green→yellow ramp for τmin..τmax; slack and saturated get colours off it.
  const ramp = [[0.23, 0.30, 0.75], [0.13, 0.57, 0.55], [0.37, 0.79, 0.38], [0.99, 0.91, 0.14]];
  function rampColor(s) {
    s = Math.min(1, Math.max(0, s)) * (ramp.length - 1);
    const i = Math.min(ramp.length - 2, Math.floor(s)), f = s - i;
    return ramp[i].map((a, c) => a + f * (ramp[i + 1][c] - a));
  }
  const slackRgb = [1.0, 0.25, 1.0], saturatedRgb = [1.0, 0.13, 0.13];
  //! Within this fraction of the range of a limit a cable counts as slack or saturated.
  const limitBand = 0.005;
  function cableStatus(i, tension) {
    const lo = robot.tension_min[i], hi = robot.tension_max[i], band = limitBand * (hi - lo);
    if (tension <= lo + band) return 'slack';
    if (tension >= hi - band) return 'saturated';
    return 'normal';
  }
  function tensionRgb(i, tension) {
    const status = cableStatus(i, tension);
    if (status === 'slack') return slackRgb;
    if (status === 'saturated') return saturatedRgb;
    return rampColor((tension - robot.tension_min[i]) / (robot.tension_max[i] - robot.tension_min[i]));
  }
  (function drawColorbar() {
    const canvas = document.getElementById('colorbar');
    const g = canvas.getContext('2d');
    for (let x = 0; x < canvas.width; ++x) {
      const c = rampColor(x / (canvas.width - 1)).map((v) => Math.round(255 * v));
      g.fillStyle = 'rgb(' + c.join(',') + ')';
      g.fillRect(x, 0, 1, canvas.height);
    }
  })();

  // ---- geometry -------------------------------------------------------------------------------
  function rotation(roll, pitch, yaw) {
    return new THREE.Matrix4().makeRotationFromEuler(new THREE.Euler(roll, pitch, yaw, 'ZYX'));
  }
  const anchors = [], attachments = [];
  for (let i = 0; i < numCables; ++i) {
    anchors.push(new THREE.Vector3(robot.anchors[3 * i], robot.anchors[3 * i + 1], robot.anchors[3 * i + 2]));
    attachments.push(new THREE.Vector3(robot.attachments[3 * i], robot.attachments[3 * i + 1],
                                       robot.attachments[3 * i + 2]));
  }
  const frameBox = new THREE.Box3().setFromPoints(anchors);
  const frameSize = frameBox.getSize(new THREE.Vector3());
  const frameDiagonal = frameSize.length();
  const platformBox = new THREE.Box3().setFromPoints(attachments);
  const platformSize = platformBox.getSize(new THREE.Vector3());
  const minThickness = 0.02 * frameDiagonal;
  platformSize.set(Math.max(platformSize.x, minThickness), Math.max(platformSize.y, minThickness),
                   Math.max(platformSize.z, minThickness));
  const platformCenter = platformBox.getCenter(new THREE.Vector3());

  // ---- the 3D view (optional: the timeline and the state work without WebGL) ------------------
  const view = document.getElementById('view');
  let renderer = null, scene = null, camera = null, controls = null;
  const runViews = [];
  let gustArrow = null;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    renderer = null;
    document.getElementById('message').textContent =
      'This browser gives no WebGL: the 3D view is off; the timeline and the plots still work.';
  }
  if (renderer) {
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0x15181d);
    view.insertBefore(renderer.domElement, view.firstChild);
    scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(1, -2, 3);
    scene.add(sun);
    const frameCenter = frameBox.getCenter(new THREE.Vector3());
    // Look between the frame's centre and the middle of the path, from the front, a little above.
    const pathBox = new THREE.Box3();
    for (let k = 0; k < runs[0].t.length; ++k)
      pathBox.expandByPoint(new THREE.Vector3(runs[0].ref[6 * k], runs[0].ref[6 * k + 1], runs[0].ref[6 * k + 2]));
    const lookAt = frameCenter.clone().lerp(pathBox.getCenter(new THREE.Vector3()), 0.3);
    camera = new THREE.PerspectiveCamera(45, 1, 0.01 * frameDiagonal, 20 * frameDiagonal);
    camera.up.set(0, 0, 1);
    camera.position.copy(lookAt).add(new THREE.Vector3(1.1, -1.5, 0.55).normalize().multiplyScalar(frameDiagonal * 1.3));
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(lookAt);
    controls.update();
    controls.addEventListener('change', requestRender);

    // The frame: the box spanned by the drawing points, and the drawing points themselves.
    scene.add(new THREE.Box3Helper(frameBox, new THREE.Color(0x5a6270)));
    const anchorGeometry = new THREE.SphereBufferGeometry(0.008 * frameDiagonal, 12, 8);
    const anchorMaterial = new THREE.MeshLambertMaterial({ color: 0xd0d4da });
    for (const a of anchors) {
      const m = new THREE.Mesh(anchorGeometry, anchorMaterial);
      m.position.copy(a);
      scene.add(m);
    }
    const ground = new THREE.GridHelper(frameDiagonal, 20, 0x3a404a, 0x2a2f37);
    ground.rotation.x = Math.PI / 2;
    ground.position.set(frameCenter.x, frameCenter.y, frameBox.min.z);
    scene.add(ground);
    scene.add(new THREE.AxesHelper(0.1 * frameDiagonal));

    // The reference path (the same for every run).
    const ref = runs[0].ref;
    const refPoints = [];
    for (let k = 0; k < runs[0].t.length; ++k) refPoints.push(new THREE.Vector3(ref[6 * k], ref[6 * k + 1], ref[6 * k + 2]));
    scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(refPoints),
                             new THREE.LineDashedMaterial({ color: 0xe0e0e0, dashSize: 0.01 * frameDiagonal,
                                                            gapSize: 0.006 * frameDiagonal }))
                .computeLineDistances());

    for (let r = 0; r < runs.length; ++r) {
      const color = new THREE.Color(runColors[r % runColors.length]);
      const group = new THREE.Group();
      // The platform: a box around the attachment points, with its axes.
      const platform = new THREE.Group();
      const boxGeometry = new THREE.BoxBufferGeometry(platformSize.x, platformSize.y, platformSize.z);
      const box = new THREE.Mesh(boxGeometry, new THREE.MeshLambertMaterial({ color, transparent: true, opacity: 0.45 }));
      box.position.copy(platformCenter);
      platform.add(box);
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(boxGeometry), new THREE.LineBasicMaterial({ color }));
      edges.position.copy(platformCenter);
      platform.add(edges);
      platform.add(new THREE.AxesHelper(0.6 * Math.max(platformSize.x, platformSize.y, platformSize.z)));
      platform.matrixAutoUpdate = false;
      group.add(platform);
      // The cables: one line each, coloured by tension; slack ones dashed.
      const cables = [];
      for (let i = 0; i < numCables; ++i) {
        const geometry = new THREE.BufferGeometry().setFromPoints([anchors[i].clone(), anchors[i].clone()]);
        const solid = new THREE.LineBasicMaterial({ color: 0xffffff });
        const dashed = new THREE.LineDashedMaterial({ color: 0xffffff, dashSize: 0.015 * frameDiagonal,
                                                      gapSize: 0.01 * frameDiagonal });
        const line = new THREE.Line(geometry, solid);
        line.frustumCulled = false;
        group.add(line);
        cables.push({ line, solid, dashed });
      }
      // The travelled path, drawn up to the instant shown.
      const run = runs[r];
      const travelled = [];
      for (let k = 0; k < run.t.length; ++k) travelled.push(new THREE.Vector3(run.pose[6 * k], run.pose[6 * k + 1], run.pose[6 * k + 2]));
      const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(travelled), new THREE.LineBasicMaterial({ color }));
      path.frustumCulled = false;
      group.add(path);
      scene.add(group);
      runViews.push({ group, platform, cables, path });
    }
    gustArrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.2 * frameDiagonal, 0xffa000,
                                      0.07 * frameDiagonal, 0.035 * frameDiagonal);
    gustArrow.visible = false;
    scene.add(gustArrow);
  }

  // ---- runs shown -----------------------------------------------------------------------------
  const shown = runs.map(() => true);
  const runsBox = document.getElementById('runs');
  runs.forEach((run, r) => {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.addEventListener('change', () => {
      shown[r] = box.checked;
      if (runViews[r]) runViews[r].group.visible = box.checked;
      showTime(currentTime);
    });
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = runColors[r % runColors.length];
    label.append(box, swatch, document.createTextNode(run.controller));
    runsBox.append(label);
  });
  function firstShownRun() {
    const r = shown.indexOf(true);
    return r < 0 ? 0 : r;
  }

  // ---- plots ----------------------------------------------------------------------------------
  function fitCanvas(canvas) {
    const w = Math.max(50, Math.round(canvas.clientWidth)), h = Math.max(30, Math.round(canvas.clientHeight));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  }
  //! Draws series (arrays of [t, value]) with a time cursor; y from lo to hi.
  function drawPlot(canvas, title, unit, series, lo, hi, t, guides) {
    fitCanvas(canvas);
    const g = canvas.getContext('2d');
    const w = canvas.width, h = canvas.height, left = 46, right = 6, top = 16, bottom = 14;
    g.clearRect(0, 0, w, h);
    const x = (tt) => left + (w - left - right) * (tt - tStart) / Math.max(1e-12, tEnd - tStart);
    const y = (v) => top + (h - top - bottom) * (1 - (v - lo) / Math.max(1e-300, hi - lo));
    g.font = '11px system-ui, sans-serif';
    g.fillStyle = '#aab2bd';
    g.fillText(title, left, 11);
    g.fillText(hi.toPrecision(3) + ' ' + unit, 2, top + 4);
    g.fillText(lo.toPrecision(3), 2, h - bottom);
    g.fillText(tStart.toFixed(1) + ' s', left, h - 2);
    g.fillText(tEnd.toFixed(1) + ' s', w - right - 34, h - 2);
    g.strokeStyle = '#333a44';
    g.strokeRect(left, top, w - left - right, h - top - bottom);
    for (const guide of guides) {
      g.strokeStyle = guide.color;
      g.setLineDash([4, 3]);
      g.beginPath(); g.moveTo(left, y(guide.value)); g.lineTo(w - right, y(guide.value)); g.stroke();
    }
    g.setLineDash([]);
    for (const s of series) {
      g.strokeStyle = s.color;
      g.beginPath();
      for (let k = 0; k < s.t.length; ++k) {
        if (k === 0) g.moveTo(x(s.t[k]), y(s.v(k))); else g.lineTo(x(s.t[k]), y(s.v(k)));
      }
      g.stroke();
    }
    g.strokeStyle = '#ffffff';
    g.beginPath(); g.moveTo(x(t), top); g.lineTo(x(t), h - bottom); g.stroke();
  }
  const maxError = Math.max(1e-9, ...runs.map((r) => Math.max(...r.e_trans.map((e) => e ?? 0))));
  function drawPlots(t) {
    const errorSeries = [];
    runs.forEach((run, r) => {
      if (shown[r]) errorSeries.push({ t: run.t, v: (k) => 1e3 * run.e_trans[k], color: runColors[r % runColors.length] });
    });
    drawPlot(document.getElementById('plot-error'), 'translation error ‖p_ref − p‖', 'mm', errorSeries, 0,
             1e3 * maxError, t, []);
    const r0 = firstShownRun(), run = runs[r0];
    const tensionSeries = [];
    for (let i = 0; i < numCables; ++i) {
      const c = rampColor(i / Math.max(1, numCables - 1)).map((v) => Math.round(255 * v));
      tensionSeries.push({ t: run.t, v: (k) => run.tension[k * numCables + i], color: 'rgb(' + c.join(',') + ')' });
    }
    // The axis reaches the largest tension of the run, not only τmax: elastic cables can carry
    // far more than the commands' limit, and that must show.
    if (run.tensionPeak === undefined) {
      run.tensionPeak = -Infinity;
      for (const v of run.tension) if (v > run.tensionPeak) run.tensionPeak = v;
    }
    const runHigh = Math.max(tensionHigh, run.tensionPeak);
    drawPlot(document.getElementById('plot-tension'), 'tensions of ' + run.controller + ' (' + data.tension_source + ')',
             'N', tensionSeries, 0, 1.05 * runHigh, t,
             [{ value: tensionLow, color: '#ff40ff' }, { value: tensionHigh, color: '#ff2020' }]);
  }

  // ---- showing an instant ---------------------------------------------------------------------
  let currentTime = tStart;
  let renderPending = false;
  function requestRender() {
    if (renderer && !renderPending) {
      renderPending = true;
      window.requestAnimationFrame(renderNow);
    }
  }
  function renderNow() {
    renderPending = false;
    const w = view.clientWidth, h = view.clientHeight;
    const size = renderer.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) {
      renderer.setSize(w, h);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
  }
  function activeWrench(t) {
    const f = [0, 0, 0];
    for (const d of data.scenario.disturbances) {
      if (t >= d.start && t < d.start + d.duration) for (let c = 0; c < 3; ++c) f[c] += d.wrench[c];
    }
    return f;
  }

  function showTime(t) {
    t = Math.min(tEnd, Math.max(tStart, t));
    currentTime = t;
    const r0 = firstShownRun();
    const pose0 = sampleAt(runs[r0], runs[r0].pose, 6, t);
    stateElement.setAttribute('data-t', String(t));
    stateElement.setAttribute('data-pose', JSON.stringify(pose0));
    document.getElementById('slider').value = String((t - tStart) / Math.max(1e-12, tEnd - tStart));
    const force = activeWrench(t);
    const forceNorm = Math.hypot(force[0], force[1], force[2]);
    document.getElementById('time').textContent = 't = ' + t.toFixed(3) + ' s' +
      (forceNorm > 0 ? ', disturbance ' + forceNorm.toFixed(0) + ' N' : '');
    if (renderer) {
      runs.forEach((run, r) => {
        const v = runViews[r];
        const pose = sampleAt(run, run.pose, 6, t);
        const tension = sampleAt(run, run.tension, numCables, t);
        const m = rotation(pose[3], pose[4], pose[5]).setPosition(pose[0], pose[1], pose[2]);
        v.platform.matrix.copy(m);
        v.platform.matrixWorldNeedsUpdate = true;
        for (let i = 0; i < numCables; ++i) {
          const cable = v.cables[i];
          const end = attachments[i].clone().applyMatrix4(m);
          const position = cable.line.geometry.attributes.position;
          position.setXYZ(1, end.x, end.y, end.z);
          position.needsUpdate = true;
          const slack = cableStatus(i, tension[i]) === 'slack';
          cable.line.material = slack ? cable.dashed : cable.solid;
          cable.line.material.color.setRGB(...tensionRgb(i, tension[i]));
          if (slack) cable.line.computeLineDistances();
        }
        v.path.geometry.setDrawRange(0, bracket(run.t, t) + 1);
      });
      gustArrow.visible = forceNorm > 0;
      if (forceNorm > 0) {
        const dir = new THREE.Vector3(force[0], force[1], force[2]).normalize();
        gustArrow.setDirection(dir);
        // The arrow points at the platform: it pushes from outside.
        gustArrow.position.set(pose0[0], pose0[1], pose0[2]).addScaledVector(dir, -0.2 * frameDiagonal);
      }
      requestRender();
    }
    drawPlots(t);
  }

  // ---- timeline -------------------------------------------------------------------------------
  let playing = false, lastWall = 0;
  const playButton = document.getElementById('play');
  const speed = document.getElementById('speed');
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? 'pause' : 'play';
    if (on) {
      if (currentTime >= tEnd) showTime(tStart);
      lastWall = performance.now();
      window.requestAnimationFrame(tick);
    }
  }
  function tick(now) {
    if (!playing) return;
    const dt = Math.max(0, (now - lastWall) / 1000);
    lastWall = now;
    showTime(currentTime + dt * Number(speed.value));
    if (currentTime >= tEnd) setPlaying(false); else window.requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', () => setPlaying(!playing));
  document.getElementById('slider').addEventListener('input', (e) => {
    setPlaying(false);
    showTime(tStart + Number(e.target.value) * (tEnd - tStart));
  });
  document.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target.tagName !== 'SELECT') { e.preventDefault(); setPlaying(!playing); }
  });

  //! replay.html#t=SECONDS opens at that instant (and a new #t= seeks there).
  function timeFromHash() {
    const m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
    const t = m ? Number(m[1]) : NaN;
    return Number.isFinite(t) ? t : null;
  }
  window.addEventListener('hashchange', () => {
    const t = timeFromHash();
    if (t !== null) { setPlaying(false); showTime(t); }
  });
  window.addEventListener('resize', () => { showTime(currentTime); });
  const t0 = timeFromHash();
  showTime(t0 === null ? tStart : t0);
})();
