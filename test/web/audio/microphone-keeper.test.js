import test from 'node:test';
import assert from 'node:assert/strict';
import { MIC_MESSAGES, MIC_PROBLEM, MIC_STATE, MicrophoneKeeper, problemOf } from '../../../web/audio/microphone-keeper.js';

/** A MediaStreamTrack enough for the keeper: settings, label, 'ended'. */
class FakeTrack extends EventTarget {
  constructor(deviceId, label) {
    super();
    Object.assign(this, { deviceId, label, readyState: 'live' });
  }
  getSettings() { return { deviceId: this.deviceId }; }
  stop() { this.readyState = 'ended'; }
  end() { this.stop(); this.dispatchEvent(new Event('ended')); }
}

/** navigator.mediaDevices with a list of microphones and a way to refuse. */
class FakeDevices extends EventTarget {
  constructor(ids) {
    super();
    this.ids = ids;
    this.refuse = null;
    this.asked = [];
  }
  async getUserMedia(constraints) {
    const wanted = constraints.audio.deviceId?.exact ?? null;
    this.asked.push(wanted);
    if (this.refuse) throw Object.assign(new Error(this.refuse), { name: this.refuse });
    if (this.ids.length === 0) throw Object.assign(new Error('none'), { name: 'NotFoundError' });
    if (wanted && !this.ids.includes(wanted)) throw Object.assign(new Error('gone'), { name: 'OverconstrainedError' });
    const id = wanted ?? 'default';
    const track = new FakeTrack(id, `Mic ${id}`);
    return { getAudioTracks: () => [track], getTracks: () => [track], track };
  }
  async enumerateDevices() { return this.ids.map((deviceId) => ({ kind: 'audioinput', deviceId, label: `Mic ${deviceId}` })); }
  plug(ids) { this.ids = ids; this.dispatchEvent(new Event('devicechange')); }
}

/** VoiceCapture's surface the keeper uses: start({stream}), replaceStream, stop, 'frame'. */
class FakeCapture extends EventTarget {
  constructor() { super(); this.streams = []; this.streamSource = null; this.stopped = false; }
  async start({ stream }) { this.stream = stream; this.streamSource = {}; this.streams.push(['start', stream]); }
  replaceStream(stream) { this.stream = stream; this.streams.push(['replace', stream]); }
  async stop() { this.stopped = true; }
  frame(levelDb) { this.dispatchEvent(new CustomEvent('frame', { detail: { levelDb, mouth: [1] } })); }
}

class FakePermission extends EventTarget {
  constructor() { super(); this.state = 'granted'; }
  set(state) { this.state = state; this.dispatchEvent(new Event('change')); }
}

/** Resolves once `predicate` holds (the keeper's reconnections are asynchronous). */
async function until(predicate) {
  for (let i = 0; i < 200 && !predicate(); i++) await new Promise((r) => setTimeout(r, 1));
  assert.ok(predicate(), String(predicate));
}

function setUp({ ids = ['default', 'a', 'b'], deviceId = null } = {}) {
  const devices = new FakeDevices(ids);
  const permission = new FakePermission();
  const capture = new FakeCapture();
  const keeper = new MicrophoneKeeper({ capture, deviceId, mediaDevices: devices, permissions: { query: async () => permission } });
  const changes = [];
  keeper.addEventListener('change', () => changes.push(keeper.state));
  return { devices, permission, capture, keeper, changes };
}

test('getUserMedia failures map to problem codes with plain messages', () => {
  assert.equal(problemOf({ name: 'NotAllowedError' }), MIC_PROBLEM.REFUSED);
  assert.equal(problemOf({ name: 'SecurityError' }), MIC_PROBLEM.REFUSED);
  assert.equal(problemOf({ name: 'NotFoundError' }), MIC_PROBLEM.NOT_FOUND);
  assert.equal(problemOf({ name: 'NotReadableError' }), MIC_PROBLEM.BUSY);
  assert.equal(problemOf({ name: 'TypeError' }), MIC_PROBLEM.FAILED);
  assert.equal(problemOf({ name: 'toString' }), MIC_PROBLEM.FAILED, 'not a key of Object.prototype');
  assert.equal(problemOf(undefined), MIC_PROBLEM.FAILED);
  for (const code of Object.values(MIC_PROBLEM)) {
    assert.equal(typeof MIC_MESSAGES[code], 'string', code);
    assert.doesNotMatch(MIC_MESSAGES[code], /MIC_|Error\b/, 'no codes or exception names in what users read');
  }
  assert.match(MIC_MESSAGES[MIC_PROBLEM.REFUSED], /site-settings icon left of the address/);
  assert.match(MIC_MESSAGES[MIC_PROBLEM.ENDED], /^Your microphone stopped: /);
});

