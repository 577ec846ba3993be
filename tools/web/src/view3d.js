// The 3D view (three.js): the spacecraft in its body frame as the service gives it (the scene:
// body triangles, panels posed by their steering), each panel's cells coloured by the lit
// fraction of a snapshot, the Sun's and the Earth's directions and the body axes; orbit controls
// (drag to turn, wheel to zoom, right-drag to pan). Drawn on demand, not every frame.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

/// The cells' colours, from shadow (lit fraction 0) to full Sun (1), in sRGB: the test samples them.
export const CELL_DARK = [18, 24, 52];
export const CELL_LIT = [80, 160, 255];
const BUS_COLOUR = 0xc9a24a;
const BACKGROUND = 0x0c111c;

export function cellColour(f) {
  const t = Math.min(1, Math.max(0, Number.isFinite(f) ? f : 0));
  return CELL_DARK.map((d, k) => Math.round(d + (CELL_LIT[k] - d) * t));
}

function label(text, colour) {
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  const font = 'bold 44px system-ui, sans-serif';
  ctx.font = font;
  canvas.width = Math.ceil(ctx.measureText(text).width) + 16;
  canvas.height = 60;
  ctx.font = font;
  ctx.fillStyle = colour;
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 8, 32);
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthTest: false, transparent: true }));
  sprite.renderOrder = 10;
  sprite.userData.aspect = canvas.width / canvas.height;
  return sprite;
}

function vec(a) { return new THREE.Vector3(a[0], a[1], a[2]); }

function disposeTree(group) {
  group.traverse((o) => {
    o.geometry?.dispose();
    const m = o.material;
    for (const mat of Array.isArray(m) ? m : m ? [m] : []) {
      mat.map?.dispose();
      mat.dispose();
    }
  });
  group.clear();
}

export class View3D {
  constructor(container) {
    this.container = container;
    // preserveDrawingBuffer: the canvas can be read back (a screenshot, the browser test).
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    this.renderer.setClearColor(BACKGROUND);
    container.prepend(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    // The body frame's -z up: a nadir-pointing spacecraft has the Earth (+z) below.
    this.camera.up.set(0, 0, -1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());

    this.sunLight = new THREE.DirectionalLight(0xffffff, 2.2);
    this.scene.add(this.sunLight, this.sunLight.target, new THREE.AmbientLight(0xffffff, 0.45));
    this.body = new THREE.Group();
    this.panels = new THREE.Group();
    this.helpers = new THREE.Group();
    this.scene.add(this.body, this.panels, this.helpers);
    this.panelMeshes = [];
    this.bodyKey = null;
    this.size = 1;
    this.fitted = false;

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, true);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.renderNow();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = requestAnimationFrame(() => {
      this.pending = 0;
      this.renderNow();
    });
  }

  renderNow() {
    for (const s of this.labels ?? []) {
      // Labels keep their size on screen: scaled with the distance to the camera.
      const d = this.camera.position.distanceTo(s.position);
      const h = d * 0.028;
      s.scale.set(h * s.userData.aspect, h, 1);
    }
    this.renderer.render(this.scene, this.camera);
  }

  /// Shows the scene JSON of POST /app/scene. `key` names its body (scenario and spacecraft): the
  /// body's triangles are built again only when it changes; the panels' poses every time.
  setScene(scene, key) {
    this.sceneJson = scene;
    if (key !== this.bodyKey) {
      this.bodyKey = key;
      this.buildBody(scene);
      this.fitted = false;
    }
    this.placePanels(scene);
    this.placeHelpers(scene);
    if (!this.fitted) this.fit();
    this.requestRender();
  }

