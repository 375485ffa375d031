// The browser client end to end: `tsg serve` on the cantilever serves web/dist; headless
// Chromium (playwright-core, Debian's chromium) opens it; a second client in Node (ws, msgpackr)
// watches what the page does to the shared simulation. Each check prints one line; the last
// line is "N passed, N failed". Exit 0: all passed; 1: a failure; 77: skipped (no Chromium).
//
//   node tests/web/browser.test.mjs     (or `npm test` in web/, which builds web/dist first)
//
// Environment: TSG_BINARY (default build/dev/src/app/tsg), TSG_EXAMPLES_DIR (examples/),
// CHROMIUM (/usr/bin/chromium), TSG_WEB_DIST (web/dist), TSG_TEST_SCREENSHOTS (a folder for
// the screenshots taken, kept for a person to look at).
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { TestClient } from './nanover.mjs';
import { decodePng } from './png.mjs';

const root = fileURLToPath(new URL('../../', import.meta.url));
const require = createRequire(join(root, 'web/package.json'));
const binary = process.env.TSG_BINARY || join(root, 'build/dev/src/app/tsg');
const examples = process.env.TSG_EXAMPLES_DIR || join(root, 'examples');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const dist = process.env.TSG_WEB_DIST || join(root, 'web/dist');
const shots = process.env.TSG_TEST_SCREENSHOTS || '';
const SKIPPED = 77;
const CHROMIUM_ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
];
const BACKGROUND = [0x10, 0x14, 0x18]; // web/src/scene.js

if (!existsSync(chromiumPath)) {
  console.log(`skipped: no chromium (${chromiumPath})`);
  process.exit(SKIPPED);
}
const { chromium } = require('playwright-core');

let passed = 0;
let failed = 0;
let blocked = '';
/**
 * Runs one check and prints its line. A failed `required` check skips the checks after it.
 * @param {string} name
 * @param {() => Promise<string|void>} body returns a detail for the line
 * @param {{required?: boolean}} [options]
 */
async function check(name, body, { required = false } = {}) {
  if (blocked) {
    failed++;
    console.log(`not ok - ${name}: not run (${blocked} failed)`);
    return;
  }
  try {
    const detail = await body();
    passed++;
    console.log(`ok - ${name}${detail ? `: ${detail}` : ''}`);
  } catch (e) {
    failed++;
    console.log(`not ok - ${name}: ${e?.message ?? e}`);
    if (required) blocked = name;
  }
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const fmt = (v) => v.map((x) => x.toFixed(1)).join(', ');

/** @returns {Promise<{process: import('node:child_process').ChildProcess, port: number, output: () => string}>} */
async function startServer(scene, dir) {
  const portFile = join(dir, 'port');
  const child = spawn(binary, ['serve', join(examples, scene), '--port', '0', '--port-file', portFile, '--web', dist], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  let failure = null;
  child.on('error', (e) => (failure = e));
  child.stdout.on('data', (d) => (output += d));
  child.stderr.on('data', (d) => (output += d));
  const end = Date.now() + 15000;
  while (Date.now() < end) {
    if (failure) throw new Error(`cannot run ${binary}: ${failure.message}`);
    if (child.exitCode !== null) throw new Error(`tsg serve exited with ${child.exitCode}: ${output}`);
    if (existsSync(portFile)) {
      const port = Number(readFileSync(portFile, 'utf8').trim());
      if (port > 0) return { process: child, port, output: () => output };
    }
    await sleep(50);
  }
  child.kill('SIGKILL');
  throw new Error(`no port file from tsg serve after 15 s: ${output}`);
}

/** Pixels of an element's screenshot unlike the background. */
async function litPixels(locator, name) {
  const png = await locator.screenshot();
  if (shots) writeFileSync(join(shots, name), png);
  const { width, height, rgba } = decodePng(png);
  let lit = 0;
  for (let i = 0; i < width * height; i++) {
    const d = Math.abs(rgba[4 * i] - BACKGROUND[0]) + Math.abs(rgba[4 * i + 1] - BACKGROUND[1]) + Math.abs(rgba[4 * i + 2] - BACKGROUND[2]);
    if (d > 40) lit++;
  }
  return { lit, width, height };
}

/** How many of a frame's particles are the scene's (not the users' particle hands, residues named "hand"). */
function sceneParticles(frame) {
  const names = frame['residue.names'] ?? [];
  const residues = frame['particle.residues'] ?? [];
  let n = 0;
  for (let i = 0; i < (frame['particle.count'] ?? 0); i++) n += names[residues[i]] !== 'hand';
  return n;
}

/** v rotated by the unit quaternion q = [x, y, z, w]. */
function rotate(q, v) {
  const [x, y, z, w] = q;
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]), v[2] + w * t[2] + (x * t[1] - y * t[0])];
}

