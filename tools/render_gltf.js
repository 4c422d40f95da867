// Renders a glTF/GLB file with three.js in headless Chromium (playwright-core, Debian's
// /usr/bin/chromium, software WebGL) and writes a PNG screenshot.
// Usage: node tools/render_gltf.js MODEL.glb OUT.png [--size 640] [--view front|top]
//        [--zoom F --at X,Y,Z]  (F times closer, looking at a point given as fractions of the
//        bounding box, e.g. 0.5,0.2,0.5 the middle low on the trunk in glTF's Y up)
// Prints one JSON line: {"meshes", "textured_materials", "images", "width", "height"}.
// Exit 0 on success, 1 when the page fails (load error, no WebGL), 2 on bad usage.
const fs = require('fs');
const http = require('http');
const os = require('os');
const path = require('path');
const { chromium } = require(path.join(__dirname, 'node_modules', 'playwright-core'));

const args = process.argv.slice(2);
if (args.length < 2) {
  console.error('usage: node render_gltf.js MODEL.glb OUT.png [--size N] [--view front|top]');
  process.exit(2);
}
const model = path.resolve(args[0]);
const out = path.resolve(args[1]);
let size = 640;
let view = 'front';
let zoom = 1;
let at = '0.5,0.5,0.5';
for (let i = 2; i < args.length; ++i) {
  if (args[i] === '--size') size = parseInt(args[++i], 10);
  else if (args[i] === '--view') view = args[++i];
  else if (args[i] === '--zoom') zoom = parseFloat(args[++i]);
  else if (args[i] === '--at') at = args[++i];
}
const threeDir = path.join(__dirname, 'node_modules', 'three');

const page = `<!doctype html><html><head><style>html,body{margin:0;background:#dfe8f0}</style>
<script type="importmap">{"imports":{"three":"/three/build/three.module.js",
"three/addons/":"/three/examples/jsm/"}}</script></head><body>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setSize(${size}, ${size});
renderer.setClearColor(0xdfe8f0);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xffffff, 0x445533, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(3, 6, 4);
scene.add(sun);
new GLTFLoader().load('/model.glb', (gltf) => {
  scene.add(gltf.scene);
  const box = new THREE.Box3().setFromObject(gltf.scene);
  const s = box.getSize(new THREE.Vector3());
  const f = [${at}];
  const c = new THREE.Vector3(box.min.x + f[0] * s.x, box.min.y + f[1] * s.y, box.min.z + f[2] * s.z);
  const r = 0.5 * Math.max(s.x, s.y, s.z);
  const camera = new THREE.PerspectiveCamera(35, 1, r / 1000, r * 100);
  const d = r / Math.tan(THREE.MathUtils.degToRad(17.5)) * 1.05 / ${zoom};
  if ('${view}' === 'top') camera.position.set(c.x, c.y + d, c.z + 1e-3 * d);
  else camera.position.set(c.x + 0.35 * d, c.y + 0.15 * d, c.z + 0.94 * d);
  camera.lookAt(c);
  let meshes = 0, textured = new Set();
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    meshes++;
    for (const m of [].concat(o.material)) if (m.map) textured.add(m.uuid);
  });
  renderer.render(scene, camera);
  window.__result = { meshes, textured_materials: textured.size,
                      images: (gltf.parser.json.images || []).length };
}, undefined, (e) => { window.__error = String(e); });
</script></body></html>`;

const server = http.createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  let file = null;
  if (url === '/') return res.end(page);
  if (url === '/model.glb') file = model;
  else if (url.startsWith('/three/')) file = path.join(threeDir, path.normalize(url.slice(7)));
  if (!file || !file.startsWith(threeDir) && file !== model) { res.statusCode = 404; return res.end(); }
  fs.readFile(file, (err, data) => {
    if (err) { res.statusCode = 404; return res.end(); }
    res.setHeader('Content-Type', file.endsWith('.js') ? 'text/javascript' : 'application/octet-stream');
    res.end(data);
  });
});

(async () => {
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const port = server.address().port;
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'plantkit-chromium-'));
  let browser;
  let code = 0;
  try {
    // A fresh profile (the user-data-dir) per run.
    browser = await chromium.launchPersistentContext(profile, {
      executablePath: process.env.PLANTKIT_CHROMIUM || '/usr/bin/chromium',
      headless: true,
      viewport: { width: size, height: size },
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
             '--disable-background-networking', '--disable-component-update', '--disable-sync',
             '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    const p = await browser.newPage();
    const logs = [];
    p.on('console', (m) => logs.push(m.text()));
    p.on('pageerror', (e) => logs.push(String(e)));
    await p.goto(`http://127.0.0.1:${port}/`);
    await p.waitForFunction(() => window.__result || window.__error, null, { timeout: 240000 });
    const error = await p.evaluate(() => window.__error);
    if (error) throw new Error(error + '\n' + logs.join('\n'));
    const result = await p.evaluate(() => window.__result);
    await p.locator('canvas').screenshot({ path: out });
    console.log(JSON.stringify({ ...result, width: size, height: size }));
  } catch (e) {
    console.error(`render_gltf: ${model}: ${e.message || e}`);
    code = 1;
  } finally {
    if (browser) await browser.close();
    server.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  process.exit(code);
})();
