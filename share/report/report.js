// Vantage report page (docs/report.md): reads the data Vantage wrote into the page, draws the
// summary, the tables, the plots and the 3-D view (three.js), and on a live page reloads
// report_data.js every refresh_s seconds. What it drew goes to #vantage-status (data-*
// attributes) for the operator's tools and the browser tests.
// SPDX-License-Identifier: BSD-3-Clause
(function () {
  'use strict';

  var KIND_COLOURS = { takeoff: '#2ca02c', transit: '#8c8c8c', view: '#ff7f0e', land: '#2ca02c' };
  var FRONTIER_COLOUR = '#9467bd';
  var HULL_COLOUR = '#5b8db8';
  var HOME_COLOUR = '#2ca02c';
  var VEHICLE_COLOUR = '#e377c2';
  // Utility colour ramp (viridis, five stops): low utility dark violet, high yellow.
  var RAMP = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383],
              [0.993, 0.906, 0.144]];

  var statusEl = document.getElementById('vantage-status');
  var data = JSON.parse(document.getElementById('vantage-data').textContent);
  var updates = 0;
  var view = null;        // the 3-D view, when three.js and WebGL are there
  var selected = { waypoint: -1, decision: -1 };

  function $(id) { return document.getElementById(id); }
  function el(tag, text, cls) {
    var e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = String(text);
    if (cls) e.className = cls;
    return e;
  }
  function clear(e) { while (e.firstChild) e.removeChild(e.firstChild); }
  function fmt(v, digits, unit) {
    if (v === null || v === undefined || !isFinite(v)) return 'n/a';
    return Number(v).toFixed(digits) + (unit ? ' ' + unit : '');
  }
  // Table cells: long numbers shortened to 6 significant digits, everything else as written.
  function cellText(s) {
    if (typeof s !== 'string' || !/^-?\d+\.\d{5,}(e[-+]?\d+)?$/i.test(s)) return s;
    return String(Number(Number(s).toPrecision(6)));
  }
  function rampColour(t) {
    t = Math.max(0, Math.min(1, isFinite(t) ? t : 0)) * (RAMP.length - 1);
    var k = Math.min(RAMP.length - 2, Math.floor(t)), f = t - k;
    return [0, 1, 2].map(function (a) { return RAMP[k][a] + f * (RAMP[k + 1][a] - RAMP[k][a]); });
  }
  function rampCss() {
    return 'linear-gradient(to right, ' + RAMP.map(function (c) {
      return 'rgb(' + c.map(function (x) { return Math.round(255 * x); }).join(',') + ')';
    }).join(', ') + ')';
  }

  // --- the text parts ----------------------------------------------------------------------

  function renderText(d) {
    $('title').textContent = d.title;
    $('subtitle').textContent = 'written ' + d.generated_utc + ' from ' + d.folder + ' (' + d.kind + ')';
    var summary = $('summary');
    clear(summary);
    d.summary.forEach(function (row) {
      var tr = el('tr');
      tr.appendChild(el('td', row[0]));
      tr.appendChild(el('td', row[1]));
      summary.appendChild(tr);
    });
    var notes = $('notes');
    clear(notes);
    d.notes.forEach(function (n) { notes.appendChild(el('li', n)); });
    renderWaypointTable(d);
    var plots = $('plots');
    clear(plots);
    d.plots.forEach(function (p) {
      var f = el('figure');
      f.innerHTML = p.svg;  // Vantage's own SVG files of the folder
      f.appendChild(el('figcaption', p.name));
      plots.appendChild(f);
    });
    $('plots-section').style.display = d.plots.length ? '' : 'none';
    var tables = $('tables');
    clear(tables);
    d.tables.forEach(function (t) {
      tables.appendChild(el('h2', t.title));
      var wrap = el('div', null, 'table-wrap');
      var table = el('table');
      var head = el('tr');
      t.columns.forEach(function (c) { head.appendChild(el('th', c)); });
      table.appendChild(head);
      t.rows.forEach(function (r) {
        var tr = el('tr');
        r.forEach(function (c) { tr.appendChild(el('td', cellText(c))); });
        table.appendChild(tr);
      });
      wrap.appendChild(table);
      tables.appendChild(wrap);
    });
    var three = d.three.available ? 'three.js r' + d.three.revision + ' (MIT licence, the three.js authors) from ' +
        "Debian's libjs-three, inlined" : 'no three.js';
    $('footer').textContent = 'Written by Vantage (BSD-3-Clause) at ' + d.generated_utc + '. 3-D view: ' + three +
        '. Orbit: left drag; pan: right drag; zoom: wheel.';
  }

  function renderWaypointTable(d) {
    var box = $('waypoints');
    clear(box);
    $('waypoints-section').style.display = d.waypoints.length ? '' : 'none';
    if (!d.waypoints.length) return;
    var table = el('table');
    var head = el('tr');
    ['#', 'kind', 'ETA [s]', 'time home [s]', 'margin [s]', 'distance [m]', 'x, y, z [m]'].forEach(function (c) {
      head.appendChild(el('th', c));
    });
    table.appendChild(head);
    d.waypoints.forEach(function (w) {
      var tr = el('tr', null, w.after_critical ? 'critical' : '');
      [w.index, w.kind + (w.after_critical ? ' (after t_critical)' : ''), fmt(w.eta_s, 1), fmt(w.time_home_s, 1),
       fmt(w.margin_s, 1), fmt(w.distance_m, 1), w.position_m.map(function (x) { return x.toFixed(1); }).join(', ')]
          .forEach(function (c) { tr.appendChild(el('td', c)); });
      tr.id = 'waypoint-row-' + w.index;
      tr.addEventListener('click', function () { selectWaypoint(w.index); });
      table.appendChild(tr);
    });
    box.appendChild(table);
  }

  function waypointText(w) {
    return 'waypoint ' + w.index + ': ' + w.kind + (w.after_critical ? ' (after t_critical)' : '') +
        ' | ETA ' + fmt(w.eta_s, 1, 's') + ' | time to home ' + fmt(w.time_home_s, 1, 's') +
        ' | margin ' + fmt(w.margin_s, 1, 's') + ' | distance ' + fmt(w.distance_m, 1, 'm') +
        ' | at (' + w.position_m.map(function (x) { return x.toFixed(1); }).join(', ') + ') m';
  }
  function candidateText(c, rank, decision) {
    return 'candidate ' + (rank + 1) + ' of ' + decision.candidates.length + ' by utility, ' + decision.label +
        (c[5] ? ' (home)' : '') + ' | utility ' +
        Number(c[4]).toPrecision(4) + ' | gain ' + Number(c[3]).toPrecision(4) + ' | at (' +
        [c[0], c[1], c[2]].map(function (x) { return x.toFixed(1); }).join(', ') + ') m';
  }

  function showInfo(text) { $('info').textContent = text; }

  function selectWaypoint(i) {
    var w = data.waypoints[i];
    if (!w) return;
    selected.waypoint = i;
    var rows = document.querySelectorAll('#waypoints tr.selected');
    Array.prototype.forEach.call(rows, function (r) { r.classList.remove('selected'); });
    var row = $('waypoint-row-' + i);
    if (row) row.classList.add('selected');
    showInfo(waypointText(w));
    statusEl.setAttribute('data-selected-waypoint', String(i));
    if (view) view.highlightWaypoint(i);
  }

  // --- the 3-D view ------------------------------------------------------------------------

  function View3D(container) {
    var self = this;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(new THREE.Color('#eef1f4'));
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.1, 1000);
    this.camera.up.set(0, 0, 1);
    this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener('change', function () { self.requestRender(); });
    this.container = container;
    this.groups = {};
    this.pickable = [];
    this.counts = {};
    this.fitted = false;
    this.pending = false;
    this.raycaster = new THREE.Raycaster();
    window.addEventListener('resize', function () { self.resize(); });
    var canvas = this.renderer.domElement;
    canvas.addEventListener('mousemove', function (e) { self.pick(e, false); });
    canvas.addEventListener('click', function (e) { self.pick(e, true); });
    this.resize();
  }

  View3D.prototype.resize = function () {
    var w = this.container.clientWidth || 640, h = this.container.clientHeight || 400;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  };

  View3D.prototype.requestRender = function () {
    var self = this;
    if (this.pending) return;
    this.pending = true;
    window.requestAnimationFrame(function () { self.pending = false; self.render(); });
  };
  View3D.prototype.render = function () { this.renderer.render(this.scene, this.camera); };

  View3D.prototype.group = function (name) {
    var old = this.groups[name];
    if (old) {
      this.scene.remove(old);
      old.traverse(function (o) {
        if (o.geometry) o.geometry.dispose();
        if (o.material) o.material.dispose();
      });
    }
    var g = new THREE.Group();
    g.name = name;
    this.groups[name] = g;
    this.scene.add(g);
    return g;
  };

  // Instanced cubes: one box geometry, a centre and a colour per voxel (three.js r111 has no
  // per-instance colour on InstancedMesh, hence the small shader).
  function cubes(centres, colours, count, size) {
    var box = new THREE.BoxBufferGeometry(1, 1, 1);
    var geo = new THREE.InstancedBufferGeometry();
    geo.setIndex(box.index);
    geo.setAttribute('position', box.getAttribute('position'));
    geo.setAttribute('normal', box.getAttribute('normal'));
    geo.setAttribute('offset', new THREE.InstancedBufferAttribute(centres, 3));
    geo.setAttribute('colour', new THREE.InstancedBufferAttribute(colours, 3));
    geo.maxInstancedCount = count;
    geo.instanceCount = count;
    var material = new THREE.ShaderMaterial({
      uniforms: { scale: { value: size } },
      vertexShader: [
        'attribute vec3 offset;',
        'attribute vec3 colour;',
        'uniform float scale;',
        'varying vec3 vColour;',
        'void main() {',
        '  float light = 0.55 + 0.35 * max(dot(normal, normalize(vec3(0.35, -0.55, 0.76))), 0.0)',
        '                + 0.1 * abs(normal.x);',
        '  vColour = colour * light;',
        '  gl_Position = projectionMatrix * modelViewMatrix * vec4(position * scale + offset, 1.0);',
        '}'].join('\n'),
      fragmentShader: 'varying vec3 vColour;\nvoid main() { gl_FragColor = vec4(vColour, 1.0); }'
    });
    var mesh = new THREE.Mesh(geo, material);
    mesh.frustumCulled = false;  // the bounds are those of one unit box
    return mesh;
  }

  View3D.prototype.drawVoxels = function (d) {
    var g = this.group('voxels'), fg = this.group('frontier');
    this.counts.voxels = 0;
    this.counts.frontier = 0;
    this.counts.voxelsAll = 0;
    this.counts.voxelsGood = 0;
    if (!d.voxels) return;
    var s = d.voxels.voxel_size_m, o = d.voxels.origin_m;
    var keys = d.voxels.keys, classes = d.voxels.classes, n = classes.length;
    // Well-triangulated voxels (classes below good_classes) go last, so that hiding them is a
    // shorter instance count.
    var order = [], k;
    for (k = 0; k < n; ++k) if (classes[k] >= d.good_classes) order.push(k);
    var uncertain = order.length;
    for (k = 0; k < n; ++k) if (classes[k] < d.good_classes) order.push(k);
    var centres = new Float32Array(3 * n), colours = new Float32Array(3 * n);
    var palette = d.classes.map(function (c) { var col = new THREE.Color(c.colour); return [col.r, col.g, col.b]; });
    order.forEach(function (v, j) {
      for (var a = 0; a < 3; ++a) {
        centres[3 * j + a] = o[a] + (keys[3 * v + a] + 0.5) * s;
        colours[3 * j + a] = palette[classes[v]][a];
      }
    });
    if (n > 0) {
      this.voxelMesh = cubes(centres, colours, n, 0.94 * s);
      g.add(this.voxelMesh);
    }
    this.counts.voxelsAll = n;
    this.counts.voxelsUncertain = uncertain;
    this.counts.voxels = n;
    var fk = d.frontier ? d.frontier.keys : [], m = fk.length / 3;
    if (m > 0) {
      var fc = new Float32Array(3 * m), fcol = new Float32Array(3 * m), violet = new THREE.Color(FRONTIER_COLOUR);
      for (k = 0; k < m; ++k)
        for (var b = 0; b < 3; ++b) {
          fc[3 * k + b] = o[b] + (fk[3 * k + b] + 0.5) * s;
          fcol[3 * k + b] = [violet.r, violet.g, violet.b][b];
        }
      fg.add(cubes(fc, fcol, m, 0.4 * s));
    }
    this.counts.frontier = m;
  };

  View3D.prototype.drawHull = function (d) {
    var g = this.group('hull');
    this.counts.hullTriangles = 0;
    if (!d.hull) return;
    var geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(d.hull.vertices_m), 3));
    var index = d.hull.vertices_m.length / 3 > 65535 ? new Uint32Array(d.hull.triangles) : new Uint16Array(d.hull.triangles);
    geo.setIndex(new THREE.BufferAttribute(index, 1));
    g.add(new THREE.Mesh(geo, new THREE.MeshBasicMaterial({
      color: HULL_COLOUR, transparent: true, opacity: 0.08, side: THREE.DoubleSide, depthWrite: false })));
    g.add(new THREE.LineSegments(new THREE.WireframeGeometry(geo), new THREE.LineBasicMaterial({
      color: HULL_COLOUR, transparent: true, opacity: 0.18 })));
    this.counts.hullTriangles = d.hull.triangles.length / 3;
  };

  function line(points, colour, dashed, width) {
    var geo = new THREE.BufferGeometry().setFromPoints(points);
    var material = dashed ? new THREE.LineDashedMaterial({ color: colour, dashSize: 0.6, gapSize: 0.4, linewidth: width })
                          : new THREE.LineBasicMaterial({ color: colour, linewidth: width });
    var l = new THREE.Line(geo, material);
    if (dashed) l.computeLineDistances();
    return l;
  }
  function v3(a, i) { return new THREE.Vector3(a[i], a[i + 1], a[i + 2]); }

  View3D.prototype.drawFrame = function (d) {
    var g = this.group('frame');
    if (d.box) {
      var lo = d.box.min_m, hi = d.box.max_m;
      var geo = new THREE.BoxBufferGeometry(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
      var edges = new THREE.LineSegments(new THREE.EdgesGeometry(geo), new THREE.LineDashedMaterial({
        color: '#555555', dashSize: 0.5, gapSize: 0.3 }));
      edges.computeLineDistances();
      edges.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
      geo.dispose();
      g.add(edges);
    }
    if (d.geofence) {
      [d.geofence.z_min_m, d.geofence.z_max_m].forEach(function (z) {
        var pts = d.geofence.polygon_m.map(function (q) { return new THREE.Vector3(q[0], q[1], z); });
        pts.push(pts[0].clone());
        g.add(line(pts, '#d62728'));
      });
    }
    var b = this.bounds(d), size = Math.max(b.size.x, b.size.y, 10);
    var grid = new THREE.GridHelper(2 * Math.ceil(size / 10) * 10, 2 * Math.ceil(size / 10), 0xbbbbbb, 0xdddddd);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(b.centre.x, b.centre.y, 0);
    g.add(grid);
    this.markerRadius = Math.max(0.15, size / 120);
    if (d.home_m) {
      var home = new THREE.Mesh(new THREE.ConeBufferGeometry(2 * this.markerRadius, 5 * this.markerRadius, 16),
                                new THREE.MeshBasicMaterial({ color: HOME_COLOUR }));
      home.rotation.x = -Math.PI / 2;  // the point down, onto home
      home.position.set(d.home_m[0], d.home_m[1], d.home_m[2] + 2.5 * this.markerRadius);
      g.add(home);
    }
    if (d.vehicle_m) {
      var vehicle = new THREE.Mesh(new THREE.OctahedronBufferGeometry(2 * this.markerRadius),
                                   new THREE.MeshBasicMaterial({ color: VEHICLE_COLOUR }));
      vehicle.position.set(d.vehicle_m[0], d.vehicle_m[1], d.vehicle_m[2]);
      g.add(vehicle);
    }
  };

  View3D.prototype.drawPaths = function (d) {
    var g = this.group('paths');
    var n = 0;
    d.paths.forEach(function (p) {
      var pts = [];
      for (var i = 0; i + 2 < p.points_m.length; i += 3) pts.push(v3(p.points_m, i));
      if (pts.length >= 2) { g.add(line(pts, p.colour, p.dashed, 2)); ++n; }
    });
    this.counts.paths = n;
  };

  View3D.prototype.drawWaypoints = function (d) {
    var g = this.group('waypoints');
    var self = this;
    this.waypointMeshes = [];
    this.pickable = this.pickable.filter(function (o) { return o.userData.type !== 'waypoint'; });
    if (d.waypoints.length >= 2)
      g.add(line(d.waypoints.map(function (w) { return v3(w.position_m, 0); }), '#ff7f0e', false, 2));
    var sphere = new THREE.SphereBufferGeometry(1, 14, 10);
    d.waypoints.forEach(function (w) {
      var m = new THREE.Mesh(sphere, new THREE.MeshBasicMaterial({ color: KIND_COLOURS[w.kind] || '#000000' }));
      var r = self.markerRadius * (w.kind === 'view' ? 1.6 : 1.0);
      m.scale.set(r, r, r);
      m.position.set(w.position_m[0], w.position_m[1], w.position_m[2]);
      m.userData = { type: 'waypoint', index: w.index, radius: r };
      g.add(m);
      self.waypointMeshes.push(m);
      self.pickable.push(m);
    });
    this.counts.waypoints = d.waypoints.length;
  };

  View3D.prototype.highlightWaypoint = function (i) {
    (this.waypointMeshes || []).forEach(function (m) {
      var r = m.userData.radius * (m.userData.index === i ? 1.8 : 1.0);
      m.scale.set(r, r, r);
    });
    this.requestRender();
  };

  View3D.prototype.drawCandidates = function (d, k) {
    var g = this.group('candidates');
    var self = this;
    this.pickable = this.pickable.filter(function (o) { return o.userData.type !== 'candidate'; });
    this.counts.candidates = 0;
    var decision = d.decisions[k];
    if (!decision) return null;
    var lo = Infinity, hi = -Infinity;
    decision.candidates.forEach(function (c) { if (isFinite(c[4])) { lo = Math.min(lo, c[4]); hi = Math.max(hi, c[4]); } });
    var sphere = new THREE.SphereBufferGeometry(1, 12, 8), octahedron = new THREE.OctahedronBufferGeometry(1.6);
    decision.candidates.forEach(function (c, rank) {
      var rgb = rampColour(hi > lo ? (c[4] - lo) / (hi - lo) : 1);
      var m = new THREE.Mesh(c[5] ? octahedron : sphere,
                             new THREE.MeshBasicMaterial({ color: new THREE.Color(rgb[0], rgb[1], rgb[2]) }));
      var r = 0.8 * self.markerRadius;
      m.scale.set(r, r, r);
      m.position.set(c[0], c[1], c[2]);
      m.userData = { type: 'candidate', rank: rank, decision: k };
      g.add(m);
      self.pickable.push(m);
    });
    this.counts.candidates = decision.candidates.length;
    return { lo: lo, hi: hi };
  };

  View3D.prototype.bounds = function (d) {
    var b = new THREE.Box3();
    if (d.box) {
      b.expandByPoint(v3(d.box.min_m, 0));
      b.expandByPoint(v3(d.box.max_m, 0));
    }
    d.waypoints.forEach(function (w) { b.expandByPoint(v3(w.position_m, 0)); });
    d.paths.forEach(function (p) {
      for (var i = 0; i + 2 < p.points_m.length; i += 3) b.expandByPoint(v3(p.points_m, i));
    });
    if (d.home_m) b.expandByPoint(v3(d.home_m, 0));
    if (b.isEmpty()) b.set(new THREE.Vector3(-10, -10, 0), new THREE.Vector3(10, 10, 10));
    var centre = new THREE.Vector3(), size = new THREE.Vector3();
    b.getCenter(centre);
    b.getSize(size);
    return { centre: centre, size: size };
  };

  // From the south-south-west and above, far enough for the bounds' sphere to fill the narrower
  // of the two fields of view.
  View3D.prototype.fit = function (d) {
    var b = this.bounds(d), radius = Math.max(b.size.length() / 2, 3);
    var half = THREE.Math.degToRad(this.camera.fov / 2);
    var narrow = Math.min(half, Math.atan(Math.tan(half) * this.camera.aspect));
    var distance = 1.05 * radius / Math.sin(narrow);
    var dir = new THREE.Vector3(-0.45, -0.8, 0.55).normalize();
    this.camera.near = distance / 200;
    this.camera.far = distance * 20;
    this.camera.position.copy(b.centre).addScaledVector(dir, distance);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(b.centre);
    this.controls.update();
  };

  View3D.prototype.setData = function (d, decision) {
    this.drawFrame(d);
    this.drawVoxels(d);
    this.drawHull(d);
    this.drawPaths(d);
    this.drawWaypoints(d);
    var range = this.drawCandidates(d, decision);
    if (!this.fitted) { this.fit(d); this.fitted = true; }
    this.applyToggles();
    this.render();
    return range;
  };

  View3D.prototype.applyToggles = function () {
    var on = function (id) { var c = $(id); return !c || c.checked; };
    var show = function (name, visible) { if (this.groups[name]) this.groups[name].visible = visible; }.bind(this);
    show('voxels', on('toggle-voxels'));
    show('frontier', on('toggle-frontier'));
    show('hull', on('toggle-hull'));
    show('candidates', on('toggle-candidates'));
    show('paths', on('toggle-paths'));
    show('waypoints', on('toggle-waypoints'));
    if (this.voxelMesh) {
      var n = on('toggle-good') ? this.counts.voxelsAll : this.counts.voxelsUncertain;
      this.voxelMesh.geometry.maxInstancedCount = n;
      this.voxelMesh.geometry.instanceCount = n;
      this.counts.voxels = on('toggle-voxels') ? n : 0;
    }
    this.requestRender();
  };

  View3D.prototype.pick = function (e, click) {
    if (!this.pickable.length) return;
    var rect = this.renderer.domElement.getBoundingClientRect();
    var mouse = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1,
                                  -((e.clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(mouse, this.camera);
    var visible = this.pickable.filter(function (o) { return o.parent && o.parent.visible; });
    var hit = this.raycaster.intersectObjects(visible)[0];
    if (!hit) return;
    var u = hit.object.userData;
    if (u.type === 'waypoint') {
      if (click) selectWaypoint(u.index); else showInfo(waypointText(data.waypoints[u.index]));
    } else if (u.type === 'candidate') {
      var dec = data.decisions[u.decision];
      showInfo(candidateText(dec.candidates[u.rank], u.rank, dec));
    }
  };

  // --- controls, legend, status ----------------------------------------------------------------

  function checkbox(id, label, checked) {
    var l = el('label');
    var c = el('input');
    c.type = 'checkbox';
    c.id = id;
    c.checked = checked;
    c.addEventListener('change', function () { if (view) { view.applyToggles(); publishStatus(); } });
    l.appendChild(c);
    l.appendChild(document.createTextNode(' ' + label));
    return l;
  }

  function buildControls() {
    var box = $('controls');
    clear(box);
    box.appendChild(checkbox('toggle-voxels', 'surface voxels', true));
    box.appendChild(checkbox('toggle-good', 'well triangulated (sigma <= 0.1 m)', true));
    box.appendChild(checkbox('toggle-frontier', 'unknown frontier', false));
    box.appendChild(checkbox('toggle-hull', 'hull', true));
    box.appendChild(checkbox('toggle-candidates', 'candidates', true));
    box.appendChild(checkbox('toggle-paths', 'paths', true));
    box.appendChild(checkbox('toggle-waypoints', 'waypoints', true));
    var l = el('label', 'decision ');
    var s = el('select');
    s.id = 'decision-select';
    s.addEventListener('change', function () { showDecision(Number(s.value)); });
    l.appendChild(s);
    box.appendChild(l);
  }

  function fillDecisions(d) {
    var s = $('decision-select');
    clear(s);
    d.decisions.forEach(function (dec, k) {
      var o = el('option', dec.label + ' (' + dec.candidates.length + ' candidates)');
      o.value = String(k);
      s.appendChild(o);
    });
    s.parentNode.style.display = d.decisions.length ? '' : 'none';
  }

  function swatch(colour, text) {
    var span = el('span');
    var sw = el('span', null, 'swatch');
    sw.style.background = colour;
    span.appendChild(sw);
    span.appendChild(document.createTextNode(text));
    return span;
  }

  function buildLegend(d, range) {
    var box = $('legend');
    clear(box);
    d.classes.forEach(function (c, k) {
      box.appendChild(swatch(c.colour, c.label + (k < d.good_classes ? ' (well triangulated)' : '')));
    });
    box.appendChild(swatch(FRONTIER_COLOUR, 'unknown frontier'));
    box.appendChild(swatch(HULL_COLOUR, 'hull'));
    if (range && isFinite(range.lo)) {
      var span = el('span', 'candidates by utility ' + Number(range.lo).toPrecision(3));
      var ramp = el('span', null, 'ramp');
      ramp.style.background = rampCss();
      span.appendChild(ramp);
      span.appendChild(document.createTextNode(Number(range.hi).toPrecision(3) + ' (octahedron: home)'));
      box.appendChild(span);
    }
    if (d.waypoints.length)
      ['takeoff', 'transit', 'view', 'land'].forEach(function (k) { box.appendChild(swatch(KIND_COLOURS[k], 'waypoint: ' + k)); });
    box.appendChild(swatch(HOME_COLOUR, 'home (cone)'));
    if (d.box) box.appendChild(swatch('#555555', 'box (dashed)'));
    if (d.geofence) box.appendChild(swatch('#d62728', 'geofence, at the ground and the ceiling'));
    if (d.vehicle_m) box.appendChild(swatch(VEHICLE_COLOUR, 'vehicle'));
    d.paths.forEach(function (p, k) {
      if (k < 12) box.appendChild(swatch(p.colour, p.name + (p.dashed ? ' (dashed)' : '')));
    });
  }

  function showDecision(k) {
    selected.decision = k;
    var range = view ? view.drawCandidates(data, k) : null;
    if (view) view.applyToggles();
    buildLegend(data, range);
    publishStatus();
  }

  function publishStatus(state) {
    if (state) statusEl.setAttribute('data-state', state);
    var c = view ? view.counts : {};
    var set = function (k, v) { statusEl.setAttribute('data-' + k, String(v || 0)); };
    set('voxels', c.voxels);
    set('frontier', c.frontier);
    set('hull-triangles', c.hullTriangles);
    set('waypoints', c.waypoints);
    set('candidates', c.candidates);
    set('paths', c.paths);
    statusEl.setAttribute('data-decision', String(selected.decision));
    statusEl.setAttribute('data-kind', data.kind);
    statusEl.setAttribute('data-generated-ms', String(data.generated_ms));
    statusEl.setAttribute('data-updates', String(updates));
    statusEl.setAttribute('data-summary-rows', String(data.summary.length));
    statusEl.setAttribute('data-plots', String(document.querySelectorAll('#plots figure svg').length));
    statusEl.setAttribute('data-tables', String(data.tables.length));
    statusEl.setAttribute('data-errors', String(window.vantageErrors.length));
    var errors = window.vantageErrors.slice(0, 20).join(' | ');
    statusEl.setAttribute('data-error-text', errors);
    statusEl.textContent = statusEl.getAttribute('data-state') + (errors ? ': ' + errors : '');
  }

  function viewMessage(text) { $('view-message').textContent = text; }

  function draw(first) {
    renderText(data);
    if (first) buildControls();
    fillDecisions(data);
    var k = data.decisions.length - 1;  // the newest decision
    var hash = /decision=(\d+)/.exec(window.location.hash);
    if (first && hash) k = Math.min(Number(hash[1]) - 1, data.decisions.length - 1);
    if (k >= 0) $('decision-select').value = String(k);
    selected.decision = k;
    var range = null, state = 'drawn';
    if (!data.three.available || typeof THREE === 'undefined') {
      viewMessage(data.three.message || 'three.js is not in this page: the 3-D view is off.');
      state = 'no-three';
    } else {
      try {
        if (!view) view = new View3D($('view'));
        range = view.setData(data, k);
      } catch (e) {
        view = null;
        viewMessage('The 3-D view could not start (' + e.message + '): WebGL may be off in this browser.');
        state = 'no-webgl';
      }
    }
    buildLegend(data, range);
    var wp = /waypoint=(\d+)/.exec(window.location.hash);
    if (wp) selectWaypoint(Number(wp[1]));
    else if (selected.waypoint >= 0) selectWaypoint(selected.waypoint);
    publishStatus(state);
  }

  // --- the live page ------------------------------------------------------------------------

  function liveText() {
    if (!data.live) return;
    var age = (Date.now() - data.generated_ms) / 1000;
    var stale = age > 3 * data.refresh_s + 5;
    var e = $('live-state');
    e.className = stale ? 'stale' : '';
    e.textContent = 'live: data written ' + data.generated_utc + ' (' + Math.max(0, Math.round(age)) + ' s ago), ' +
        updates + ' update(s) since the page opened; report_data.js is reloaded every ' + data.refresh_s + ' s' +
        (stale ? ': no new data lately' : '');
  }

  window.vantageReportUpdate = function (d) {
    if (!d || d.generated_ms <= data.generated_ms) return;
    data = d;
    ++updates;
    draw(false);
    liveText();
  };

  function poll() {
    var s = document.createElement('script');
    s.src = 'report_data.js?t=' + Date.now();
    s.onload = s.onerror = function () { if (s.parentNode) s.parentNode.removeChild(s); };
    document.head.appendChild(s);
    liveText();
  }

  window.addEventListener('error', function () { publishStatus(); });
  try {
    draw(true);
  } catch (e) {
    window.vantageErrors.push(String(e && e.stack || e));
    publishStatus('error');
  }
  if (data.live) {
    liveText();
    window.setInterval(poll, Math.max(0.5, data.refresh_s) * 1000);
  }
})();