test('a started microphone feeds the capture; frames pass only while capturing; an ended track is lost at once', async () => {
  const { capture, keeper, changes } = setUp();
  await keeper.start();
  assert.equal(keeper.state, MIC_STATE.CAPTURING);
  assert.deepEqual(changes, [MIC_STATE.STARTING, MIC_STATE.CAPTURING]);
  assert.equal(capture.streams[0][0], 'start');
  assert.equal(keeper.deviceId, 'default');
  const frames = [];
  keeper.addEventListener('frame', (e) => frames.push(e.detail.levelDb));
  capture.frame(-20);
  assert.equal(keeper.levelDb, -20);
  capture.stream.track.end();
  assert.equal(keeper.state, MIC_STATE.LOST, 'said at once, in the same task as the event');
  assert.equal(keeper.problem.code, MIC_PROBLEM.ENDED);
  assert.equal(keeper.levelDb, -Infinity, 'no level, not the last loud frame');
  capture.frame(-10);
  assert.deepEqual(frames, [-20], 'frames of a lost microphone are not passed on');
});

test('a lost microphone comes back by itself when a device appears, and on Retry, into the same capture', async () => {
  const { devices, capture, keeper } = setUp();
  await keeper.start();
  capture.stream.track.end();
  devices.plug(['default', 'a', 'b', 'c']);
  await until(() => keeper.state === MIC_STATE.CAPTURING);
  assert.equal(capture.streams[1][0], 'replace', 'the stream is replaced: the analysis carries on');
  capture.stream.track.end();
  await keeper.retry();
  assert.equal(keeper.state, MIC_STATE.CAPTURING);
  assert.equal(capture.streams.length, 3);
});

test('refused access says how to allow it; a given permission brings the microphone back; a revoked one is said', async () => {
  const { devices, permission, keeper } = setUp();
  devices.refuse = 'NotAllowedError';
  await keeper.start();
  assert.equal(keeper.state, MIC_STATE.REFUSED);
  assert.equal(keeper.problem.code, MIC_PROBLEM.REFUSED);
  devices.plug(['default']);
  await new Promise((r) => setTimeout(r, 5));
  assert.equal(devices.asked.length, 1, 'a devicechange does not ask a user who refused again');
  devices.refuse = null;
  permission.set('granted');
  await until(() => keeper.state === MIC_STATE.CAPTURING);
  permission.set('denied');
  assert.equal(keeper.state, MIC_STATE.REFUSED);
  assert.equal(keeper.problem.code, MIC_PROBLEM.REVOKED);
  assert.equal(keeper.levelDb, -Infinity);
});

test('the wanted microphone: used when present, the default while it is missing, taken again when it is back', async () => {
  const { devices, keeper, capture } = setUp({ ids: ['default', 'a'], deviceId: 'b' });
  await keeper.start();
  assert.equal(keeper.state, MIC_STATE.CAPTURING);
  assert.equal(keeper.usingFallback, true);
  assert.equal(keeper.deviceId, 'default');
  devices.plug(['default', 'a', 'b']);
  await until(() => keeper.deviceId === 'b');
  assert.equal(keeper.usingFallback, false);
  await keeper.useDevice('a');
  assert.equal(keeper.deviceId, 'a');
  assert.deepEqual(devices.asked, ['b', null, 'b', 'a']);
  await keeper.stop();
  assert.equal(keeper.state, MIC_STATE.OFF);
  assert.equal(capture.stopped, true);
});

test('no microphone at all: lost, said, and connected once one is plugged in', async () => {
  const { devices, keeper } = setUp({ ids: [] });
  await keeper.start();
  assert.equal(keeper.state, MIC_STATE.LOST);
  assert.equal(keeper.problem.code, MIC_PROBLEM.NOT_FOUND);
  devices.plug(['default']);
  await until(() => keeper.state === MIC_STATE.CAPTURING);
  assert.equal(keeper.problem, null);
});
