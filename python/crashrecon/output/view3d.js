// The 3D playback view of animation.html (python/crashrecon/output/animation3d.py) and of
// the web workspace: the terrain and each vehicle's body box with its pose (x, y, z,
// heading, pitch, roll) in the world frame (ISO 8855: X east, Y north, Z up). Drag: orbit;
// wheel: zoom; "follow": the camera keeps the first vehicle in view.
//
// window.crashreconMount3d(host, D, follow) draws into the element `host` the data `D`:
// D.t (s), D.vehicles[i].frames {x, y (mm), h (1e-4 rad)} and .color, D.view3d (from
// animation3d.view3d_data); `follow` an optional checkbox. It returns a controller with
// render(t), poses() and dispose(), or null (with a message in `host`) when the view
// cannot be drawn. animation.html mounts itself: window.crashreconView3d(t).
(function () {
  "use strict";

function mount(host, D, follow) {
  var V = D.view3d;
  if (!host || !V) return null;
  if (!window.THREE) { host.textContent = "3D view unavailable (three.js did not load)."; return null; }
  var THREE = window.THREE;
  var renderer;
  try { renderer = new THREE.WebGLRenderer({ antialias: true }); }
  catch (e) { host.textContent = "3D view unavailable: this browser has no WebGL."; return null; }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  host.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef2f6);
  var camera = new THREE.PerspectiveCamera(45, 1, 0.1, 5000);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667755, 0.85));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6); sun.position.set(-30, -40, 80); scene.add(sun);

  var T = D.t, N = T.length;
  var cars = D.vehicles.map(function (v, i) {
    var f = v.frames, b = V.vehicles[i] || { box: [-2.2, -0.9, -0.4, 2.2, 0.9, 0.9], z: [], roll: [], pitch: [] };
    var box = b.box;
    var geo = new THREE.BoxGeometry(box[3] - box[0], box[4] - box[1], box[5] - box[2]);
    geo.translate((box[0] + box[3]) / 2, (box[1] + box[4]) / 2, (box[2] + box[5]) / 2);
    var mesh = new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ color: v.color, transparent: true, opacity: 0.9 }));
    var edges = new THREE.LineSegments(new THREE.EdgesGeometry(geo), new THREE.LineBasicMaterial({ color: 0x111827 }));
    // a stripe on the bonnet marks the front
    var nose = new THREE.Mesh(new THREE.BoxGeometry(0.5, (box[4] - box[1]) * 0.3, 0.02),
                              new THREE.MeshBasicMaterial({ color: 0x111827 }));
    nose.position.set(box[3] - 0.35, 0, box[5] + 0.011);
    var group = new THREE.Group(); group.add(mesh); group.add(edges); group.add(nose);
    group.rotation.order = "ZYX";
    scene.add(group);
    return { g: group, x: f.x, y: f.y, h: f.h, z: b.z, r: b.roll, p: b.pitch };
  });

  // terrain: the height grid, or the road plane around the paths
  var xs = [], ys = [];
  cars.forEach(function (c) { c.x.forEach(function (a) { xs.push(a / 1000); }); c.y.forEach(function (a) { ys.push(a / 1000); }); });
  var cx = xs.length ? (Math.min.apply(null, xs) + Math.max.apply(null, xs)) / 2 : 0;
  var cy = ys.length ? (Math.min.apply(null, ys) + Math.max.apply(null, ys)) / 2 : 0;
  var span = xs.length ? Math.max(Math.max.apply(null, xs) - Math.min.apply(null, xs), Math.max.apply(null, ys) - Math.min.apply(null, ys), 20) : 40;
  var ter = V.terrain;
  if (ter.kind === "grid") {
    var nx = ter.nx, ny = ter.ny, pos = new Float32Array(nx * ny * 3), col = new Float32Array(nx * ny * 3);
    var zmin = Infinity, zmax = -Infinity;
    ter.h.forEach(function (a) { zmin = Math.min(zmin, a / 100); zmax = Math.max(zmax, a / 100); });
    var low = new THREE.Color(0x6b8f4e), high = new THREE.Color(0xc8b98a), c = new THREE.Color();
    for (var j = 0; j < ny; j++) for (var i = 0; i < nx; i++) {
      var k = j * nx + i, z = ter.h[k] / 100;
      pos[3 * k] = ter.origin[0] + i * ter.spacing[0]; pos[3 * k + 1] = ter.origin[1] + j * ter.spacing[1]; pos[3 * k + 2] = z;
      c.copy(low).lerp(high, zmax > zmin ? (z - zmin) / (zmax - zmin) : 0.5);
      col[3 * k] = c.r; col[3 * k + 1] = c.g; col[3 * k + 2] = c.b;
    }
    var idx = [];
    for (j = 0; j + 1 < ny; j++) for (i = 0; i + 1 < nx; i++) {
      var a = j * nx + i; idx.push(a, a + 1, a + nx + 1, a, a + nx + 1, a + nx);
    }
    var tg = new THREE.BufferGeometry();
    tg.setAttribute("position", new THREE.BufferAttribute(pos, 3));
    tg.setAttribute("color", new THREE.BufferAttribute(col, 3));
    tg.setIndex(idx); tg.computeVertexNormals();
    scene.add(new THREE.Mesh(tg, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide })));
    scene.add(new THREE.LineSegments(new THREE.WireframeGeometry(tg), new THREE.LineBasicMaterial({ color: 0x4b5563, transparent: true, opacity: 0.12 })));
  } else {
    var size = span * 3 + 60;
    var plane = new THREE.Mesh(new THREE.PlaneGeometry(size, size, 1, 1), new THREE.MeshLambertMaterial({ color: 0xb9b6a8, side: THREE.DoubleSide }));
    var n = new THREE.Vector3(ter.normal[0], ter.normal[1], ter.normal[2]);
    plane.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
    plane.position.set(cx, cy, -(n.x * cx + n.y * cy) / n.z);
    scene.add(plane);
    var grid = new THREE.GridHelper(size, Math.round(size / 5), 0x8a877b, 0xa7a497);
    grid.rotation.x = Math.PI / 2; grid.quaternion.premultiply(plane.quaternion);
    grid.position.copy(plane.position).addScaledVector(n, 0.01); scene.add(grid);
  }

  // camera: orbit about a target
  var orbit = { az: -2.2, el: 0.45, dist: follow && follow.checked ? 22 : Math.max(span * 0.9, 15) };
  var target = new THREE.Vector3(cx, cy, 0);
  function placeCamera() {
    camera.position.set(target.x + orbit.dist * Math.cos(orbit.el) * Math.cos(orbit.az),
                        target.y + orbit.dist * Math.cos(orbit.el) * Math.sin(orbit.az),
                        target.z + orbit.dist * Math.sin(orbit.el));
    camera.lookAt(target);
  }
  function locate(t) {
    if (t <= T[0]) return [0, 0];
    if (t >= T[N - 1]) return [N - 1, 0];
    var lo = 0, hi = N - 1;
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (T[mid] <= t) lo = mid; else hi = mid; }
    return [lo, (t - T[lo]) / (T[hi] - T[lo])];
  }
  function at(a, j, f, s) { var v = f > 0 && j + 1 < a.length ? a[j] + (a[j + 1] - a[j]) * f : a[j]; return (v || 0) / s; }
  var now = T[0];
  function render(t) {
    if (t !== undefined) now = t;
    var q = locate(now), j = q[0], f = q[1];
    cars.forEach(function (c) {
      c.g.position.set(at(c.x, j, f, 1000), at(c.y, j, f, 1000), at(c.z, j, f, 1000));
      // ISO 8855 z-y-x angles: heading about Z, pitch about the new Y, roll about the new X
      c.g.rotation.set(at(c.r, j, f, 1e4), at(c.p, j, f, 1e4), at(c.h, j, f, 1e4));
    });
    if (follow && follow.checked && cars.length) target.copy(cars[0].g.position);
    placeCamera();
    renderer.render(scene, camera);
  }
  function resize() {
    var w = host.clientWidth, h = host.clientHeight || 420;
    renderer.setSize(w, h); camera.aspect = w / h; camera.updateProjectionMatrix(); render();
  }
  var drag = null;
  renderer.domElement.addEventListener("pointerdown", function (ev) { drag = [ev.clientX, ev.clientY, orbit.az, orbit.el];
    renderer.domElement.setPointerCapture(ev.pointerId); });
  renderer.domElement.addEventListener("pointermove", function (ev) { if (!drag) return;
    orbit.az = drag[2] - (ev.clientX - drag[0]) * 0.008;
    orbit.el = Math.min(Math.max(drag[3] + (ev.clientY - drag[1]) * 0.008, 0.05), 1.5); render(); });
  renderer.domElement.addEventListener("pointerup", function () { drag = null; });
  renderer.domElement.addEventListener("wheel", function (ev) { ev.preventDefault();
    orbit.dist = Math.min(Math.max(orbit.dist * Math.exp(ev.deltaY * 0.001), 2), 2000); render(); }, { passive: false });
  function onFollow() { if (!follow.checked) target.set(cx, cy, 0); render(); }
  if (follow) follow.addEventListener("change", onFollow);
  window.addEventListener("resize", resize);
  resize();
  return {
    render: render,
    resize: resize,
    // the drawn poses [x, y, z, roll, pitch, heading] per vehicle (for checks of the page)
    poses: function () {
      return cars.map(function (c) { return [c.g.position.x, c.g.position.y, c.g.position.z, c.g.rotation.x, c.g.rotation.y, c.g.rotation.z]; });
    },
    dispose: function () {
      window.removeEventListener("resize", resize);
      if (follow) follow.removeEventListener("change", onFollow);
      renderer.dispose();
      if (renderer.domElement.parentNode) renderer.domElement.parentNode.removeChild(renderer.domElement);
    },
  };
}

  window.crashreconMount3d = mount;
  // animation.html: its own data and host
  var host = document.getElementById("stage3d");
  var data = document.getElementById("crashrecon-data");
  if (host && data) {
    var view = mount(host, JSON.parse(data.textContent), document.getElementById("follow3d"));
    if (view) {
      window.crashreconView3d = view.render;
      window.crashreconView3d.poses = view.poses;
    }
  }
})();
