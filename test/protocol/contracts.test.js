// One home for every contract (issue 17 §2): the product's code (web/, signaling-server/) and its
// tools (tools/, scripts/) take the voice contracts from protocol/ and the server imports nothing
// from web/. A stray copy of the vowel list, the analysis rate, the frame length or the mouth
// length next to the imported constant is a bug waiting; these checks fail on one.
// (bench/ and the tests are left out: their 16000s and vowel lists are test inputs and expected
// values, not contracts.)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import path from 'node:path';
import { ROOT } from '../voice/helpers.js';
import { ENROL_VOWELS, FRAME_LEN, MOUTH_LEN, SAMPLE_RATE_HZ, SPEAKER_HOP, VOWELS } from '../../protocol/voice-constants.js';
import { VOWELS as WIRE_VOWELS } from '../../protocol/wire.js';

function jsFiles(dir) {
  const out = [];
  for (const name of readdirSync(dir)) {
    if (name === 'node_modules' || name.startsWith('.')) continue;
    const p = path.join(dir, name);
    if (statSync(p).isDirectory()) out.push(...jsFiles(p));
    else if (/\.(m?js)$/.test(name)) out.push(p);
  }
  return out;
}

/** Source without comments; with `strings: false` also without string and template literals. */
export function stripSource(src, { strings = true } = {}) {
  let out = '';
  for (let i = 0; i < src.length; i++) {
    const c = src[i];
    const n = src[i + 1];
    if (c === '/' && n === '*') { i = src.indexOf('*/', i + 2); if (i < 0) break; i++; continue; }
    if (c === '/' && n === '/') { const e = src.indexOf('\n', i); if (e < 0) break; i = e - 1; continue; }
    if (c === '"' || c === "'" || c === '`') {
      let j = i + 1;
      while (j < src.length && src[j] !== c) j += src[j] === '\\' ? 2 : 1;
      out += strings ? src.slice(i, j + 1) : `${c}${c}`;
      i = j;
      continue;
    }
    out += c;
  }
  return out;
}

