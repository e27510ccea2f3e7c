// furrow pick: the 68 iBUG landmarks of a mesh placed by hand, offline, on
// three.js (pick/vendor/, copied from Debian's libjs-three). The mesh comes
// as a script (pick/mesh.js calls furrowPick). Click the face to place the
// named point (the five Furrow needs first: outer eye corners, nose tip,
// mouth corners), drag a marker to move it, undo; a placed point's mirror
// is suggested next; landmarks given with the page (a run's
// target_landmarks.csv) are shown for correction. Save writes the CSV that
// target_landmarks_file reads: 68 vertex indices of the file, -1 where none.
//
// Scripted (tests): pick.html?script=36:120,45:377&finish=1 places each
// landmark k at file vertex v by a mouse click where that vertex is drawn,
// through the same handlers as a user's click, then shows the CSV in #csv
// and sets <body data-done="1">.
(function () {
  'use strict';
  var KEY = [36, 45, 30, 48, 54];
  var MIRROR = {};
  (function () {
    var pairs = [[17, 26], [18, 25], [19, 24], [20, 23], [21, 22], [31, 35], [32, 34], [36, 45], [37, 44], [38, 43], [39, 42],
                 [40, 47], [41, 46], [48, 54], [49, 53], [50, 52], [55, 59], [56, 58], [60, 64], [61, 63], [65, 67]];
    for (var k = 0; k <= 16; k++) pairs.push([k, 16 - k]);
    pairs.forEach(function (p) { MIRROR[p[0]] = p[1]; MIRROR[p[1]] = p[0]; });
  })();

  function name(k) {
    var special = { 30: 'nose tip', 33: 'below the nose, middle', 8: 'chin', 27: 'between the eyes (nose bridge top)',
      36: 'right eye, outer corner', 39: 'right eye, inner corner', 42: 'left eye, inner corner', 45: 'left eye, outer corner',
      48: 'mouth, right corner', 54: 'mouth, left corner', 51: 'upper lip, top middle', 57: 'lower lip, bottom middle',
      62: 'upper lip, inner middle', 66: 'lower lip, inner middle', 17: 'right brow, outer end', 21: 'right brow, inner end',
      22: 'left brow, inner end', 26: 'left brow, outer end' };
    if (special[k]) return special[k];
    if (k <= 16) return 'jaw line ' + k + (k < 8 ? ' (right side)' : ' (left side)');
    if (k <= 21) return 'right brow ' + (k - 17);
    if (k <= 26) return 'left brow ' + (k - 22);
    if (k <= 29) return 'nose bridge ' + (k - 27);
    if (k <= 35) return 'below the nose ' + (k - 31);
    if (k <= 41) return 'right eye ' + (k - 36);
    if (k <= 47) return 'left eye ' + (k - 42);
    if (k <= 59) return 'outer lip ' + (k - 48);
    return 'inner lip ' + (k - 60);
  }

  // Where each point sits on the guide figure (the person's right on the left, as a photo shows it).
  function guidePoint(k) {
    var table = {
      36: [54, 78], 37: [63, 73], 38: [73, 73], 39: [82, 78], 40: [73, 83], 41: [63, 83],
      42: [118, 78], 43: [127, 73], 44: [137, 73], 45: [146, 78], 46: [137, 83], 47: [127, 83],
      48: [70, 150], 49: [80, 143], 50: [90, 140], 51: [100, 141], 52: [110, 140], 53: [120, 143], 54: [130, 150],
      55: [120, 158], 56: [110, 162], 57: [100, 163], 58: [90, 162], 59: [80, 158],
      60: [76, 150], 61: [88, 147], 62: [100, 147], 63: [112, 147], 64: [124, 150], 65: [112, 153], 66: [100, 154], 67: [88, 153] };
    if (table[k]) return table[k];
    if (k <= 16) { var t = Math.PI * k / 16; return [100 - 72 * Math.cos(t), 80 + 112 * Math.sin(t)]; }
    if (k <= 21) return [45 + 11 * (k - 17), 56 - 7 * Math.sin(Math.PI * (k - 17) / 4)];
    if (k <= 26) return [111 + 11 * (k - 22), 56 - 7 * Math.sin(Math.PI * (k - 22) / 4)];
    if (k <= 30) return [100, 72 + 13 * (k - 27)];
    return [84 + 8 * (k - 31), k === 33 ? 124 : 121];
  }

  var st = null;

  window.furrowPick = function (d) {
    try {
      start(d);
    } catch (e) {
      document.body.setAttribute('data-errors', String(e && e.message || e));
      throw e;
    }
  };

  function start(d) {
    var THREE = window.THREE;
    var n = d.file_index.length;
    st = { d: d, marks: [], found: [], current: KEY[0], undo: [], markers: [], dragging: -1, down: null };
    st.meshOf = {};
    for (var i = 0; i < n; i++) st.meshOf[d.file_index[i]] = i;
    for (var k = 0; k < 68; k++) {
      var given = d.landmarks && d.landmarks[k] >= 0 ? d.landmarks[k] : -1;
      st.marks.push(given);
      st.found.push(given >= 0);
    }
    st.current = nextUnplaced();
    document.getElementById('name').textContent = d.name;
    document.getElementById('advice').textContent = '--set target_landmarks_file=target_landmarks.csv';

    var container = document.getElementById('view');
    var renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      container.textContent = 'WebGL is not available in this browser: ' + e.message;
    }
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0x1e2227);
    var camera = new THREE.PerspectiveCamera(30, 1, 0.001, 1e6);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 0.6));
    var key = new THREE.DirectionalLight(0xffffff, 0.7);
    camera.add(key);
    key.position.set(0.4, 0.6, 1);
    scene.add(camera);
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(d.positions, 3));
    geometry.setIndex(d.triangles);
    geometry.computeVertexNormals();
    geometry.computeBoundingSphere();
    var mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0xc8c4bc, roughness: 0.8, side: THREE.DoubleSide }));
    scene.add(mesh);
    var sphere = geometry.boundingSphere;
    st.THREE = THREE, st.scene = scene, st.camera = camera, st.mesh = mesh, st.renderer = renderer, st.container = container;
    st.markerRadius = sphere.radius * 0.012;
    st.sphere = sphere;
    camera.near = sphere.radius / 100, camera.far = sphere.radius * 100;
    // Looking at the face: along the face the given landmarks span where
    // there are enough (a scan may be z-up or face any way), else from +z
    // (where the bundled faces and most tools face); the whole mesh in view.
    var facing = faceView();
    if (facing) lookFrom(facing.dir, facing.up);
    else lookFrom(new THREE.Vector3(0, 0, 1), new THREE.Vector3(0, 1, 0));
    if (renderer) {
      container.appendChild(renderer.domElement);
      var resize = function () {
        var w = container.clientWidth || 600, h = container.clientHeight || 600;
        renderer.setSize(w, h);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
        draw();
      };
      window.addEventListener('resize', resize);
      resize();
      // Capture: before OrbitControls sees the press, so a drag on a marker moves it rather than the view.
      container.addEventListener('mousedown', onDown, true);
      document.addEventListener('mousemove', onMove);
      document.addEventListener('mouseup', onUp);
    }
    document.getElementById('side-view').onclick = nextSide;
    document.getElementById('roll-view').onclick = roll;
    document.getElementById('face-view').onclick = function () {
      var f = faceView();
      if (f) lookFrom(f.dir, f.up);
    };
    document.getElementById('skip').onclick = function () { st.current = nextUnplaced(st.current); refresh(); };
    document.getElementById('undo').onclick = undo;
    document.getElementById('clear').onclick = function () { set(st.current, -1); refresh(); };
    document.getElementById('save').onclick = save;
    refresh();
    document.body.setAttribute('data-ready', '1');
    runScript();
  }

  function draw() { if (st && st.renderer) st.renderer.render(st.scene, st.camera); }

  // The camera at `dir` from the mesh's centre (a unit vector), `up` up,
  // the whole mesh in view (view_turns.js).
  function lookFrom(dir, up) {
    if (st.renderer)
      st.controls = furrowViewTurns.lookFrom(st.THREE, st.camera, st.controls, st.renderer.domElement, st.sphere.center,
                                             st.sphere.radius, dir, up, draw);
    else {
      st.camera.position.copy(st.sphere.center).addScaledVector(dir, st.sphere.radius * 4);
      st.camera.up.copy(up);
      st.camera.lookAt(st.sphere.center);
    }
    st.view = { dir: dir.clone(), up: up.clone() };
    document.body.setAttribute('data-view', [dir.x, dir.y, dir.z].map(function (x) { return x.toFixed(3); }).join(','));
    draw();
  }
  // The direction the face looks and its up, from the given landmarks: the
  // outer eye corners (36, 45) and the mouth (its corners 48, 54, or a lip's
  // middle); null without them.
  function faceView() {
    var THREE = st.THREE, p = st.d.positions;
    var at = function (k) {
      var v = st.marks[k];
      return v >= 0 ? new THREE.Vector3(p[3 * v], p[3 * v + 1], p[3 * v + 2]) : null;
    };
    var right = at(36), left = at(45);
    var mouths = [48, 54, 51, 57, 62, 66].map(at).filter(function (m) { return m; });
    if (!right || !left || !mouths.length) return null;
    var mouth = new THREE.Vector3();
    mouths.forEach(function (m) { mouth.add(m); });
    mouth.multiplyScalar(1 / mouths.length);
    var eyes = right.clone().add(left).multiplyScalar(0.5);
    var across = left.clone().sub(right), up = eyes.clone().sub(mouth);
    // The subject's left on the viewer's right: the face looks along across × up.
    var dir = across.clone().cross(up);
    if (dir.lengthSq() === 0) return null;
    dir.normalize();
    up.addScaledVector(dir, -up.dot(dir)).normalize();
    return { dir: dir, up: up };
  }
  // The next of the six sides along the mesh's axes, and a quarter turn
  // about the view: every axis-aligned view in a few clicks.
  function nextSide() {
    var v = furrowViewTurns.nextSide(st.THREE, st.view);
    lookFrom(v.dir, v.up);
  }
  function roll() {
    var v = furrowViewTurns.roll(st.view);
    lookFrom(v.dir, v.up);
  }

  // The vertex under a window position: the nearest corner of the triangle hit first.
  function vertexAt(x, y) {
    var rect = st.renderer.domElement.getBoundingClientRect();
    var ndc = new st.THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1, -((y - rect.top) / rect.height) * 2 + 1);
    var ray = new st.THREE.Raycaster();
    ray.setFromCamera(ndc, st.camera);
    var hit = ray.intersectObject(st.mesh)[0];
    if (!hit) return nearestOnScreen(x, y, 6);  // a rim or hole's border: the ray can pass just beside the surface
    var best = -1, bestD = Infinity, p = st.d.positions;
    [hit.face.a, hit.face.b, hit.face.c].forEach(function (v) {
      var dx = p[3 * v] - hit.point.x, dy = p[3 * v + 1] - hit.point.y, dz = p[3 * v + 2] - hit.point.z, dd = dx * dx + dy * dy + dz * dz;
      if (dd < bestD) bestD = dd, best = v;
    });
    return best;
  }
  // The vertex drawn nearest to a window position, within `pixels` (or -1).
  function nearestOnScreen(x, y, pixels) {
    var best = -1, bestD = pixels * pixels;
    for (var v = 0; v < st.d.file_index.length; v++) {
      var s = screenOf(v), dd = (s[0] - x) * (s[0] - x) + (s[1] - y) * (s[1] - y);
      if (dd < bestD) bestD = dd, best = v;
    }
    return best;
  }
  function screenOf(v) {
    var p = st.d.positions, q = new st.THREE.Vector3(p[3 * v], p[3 * v + 1], p[3 * v + 2]).project(st.camera);
    var rect = st.renderer.domElement.getBoundingClientRect();
    return [rect.left + (q.x + 1) / 2 * rect.width, rect.top + (1 - q.y) / 2 * rect.height];
  }
  function markerNear(x, y) {
    var best = -1, bestD = 8 * 8;
    for (var k = 0; k < 68; k++) {
      if (st.marks[k] < 0) continue;
      var s = screenOf(st.marks[k]), dd = (s[0] - x) * (s[0] - x) + (s[1] - y) * (s[1] - y);
      if (dd < bestD) bestD = dd, best = k;
    }
    return best;
  }

  function onDown(e) {
    if (e.button !== 0) return;
    st.down = [e.clientX, e.clientY];
    var k = markerNear(e.clientX, e.clientY);
    if (k >= 0) {
      st.dragging = k;
      st.dragFrom = [st.marks[k], st.found[k]];
      if (st.controls) st.controls.enabled = false;
    }
  }
  function onMove(e) {
    if (st.dragging < 0) return;
    var v = vertexAt(e.clientX, e.clientY);
    if (v >= 0) st.marks[st.dragging] = v, st.found[st.dragging] = false, refresh();
  }
  function onUp(e) {
    if (!st.down) return;
    var moved = Math.abs(e.clientX - st.down[0]) + Math.abs(e.clientY - st.down[1]);
    st.down = null;
    if (st.dragging >= 0) {
      var k = st.dragging;
      st.dragging = -1;
      if (st.controls) st.controls.enabled = true;
      if (moved > 3) {  // a drag: the marker moved (undo puts it back)
        st.undo.push([k, st.dragFrom[0], st.dragFrom[1]]);
        refresh();
        return;
      }
    }
    if (moved > 3) return;  // the view was turned
    var v = vertexAt(e.clientX, e.clientY);
    if (v < 0) return;
    place(st.current, v);
  }

  function set(k, v) {
    st.undo.push([k, st.marks[k], st.found[k]]);
    st.marks[k] = v, st.found[k] = false;
  }
  function place(k, v) {
    set(k, v);
    // The mirror point next, where it is not placed yet; else the next one missing.
    var m = MIRROR[k];
    st.current = m !== undefined && st.marks[m] < 0 ? m : nextUnplaced(k);
    refresh();
  }
  function undo() {
    var u = st.undo.pop();
    if (!u) return;
    st.marks[u[0]] = u[1], st.found[u[0]] = u[2];
    st.current = u[0];
    refresh();
  }
  function nextUnplaced(after) {
    var order = KEY.slice();
    for (var k = 0; k < 68; k++) if (KEY.indexOf(k) < 0) order.push(k);
    var from = after === undefined ? 0 : order.indexOf(after) + 1;
    for (var i = 0; i < order.length; i++) {
      var c = order[(from + i) % order.length];
      if (st.marks[c] < 0) return c;
    }
    return order[from % order.length];
  }

  function csv() {
    var lines = [];
    for (var k = 0; k < 68; k++) lines.push(st.marks[k] < 0 ? '-1' : String(st.d.file_index[st.marks[k]]));
    return lines.join('\n') + '\n';
  }
  function save() {
    var text = csv();
    document.getElementById('csv').textContent = text;
    var a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([text], { type: 'text/csv' }));
    a.download = 'target_landmarks.csv';
    document.body.appendChild(a);
    a.click();
    a.remove();
  }

  function refresh() {
    var THREE = st.THREE;
    st.markers.forEach(function (m) { st.scene.remove(m); });
    st.markers = [];
    var p = st.d.positions, placed = 0, key = 0;
    for (var k = 0; k < 68; k++) {
      if (st.marks[k] < 0) continue;
      placed++, key += KEY.indexOf(k) >= 0 ? 1 : 0;
      var colour = k === st.current ? 0xff5040 : st.found[k] ? 0xffa030 : 0x4a90ff;
      var m = new THREE.Mesh(new THREE.SphereGeometry(st.markerRadius, 10, 8), new THREE.MeshBasicMaterial({ color: colour }));
      var v = st.marks[k];
      m.position.set(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
      st.scene.add(m);
      st.markers.push(m);
    }
    document.getElementById('current').innerHTML = 'Now: <b>' + st.current + '</b> ' + name(st.current) +
      (KEY.indexOf(st.current) >= 0 ? ' (one of the five needed)' : '');
    document.getElementById('count').textContent = placed + ' of 68 placed, ' + key + ' of the 5 needed' +
      (st.found.some(function (f) { return f; }) ? ' (orange: given with the page, to check)' : '');
    var svg = '<path d="M28,80 A72,112 0 0,0 172,80" fill="none" stroke="#445"/>';
    for (var j = 0; j < 68; j++) {
      var g = guidePoint(j), fill = j === st.current ? '#ff5040' : st.marks[j] < 0 ? '#556' : st.found[j] ? '#ffa030' : '#4a90ff';
      svg += '<circle data-k="' + j + '" cx="' + g[0].toFixed(1) + '" cy="' + g[1].toFixed(1) + '" r="' + (j === st.current ? 4.5 : 3) +
             '" fill="' + fill + '"><title>' + j + ': ' + name(j) + '</title></circle>';
    }
    var guide = document.getElementById('guide');
    guide.innerHTML = svg;
    guide.querySelectorAll('circle').forEach(function (c) {
      c.onclick = function () { st.current = +c.getAttribute('data-k'); refresh(); };
    });
    var list = '';
    for (var i = 0; i < 68; i++)
      list += '<div data-k="' + i + '" class="' + (i === st.current ? 'now ' : '') + (st.marks[i] < 0 ? '' : st.found[i] ? 'found' : 'placed') +
              '">' + i + ' ' + name(i) + '</div>';
    var el = document.getElementById('list');
    el.innerHTML = list;
    el.querySelectorAll('div').forEach(function (dv) {
      dv.onclick = function () { st.current = +dv.getAttribute('data-k'); refresh(); };
    });
    draw();
  }

  // pick.html?script=K:V,K:V&finish=1 (V: file vertex indices)
  function runScript() {
    var q = new URLSearchParams(window.location.search);
    var script = q.get('script');
    if (!script) return;
    var clicked = 0;
    script.split(',').forEach(function (entry) {
      var kv = entry.split(':'), k = +kv[0], v = st.meshOf[+kv[1]];
      if (v === undefined) throw new Error('script: file vertex ' + kv[1] + ' is not in the mesh');
      st.current = k;
      var s = screenOf(v), target = st.renderer.domElement;
      ['mousedown', 'mouseup'].forEach(function (type) {
        target.dispatchEvent(new MouseEvent(type, { clientX: s[0], clientY: s[1], button: 0, bubbles: true, cancelable: true }));
      });
      clicked++;
    });
    document.body.setAttribute('data-clicks', String(clicked));
    if (q.get('finish')) {
      document.getElementById('csv').textContent = csv();
      document.body.setAttribute('data-done', '1');
    }
  }
})();