  buildBody(scene) {
    disposeTree(this.body);
    const material = new THREE.MeshStandardMaterial({ color: BUS_COLOUR, metalness: 0.25, roughness: 0.55, flatShading: true });
    for (const part of scene.parts) {
      let geometry;
      if (part.positions_m) {
        geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', new THREE.Float32BufferAttribute(part.positions_m, 3));
        geometry.setIndex(part.triangles);
        geometry = geometry.toNonIndexed();
        geometry.computeVertexNormals();
      } else {
        // Too many triangles to send (app_scene.hpp): the part's bounding box stands for it.
        const lo = vec(part.bounds_m.min);
        const hi = vec(part.bounds_m.max);
        const size = hi.clone().sub(lo);
        geometry = new THREE.BoxGeometry(size.x, size.y, size.z);
        geometry.translate(...lo.clone().add(hi).multiplyScalar(0.5).toArray());
      }
      const mesh = new THREE.Mesh(geometry, part.two_sided ? material.clone() : material);
      if (part.two_sided) mesh.material.side = THREE.DoubleSide;
      mesh.name = part.name;
      this.body.add(mesh);
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 25),
        new THREE.LineBasicMaterial({ color: 0x5a4a22 }));
      this.body.add(edges);
    }
    disposeTree(this.panels);
    this.panelMeshes = [];
    const lo = vec(scene.bounds_m.min);
    const hi = vec(scene.bounds_m.max);
    this.size = Math.max(0.1, hi.distanceTo(lo));
    this.centre = lo.add(hi).multiplyScalar(0.5);
  }

  placePanels(scene) {
    scene.panels.forEach((p, i) => {
      let entry = this.panelMeshes[i];
      const [m, n] = p.cells;
      if (!entry || entry.m !== m || entry.n !== n) {
        if (entry) { this.panels.remove(entry.group); disposeTree(entry.group); }
        entry = this.makePanel(m, n);
        this.panelMeshes[i] = entry;
        this.panels.add(entry.group);
      }
      const o = vec(p.origin_m);
      const u = vec(p.u).multiplyScalar(p.length_m);
      const v = vec(p.v).multiplyScalar(p.width_m);
      const corners = [o, o.clone().add(u), o.clone().add(u).add(v), o.clone().add(v)];
      const pos = entry.geometry.attributes.position;
      corners.forEach((c, k) => pos.setXYZ(k, c.x, c.y, c.z));
      pos.needsUpdate = true;
      entry.geometry.computeBoundingSphere();
      const line = entry.outline.geometry.attributes.position;
      corners.forEach((c, k) => line.setXYZ(k, c.x, c.y, c.z));
      line.needsUpdate = true;
      entry.outline.geometry.computeBoundingSphere();
      entry.group.name = p.name;
    });
    while (this.panelMeshes.length > scene.panels.length) {
      const entry = this.panelMeshes.pop();
      this.panels.remove(entry.group);
      disposeTree(entry.group);
    }
  }

  makePanel(m, n) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(12), 3));
    // (s, t) / (length, width): cell (i, j) is texel (i, j), the service's index j*M + i.
    geometry.setAttribute('uv', new THREE.Float32BufferAttribute([0, 0, 1, 0, 1, 1, 0, 1], 2));
    geometry.setIndex([0, 1, 2, 0, 2, 3]);
    const data = new Uint8Array(m * n * 4);
    const texture = new THREE.DataTexture(data, m, n, THREE.RGBAFormat);
    texture.colorSpace = THREE.SRGBColorSpace;
    texture.magFilter = THREE.NearestFilter;
    texture.minFilter = THREE.LinearMipmapLinearFilter;
    texture.generateMipmaps = true;
    texture.anisotropy = 4;
    const front = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ map: texture, side: THREE.FrontSide }));
    const back = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0x8a8f99, side: THREE.BackSide,
      roughness: 0.8 }));
    const outline = new THREE.LineLoop(new THREE.BufferGeometry().setAttribute('position',
      new THREE.Float32BufferAttribute(new Float32Array(12), 3)), new THREE.LineBasicMaterial({ color: 0xc8d0e0 }));
    const group = new THREE.Group();
    group.add(front, back, outline);
    const entry = { group, geometry, texture, data, m, n, outline };
    this.fillCells(entry, null, 1);
    return entry;
  }

  fillCells(entry, cells, uniform) {
    const { data, m, n } = entry;
    for (let k = 0; k < m * n; k++) {
      const c = cellColour(cells ? cells[k] : uniform);
      data[4 * k] = c[0];
      data[4 * k + 1] = c[1];
      data[4 * k + 2] = c[2];
      data[4 * k + 3] = 255;
    }
    entry.texture.needsUpdate = true;
  }

  /// Colours each panel by a snapshot's per-cell lit fractions (its uniform lit fraction when the
  /// snapshot has no cells).
  setCells(snapshot) {
    snapshot.panels.forEach((p, i) => {
      const entry = this.panelMeshes[i];
      if (!entry) return;
      const cells = p.cell_lit_fraction && p.cell_lit_fraction.length === entry.m * entry.n ? p.cell_lit_fraction : null;
      this.fillCells(entry, cells, p.lit_fraction);
    });
    this.requestRender();
  }

  placeHelpers(scene) {
    disposeTree(this.helpers);
    this.labels = [];
    const r = this.size * 0.75;
    const c = this.centre;
    const axes = [[1, 0, 0, '#ff6b6b', 'x'], [0, 1, 0, '#6bdc7b', 'y'], [0, 0, 1, '#6b9bff', 'z']];
    for (const [x, y, z, colour, name] of axes) {
      const dir = new THREE.Vector3(x, y, z);
      this.helpers.add(new THREE.ArrowHelper(dir, new THREE.Vector3(), this.size * 0.3, colour, this.size * 0.05,
        this.size * 0.025));
      const s = label(name, colour);
      s.position.copy(dir.multiplyScalar(this.size * 0.34));
      this.helpers.add(s);
      this.labels.push(s);
    }
    const sun = vec(scene.sun_body).normalize();
    const lit = scene.sunlit_fraction > 0;
    const sunColour = lit ? '#ffd34d' : '#777777';
    this.helpers.add(new THREE.ArrowHelper(sun, c, r, sunColour, this.size * 0.08, this.size * 0.04));
    const sl = label(lit ? (scene.sunlit_fraction < 1 ? 'Sun (penumbra)' : 'Sun') : 'Sun (eclipse)', sunColour);
    sl.position.copy(c.clone().add(sun.clone().multiplyScalar(r * 1.12)));
    this.helpers.add(sl);
    this.labels.push(sl);
    this.sunLight.position.copy(c.clone().add(sun.clone().multiplyScalar(10 * this.size)));
    this.sunLight.target.position.copy(c);
    this.sunLight.intensity = 2.2 * scene.sunlit_fraction;
    if (scene.earth_body) {
      const earth = vec(scene.earth_body).normalize();
      this.helpers.add(new THREE.ArrowHelper(earth, c, r, '#4fc3f7', this.size * 0.08, this.size * 0.04));
      const el = label('Earth', '#4fc3f7');
      el.position.copy(c.clone().add(earth.multiplyScalar(r * 1.12)));
      this.helpers.add(el);
      this.labels.push(el);
    }
  }

  /// The camera at an angle that shows the body, the panels' lit faces and the arrows with their
  /// labels, as large as the view lets them be.
  fit() {
    if (!this.centre || !this.sceneJson) return;
    const scene = this.sceneJson;
    const sun = vec(scene.sun_body).normalize();
    // From the Sun's side, a little off it, so the lit faces and the shadows face the viewer.
    const side = new THREE.Vector3().crossVectors(sun, this.camera.up).normalize();
    if (!Number.isFinite(side.x) || side.lengthSq() < 1e-6) side.set(1, 0, 0);
    const dir = sun.clone().add(side.multiplyScalar(0.4)).add(this.camera.up.clone().multiplyScalar(0.3)).normalize();
    const right = new THREE.Vector3().crossVectors(this.camera.up, dir).normalize();
    const up = new THREE.Vector3().crossVectors(dir, right);
    const lo = vec(scene.bounds_m.min);
    const hi = vec(scene.bounds_m.max);
    const points = [];
    for (const x of [lo.x, hi.x]) for (const y of [lo.y, hi.y]) for (const z of [lo.z, hi.z]) points.push(new THREE.Vector3(x, y, z));
    const r = this.size * 0.75 * 1.2;  // the arrows' labels (placeHelpers)
    points.push(this.centre.clone().add(sun.clone().multiplyScalar(r)));
    if (scene.earth_body) points.push(this.centre.clone().add(vec(scene.earth_body).normalize().multiplyScalar(r)));
    // The middle of the points across the view, then the distance at which they all fit.
    const xs = points.map((p) => p.clone().sub(this.centre).dot(right));
    const ys = points.map((p) => p.clone().sub(this.centre).dot(up));
    const target = this.centre.clone()
      .add(right.clone().multiplyScalar((Math.min(...xs) + Math.max(...xs)) / 2))
      .add(up.clone().multiplyScalar((Math.min(...ys) + Math.max(...ys)) / 2));
    const tanV = Math.tan((this.camera.fov * Math.PI) / 360);
    const tanH = tanV * this.camera.aspect;
    let distance = 0;
    for (const p of points) {
      const d = p.clone().sub(target);
      const z = d.dot(dir);
      distance = Math.max(distance, z + Math.abs(d.dot(right)) / tanH, z + Math.abs(d.dot(up)) / tanV);
    }
    distance *= 1.08;
    this.camera.position.copy(target.clone().add(dir.multiplyScalar(distance)));
    this.controls.target.copy(target);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.fitted = true;
  }

  /// Places the camera (body frame, metres): for tests and links.
  setCamera({ position, target, up, fov }) {
    if (fov) this.camera.fov = fov;
    if (up) this.camera.up.copy(vec(up));
    this.camera.position.copy(vec(position));
    this.controls.target.copy(vec(target));
    this.camera.lookAt(this.controls.target);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.fitted = true;
    this.renderNow();
  }
}