const rel = (f) => path.relative(ROOT, f);
const VOWEL_LIST_RE = /['"`]a['"`]\s*,\s*['"`]i['"`]\s*,\s*['"`]u['"`]\s*,\s*['"`]e['"`]\s*,\s*['"`]o['"`]/;
const RATE_RE = new RegExp(`(^|[^\\w.])${SAMPLE_RATE_HZ}(?![\\w.])|16_000`);
const FRAME_RE = new RegExp(`(^|[^\\w.])(${FRAME_LEN}|${SPEAKER_HOP})(?![\\w.])`);
const M = `(?<![\\w.])${MOUTH_LEN}(?![\\w.])`;
const MOUTH_RE = new RegExp(`length\\s*(!==|===|!=|==|<|>|:)\\s*${M}|Array\\(${M}\\)|\\*\\s*${M}|${M}\\s*\\*`);
const CODE = ['web', 'signaling-server', 'tools', 'scripts'].flatMap((d) => jsFiles(path.join(ROOT, d)));
const VOICE = CODE.filter((f) => /^(web\/audio|web\/voice-chat|tools\/lipsync)\//.test(rel(f)));

/** Lines of `files` where `re` matches the stripped source. */
function hits(files, re, o) {
  const found = [];
  for (const f of files) {
    stripSource(readFileSync(f, 'utf8'), o).split('\n').forEach((line, i) => {
      if (re.test(line)) found.push(`${rel(f)}:${i + 1}: ${line.trim()}`);
    });
  }
  return found;
}

test('the checks themselves see what they look for, and not in comments or strings', () => {
  assert.equal(stripSource("const x = 16000; // 512\n/* 13 */ const y = '512';", { strings: false }), "const x = 16000; \n const y = '';");
  assert.match(stripSource("const v = ['a', 'i', 'u', 'e', 'o'];"), VOWEL_LIST_RE);
  assert.match('new AudioContext({ sampleRate: 16000 })', RATE_RE);
  assert.doesNotMatch('x = 160000 + 16000.5', RATE_RE);
  assert.match('hop = 512', FRAME_RE);
  for (const bad of ['k.length !== 13', 'new Float32Array(13)', 'i * 13 + j']) assert.match(bad, MOUTH_RE, bad);
  for (const ok of ['0.13 * 0.92', 'vertex 130', 'P[13]']) assert.doesNotMatch(ok, MOUTH_RE, ok);
  assert.ok(CODE.length > 50, `${CODE.length} files scanned`);
  assert.ok(VOICE.some((f) => rel(f) === 'web/audio/voice-worklet.js'));
});

test('the vowel list is written once, in protocol/voice-constants.js', () => {
  assert.deepEqual([...ENROL_VOWELS], VOWELS.slice(0, 5));
  assert.equal(WIRE_VOWELS, VOWELS, 'the wire protocol re-exports the same list');
  const found = hits(CODE, VOWEL_LIST_RE);
  assert.deepEqual(found, [], 'import VOWELS or ENROL_VOWELS from protocol/voice-constants.js');
});

test(`no literal ${SAMPLE_RATE_HZ} in the product or its tools (SAMPLE_RATE_HZ)`, () => {
  assert.deepEqual(hits(CODE, RATE_RE, { strings: false }), []);
});

test(`no literal ${FRAME_LEN} or ${SPEAKER_HOP} (frame length, hops) in the voice code (web/audio, web/voice-chat, tools/lipsync)`, () => {
  assert.deepEqual(hits(VOICE, FRAME_RE, { strings: false }), []);
});

test(`the mouth length ${MOUTH_LEN} is MOUTH_LEN, not a number`, () => {
  assert.deepEqual(hits(CODE.filter((f) => !rel(f).startsWith('scripts/face/')), MOUTH_RE, { strings: false }), []);
});

test('nothing outside web/ imports web/ (the voice core\'s JavaScript side, shared with the CLI, is protocol/voice-core.js)', () => {
  const found = [];
  for (const f of CODE.filter((x) => !rel(x).startsWith('web/'))) {
    const src = stripSource(readFileSync(f, 'utf8'));
    for (const m of src.matchAll(/(?:from\s*|import\s*\(\s*)['"]([^'"]+)['"]/g)) {
      if (!m[1].startsWith('.')) continue;
      const target = rel(path.resolve(path.dirname(f), m[1]));
      if (target.startsWith('web/')) found.push(`${rel(f)} -> ${target}`);
    }
  }
  assert.deepEqual(found, []);
});

test('thread messages and processor names come from protocol/thread-messages.js, not string literals', () => {
  const re = /postMessage\(\{\s*type:\s*['"`]|case\s+['"`][A-Za-z:-]+['"`]\s*:|registerProcessor\(\s*['"`]|AudioWorkletNode\([^,]+,\s*['"`]/;
  assert.match("postMessage({ type: 'init' })", re);
  assert.match("registerProcessor('pcm-tap', P)", re);
  assert.deepEqual(hits(CODE.filter((f) => /^web\/(audio|voice-chat)\//.test(rel(f))), re), []);
});

test('Web Storage keys come from protocol/storage-keys.js, not string literals', () => {
  const re = /\.(getItem|setItem|removeItem)\(\s*['"`]|Storage\s*\[\s*['"`]/;
  for (const bad of ["localStorage.getItem('cyberspace.name')", 'sessionStorage.setItem(`cyberspace.passcode.${room}`, p)', "storage.removeItem('voice.profile.v1')", "localStorage['cyberspace.name']"]) assert.match(bad, re, bad);
  for (const ok of ['localStorage.getItem(STORAGE_KEYS.NAME)', 'sessionStorage.getItem(passcodeKey(room))']) assert.doesNotMatch(ok, re, ok);
  assert.deepEqual(hits(CODE.filter((f) => rel(f).startsWith('web/')), re), [], 'import STORAGE_KEYS (or passcodeKey) from protocol/storage-keys.js');
});

/** The import maps of web/'s pages: each maps a bare specifier ('three', 'three/addons/') to a URL. */
function importMaps() {
  const pages = (dir) => readdirSync(dir).flatMap((name) => {
    const p = path.join(dir, name);
    return statSync(p).isDirectory() ? pages(p) : name.endsWith('.html') ? [p] : [];
  });
  const maps = [];
  for (const f of pages(path.join(ROOT, 'web'))) {
    for (const m of readFileSync(f, 'utf8').matchAll(/<script\s+type=["']importmap["']\s*>([\s\S]*?)<\/script>/g)) maps.push(JSON.parse(m[1]).imports ?? {});
  }
  return maps;
}

test('only web/render/ imports three.js (by its bare specifier, the import maps\' URLs or a path to the package)', () => {
  // three.js's specifiers are the import-map keys whose URL is three.js's (served from
  // node_modules/three at /vendor/three/), and the URLs themselves
  const maps = importMaps();
  assert.ok(maps.length >= 5, `${maps.length} import maps`);
  const isThreeUrl = (u) => /(^|\/)(vendor|node_modules)\/three\//.test(u) || /\/three\.module(\.min)?\.js$/.test(u);
  const keys = new Set();
  const urls = new Set();
  for (const map of maps) {
    for (const [k, u] of Object.entries(map)) if (isThreeUrl(u)) { keys.add(k); urls.add(u); }
  }
  assert.ok(keys.has('three'), 'the import maps map \'three\'');
  const isThree = (spec) => [...keys].some((k) => (k.endsWith('/') ? spec.startsWith(k) : spec === k))
    || [...urls].some((u) => spec.startsWith(u)) || isThreeUrl(spec);
  const specifiers = (src) => [...stripSource(src).matchAll(/(?:\bfrom\s*|\bimport\s*\(\s*|\bimport\s+)['"]([^'"]+)['"]/g)].map((m) => m[1]);
  const bad = [
    "import * as THREE from 'three';",
    "import { OrbitControls } from 'three/addons/controls/OrbitControls.js';",
    "const T = await import('three');",
    "import '/vendor/three/build/three.module.js';",
    "import { Color } from '../../node_modules/three/build/three.module.js';",
  ];
  for (const src of bad) assert.ok(specifiers(src).some(isThree), src);
  for (const src of ["import { x } from './three-ish.js';", "// import * as THREE from 'three';", "import { a } from '../render/face/face-avatar.js';"]) {
    assert.ok(!specifiers(src).some(isThree), src);
  }
  const found = [];
  for (const f of CODE.filter((x) => rel(x).startsWith('web/') && !rel(x).startsWith('web/render/'))) {
    for (const spec of specifiers(readFileSync(f, 'utf8'))) if (isThree(spec)) found.push(`${rel(f)}: ${spec}`);
  }
  assert.deepEqual(found, [], 'move the three.js code into a module under web/render/ (the page passes data, or takes `THREE` from it)');
  assert.ok(CODE.some((f) => rel(f).startsWith('web/render/') && specifiers(readFileSync(f, 'utf8')).some(isThree)), 'web/render/ does import three.js');
});