/** The interactions in a client's state owned by `player`. */
function interactionsOf(client, player) {
  return [...client.state].filter(([k, v]) => k.startsWith('interaction.') && v?.['owner.id'] === player);
}

/**
 * Waits until `player`'s pull on particle i aims over 100 nm above where it was, and the
 * particle has risen over 10 nm towards it (the brief's measure: a pull, not drift).
 */
async function risen(i, before, player) {
  await watcher.until(() => (interactionsOf(watcher, player)[0]?.[1]?.position?.[1] ?? -Infinity) > before[1] + 100,
    `the pull on particle ${i} to aim 100 nm higher`);
  await watcher.until(() => watcher.position(i)[1] > before[1] + 10, `particle ${i} to rise 10 nm`);
}

const work = mkdtempSync(join(tmpdir(), 'tsg-web-test-'));
const deadline = setTimeout(() => {
  console.log('not ok - the whole test within 240 s: timed out');
  server?.process.kill('SIGKILL');
  process.exit(1);
}, 240_000); // beside the other tests on 2 cores it has taken 110 s; ctest stops it at 300
let server = null;
let browser = null;
let watcher = null;

try {
  await check('web/dist is built', async () => {
    if (!existsSync(join(dist, 'index.html'))) throw new Error(`no ${dist}/index.html: run npm run build in web/`);
  }, { required: true });

  await check('tsg serve starts on the cantilever', async () => {
    server = await startServer('cantilever.toml', work);
    return `port ${server.port}`;
  }, { required: true });
  const url = `http://127.0.0.1:${server?.port}/`;

  browser = blocked ? null : await chromium.launch({ executablePath: chromiumPath, args: CHROMIUM_ARGS });
  const pageErrors = [];
  const context = blocked ? null : await browser.newContext({ viewport: { width: 1100, height: 700 } });
  const page = blocked ? null : await context.newPage();
  page?.on('pageerror', (e) => pageErrors.push(e.message));

  await check('the page loads and gets the first frame', async () => {
    await page.goto(url);
    await page.waitForFunction(() => window.tsg?.frameCount > 0 && document.body.dataset.frameIndex !== undefined, null, { timeout: 15000 });
    const n = await page.evaluate(() => window.tsg.view.count);
    const frame = await page.evaluate(() => ({
      'particle.count': window.tsg.client.frame['particle.count'],
      'residue.names': window.tsg.client.frame['residue.names'],
      'particle.residues': Array.from(window.tsg.client.frame['particle.residues']),
    }));
    if (n !== frame['particle.count'] || sceneParticles(frame) !== 100)
      throw new Error(`${n} particles shown, ${sceneParticles(frame)} of the scene, not 100`);
    return `${n} particles (100 of the filament, ${n - 100} of two users' parked hands), frame ${await page.evaluate(() => document.body.dataset.frameIndex)}`;
  }, { required: true });

  await check('the canvas shows the filament (not blank)', async () => {
    await sleep(300);
    const { lit, width, height } = await litPixels(page.locator('#view canvas'), 'desktop.png');
    if (lit < 1000) throw new Error(`only ${lit} of ${width}x${height} pixels differ from the background`);
    return `${lit} of ${width}x${height} pixels differ from the background`;
  });

  await check('a second client in Node connects', async () => {
    watcher = await TestClient.connect(`ws://127.0.0.1:${server.port}/`);
    await watcher.until(() => sceneParticles(watcher.frame) === 100 && watcher.positions, 'the first frame');
  }, { required: true });

  await check("the page stands the model where the server's `scene` pose says", async () => {
    const pose = watcher.state.get('scene');
    if (!Array.isArray(pose) || pose.length !== 10) throw new Error(`scene = ${JSON.stringify(pose)}`);
    const model = await page.evaluate(() => [...window.tsg.view.model.position.toArray(), ...window.tsg.view.model.quaternion.toArray(), ...window.tsg.view.model.scale.toArray()]);
    if (model.some((x, k) => Math.abs(x - pose[k]) > 1e-6 * Math.max(1, Math.abs(pose[k]))))
      throw new Error(`model at ${model}, the pose ${pose}`);
    return `${(1e3 * pose[7]).toFixed(4)} mm per nm, the origin at (${pose.slice(0, 3).map((x) => x.toFixed(3))}) m`;
  });

  const playerId = page && (await page.evaluate(() => window.tsg.playerId));
  let end = -1;
  await check('dragging the free end up with the mouse pulls it (seen from Node)', async () => {
    const xs = [];
    for (let i = 0; i < 100; i++) xs.push(watcher.position(i)[0]);
    end = xs.indexOf(Math.max(...xs));
    const before = watcher.position(end);
    const at = await page.evaluate((i) => window.tsg.screenPosition(i), end);
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    await page.mouse.move(at.x, at.y - 100, { steps: 10 });
    const player = playerId;
    await watcher.until(() => interactionsOf(watcher, playerId).length === 1, "the page's interaction");
    const [[key, interaction]] = interactionsOf(watcher, playerId);
    if (interaction.particles?.[0] !== end || interaction.interaction_type !== 'spring')
      throw new Error(`${key} = ${JSON.stringify(interaction)}`);
    await risen(end, before, player);
    const after = watcher.position(end);
    const pull = interactionsOf(watcher, playerId)[0]?.[1]?.position ?? [NaN, NaN, NaN];
    return `particle ${end} from (${fmt(before)}) to (${fmt(after)}) nm, target (${fmt(pull)})`;
  });

  await check("the Node client sees the page's avatar", async () => {
    const avatar = watcher.state.get(`avatar.${playerId}`);
    if (!avatar) throw new Error(`no avatar.${playerId} in ${[...watcher.state.keys()]}`);
    const headset = avatar.components?.find((c) => c.name === 'headset');
    if (!headset || headset.position.length !== 3) throw new Error(`no headset in ${JSON.stringify(avatar)}`);
    return `"${avatar.name}", headset at (${headset.position.map((x) => x.toFixed(2))}) m`;
  });

  await check('releasing the mouse removes the interaction', async () => {
    await page.mouse.up();
    await watcher.until(() => interactionsOf(watcher, playerId).length === 0, 'the interaction to go');
  });

  await check('the panel pauses the simulation (tsg/parameters says paused)', async () => {
    await page.click('#pause');
    const end = Date.now() + 5000;
    let p;
    do p = await watcher.command('tsg/parameters');
    while (!p.paused && Date.now() < end && (await sleep(100), true));
    if (!p.paused) throw new Error('still running 5 s after the click');
    await page.click('#play');
    await page.waitForFunction(() => document.getElementById('status').dataset.paused === 'false', null, { timeout: 5000 });
    return `paused at cycle ${p.cycle}, then played again`;
  });

  await check('the panel sets k_aa (EI follows) and shows a refusal', async () => {
    const input = page.locator('#param-object-microtubule-k_aa');
    const eiBefore = await page.textContent('.ei');
    await input.fill('-1');
    await input.press('Enter');
    await page.waitForFunction(() => document.getElementById('error').textContent.includes('k_aa'), null, { timeout: 5000 });
    const refusal = await page.textContent('#error');
    await input.fill('0.2');
    await input.press('Enter');
    await page.waitForFunction(() => document.getElementById('error').textContent === '', null, { timeout: 5000 });
    const p = await watcher.command('tsg/parameters');
    const k = p.objects[0].parameters.k_aa;
    if (Math.abs(k - 0.2) > 1e-12) throw new Error(`k_aa is ${k}`);
    await page.waitForFunction((before) => document.querySelector('.ei').textContent !== before, eiBefore, { timeout: 5000 });
    const eiAfter = await page.textContent('.ei');
    await watcher.command('tsg/set', { table: 'object', object: 'microtubule', key: 'k_aa', value: 0.1 });
    return `refused with "${refusal}"; k_aa 0.2 applied, ${eiBefore} -> ${eiAfter}`;
  });

  await check('the page sends little when idle (avatar at most 10/s, parameters 1/s)', async () => {
    const counts = await page.evaluate(() => new Promise((resolve) => {
      const client = window.tsg.client;
      const send = client.send.bind(client);
      const n = { state: 0, command: 0 };
      client.send = (m) => (m.state ? n.state++ : n.command++, send(m));
      setTimeout(() => ((client.send = send), resolve(n)), 2000);
    }));
    if (counts.state > 21 || counts.command > 3) throw new Error(`in 2 s: ${JSON.stringify(counts)}`);
    return `in 2 s: ${counts.state} state updates, ${counts.command} commands`;
  });

  await check('no errors on the page', async () => {
    if (pageErrors.length) throw new Error(pageErrors.join('; '));
  });
  await context?.close();

  // WebXR through iwer: its browser build (node_modules/iwer/build/iwer.min.js, a UMD that
  // defines window.IWER) and an emulated Meta Quest 3 go in before the page's own scripts.
  const xrContext = blocked ? null : await browser.newContext({ viewport: { width: 1100, height: 700 } });
  const xrPage = xrContext && (await xrContext.newPage());
  const xrErrors = [];
  xrPage?.on('pageerror', (e) => xrErrors.push(e.message));
  let xrReady = false;
  await check('WebXR (iwer, Meta Quest 3): Enter VR starts an immersive session', async () => {
    await xrPage.addInitScript({ path: require.resolve('iwer/build/iwer.min.js') });
    await xrPage.addInitScript(() => {
      const device = new window.IWER.XRDevice(window.IWER.metaQuest3);
      device.installRuntime({ forceInstall: true });
      window.iwerDevice = device;
    });
    await xrPage.goto(url);
    await xrPage.waitForFunction(() => window.tsg?.frameCount > 0, null, { timeout: 15000 });
    await xrPage.click('#enter-vr', { timeout: 10000 });
    await xrPage.waitForFunction(() => window.tsg.view.renderer.xr.isPresenting, null, { timeout: 10000 });
    await xrPage.waitForFunction(() => window.tsg.xr.slots.some((s) => s.source?.handedness === 'right'), null, { timeout: 10000 });
    xrReady = true;
  });

  const xrPlayer = xrReady && (await xrPage.evaluate(() => window.tsg.playerId));
  /** Moves the emulated right controller or hand so that its grab point is at `to` (metres). */
  const placeRight = (kind, to) =>
    xrPage.evaluate(([kind, to]) => {
      const input = kind === 'hand' ? window.iwerDevice.hands.right : window.iwerDevice.controllers.right;
      input.position.set(to[0], to[1], to[2]);
    }, [kind, to]);
  const rightPoint = (kind) =>
    xrPage.evaluate((kind) => {
      const slot = window.tsg.xr.slots.find((s) => s.source?.handedness === 'right' && Boolean(s.source.hand) === (kind === 'hand'));
      return slot ? window.tsg.xr.point(slot)?.toArray() ?? null : null;
    }, kind);
  const frames = (n) => xrPage.evaluate((n) => new Promise((resolve) => {
    let left = n;
    const tick = () => (--left <= 0 ? resolve() : window.iwerDevice.activeSession.requestAnimationFrame(tick));
    window.iwerDevice.activeSession.requestAnimationFrame(tick);
  }), n);

  await check('WebXR: the trigger near the free end grabs it and the controller pulls it up', async () => {
    if (!xrReady) throw new Error('no session');
    const target = await xrPage.evaluate((i) => window.tsg.worldPosition(i), end);
    await placeRight('controller', target);
    await frames(3);
    const before = watcher.position(end);
    await xrPage.evaluate(() => window.iwerDevice.controllers.right.updateButtonValue('trigger', 1));
    await watcher.until(() => interactionsOf(watcher, xrPlayer).length === 1, 'an interaction from the VR page');
    await placeRight('controller', [target[0], target[1] + 0.1, target[2]]);
    const player = xrPlayer;
    await risen(end, before, player);
    const after = watcher.position(end);
    const pull = interactionsOf(watcher, xrPlayer)[0]?.[1]?.position ?? [NaN, NaN, NaN];
    const avatar = watcher.state.get(`avatar.${xrPlayer}`);
    const hand = avatar?.components?.find((c) => c.name === 'hand.right');
    if (!hand) throw new Error(`no hand.right in the VR avatar ${JSON.stringify(avatar)}`);
    await xrPage.evaluate(() => window.iwerDevice.controllers.right.updateButtonValue('trigger', 0));
    await watcher.until(() => interactionsOf(watcher, xrPlayer).length === 0, 'the interaction to go at selectend');
    return `particle ${end} from (${fmt(before)}) to (${fmt(after)}) nm, target (${fmt(pull)}); avatar hand.right at (${hand.position.map((x) => x.toFixed(2))}) m; released`;
  });

  await check('WebXR: a hand pinch near the free end grabs it and pulls it up', async () => {
    if (!xrReady) throw new Error('no session');
    await xrPage.evaluate(() => (window.iwerDevice.primaryInputMode = 'hand'));
    await xrPage.waitForFunction(() => window.tsg.xr.slots.some((s) => s.source?.handedness === 'right' && s.source.hand), null, { timeout: 10000 });
    // Pinch far from the model to learn where the pinch point lies from the hand's origin.
    const away = [0, 0.5, 0.3];
    await placeRight('hand', away);
    await xrPage.evaluate(() => window.iwerDevice.hands.right.updatePinchValue(1));
    await frames(4);
    const pinchAway = await rightPoint('hand');
    if (!pinchAway) throw new Error('no pinch point');
    if (interactionsOf(watcher, xrPlayer).length) throw new Error('a pinch far from the model grabbed');
    await xrPage.evaluate(() => window.iwerDevice.hands.right.updatePinchValue(0));
    await frames(4);
    const offset = pinchAway.map((x, k) => x - away[k]);
    const target = await xrPage.evaluate((i) => window.tsg.worldPosition(i), end);
    const handAt = target.map((x, k) => x - offset[k]);
    await placeRight('hand', handAt);
    await frames(3);
    const before = watcher.position(end);
    await xrPage.evaluate(() => window.iwerDevice.hands.right.updatePinchValue(1));
    await watcher.until(() => interactionsOf(watcher, xrPlayer).length === 1, 'an interaction from the pinch');
    await placeRight('hand', [handAt[0], handAt[1] + 0.1, handAt[2]]);
    const player = xrPlayer;
    await risen(end, before, player);
    const after = watcher.position(end);
    const pull = interactionsOf(watcher, xrPlayer)[0]?.[1]?.position ?? [NaN, NaN, NaN];
    await xrPage.evaluate(() => window.iwerDevice.hands.right.updatePinchValue(0));
    await watcher.until(() => interactionsOf(watcher, xrPlayer).length === 0, 'the interaction to go at unpinch');
    return `particle ${end} from (${fmt(before)}) to (${fmt(after)}) nm, target (${fmt(pull)}); released`;
  });

  await check("WebXR: the controller's avatar hand presses the free end and the controller vibrates", async () => {
    if (!xrReady) throw new Error('no session');
    await xrPage.evaluate(() => (window.iwerDevice.primaryInputMode = 'controller'));
    await xrPage.waitForFunction(() => window.tsg.xr.slots.some((s) => s.source?.handedness === 'right' && !s.source.hand), null, { timeout: 10000 });
    const controller = [0, 1.0, -0.3];
    await xrPage.evaluate((at) => {
      const c = window.iwerDevice.controllers.right;
      c.position.set(at[0], at[1], at[2]);
      c.quaternion.set(0, 0, 0, 1);
    }, controller);
    // Where the avatar's hand.right lands for that controller pose, and which way its fingers point.
    const published = () => watcher.state.get(`avatar.${xrPlayer}`)?.components?.find((c) => c.name === 'hand.right');
    await watcher.until(() => {
      const h = published();
      return h && Math.hypot(...h.position.map((x, k) => x - controller[k])) < 0.2;
    }, "the avatar's hand.right near the controller");
    const hand = published();
    const offset = hand.position.map((x, k) => x - controller[k]);
    const fingers = rotate(hand.rotation, [0, 0, -1]);
    const before = watcher.position(end);
    // The wrist 17 cm behind the end along the fingers, so that the fingertips lie over it, then
    // lowered onto it (where the end is now: it may still swing from the pulls before).
    for (const dy of [0.05, 0.03, 0.02, 0.01, 0.0, -0.01]) {
      const endRoom = await xrPage.evaluate((i) => window.tsg.worldPosition(i), end);
      const wrist = endRoom.map((x, k) => x - 0.17 * fingers[k] + (k === 1 ? dy : 0));
      await xrPage.evaluate((at) => window.iwerDevice.controllers.right.position.set(at[0], at[1], at[2]), wrist.map((x, k) => x - offset[k]));
      await frames(10);
    }
    const key = `haptics.${xrPlayer}`;
    const nearest = () => {
      let best = Infinity;
      const e = watcher.position(end);
      for (let i = 100; i < watcher.frame['particle.count']; i++) best = Math.min(best, Math.hypot(...watcher.position(i).map((x, k) => x - e[k])));
      return best;
    };
    await watcher.until(() => Math.max(...(watcher.state.get(key)?.['hand.right']?.force_n ?? [0])) > 0, `${key} with a force (the nearest hand particle ${nearest().toFixed(1)} nm from the end; offset ${fmt(offset)}, fingers ${fmt(fingers)}, hand now ${fmt(published().position)} rot ${published().rotation})`);
    await xrPage.waitForFunction(() => window.tsg.xr.pulseCount > 0, null, { timeout: 10000 });
    const pulse = await xrPage.evaluate(() => {
      const slot = window.tsg.xr.slots.find((s) => s.source?.handedness === 'right');
      const a = slot.source.gamepad.hapticActuators[0];
      const p = Object.getOwnPropertySymbols(a).map((k) => a[k]).find((v) => v && 'lastPulse' in v)?.lastPulse;
      return { count: window.tsg.xr.pulseCount, value: p?.value ?? null };
    });
    if (!(pulse.value > 0)) throw new Error(`the actuator's last pulse ${JSON.stringify(pulse)}`);
    const h = watcher.state.get(key)['hand.right'];
    return `the end from y ${before[1].toFixed(1)} to ${watcher.position(end)[1].toFixed(1)} nm; pressures ${h.pressure}, up to ${Math.max(...h.force_n).toExponential(2)} N; ${pulse.count} pulses, the last at ${pulse.value.toFixed(2)}`;
  });

  await check('WebXR: the session draws the filament, no errors on the page', async () => {
    if (!xrReady) throw new Error('no session');
    const { lit, width, height } = await litPixels(xrPage.locator('canvas').first(), 'xr.png');
    if (lit < 200) throw new Error(`only ${lit} of ${width}x${height} pixels differ from the background`);
    if (xrErrors.length) throw new Error(xrErrors.join('; '));
    return `${lit} of ${width}x${height} pixels differ from the background`;
  });
} catch (e) {
  failed++;
  console.log(`not ok - the test itself: ${e?.stack ?? e}`);
} finally {
  watcher?.close();
  await browser?.close().catch(() => {});
  if (server) {
    blocked = '';
    await check('tsg serve stops on SIGINT', async () => {
      server.process.kill('SIGINT');
      const code = await new Promise((resolve) => {
        if (server.process.exitCode !== null) return resolve(server.process.exitCode);
        const t = setTimeout(() => (server.process.kill('SIGKILL'), resolve('killed after 10 s')), 10000);
        server.process.once('exit', (c) => (clearTimeout(t), resolve(c)));
      });
      if (code !== 0) throw new Error(`exit ${code}: ${server.output()}`);
    });
  }
  rmSync(work, { recursive: true, force: true });
  clearTimeout(deadline);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}
