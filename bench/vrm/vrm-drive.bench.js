// CPU cost of turning the built-in face's inputs (13 mouth values, the AUs shown) into VRM
// expression weights (web/vrm/vrm-drive.js), per avatar per frame. Run: node bench/vrm/vrm-drive.bench.js
import { readFileSync } from 'node:fs';
import { vrmExpressionWeights } from '../../web/vrm/vrm-drive.js';
import { standardSet } from '../../web/world/emotion-set.js';
import { mouthFromKeyShapes } from '../../web/render/face/expression.js';

const load = (f) => JSON.parse(readFileSync(new URL(`../../static/models/${f}`, import.meta.url), 'utf8'));
const mouth = load('mouth.json');
const emotions = load('emotions.json');
const o = { mouthJson: mouth, emotionSet: standardSet(emotions) };
const frames = ['fear', 'happiness', 'anger', 'sadness'].map((e, i) => ({ aus: emotions.emotions[e].aus, mouth: mouthFromKeyShapes({ a: 0.2 * i, o: 0.1 }, mouth) }));
for (let i = 0; i < 5000; i++) vrmExpressionWeights(frames[i % 4], o);
const N = 20000;
const c0 = process.cpuUsage();
const t0 = performance.now();
for (let i = 0; i < N; i++) vrmExpressionWeights(frames[i % 4], o);
const cpu = process.cpuUsage(c0);
const wall = performance.now() - t0;
console.log(`vrmExpressionWeights: ${((cpu.user + cpu.system) / N).toFixed(1)} us CPU, ${((wall / N) * 1000).toFixed(1)} us wall per avatar-frame (N=${N})`);
