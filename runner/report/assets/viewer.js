// The run page's 3D viewer on three.js (report/vendor/, copied from Debian's
// libjs-three): rotate and zoom (OrbitControls), a frame slider over the
// frames `furrow report` prepared, wrinkles on/off (the mesh's coarse shape)
// and colour by wrinkle displacement; and an exported GLB played with its
// clip (GLTFLoader, AnimationMixer: play/pause, a time slider, ?t=SECONDS
// to stop at a time). Mesh data arrives as scripts (report/meshes/ID.js
// call furrowMesh, ID.glb.js furrowGlb), loaded only when shown.
(function () {
  'use strict';
  var meshes = {}, waiting = {}, glbs = {}, glbWaiting = {};

  function decode(b64, Type) {
    var bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  window.furrowMesh = function (id, d) {
    meshes[id] = {
      vertices: d.vertices, faces: d.faces,
      positions: decode(d.positions, Float32Array), indices: decode(d.indices, Uint32Array),
      wrinkle: d.wrinkle ? decode(d.wrinkle, Float32Array) : null, wrinkleName: d.wrinkle_name, wrinkleMax: d.wrinkle_max || 0,
      coarse: d.coarse ? decode(d.coarse, Float32Array) : null
    };
    (waiting[id] || []).forEach(function (f) { f(meshes[id]); });
    delete waiting[id];
  };
  window.furrowGlb = function (id, b64) {
    glbs[id] = decode(b64, Uint8Array).buffer;
    (glbWaiting[id] || []).forEach(function (f) { f(glbs[id]); });
    delete glbWaiting[id];
  };
  function loadScript(src) {
    return new Promise(function (resolve, reject) {
      var s = document.createElement('script');
      s.src = src;
      s.onload = resolve;
      s.onerror = function () { reject(new Error('cannot load ' + src)); };
      document.head.appendChild(s);
    });
  }
  function loadThree() {
    if (window.THREE && window.THREE.OrbitControls) return Promise.resolve();
    return loadScript('report/vendor/three.min.js').then(function () { return loadScript('report/vendor/OrbitControls.js'); });
  }
  function loadGlb(output) {
    if (glbs[output.id]) return Promise.resolve(glbs[output.id]);
    var loader = window.THREE.GLTFLoader ? Promise.resolve() : loadScript('report/vendor/GLTFLoader.js');
    return loader.then(function () {
      return new Promise(function (resolve, reject) {
        (glbWaiting[output.id] = glbWaiting[output.id] || []).push(resolve);
        loadScript(output.script).catch(reject);
      });
    });
  }
  function loadMesh(frame) {
    if (meshes[frame.id]) return Promise.resolve(meshes[frame.id]);
    return new Promise(function (resolve, reject) {
      (waiting[frame.id] = waiting[frame.id] || []).push(resolve);
      loadScript(frame.script).catch(reject);
    });
  }

  // Blue (into the surface) - white - red (out of it), symmetric about 0.
  function ramp(t) {
    t = Math.max(-1, Math.min(1, t));
    return t >= 0 ? [1, 1 - t, 1 - t] : [1 + t, 1 + t, 1];
  }

  var state = null;  // the one viewer on the page

  function setup(container) {
    var THREE = window.THREE;
    var renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      container.textContent = 'WebGL is not available in this browser: ' + e.message;
      document.body.setAttribute('data-viewer', 'no-webgl');
      return null;
    }
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0x1e2227);
    var camera = new THREE.PerspectiveCamera(30, 1, 0.001, 1000);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 0.55));
    var key = new THREE.DirectionalLight(0xffffff, 0.75);
    camera.add(key);
    key.position.set(0.4, 0.6, 1);
    scene.add(camera);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.enableDamping = false;
    var s = { THREE: THREE, renderer: renderer, scene: scene, camera: camera, controls: controls, container: container, mesh: null, fitted: null };
    var draw = function () { renderer.render(scene, camera); };
    s.draw = draw;
    controls.addEventListener('change', draw);
    var resize = function () {
      var w = container.clientWidth || 800, h = container.clientHeight || 560;
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      draw();
    };
    s.resize = resize;
    window.addEventListener('resize', resize);
    resize();
    return s;
  }

  function controlsFor(output, frameIndex) {
    var box = document.getElementById('viewer-controls');
    box.innerHTML = '';
    var title = document.createElement('b');
    title.textContent = output.name + '  ';
    box.appendChild(title);
    var slider = null;
    if (output.frames.length > 1) {
      slider = document.createElement('input');
      slider.type = 'range'; slider.min = 0; slider.max = output.frames.length - 1; slider.value = frameIndex;
      slider.id = 'viewer-frame';
      box.appendChild(document.createTextNode('frame '));
      box.appendChild(slider);
    }
    var frameLabel = document.createElement('span');
    box.appendChild(frameLabel);
    var f0 = output.frames[0];
    // ?wrinkles=0 and ?colour=1 preset the toggles (links, screenshots).
    var params = new URLSearchParams(window.location.search);
    var wr = null, col = null;
    if (f0.coarse) {
      var l1 = document.createElement('label');
      wr = document.createElement('input'); wr.type = 'checkbox'; wr.checked = params.get('wrinkles') !== '0'; wr.id = 'viewer-wrinkles';
      l1.appendChild(wr); l1.appendChild(document.createTextNode(' wrinkles'));
      box.appendChild(l1);
    }
    if (f0.wrinkle) {
      var l2 = document.createElement('label');
      col = document.createElement('input'); col.type = 'checkbox'; col.checked = params.get('colour') === '1'; col.id = 'viewer-colour';
      l2.appendChild(col); l2.appendChild(document.createTextNode(' colour by displacement'));
      box.appendChild(l2);
    }
    // A mesh written z-up or facing -z: turn the view to any side (view_turns.js).
    [['next side', 'side'], ['roll', 'roll']].forEach(function (b) {
      var button = document.createElement('button');
      button.textContent = b[0];
      button.id = 'viewer-' + b[1];
      button.onclick = function () { turn(b[1]); };
      box.appendChild(button);
    });
    var update = function () { show(output, slider ? Number(slider.value) : 0, { wrinkles: wr ? wr.checked : true, colour: col ? col.checked : false }, frameLabel); };
    [slider, wr, col].forEach(function (c) { if (c) c.addEventListener('input', update); });
    return update;
  }

  function turn(how) {
    var s = state;
    if (!s || !s.bounds) return;
    var v = how === 'roll' ? furrowViewTurns.roll(s.view) : furrowViewTurns.nextSide(s.THREE, s.view);
    s.controls = furrowViewTurns.lookFrom(s.THREE, s.camera, s.controls, s.renderer.domElement, s.bounds.center, s.bounds.radius,
                                          v.dir, v.up, s.draw);
    s.view = v;
    document.body.setAttribute('data-viewer-view', [v.dir.x, v.dir.y, v.dir.z].join(','));
    s.draw();
  }

  // What the viewer shows goes: a mesh, or a played GLB and its clock.
  function clear(s) {
    if (s.mesh) {
      s.scene.remove(s.mesh);
      s.mesh.traverse(function (o) { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); });
      s.mesh = null;
    }
    s.mixer = null;
  }

  function fit(s, bs, name) {
    var THREE = s.THREE;
    var d = bs.radius / Math.sin(s.camera.fov * Math.PI / 360);
    s.controls.target.copy(bs.center);
    s.camera.position.set(bs.center.x, bs.center.y, bs.center.z + d * 1.05);
    s.camera.near = d / 100; s.camera.far = d * 10;
    s.camera.updateProjectionMatrix();
    s.controls.update();
    s.fitted = name;
    s.bounds = bs.clone();
    s.view = { dir: new THREE.Vector3(0, 0, 1), up: new THREE.Vector3(0, 1, 0) };
  }

  // A GLB with its first clip: playing, or stopped at `at` seconds (?t=).
  function play(output, at) {
    var s = state, THREE = s.THREE;
    var box = document.getElementById('viewer-controls');
    box.innerHTML = '';
    var title = document.createElement('b');
    title.textContent = output.name + '  ';
    box.appendChild(title);
    var button = document.createElement('button');
    button.id = 'viewer-play';
    var slider = document.createElement('input');
    slider.type = 'range'; slider.min = 0; slider.step = 0.001; slider.id = 'viewer-time';
    var label = document.createElement('span');
    box.appendChild(button); box.appendChild(document.createTextNode(' time ')); box.appendChild(slider); box.appendChild(label);
    document.getElementById('viewer-legend').textContent = 'drag: rotate, wheel: zoom, right drag: pan | ' + output.file;
    loadGlb(output).then(function (buffer) {
      new THREE.GLTFLoader().parse(buffer, '', function (gltf) {
        clear(s);
        var root = gltf.scene;
        root.traverse(function (o) {
          if (!o.isMesh) return;
          var morphs = !!(o.geometry.morphAttributes && o.geometry.morphAttributes.position);
          o.material = new THREE.MeshPhongMaterial({ color: 0xd8c0a8, specular: 0x222222, shininess: 18, side: THREE.DoubleSide,
                                                     morphTargets: morphs, morphNormals: morphs && !!o.geometry.morphAttributes.normal });
        });
        s.mesh = root;
        s.scene.add(root);
        // Framed on the first frame's own positions: three's bounds of a
        // mesh with morph targets widen by every target's reach (one per frame here).
        var box = new THREE.Box3(), bs = new THREE.Sphere();
        root.updateMatrixWorld(true);
        root.traverse(function (o) {
          if (o.isMesh) box.union(new THREE.Box3().setFromBufferAttribute(o.geometry.attributes.position).applyMatrix4(o.matrixWorld));
        });
        box.getBoundingSphere(bs);
        fit(s, bs, output.name);
        var clip = gltf.animations[0];
        var duration = clip ? clip.duration : 0;
        slider.max = duration;
        var mixer = clip ? new THREE.AnimationMixer(root) : null;
        if (mixer) mixer.clipAction(clip).play();
        s.mixer = mixer;
        var paused = at !== null && at !== undefined && !isNaN(at);
        var time = paused ? Math.min(Math.max(at, 0), duration) : 0;
        var setTime = function (t) {
          time = t;
          if (mixer) mixer.setTime(duration > 0 ? t % (duration + 1e-9) : 0);
          slider.value = t;
          label.textContent = ' ' + t.toFixed(2) + ' / ' + duration.toFixed(2) + ' s  ';
          s.draw();
          document.body.setAttribute('data-viewer-time', t.toFixed(3));
        };
        var last = null;
        var tick = function (now) {
          if (s.mixer !== mixer || paused) return;  // another output shown, or stopped
          if (last !== null) setTime((time + (now - last) / 1000) % (duration > 0 ? duration : 1));
          last = now;
          window.requestAnimationFrame(tick);
        };
        var toggle = function (stop) {
          paused = stop;
          button.textContent = paused ? 'play' : 'pause';
          last = null;
          if (!paused) window.requestAnimationFrame(tick);
        };
        button.onclick = function () { toggle(!paused); };
        slider.addEventListener('input', function () { toggle(true); setTime(Number(slider.value)); });
        setTime(time);
        toggle(paused);
        document.body.setAttribute('data-viewer', 'drawn');
      }, function (e) { console.error('viewer: ' + output.file + ': ' + (e && e.message || e)); });
    }).catch(function (e) { console.error('viewer: ' + e.message); });
  }

  function show(output, index, opts, frameLabel) {
    var frame = output.frames[Math.max(0, Math.min(output.frames.length - 1, index))];
    frameLabel.textContent = ' ' + frame.frame + ' (' + frame.vertices + ' vertices, ' + frame.faces + ' triangles)  ';
    loadMesh(frame).then(function (m) {
      var s = state, THREE = s.THREE;
      var geo = new THREE.BufferGeometry();
      var pos = (!opts.wrinkles && m.coarse) ? m.coarse : m.positions;
      geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      geo.setIndex(new THREE.BufferAttribute(m.indices, 1));
      geo.computeVertexNormals();
      var legend = document.getElementById('viewer-legend');
      var material;
      if (opts.colour && m.wrinkle) {
        var amp = m.wrinkleMax > 0 ? m.wrinkleMax : 1, colors = new Float32Array(m.vertices * 3);
        for (var i = 0; i < m.vertices; i++) {
          var c = ramp(m.wrinkle[i] / amp);
          colors[3 * i] = c[0]; colors[3 * i + 1] = c[1]; colors[3 * i + 2] = c[2];
        }
        geo.setAttribute('color', new THREE.BufferAttribute(colors, 3));
        material = new THREE.MeshPhongMaterial({ vertexColors: THREE.VertexColors, shininess: 10, side: THREE.DoubleSide });
        legend.innerHTML = '';
        legend.appendChild(document.createTextNode(m.wrinkleName + ': -' + amp.toPrecision(3)));
        var r = document.createElement('span'); r.className = 'ramp'; legend.appendChild(r);
        legend.appendChild(document.createTextNode('+' + amp.toPrecision(3) + ' (mesh units, along the normals)'));
      } else {
        material = new THREE.MeshPhongMaterial({ color: 0xd8c0a8, specular: 0x222222, shininess: 18, side: THREE.DoubleSide });
        legend.textContent = 'drag: rotate, wheel: zoom, right drag: pan' + (m.coarse ? (opts.wrinkles ? ' | wrinkled' : ' | coarse (wrinkles off)') : '');
      }
      clear(s);
      s.mesh = new THREE.Mesh(geo, material);
      s.scene.add(s.mesh);
      if (s.fitted !== output.name) {  // frame the first shape; later frames keep the view
        if (s.view && !(s.view.dir.z === 1 && s.view.up.y === 1))  // turned for another output: upright controls again
          s.controls = furrowViewTurns.lookFrom(THREE, s.camera, s.controls, s.renderer.domElement, new THREE.Vector3(), 1,
                                                new THREE.Vector3(0, 0, 1), new THREE.Vector3(0, 1, 0), s.draw);
        geo.computeBoundingSphere();
        fit(s, geo.boundingSphere, output.name);
        // ?turns=side,roll presets the view buttons (links, screenshots), once.
        var turns = new URLSearchParams(window.location.search).get('turns');
        if (turns && !s.turned) {
          s.turned = true;
          turns.split(',').forEach(turn);
        }
      }
      s.draw();
      document.body.setAttribute('data-viewer', 'drawn');
    }).catch(function (e) { console.error('viewer: ' + e.message); });
  }

  // three.js loaded and the one viewer set up, then `then`.
  function withViewer(then) {
    var container = document.getElementById('viewer-canvas');
    document.body.setAttribute('data-viewer', 'loading');
    loadThree().then(function () {
      if (!state) state = setup(container);
      if (!state) return;
      state.resize();
      then();
    }).catch(function (e) { console.error('viewer: ' + e.message); });
  }

  window.FurrowViewer = {
    // A GLB output (report's kind 'gltf'), playing; stopped at `at` seconds when given.
    play: function (output, at) { withViewer(function () { play(output, at); }); },
    open: function (output, frameIndex) { withViewer(function () { controlsFor(output, frameIndex || 0)(); }); }
  };
})();
