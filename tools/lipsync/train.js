#!/usr/bin/env node
/**
 * `npm run train`: rebuilds static/models/voice/voices.vxw (+ voices.json) with the native trainer
 * (wasm-dsp/voice-train). Extra arguments go to the trainer (e.g. `-- --tiny --out /tmp/t.vxw`).
 * @module tools/lipsync/train
 */
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const r = spawnSync('cargo', ['run', '--quiet', '--release', '--manifest-path', 'wasm-dsp/Cargo.toml', '-p', 'voice-train', '--bin', 'voice-train', '--', ...process.argv.slice(2)], { cwd: root, stdio: 'inherit' });
process.exitCode = r.status ?? 1;
