// The round trip in the room (issue 21): the astronaut photo fitted and saved, exported as VRM,
// stored as Eileen's VRM avatar, and Eileen in a room talking into a fake microphone (espeak-ng's
// a i u e o, the /a/ held twice as long). Bob, facing her, sees her imported VRM avatar, and the
// screenshots of his view show: the face with the photo's own colours (the skin's pixels against
// the exported texture at their texture coordinates), the mouth open for /a/ (against the same
// frame drawn with the vowels at 0), following the built-in face's mouth frame by frame, and the
// smile for happiness (the same, with happy at 0). (Export: e2e/vrm-export.test.js; "Use a VRM
// avatar" and the fallback: e2e/vrm-import.test.js; reactions and spring bones:
// e2e/vrm-reactions.test.js.)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync, mkdirSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, waitForState, ARTIFACTS } from './helpers/browser.js';
import { startServerWithProfileStore } from './helpers/server.js';
import { openFitTool, fitAndSave, downloadAs } from './helpers/fit-flow.js';
import { installVrmProbe, captureVrm, releaseVrm, vrmFrameLog } from './helpers/vrm-probe.js';
import { parseGlb, imageBytes } from '../protocol/glb.js';
import { encodeWav, parseWav } from '../tools/lipsync/wav.js';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const mouthJson = JSON.parse(readFileSync(path.resolve(HERE, '../static/models/mouth.json'), 'utf8'));
const VOWEL_KEYS = { aa: 'a', ih: 'i', ou: 'u', ee: 'e', oh: 'o' };
const NO_VOWEL = { aa: 0.01, ih: 0.01, ou: 0.01, ee: 0.01, oh: 0.01 };
let server;
let dir;

