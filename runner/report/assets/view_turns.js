// Turning a three.js view to any axis-aligned side of a mesh, shared by the
// run page's viewer and the picking page: a mesh may be written z-up or face
// -z, and OrbitControls alone cannot roll it upright.
//
//   var v = furrowViewTurns.nextSide({dir: d, up: u});   // the next of the six sides
//   v = furrowViewTurns.roll(v);                          // a quarter turn about the view
//   furrowViewTurns.lookFrom(THREE, camera, controls, centre, radius, v.dir, v.up);
(function () {
  'use strict';
  // +z first (the bundled faces, most tools), then -y (a z-up scan facing
  // front, Blender's convention), then the rest.
  var SIDES = [[0, 0, 1], [0, -1, 0], [0, 0, -1], [1, 0, 0], [-1, 0, 0], [0, 1, 0]];
  window.furrowViewTurns = {
    // The side after the one nearest `view.dir`; looking down or up, +y or -y is not up.
    nextSide: function (THREE, view) {
      var k = 0, best = -Infinity;
      SIDES.forEach(function (s, i) {
        var d = view.dir.x * s[0] + view.dir.y * s[1] + view.dir.z * s[2];
        if (d > best) best = d, k = i;
      });
      var s = SIDES[(k + 1) % SIDES.length], dir = new THREE.Vector3(s[0], s[1], s[2]);
      return { dir: dir, up: Math.abs(dir.y) > 0.5 ? new THREE.Vector3(0, 0, -dir.y) : new THREE.Vector3(0, 1, 0) };
    },
    roll: function (view) {
      return { dir: view.dir.clone(), up: view.up.clone().applyAxisAngle(view.dir, Math.PI / 2) };
    },
    // The camera at `dir` from `centre`, `up` up, a sphere of `radius` in
    // view; new OrbitControls (they keep the up they are made with), which
    // `onChange` redraws on. Returns them.
    lookFrom: function (THREE, camera, controls, element, centre, radius, dir, up, onChange) {
      var dist = radius / Math.tan(camera.fov * Math.PI / 360) * 1.05;
      camera.position.copy(centre).addScaledVector(dir, dist);
      camera.up.copy(up);
      camera.lookAt(centre);
      if (controls) controls.dispose();
      var made = new THREE.OrbitControls(camera, element);
      made.target.copy(centre);
      made.enableDamping = false;
      made.addEventListener('change', onChange);
      return made;
    }
  };
})();