before(async () => {
  server = await startServerWithProfileStore('vrm-room-e2e-');
  dir = mkdtempSync(path.join(os.tmpdir(), 'vrm-room-'));
  mkdirSync(ARTIFACTS, { recursive: true });
});
after(async () => {
  await server?.close();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

/**
 * A loop of speech for the fake microphone, 14.8 s: 2 s of silence, /a/ for 3.2 s, then i u e o
 * (1.6 s each, 0.3 s apart), 2 s of silence. All five vowels, as a talker says them: the speaker
 * model follows the voice's running mean, so a voice saying nothing but /a/ drifts toward the
 * middle of the vowels (after 30 s of /a/ alone the mouth is 0.16 /a/ and 0.5 /o/); the long /a/
 * leaves the room's slow frames (about 1 a second on a loaded test machine) time to draw one.
 */
function makeSpeech() {
  const rate = 16000;
  const vowel = (v) => {
    const raw = path.join(dir, `${v}-raw.wav`);
    const wav = path.join(dir, `${v}.wav`);
    execFileSync('espeak-ng', ['-v', 'ja', '-s', '80', '-w', raw, `[[${v}:${v}:${v}:]]`]);
    execFileSync('sox', [raw, '-r', String(rate), '-c', '1', '-b', '16', wav, 'silence', '1', '0.02', '1%']);
    return parseWav(new Uint8Array(readFileSync(wav))).samples;
  };
  const sounds = Object.fromEntries(['a', 'i', 'u', 'e', 'o'].map((v) => [v, vowel(v)]));
  const parts = [[null, 2], ['a', 1.6], ['a', 1.6], [null, 0.3], ['i', 1.6], [null, 0.3], ['u', 1.6], [null, 0.3], ['e', 1.6], [null, 0.3], ['o', 1.6], [null, 2]];
  const out = new Float32Array(Math.round(parts.reduce((s, [, d]) => s + d, 0) * rate));
  let at = 0;
  const fade = Math.round(0.02 * rate);
  for (const [v, s] of parts) {
    const n = Math.round(s * rate);
    if (v) {
      const seg = sounds[v].slice(0, n);
      for (let i = 0; i < fade && i < seg.length; i++) { seg[i] *= i / fade; seg[seg.length - 1 - i] *= i / fade; }
      out.set(seg, at);
    }
    at += n;
  }
  const file = path.join(dir, 'speech.wav');
  writeFileSync(file, encodeWav(out, rate));
  return file;
}

const micArgs = (file) => ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-audio-capture=${file}`];

/** The jaw (mm) a VRM avatar's vowel weights make: the key shapes' offsets the weights sum, as its morph targets do. */
function jawOfWeights(w) {
  const j = mouthJson.parameters.findIndex((p) => p.name === 'jaw_y');
  const closed = mouthJson.keyShapes.closed[j];
  return closed + Object.entries(VOWEL_KEYS).reduce((s, [name, key]) => s + (w[name] ?? 0) * (mouthJson.keyShapes[key][j] - closed), 0);
}

test('in the room, Bob sees Eileen\'s imported VRM: the photo\'s colours, the mouth open for /a/ in time, the smile', { timeout: 235000 }, async () => {
  const speech = makeSpeech();
  // Eileen's browser has the fake microphone from the start (the fitting page does not open it)
  const eileen = await launchUser({ viewport: { width: 1280, height: 800 }, extraArgs: micArgs(speech) });
  const { page } = eileen;
  let bob = null;
  try {
    // 1. fit, save, export VRM (as in e2e/vrm-import.test.js), and store the file as her VRM avatar
    await openFitTool(page, server.url);
    const saved = await fitAndSave(page, 'Eileen');
    const vrmPath = await downloadAs(page, 'Download as VRM', 'vrm-room.vrm');
    const vrmBytes = readFileSync(vrmPath);
    const { id, token } = await page.evaluate(() => {
      const pid = localStorage.getItem('cyberspace.profileId');
      return { id: pid, token: JSON.parse(localStorage.getItem('cyberspace.profileTokens'))[pid] };
    });
    assert.equal(id, saved.profileId);
    const put = await fetch(`${server.url}/api/profiles/${id}/vrm`, { method: 'PUT', headers: { 'Content-Type': 'model/gltf-binary', Authorization: `Bearer ${token}` }, body: vrmBytes });
    assert.equal(put.status, 200, await put.text());
    // the exported face texture, to compare the room's pixels with
    const { json, bin } = parseGlb(vrmBytes);
    const faceMesh = json.meshes[json.nodes.find((n) => n.name === 'face').mesh];
    const faceTexture = json.textures[json.materials[faceMesh.primitives[0].material].pbrMetallicRoughness.baseColorTexture.index];
    const photo = imageBytes(json, bin, faceTexture.source).bytes;

    // 2. Eileen in a room, talking; Bob facing her, his view held at full resolution
    await page.setViewportSize({ width: 480, height: 300 });
    await page.goto(`${server.url}/r/vrmtalk?name=Eileen&x=0&z=0&heading=3.14159`);
    await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state().audio?.transmitting, { timeoutMs: 60000, what: 'Eileen in the room, her microphone sending' });
    bob = await launchUser({ viewport: { width: 800, height: 500 } });
    await bob.page.goto(`${server.url}/r/vrmtalk?name=Bob&x=0&z=1.9&heading=0`);
    await waitForState(bob.page, () => window.cyberspace?.state().peers.find((p) => p.name === 'Eileen' && p.face === 'vrm'), { timeoutMs: 90000, what: 'Bob sees Eileen\'s VRM avatar' });
    await bob.page.evaluate(() => {
      const r = window.cyberspace.debug.renderer();
      r.governor.frame = () => false;
      r.governor.setAvatarsInView = () => false;
      r.governor.scale = 1;
      r.resize();
    });
    await installVrmProbe(bob.page, 'Eileen');

    // 3. the texture kept: on a screenshot of the rest face (no vowel, no blink), the skin's pixels
    // follow the exported photo texture at their texture coordinates (darker by the room's light),
    // and not the same texture upside down or mirrored
    const rest = await captureVrm(bob.page, { max: { ...NO_VOWEL, blink: 0.02, happy: 0.01 } }, { shot: 'vrm-room-01-rest', texture: photo });
    await releaseVrm(bob.page);
    const tex = rest.texture;
    const r2 = (x) => x.toFixed(2);
    const ratio = tex.upright.screenMean.map((s, k) => s / tex.upright.textureMean[k]);
    console.log(`# texture: ${tex.points} skin pixels against the exported ${tex.textureSize.join(' x ')} texture: correlation ${r2(tex.upright.correlation)} (upside down ${r2(tex.upsideDown.correlation)}, mirrored ${r2(tex.mirrored.correlation)}); screen / texture per channel ${ratio.map(r2).join(' ')}`);
    assert.ok(tex.points >= 80, `${tex.points} skin pixels compared`);
    assert.ok(tex.upright.correlation > 0.6, `the skin follows the photo texture (correlation ${tex.upright.correlation})`);
    assert.ok(tex.upright.correlation > Math.max(tex.upsideDown.correlation, tex.mirrored.correlation) + 0.3, 'and not the texture upside down or mirrored');
    assert.ok(Math.max(...ratio) / Math.min(...ratio) < 1.25, `the photo's colours, only darker (screen / texture ${ratio.map(r2)})`);

    // 4. /a/: a frame drawn with aa over 0.6 held on the screen: the mouth region differs from the
    // same frame drawn with the vowels at 0, and the screenshot shows that frame
    const open = await captureVrm(bob.page, { min: { aa: 0.6 }, max: { blink: 0.02 }, zero: Object.keys(VOWEL_KEYS) }, { shot: 'vrm-room-02-aa', timeoutMs: 100000 });
    await releaseVrm(bob.page);
    const o = open.mouth;
    console.log(`# /a/: ${JSON.stringify(open.weights)}, jaw ${open.jaw.toFixed(2)} mm; mouth region ${o.drawnVsWithout.pixels} px: ${o.drawnVsWithout.changed} changed by over 40, mean difference ${r2(o.drawnVsWithout.meanDiff)} (screenshot vs frame ${r2(o.screenVsDrawn.meanDiff)})`);
    assert.ok(open.jaw < mouthJson.keyShapes.closed[12] - 6, `the built-in face's jaw open (${open.jaw} mm)`);
    assert.ok(o.drawnVsWithout.changed > 0.05 * o.drawnVsWithout.pixels && o.drawnVsWithout.meanDiff > 5, `the mouth opens on the screen: ${JSON.stringify(o.drawnVsWithout)}`);
    assert.ok(o.screenVsDrawn.meanDiff < 2, `the screenshot shows the frame (${o.screenVsDrawn.meanDiff})`);

    // 5. the same timing as the built-in face: in every frame Bob drew, the VRM's vowel weights
    // open its jaw as far as the built-in face's mouth that frame
    const frames = (await vrmFrameLog(bob.page)).filter((f) => f.mouth);
    const worst = Math.max(...frames.map((f) => Math.abs(jawOfWeights(f.w) - f.jaw)));
    const opened = frames.filter((f) => f.jaw < mouthJson.keyShapes.closed[12] - 6).length;
    console.log(`# timing: ${frames.length} frames drawn (${opened} with the jaw open over 6 mm), the VRM's jaw at most ${worst.toFixed(3)} mm from the built-in face's`);
    assert.ok(frames.length >= 5 && opened >= 1);
    assert.ok(worst < 0.3, `the VRM's mouth follows the built-in face's frame by frame (worst ${worst} mm)`);

    // 6. happiness (F3): a frame with happy over 0.9 while she is silent: the mouth region differs
    // from the same frame drawn with happy at 0, and the line between the lips bends up at the corners
    await page.keyboard.press('F3');
    const happy = await captureVrm(bob.page, { min: { happy: 0.9 }, max: { ...NO_VOWEL, blink: 0.02 }, zero: ['happy'] }, { shot: 'vrm-room-03-happy', timeoutMs: 60000 });
    await releaseVrm(bob.page);
    const h = happy.mouth;
    console.log(`# happy: ${JSON.stringify(happy.weights)}; mouth region ${h.drawnVsWithout.pixels} px: ${h.drawnVsWithout.changed} changed, mean difference ${r2(h.drawnVsWithout.meanDiff)}; lips' corners above their middle by ${r2(h.lipBend.drawn)} px (happy at 0: ${r2(h.lipBend.without)})`);
    assert.ok(happy.weights.angry < 0.05 && happy.weights.sad < 0.05, JSON.stringify(happy.weights));
    assert.ok(h.drawnVsWithout.meanDiff > 2 && h.drawnVsWithout.changed > 20, `the smile shows: ${JSON.stringify(h.drawnVsWithout)}`);
    assert.ok(h.lipBend.drawn - h.lipBend.without > 2, `the corners go up (${h.lipBend.without} -> ${h.lipBend.drawn} px)`);
    assert.ok(h.screenVsDrawn.meanDiff < 2);
    assert.deepEqual(bob.consoleErrors, []);
  } finally {
    await bob?.close();
    await eileen.close();
  }
});
